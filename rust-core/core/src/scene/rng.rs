//! The project's seeded random number generators, so the same seed gives the same scenes,
//! training and trajectories natively and in WebAssembly. Integer-only arithmetic until the final
//! conversion, so results are bit-identical on every platform.
//!
//! Two sources of bits, one set of draws on top of them ([`Seeded`]):
//! - [`Rng`], xoshiro256++ (Blackman & Vigna) seeded through SplitMix64, which spreads any `u64`
//!   seed (including 0) over the 256-bit state: scenes, the crowd, the pure-RL baseline, tests.
//! - [`PolicyRng`], SplitMix64 itself (Steele, Lea, Flood 2014; one word of state, passes
//!   BigCrush): the animation controller's training and evaluation. It is kept apart from [`Rng`]
//!   because the shipped default policy was trained with its sequence.

/// Where a generator's 64-bit words come from; the draws built on them are [`Seeded`]'s.
pub trait BitSource {
    fn next_u64(&mut self) -> u64;
}

/// SplitMix64: a counter stepped by the golden ratio, then mixed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }
}

impl BitSource for SplitMix64 {
    #[inline(always)]
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// xoshiro256++, its 256-bit state filled from SplitMix64 of the seed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Xoshiro256PlusPlus {
    state: [u64; 4],
}

impl Xoshiro256PlusPlus {
    pub fn new(seed: u64) -> Xoshiro256PlusPlus {
        let mut seeder = SplitMix64::new(seed);
        Xoshiro256PlusPlus {
            state: std::array::from_fn(|_| seeder.next_u64()),
        }
    }
}

impl BitSource for Xoshiro256PlusPlus {
    fn next_u64(&mut self) -> u64 {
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
}

/// Uniform, integer and normal draws on a source of 64-bit words.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Seeded<S> {
    source: S,
}

/// The project's general generator (xoshiro256++).
pub type Rng = Seeded<Xoshiro256PlusPlus>;

/// The animation controller's generator (SplitMix64).
pub type PolicyRng = Seeded<SplitMix64>;

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Seeded {
            source: Xoshiro256PlusPlus::new(seed),
        }
    }
}

impl PolicyRng {
    pub fn new(seed: u64) -> PolicyRng {
        Seeded {
            source: SplitMix64::new(seed),
        }
    }

    /// An independent stream derived from this seed and a label, so that e.g. evaluation
    /// commands never coincide with training commands.
    pub fn derived(seed: u64, label: u64) -> PolicyRng {
        let mut mixer = PolicyRng::new(seed ^ label.wrapping_mul(0xD1B5_4A32_D192_ED03));
        PolicyRng::new(mixer.next_u64())
    }
}

impl<S: BitSource> Seeded<S> {
    #[inline(always)]
    pub fn next_u64(&mut self) -> u64 {
        self.source.next_u64()
    }

