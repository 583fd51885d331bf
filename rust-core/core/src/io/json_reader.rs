//! Reading the project's JSON documents (scene, motion database, manifest, policy, pure-RL
//! planner) by hand from a parsed `serde_json::Value`, instead of serde's derived `Deserialize`.
//!
//! Why: the derived deserialisers are generic over the deserializer, and each document's was
//! compiled once per serde_json reader it met (text and `Value`), with visitor machinery per
//! struct and field; they were the largest part of the WebAssembly module after the glTF
//! crate's (issue #7, docs/benchmarks.md). These readers are a few lines per type over one
//! shared set of helpers, and their messages name the field's full path
//! (`scene.obstacles[3].center: expected an array of 2 numbers, found a string`).
//!
//! Messages keep serde's wording where tests and users rely on it: ``missing field `k` ``,
//! ``unknown field `x`, expected one of ...``, ``unknown variant `cone`, expected one of ...``.

use std::collections::BTreeMap;

use glam::{Quat, Vec3};
use serde_json::{Map, Value};

use crate::io::json_path::JsonPath;
use crate::io::json_writer::JsonWriter;
use crate::Result;

/// A type read from a JSON value.
pub trait FromJson: Sized {
    /// Reads `value`, which sits at `at` in its document (for messages).
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self>;
}

/// Parses `text` as JSON; `what` names the document in the message (`motion database`).
pub fn parse_value(text: &str, what: &str) -> Result<Value> {
    serde_json::from_str(text).map_err(|e| {
        let hint = if e.is_eof() {
            " (the file looks truncated)"
        } else {
            ""
        };
        if what.is_empty() {
            crate::Error::new(format!("not valid JSON{hint}: {e}"))
        } else {
            crate::Error::new(format!("{what}: not valid JSON{hint}: {e}"))
        }
    })
}

/// What a JSON value is, for messages (`found a string`).
pub fn kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// A found value for a message: a scalar as its JSON text (`"other"`, `2`), a container by its
/// kind (`an array`). Not `Value`'s `Display`, which would bring serde_json's whole printer
/// into the page's module for a few messages.
pub fn shown(value: &Value) -> String {
    let mut w = JsonWriter::compact();
    match value {
        Value::String(s) => w.str(s),
        Value::Bool(b) => w.bool(*b),
        Value::Null => w.null(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => w.u64(u),
            (None, Some(i)) => w.i64(i),
            _ => w.f64(n.as_f64().unwrap_or(f64::NAN)),
        },
        Value::Array(_) | Value::Object(_) => return kind(value).to_string(),
    }
    w.finish()
}

/// The error for a value of the wrong kind: `expected a number, found a string`.
pub fn expected(value: &Value, at: &JsonPath, what: &str) -> crate::Error {
    at.error(format_args!("expected {what}, found {}", kind(value)))
}

/// The members of a JSON object being read.
#[derive(Debug, Clone, Copy)]
pub struct JsonObject<'a> {
    map: &'a Map<String, Value>,
    at: &'a JsonPath<'a>,
}

impl<'a> JsonObject<'a> {
    /// `value` as an object whose members may be any (unknown ones are ignored).
    pub fn new(value: &'a Value, at: &'a JsonPath<'a>) -> Result<Self> {
        match value {
            Value::Object(map) => Ok(JsonObject { map, at }),
            other => Err(expected(other, at, "an object")),
        }
    }

    /// `value` as an object with no members but `known` (serde's `deny_unknown_fields`).
    pub fn strict(value: &'a Value, at: &'a JsonPath<'a>, known: &[&str]) -> Result<Self> {
        let object = JsonObject::new(value, at)?;
        if let Some(key) = object.map.keys().find(|k| !known.contains(&k.as_str())) {
            let list = known
                .iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ");
            return Err(at.error(format_args!("unknown field `{key}`, expected one of {list}")));
        }
        Ok(object)
    }

    /// Where this object sits in its document.
    pub fn path(&self) -> &'a JsonPath<'a> {
        self.at
    }

    /// The raw member `key`, if present.
    pub fn get(&self, key: &str) -> Option<&'a Value> {
        self.map.get(key)
    }

    /// The member `key`, which must be present.
    pub fn field<T: FromJson>(&self, key: &str) -> Result<T> {
        match self.map.get(key) {
            Some(value) => T::from_json(value, &self.at.key(key)),
            None => Err(self.at.error(format_args!("missing field `{key}`"))),
        }
    }

    /// The member `key`, or `T::default()` when absent (serde's `#[serde(default)]`).
    pub fn field_or_default<T: FromJson + Default>(&self, key: &str) -> Result<T> {
        match self.map.get(key) {
            Some(value) => T::from_json(value, &self.at.key(key)),
            None => Ok(T::default()),
        }
    }

    /// The member `key`, or `default` when absent.
    pub fn field_or<T: FromJson>(&self, key: &str, default: T) -> Result<T> {
        match self.map.get(key) {
            Some(value) => T::from_json(value, &self.at.key(key)),
            None => Ok(default),
        }
    }
}

