//! Runs the workloads of the course team's WORKLOADS.md (defined in `rbkin_bench`) and prints one JSON document.
//!
//! `cargo run --release -p rbkin-bench --bin workloads [-- --runs 5 --steps 2400 --only chain_8 --method midpoint]`
//!
//! Every workload runs with each method (`--method both`, the default): Dormand–Prince 5(4)
//! at the benchmark tolerances and the energy-conserving midpoint method at one step per
//! 1/240 s and Newton tolerance 1e-10 (`rbkin_bench::BENCH_NEWTON_TOL`). Per workload and method: one pass reading the metrics after every step (not timed), then `--runs`
//! timed passes of the bare stepping loop (`sim.advance(k * dt)` for k = 1..=steps, the
//! simulator built before the clock starts); `step_time_us_median` is the median over
//! those passes of loop time / steps.

use clap::Parser;
use rbkin_bench::{measure_with, median, time_loop, Workload, DT, STEPS};
use rbkin_core::midpoint::MidpointOptions;
use rbkin_core::simulate::SimOptions;
use serde_json::{json, Value};
use std::time::Instant;

#[derive(Parser)]
#[command(about = "rbkin on the WORKLOADS.md simulation workloads; JSON on stdout")]
struct Args {
    /// Timed runs per workload (the median is reported).
    #[arg(long, default_value_t = 5)]
    runs: usize,
    /// Steps of 1/240 s per run (2400 = the full 10 s; fewer for quick checks).
    #[arg(long, default_value_t = STEPS)]
    steps: usize,
    /// Only these workloads (repeat or comma-separate): four_bar, chain_1, chain_2,
    /// chain_8, chain_32, chain_128.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Simulator relative tolerance per substep (default: `rbkin_bench::bench_options()`,
    /// 1e-8).
    #[arg(long)]
    rtol: Option<f64>,
    /// Simulator absolute tolerance per substep (default: `rbkin_bench::bench_options()`,
    /// 1e-10).
    #[arg(long)]
    atol: Option<f64>,
    /// Start from `SimOptions::default()` (rtol 1e-11, atol 1e-13: what scenes, the CLI
    /// and the lecture harness use) instead of the benchmark tolerances.
    #[arg(long)]
    default_options: bool,
    /// Integrator: `both` (each workload with each method), `dormand-prince` or
    /// `midpoint` (the energy-conserving implicit midpoint method, one step per 1/240 s).
    #[arg(long, value_enum, default_value_t = Which::Both)]
    method: Which,
    /// Newton tolerance of the midpoint method (m or rad; default
    /// `rbkin_bench::BENCH_NEWTON_TOL`, 1e-10; scenes get 1e-12).
    #[arg(long, default_value_t = rbkin_bench::BENCH_NEWTON_TOL)]
    newton_tol: f64,
    /// Energy a midpoint step may leave unbalanced per simulated second, relative to the
    /// energy scale, where it has no free motion or driver to take its defect.
    #[arg(long, default_value_t = MidpointOptions::default().energy_tol)]
    energy_tol: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Which {
    Both,
    DormandPrince,
    Midpoint,
}

impl Args {
    /// Dormand–Prince with the benchmark (or given) tolerances.
    fn dp_options(&self) -> SimOptions {
        let d = if self.default_options { SimOptions::default() } else { rbkin_bench::bench_options() };
        SimOptions { rtol: self.rtol.unwrap_or(d.rtol), atol: self.atol.unwrap_or(d.atol), ..d }
    }

    /// The midpoint method, one step per 1/240 s.
    fn midpoint_options(&self) -> SimOptions {
        rbkin_bench::midpoint_options_with(MidpointOptions { tol: self.newton_tol, energy_tol: self.energy_tol, ..MidpointOptions::default() })
    }

    /// The methods to run, with their names in the output.
    fn methods(&self) -> Vec<(&'static str, SimOptions)> {
        let mut v = Vec::new();
        if self.method != Which::Midpoint {
            v.push(("dormand-prince", self.dp_options()));
        }
        if self.method != Which::DormandPrince {
            v.push(("midpoint", self.midpoint_options()));
        }
        v
    }
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split_once(':')).map(|(_, v)| v.trim().to_string()))
        .unwrap_or_else(|| "unknown".into())
}

