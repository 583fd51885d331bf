//! The header every versioned JSON document of the project starts with (`"format"`,
//! `"version"`), checked before the document is read in full so that a wrong or truncated file
//! gets a message saying what it is instead of a field-by-field complaint.

use serde::Deserialize;

/// Just enough of a document to say what it is.
#[derive(Deserialize)]
struct Header {
    format: Option<serde_json::Value>,
    version: Option<serde_json::Value>,
}

/// Checks that `text` is JSON whose `format` is `format` and whose `version` is `version`.
// Inline so that serde's generic code is compiled in the calling crate (for the page: the
// binding, at opt-level "z"), not in this one at 2 (docs/benchmarks.md, WebAssembly size).
#[inline]
pub fn check_format_and_version(text: &str, format: &str, version: u32) -> crate::Result<()> {
    let header: Header = serde_json::from_str(text).map_err(|e| {
        let hint = if e.is_eof() {
            " (the file looks truncated)"
        } else {
            ""
        };
        crate::Error::new(format!("not valid JSON{hint}: {e}"))
    })?;
    match header.format {
        Some(serde_json::Value::String(f)) if f == format => {}
        Some(other) => crate::bail!("format is {other}, expected \"{format}\""),
        None => crate::bail!("no \"format\" field: not a {format} document"),
    }
    match header.version.as_ref().and_then(|v| v.as_u64()) {
        Some(v) if v == u64::from(version) => Ok(()),
        _ => crate::bail!(
            "version is {}, this program reads version {version}",
            header.version.map_or("missing".to_string(), |v| v.to_string())
        ),
    }
}
