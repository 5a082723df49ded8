//! `rbkin`: analyze and check planar mechanism scenes from the command line.
//!
//! Exit codes: 0 success, 2 bad input (unreadable or invalid scene, bad arguments),
//! 3 a configuration that cannot be solved.

use clap::{Parser, Subcommand};
use rbkin_core::{Report, Scene};
use std::process::ExitCode;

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
        /// Solve at the first occurrence of this named event instead of at --t.
        #[arg(long)]
        event: Option<String>,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Validate a scene: report every problem with its JSON path.
    Check {
        /// Scene file (JSON).
        scene: String,
    },
    /// Print the JSON Schema of scene files.
    Schema,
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
        Cmd::Schema => {
            println!("{}", serde_json::to_string_pretty(&rbkin_core::scene_schema()).unwrap_or_default());
            ExitCode::SUCCESS
        }
        Cmd::Check { scene } => match read_scene(&scene) {
            Ok(s) => {
                let st = &s.structure;
                println!(
                    "{scene}: ok — {} bodies, {} joint equations, {} driver equations; mobility {}, dof after drivers {}{}",
                    s.model.bodies.len() - 1,
                    st.joint_equations,
                    st.driver_equations,
                    st.mobility,
                    st.dof,
                    if st.redundant > 0 { format!("; {} redundant ({})", st.redundant, st.redundant_constraints.join(", ")) } else { String::new() }
                );
                ExitCode::SUCCESS
            }
            Err(c) => c,
        },
        Cmd::Analyze { scene, t, event, json } => {
            let s = match read_scene(&scene) {
                Ok(s) => s,
                Err(c) => return c,
            };
            if !t.is_finite() {
                eprintln!("rbkin: --t must be a finite number of seconds");
                return ExitCode::from(2);
            }
            let state = match &event {
                Some(name) => match s.find_event(name) {
                    Ok(Some(st)) => Ok(st),
                    Ok(None) => {
                        eprintln!("rbkin: event `{name}` does not happen within the scene's duration ({} s)", s.model.duration);
                        return ExitCode::from(3);
                    }
                    Err(e) => Err(e),
                },
                None => s.solve(t),
            };
            let state = match state {
                Ok(st) => st,
                Err(e @ rbkin_core::SolveError::Unknown { .. }) => {
                    eprintln!("rbkin: {e}");
                    return ExitCode::from(2);
                }
                Err(e) => {
                    eprintln!("rbkin: {e}");
                    return ExitCode::from(3);
                }
            };
            let report = rbkin_core::report::build(&s.model, &s.structure, &state);
            if json {
                println!("{}", serde_json::to_string_pretty(&report).unwrap_or_default());
            } else {
                print_table(&report);
            }
            ExitCode::SUCCESS
        }
    }
}

fn v2(v: [f64; 2]) -> String {
    format!("({:>11.6}, {:>11.6})", v[0], v[1])
}

fn sense(w: f64) -> &'static str {
    if w > 0.0 { "CCW" } else if w < 0.0 { "CW" } else { "" }
}

fn print_table(r: &Report) {
    if !r.title.is_empty() {
        println!("{}", r.title);
    }
    println!("t = {} s, degrees of freedom after drivers: {} (mobility {})", r.t, r.dof, r.structure.mobility);
    println!();
    println!("{:<10} {:>26} {:>11} {:>15} {:>16}  {}", "body", "position [m]", "angle [rad]", "omega [rad/s]", "alpha [rad/s^2]", "IC [m]");
    for (name, b) in &r.bodies {
        let ic = match (b.ic, b.ic_direction) {
            (Some(p), _) => v2(p),
            (None, Some(d)) => format!("at infinity, normal to {}", v2(d)),
            _ => "none (at rest)".into(),
        };
        println!(
            "{:<10} {:>26} {:>11.6} {:>11.6} {:<3} {:>12.6} {:<3} {}",
            name,
            v2(b.position),
            b.angle,
            b.omega,
            sense(b.omega),
            b.alpha,
            sense(b.alpha),
            ic
        );
    }
    println!();
    println!("{:<14} {:>26} {:>26} {:>10} {:>26}", "point", "position [m]", "velocity [m/s]", "|v|", "acceleration [m/s^2]");
    for (name, p) in &r.points {
        println!("{:<14} {:>26} {:>26} {:>10.6} {:>26}", name, v2(p.position), v2(p.velocity), p.speed, v2(p.acceleration));
    }
    println!();
    println!("instantaneous centres:");
    for c in &r.ics {
        let at = match (c.position, c.direction) {
            (Some(p), _) => v2(p),
            (None, Some(d)) => format!("at infinity along {}", v2(d)),
            _ => "undetermined (no relative motion)".into(),
        };
        println!("  {:<10} {:<10} {:<40} ({:?})", c.bodies[0], c.bodies[1], at, c.source);
    }
    for w in &r.warnings {
        println!("note: {w}");
    }
}
