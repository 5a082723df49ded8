//! `rbkin`: analyze and check planar mechanism scenes from the command line.
//!
//! Exit codes: 0 success, 2 bad input (unreadable or invalid scene, bad arguments),
//! 3 a configuration that cannot be solved (or, for `solve`, no root found), 130 stopped by
//! Ctrl-C (after writing what was computed).

use clap::{Parser, Subcommand};
use rbkin_core::midpoint::MidpointOptions;
use rbkin_core::simulate::{Method, SimOptions};
use rbkin_core::{Report, Scene};
use std::process::ExitCode;

mod ts;

/// `println!` that ignores a closed pipe (`rbkin analyze … | head`) instead of panicking.
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

mod cycle;
mod exercise;
mod progress;
mod study;
// After `out!`, which it uses.
mod statics;

#[derive(Parser)]
#[command(name = "rbkin", version, about = "Exact planar rigid-body kinematics: analyze and check scene files")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Solve a scene at time t and print positions, velocities, accelerations and
    /// instantaneous centres (SI units).
    Analyze {
        /// Scene file (JSON).
        scene: String,
        /// Time, s.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        t: f64,
        /// Solve at this named event instead of at --t: a scene event (its `occurrence`-th
        /// crossing in its `direction` after its `after`) or, for a simulated scene, an
        /// automatic one such as "C slides", "C rolls", "C opens".
        #[arg(long, conflicts_with = "events")]
        event: Option<String>,
        /// List every crossing of every event within the scene's duration (time, direction,
        /// whether it counts), automatic events of a simulation included, instead of a report.
        #[arg(long)]
        events: bool,
        /// List the paths of every number of the report (what events of type `report`,
        /// `rbkin solve` and `rbkin sweep` can watch), instead of the report.
        #[arg(long, conflicts_with = "events")]
        paths: bool,
        /// Also report a point given on the fly: NAME=BODY@X,Y, the point of BODY drawn at
        /// (X, Y) in the scene's length unit (repeatable).
        #[arg(long = "point", value_name = "NAME=BODY@X,Y")]
        points: Vec<String>,
        /// --point coordinates are where the material point is at the analysed instant,
        /// not where it was drawn.
        #[arg(long, requires = "points")]
        now: bool,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Run the scene's dynamics forward in time (constraints held exactly) and print the
    /// events and the final state; the time series goes to --json or --csv.
    Simulate {
        /// Scene file (JSON).
        scene: String,
        /// End time, s (default: the scene's simulation.until or duration).
        #[arg(long)]
        until: Option<f64>,
        /// Integration output step, s (default: the scene's simulation.dt, or 1/240).
        #[arg(long)]
        dt: Option<f64>,
        /// Sampling interval of the time series, s (default: dt).
        #[arg(long)]
        every: Option<f64>,
        /// Print the run as JSON (events, samples, final report).
        #[arg(long)]
        json: bool,
        /// Write the time series as CSV to this file.
        #[arg(long)]
        csv: Option<String>,
        /// Integrator: `dormand-prince` (adaptive, 5th order, any scene) or `midpoint`
        /// (fixed steps of --step, energy conserved to rounding at any step,
        /// 2nd order; scenes without events or contacts).
        #[arg(long, value_enum, default_value_t = MethodArg::DormandPrince)]
        method: MethodArg,
        /// Longest step of the midpoint method, s.
        #[arg(long, default_value_t = 1.0 / 240.0)]
        step: f64,
    },
    /// Find the value of one number of the scene (a JSON Pointer) in [A, B] for which a
    /// report quantity takes a target value (scan, then Brent's method).
    Solve(study::SolveArgs),
    /// Tabulate report quantities while one number of the scene (a JSON Pointer) goes
    /// from A to B in N steps.
    Sweep(study::SweepArgs),
    /// Follow one period of a driven scene's input (a crank's revolution, a harmonic law's
    /// oscillation) and print every body's and point's extremes, located by root finding,
    /// the outputs' limit positions and time ratios, the transmission angle and the Grashof
    /// class of a four-bar; the sampled series goes to --json or --csv.
    Cycle {
        /// Scene file (JSON).
        scene: String,
        /// The driver whose law is the input (needed when the scene has several).
        #[arg(long)]
        driver: Option<String>,
        /// The period, s, for a law that does not repeat by itself.
        #[arg(long)]
        period: Option<f64>,
        /// Samples of the series, both ends included.
        #[arg(long, default_value_t = 361)]
        samples: usize,
        /// Print the whole analysis as JSON (`rbkin schema --cycle`).
        #[arg(long, conflicts_with = "csv")]
        json: bool,
        /// Print the sampled series as CSV.
        #[arg(long)]
        csv: bool,
    },
    /// Find the static equilibria of a scene with masses (drivers held at their t = 0
    /// values), with their stability, joint reactions and driver efforts.
    Equilibrium {
        /// Scene file (JSON).
        scene: String,
        /// Print the equilibria as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Natural frequencies and mode shapes of the small oscillations about an equilibrium.
    Modes {
        /// Scene file (JSON).
        scene: String,
        /// Index of the equilibrium in the list of `rbkin equilibrium` (default: the stable
        /// one nearest the drawn pose).
        #[arg(long)]
        at: Option<usize>,
        /// Print the modes as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Print a variant of an exercise family for a seed (the given text and the answers),
    /// or check answers to it (--check NAME=ANSWER).
    Exercise(exercise::Args),
    /// Validate a scene: report every problem with its JSON path.
    Check {
        /// Scene file (JSON).
        scene: String,
    },
    /// Print the JSON Schema of scene files (or, with a flag, of the JSON rbkin writes).
    Schema {
        /// The schema of the report (`analyze --json`; schema/report.schema.json).
        #[arg(long, conflicts_with_all = ["simulation", "typescript", "cycle", "exercise"])]
        report: bool,
        /// The schema of a run (`simulate --json`; schema/simulation.schema.json).
        #[arg(long, conflicts_with_all = ["typescript", "cycle", "exercise"])]
        simulation: bool,
        /// The schema of a cycle (`cycle --json`; schema/cycle.schema.json).
        #[arg(long, conflicts_with_all = ["typescript", "exercise"])]
        cycle: bool,
        /// The schema of exercise files (schema/exercise.schema.json).
        #[arg(long, conflicts_with = "typescript")]
        exercise: bool,
        /// TypeScript declarations of the report, the run, the cycle, the equilibria and the
        /// modes, for the pages' type checking (www/js/types/report.d.ts).
        #[arg(long)]
        typescript: bool,
    },
}

fn read_scene(path: &str) -> Result<Scene, ExitCode> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("rbkin: cannot read {path}: {e}");
            return Err(ExitCode::from(2));
        }
    };
    rbkin_core::load(&text).map_err(|e| {
        eprintln!("rbkin: {path}: {e}");
        ExitCode::from(2)
    })
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match cli.cmd {
        Cmd::Solve(a) => study::solve(a),
        Cmd::Sweep(a) => study::sweep(a),
        Cmd::Exercise(a) => exercise::run(a),
        Cmd::Schema { report, simulation, cycle, exercise, typescript } => {
            if typescript {
                let (eq, modes) = (rbkin_core::statics::equilibria_schema(), rbkin_core::statics::modes_schema());
                out!(
                    "{}",
                    ts::declarations(&[&rbkin_core::report_schema(), &rbkin_core::simulation_schema(), &rbkin_core::cycle::schema(), &eq, &modes]).trim_end()
                );
                return ExitCode::SUCCESS;
            }
            let schema = if report {
                rbkin_core::report_schema()
            } else if simulation {
                rbkin_core::simulation_schema()
            } else if cycle {
                rbkin_core::cycle::schema()
            } else if exercise {
                rbkin_core::exercise::schema()
            } else {
                rbkin_core::scene_schema()
            };
            out!("{}", serde_json::to_string_pretty(&schema).unwrap_or_default());
            ExitCode::SUCCESS
        }
        Cmd::Cycle { scene, driver, period, samples, json, csv } => cycle::run(cycle::Args { scene, driver, period, samples, json, csv }),
        Cmd::Equilibrium { scene, json } => statics::equilibrium(&scene, json),
        Cmd::Modes { scene, at, json } => statics::modes(&scene, at, json),
        Cmd::Check { scene } => match read_scene(&scene) {
            Ok(s) => {
                let st = &s.structure;
                out!(
                    "{scene}: ok — {} bodies, {} joint equations, {} driver equations; mobility {}, dof after drivers {}{}",
                    s.model.bodies.len() - 1,
                    st.joint_equations,
                    st.driver_equations,
                    st.mobility,
                    st.dof,
                    if st.redundant > 0 { format!("; {} redundant ({})", st.redundant, st.redundant_constraints.join(", ")) } else { String::new() }
                );
                // What a redundancy means for the kinetics, before anything is solved.
                if st.redundant > 0 {
                    let joints = if st.indeterminate.is_empty() { "the redundant joints".to_string() } else { st.indeterminate.join(", ") };
                    if rbkin_core::report::has_masses(&s.model) {
                        out!(
                            "  redundancy: the motion is determined, the kinetics solves without the redundant rows and reports minimum-norm reactions; the reactions of {joints} are statically indeterminate (only their parts outside the self-equilibrated forces are unique)"
                        );
                    } else {
                        out!("  redundancy: consistent, so the motion is determined; with masses the reactions of {joints} would be statically indeterminate");
                    }
                }
                // What the loader took, in SI, so a unit read otherwise than meant shows.
                for c in &s.model.constraints {
                    if let rbkin_core::constraint::ConstraintKind::Driver(d) = &c.kind {
                        let unit = if d.target.is_angle() { "rad" } else { "m" };
                        out!("  driver `{}`: {}", c.name, d.law.describe(unit));
                    }
                }
                for c in &s.model.constraints {
                    if let Some(what) = c.kind.describe_contact() {
                        out!("  contact `{}`: {what}", c.name);
                    }
                }
                for l in &s.model.loads {
                    out!("  load `{}`: {}", l.name, l.describe());
                }
                for (_, b) in s.model.moving_bodies() {
                    if let Some(m) = b.mass.filter(|m| m.mass > 0.0) {
                        out!("  body `{}`: mass {} kg, I_G {} kg·m²", b.name, m.mass, m.inertia);
                    }
                }
                let g = s.model.gravity;
                if g.norm() > 0.0 && rbkin_core::report::has_masses(&s.model) {
                    out!("  gravity: ({}, {}) m/s²", g.x, g.y);
                }
                let changes = s.joint_events();
                if !changes.is_empty() {
                    out!("  joints that events change (counted above as the scene starts, without the joints events add):");
                    for c in changes {
                        out!("    {c}");
                    }
                }
                for w in &s.warnings {
                    out!("  warning: {w}");
                }
                ExitCode::SUCCESS
            }
            Err(c) => c,
        },
        Cmd::Simulate { scene, until, dt, every, json, csv, method, step } => {
            let opts = match method {
                MethodArg::DormandPrince => SimOptions::default(),
                MethodArg::Midpoint => match positive("step", Some(step)) {
                    Ok(_) => SimOptions { method: Method::Midpoint(MidpointOptions { max_step: step, ..MidpointOptions::default() }), ..SimOptions::default() },
                    Err(_) => return ExitCode::from(2),
                },
            };
            simulate(&scene, until, dt, every, json, csv, opts)
        }
        Cmd::Analyze { scene, t, event, events, paths, points, now, json } => {
            let s = match read_scene(&scene) {
                Ok(s) => s,
                Err(c) => return c,
            };
            if !t.is_finite() {
                eprintln!("rbkin: --t must be a finite number of seconds");
                return ExitCode::from(2);
            }
            let fail = |e: rbkin_core::SolveError| {
                eprintln!("rbkin: {e}");
                ExitCode::from(if e.is_bad_input() { 2 } else { 3 })
            };
            if events {
                return match s.event_list() {
                    Ok(list) => {
                        print_events(&s, &list, json);
                        ExitCode::SUCCESS
                    }
                    Err(e) => fail(e),
                };
            }
            let report = match &event {
                Some(name) => match s.analyze_event(name) {
                    Ok(Some(r)) => Ok(r),
                    Ok(None) => {
                        match s.event_miss(name) {
                            Ok(why) => eprintln!("rbkin: {why}"),
                            Err(e) => eprintln!("rbkin: event `{name}` does not happen within the scene's duration ({} s); {e}", s.model.duration),
                        }
                        return ExitCode::from(3);
                    }
                    Err(e) => Err(e),
                },
                None => s.analyze(t),
            };
            let report = match report {
                Ok(r) => r,
                Err(e) => return fail(e),
            };
            if paths {
                let v = serde_json::to_value(&report).unwrap_or_default();
                for p in rbkin_core::path::numbers(&v) {
                    out!("{p}");
                }
                return ExitCode::SUCCESS;
            }
            let mut report = report;
            for p in &points {
                if let Err(msg) = add_point(&s, &mut report, p, now) {
                    eprintln!("rbkin: --point {p}: {msg}");
                    return ExitCode::from(2);
                }
            }
            if json {
                out!("{}", serde_json::to_string_pretty(&report).unwrap_or_default());
            } else {
                print_table(&report);
            }
            ExitCode::SUCCESS
        }
    }
}

