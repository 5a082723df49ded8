//! `rbkin exercise`: a variant of an exercise family ([`rbkin_core::exercise`]) for a seed,
//! and feedback on answers to it.

use rbkin_core::exercise::{check_answer, Exercise, Feedback};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `rbkin exercise`.
#[derive(clap::Args)]
pub struct Args {
    /// Exercise file (JSON, `"format": "rbkin-exercise"`).
    file: String,
    /// The seed of the variant.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Check an answer to an asked quantity, NAME=ANSWER (e.g. omega_BD="1.5 rad/s CW");
    /// repeatable.
    #[arg(long = "check", value_name = "NAME=ANSWER", allow_hyphen_values = true)]
    check: Vec<String>,
    /// With --check: also show the expected values.
    #[arg(long, requires = "check")]
    reveal: bool,
    /// Print a Moodle XML quiz of N variants (seeds --seed, --seed + 1, …): a numerical
    /// question per variant and asked quantity, with its tolerance and units.
    #[arg(long, value_name = "N", conflicts_with_all = ["check", "json"], value_parser = clap::value_parser!(u32).range(1..=1000))]
    moodle: Option<u32>,
    /// Where `scene_file` names are found (default: beside the exercise file, then
    /// `../scenes/` from it).
    #[arg(long, value_name = "DIR")]
    scenes: Option<String>,
    /// Print the variant (or the feedback) as JSON.
    #[arg(long)]
    json: bool,
}

fn candidates(file: &str, scenes: &Option<String>, name: &str) -> Vec<PathBuf> {
    match scenes {
        Some(d) => vec![Path::new(d).join(name)],
        None => {
            let dir = Path::new(file).parent().unwrap_or(Path::new("."));
            vec![dir.join(name), dir.join("..").join("scenes").join(name)]
        }
    }
}

/// `rbkin exercise`.
pub fn run(a: Args) -> ExitCode {
    let text = match std::fs::read_to_string(&a.file) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("rbkin: cannot read {}: {e}", a.file);
            return ExitCode::from(2);
        }
    };
    let read = |name: &str| -> Result<String, String> {
        let tried = candidates(&a.file, &a.scenes, name);
        for p in &tried {
            if let Ok(t) = std::fs::read_to_string(p) {
                return Ok(t);
            }
        }
        let shown: Vec<String> = tried.iter().map(|p| p.display().to_string()).collect();
        Err(format!("not found (looked for {})", shown.join(" and ")))
    };
    let ex = match Exercise::load(&text, &read) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("rbkin: {}: {}", a.file, e.to_string().replace("the scene has", "the exercise has"));
            return ExitCode::from(2);
        }
    };
    if let Some(n) = a.moodle {
        return match ex.variants(a.seed, n as usize) {
            Ok(vs) => {
                out!("{}", rbkin_core::moodle::quiz(&ex.spec.title, &vs).trim_end());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("rbkin: {}: {e}", a.file);
                ExitCode::from(3)
            }
        };
    }
    let v = match ex.variant(a.seed) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("rbkin: {}: {e}", a.file);
            return ExitCode::from(3);
        }
    };
    if a.check.is_empty() {
        if a.json {
            out!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
            return ExitCode::SUCCESS;
        }
        if !v.title.is_empty() {
            out!("{}", v.title);
        }
        out!("seed {} (draw {}), at {}", v.seed, v.attempt + 1, v.at);
        out!();
        out!("{}", v.given);
        out!();
        out!("answers:");
        for ans in &v.answers {
            let value = match ans.vector {
                Some([x, y]) => format!("({x:.6}, {y:.6}) {}", ans.unit),
                None => format!("{:.6} {}", ans.value, ans.unit),
            };
            let sense = match (ans.direction, ans.value) {
                (Some(rbkin_core::exercise::Direction::Sign), w) if w > 0.0 => " (CCW)",
                (Some(rbkin_core::exercise::Direction::Sign), w) if w < 0.0 => " (CW)",
                _ => "",
            };
            out!("  {:<12} {:<10} {value}{sense}   [{}]", ans.name, ans.label, ans.path);
        }
        return ExitCode::SUCCESS;
    }
    let mut all: Vec<Feedback> = Vec::new();
    for c in &a.check {
        let Some((name, answer)) = c.split_once('=') else {
            eprintln!("rbkin: --check expects NAME=ANSWER, not `{c}`");
            return ExitCode::from(2);
        };
        if v.answer(name.trim()).is_none() {
            let names: Vec<&str> = v.answers.iter().map(|x| x.name.as_str()).collect();
            eprintln!("rbkin: --check {c}: nothing is asked as `{}`; the exercise asks {}", name.trim(), names.join(", "));
            return ExitCode::from(2);
        }
        let f = if a.reveal { rbkin_core::exercise::reveal(&v, name.trim(), answer) } else { check_answer(&v, name.trim(), answer) };
        all.push(f);
    }
    if a.json {
        out!("{}", serde_json::to_string_pretty(&all).unwrap_or_default());
    } else {
        for f in &all {
            let mark = if f.correct {
                "right"
            } else if f.valid {
                "wrong"
            } else {
                "not an answer"
            };
            out!("{}: {mark}: {}", f.asked, f.message);
            for n in &f.notes {
                out!("  note: {n}");
            }
            if let (false, Some(e)) = (f.correct, f.expected) {
                out!("  expected: {e}");
            }
        }
    }
    if all.iter().all(|f| f.valid) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    }
}
