//! Progress of the long commands (`simulate`, `sweep`, `solve`) and their Ctrl-C.
//!
//! The bar goes to stderr only when stderr is a terminal, and only once a run has taken
//! longer than about a second (`RBKIN_PROGRESS_DELAY_MS` changes the delay, for tests):
//! piped or redirected output never carries it. The first Ctrl-C asks the run to stop
//! (the command then writes what was computed so far and exits with 130); a second one
//! ends the process at once.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The exit code of a run stopped by Ctrl-C (128 + SIGINT, as shells report it).
pub const INTERRUPTED: u8 = 130;

static STOP: AtomicBool = AtomicBool::new(false);

/// Catches Ctrl-C from now on: the first sets [`stop_requested`], a second exits.
pub fn catch_ctrl_c() {
    // An error means a handler is already installed: it is this one.
    let _ = ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            std::process::exit(i32::from(INTERRUPTED));
        }
    });
}

/// True once Ctrl-C has been pressed.
pub fn stop_requested() -> bool {
    STOP.load(Ordering::SeqCst)
}

/// A bar (or, without a length, a counter) that appears after the delay.
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    delay: Duration,
    terminal: bool,
    shown: AtomicBool,
}

impl Progress {
    /// A bar of `len` steps (`None`: a counter), labelled `what`; `unit` names the steps
    /// (`%`: the bar shows a percentage instead of counts).
    pub fn new(what: &str, len: Option<u64>, unit: &str) -> Progress {
        let bar = ProgressBar::with_draw_target(len, ProgressDrawTarget::hidden());
        let template = match len {
            Some(_) if unit == "%" => format!("{{spinner}} {what} [{{bar:32}}] {{percent}}% · {{elapsed}} (eta {{eta}}){{msg}}"),
            Some(_) => format!("{{spinner}} {what} [{{bar:32}}] {{pos}}/{{len}} {unit} · {{elapsed}} (eta {{eta}}){{msg}}"),
            None => format!("{{spinner}} {what}: {{pos}} {unit} · {{elapsed}}{{msg}}"),
        };
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style.progress_chars("=> "));
        }
        let delay = std::env::var("RBKIN_PROGRESS_DELAY_MS").ok().and_then(|v| v.parse().ok()).map(Duration::from_millis).unwrap_or(Duration::from_secs(1));
        Progress { bar, start: Instant::now(), delay, terminal: std::io::stderr().is_terminal(), shown: AtomicBool::new(false) }
    }

    /// Moves the bar to `pos` (showing it once the delay has passed); false once Ctrl-C
    /// has been pressed.
    pub fn update(&self, pos: u64) -> bool {
        if self.terminal && !self.shown.load(Ordering::Relaxed) && self.start.elapsed() >= self.delay && !self.shown.swap(true, Ordering::SeqCst) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.bar.enable_steady_tick(Duration::from_millis(200));
        }
        self.bar.set_position(pos);
        !stop_requested()
    }

    /// A note after the counts (e.g. the time reached).
    pub fn message(&self, msg: String) {
        self.bar.set_message(msg);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
