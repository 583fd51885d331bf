//! `#[stride_test]`: one attribute that marks a test for both of the places the core's tests run,
//! natively under `cargo test` and as WebAssembly in a headless browser under `wasm-pack test`
//! (as glam's `glam_test!` does). It expands to
//!
//! ```text
//! #[cfg_attr(not(target_family = "wasm"), test)]
//! #[cfg_attr(target_family = "wasm", ::wasm_bindgen_test::wasm_bindgen_test)]
//! fn the_test() { ... }
//! ```
//!
//! so a crate that uses it has `wasm-bindgen-test` as a dev-dependency for the WebAssembly target.
//! Written on `proc_macro` alone (no `syn`/`quote`): the item is passed through untouched.

use proc_macro::TokenStream;

const BOTH: &str = "#[cfg_attr(not(target_family = \"wasm\"), test)] \
                    #[cfg_attr(target_family = \"wasm\", ::wasm_bindgen_test::wasm_bindgen_test)]";

/// Marks a test function to run natively and in the browser. Takes no arguments.
#[proc_macro_attribute]
pub fn stride_test(attr: TokenStream, item: TokenStream) -> TokenStream {
    if !attr.is_empty() {
        return "compile_error!(\"#[stride_test] takes no arguments\");"
            .parse()
            .unwrap_or_default();
    }
    let mut out: TokenStream = BOTH.parse().unwrap_or_default();
    out.extend(item);
    out
}
