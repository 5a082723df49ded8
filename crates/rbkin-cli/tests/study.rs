//! `rbkin solve`, `rbkin sweep` and the progress and Ctrl-C of the long commands, run as a
//! user runs them: answers against closed forms, output formats, exit codes (0 success,
//! 2 bad input, 3 no root, 130 interrupted).

use rbkin_fixtures::double_pulley;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const G: f64 = 9.81;

mod common;
use common::{code, rbkin, stderr, stdout};

fn scene_file(name: &str, v: &Value) -> PathBuf {
    common::scene_file_in("rbkin-cli-study-tests", name, v)
}

fn s(p: &Path) -> &str {
    common::path_str(p)
}

/// A uniform bar, 3 kg and 1 m, pinned at its end O at the origin and drawn horizontal, in
/// degrees: `/bodies/0/points/E/angle` is its release angle β from the horizontal.
fn released_bar() -> Value {
    json!({
        "format": "rbkin-scene", "version": 1,
        "units": { "angle": "deg" },
        "gravity": [0, -G],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bar", "points": { "O": [0, 0], "E": [1, 0] }, "mass_properties": { "type": "rod", "mass": 3, "length": 1 } }],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }],
        "duration": 100000
    })
}

/// Released from rest at β: I_O α = −m g (L/2) cos β, I_O = m L²/3, and the pin force on the
/// bar is m α k × r_G + (0, m g): R_y = m g (1 − (3/4) cos² β).
fn reaction_y(beta_deg: f64) -> f64 {
    let c = beta_deg.to_radians().cos();
    3.0 * G * (1.0 - 0.75 * c * c)
}

/// Crank 0.1 m at 60° from the bore at 4 rad/s, rod 0.3 m, piston on the x axis;
/// `/bodies/0/points/A/norm` is the crank length.
fn slider_crank() -> Value {
    let (r, l, th) = (0.1f64, 0.3f64, std::f64::consts::PI / 3.0);
    let a = [r * th.cos(), r * th.sin()];
    let b = [r * th.cos() + (l * l - r * r * th.sin().powi(2)).sqrt(), 0.0];
    json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] }, "lines": { "bore": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [
            { "name": "crank", "points": { "O": [0, 0], "A": a } },
            { "name": "rod", "points": { "A": a, "B": b } },
            { "name": "piston", "points": { "B": b } }
        ],
        "joints": [
            { "type": "pin", "name": "O", "a": "ground.O", "b": "crank.O" },
            { "type": "pin", "name": "A", "a": "crank.A", "b": "rod.A" },
            { "type": "pin", "name": "B", "a": "rod.B", "b": "piston.B" },
            { "type": "slider", "name": "bore", "point": "piston.B", "line": "ground.bore" }
        ],
        "drivers": [{ "name": "crank", "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": 4 } }]
    })
}

/// ẋ_B = −r ω sin θ − r² ω sin θ cos θ / √(l² − r² sin² θ).
fn piston_v(r: f64) -> f64 {
    let (l, th, w) = (0.3f64, std::f64::consts::PI / 3.0, 4.0);
    -r * w * th.sin() - r * r * w * th.sin() * th.cos() / (l * l - r * r * th.sin().powi(2)).sqrt()
}

