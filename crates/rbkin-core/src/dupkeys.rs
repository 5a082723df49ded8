//! Finds duplicate keys in JSON objects, which `serde_json::Value` would silently merge
//! (a scene with two points named "B" must be an error, not the last one winning).

use crate::error::Problem;
use serde::de::{DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::fmt;

struct Walk<'a> {
    path: String,
    out: &'a mut Vec<Problem>,
}

impl<'de> DeserializeSeed<'de> for Walk<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Walk<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_bool<E>(self, _: bool) -> Result<(), E> { Ok(()) }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> { Ok(()) }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> { Ok(()) }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> { Ok(()) }
    fn visit_str<E>(self, _: &str) -> Result<(), E> { Ok(()) }
    fn visit_unit<E>(self) -> Result<(), E> { Ok(()) }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut i = 0;
        loop {
            let path = format!("{}[{}]", self.path, i);
            if seq.next_element_seed(Walk { path, out: self.out })?.is_none() {
                return Ok(());
            }
            i += 1;
        }
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let mut seen = std::collections::HashSet::new();
        while let Some(k) = map.next_key::<String>()? {
            let path = crate::scene::child(&self.path, &k);
            if !seen.insert(k.clone()) {
                self.out.push(Problem { path: path.clone(), message: format!("duplicate key `{k}`") });
                map.next_value::<IgnoredAny>()?;
            } else {
                map.next_value_seed(Walk { path, out: self.out })?;
            }
        }
        Ok(())
    }
}

/// Duplicate keys of `text`, with their JSON paths. Syntax errors are left to the parser.
pub fn duplicate_keys(text: &str) -> Vec<Problem> {
    let mut out = Vec::new();
    let mut de = serde_json::Deserializer::from_str(text);
    let _ = Walk { path: "$".into(), out: &mut out }.deserialize(&mut de);
    out
}
