//! Counter-based random numbers: every draw is a pure function of
//! (seed, step, rod, purpose), so a system split across threads, or processed
//! in another order, gets exactly the same numbers.
//!
//! The key is hashed with the SplitMix64 finaliser (Steele, Lea & Flood,
//! "Fast splittable pseudorandom number generators", OOPSLA 2014); the
//! resulting 64-bit value seeds a short SplitMix64 stream for that
//! (step, rod, purpose), from which Gaussians are drawn by the ziggurat of
//! `rand_distr::StandardNormal` and exponentials by `rand_distr::Exp1`.

use rand::RngCore;
use rand_distr::{Distribution, Exp1, StandardNormal};

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;
const K_STEP: u64 = 0xD1B5_4A32_D192_ED03;
const K_ROD: u64 = 0xABC9_8388_FB8A_C4F9;
const K_PURPOSE: u64 = 0x8CB9_2BA7_2F3D_8DD7;

/// SplitMix64 output function: a bijective 64-bit mixer.
#[inline(always)]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// What a stream is used for; different purposes never share numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// The bath kick at the end of a step.
    Kick = 1,
    /// Andersen event times and redraws.
    Andersen = 2,
    /// Initial velocities.
    Init = 3,
}

/// The run's noise source, keyed by the master seed.
#[derive(Debug, Clone, Copy)]
pub struct Noise {
    key: u64,
}

impl Noise {
    pub fn new(seed: u64) -> Self {
        Self {
            key: mix64(seed ^ 0x05EE_D0F0_D6A5),
        }
    }

    /// Key shared by all rods for one step and purpose (hoist out of rod loops).
    #[inline(always)]
    pub fn step_key(&self, step: u64, purpose: Purpose) -> StepKey {
        StepKey(mix64(
            self.key ^ step.wrapping_mul(K_STEP) ^ (purpose as u64).wrapping_mul(K_PURPOSE),
        ))
    }

    /// The stream for one (step, rod, purpose).
    #[inline(always)]
    pub fn stream(&self, step: u64, rod: u64, purpose: Purpose) -> Stream {
        self.step_key(step, purpose).rod(rod)
    }
}

/// A per-step key; `rod(i)` gives rod i's stream.
#[derive(Debug, Clone, Copy)]
pub struct StepKey(u64);

impl StepKey {
    #[inline(always)]
    pub fn rod(self, rod: u64) -> Stream {
        Stream {
            state: self.0 ^ rod.wrapping_mul(K_ROD),
        }
    }
}

/// A short SplitMix64 stream (one per step, rod and purpose): the k-th
/// output is mix64(seed + k * golden) with seed = step_key ^ rod * K_ROD, i.e.
/// a hash of the full counter (seed, step, purpose, rod, k).
#[derive(Debug, Clone)]
pub struct Stream {
    state: u64,
}

impl Stream {
    /// One standard normal deviate.
    #[inline(always)]
    pub fn gaussian(&mut self) -> f64 {
        StandardNormal.sample(self)
    }

    /// One standard exponential deviate (mean 1).
    #[inline(always)]
    pub fn exponential(&mut self) -> f64 {
        Exp1.sample(self)
    }
}

impl RngCore for Stream {
    #[inline(always)]
    fn next_u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }
    #[inline(always)]
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        mix64(self.state)
    }
    fn fill_bytes(&mut self, dest: &mut [u8]) {
        rand::rand_core::impls::fill_bytes_via_next(self, dest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_pure_functions_of_the_key() {
        let a = Noise::new(7);
        let b = Noise::new(7);
        let x: Vec<f64> = (0..100)
            .map(|i| a.stream(3, i, Purpose::Kick).gaussian())
            .collect();
        let y: Vec<f64> = (0..100)
            .rev()
            .map(|i| b.stream(3, i, Purpose::Kick).gaussian())
            .collect();
        let y: Vec<f64> = y.into_iter().rev().collect();
        assert_eq!(x, y);
        assert_ne!(
            a.stream(3, 0, Purpose::Kick).gaussian(),
            a.stream(4, 0, Purpose::Kick).gaussian()
        );
        assert_ne!(
            a.stream(3, 0, Purpose::Kick).gaussian(),
            Noise::new(8).stream(3, 0, Purpose::Kick).gaussian()
        );
    }

    /// Moments of N(0,1) over (step, rod) keys: mean 0, variance 1, kurtosis 3,
    /// and no correlation between neighbouring rods or steps. Expected values
    /// are those of the standard normal; tolerances are 5 standard errors.
    #[test]
    fn gaussian_moments_and_independence() {
        let noise = Noise::new(12345);
        let (steps, rods) = (400u64, 1000u64);
        let n = (steps * rods) as f64;
        let (mut s1, mut s2, mut s4, mut c_rod, mut c_step) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for s in 0..steps {
            for r in 0..rods {
                let g = noise.stream(s, r, Purpose::Kick).gaussian();
                let g_next_rod = noise.stream(s, r + 1, Purpose::Kick).gaussian();
                let g_next_step = noise.stream(s + 1, r, Purpose::Kick).gaussian();
                s1 += g;
                s2 += g * g;
                s4 += g.powi(4);
                c_rod += g * g_next_rod;
                c_step += g * g_next_step;
            }
        }
        let se = 1.0 / n.sqrt();
        assert!((s1 / n).abs() < 5.0 * se);
        assert!((s2 / n - 1.0).abs() < 5.0 * 2f64.sqrt() * se);
        assert!((s4 / n - 3.0).abs() < 5.0 * 96f64.sqrt() * se);
        assert!((c_rod / n).abs() < 5.0 * se);
        assert!((c_step / n).abs() < 5.0 * se);
    }
}
