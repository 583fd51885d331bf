//! Numbers in FLL text, read with serde_json's decimal parser instead of `str::parse::<f64>`.
//!
//! Why: `str::parse::<f64>` brings core's own decimal-to-binary conversion with its tables of
//! powers of five into the page's WebAssembly module, 14 KB gzipped (issue #7,
//! docs/benchmarks.md), while serde_json's parser is there anyway for the JSON documents. Both
//! round correctly (serde_json with its `float_roundtrip` feature, which the workspace turns
//! on), so they give the same `f64` for every number; the tests below check that against
//! `str::parse` on a million random and hand-picked texts.
//!
//! The grammar is `str::parse::<f64>`'s: an optional sign, digits with an optional point
//! (`5`, `5.`, `.5`, `05.50`), an optional exponent (`e` or `E`, optional sign, digits), or
//! `inf`, `infinity` and `nan` in any case. It is rewritten into a JSON number (no `+`, no
//! leading zeros, digits on both sides of the point) for serde_json. Overflow gives an
//! infinity and underflow zero, both with the text's sign, as `str::parse` does.

/// The number `word` spells, or `None` when it is not one. Inline, as the rest of the FLL
/// reader (lib.rs says why).
#[inline]
pub fn parse_f64(word: &str) -> Option<f64> {
    let (negative, unsigned) = match word.as_bytes().first() {
        Some(b'-') => (true, &word[1..]),
        Some(b'+') => (false, &word[1..]),
        _ => (false, word),
    };
    let magnitude = parse_unsigned(unsigned)?;
    // The sign is applied here, not left to the parser: JSON's `-0` is an integer zero.
    Some(if negative { -magnitude } else { magnitude })
}

#[inline]
fn parse_unsigned(text: &str) -> Option<f64> {
    if text.eq_ignore_ascii_case("inf") || text.eq_ignore_ascii_case("infinity") {
        return Some(f64::INFINITY);
    }
    if text.eq_ignore_ascii_case("nan") {
        return Some(f64::NAN);
    }
    let bytes = text.as_bytes();
    let digits_end = |from: usize| from + bytes[from..].iter().take_while(|b| b.is_ascii_digit()).count();
    let int_end = digits_end(0);
    let (frac_start, frac_end) = match bytes.get(int_end) {
        Some(b'.') => (int_end + 1, digits_end(int_end + 1)),
        _ => (int_end, int_end),
    };
    // At least one digit before or after the point.
    if int_end == 0 && frac_end == frac_start {
        return None;
    }
    let exponent = &text[frac_end..];
    if !exponent.is_empty() {
        let rest = exponent.strip_prefix(['e', 'E'])?;
        let digits = rest.strip_prefix(['+', '-']).unwrap_or(rest);
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
    }

    let integer = text[..int_end].trim_start_matches('0');
    let fraction = &text[frac_start..frac_end];
    let mut json = String::with_capacity(text.len() + 2);
    json.push_str(if integer.is_empty() { "0" } else { integer });
    if !fraction.is_empty() {
        json.push('.');
        json.push_str(fraction);
    }
    json.push_str(exponent);
    match json.parse::<serde_json::Number>() {
        Ok(n) => n.as_f64(),
        // The text is a well-formed number, so the only refusal left is an exponent too large
        // for an f64: an infinity, as `str::parse` gives (a tiny one reads as zero already).
        Err(_) => Some(f64::INFINITY),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn same_as_std(text: &str) {
        let ours = parse_f64(text);
        let std = text.parse::<f64>().ok();
        assert_eq!(
            ours.map(f64::to_bits),
            std.map(f64::to_bits),
            "{text:?}: ours {ours:?}, std {std:?}"
        );
    }

    #[stride_test]
    fn hand_picked_texts_read_as_std_reads_them() {
        for text in [
            "0",
            "-0",
            "+0",
            "00",
            "0.0",
            "-0.0",
            "5",
            "5.",
            ".5",
            "-.5",
            "+.5",
            "05.50",
            "1e3",
            "1E3",
            "1e+3",
            "1e-3",
            "5.e3",
            ".5e-3",
            "-1.25",
            "0.1",
            "0.3",
            "1.7976931348623157e308",
            "1.7976931348623159e308",
            "2e308",
            "1e400",
            "-1e400",
            "4.9e-324",
            "2.4e-324",
            "2.5e-324",
            "1e-400",
            "-1e-400",
            "123456789012345678901234567890",
            "9007199254740993",
            "-9007199254740993",
            "18446744073709551615",
            "18446744073709551616",
            "0.000000000000000000000000000000000000000001",
            "2.2250738585072011e-308",
            "2.2250738585072012e-308",
            "inf",
            "-inf",
            "+inf",
            "Infinity",
            "-INFINITY",
            "INF",
            "nan",
            "NaN",
            "-nan",
            "+nan",
            // Not numbers, for either.
            "",
            "-",
            "+",
            ".",
            "-.",
            "e3",
            ".e3",
            "1e",
            "1e+",
            "1e3.5",
            "1.2.3",
            "1,5",
            " 1",
            "1 ",
            "0x10",
            "--1",
            "+-1",
            "1_000",
            "infinit",
            "nana",
            "1e3e3",
            "١",
        ] {
            same_as_std(text);
        }
    }

    /// A million texts: random bits printed shortest and with extra digits, random digit
    /// strings with random exponents (the hard cases of correct rounding are long ones).
    #[stride_test]
    fn random_texts_read_as_std_reads_them() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            state ^ (state >> 29)
        };
        let rounds = if cfg!(target_family = "wasm") {
            5_000
        } else {
            250_000
        };
        for _ in 0..rounds {
            let x = f64::from_bits(next());
            if x.is_finite() {
                same_as_std(&format!("{x:e}"));
                same_as_std(&format!("{x}"));
                same_as_std(&format!("{:.25e}", x));
            }
            let digits: String = (0..1 + next() % 40)
                .map(|_| char::from(b'0' + (next() % 10) as u8))
                .collect();
            let point = (next() % (digits.len() as u64 + 1)) as usize;
            let exponent = (next() % 700) as i64 - 350;
            same_as_std(&format!("{}.{}e{exponent}", &digits[..point], &digits[point..]));
        }
    }
}