fn print_events(s: &Scene, list: &[rbkin_core::EventCrossing], json: bool) {
    if json {
        out!("{}", serde_json::to_string_pretty(list).unwrap_or_default());
        return;
    }
    out!("events in (0, {}] s{}:", s.model.duration, if s.is_dynamic() { " (simulated)" } else { "" });
    if list.is_empty() {
        out!("  none");
    }
    for e in list {
        let how = match (e.automatic, e.counts) {
            (true, _) => "automatic",
            (false, true) => "counts",
            (false, false) => "not counted (direction, after or occurrence)",
        };
        out!("  t = {:<22} {:<24} {:<8} {how}", format!("{} s", e.t), e.name, e.direction.unwrap_or("-"));
    }
}

fn v2(v: [f64; 2]) -> String {
    format!("({:>11.6}, {:>11.6})", v[0], v[1])
}

fn sense(w: f64) -> &'static str {
    if w > 0.0 {
        "CCW"
    } else if w < 0.0 {
        "CW"
    } else {
        ""
    }
}

fn print_table(r: &Report) {
    if !r.title.is_empty() {
        out!("{}", r.title);
    }
    out!("t = {} s, degrees of freedom after drivers: {} (mobility {})", r.t, r.dof, r.structure.mobility);
    out!();
    out!("{:<10} {:>26} {:>11} {:>15} {:>16}  {}", "body", "position [m]", "angle [rad]", "omega [rad/s]", "alpha [rad/s^2]", "IC [m]");
    for (name, b) in &r.bodies {
        let ic = match (b.ic, b.ic_direction) {
            (Some(p), _) => v2(p),
            (None, Some(d)) => format!("at infinity, normal to {}", v2(d)),
            _ => "none (at rest)".into(),
        };
        out!("{:<10} {:>26} {:>11.6} {:>11.6} {:<3} {:>12.6} {:<3} {}", name, v2(b.position), b.angle, b.omega, sense(b.omega), b.alpha, sense(b.alpha), ic);
    }
    out!();
    out!("{:<14} {:>26} {:>26} {:>10} {:>26}", "point", "position [m]", "velocity [m/s]", "|v|", "acceleration [m/s^2]");
    for (name, p) in &r.points {
        out!("{:<14} {:>26} {:>26} {:>10.6} {:>26}", name, v2(p.position), v2(p.velocity), p.speed, v2(p.acceleration));
    }
    out!();
    out!("instantaneous centres:");
    for c in &r.ics {
        let at = match (c.position, c.direction) {
            (Some(p), _) => v2(p),
            (None, Some(d)) => format!("at infinity along {}", v2(d)),
            _ => "undetermined (no relative motion)".into(),
        };
        out!("  {:<10} {:<10} {:<40} ({:?})", c.bodies[0], c.bodies[1], at, c.source);
    }
    if let Some(k) = &r.kinetics {
        out!();
        out!("reactions (on the first body; N, N m):");
        for x in &k.reactions {
            let nt = match (x.normal, x.tangential) {
                (Some(n), Some(t)) => format!("  n {n:>12.6}  t {t:>12.6}"),
                (None, Some(t)) => format!("  t {t:>12.6}"),
                _ => String::new(),
            };
            out!("  {:<10} {:<8} on {:<8} F {}  couple {:>10.6}{nt}", x.joint, x.bodies[0], x.bodies[1], v2(x.force), x.couple);
        }
        for d in &k.drivers {
            out!("  driver {:<10} effort {:>12.6}  power {:>12.6} W", d.driver, d.effort, d.power);
        }
        for c in &k.contacts {
            out!(
                "  contact {:<10} {:<8} N {:>10.6}  F {:>10.6}  needed {:>10.6}  min mu_s {}",
                c.joint,
                c.regime,
                c.normal,
                c.friction,
                c.friction_needed,
                c.min_mu_static.map(|m| format!("{m:.6}")).unwrap_or_else(|| "-".into())
            );
        }
        out!(
            "energy: T {:.6} J, Vg {:.6} J, Ve {:.6} J; momentum ({:.6}, {:.6}) kg m/s",
            k.energy.kinetic,
            k.energy.gravity,
            k.energy.elastic,
            k.linear_momentum[0],
            k.linear_momentum[1]
        );
    }
    for w in &r.warnings {
        out!("note: {w}");
    }
}

