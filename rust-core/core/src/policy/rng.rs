//! A tiny deterministic random number generator private to the policy code (SplitMix64), so
//! that training and evaluation give bit-identical results natively and as WebAssembly for the
//! same seed. Only integer arithmetic feeds the state; floats are derived from the top 53 bits.

/// SplitMix64 (Steele, Lea, Flood 2014): one 64-bit word of state, passes BigCrush, and is
/// trivially reproducible on every target.
#[derive(Debug, Clone)]
pub struct PolicyRng {
    state: u64,
}

impl PolicyRng {
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`: the top 53 bits make every value exactly representable.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Uniform integer in `0..n` (Lemire's multiply-high; the tiny bias for huge `n` is
    /// irrelevant here). Returns 0 when `n == 0` so callers need no special case.
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// An independent stream derived from this seed and a label, so that e.g. evaluation
    /// commands never coincide with training commands.
    pub fn derived(seed: u64, label: u64) -> Self {
        let mut mixer = PolicyRng::new(seed ^ label.wrapping_mul(0xD1B5_4A32_D192_ED03));
        PolicyRng::new(mixer.next_u64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_family = "wasm")]
    use wasm_bindgen_test::wasm_bindgen_test;

    #[cfg_attr(not(target_family = "wasm"), test)]
    #[cfg_attr(target_family = "wasm", wasm_bindgen_test)]
    fn splitmix_matches_reference_values() {
        // Reference outputs of SplitMix64 seeded with 0 (from the published C code).
        let mut rng = PolicyRng::new(0);
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(rng.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[cfg_attr(not(target_family = "wasm"), test)]
    #[cfg_attr(target_family = "wasm", wasm_bindgen_test)]
    fn ranges_are_respected() {
        let mut rng = PolicyRng::new(42);
        for _ in 0..10_000 {
            let x = rng.next_f64();
            assert!((0.0..1.0).contains(&x));
            assert!(rng.below(7) < 7);
            let u = rng.uniform(-3.0, 2.0);
            assert!((-3.0..2.0).contains(&u));
        }
        assert_eq!(rng.below(0), 0);
    }
}