#[test]
fn solve_finds_the_release_angle_of_a_given_pin_reaction() {
    let f = scene_file("bar", &released_bar());
    // R_y = 0.6 m g ⇔ cos² β = 0.4/0.75.
    let beta = -(8.0f64 / 15.0).sqrt().acos().to_degrees();
    let target = format!("kinetics/reactions/O/force/y={}", 0.6 * 3.0 * G);
    let o = rbkin(&["solve", s(&f), "--vary", "/bodies/0/points/E/angle", "--in", "-89,-1", "--target", &target, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let x = v["value"].as_f64().expect("value");
    assert!((x - beta).abs() < 1e-8, "β = {x}° (closed form {beta}°)");
    assert_eq!(v["vary"], "/bodies/0/points/E/angle");
    assert_eq!(v["at"], json!({ "time": 0.0 }));
    let n = v["evaluations"].as_u64().expect("count");
    assert!(n <= 30 && v["history"].as_array().map(Vec::len) == Some(n as usize), "{v}");
    // The text form names the parameter, the answer and the count.
    let o = rbkin(&["solve", s(&f), "--vary", "/bodies/0/points/E/angle", "--in", "-89,-1", "--target", &target]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let t = stdout(&o);
    assert!(t.contains("/bodies/0/points/E/angle = -43.08872313") && t.contains("evaluations"), "{t}");
}

#[test]
fn solve_finds_the_crank_length_of_a_given_piston_speed() {
    let f = scene_file("crank", &slider_crank());
    let (mut a, mut b) = (0.05, 0.2);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if piston_v(m) + 0.6 > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    let o = rbkin(&["solve", s(&f), "--vary", "/bodies/0/points/A/norm", "--in", "0.05,0.5", "--target", "points/piston.B/velocity/x=-0.6", "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let r = v["value"].as_f64().expect("value");
    assert!((r - a).abs() < 1e-9, "r = {r} (closed form {a})");
    // The range reaches past where the rod can reach: those evaluations are listed, failed.
    let failed: Vec<&Value> = v["history"].as_array().expect("history").iter().filter(|e| e["quantity"].is_null()).collect();
    assert!(!failed.is_empty() && failed.iter().all(|e| e["error"].as_str().is_some_and(|m| m.contains("assembled"))), "{failed:?}");
}

#[test]
fn sweep_writes_csv_and_json_with_the_rows_that_fail() {
    let f = scene_file("crank-sweep", &slider_crank());
    let args = ["sweep", s(&f), "--vary", "/bodies/0/points/A/norm", "--from", "0.05", "--to", "0.5", "--steps", "9", "--report", "points/piston.B/velocity/x"];
    let o = rbkin(&[&args[..], &["--csv"]].concat());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "/bodies/0/points/A/norm,points/piston.B/velocity/x,error");
    assert_eq!(lines.len(), 11, "{text}");
    for (i, line) in lines[1..].iter().enumerate() {
        let r = 0.05 + 0.05 * i as f64;
        let fields: Vec<&str> = line.splitn(3, ',').collect();
        assert!((fields[0].parse::<f64>().expect("value") - r).abs() < 1e-12, "{line}");
        if r * (std::f64::consts::PI / 3.0).sin() < 0.3 {
            let v: f64 = fields[1].parse().expect("a number");
            assert!((v - piston_v(r)).abs() < 1e-9, "{line} vs {}", piston_v(r));
            assert_eq!(fields[2], "", "{line}");
        } else {
            assert_eq!(fields[1], "", "{line}");
            assert!(fields[2].contains("cannot be assembled"), "{line}");
        }
    }
    let o = rbkin(&[&args[..], &["--json"]].concat());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["rows"].as_array().map(Vec::len), Some(10));
    assert_eq!(v["interrupted"], false);
    assert!(v["rows"][9]["quantities"][0].is_null() && v["rows"][9]["error"].is_string(), "{}", v["rows"][9]);
    // Two quantities, as a table.
    let o = rbkin(&[&args[..], &["--report", "points/piston.B/position/x"]].concat());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("points/piston.B/position/x"), "{}", stdout(&o));
}

#[test]
fn sweep_of_a_dynamic_scene_reads_at_a_time() {
    // The bar's release angle, read at release (t = 0): R_y = m g (1 − (3/4) cos² β).
    let f = scene_file("bar-sweep", &released_bar());
    let o = rbkin(&[
        "sweep",
        s(&f),
        "--vary",
        "/bodies/0/points/E/angle",
        "--from",
        "-90",
        "--to",
        "0",
        "--steps",
        "6",
        "--report",
        "kinetics/reactions/O/force/y",
        "--json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    for (i, row) in v["rows"].as_array().expect("rows").iter().enumerate() {
        let beta = -90.0 + 15.0 * i as f64;
        let y = row["quantities"][0].as_f64().expect("number");
        assert!((y - reaction_y(beta)).abs() < 1e-9, "{beta}°: {y} vs {}", reaction_y(beta));
    }
    // A double pulley (2.4 kg blocks on 0.12 m and 0.18 m drums) simulated to t = 0.5 s,
    // its mass varied: (I + m r_A² + m r_B²) α = m g (r_B − r_A), ω = −α t from rest.
    let f = scene_file("pulley", &double_pulley());
    let o = rbkin(&[
        "sweep",
        s(&f),
        "--vary",
        "/bodies/0/mass",
        "--from",
        "3",
        "--to",
        "9",
        "--steps",
        "2",
        "--report",
        "bodies/pulley/omega",
        "--t",
        "0.5",
        "--json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["at"], json!({ "time": 0.5 }));
    for row in v["rows"].as_array().expect("rows") {
        let mass = row["value"].as_f64().expect("value");
        let i = mass * 0.135 * 0.135;
        let want = -2.4 * G * 0.06 / (i + 2.4 * (0.0144 + 0.0324)) * 0.5;
        let w = row["quantities"][0].as_f64().expect("number");
        assert!((w - want).abs() < 1e-8 * want.abs(), "pulley mass {mass}: ω {w} vs {want}");
    }
}

#[test]
fn bad_requests_are_bad_input_and_no_root_is_unsolvable() {
    let f = scene_file("bar-bad", &released_bar());
    let solve = |vary: &str, range: &str, target: &str, extra: &[&str]| {
        rbkin(&[&["solve", s(&f), "--vary", vary, "--in", range, "--target", target][..], extra].concat())
    };
    let angle = "/bodies/0/points/E/angle";
    let cases: [(Output, &str); 7] = [
        (solve("/bodies/0", "-80,-10", "bodies/bar/alpha=1", &[]), "`/bodies/0` is an object"),
        (solve("/bodies/3/mass", "-80,-10", "bodies/bar/alpha=1", &[]), "`/bodies/3` does not exist: `/bodies` has 1 element"),
        (solve(angle, "-80,-10", "bodies/bar/beta=1", &[]), "has no `beta`"),
        (solve(angle, "-80", "bodies/bar/alpha=1", &[]), "--in expects A,B"),
        (solve(angle, "-80,-10", "bodies/bar/alpha", &[]), "--target expects PATH=VALUE"),
        (solve(angle, "5,5", "bodies/bar/alpha=1", &[]), "two different finite numbers"),
        (solve(angle, "-80,-10", "bodies/bar/alpha=1", &["--event", "nope"]), "unknown event `nope`"),
    ];
    for (o, want) in &cases {
        assert_eq!(code(o), 2, "{want}: {}", stderr(o));
        assert!(stderr(o).contains(want), "want {want:?} in {}", stderr(o));
    }
    // α = −(3g/2) cos β stays within [−14.7, 0] rad/s²: +1 is not bracketed.
    let o = solve(angle, "-80,-10", "bodies/bar/alpha=1", &[]);
    assert_eq!(code(&o), 3, "{}", stderr(&o));
    let e = stderr(&o);
    let at = |b: f64| format!("{:.10}", -1.5 * G * b.to_radians().cos());
    assert!(e.contains("does not cross 1 in [-80, -10]") && e.contains(&at(-80.0)[..8]) && e.contains(&at(-10.0)[..8]), "{e}");
    let o = rbkin(&["sweep", s(&f), "--vary", angle, "--from", "0", "--to", "1", "--steps", "0", "--report", "t"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let o = rbkin(&["sweep", s(&f), "--vary", angle, "--from", "0", "--to", "1", "--steps", "2", "--report", "bodies/nobody/omega"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("`bodies` has no `nobody`"), "{}", stderr(&o));
}

/// Runs rbkin with stdout and stderr piped, sends it SIGINT after `after`, and waits.
fn interrupted(args: &[&str], after: Duration) -> Output {
    let child = Command::new(env!("CARGO_BIN_EXE_rbkin")).args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("rbkin starts");
    std::thread::sleep(after);
    let pid = child.id().to_string();
    let sent = Command::new("kill").args(["-INT", &pid]).status();
    let out = child.wait_with_output().expect("rbkin ends");
    assert!(sent.is_ok_and(|s| s.success()), "kill -INT {pid} failed");
    out
}

#[test]
fn ctrl_c_stops_a_sweep_with_the_rows_done() {
    let f = scene_file("bar-long-sweep", &released_bar());
    // 401 rows, each a 200 s simulation: far longer than the wait.
    let o = interrupted(
        &[
            "sweep",
            s(&f),
            "--vary",
            "/bodies/0/points/E/angle",
            "--from",
            "-80",
            "--to",
            "-10",
            "--steps",
            "400",
            "--report",
            "bodies/bar/omega",
            "--t",
            "200",
            "--csv",
        ],
        Duration::from_millis(1500),
    );
    assert_eq!(code(&o), 130, "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted") && stderr(&o).contains("of 401 rows"), "{}", stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "/bodies/0/points/E/angle,bodies/bar/omega,error");
    assert!(lines.len() < 402, "{} rows", lines.len() - 1);
    for (i, line) in lines[1..].iter().enumerate() {
        let x: f64 = line.split(',').next().and_then(|v| v.parse().ok()).expect("a value");
        assert!((x - (-80.0 + 0.175 * i as f64)).abs() < 1e-9, "rows are the first ones, in order: {line}");
    }
}

#[test]
fn ctrl_c_stops_a_simulation_with_the_samples_so_far() {
    let f = scene_file("bar-long-run", &released_bar());
    let csv = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rbkin-cli-study-tests").join("long-run.csv");
    let _ = std::fs::remove_file(&csv);
    let o = interrupted(&["simulate", s(&f), "--until", "100000", "--every", "0.01", "--json", "--csv", s(&csv)], Duration::from_millis(1500));
    assert_eq!(code(&o), 130, "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted at t ="), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("the run so far, as JSON");
    let samples = v["samples"].as_array().expect("samples");
    let last = samples.last().and_then(|s| s["t"].as_f64()).expect("a sample");
    assert!(last > 0.0 && last < 100000.0, "t reached {last}");
    let rows = std::fs::read_to_string(&csv).expect("CSV written").lines().count();
    assert_eq!(rows, samples.len() + 1);
}

#[test]
fn progress_shows_on_a_terminal_only() {
    let f = scene_file("bar-progress", &released_bar());
    let bin = env!("CARGO_BIN_EXE_rbkin");
    let cmd = format!("{bin} sweep {} --vary /bodies/0/points/E/angle --from -80 --to -10 --steps 3 --report bodies/bar/omega --t 2", s(&f));
    // Piped: no bar, whatever the delay.
    let o = Command::new("sh").args(["-c", &cmd]).env("RBKIN_PROGRESS_DELAY_MS", "0").output().expect("sh runs");
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(stderr(&o), "");
    assert!(!stdout(&o).contains("rows"), "{}", stdout(&o));
    // On a terminal (script(1) gives the command one): the bar, then cleared.
    let o =
        Command::new("script").args(["-qec", &format!("{cmd} > /dev/null"), "/dev/null"]).env("RBKIN_PROGRESS_DELAY_MS", "0").output().expect("script(1) runs");
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let screen = stdout(&o);
    assert!(screen.contains("sweep [") && screen.contains("/4 rows"), "{screen:?}");
}