fn positive(name: &str, v: Option<f64>) -> Result<Option<f64>, ExitCode> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => {
            eprintln!("rbkin: --{name} must be a positive number of seconds");
            Err(ExitCode::from(2))
        }
        _ => Ok(v),
    }
}

/// `rbkin simulate --method`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum MethodArg {
    DormandPrince,
    Midpoint,
}

fn simulate(path: &str, until: Option<f64>, dt: Option<f64>, every: Option<f64>, json: bool, csv: Option<String>, opts: SimOptions) -> ExitCode {
    let s = match read_scene(path) {
        Ok(s) => s,
        Err(c) => return c,
    };
    let (until, dt, every) = match (positive("until", until), positive("dt", dt), positive("every", every)) {
        (Ok(u), Ok(d), Ok(e)) => (u, d, e),
        _ => return ExitCode::from(2),
    };
    // `--dt` is the scene's sampling step (`simulation.dt`), the default of `--every`.
    progress::catch_ctrl_c();
    let end = until.unwrap_or(s.model.duration);
    let bar = progress::Progress::new("simulate", Some(1000), "%");
    let result = s.simulation_with_progress(until, every.or(dt), opts, &mut |t| {
        bar.message(format!(" · t = {t:.3} s"));
        bar.update((t / end * 1000.0).clamp(0.0, 1000.0) as u64)
    });
    bar.finish();
    let run = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("rbkin: {e}");
            return ExitCode::from(3);
        }
    };
    let (model, samples) = (&s.model, &run.samples);
    if let Some(file) = csv {
        let mut out = String::from("t");
        for (_, b) in model.moving_bodies() {
            for c in ["x", "y", "phi"] {
                out.push_str(&format!(",{}.{c}", b.name));
            }
        }
        for (_, b) in model.moving_bodies() {
            for c in ["vx", "vy", "omega"] {
                out.push_str(&format!(",{}.{c}", b.name));
            }
        }
        out.push_str(",T,Vg,Ve");
        if let Some(s0) = samples.first() {
            for (n, _) in &s0.energy.work {
                out.push_str(&format!(",U[{n}]"));
            }
        }
        out.push_str(",residual,max_violation\n");
        for sm in samples {
            out.push_str(&format!("{}", sm.t));
            for v in sm.q.iter().chain(&sm.qd) {
                out.push_str(&format!(",{v}"));
            }
            let ve: f64 = sm.energy.elastic.iter().map(|x| x.1).sum();
            out.push_str(&format!(",{},{},{}", sm.energy.kinetic, sm.energy.gravity, ve));
            // Entries added by events later in the run are written from where they appear.
            let width = samples.first().map(|s0| s0.energy.work.len()).unwrap_or(0);
            for (_, w) in sm.energy.work.iter().take(width) {
                out.push_str(&format!(",{w}"));
            }
            out.push_str(&format!(",{},{}\n", sm.energy.residual, sm.max_violation));
        }
        if let Err(e) = std::fs::write(&file, out) {
            eprintln!("rbkin: cannot write {file}: {e}");
            return ExitCode::from(2);
        }
    }
    let done = if run.interrupted {
        eprintln!("rbkin: interrupted at t = {} s; the run so far follows", run.t);
        ExitCode::from(progress::INTERRUPTED)
    } else {
        ExitCode::SUCCESS
    };
    if json {
        out!("{}", serde_json::to_string_pretty(&run).unwrap_or_default());
        return done;
    }
    out!("simulated {path} to t = {} s ({} samples), largest constraint violation {:.2e}", run.t, samples.len(), run.max_violation);
    for e in &run.events {
        let what: Vec<&str> = e.actions.iter().map(|a| a.description.as_str()).collect();
        out!("event {:<24} t = {:.12} s  {}  (T+V {:.6} -> {:.6} J)", e.name, e.t, what.join("; "), e.energy_before, e.energy_after);
        for a in e.actions.iter().filter(|a| !a.impulses.is_empty()) {
            out!("  {} (T+V {:.6} -> {:.6} J)", a.kind, a.energy_before, a.energy_after);
            for (name, p) in &a.impulses {
                out!("    impulse {name:<12} ({:.6}, {:.6}) N s", p[0], p[1]);
            }
        }
    }
    let en = &run.energy;
    out!("energy: T {:.9} J, Vg {:.9} J, Ve {:.9} J, residual {:.3e} J", en.kinetic, en.gravity, en.elastic.iter().map(|x| x.1).sum::<f64>(), en.residual);
    for (n, w) in &en.work {
        out!("    work of {n}: {w:.9} J");
    }
    out!();
    print_table(&run.last);
    done
}

