//! Scene enums written as JSON objects with a `"type"` member (`{"type": "pin", "a": …}`),
//! read without serde's buffering of internally tagged enums.
//!
//! serde's derive reads an internally tagged enum by first copying the object into its
//! private `Content` tree, because the tag may come after the fields, and then reads the
//! variant from that copy. Two things follow:
//! - `serde_path_to_error` cannot see into the copy, so an error anywhere inside the
//!   object was reported at the object (`$.joints[2]` for a bad `$.joints[2].wheel.radius`),
//!   and the loader had to guess the field;
//! - every variant's reader is compiled a second time for the copy, which is most of what
//!   scene reading adds to the browser bundle.
//!
//! [`tagged_enum!`] declares such an enum once. The enum keeps serde's `Serialize` (and
//! the JSON Schema) with `tag = "type"`; reading goes through a private struct per variant,
//! with the variant's own fields and attributes, derived by serde with
//! `deny_unknown_fields`: the object is read as a JSON value, its `type` picks the variant,
//! and the rest is read as that variant's struct through `serde_path_to_error`. An error
//! inside carries its path within the object to the caller, marked as described at
//! [`nested`], and [`crate::scene`] joins it to the object's own path.

use serde::de::{Error, Unexpected};
use serde_json::Value;

/// Starts and ends the inner path at the head of an error message made by [`nested`].
pub(crate) const MARK: char = '\u{1}';

/// Splits a message made by [`nested`] into its inner path and the message itself.
pub(crate) fn split_marked(message: &str) -> (Option<&str>, &str) {
    match message.strip_prefix(MARK).and_then(|r| r.split_once(MARK)) {
        Some((path, rest)) => (Some(path), rest),
        None => (None, message),
    }
}

/// `inner` appended to `outer`, JSON-path style (`outer.inner` or `outer[0]`); "" and "."
/// (`serde_path_to_error`'s empty path) are empty on either side.
pub(crate) fn join(outer: &str, inner: &str) -> String {
    let empty = |p: &str| p.is_empty() || p == ".";
    match (empty(outer), empty(inner)) {
        (true, true) => String::new(),
        (false, true) => outer.to_string(),
        (true, false) => inner.to_string(),
        (false, false) if inner.starts_with('[') => format!("{outer}{inner}"),
        (false, false) => format!("{outer}.{inner}"),
    }
}

/// An error at `path` inside the object being read: the message of `e`, headed by the
/// path between two [`MARK`]s (joined with any path an inner object already gave it).
pub(crate) fn nested<E: Error>(path: &str, e: impl std::fmt::Display) -> E {
    let text = e.to_string();
    let (inner, message) = split_marked(&text);
    let path = join(path, inner.unwrap_or(""));
    if path.is_empty() {
        E::custom(message)
    } else {
        E::custom(format_args!("{MARK}{path}{MARK}{message}"))
    }
}

/// What serde calls the kind of a JSON value in "invalid type" messages.
pub(crate) fn unexpected(v: &Value) -> Unexpected<'_> {
    match v {
        Value::Null => Unexpected::Unit,
        Value::Bool(b) => Unexpected::Bool(*b),
        Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
            (Some(u), _, _) => Unexpected::Unsigned(u),
            (_, Some(i), _) => Unexpected::Signed(i),
            (_, _, Some(f)) => Unexpected::Float(f),
            _ => Unexpected::Other("number"),
        },
        Value::String(s) => Unexpected::Str(s),
        Value::Array(_) => Unexpected::Seq,
        Value::Object(_) => Unexpected::Map,
    }
}

/// Reads the object `value` as `T` (a variant's struct), with errors marked by their path.
pub(crate) fn read<T: serde::de::DeserializeOwned, E: Error>(value: &Value) -> Result<T, E> {
    serde_path_to_error::deserialize::<_, T>(value).map_err(|e| {
        let path = e.path().to_string();
        nested(&path, e.into_inner())
    })
}

/// Reads a tagged object: its `type` member (as `T`, the enum of variant names) and the
/// object without it.
pub(crate) fn split_tag<'de, T: serde::de::DeserializeOwned, D: serde::Deserializer<'de>>(d: D) -> Result<(T, Value), D::Error> {
    let mut value = <Value as serde::Deserialize>::deserialize(d)?;
    let Some(object) = value.as_object_mut() else {
        return Err(D::Error::invalid_type(unexpected(&value), &"an object with a \"type\""));
    };
    let Some(tag) = object.remove("type") else { return Err(D::Error::missing_field("type")) };
    let tag = T::deserialize(&tag).map_err(|e| nested::<D::Error>("type", e))?;
    Ok((tag, value))
}

/// Declares an enum that is written as an object with a `"type"` member naming the
/// variant in snake_case (see the module documentation). Variants are unit variants or
/// have named fields; attributes on the enum, the variants and the fields are kept, and
/// those on variants and fields also apply to reading.
macro_rules! tagged_enum {
    (
        $(#[$enum_meta:meta])*
        pub enum $name:ident {
            $(
                $(#[$variant_meta:meta])*
                $variant:ident $({
                    $(
                        $(#[$field_meta:meta])*
                        $field:ident : $field_ty:ty
                    ),* $(,)?
                })?
            ),* $(,)?
        }
    ) => {
        $(#[$enum_meta])*
        #[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
        pub enum $name {
            $(
                $(#[$variant_meta])*
                $variant $({
                    $(
                        $(#[$field_meta])*
                        $field: $field_ty
                    ),*
                })?
            ),*
        }

        const _: () = {
            /// The variant names.
            #[derive(serde::Deserialize)]
            #[serde(rename_all = "snake_case")]
            enum Tag {
                $($variant),*
            }

            /// One struct per variant, read from the object without its `type`.
            #[allow(non_camel_case_types, dead_code)]
            mod variants {
                #[allow(unused_imports)]
                use super::*;
                $(
                    $(#[$variant_meta])*
                    #[derive(serde::Deserialize)]
                    #[serde(deny_unknown_fields)]
                    pub(super) struct $variant {
                        $($(
                            $(#[$field_meta])*
                            pub(super) $field: $field_ty
                        ),*)?
                    }
                )*
            }

            impl<'de> serde::Deserialize<'de> for $name {
                fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                    let (tag, rest) = $crate::tagged::split_tag::<Tag, D>(d)?;
                    Ok(match tag {
                        $(
                            Tag::$variant => {
                                #[allow(unused_variables)]
                                let v: variants::$variant = $crate::tagged::read::<_, D::Error>(&rest)?;
                                $name::$variant $({ $($field: v.$field),* })?
                            }
                        )*
                    })
                }
            }
        };
    };
}
