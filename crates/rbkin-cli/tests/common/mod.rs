//! What the command-line tests share: running the binary, reading its output and exit code,
//! and writing scene files for it.
#![allow(dead_code)]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `rbkin` with `args`.
pub fn rbkin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rbkin")).args(args).output().expect("rbkin runs")
}

/// The exit code.
pub fn code(o: &Output) -> i32 {
    o.status.code().expect("exited, not killed")
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Never a panic, whatever the input.
pub fn no_panic(o: &Output) {
    assert_ne!(o.status.code(), Some(101), "rbkin panicked:\n{}", stderr(o));
    assert!(!stderr(o).contains("panicked"), "rbkin panicked:\n{}", stderr(o));
}

/// Writes `v` as `<name>.json` in the folder `dir` of this test build's temporary directory.
pub fn scene_file_in(dir: &str, name: &str, v: &Value) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(format!("{name}.json"));
    std::fs::write(&p, serde_json::to_string_pretty(v).expect("JSON")).expect("write scene");
    p
}

/// A path as the `&str` an argument needs.
pub fn path_str(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}
