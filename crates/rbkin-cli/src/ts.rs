//! TypeScript declarations from the JSON Schemas of rbkin's output (`rbkin schema
//! --typescript`), for the pages' JSDoc type checking (`www/js/types/report.d.ts`).
//!
//! It reads the subset of JSON Schema that schemars writes for the report's types:
//! objects with `properties` and `required` (an interface per definition), maps
//! (`additionalProperties`), arrays (`items`; `prefixItems` and arrays of fixed length as
//! tuples), `oneOf` / `anyOf` (unions), `enum` and `const` (literal types), `$ref` to
//! `#/$defs/…`, and `type` lists (`["array", "null"]`). Descriptions become doc comments.
//! Anything else is an error in the output (`unknown`) that the declarations' test shows.

use serde_json::{Map, Value};
use std::collections::BTreeMap;

/// Declarations of every root schema (named by its `title`) and every definition of
/// `schemas`, in name order; a definition shared by several schemas is written once.
pub fn declarations(schemas: &[&Value]) -> String {
    let mut defs: BTreeMap<String, Value> = BTreeMap::new();
    for s in schemas {
        if let Some(d) = s.get("$defs").and_then(Value::as_object) {
            for (k, v) in d {
                defs.insert(k.clone(), v.clone());
            }
        }
        if let Some(title) = s.get("title").and_then(Value::as_str) {
            let mut root = s.as_object().cloned().unwrap_or_default();
            root.remove("$defs");
            root.remove("$schema");
            root.remove("title");
            defs.insert(title.to_string(), Value::Object(root));
        }
    }
    let mut out = String::from(
        "// TypeScript declarations of the JSON that rbkin writes: the report (`rbkin analyze --json`,\n\
         // analyze() and a widget's report()), the run (`rbkin simulate --json`, simulate()), the\n\
         // cycle (`rbkin cycle --json`, cycle()), the equilibria (`rbkin equilibrium --json`,\n\
         // equilibrium()) and the modes (`rbkin modes --json`, modes()). Generated from\n\
         // schema/report.schema.json, schema/simulation.schema.json, schema/cycle.schema.json and\n\
         // the schemas of rbkin_core::statics by\n\
         // `rbkin schema --typescript > www/js/types/report.d.ts`; do not edit.\n",
    );
    for (name, schema) in &defs {
        out.push('\n');
        doc(&mut out, schema, "");
        match schema.get("properties") {
            Some(Value::Object(props)) if schema.get("type") == Some(&Value::from("object")) => {
                out.push_str(&format!("export interface {name} "));
                object(&mut out, props, schema, "");
                out.push('\n');
            }
            _ => {
                out.push_str(&format!("export type {name} = "));
                ty(&mut out, schema, "");
                out.push_str(";\n");
            }
        }
    }
    out
}

/// A doc comment of the schema's description, at indentation `ind`.
fn doc(out: &mut String, schema: &Value, ind: &str) {
    let Some(d) = schema.get("description").and_then(Value::as_str) else { return };
    let d = d.replace("*/", "*\\/");
    let lines: Vec<&str> = d.lines().collect();
    if lines.len() == 1 {
        out.push_str(&format!("{ind}/** {} */\n", lines[0]));
    } else {
        out.push_str(&format!("{ind}/**\n"));
        for l in lines {
            out.push_str(&format!("{ind} * {l}\n").replace(" \n", "\n"));
        }
        out.push_str(&format!("{ind} */\n"));
    }
}

/// `{ … }` of an object's properties (required ones without `?`).
fn object(out: &mut String, props: &Map<String, Value>, schema: &Value, ind: &str) {
    let required: Vec<&str> = schema.get("required").and_then(Value::as_array).map(|r| r.iter().filter_map(Value::as_str).collect()).unwrap_or_default();
    let inner = format!("{ind}  ");
    out.push_str("{\n");
    for (k, v) in props {
        doc(out, v, &inner);
        let key = if k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') && !k.starts_with(|c: char| c.is_ascii_digit()) {
            k.clone()
        } else {
            Value::from(k.as_str()).to_string()
        };
        let opt = if required.contains(&k.as_str()) { "" } else { "?" };
        out.push_str(&format!("{inner}{key}{opt}: "));
        ty(out, v, &inner);
        out.push_str(";\n");
    }
    out.push_str(ind);
    out.push('}');
}

/// The type of `schema`.
/// True when `t` is a union at its top level (`A | B`, not `[A | B]` or `{ a: A | B }`), so
/// that an array of it needs parentheses: `(A | B)[]`.
fn top_level_union(t: &str) -> bool {
    let mut depth = 0i32;
    for c in t.chars() {
        match c {
            '[' | '{' | '(' | '<' => depth += 1,
            ']' | '}' | ')' | '>' => depth -= 1,
            '|' if depth == 0 => return true,
            _ => {}
        }
    }
    false
}

