//! The panic router: a panic (a bug) is shown in the widget whose code was running and
//! logged to the console; the other widgets of the page keep working. Every entry point of a
//! widget holds a [`Running`] guard while it runs.

use std::cell::RefCell;
use web_sys::HtmlElement;

thread_local! {
    /// The message boxes of the widgets whose code is running now (innermost last): where the
    /// panic hook writes. The only state shared between widgets.
    static RUNNING: RefCell<Vec<HtmlElement>> = const { RefCell::new(Vec::new()) };
}

/// Marks a widget's code as running for the panic hook while it lives.
pub(crate) struct Running;

impl Running {
    pub(crate) fn enter(msg: &HtmlElement) -> Running {
        install_panic_hook();
        RUNNING.with(|r| r.borrow_mut().push(msg.clone()));
        Running
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        RUNNING.with(|r| {
            r.borrow_mut().pop();
        });
    }
}

fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            // The message, then where, if the build kept panic locations (the release
            // bundles do not: www/.cargo/config.toml).
            let p = info.payload();
            let what = p.downcast_ref::<&str>().copied().or_else(|| p.downcast_ref::<String>().map(String::as_str)).unwrap_or("a panic");
            let text = match info.location() {
                Some(l) if l.line() > 0 => format!("rbkin: internal error: {what} (at {}:{})", l.file(), l.line()),
                _ => format!("rbkin: internal error: {what}"),
            };
            web_sys::console::error_1(&text.clone().into());
            RUNNING.with(|r| {
                if let Ok(r) = r.try_borrow() {
                    if let Some(el) = r.last() {
                        show(el, &text, true);
                    }
                }
            });
        }));
    });
}

/// Shows `text` in a widget's message box (hidden when empty); `fatal` marks a broken widget.
pub(crate) fn show(el: &HtmlElement, text: &str, fatal: bool) {
    el.set_text_content(Some(text));
    let st = el.style();
    let _ = st.set_property("display", if text.is_empty() { "none" } else { "block" });
    let _ = st.set_property("background", if fatal { "rgba(255,235,235,0.95)" } else { "rgba(255,248,225,0.95)" });
    let _ = el.set_attribute("data-fatal", if fatal { "1" } else { "0" });
}
