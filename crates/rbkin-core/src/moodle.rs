//! A numbered set of exercise variants as a Moodle XML quiz: one numerical question per
//! variant and asked quantity (two, x and y, for an answer given as components), each with
//! the variant's given text, what is asked and in which convention, the expected value as
//! the core computed it, its tolerance and the units it may be answered in.
//!
//! Moodle XML is Moodle's openly documented question format
//! (<https://docs.moodle.org/en/Moodle_XML_format>), which most learning-management systems
//! import. A numerical question's `<answer>` is the value in the first unit of `<units>`
//! (here the SI unit), with an absolute `<tolerance>`; each further unit's `<multiplier>` is
//! what a value in the first unit is multiplied by to be in it (cm/s: 100). KaTeX between
//! `$…$` in the given text becomes `\(…\)`, which Moodle's MathJax filter typesets.

use crate::exercise::{unit, Answer, Direction, Variant};

/// `s` with `&`, `<`, `>` and `"` escaped for XML text and attributes.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// `$…$` as `\(…\)` and `$$…$$` as `\[…\]` (Moodle's MathJax delimiters).
fn math(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(k) = rest.find('$') {
        out.push_str(&rest[..k]);
        let display = rest[k..].starts_with("$$");
        let open = if display { 2 } else { 1 };
        let body = &rest[k + open..];
        let close = if display { body.find("$$") } else { body.find('$') };
        match close {
            Some(e) => {
                let (l, r) = if display { ("\\[", "\\]") } else { ("\\(", "\\)") };
                out.push_str(l);
                out.push_str(&body[..e]);
                out.push_str(r);
                rest = &body[e + open..];
            }
            None => {
                out.push_str(&rest[k..]);
                rest = "";
            }
        }
    }
    out.push_str(rest);
    out
}

/// A number as Moodle reads it: the shortest text that gives back the same f64.
fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x}")
}

/// The questions of one answer: (name suffix, what is asked, value, tolerance).
fn parts(a: &Answer) -> Vec<(String, String, f64, f64)> {
    let tol = |v: f64| (a.relative * v.abs()).max(a.absolute);
    match (a.vector, a.direction) {
        (Some([x, y]), _) => {
            let t = (a.relative * a.value).max(a.absolute);
            vec![
                (format!("{} (x)", a.label), format!("the x component of {} (x to the right)", a.label), x, t),
                (format!("{} (y)", a.label), format!("the y component of {} (y up)", a.label), y, t),
            ]
        }
        (None, Some(Direction::Sign)) => {
            vec![(a.label.clone(), format!("{}, as a signed number: counter-clockwise positive, clockwise negative", a.label), a.value, tol(a.value))]
        }
        _ => vec![(a.label.clone(), format!("{}: {}", a.label, a.convention), a.value, tol(a.value))],
    }
}

/// The `<units>` of an answer: its SI unit first (multiplier 1), then the others it may be
/// given in, each with the factor from SI to it.
fn units(a: &Answer) -> String {
    let mut out = String::from("    <units>\n");
    for u in &a.units {
        let Some((_, f)) = unit(u) else { continue };
        out.push_str(&format!("      <unit><multiplier>{}</multiplier><unit_name>{}</unit_name></unit>\n", num(1.0 / f), esc(u)));
    }
    out.push_str("    </units>\n");
    out
}

/// The Moodle XML quiz of `variants` (of one family), in a category named after `title`.
pub fn quiz(title: &str, variants: &[Variant]) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<quiz>\n");
    out.push_str(&format!(
        "  <question type=\"category\">\n    <category><text>$course$/top/rbkin/{}</text></category>\n  </question>\n",
        esc(&title.replace('/', "-"))
    ));
    for v in variants {
        for a in &v.answers {
            let si = a.units.first().cloned().unwrap_or_else(|| a.unit.clone());
            for (name, asked, value, tolerance) in parts(a) {
                let others = if a.units.len() > 1 { format!(" (or {})", a.units[1..].join(", ")) } else { String::new() };
                let text = format!(
                    "<p>{}</p><p>Find {}. Give it in {}{}.</p><p><small>rbkin variant {} of “{}”.</small></p>",
                    esc(&math(&v.given)),
                    esc(&asked),
                    esc(&si),
                    esc(&others),
                    v.seed,
                    esc(&v.title),
                );
                out.push_str("  <question type=\"numerical\">\n");
                out.push_str(&format!("    <name><text>{} — variant {} — {}</text></name>\n", esc(&v.title), v.seed, esc(&name)));
                out.push_str(&format!("    <questiontext format=\"html\"><text>{}</text></questiontext>\n", esc(&text)));
                out.push_str(&format!(
                    "    <generalfeedback format=\"html\"><text>{}</text></generalfeedback>\n",
                    esc(&format!("<p>{} = {}</p>", a.label, a.text))
                ));
                out.push_str("    <defaultgrade>1</defaultgrade>\n    <penalty>0.3333333</penalty>\n    <hidden>0</hidden>\n");
                out.push_str(&format!(
                    "    <answer fraction=\"100\" format=\"moodle_auto_format\"><text>{}</text><tolerance>{}</tolerance><feedback format=\"html\"><text></text></feedback></answer>\n",
                    num(value),
                    num(tolerance)
                ));
                out.push_str(&units(a));
                out.push_str("    <unitgradingtype>1</unitgradingtype>\n    <unitpenalty>0.1</unitpenalty>\n    <showunits>0</showunits>\n    <unitsleft>0</unitsleft>\n");
                out.push_str("  </question>\n");
            }
        }
    }
    out.push_str("</quiz>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn math_delimiters_become_mathjax_ones() {
        assert_eq!(math("a $x^2$ and $$y$$ and $5"), "a \\(x^2\\) and \\[y\\] and $5");
        assert_eq!(esc("a < b & \"c\""), "a &lt; b &amp; &quot;c&quot;");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(0.1), "0.1");
    }
}
