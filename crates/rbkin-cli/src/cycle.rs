//! `rbkin cycle`: the full-cycle analysis of a driven scene ([`rbkin_core::cycle`]) as a
//! readable summary, as JSON (`--json`, the `Cycle` struct) or as the sampled series
//! (`--csv`). Exit codes as everywhere: 2 for a scene or options that do not describe a
//! periodic driven motion, 3 where a solve the analysis needs fails.

use rbkin_core::cycle::{Cycle, CycleError, CycleOptions, Extreme, Extremes};
use std::process::ExitCode;

/// What `rbkin cycle` was asked.
pub struct Args {
    pub scene: String,
    pub driver: Option<String>,
    pub period: Option<f64>,
    pub samples: usize,
    pub json: bool,
    pub csv: bool,
}

pub fn run(a: Args) -> ExitCode {
    let s = match crate::read_scene(&a.scene) {
        Ok(s) => s,
        Err(c) => return c,
    };
    let c = match s.cycle(&CycleOptions { driver: a.driver, samples: a.samples, period: a.period }) {
        Ok(c) => c,
        Err(e @ CycleError::Input(_)) => {
            eprintln!("rbkin: {}: {e}", a.scene);
            return ExitCode::from(2);
        }
        Err(e @ CycleError::Solve { .. }) => {
            eprintln!("rbkin: {}: {e}", a.scene);
            return ExitCode::from(3);
        }
    };
    if a.json {
        out!("{}", serde_json::to_string_pretty(&c).unwrap_or_default());
    } else if a.csv {
        out!("{}", csv(&c).trim_end());
    } else {
        summary(&c);
    }
    ExitCode::SUCCESS
}

/// The series, one row per sample: t, the input, each body's angle, ω, α, each point's
/// x, y, vx, vy.
fn csv(c: &Cycle) -> String {
    let s = &c.series;
    let mut out = String::from("t,input");
    for b in s.bodies.keys() {
        out.push_str(&format!(",{b}.angle,{b}.omega,{b}.alpha"));
    }
    for p in s.points.keys() {
        out.push_str(&format!(",{p}.x,{p}.y,{p}.vx,{p}.vy"));
    }
    out.push('\n');
    for k in 0..s.t.len() {
        out.push_str(&format!("{},{}", s.t[k], s.input[k]));
        for b in s.bodies.values() {
            out.push_str(&format!(",{},{},{}", b.angle[k], b.omega[k], b.alpha[k]));
        }
        for p in s.points.values() {
            out.push_str(&format!(",{},{},{},{}", p.x[k], p.y[k], p.vx[k], p.vy[k]));
        }
        out.push('\n');
    }
    out
}

fn deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// An angle in radians with its degrees.
fn ang(rad: f64) -> String {
    format!("{rad:.6} rad ({:.4}°)", deg(rad))
}

/// Where: the input (in degrees for an angle) and the time.
fn at(c: &Cycle, e: &Extreme) -> String {
    let input = if c.input_kind == "angle" { format!("{:.4}°", deg(e.input)) } else { format!("{:.6} m", e.input) };
    let how = match e.at {
        "end" => ", end of the span",
        "constant" => ", constant",
        "sample" => ", best sample (too few samples to locate it)",
        _ => "",
    };
    format!("input {input}, t = {:.9} s{how}", e.t)
}

fn span(r: &Extremes, f: impl Fn(f64) -> String) -> String {
    format!("{} .. {}", f(r.min.value), f(r.max.value))
}