fn run_one(w: &Workload, args: &Args, method: &str, opts: &SimOptions) -> Value {
    let model = match w.model() {
        Ok(m) => m,
        Err(e) => return json!({ "name": w.name, "method": method, "error": format!("scene does not load: {e}") }),
    };
    let t0 = Instant::now();
    let m = match measure_with(w, &model, args.steps, opts.clone()) {
        Ok(m) => m,
        Err(e) => return json!({ "name": w.name, "method": method, "error": e }),
    };
    eprintln!("{} ({method}): metrics pass {:.2} s", w.name, t0.elapsed().as_secs_f64());
    let mut per_step = Vec::new();
    for r in 0..args.runs {
        match time_loop(&model, args.steps, opts.clone()) {
            Ok(d) => {
                let us = d.as_secs_f64() * 1e6 / args.steps as f64;
                eprintln!("{} ({method}): run {} {:.3} µs/step", w.name, r + 1, us);
                per_step.push(us);
            }
            Err(e) => return json!({ "name": w.name, "method": method, "error": format!("timed run {}: {e}", r + 1) }),
        }
    }
    let mut v = json!({
        "name": w.name,
        "method": method,
        "bodies": w.rods.len(),
        "coordinates": model.n_coords(),
        "constraint_rows": model.n_rows(),
        "steps": m.steps,
        "simulated_s": m.steps as f64 * DT,
        "step_time_us_median": median(&per_step),
        "step_time_us_runs": per_step,
        "max_joint_violation_m": m.max_joint_violation_m,
        "max_joint_violation_at_step": m.max_joint_violation_step,
        "max_joint_velocity_gap_mps": m.max_joint_velocity_gap_mps,
        "initial_joint_violation_m": m.initial_joint_violation_m,
        "max_energy_drift": m.max_energy_drift,
        "max_energy_drift_at_step": m.max_energy_drift_step,
        "final_energy_drift_signed": m.final_energy_drift,
        "e0_j": m.e0,
        "energy_scale_j": m.energy_scale,
        "solver_reported_max_violation": m.solver_max_violation,
        "per_step": {
            "substeps": m.stats.substeps as f64 / m.steps as f64,
            "rejected_substeps": m.stats.rejected as f64 / m.steps as f64,
            "right_hand_sides": m.stats.rhs as f64 / m.steps as f64,
            "projections": m.stats.projections as f64 / m.steps as f64,
            "newton_iterations": m.stats.midpoint.iterations as f64 / m.steps as f64,
            "newton_matrices": m.stats.midpoint.factorizations as f64 / m.steps as f64,
            "split_steps": m.stats.midpoint.splits as f64 / m.steps as f64,
        },
    });
    if !m.crank_angle_rad.is_empty() {
        v["crank_angle_rad"] = json!(m.crank_angle_rad);
        v["crank_angle_times_s"] = json!((1..=m.crank_angle_rad.len()).collect::<Vec<_>>());
    }
    v
}

fn main() {
    let args = Args::parse();
    let mut workloads = Workload::all();
    if !args.only.is_empty() {
        for n in &args.only {
            if !workloads.iter().any(|w| &w.name == n) {
                eprintln!("unknown workload {n}; known: {}", workloads.iter().map(|w| w.name.as_str()).collect::<Vec<_>>().join(", "));
                std::process::exit(2);
            }
        }
        workloads.retain(|w| args.only.contains(&w.name));
    }
    if args.runs == 0 || args.steps == 0 {
        eprintln!("--runs and --steps must be at least 1");
        std::process::exit(2);
    }
    let methods = args.methods();
    let results: Vec<Value> = workloads.iter().flat_map(|w| methods.iter().map(|(name, o)| run_one(w, &args, name, o)).collect::<Vec<_>>()).collect();
    let four_bar_e0 = results.iter().find(|r| r["name"] == "four_bar").map(|r| r["e0_j"].clone()).unwrap_or(Value::Null);
    let doc = json!({
        "benchmark": "rbkin WORKLOADS.md",
        "machine_independent": {
            "dt_s": DT,
            "steps": args.steps,
            "full_run_steps": STEPS,
            "simulated_s": args.steps as f64 * DT,
            "runs": args.runs,
            "gravity_m_s2": [0.0, -rbkin_bench::G],
            "four_bar_e0_j": four_bar_e0,
            "four_bar_e0_expected_j": 0.844338,
            "methods": methods.iter().map(|m| m.0).collect::<Vec<_>>(),
            "dormand_prince_rtol": args.dp_options().rtol,
            "dormand_prince_atol": args.dp_options().atol,
            "midpoint_newton_tol": args.newton_tol,
            "midpoint_energy_tol_per_s": args.energy_tol,
            "sim_options_default": args.default_options && args.rtol.is_none() && args.atol.is_none(),
            "sim_options_bench": !args.default_options && args.rtol.is_none() && args.atol.is_none(),
        },
        "machine": {
            "nproc": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0),
            "cpu": cpu_model(),
            "profile": if cfg!(debug_assertions) { "debug" } else { "release" },
        },
        "workloads": results,
    });
    println!("{}", serde_json::to_string_pretty(&doc).unwrap_or_default());
}
