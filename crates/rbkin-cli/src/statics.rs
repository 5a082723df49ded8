//! `rbkin equilibrium` and `rbkin modes`: the equilibria of a scene with masses and the
//! small oscillations about one of them (`rbkin_core::statics`), as text or JSON.

use rbkin_core::statics::{self, Equilibrium, ModeKind, Stability, StaticsError};
use std::process::ExitCode;

fn fail(e: &StaticsError) -> ExitCode {
    eprintln!("rbkin: {e}");
    ExitCode::from(match e {
        StaticsError::BadInput(_) | StaticsError::Solve(rbkin_core::SolveError::Unknown { .. }) => 2,
        StaticsError::NoConvergence { .. } | StaticsError::Solve(_) => 3,
    })
}

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map(|x| format!("{x:.prec$}")).unwrap_or_else(|| "-".into())
}

/// `rbkin equilibrium SCENE [--json]`.
pub fn equilibrium(path: &str, json: bool) -> ExitCode {
    let s = match crate::read_scene(path) {
        Ok(s) => s,
        Err(c) => return c,
    };
    let e = match statics::equilibria(&s.model) {
        Ok(e) => e,
        Err(err) => return fail(&err),
    };
    if json {
        out!("{}", serde_json::to_string_pretty(&e).unwrap_or_default());
        return ExitCode::SUCCESS;
    }
    if !e.title.is_empty() {
        out!("{}", e.title);
    }
    out!(
        "{} equilibri{} (dof {} after the drivers, held at t = 0; {} starts, {} run to convergence), nearest the drawn pose first",
        e.equilibria.len(),
        if e.equilibria.len() == 1 { "um" } else { "a" },
        e.dof,
        e.starts,
        e.converged
    );
    for eq in &e.equilibria {
        out!();
        print_equilibrium(eq);
    }
    for n in &e.notes {
        out!("note: {n}");
    }
    ExitCode::SUCCESS
}

fn print_equilibrium(eq: &Equilibrium) {
    let dirs = match (eq.unstable_directions, eq.neutral_directions) {
        (0, 0) => String::new(),
        (u, 0) => format!(" ({u} unstable direction{})", if u == 1 { "" } else { "s" }),
        (0, z) => format!(" ({z} neutral direction{})", if z == 1 { "" } else { "s" }),
        (u, z) => format!(" ({u} unstable, {z} neutral)"),
    };
    let stability = match eq.stability {
        Stability::Stable => "stable",
        Stability::Unstable => "unstable",
        Stability::Neutral => "neutral",
    };
    out!("#{} {stability}{dirs}: distance from the drawn pose {:.6}, potential {} J", eq.index, eq.distance, opt(eq.potential, 6));
    if let Some(w) = &eq.omega_squared {
        out!("  omega^2 [rad^2/s^2]: {}", w.iter().map(|x| format!("{x:.6}")).collect::<Vec<_>>().join(", "));
    }
    out!("  {:<12} {:>26} {:>12} {:>10}", "body", "position [m]", "angle [rad]", "[deg]");
    for (name, b) in &eq.bodies {
        out!("  {:<12} ({:>11.6}, {:>11.6}) {:>12.6} {:>10.3}", name, b.position[0], b.position[1], b.angle, b.angle.to_degrees());
    }
    if !eq.reactions.is_empty() {
        out!("  reactions (on the first body; N, N m):");
        for r in &eq.reactions {
            out!("    {:<10} {:<10} on {:<10} F ({:>11.6}, {:>11.6})  couple {:>10.6}", r.joint, r.bodies[0], r.bodies[1], r.force[0], r.force[1], r.couple);
        }
    }
    for d in &eq.drivers {
        out!("  driver {:<10} holds with {:.6} (N m or N)", d.driver, d.effort);
    }
    for c in &eq.contacts {
        out!("  contact {:<10} N {:.6}  friction {:.6}  min mu_s {}", c.joint, c.normal, c.friction, opt(c.min_mu_static, 6));
    }
    let acc = eq.residual.acceleration.map(|a| format!("{a:.2e}")).unwrap_or_else(|| "-".into());
    out!("  residual: force {:.2e}, constraints {:.2e}, acceleration at rest {acc}", eq.residual.force, eq.residual.constraint);
}

/// `rbkin modes SCENE [--at K] [--json]`.
pub fn modes(path: &str, at: Option<usize>, json: bool) -> ExitCode {
    let s = match crate::read_scene(path) {
        Ok(s) => s,
        Err(c) => return c,
    };
    let m = match statics::modes(&s.model, at) {
        Ok(m) => m,
        Err(err) => return fail(&err),
    };
    if json {
        out!("{}", serde_json::to_string_pretty(&m).unwrap_or_default());
        return ExitCode::SUCCESS;
    }
    if !m.title.is_empty() {
        out!("{}", m.title);
    }
    out!("small oscillations about equilibrium #{} ({} free coordinate{})", m.at, m.dof, if m.dof == 1 { "" } else { "s" });
    print_equilibrium(&m.equilibrium);
    out!();
    out!(
        "{:<5} {:<12} {:>16} {:>14} {:>12} {:>12} {:>12} {:>10}",
        "mode",
        "kind",
        "omega^2 [1/s^2]",
        "omega [rad/s]",
        "f [Hz]",
        "period [s]",
        "L_eq [m]",
        "zeta"
    );
    for (k, md) in m.modes.iter().enumerate() {
        let kind = match md.kind {
            ModeKind::Oscillation => "oscillation",
            ModeKind::Unstable => "unstable",
            ModeKind::Neutral => "neutral",
        };
        let omega = match (md.omega, md.growth_rate) {
            (Some(w), _) => format!("{w:.6}"),
            (None, Some(s)) => format!("grows {s:.4}/s"),
            _ => "-".into(),
        };
        out!(
            "{:<5} {:<12} {:>16.6} {:>14} {:>12} {:>12} {:>12} {:>10}",
            k + 1,
            kind,
            md.omega_squared,
            omega,
            opt(md.frequency, 6),
            opt(md.period, 6),
            opt(md.equivalent_length, 6),
            opt(md.damping_ratio, 4)
        );
    }
    for (k, md) in m.modes.iter().enumerate() {
        out!();
        out!("mode {} shape (largest rotation 1 rad; without rotation, largest travel 1 m):", k + 1);
        out!("  {:<12} {:>12} {:>12} {:>12}", "body", "dx [m]", "dy [m]", "dphi [rad]");
        for (name, b) in &md.shape {
            out!("  {:<12} {:>12.6} {:>12.6} {:>12.6}", name, b.dx, b.dy, b.dphi);
        }
    }
    for n in &m.notes {
        out!("note: {n}");
    }
    ExitCode::SUCCESS
}
