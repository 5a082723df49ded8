//! `rbkin solve` and `rbkin sweep`: one number of the scene file varied, a report quantity
//! watched ([`rbkin_core::study`]).

use crate::progress::{self, Progress};
use rbkin_core::study::{Evaluation, Instant, Study, StudyError};
use std::process::ExitCode;

/// Where the quantity is read: `--t` or `--event`.
#[derive(clap::Args)]
pub struct At {
    /// Read the quantity at this time, s (default 0; a dynamic scene is simulated to it).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "event")]
    t: Option<f64>,
    /// Read the quantity at the first occurrence of this named event instead.
    #[arg(long)]
    event: Option<String>,
}

impl At {
    fn instant(&self) -> Instant {
        match &self.event {
            Some(e) => Instant::Event(e.clone()),
            None => Instant::Time(self.t.unwrap_or(0.0)),
        }
    }
}

/// `rbkin solve`.
#[derive(clap::Args)]
pub struct SolveArgs {
    /// Scene file (JSON).
    scene: String,
    /// The number to find: a JSON Pointer into the scene file (e.g. /bodies/1/mass,
    /// /loads/0/stiffness; a point's /norm or /angle), in the scene's units.
    #[arg(long, value_name = "POINTER")]
    vary: String,
    /// The range searched: A,B (scene units).
    #[arg(long = "in", value_name = "A,B", allow_hyphen_values = true)]
    range: String,
    /// The condition: a report path and the value it must take (SI), PATH=VALUE.
    #[arg(long, value_name = "PATH=VALUE", allow_hyphen_values = true)]
    target: String,
    #[command(flatten)]
    at: At,
    /// Print the answer as JSON (with every evaluation).
    #[arg(long)]
    json: bool,
}

/// `rbkin sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Scene file (JSON).
    scene: String,
    /// The number varied: a JSON Pointer into the scene file, in the scene's units.
    #[arg(long, value_name = "POINTER")]
    vary: String,
    /// First value.
    #[arg(long, allow_negative_numbers = true)]
    from: f64,
    /// Last value.
    #[arg(long, allow_negative_numbers = true)]
    to: f64,
    /// Number of intervals (the table has N + 1 rows).
    #[arg(long, value_name = "N")]
    steps: usize,
    /// A report path to tabulate (repeatable).
    #[arg(long = "report", value_name = "PATH", required = true)]
    report: Vec<String>,
    #[command(flatten)]
    at: At,
    /// Print the table as CSV.
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// Print the table as JSON.
    #[arg(long)]
    json: bool,
}

fn fail(e: &StudyError) -> ExitCode {
    eprintln!("rbkin: {e}");
    ExitCode::from(if e.is_input() { 2 } else { 3 })
}

fn open(scene: &str, vary: &str, at: &At) -> Result<Study, ExitCode> {
    let text = std::fs::read_to_string(scene).map_err(|e| {
        eprintln!("rbkin: cannot read {scene}: {e}");
        ExitCode::from(2)
    })?;
    Study::new(&text, vary, at.instant()).map_err(|e| match e {
        StudyError::Scene(_) => {
            eprintln!("rbkin: {scene}: {e}");
            ExitCode::from(2)
        }
        e => fail(&e),
    })
}

fn parse_number(what: &str, s: &str) -> Result<f64, ExitCode> {
    s.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
        eprintln!("rbkin: {what}: `{s}` is not a finite number");
        ExitCode::from(2)
    })
}

/// `rbkin solve`.
pub fn solve(a: SolveArgs) -> ExitCode {
    match solve_inner(a) {
        Ok(c) | Err(c) => c,
    }
}

