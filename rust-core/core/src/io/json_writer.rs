//! Writing the project's JSON documents (scene, motion database, policy, pure-RL planner, the
//! page's reports) by hand, the counterpart of `io::json_reader`.
//!
//! Why not serde's derived `Serialize`: each document type's serializer was compiled once per
//! serde_json formatter it met (compact and pretty), with serde's generic sequence and map
//! machinery per field type; they, and serde_json's serializer and `Value` printer behind them,
//! were 8-10 KB of the page's gzipped WebAssembly module (issue #7, docs/benchmarks.md). A
//! writer with one non-generic method per JSON token is a fraction of that.
//!
//! The output is byte for byte what serde_json writes (`to_string` / `to_string_pretty`):
//! numbers through the same shortest-representation printers (`zmij` for floats, `itoa` for
//! integers), non-finite floats as `null`, strings escaped with the same table, two-space
//! indents. The derived `Serialize` impls stay on the document types as the oracle of the
//! tests (`json_writer_tests`), which compare both on real documents.

use std::collections::BTreeMap;

use glam::{Quat, Vec3};

/// A JSON text being written, token by token.
#[derive(Debug)]
pub struct JsonWriter {
    out: String,
    pretty: bool,
    depth: usize,
    /// The innermost open container has no member yet.
    fresh: bool,
    /// A key was just written: the next value follows it without a separator.
    after_key: bool,
}

/// A type written as a JSON value.
pub trait ToJson {
    fn write_json(&self, w: &mut JsonWriter);
}

impl JsonWriter {
    /// No whitespace (serde_json's `to_string`).
    pub fn compact() -> JsonWriter {
        JsonWriter {
            out: String::new(),
            pretty: false,
            depth: 0,
            fresh: true,
            after_key: false,
        }
    }

    /// One member per line, two-space indents (serde_json's `to_string_pretty`).
    pub fn pretty() -> JsonWriter {
        JsonWriter {
            pretty: true,
            ..JsonWriter::compact()
        }
    }

    /// The text written so far.
    pub fn finish(self) -> String {
        self.out
    }

    /// `value` as compact JSON text.
    pub fn to_string<T: ToJson + ?Sized>(value: &T) -> String {
        let mut w = JsonWriter::compact();
        value.write_json(&mut w);
        w.finish()
    }

    /// `value` as pretty-printed JSON text.
    pub fn to_string_pretty<T: ToJson + ?Sized>(value: &T) -> String {
        let mut w = JsonWriter::pretty();
        value.write_json(&mut w);
        w.finish()
    }

    /// The comma and line break before a member of the open container.
    fn separate(&mut self) {
        if !self.fresh {
            self.out.push(',');
        }
        self.fresh = false;
        if self.pretty {
            self.out.push('\n');
            self.indent();
        }
    }

    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
    }

    /// Called before every value: a value after a key needs nothing, an array element a separator.
    fn before_value(&mut self) {
        if self.after_key {
            self.after_key = false;
        } else if self.depth > 0 {
            self.separate();
        }
    }

    fn open(&mut self, bracket: char) {
        self.before_value();
        self.out.push(bracket);
        self.depth += 1;
        self.fresh = true;
    }

    fn close(&mut self, bracket: char) {
        self.depth = self.depth.saturating_sub(1);
        if !self.fresh && self.pretty {
            self.out.push('\n');
            self.indent();
        }
        // The container just closed is a member of its parent.
        self.fresh = false;
        self.out.push(bracket);
    }

    pub fn begin_object(&mut self) {
        self.open('{');
    }

    pub fn end_object(&mut self) {
        self.close('}');
    }

    pub fn begin_array(&mut self) {
        self.open('[');
    }

    pub fn end_array(&mut self) {
        self.close(']');
    }

    /// An object member's key; its value is written next.
    pub fn key(&mut self, name: &str) {
        self.separate();
        self.escaped(name);
        self.out.push_str(if self.pretty { ": " } else { ":" });
        self.after_key = true;
    }

    /// A member: `key` and then `value`.
    pub fn field<T: ToJson + ?Sized>(&mut self, name: &str, value: &T) {
        self.key(name);
        value.write_json(self);
    }

    /// A member written only when `value` is `Some` (serde's `skip_serializing_if = "Option::is_none"`).
    pub fn field_if_some<T: ToJson>(&mut self, name: &str, value: &Option<T>) {
        if let Some(v) = value {
            self.field(name, v);
        }
    }

    pub fn null(&mut self) {
        self.before_value();
        self.out.push_str("null");
    }

    pub fn bool(&mut self, value: bool) {
        self.before_value();
        self.out.push_str(if value { "true" } else { "false" });
    }

    pub fn u64(&mut self, value: u64) {
        self.before_value();
        self.out.push_str(itoa::Buffer::new().format(value));
    }

    pub fn i64(&mut self, value: i64) {
        self.before_value();
        self.out.push_str(itoa::Buffer::new().format(value));
    }

    /// The shortest text that reads back as `value`; `null` when it is not finite, as serde_json.
    pub fn f64(&mut self, value: f64) {
        self.before_value();
        if value.is_finite() {
            self.out.push_str(zmij::Buffer::new().format_finite(value));
        } else {
            self.out.push_str("null");
        }
    }

    /// As `f64`, but the shortest text that reads back as the same `f32`.
    pub fn f32(&mut self, value: f32) {
        self.before_value();
        if value.is_finite() {
            self.out.push_str(zmij::Buffer::new().format_finite(value));
        } else {
            self.out.push_str("null");
        }
    }

    pub fn str(&mut self, value: &str) {
        self.before_value();
        self.escaped(value);
    }

    /// `value` quoted, with serde_json's escapes: `\"`, `\\`, the short forms of five control
    /// characters, `\u00XX` for the other controls; everything else (`/`, non-ASCII) as is.
    fn escaped(&mut self, value: &str) {
        self.out.push('"');
        let mut run_start = 0;
        for (i, byte) in value.bytes().enumerate() {
            let escape = match byte {
                b'"' => "\\\"",
                b'\\' => "\\\\",
                b'\n' => "\\n",
                b'\r' => "\\r",
                b'\t' => "\\t",
                0x08 => "\\b",
                0x0c => "\\f",
                0x00..=0x1f => "",
                _ => continue,
            };
            self.out.push_str(&value[run_start..i]);
            run_start = i + 1;
            if escape.is_empty() {
                const HEX: &[u8; 16] = b"0123456789abcdef";
                self.out.push_str("\\u00");
                self.out.push(char::from(HEX[usize::from(byte >> 4)]));
                self.out.push(char::from(HEX[usize::from(byte & 0xf)]));
            } else {
                self.out.push_str(escape);
            }
        }
        self.out.push_str(&value[run_start..]);
        self.out.push('"');
    }
}

