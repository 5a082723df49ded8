//! Scene text to a JSON value in one pass, reporting duplicate keys, which
//! `serde_json::Value` would silently merge (a scene with two points named "B" must be an
//! error, not the last one winning).

use crate::error::Problem;
use serde::de::{DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};
use std::fmt;

/// Reads one value at `path`; duplicate keys below it go to `out` (the first of each
/// duplicate is kept).
struct Read<'a> {
    path: String,
    out: &'a mut Vec<Problem>,
}

impl<'de> DeserializeSeed<'de> for Read<'_> {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Read<'_> {
    type Value = Value;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_bool<E>(self, b: bool) -> Result<Value, E> {
        Ok(Value::Bool(b))
    }
    fn visit_i64<E>(self, i: i64) -> Result<Value, E> {
        Ok(Value::Number(i.into()))
    }
    fn visit_u64<E>(self, u: u64) -> Result<Value, E> {
        Ok(Value::Number(u.into()))
    }
    fn visit_f64<E>(self, x: f64) -> Result<Value, E> {
        // The parser gives finite numbers only (1e400 is its own error).
        Ok(Number::from_f64(x).map_or(Value::Null, Value::Number))
    }
    fn visit_str<E>(self, s: &str) -> Result<Value, E> {
        Ok(Value::String(s.to_string()))
    }
    fn visit_string<E>(self, s: String) -> Result<Value, E> {
        Ok(Value::String(s))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        loop {
            let path = format!("{}[{}]", self.path, items.len());
            match seq.next_element_seed(Read { path, out: self.out })? {
                Some(v) => items.push(v),
                None => return Ok(Value::Array(items)),
            }
        }
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut object = Map::new();
        while let Some(k) = map.next_key::<String>()? {
            let path = crate::scene::child(&self.path, &k);
            if object.contains_key(&k) {
                self.out.push(Problem { path, message: format!("duplicate key `{k}`") });
                map.next_value::<IgnoredAny>()?;
            } else {
                let v = map.next_value_seed(Read { path, out: self.out })?;
                object.insert(k, v);
            }
        }
        Ok(Value::Object(object))
    }
}

/// The JSON value of `text`, or its syntax error; and its duplicate keys with their JSON
/// paths (those found before a syntax error too).
pub fn parse(text: &str) -> (Result<Value, serde_json::Error>, Vec<Problem>) {
    let mut out = Vec::new();
    let mut de = serde_json::Deserializer::from_str(text);
    let value = Read { path: "$".into(), out: &mut out }.deserialize(&mut de).and_then(|v| de.end().map(|_| v));
    (value, out)
}