fn summary(c: &Cycle) {
    if !c.title.is_empty() {
        out!("{}", c.title);
    }
    let unit = |v: f64| if c.input_kind == "angle" { format!("{:.4}°", deg(v)) } else { format!("{v:.6} m") };
    out!(
        "cycle of driver `{}` ({} law): period {:.9} s, input ({}) {} .. {}",
        c.driver,
        c.law,
        c.period,
        c.input_kind,
        unit(c.input.min.value),
        unit(c.input.max.value)
    );
    if let Some(t) = &c.toggle {
        out!("toggle: the input cannot be driven past {} (t = {:.9} s; last solved t = {:.9} s): {}", unit(t.input), t.t, t.reached_t, t.cause);
        out!("the cycle stops there: the extremes below are those of t in [0, {:.9}] s", c.t_end);
    } else if !c.periodic {
        out!("the motion does not repeat after one period: the extremes are those of the period");
    }
    for o in &c.outputs {
        out!();
        let r = &o.range;
        if o.motion == "rotation" {
            let what = if o.revolves { "turns fully" } else { "swings" };
            out!("output {} (rotation about {}): {what}, swing {}", o.body, o.joint, ang(r.range));
            out!("    least    {}   at {}", ang(r.min.value), at(c, &r.min));
            out!("    greatest {}   at {}", ang(r.max.value), at(c, &r.max));
        } else {
            out!("output {} (translation along {}): stroke {:.9} m", o.body, o.joint, r.range);
            out!("    least    {:.9} m   at {}", r.min.value, at(c, &r.min));
            out!("    greatest {:.9} m   at {}", r.max.value, at(c, &r.max));
        }
        if !o.limit_positions.is_empty() {
            out!("    limit positions (ω or speed zero):");
            for l in &o.limit_positions {
                let v = if o.motion == "rotation" { ang(l.value) } else { format!("{:.9} m", l.value) };
                let e = Extreme { value: l.value, t: l.t, input: l.input, at: "stationary" };
                out!("      {} {v} at {}", l.kind, at(c, &e));
            }
        }
        if let Some(q) = &o.time_ratio {
            let (work, ret) = if q.working == "increasing" { (q.time_increasing, q.time_decreasing) } else { (q.time_decreasing, q.time_increasing) };
            out!("    time ratio {:.9} (slower stroke, taken as the working one: {}, {work:.9} s; return {ret:.9} s)", q.ratio, q.working);
        }
    }
    if let Some(t) = &c.transmission {
        out!();
        let at_pin = if t.mechanism == "four-bar" { "at the coupler–output pin" } else { "between the rod and the normal of the slider's line" };
        out!("transmission angle ({}, {at_pin}): {}", t.mechanism, span(&t.angle, |v| format!("{:.4}°", deg(v))));
        out!("    least    {:.4}° at {}", deg(t.angle.min.value), at(c, &t.angle.min));
        out!("    greatest {:.4}° at {}", deg(t.angle.max.value), at(c, &t.angle.max));
        out!(
            "    folded to [0°, 90°]: worst {:.4}° at {} (largest deviation from 90°: {:.4}°)",
            deg(t.folded.min.value),
            at(c, &t.folded.min),
            90.0 - deg(t.folded.min.value)
        );
    }
    if let Some(f) = &c.four_bar {
        out!();
        out!(
            "four-bar: input {} a = {:.6} m, coupler {} b = {:.6} m, output {} c = {:.6} m, ground d = {:.6} m",
            f.input.body,
            f.input.length,
            f.coupler.body,
            f.coupler.length,
            f.output.body,
            f.output.length,
            f.ground.length
        );
        let cmp = if f.class == "change-point" {
            "="
        } else if f.s_plus_l < f.p_plus_q {
            "<"
        } else {
            ">"
        };
        out!(
            "    Grashof: s + l = {:.6} {cmp} p + q = {:.6}: {} (shortest: {}); the input {}; {} branch ((C − B) × (C − D) = {:.6} m²)",
            f.s_plus_l,
            f.p_plus_q,
            f.class,
            f.shortest,
            if f.input_revolves { "can turn fully" } else { "cannot turn fully" },
            f.branch,
            f.coupler_output_cross
        );
    }
    if let Some(s) = &c.slider_crank {
        out!();
        out!(
            "slider-crank: crank {} r = {:.6} m, rod {} l = {:.6} m, offset e = {:.6} m (guide {})",
            s.crank,
            s.crank_length,
            s.rod,
            s.rod_length,
            s.offset,
            s.guide
        );
    }
    out!();
    out!("{:<14} {:>32} {:>30} {:>30}", "body", "angle [rad]", "omega [rad/s]", "alpha [rad/s^2]");
    let f6 = |v: f64| format!("{v:.6}");
    for (name, b) in &c.bodies {
        out!("{:<14} {:>32} {:>30} {:>30}", name, span(&b.angle, f6), span(&b.omega, f6), span(&b.alpha, f6));
    }
    out!();
    out!("{:<16} {:>30} {:>30}", "point", "x [m]", "y [m]");
    for (name, p) in &c.points {
        out!("{:<16} {:>30} {:>30}", name, span(&p.x, f6), span(&p.y, f6));
    }
    for w in &c.warnings {
        out!("note: {w}");
    }
}