    /// Uniform in [0, 1): the top 53 bits as a fraction, so every value is exactly representable.
    #[inline(always)]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [a, b) (or [b, a) when b < a; exactly `a` when they are equal).
    #[inline(always)]
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next_f64()
    }

    /// Uniform integer in [0, n) without modulo bias (Lemire's multiply-shift with rejection);
    /// 0 when `n` is 0. Computed in `u64` so that 32-bit WebAssembly draws the same.
    pub fn below(&mut self, n: usize) -> usize {
        let n = n as u64;
        if n == 0 {
            return 0;
        }
        // A draw is refused with probability (2^64 mod n) / 2^64 < n / 2^64 (below 1e-15 for
        // n up to 18 000), so the rejection almost never takes a second word.
        loop {
            let m = (self.next_u64() as u128) * (n as u128);
            // The threshold `2^64 mod n` is below n, so a low word of at least n passes without
            // computing it: the 64-bit division is only done when the draw might be refused
            // (Lemire's early exit; the same draws and results, minus a division per call).
            let low = m as u64;
            if low >= n || low >= n.wrapping_neg() % n {
                return (m >> 64) as usize;
            }
        }
    }

    /// Standard normal sample (Box-Muller; `1 - u` keeps the logarithm finite).
    pub fn normal(&mut self) -> f64 {
        let u = 1.0 - self.next_f64();
        let v = self.next_f64();
        (-2.0 * libm::log(u)).sqrt() * libm::cos(std::f64::consts::TAU * v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn splitmix_matches_reference_values() {
        // Reference outputs of SplitMix64 seeded with 0 (from the published C code).
        let mut rng = PolicyRng::new(0);
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(rng.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[stride_test]
    fn xoshiro_sequence_is_fixed() {
        // xoshiro256++ from the reference C code, its state filled by SplitMix64(0) (whose first
        // output is the published 0xE220A8397B1DCDAF); pinning them keeps every seeded scene in
        // the project stable across changes.
        let mut rng = Rng::new(0);
        assert_eq!(rng.source.state[0], 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x5317_5D61_490B_23DF);
        assert_eq!(rng.next_u64(), 0x61DA_6F3D_C380_D507);
        assert_eq!(rng.next_u64(), 0x5C0F_DF91_EC9A_7BFC);
        assert_ne!(Rng::new(1).next_u64(), Rng::new(2).next_u64());
    }

    #[stride_test]
    fn derived_streams_differ_from_each_other_and_from_the_seed() {
        let a = PolicyRng::derived(5, 1).next_u64();
        let b = PolicyRng::derived(5, 2).next_u64();
        assert_ne!(a, b);
        assert_ne!(a, PolicyRng::new(5).next_u64());
    }

    /// `below` before its early exit: the threshold `2^64 mod n` computed for every call.
    fn below_reference<S: BitSource>(rng: &mut Seeded<S>, n: usize) -> usize {
        let n = n as u64;
        if n == 0 {
            return 0;
        }
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = (rng.next_u64() as u128) * (n as u128);
            if (m as u64) >= threshold {
                return (m >> 64) as usize;
            }
        }
    }

    #[stride_test]
    fn below_draws_what_it_drew_before_its_early_exit() {
        // Small bounds (the training's), powers of two (no rejection at all) and, where usize
        // is 64 bits, bounds whose threshold refuses about half the words, so the rejection
        // loop runs; after each call both generators must be at the same word.
        let mut bounds: Vec<u64> = vec![1, 2, 3, 5, 6, 7, 8, 10, 122, 1000, 18_000, 1 << 20];
        bounds.extend([
            u64::from(u32::MAX),
            (1 << 32) + 1,
            (1 << 63) + 1,
            u64::MAX / 3 * 2,
            u64::MAX,
        ]);
        for n in bounds.into_iter().filter_map(|n| usize::try_from(n).ok()) {
            let (mut a, mut b) = (Rng::new(n as u64), Rng::new(n as u64));
            let (mut c, mut d) = (PolicyRng::new(9), PolicyRng::new(9));
            for _ in 0..2000 {
                assert_eq!(a.below(n), below_reference(&mut b, n), "n = {n}");
                assert_eq!(c.below(n), below_reference(&mut d, n), "n = {n}");
            }
            assert_eq!(a.next_u64(), b.next_u64(), "n = {n}");
            assert_eq!(c.next_u64(), d.next_u64(), "n = {n}");
        }
    }

    #[stride_test]
    fn uniform_ranges_and_moments() {
        let n = 20_000;
        let mut rng = Rng::new(42);
        let mut policy_rng = PolicyRng::new(42);
        let mut sum = 0.0;
        let mut counts = [0u32; 10];
        for _ in 0..n {
            let x = rng.next_f64();
            assert!((0.0..1.0).contains(&x));
            sum += x;
            counts[rng.below(10)] += 1;
            let r = rng.range(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&r));
            assert!(policy_rng.below(7) < 7);
            assert!((-3.0..2.0).contains(&policy_rng.range(-3.0, 2.0)));
        }
        crate::assert_approx!(sum / n as f64, 0.5, 0.01);
        for c in counts {
            assert!((1800..2200).contains(&c), "{counts:?}");
        }
        assert_eq!(rng.below(0), 0);
        assert_eq!(policy_rng.below(0), 0);
        let mean: f64 = (0..n).map(|_| rng.normal()).sum::<f64>() / n as f64;
        crate::assert_approx!(mean, 0.0, 0.03);
    }
}