fn ty(out: &mut String, schema: &Value, ind: &str) {
    let Some(s) = schema.as_object() else {
        out.push_str(if schema == &Value::Bool(true) { "unknown" } else { "never" });
        return;
    };
    if let Some(r) = s.get("$ref").and_then(Value::as_str) {
        out.push_str(r.rsplit('/').next().unwrap_or("unknown"));
        return;
    }
    if let Some(c) = s.get("const") {
        out.push_str(&c.to_string());
        return;
    }
    if let Some(Value::Array(e)) = s.get("enum") {
        union(out, e.iter().map(|v| v.to_string()).collect());
        return;
    }
    for key in ["oneOf", "anyOf"] {
        if let Some(Value::Array(alts)) = s.get(key) {
            let parts = alts
                .iter()
                .map(|a| {
                    let mut t = String::new();
                    ty(&mut t, a, ind);
                    t
                })
                .collect();
            union(out, parts);
            return;
        }
    }
    match s.get("type") {
        Some(Value::String(t)) => one(out, t, s, ind),
        Some(Value::Array(ts)) => {
            let parts = ts
                .iter()
                .filter_map(Value::as_str)
                .map(|t| {
                    let mut x = String::new();
                    one(&mut x, t, s, ind);
                    x
                })
                .collect();
            union(out, parts);
        }
        _ => out.push_str("unknown"),
    }
}

/// `a | b | c`.
fn union(out: &mut String, parts: Vec<String>) {
    let mut first = true;
    for p in parts {
        if !first {
            out.push_str(" | ");
        }
        first = false;
        out.push_str(&p);
    }
}

/// The type of `s` read as JSON type `t`.
fn one(out: &mut String, t: &str, s: &Map<String, Value>, ind: &str) {
    match t {
        "number" | "integer" => out.push_str("number"),
        "string" => out.push_str("string"),
        "boolean" => out.push_str("boolean"),
        "null" => out.push_str("null"),
        "array" => {
            if let Some(Value::Array(items)) = s.get("prefixItems") {
                out.push('[');
                for (k, it) in items.iter().enumerate() {
                    if k > 0 {
                        out.push_str(", ");
                    }
                    ty(out, it, ind);
                }
                out.push(']');
                return;
            }
            let item = s.get("items").cloned().unwrap_or(Value::Bool(true));
            let (lo, hi) = (s.get("minItems").and_then(Value::as_u64), s.get("maxItems").and_then(Value::as_u64));
            match (lo, hi) {
                (Some(a), Some(b)) if a == b && a <= 4 => {
                    out.push('[');
                    for k in 0..a {
                        if k > 0 {
                            out.push_str(", ");
                        }
                        ty(out, &item, ind);
                    }
                    out.push(']');
                }
                _ => {
                    let mut t = String::new();
                    ty(&mut t, &item, ind);
                    if top_level_union(&t) {
                        out.push_str(&format!("({t})[]"));
                    } else {
                        out.push_str(&format!("{t}[]"));
                    }
                }
            }
        }
        "object" => match (s.get("properties"), s.get("additionalProperties")) {
            (Some(Value::Object(p)), _) => object(out, p, &Value::Object(s.clone()), ind),
            (None, Some(v)) if v.is_object() => {
                out.push_str("{ [key: string]: ");
                ty(out, v, ind);
                out.push_str(" }");
            }
            _ => out.push_str("{ [key: string]: unknown }"),
        },
        _ => out.push_str("unknown"),
    }
}

#[cfg(test)]
mod tests {
    use super::declarations;
    use serde_json::json;

    #[test]
    fn objects_maps_tuples_unions_and_literals() {
        let s = json!({
            "title": "Root",
            "type": "object",
            "description": "The root.",
            "properties": {
                "a": { "type": "array", "items": { "type": "number" }, "minItems": 2, "maxItems": 2 },
                "b": { "type": ["array", "null"], "items": { "type": "number" } },
                "m": { "type": "object", "additionalProperties": { "$ref": "#/$defs/K" } },
                "p": { "type": "array", "items": { "type": "array", "prefixItems": [{ "type": "string" }, { "type": "number" }] } },
                "k": { "type": "string", "enum": ["x", "y"] },
                "o": { "anyOf": [{ "$ref": "#/$defs/K" }, { "type": "null" }] }
            },
            "required": ["a", "b", "m", "p", "k"],
            "$defs": { "K": { "oneOf": [{ "type": "string", "const": "u" }, { "type": "object", "properties": { "type": { "const": "v" } }, "required": ["type"] }] } }
        });
        let d = declarations(&[&s]);
        assert!(d.contains("export type K = \"u\" | {\n  type: \"v\";\n};"), "{d}");
        assert!(d.contains("/** The root. */\nexport interface Root {"), "{d}");
        for line in [
            "  a: [number, number];",
            "  b: number[] | null;",
            "  m: { [key: string]: K };",
            "  p: [string, number][];",
            "  k: \"x\" | \"y\";",
            "  o?: K | null;",
        ] {
            assert!(d.contains(line), "{line} not in\n{d}");
        }
        assert!(!d.contains("unknown"), "{d}");
    }
}
