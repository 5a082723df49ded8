//! Points given by a dimension instead of coordinates: `{ "from": "A", "length": 15,
//! "angle": 270 }` is at from + length (cos angle, sin angle), world axes, in the file's
//! units ([`crate::spec::DimensionSpec`]). The loader places them on the JSON value, before
//! the file is read into the spec's types, so everything after it sees coordinates (and the
//! widget bundles carry no second set of serde readers for points).
//!
//! Placed in passes until nothing changes (at most [`MAX`] dimensions, so the passes stay
//! cheap and nothing recurses); what is left is a problem at the point's JSON path: a
//! malformed dimension, a negative length, an unknown `from`, or a chain that comes back to
//! itself.

use crate::error::Problem;
use crate::scene::child;
use serde_json::{Map, Value};

/// Most points given by a dimension in one scene.
pub const MAX: usize = 4096;

/// The points table of owner `o` (0: the ground, k: body k − 1) of a scene value.
fn table(v: &Value, o: usize) -> Option<&Map<String, Value>> {
    let owner = if o == 0 { v.get("ground") } else { v.get("bodies").and_then(|b| b.get(o - 1)) };
    owner.and_then(|x| x.get("points")).and_then(Value::as_object)
}

/// The checked fields of a dimension: (from, length, angle), or None.
fn fields(d: &Map<String, Value>) -> Option<(&str, f64, f64)> {
    let ok = d.len() == 3 && d.get("length").and_then(Value::as_f64).is_some_and(|l| l >= 0.0);
    let f = (d.get("from")?.as_str()?, d.get("length")?.as_f64()?, d.get("angle")?.as_f64()?);
    ok.then_some(f)
}

/// A copy of the scene with every dimension replaced by its coordinates, or `None` when the
/// scene has none (nothing is copied). A point that cannot be placed is reported and
/// becomes [0, 0].
pub(crate) fn resolve(scene: &Map<String, Value>, problems: &mut Vec<Problem>) -> Option<Value> {
    let objects = |t: Option<&Value>| t.and_then(|x| x.get("points")).and_then(Value::as_object).map_or(0, |t| t.values().filter(|p| p.is_object()).count());
    let bodies = scene.get("bodies").and_then(Value::as_array);
    let count = objects(scene.get("ground")) + bodies.map_or(0, |b| b.iter().map(|b| objects(Some(b))).sum());
    if count == 0 {
        return None;
    }
    let owners = 1 + bodies.map_or(0, Vec::len);
    let mut out = Value::Object(scene.clone());
    if count > MAX {
        problems.push(Problem { path: "$".into(), message: format!("more than {MAX} points given by dimensions") });
        return None;
    }
    let deg = scene.get("units").and_then(|u| u.get("angle")).and_then(Value::as_str) == Some("deg");
    let name_of =
        |v: &Value, o: usize| if o == 0 { Some("ground".to_string()) } else { v["bodies"][o - 1].get("name").and_then(Value::as_str).map(str::to_string) };
    // The owner of `from` ("A": this owner; "body.A": that body, the first of the name).
    let target = |v: &Value, o: usize, from: &str| -> Option<(usize, String)> {
        match from.split_once('.') {
            None => Some((o, from.to_string())),
            Some((b, p)) => (0..owners).find(|&k| name_of(v, k).as_deref() == Some(b)).map(|k| (k, p.to_string())),
        }
    };
    loop {
        let mut placed: Vec<(usize, String, [f64; 2])> = Vec::new();
        for o in 0..owners {
            let Some(t) = table(&out, o) else { continue };
            for (name, p) in t {
                let Some((from, length, angle)) = p.as_object().and_then(fields) else { continue };
                let Some((k, pn)) = target(&out, o, from) else { continue };
                let Some([x, y]) = table(&out, k).and_then(|t| t.get(&pn)).and_then(Value::as_array).map(Vec::as_slice) else { continue };
                let (Some(x), Some(y)) = (x.as_f64(), y.as_f64()) else { continue };
                // Whole multiples of 90° are exact (cos 90° is 0, not 6e-17).
                let q = angle.rem_euclid(360.0) / 90.0;
                let (c, s) = if deg && q.fract() == 0.0 {
                    [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][q as usize % 4]
                } else {
                    let r = if deg { angle.to_radians() } else { angle };
                    (r.cos(), r.sin())
                };
                placed.push((o, name.clone(), [x + length * c, y + length * s]));
            }
        }
        if placed.is_empty() {
            break;
        }
        for (o, name, [x, y]) in placed {
            let owner = if o == 0 { &mut out["ground"] } else { &mut out["bodies"][o - 1] };
            owner["points"][name.as_str()] = Value::from(vec![x, y]);
        }
    }
    // What is left could not be placed: say why, at its path.
    for o in 0..owners {
        let names: Vec<String> = table(&out, o).map(|t| t.iter().filter(|(_, p)| p.is_object()).map(|(n, _)| n.clone()).collect()).unwrap_or_default();
        let base = if o == 0 { "$.ground.points".to_string() } else { format!("$.bodies[{}].points", o - 1) };
        for name in names {
            let path = child(&base, &name);
            let owner = if o == 0 { &mut out["ground"] } else { &mut out["bodies"][o - 1] };
            let p = std::mem::replace(&mut owner["points"][name.as_str()], Value::from(vec![0.0, 0.0]));
            let message = match p.as_object().and_then(fields) {
                None => "a dimension is { \"from\": point, \"length\": number ≥ 0, \"angle\": number } and nothing else".to_string(),
                Some((from, ..)) => match target(&out, o, from).filter(|(k, pn)| table(&out, *k).is_some_and(|t| t.contains_key(pn))) {
                    None => format!("no point `{from}` to measure from (a point of the same body or the ground, or \"body.point\")"),
                    Some(_) => format!("`{name}` cannot be placed: its dimension from `{from}` comes back to itself (or to a point that cannot be placed)"),
                },
            };
            problems.push(Problem { path, message });
        }
    }
    Some(out)
}
