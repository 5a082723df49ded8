//! The widget's overlays, defined once: each one's name, the aliases a page or an embed
//! may write, its chip text and description, and the kinds of highlighted vector
//! ([`crate::draw::DrawOptions::highlight`]) that need it switched on to be seen.
//!
//! The web crate switches overlays by these names ([`Overlay::parse`]); the pages read the
//! same table from `www/js/overlays.js`, which is generated from [`js_module`] (a test fails
//! while the committed file differs; `RBKIN_UPDATE=1 cargo test -p rbkin-core overlays_js`
//! rewrites it).

use crate::draw::DrawOptions;

/// One overlay of the widget.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Overlay {
    /// Velocity arrows of named points.
    Velocity,
    /// Acceleration arrows.
    Acceleration,
    /// Normal and tangential parts of relative accelerations.
    Components,
    /// Relative-velocity chains v_B = v_A + v_B/A.
    Relative,
    /// Each body's instantaneous centre with rays to its points.
    Centres,
    /// All instantaneous centres with Kennedy lines.
    Kennedy,
    /// ω and α arcs.
    Arcs,
    /// Point names.
    Labels,
    /// Acceleration poles, inflection circles and the centre's own acceleration.
    Poles,
    /// Paths of selected points (kept by the widget, not the draw list).
    Traces,
}

/// What the pages show of an overlay.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OverlayInfo {
    /// The overlay.
    pub overlay: Overlay,
    /// Its name in attributes, options and links.
    pub name: &'static str,
    /// Other names accepted for it.
    pub aliases: &'static [&'static str],
    /// Text of its toggle chip.
    pub short: &'static str,
    /// One-line description (the chip's tooltip).
    pub label: &'static str,
    /// Highlight kinds (`v:B`, `an:D/B`, …) drawn only while it is on.
    pub highlights: &'static [&'static str],
}

/// Every overlay, in the order of the widget's chips.
pub const OVERLAYS: [OverlayInfo; 10] = [
    OverlayInfo { overlay: Overlay::Velocity, name: "velocity", aliases: &["v"], short: "v", label: "Velocity vectors", highlights: &["v", "vrel"] },
    OverlayInfo {
        overlay: Overlay::Acceleration,
        name: "acceleration",
        aliases: &["a"],
        short: "a",
        label: "Acceleration vectors",
        highlights: &["a", "arel", "an", "at"],
    },
    OverlayInfo {
        overlay: Overlay::Components,
        name: "components",
        aliases: &[],
        short: "aₙ aₜ",
        label: "Normal and tangential parts of a_B/A",
        highlights: &["an", "at"],
    },
    OverlayInfo {
        overlay: Overlay::Relative,
        name: "relative",
        aliases: &[],
        short: "v_B/A",
        label: "Relative-velocity chains v_B = v_A + v_B/A",
        highlights: &["vrel"],
    },
    OverlayInfo {
        overlay: Overlay::Centres,
        name: "centres",
        aliases: &["ic", "centers"],
        short: "IC",
        label: "Each body's instantaneous centre with rays to its points",
        highlights: &["ic"],
    },
    OverlayInfo {
        overlay: Overlay::Kennedy,
        name: "kennedy",
        aliases: &[],
        short: "Kennedy",
        label: "All instantaneous centres with Kennedy lines",
        highlights: &[],
    },
    OverlayInfo { overlay: Overlay::Arcs, name: "arcs", aliases: &[], short: "ω α", label: "ω and α arcs", highlights: &["omega", "alpha"] },
    OverlayInfo {
        overlay: Overlay::Poles,
        name: "poles",
        aliases: &["pole", "inflection"],
        short: "a = 0",
        label: "Acceleration poles, inflection circles and the acceleration of each centre's material point",
        highlights: &[],
    },
    OverlayInfo { overlay: Overlay::Labels, name: "labels", aliases: &[], short: "Names", label: "Point names", highlights: &[] },
    OverlayInfo { overlay: Overlay::Traces, name: "traces", aliases: &[], short: "Trace", label: "Paths of selected points", highlights: &[] },
];

impl Overlay {
    /// The overlay called `name` or one of its aliases (case and surrounding space ignored).
    pub fn parse(name: &str) -> Option<Overlay> {
        let n = name.trim().to_ascii_lowercase();
        OVERLAYS.iter().find(|o| o.name == n || o.aliases.contains(&n.as_str())).map(|o| o.overlay)
    }

    /// Its entry of [`OVERLAYS`].
    pub fn info(self) -> &'static OverlayInfo {
        OVERLAYS.iter().find(|o| o.overlay == self).unwrap_or(&OVERLAYS[0])
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        self.info().name
    }
}

impl DrawOptions {
    /// The default options with every overlay of the draw list switched on.
    pub fn every_overlay() -> DrawOptions {
        let mut d = DrawOptions::default();
        for o in &OVERLAYS {
            if let Some(on) = d.overlay_mut(o.overlay) {
                *on = true;
            }
        }
        d
    }