/// Adds `NAME=BODY@X,Y` to the report's points: the point of BODY drawn at (X, Y).
fn add_point(s: &Scene, report: &mut Report, arg: &str, now: bool) -> Result<(), String> {
    let (name, rest) = arg.split_once('=').ok_or("expected NAME=BODY@X,Y")?;
    let (body, xy) = rest.split_once('@').ok_or("expected NAME=BODY@X,Y")?;
    let (x, y) = xy.split_once(',').ok_or("expected X,Y after @")?;
    let parse = |v: &str| v.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or(format!("`{v}` is not a finite number"));
    let k = s.spec.units.length.to_si();
    let world = rbkin_core::math::Vec2::new(parse(x)? * k, parse(y)? * k);
    let id = s.model.body_id(body).ok_or(format!("unknown body `{body}`"))?;
    let b = report.bodies.get(body).ok_or(format!("no report for body `{body}`"))?;
    let frame = rbkin_core::model::Frame {
        r: rbkin_core::math::Vec2::new(b.position[0], b.position[1]),
        phi: b.angle,
        cs: (b.angle.cos(), b.angle.sin()),
        v: rbkin_core::math::Vec2::new(b.velocity[0], b.velocity[1]),
        omega: b.omega,
        a: rbkin_core::math::Vec2::new(b.acceleration[0], b.acceleration[1]),
        alpha: b.alpha,
    };
    let local = if now { frame.to_local(world) } else { s.model.local_of_drawn(id, world) };
    let m = rbkin_core::report::point_motion(&frame, local);
    report.points.insert(
        format!("{body}.{name}"),
        rbkin_core::report::PointReport {
            position: [m.position.x, m.position.y],
            velocity: [m.velocity.x, m.velocity.y],
            acceleration: [m.acceleration.x, m.acceleration.y],
            speed: m.velocity.norm(),
        },
    );
    Ok(())
}
