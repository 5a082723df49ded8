//! The options object of `new Widget(canvas, scene, options)`, as one typed struct: read
//! from the object's JSON with serde, so a wrong type or an unknown overlay is an error that
//! names the option, and the widget never looks keys up one by one.

use rbkin_core::overlay::Overlay;
use serde::Deserialize;
use std::collections::BTreeMap;

/// The widget's start-up options. Every field may be left out.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(default)]
pub struct WidgetOptions {
    /// Dark theme.
    pub dark: bool,
    /// Start playing once loaded.
    pub autoplay: bool,
    /// Scene seconds per second of play (default 1).
    pub speed: Option<f64>,
    /// Scene seconds per `step()` (default 1/30).
    pub step: Option<f64>,
    /// Start time, s.
    pub time: f64,
    /// Overlays switched on or off by name (or alias, [`Overlay::parse`]).
    #[serde(flatten)]
    pub overlays: BTreeMap<String, bool>,
}

impl WidgetOptions {
    /// Reads the options from the JSON of the options object (`null` or `undefined`: the
    /// defaults).
    pub fn from_json(text: &str) -> Result<WidgetOptions, String> {
        let t = text.trim();
        if t.is_empty() || t == "null" || t == "undefined" {
            return Ok(WidgetOptions::default());
        }
        let o: WidgetOptions = serde_json::from_str(t).map_err(|e| format!("widget options: {e}"))?;
        for (k, v) in [("speed", o.speed), ("step", o.step), ("time", Some(o.time))] {
            if v.is_some_and(|x| !x.is_finite() || (k != "time" && x <= 0.0)) {
                return Err(format!("widget options: `{k}` must be a {}number", if k == "time" { "" } else { "positive " }));
            }
        }
        o.overlay_switches()?;
        Ok(o)
    }

    /// The overlays to switch, resolved; an unknown name is an error that lists the known ones.
    pub fn overlay_switches(&self) -> Result<Vec<(Overlay, bool)>, String> {
        self.overlays
            .iter()
            .map(|(name, on)| {
                Overlay::parse(name).map(|o| (o, *on)).ok_or_else(|| {
                    let known: Vec<&str> = rbkin_core::overlay::OVERLAYS.iter().map(|o| o.name).collect();
                    format!("widget options: unknown option or overlay `{name}` (overlays: {})", known.join(", "))
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_read_typed_with_overlays_by_name_or_alias() {
        let o = WidgetOptions::from_json(r#"{ "dark": true, "time": 0.5, "velocity": true, "ic": true, "labels": false }"#).expect("valid");
        assert!(o.dark && !o.autoplay && o.time == 0.5 && o.speed.is_none());
        let mut sw = o.overlay_switches().expect("known");
        sw.sort_by_key(|s| s.0.name());
        assert_eq!(sw, vec![(Overlay::Centres, true), (Overlay::Labels, false), (Overlay::Velocity, true)]);
        assert_eq!(WidgetOptions::from_json("null").expect("defaults"), WidgetOptions::default());
        assert_eq!(WidgetOptions::from_json("").expect("defaults"), WidgetOptions::default());
    }

    #[test]
    fn a_bad_option_is_an_error_that_names_it() {
        let e = WidgetOptions::from_json(r#"{ "velocty": true }"#).expect_err("unknown");
        assert!(e.contains("`velocty`") && e.contains("velocity"), "{e}");
        let e = WidgetOptions::from_json(r#"{ "dark": "yes" }"#).expect_err("wrong type");
        assert!(e.starts_with("widget options:"), "{e}");
        let e = WidgetOptions::from_json(r#"{ "speed": -1 }"#).expect_err("negative");
        assert!(e.contains("`speed`"), "{e}");
    }
}
