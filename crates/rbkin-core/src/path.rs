//! Paths to the scalars of a report: how events, `rbkin solve`, `rbkin sweep` and exercises
//! name "the quantity" they watch, in the words of the report's own JSON.
//!
//! A path is the report JSON's keys joined by `/` (a leading `/` is optional, `~1` stands for
//! `/` and `~0` for `~` inside a key, as in JSON Pointer). Three conveniences on top of a
//! plain pointer:
//!
//! - an element of an array of records may be named instead of numbered: by its `name`,
//!   `joint` or `driver` field, or, for the instantaneous centres, by its two bodies
//!   `A,B` (either order);
//! - a component of a 2-vector is `x` or `y` (or `0`, `1`);
//! - a vector may end the path with `norm` (its length) or `angle` (its direction, rad from x).
//!
//! Examples: `bodies/BC/omega`, `points/BC.C/velocity/x`, `points/AB.B/acceleration/norm`,
//! `kinetics/reactions/B/force/y`, `kinetics/energy/kinetic`, `ics/AB,CD/position/x`.

use serde_json::Value;

/// A path that does not name a number of the report.
#[derive(Clone, Debug, PartialEq, thiserror::Error, serde::Serialize)]
#[error("report path `{path}`: {message}")]
pub struct PathError {
    /// The path as given.
    pub path: String,
    /// What is wrong, naming the first segment that does not fit.
    pub message: String,
}

/// The segments of `path`, unescaped.
fn segments(path: &str) -> Vec<String> {
    let p = path.strip_prefix('/').unwrap_or(path);
    if p.is_empty() {
        return Vec::new();
    }
    p.split('/').map(|s| s.replace("~1", "/").replace("~0", "~")).collect()
}

/// The element of array `items` that segment `seg` names, by index or by name.
fn element<'a>(items: &'a [Value], seg: &str) -> Option<&'a Value> {
    if let Ok(i) = seg.parse::<usize>() {
        return items.get(i);
    }
    let pair: Vec<&str> = seg.split(',').collect();
    items.iter().find(|v| {
        ["name", "joint", "driver"].iter().any(|k| v.get(*k).and_then(Value::as_str) == Some(seg))
            || (pair.len() == 2
                && v.get("bodies").and_then(Value::as_array).is_some_and(|b| {
                    let b: Vec<&str> = b.iter().filter_map(Value::as_str).collect();
                    b == [pair[0], pair[1]] || b == [pair[1], pair[0]]
                }))
    })
}

/// The names an array's elements can be addressed by, for messages.
fn element_names(items: &[Value]) -> Vec<String> {
    items
        .iter()
        .enumerate()
        .map(|(i, v)| {
            for k in ["name", "joint", "driver"] {
                if let Some(s) = v.get(k).and_then(Value::as_str) {
                    return s.to_string();
                }
            }
            if let Some(b) = v.get("bodies").and_then(Value::as_array) {
                let b: Vec<&str> = b.iter().filter_map(Value::as_str).collect();
                return b.join(",");
            }
            i.to_string()
        })
        .collect()
}

/// Two numbers, if `v` is a 2-vector.
fn vector(v: &Value) -> Option<[f64; 2]> {
    match v.as_array().map(Vec::as_slice) {
        Some([a, b]) => Some([a.as_f64()?, b.as_f64()?]),
        _ => None,
    }
}

/// The number at `path` in the JSON `report` (a serialized [`crate::Report`], or any JSON of
/// the same shape, such as a simulation's final report).
pub fn value(report: &Value, path: &str) -> Result<f64, PathError> {
    let fail = |message: String| PathError { path: path.to_string(), message };
    let segs = segments(path);
    if segs.is_empty() {
        return Err(fail("the path is empty; name a number of the report, e.g. `bodies/AB/omega`".into()));
    }
    let mut at = report;
    let mut walked = String::new();
    for (k, seg) in segs.iter().enumerate() {
        let last = k + 1 == segs.len();
        let here = if walked.is_empty() { "the report".to_string() } else { format!("`{walked}`") };
        let next = match at {
            Value::Object(m) => m.get(seg.as_str()).ok_or_else(|| {
                let keys: Vec<&str> = m.keys().map(String::as_str).collect();
                fail(format!("{here} has no `{seg}`; it has {}", list(&keys)))
            })?,
            Value::Array(items) => {
                if let Some(v) = vector(at) {
                    let x = match seg.as_str() {
                        "x" | "0" => v[0],
                        "y" | "1" => v[1],
                        "norm" => v[0].hypot(v[1]),
                        "angle" => v[1].atan2(v[0]),
                        _ => return Err(fail(format!("{here} is a vector: follow it with x, y, norm or angle, not `{seg}`"))),
                    };
                    if !last {
                        return Err(fail(format!("`{walked}/{seg}` is a number; nothing can follow it")));
                    }
                    return Ok(x);
                }
                element(items, seg).ok_or_else(|| {
                    let names = element_names(items);
                    let names: Vec<&str> = names.iter().map(String::as_str).collect();
                    fail(format!("{here} has no element `{seg}`; its elements are {}", list(&names)))
                })?
            }
            Value::Null => return Err(fail(format!("{here} is null at this instant (not defined here)"))),
            _ => return Err(fail(format!("{here} is a number or a word; nothing can follow it"))),
        };
        if !walked.is_empty() {
            walked.push('/');
        }
        walked.push_str(seg);
        at = next;
    }
    match at {
        Value::Number(n) => n.as_f64().ok_or_else(|| fail("not a finite number".into())),
        Value::Null => Err(fail(format!("`{walked}` is null at this instant (not defined here)"))),
        Value::Array(_) if vector(at).is_some() => Err(fail(format!("`{walked}` is a vector: add /x, /y, /norm or /angle"))),
        Value::Bool(_) | Value::String(_) => Err(fail(format!("`{walked}` is not a number"))),
        _ => Err(fail(format!("`{walked}` is not a number but a record or list; go one step further"))),
    }
}

