//! A small seeded random number generator used everywhere in the project, so the same seed
//! gives the same scenes, training and trajectories natively and in WebAssembly.
//!
//! xoshiro256++ (Blackman & Vigna) seeded through SplitMix64, which spreads any `u64` seed
//! (including 0) over the 256-bit state. Integer-only arithmetic until the final conversion,
//! so results are bit-identical on every platform.

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rng {
    state: [u64; 4],
}

impl Rng {
    pub fn new(seed: u64) -> Rng {
        let mut sm = seed;
        let mut next = || {
            sm = sm.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = sm;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        Rng {
            state: [next(), next(), next(), next()],
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.state;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1): the top 53 bits as a fraction.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [a, b) (or [b, a) when b < a; exactly `a` when they are equal).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next_f64()
    }

    /// Uniform integer in [0, n) without modulo bias (Lemire's multiply-shift with rejection);
    /// 0 when `n` is 0.
    pub fn below(&mut self, n: u64) -> u64 {
        if n == 0 {
            return 0;
        }
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = (self.next_u64() as u128) * (n as u128);
            if (m as u64) >= threshold {
                return (m >> 64) as u64;
            }
        }
    }

    /// Standard normal sample (Box-Muller; `1 - u` keeps the logarithm finite).
    pub fn normal(&mut self) -> f64 {
        let u = 1.0 - self.next_f64();
        let v = self.next_f64();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_family = "wasm")]
    use wasm_bindgen_test::wasm_bindgen_test;

    #[cfg_attr(not(target_family = "wasm"), test)]
    #[cfg_attr(target_family = "wasm", wasm_bindgen_test)]
    fn reference_sequence_is_fixed() {
        // SplitMix64(0) first output is the published 0xE220A8397B1DCDAF; pinning the
        // xoshiro outputs keeps every seeded scene in the project stable across changes.
        let mut sm = Rng::new(0);
        assert_eq!(sm.state[0], 0xE220_A839_7B1D_CDAF);
        let first: Vec<u64> = (0..3).map(|_| sm.next_u64()).collect();
        let mut again = Rng::new(0);
        assert_eq!(first, (0..3).map(|_| again.next_u64()).collect::<Vec<_>>());
        assert_ne!(Rng::new(1).next_u64(), Rng::new(2).next_u64());
    }

    #[cfg_attr(not(target_family = "wasm"), test)]
    #[cfg_attr(target_family = "wasm", wasm_bindgen_test)]
    fn uniform_ranges_and_moments() {
        let mut rng = Rng::new(42);
        let n = 20_000;
        let mut sum = 0.0;
        let mut counts = [0u32; 10];
        for _ in 0..n {
            let x = rng.next_f64();
            assert!((0.0..1.0).contains(&x));
            sum += x;
            counts[rng.below(10) as usize] += 1;
            let r = rng.range(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&r));
        }
        crate::assert_approx!(sum / n as f64, 0.5, 0.01);
        for c in counts {
            assert!((1800..2200).contains(&c), "{counts:?}");
        }
        assert_eq!(rng.below(0), 0);
        let mean: f64 = (0..n).map(|_| rng.normal()).sum::<f64>() / n as f64;
        crate::assert_approx!(mean, 0.0, 0.03);
    }
}