fn solve_inner(a: SolveArgs) -> Result<ExitCode, ExitCode> {
    let (lo, hi) = a.range.split_once(',').ok_or_else(|| {
        eprintln!("rbkin: --in expects A,B (two numbers), not `{}`", a.range);
        ExitCode::from(2)
    })?;
    let range = [parse_number("--in", lo)?, parse_number("--in", hi)?];
    let (path, value) = a.target.rsplit_once('=').ok_or_else(|| {
        eprintln!("rbkin: --target expects PATH=VALUE, not `{}`", a.target);
        ExitCode::from(2)
    })?;
    let value = parse_number("--target", value)?;
    let study = open(&a.scene, &a.vary, &a.at)?;
    progress::catch_ctrl_c();
    let bar = Progress::new("solve", None, "evaluations");
    let result = study.solve(path, value, range, &mut |n| bar.update(n as u64));
    bar.finish();
    let sol = match result {
        Ok(s) => s,
        Err(StudyError::Interrupted { history }) => {
            eprintln!("rbkin: interrupted after {} evaluations; these are they", history.len());
            print_history(&history, a.json);
            return Ok(ExitCode::from(progress::INTERRUPTED));
        }
        Err(e) => return Err(fail(&e)),
    };
    if a.json {
        out!("{}", serde_json::to_string_pretty(&sol).unwrap_or_default());
    } else {
        out!("{} = {} gives {} = {} (target {}) at {}", sol.vary, sol.value, sol.path, sol.quantity, sol.target, sol.at);
        out!("bracket [{}, {}] after {} evaluations", sol.bracket[0], sol.bracket[1], sol.evaluations);
        for w in &sol.warnings {
            out!("note: {w}");
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_history(h: &[Evaluation], json: bool) {
    if json {
        out!("{}", serde_json::to_string_pretty(h).unwrap_or_default());
        return;
    }
    for e in h {
        match (e.quantity, &e.error) {
            (Some(q), _) => out!("{:>22} {:>22}", e.value, q),
            (None, err) => out!("{:>22} {:>22}  {}", e.value, "-", err.as_deref().unwrap_or("")),
        }
    }
}

/// A CSV field, quoted where it must be.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `rbkin sweep`.
pub fn sweep(a: SweepArgs) -> ExitCode {
    let study = match open(&a.scene, &a.vary, &a.at) {
        Ok(s) => s,
        Err(c) => return c,
    };
    progress::catch_ctrl_c();
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let bar = Progress::new("sweep", Some(a.steps as u64 + 1), "rows");
    let result = study.sweep(&a.report, a.from, a.to, a.steps, threads, &|done, _| bar.update(done as u64));
    bar.finish();
    let sw = match result {
        Ok(s) => s,
        Err(e) => return fail(&e),
    };
    if a.json {
        out!("{}", serde_json::to_string_pretty(&sw).unwrap_or_default());
    } else if a.csv {
        let mut head = vec![csv_field(&sw.vary)];
        head.extend(sw.report.iter().map(|p| csv_field(p)));
        head.push("error".into());
        out!("{}", head.join(","));
        for r in &sw.rows {
            let mut f = vec![r.value.to_string()];
            f.extend(r.quantities.iter().map(|q| q.map(|v| v.to_string()).unwrap_or_default()));
            f.push(csv_field(r.error.as_deref().unwrap_or("")));
            out!("{}", f.join(","));
        }
    } else {
        out!("{} at {}", sw.vary, sw.at);
        let mut head = format!("{:>16}", "value");
        for p in &sw.report {
            head.push_str(&format!(" {:>22}", p));
        }
        out!("{head}");
        for r in &sw.rows {
            let mut line = format!("{:>16}", r.value);
            for q in &r.quantities {
                line.push_str(&format!(" {:>22}", q.map(|v| format!("{v:.12}")).unwrap_or_else(|| "-".into())));
            }
            if let Some(e) = &r.error {
                line.push_str(&format!("  {e}"));
            }
            out!("{line}");
        }
    }
    if sw.interrupted {
        eprintln!("rbkin: interrupted: {} of {} rows computed", sw.rows.len(), sw.steps + 1);
        return ExitCode::from(progress::INTERRUPTED);
    }
    ExitCode::SUCCESS
}