impl ToJson for bool {
    fn write_json(&self, w: &mut JsonWriter) {
        w.bool(*self);
    }
}

impl ToJson for u32 {
    fn write_json(&self, w: &mut JsonWriter) {
        w.u64(u64::from(*self));
    }
}

impl ToJson for u64 {
    fn write_json(&self, w: &mut JsonWriter) {
        w.u64(*self);
    }
}

impl ToJson for usize {
    fn write_json(&self, w: &mut JsonWriter) {
        w.u64(*self as u64);
    }
}

impl ToJson for f64 {
    fn write_json(&self, w: &mut JsonWriter) {
        w.f64(*self);
    }
}

impl ToJson for f32 {
    fn write_json(&self, w: &mut JsonWriter) {
        w.f32(*self);
    }
}

impl ToJson for str {
    fn write_json(&self, w: &mut JsonWriter) {
        w.str(self);
    }
}

impl ToJson for String {
    fn write_json(&self, w: &mut JsonWriter) {
        w.str(self);
    }
}

impl<T: ToJson + ?Sized> ToJson for &T {
    fn write_json(&self, w: &mut JsonWriter) {
        (**self).write_json(w);
    }
}

/// `None` as `null` (serde's default for an `Option` field that is not skipped).
impl<T: ToJson> ToJson for Option<T> {
    fn write_json(&self, w: &mut JsonWriter) {
        match self {
            Some(v) => v.write_json(w),
            None => w.null(),
        }
    }
}

impl<T: ToJson> ToJson for [T] {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_array();
        for v in self {
            v.write_json(w);
        }
        w.end_array();
    }
}

impl<T: ToJson> ToJson for Vec<T> {
    fn write_json(&self, w: &mut JsonWriter) {
        self.as_slice().write_json(w);
    }
}

impl<T: ToJson, const N: usize> ToJson for [T; N] {
    fn write_json(&self, w: &mut JsonWriter) {
        self.as_slice().write_json(w);
    }
}

/// Keys in the map's (sorted) order, as serde writes a `BTreeMap`.
impl<T: ToJson> ToJson for BTreeMap<String, T> {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        for (k, v) in self {
            w.field(k, v);
        }
        w.end_object();
    }
}

/// `[x, y, z]`, as glam's `Serialize`.
impl ToJson for Vec3 {
    fn write_json(&self, w: &mut JsonWriter) {
        self.to_array().write_json(w);
    }
}

/// `[x, y, z, w]`, as glam's `Serialize`.
impl ToJson for Quat {
    fn write_json(&self, w: &mut JsonWriter) {
        self.to_array().write_json(w);
    }
}