/// The variant of a unit enum written as one of `names` (snake_case); returns its index.
pub fn variant_index(value: &Value, at: &JsonPath, names: &[&str]) -> Result<usize> {
    let Value::String(text) = value else {
        return Err(expected(value, at, "a string"));
    };
    names.iter().position(|n| n == text).ok_or_else(|| {
        let list = names
            .iter()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ");
        at.error(format_args!("unknown variant `{text}`, expected one of {list}"))
    })
}

impl FromJson for f64 {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        value.as_f64().ok_or_else(|| expected(value, at, "a number"))
    }
}

impl FromJson for f32 {
    // As serde reads an `f32`: the number as `f64`, then rounded to `f32`.
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        Ok(f64::from_json(value, at)? as f32)
    }
}

impl FromJson for u64 {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        match value.as_u64() {
            Some(n) => Ok(n),
            None if value.is_number() => Err(at.error(format_args!(
                "expected a non-negative integer, found {}",
                shown(value)
            ))),
            None => Err(expected(value, at, "a non-negative integer")),
        }
    }
}

impl FromJson for u32 {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        let n = u64::from_json(value, at)?;
        u32::try_from(n).map_err(|_| at.error(format_args!("{n} is larger than {}", u32::MAX)))
    }
}

impl FromJson for usize {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        let n = u64::from_json(value, at)?;
        usize::try_from(n).map_err(|_| at.error(format_args!("{n} is larger than {}", usize::MAX)))
    }
}

impl FromJson for bool {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        value
            .as_bool()
            .ok_or_else(|| expected(value, at, "true or false"))
    }
}

impl FromJson for String {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        match value {
            Value::String(s) => Ok(s.clone()),
            other => Err(expected(other, at, "a string")),
        }
    }
}

impl FromJson for Value {
    fn from_json(value: &Value, _at: &JsonPath) -> Result<Self> {
        Ok(value.clone())
    }
}

/// `null` reads as `None` (as serde reads an `Option`).
impl<T: FromJson> FromJson for Option<T> {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        match value {
            Value::Null => Ok(None),
            other => T::from_json(other, at).map(Some),
        }
    }
}

/// The elements of `value`, which must be an array.
pub fn elements<'a>(value: &'a Value, at: &JsonPath) -> Result<&'a [Value]> {
    match value {
        Value::Array(items) => Ok(items),
        other => Err(expected(other, at, "an array")),
    }
}

impl<T: FromJson> FromJson for Vec<T> {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        let items = elements(value, at)?;
        let mut out = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            out.push(T::from_json(item, &at.index(i))?);
        }
        Ok(out)
    }
}

/// A fixed-size array of numbers, e.g. a point `[x, y]`.
fn numbers<const N: usize>(value: &Value, at: &JsonPath) -> Result<[f64; N]> {
    let items = elements(value, at)?;
    if items.len() != N {
        return Err(at.error(format_args!(
            "expected an array of {N} numbers, found {} elements",
            items.len()
        )));
    }
    let mut out = [0.0; N];
    for (i, item) in items.iter().enumerate() {
        out[i] = f64::from_json(item, &at.index(i))?;
    }
    Ok(out)
}

impl<const N: usize> FromJson for [f64; N] {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        numbers(value, at)
    }
}

impl FromJson for Vec3 {
    // glam writes a `Vec3` as `[x, y, z]`.
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        let [x, y, z] = numbers::<3>(value, at)?;
        Ok(Vec3::new(x as f32, y as f32, z as f32))
    }
}

impl FromJson for Quat {
    // glam writes a `Quat` as `[x, y, z, w]`; read back as it was written (not normalised).
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        let [x, y, z, w] = numbers::<4>(value, at)?;
        Ok(Quat::from_xyzw(x as f32, y as f32, z as f32, w as f32))
    }
}

