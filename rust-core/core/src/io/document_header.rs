//! The header every versioned JSON document of the project starts with (`"format"`,
//! `"version"`), checked before the document is read in full so that a wrong or truncated file
//! gets a message saying what it is instead of a field-by-field complaint. The policy and the
//! pure-RL planner documents are opened through [`open_document`].

use serde_json::Value;

use crate::io::json_reader::shown;

/// Parses `text` as the versioned document `format` v`version` and returns its JSON value for
/// the document's reader. Refused, in this order: a text over `max_bytes` (before parsing),
/// one that is not a JSON object, invalid or truncated JSON, and a wrong `format` or `version`.
/// `what` names the document in the object message (`policy`, `planner`).
pub fn open_document(
    text: &str,
    what: &str,
    format: &str,
    version: u32,
    max_bytes: usize,
) -> crate::Result<Value> {
    if text.len() > max_bytes {
        crate::bail!(
            "document is {} bytes, more than the {max_bytes} allowed",
            text.len()
        );
    }
    // (An empty text goes on to the JSON parser, which says it looks truncated.)
    if !text.trim_start().starts_with('{') && !text.trim().is_empty() {
        crate::bail!("not valid JSON for a {what}: the document must be a JSON object");
    }
    let value = crate::io::json_reader::parse_value(text, "")?;
    check_format_and_version(&value, format, version)?;
    Ok(value)
}

/// Checks that the document's `format` is `format` and its `version` is `version`.
pub fn check_format_and_version(document: &Value, format: &str, version: u32) -> crate::Result<()> {
    match document.get("format") {
        Some(Value::String(f)) if f == format => {}
        Some(other) => crate::bail!("format is {}, expected \"{format}\"", shown(other)),
        None => crate::bail!("no \"format\" field: not a {format} document"),
    }
    let stated = document.get("version");
    match stated.and_then(Value::as_u64) {
        Some(v) if v == u64::from(version) => Ok(()),
        _ => crate::bail!(
            "version is {}, this program reads version {version}",
            stated.map_or("missing".to_string(), shown)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn refused(text: &str) -> String {
        open_document(text, "policy", "stride-policy", 1, 100)
            .unwrap_err()
            .message()
            .to_string()
    }

    #[stride_test]
    fn documents_are_refused_with_what_is_wrong() {
        let good = r#"{"format": "stride-policy", "version": 1, "tables": []}"#;
        assert_eq!(
            open_document(good, "policy", "stride-policy", 1, 100).unwrap()["tables"],
            serde_json::json!([])
        );
        assert_eq!(
            refused(&" ".repeat(101)),
            "document is 101 bytes, more than the 100 allowed"
        );
        assert_eq!(
            refused("[1]"),
            "not valid JSON for a policy: the document must be a JSON object"
        );
        assert!(refused("").starts_with("not valid JSON (the file looks truncated): "));
        assert!(refused(r#"{"format": "stride-policy", "#).contains("truncated"));
        assert_eq!(
            refused(r#"{"format": "other", "version": 1}"#),
            "format is \"other\", expected \"stride-policy\""
        );
        assert_eq!(
            refused(r#"{"version": 1}"#),
            "no \"format\" field: not a stride-policy document"
        );
        assert_eq!(
            refused(r#"{"format": "stride-policy", "version": 2}"#),
            "version is 2, this program reads version 1"
        );
        assert_eq!(
            refused(r#"{"format": ["stride-policy"], "version": 1}"#),
            "format is an array, expected \"stride-policy\""
        );
        assert_eq!(
            refused(r#"{"format": "stride-policy", "version": 1.5}"#),
            "version is 1.5, this program reads version 1"
        );
        assert_eq!(
            refused(r#"{"format": "stride-policy", "version": -3}"#),
            "version is -3, this program reads version 1"
        );
        assert_eq!(
            refused(r#"{"format": "stride-policy"}"#),
            "version is missing, this program reads version 1"
        );
    }
}
