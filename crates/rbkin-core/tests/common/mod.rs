//! Shared by the fuzz and regression tests: finding non-finite numbers in anything that
//! serializes (a report, a state).
//!
//! serde_json writes a NaN or an infinity as `null`, which cannot be told from an `Option`
//! that is `None`; so instead of looking at the JSON, [`non_finite`] serializes the value
//! into a serializer that records the path of every non-finite `f32`/`f64` it is given.

#![allow(dead_code)]

use serde::ser::{self, Serialize, Serializer};
use std::fmt;

#[derive(Debug)]
pub struct Error(String);

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

impl ser::Error for Error {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Error(msg.to_string())
    }
}

/// The JSON-like paths (`$.bodies.crank.alpha`, `$.ics[2].check`) of every non-finite
/// number in `v`, with its value.
pub fn non_finite<T: Serialize + ?Sized>(v: &T) -> Vec<String> {
    let mut out = Vec::new();
    if let Err(e) = v.serialize(Walk { path: "$".into(), out: &mut out }) {
        out.push(format!("does not serialize: {e}"));
    }
    out
}

struct Walk<'a> {
    path: String,
    out: &'a mut Vec<String>,
}

impl Walk<'_> {
    fn float(self, x: f64) -> Result<(), Error> {
        if !x.is_finite() {
            self.out.push(format!("{} = {x}", self.path));
        }
        Ok(())
    }
}

/// A compound value being walked: its path, the next index, and for maps the pending key.
pub struct Compound<'a> {
    path: String,
    out: &'a mut Vec<String>,
    index: usize,
    key: String,
}

impl<'a> Compound<'a> {
    fn new(w: Walk<'a>) -> Self {
        Compound { path: w.path, out: w.out, index: 0, key: String::new() }
    }

    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        let path = format!("{}[{}]", self.path, self.index);
        self.index += 1;
        v.serialize(Walk { path, out: &mut *self.out })
    }

    fn field<T: Serialize + ?Sized>(&mut self, key: &str, v: &T) -> Result<(), Error> {
        let path = format!("{}.{key}", self.path);
        v.serialize(Walk { path, out: &mut *self.out })
    }
}

macro_rules! ignore {
    ($($name:ident: $t:ty),*) => {
        $(fn $name(self, _: $t) -> Result<(), Error> { Ok(()) })*
    };
}

impl<'a> Serializer for Walk<'a> {
    type Ok = ();
    type Error = Error;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_char: char,
        serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> Result<(), Error> {
        self.float(v as f64)
    }
    fn serialize_f64(self, v: f64) -> Result<(), Error> {
        self.float(v)
    }
    fn serialize_none(self) -> Result<(), Error> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), Error> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Error> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Error> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Error> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> Result<(), Error> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(self, _: &'static str, _: u32, variant: &'static str, v: &T) -> Result<(), Error> {
        let path = format!("{}.{variant}", self.path);
        v.serialize(Walk { path, out: self.out })
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Error> {
        Ok(Compound::new(self))
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Error> {
        Ok(Compound::new(self))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Error> {
        Ok(Compound::new(self))
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, variant: &'static str, _: usize) -> Result<Compound<'a>, Error> {
        let path = format!("{}.{variant}", self.path);
        Ok(Compound::new(Walk { path, out: self.out }))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Error> {
        Ok(Compound::new(self))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Error> {
        Ok(Compound::new(self))
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, variant: &'static str, _: usize) -> Result<Compound<'a>, Error> {
        let path = format!("{}.{variant}", self.path);
        Ok(Compound::new(Walk { path, out: self.out }))
    }
}

impl ser::SerializeSeq for Compound<'_> {
    type Ok = ();
    type Error = Error;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        self.element(v)
    }
    fn end(self) -> Result<(), Error> {
        Ok(())
    }
}

impl ser::SerializeTuple for Compound<'_> {
    type Ok = ();
    type Error = Error;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        self.element(v)
    }
    fn end(self) -> Result<(), Error> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Compound<'_> {
    type Ok = ();
    type Error = Error;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        self.element(v)
    }
    fn end(self) -> Result<(), Error> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Compound<'_> {
    type Ok = ();
    type Error = Error;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        self.element(v)
    }
    fn end(self) -> Result<(), Error> {
        Ok(())
    }
}

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Error;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), Error> {
        self.key = match serde_json::to_value(k) {
            Ok(serde_json::Value::String(s)) => s,
            Ok(other) => other.to_string(),
            Err(_) => "?".into(),
        };
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        let key = std::mem::take(&mut self.key);
        self.field(&key, v)
    }
    fn end(self) -> Result<(), Error> {
        Ok(())
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = Error;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), Error> {
        self.field(key, v)
    }
    fn end(self) -> Result<(), Error> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = Error;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), Error> {
        self.field(key, v)
    }
    fn end(self) -> Result<(), Error> {
        Ok(())
    }
}

/// The non-finite numbers of a state (time, coordinates and their derivatives).
pub fn non_finite_state(s: &rbkin_core::State) -> Vec<String> {
    let mut out = Vec::new();
    if !s.t.is_finite() {
        out.push(format!("t = {}", s.t));
    }
    for (name, v) in [("q", &s.q), ("qd", &s.qd), ("qdd", &s.qdd)] {
        for (k, x) in v.iter().enumerate() {
            if !x.is_finite() {
                out.push(format!("{name}[{k}] = {x}"));
            }
        }
    }
    out
}

#[test]
fn the_checker_finds_non_finite_numbers_and_only_those() {
    #[derive(serde::Serialize)]
    struct R {
        a: f64,
        b: Option<f64>,
        c: Option<f64>,
        d: Vec<[f64; 2]>,
        e: std::collections::BTreeMap<String, f64>,
    }
    let r = R {
        a: 1.0,
        b: None,
        c: Some(f64::INFINITY),
        d: vec![[0.0, 1.0], [f64::NAN, 2.0]],
        e: [("x".to_string(), f64::NEG_INFINITY), ("y".to_string(), 3.0)].into_iter().collect(),
    };
    assert_eq!(non_finite(&r), ["$.c = inf", "$.d[1][0] = NaN", "$.e.x = -inf"]);
}