impl<T: FromJson> FromJson for BTreeMap<String, T> {
    fn from_json(value: &Value, at: &JsonPath) -> Result<Self> {
        let Value::Object(map) = value else {
            return Err(expected(value, at, "an object"));
        };
        let mut out = BTreeMap::new();
        for (key, item) in map {
            out.insert(key.clone(), T::from_json(item, &at.key(key))?);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn read<T: FromJson>(text: &str) -> Result<T> {
        let value: Value = serde_json::from_str(text).unwrap();
        T::from_json(&value, &JsonPath::root("doc"))
    }

    fn message<T: FromJson + std::fmt::Debug>(text: &str) -> String {
        read::<T>(text).unwrap_err().message().to_string()
    }

    #[stride_test]
    fn numbers_read_as_serde_reads_them() {
        assert_eq!(read::<f64>("3").unwrap(), 3.0);
        assert_eq!(read::<f64>("-0.1").unwrap(), -0.1);
        assert_eq!(read::<f32>("0.1").unwrap(), 0.1f32);
        assert_eq!(read::<u64>("18446744073709551615").unwrap(), u64::MAX);
        assert_eq!(read::<u32>("7").unwrap(), 7);
        assert_eq!(read::<usize>("0").unwrap(), 0);
        assert_eq!(message::<f64>("\"x\""), "doc: expected a number, found a string");
        assert_eq!(
            message::<u32>("-1"),
            "doc: expected a non-negative integer, found -1"
        );
        assert_eq!(
            message::<u32>("1.5"),
            "doc: expected a non-negative integer, found 1.5"
        );
        assert_eq!(
            message::<u32>("4294967296"),
            "doc: 4294967296 is larger than 4294967295"
        );
        assert_eq!(
            message::<bool>("1"),
            "doc: expected true or false, found a number"
        );
    }

    #[stride_test]
    fn containers_name_the_element_at_fault() {
        assert_eq!(
            read::<Vec<[f64; 2]>>("[[1, 2], [3, 4]]").unwrap(),
            vec![[1.0, 2.0], [3.0, 4.0]]
        );
        assert_eq!(
            message::<Vec<[f64; 2]>>("[[1, 2], [3]]"),
            "doc[1]: expected an array of 2 numbers, found 1 elements"
        );
        assert_eq!(
            message::<Vec<[f64; 2]>>("[[1, null]]"),
            "doc[0][1]: expected a number, found null"
        );
        assert_eq!(read::<Option<f64>>("null").unwrap(), None);
        assert_eq!(read::<Option<f64>>("2").unwrap(), Some(2.0));
        let map = read::<BTreeMap<String, f64>>(r#"{"b": 2, "a": 1}"#).unwrap();
        assert_eq!(map.keys().collect::<Vec<_>>(), ["a", "b"]);
        assert_eq!(
            message::<BTreeMap<String, f64>>(r#"{"a": true}"#),
            "doc.a: expected a number, found a boolean"
        );
        assert_eq!(read::<Vec3>("[1, 2, 3]").unwrap(), Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(read::<Quat>("[0, 0, 0, 1]").unwrap(), Quat::IDENTITY);
        assert_eq!(
            message::<Quat>("[0, 0, 1]"),
            "doc: expected an array of 4 numbers, found 3 elements"
        );
    }

    #[stride_test]
    fn objects_name_missing_and_unknown_fields() {
        let value: Value = serde_json::from_str(r#"{"a": 1, "b": "x"}"#).unwrap();
        let root = JsonPath::root("doc");
        let object = JsonObject::strict(&value, &root, &["a", "b"]).unwrap();
        assert_eq!(object.field::<f64>("a").unwrap(), 1.0);
        assert_eq!(object.field::<String>("b").unwrap(), "x");
        assert_eq!(
            object.field::<f64>("c").unwrap_err().message(),
            "doc: missing field `c`"
        );
        assert_eq!(object.field_or_default::<f64>("c").unwrap(), 0.0);
        assert_eq!(object.field_or::<f64>("c", 2.5).unwrap(), 2.5);
        assert_eq!(
            object.field::<f64>("b").unwrap_err().message(),
            "doc.b: expected a number, found a string"
        );
        let e = JsonObject::strict(&value, &root, &["a"]).unwrap_err();
        assert_eq!(e.message(), "doc: unknown field `b`, expected one of `a`");
        assert!(
            JsonObject::new(&value, &root).is_ok(),
            "unknown fields are ignored unless strict"
        );
        let e = JsonObject::new(&Value::Bool(true), &root).unwrap_err();
        assert_eq!(e.message(), "doc: expected an object, found a boolean");
    }

    #[stride_test]
    fn variants_are_read_by_name() {
        let names = ["left_stance", "flight"];
        let root = JsonPath::root("doc");
        assert_eq!(variant_index(&Value::from("flight"), &root, &names).unwrap(), 1);
        let e = variant_index(&Value::from("hop"), &root, &names).unwrap_err();
        assert_eq!(
            e.message(),
            "doc: unknown variant `hop`, expected one of `left_stance`, `flight`"
        );
        let e = variant_index(&Value::from(1), &root, &names).unwrap_err();
        assert_eq!(e.message(), "doc: expected a string, found a number");
    }

    #[stride_test]
    fn bad_json_says_whether_it_looks_truncated() {
        let e = parse_value(r#"{"a": [1, 2"#, "policy").unwrap_err();
        assert!(
            e.message()
                .starts_with("policy: not valid JSON (the file looks truncated): "),
            "{}",
            e.message()
        );
        let e = parse_value("{]", "").unwrap_err();
        assert!(e.message().starts_with("not valid JSON: "), "{}", e.message());
    }
}
