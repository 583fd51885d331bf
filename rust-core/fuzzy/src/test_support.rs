//! Helpers shared by the engine's tests, which run both natively and as WebAssembly in a
//! headless browser (`wasm-pack test`), as stride-core's do (core/src/test_support.rs).

/// Path to `../shared` (the reference data beside the project), or `None` with a message
/// when it is absent (a user's fresh clone) or when running as WebAssembly (no file system).
#[allow(dead_code)]
pub fn shared_dir() -> Option<std::path::PathBuf> {
    if cfg!(target_family = "wasm") {
        return None;
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: ../shared (reference data) is absent");
        None
    }
}

/// Assert two floats are within `eps`, printing both and the difference.
macro_rules! assert_approx {
    ($a:expr, $b:expr, $eps:expr) => {{
        let (a, b, eps): (f64, f64, f64) = ($a as f64, $b as f64, $eps as f64);
        assert!(
            (a - b).abs() <= eps,
            "assert_approx failed: {} = {a}, {} = {b}, |diff| = {} > {eps}",
            stringify!($a),
            stringify!($b),
            (a - b).abs()
        );
    }};
}
pub(crate) use assert_approx;