    /// Whether overlay `o` is on in these options; `None` for [`Overlay::Traces`].
    pub fn overlay(&self, o: Overlay) -> Option<bool> {
        Some(match o {
            Overlay::Velocity => self.velocity,
            Overlay::Acceleration => self.acceleration,
            Overlay::Components => self.components,
            Overlay::Relative => self.relative,
            Overlay::Centres => self.centres,
            Overlay::Kennedy => self.kennedy,
            Overlay::Arcs => self.arcs,
            Overlay::Labels => self.labels,
            Overlay::Poles => self.poles,
            Overlay::Traces => return None,
        })
    }

    /// The switch of overlay `o` in these options; `None` for [`Overlay::Traces`], which the
    /// widget keeps (it records the paths).
    pub fn overlay_mut(&mut self, o: Overlay) -> Option<&mut bool> {
        Some(match o {
            Overlay::Velocity => &mut self.velocity,
            Overlay::Acceleration => &mut self.acceleration,
            Overlay::Components => &mut self.components,
            Overlay::Relative => &mut self.relative,
            Overlay::Centres => &mut self.centres,
            Overlay::Kennedy => &mut self.kennedy,
            Overlay::Arcs => &mut self.arcs,
            Overlay::Labels => &mut self.labels,
            Overlay::Poles => &mut self.poles,
            Overlay::Traces => return None,
        })
    }
}

/// The text of `www/js/overlays.js`: [`OVERLAYS`] as an ES module.
pub fn js_module() -> String {
    let list = |xs: &[&str]| format!("[{}]", xs.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", "));
    let mut s = String::from(
        "// Generated from crates/rbkin-core/src/overlay.rs (the one list of the widget's overlays);\n\
         // edit that file, then RBKIN_UPDATE=1 cargo test -p rbkin-core overlays_js.\n\
         // @ts-check\n\n\
         /** @typedef {{ name: string, aliases: string[], short: string, label: string, highlights: string[] }} OverlayInfo */\n\n\
         /** Every overlay of the widget, in the order of its chips. @type {readonly OverlayInfo[]} */\n\
         export const OVERLAYS = Object.freeze([\n",
    );
    for o in &OVERLAYS {
        s += &format!(
            "  {{ name: {:?}, aliases: {}, short: {:?}, label: {:?}, highlights: {} }},\n",
            o.name,
            list(o.aliases),
            o.short,
            o.label,
            list(o.highlights)
        );
    }
    s += "]);\n\n\
          /**\n * The overlay called `name` or one of its aliases (case and surrounding space ignored), or null.\n\
          \x20* @param {string} name\n * @returns {string | null}\n */\n\
          export function overlayName(name) {\n\
          \x20 const n = String(name).trim().toLowerCase();\n\
          \x20 const o = OVERLAYS.find((x) => x.name === n || x.aliases.includes(n));\n\
          \x20 return o ? o.name : null;\n\
          }\n";
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_aliases_are_unique_and_parse_to_their_overlay() {
        let mut seen = std::collections::BTreeSet::new();
        for o in &OVERLAYS {
            for n in std::iter::once(&o.name).chain(o.aliases) {
                assert!(seen.insert(*n), "{n} names two overlays");
                assert_eq!(Overlay::parse(n), Some(o.overlay));
                assert_eq!(Overlay::parse(&format!(" {} ", n.to_uppercase())), Some(o.overlay));
            }
            assert_eq!(o.overlay.name(), o.name);
        }
        assert_eq!(Overlay::parse("forces"), None);
    }

    #[test]
    fn every_overlay_but_traces_switches_its_own_draw_option() {
        for o in &OVERLAYS {
            let mut d = DrawOptions { labels: false, ..DrawOptions::default() };
            match d.overlay_mut(o.overlay) {
                Some(slot) => *slot = true,
                None => {
                    assert_eq!(o.overlay, Overlay::Traces);
                    continue;
                }
            }
            let on = [d.velocity, d.acceleration, d.components, d.relative, d.centres, d.kennedy, d.arcs, d.labels, d.poles];
            assert_eq!(on.iter().filter(|x| **x).count(), 1, "{} switches exactly one option", o.name);
            assert_eq!(d.overlay(o.overlay), Some(true));
            assert!(OVERLAYS.iter().filter(|x| x.overlay != o.overlay).all(|x| d.overlay(x.overlay) != Some(true)));
        }
    }

    #[test]
    fn overlays_js_is_current() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../www/js/overlays.js");
        let want = js_module();
        if std::env::var_os("RBKIN_UPDATE").is_some() {
            std::fs::write(path, &want).expect("write www/js/overlays.js");
        }
        let have = std::fs::read_to_string(path).unwrap_or_default();
        assert!(have == want, "www/js/overlays.js is out of date: run RBKIN_UPDATE=1 cargo test -p rbkin-core overlays_js");
    }
}