/// The report as a JSON value, through its text: the same serializer as every JSON the
/// report is written as (the command line's, the browser's), so the browser bundles carry
/// one serialization of the report, not a second one into `serde_json::Value`.
pub fn report_json(report: &crate::Report) -> Result<Value, serde_json::Error> {
    serde_json::from_str(&serde_json::to_string(report)?)
}

/// The number at `path` in `report`.
pub fn report_value(report: &crate::Report, path: &str) -> Result<f64, PathError> {
    let v = report_json(report).map_err(|e| PathError { path: path.to_string(), message: e.to_string() })?;
    value(&v, path)
}

/// Every path to a number in `report` (vectors listed once, as `…/x` and `…/y`), in report
/// order: the vocabulary of what can be watched, solved for or asked.
pub fn numbers(report: &Value) -> Vec<String> {
    fn walk(v: &Value, prefix: &str, out: &mut Vec<String>) {
        let join = |k: &str| if prefix.is_empty() { escape(k) } else { format!("{prefix}/{}", escape(k)) };
        match v {
            Value::Number(_) => out.push(prefix.to_string()),
            Value::Object(m) => m.iter().for_each(|(k, v)| walk(v, &join(k), out)),
            Value::Array(items) => {
                if vector(v).is_some() {
                    out.push(join("x"));
                    out.push(join("y"));
                } else {
                    let names = element_names(items);
                    let unique = names.iter().collect::<std::collections::HashSet<_>>().len() == names.len();
                    for (i, item) in items.iter().enumerate() {
                        let key = if unique { names[i].clone() } else { i.to_string() };
                        walk(item, &join(&key), out);
                    }
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(report, "", &mut out);
    out
}

fn escape(k: &str) -> String {
    k.replace('~', "~0").replace('/', "~1")
}

fn list(names: &[&str]) -> String {
    match names.len() {
        0 => "nothing".into(),
        n if n <= 12 => names.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", "),
        n => format!("{} … ({n} in all)", names[..12].iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn sample() -> Value {
        json!({
            "t": 0.5,
            "bodies": { "AB": { "omega": 2.0, "ic": null, "velocity": [3.0, 4.0] } },
            "points": { "AB.B": { "velocity": [3.0, -4.0] } },
            "ics": [ { "bodies": ["AB", "ground"], "position": [1.0, 2.0] } ],
            "kinetics": { "reactions": [ { "joint": "A", "force": [5.0, 6.0] }, { "joint": "B/2", "force": [7.0, 8.0] } ] }
        })
    }

    #[test]
    fn paths_reach_numbers_by_key_name_and_component() {
        let r = sample();
        assert_eq!(value(&r, "t").expect("a value"), 0.5);
        assert_eq!(value(&r, "/bodies/AB/omega").expect("a value"), 2.0);
        assert_eq!(value(&r, "bodies/AB/velocity/norm").expect("a value"), 5.0);
        assert_eq!(value(&r, "points/AB.B/velocity/y").expect("a value"), -4.0);
        assert_eq!(value(&r, "points/AB.B/velocity/1").expect("a value"), -4.0);
        assert!((value(&r, "points/AB.B/velocity/angle").expect("a value") - (-4f64).atan2(3.0)).abs() < 1e-15);
        assert_eq!(value(&r, "ics/ground,AB/position/x").expect("a value"), 1.0);
        assert_eq!(value(&r, "kinetics/reactions/A/force/y").expect("a value"), 6.0);
        assert_eq!(value(&r, "kinetics/reactions/1/force/x").expect("a value"), 7.0);
        assert_eq!(value(&r, "kinetics/reactions/B~12/force/x").expect("a value"), 7.0);
    }

    #[test]
    fn a_wrong_path_says_where_it_stops_fitting() {
        let r = sample();
        let e = value(&r, "bodies/CD/omega").expect_err("an error");
        assert!(e.message.contains("`bodies` has no `CD`") && e.message.contains("`AB`"), "{e}");
        let e = value(&r, "bodies/AB/velocity").expect_err("an error");
        assert!(e.message.contains("vector"), "{e}");
        let e = value(&r, "bodies/AB/ic").expect_err("an error");
        assert!(e.message.contains("null"), "{e}");
        let e = value(&r, "kinetics/reactions/C/force/x").expect_err("an error");
        assert!(e.message.contains("`A`") && e.message.contains("`B/2`"), "{e}");
        let e = value(&r, "bodies/AB/omega/x").expect_err("an error");
        assert!(e.message.contains("nothing can follow"), "{e}");
        assert!(value(&r, "").is_err());
    }

    #[test]
    fn every_listed_path_reads_back() {
        let r = sample();
        let all = numbers(&r);
        assert!(all.contains(&"kinetics/reactions/B~12/force/y".to_string()), "{all:?}");
        assert!(all.contains(&"ics/AB,ground/position/x".to_string()), "{all:?}");
        for p in &all {
            value(&r, p).unwrap_or_else(|e| panic!("{e}"));
        }
        assert_eq!(all.len(), 12);
    }
}
