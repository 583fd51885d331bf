//! Numbers as FLL writes them, for the FLL writer and for rules shown as text.

/// `nan`, `inf`, `-inf` as fuzzylite spells them; otherwise Rust's shortest round-trip form.
#[inline]
pub fn format_number(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x == f64::INFINITY {
        "inf".into()
    } else if x == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{x:?}")
    }
}
