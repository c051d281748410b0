//! Shared by tests/ml.rs and benches/ml.rs: gap-riddled simulated records.

use gpsnoise::model::AxisModel;
use gpsnoise::sim;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `hours` of 1 Hz samples of `m` from `seed` with `short` gaps of 2–6 s and `long` gaps of
/// 60–300 s at random places (their own seeded generator).
pub fn gappy(m: AxisModel, hours: f64, short: usize, long: usize, seed: u64) -> Vec<f64> {
    let n = (hours * 3600.0) as usize;
    let mut x = sim::series(m, 1.0, n, seed);
    let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
    for i in 0..short + long {
        let len = if i < short { 2 + r.next_u64() % 5 } else { 60 + r.next_u64() % 241 } as usize;
        let at = 1 + (r.next_u64() % (n - len - 2) as u64) as usize;
        x[at..at + len].fill(f64::NAN);
    }
    x
}

/// The second-order model with poles p₁, p₂, zero b/a and stationary σ.
pub fn gm2_model(p1: f64, p2: f64, zero: f64, sigma: f64, white_m: f64) -> AxisModel {
    let wn = f64::sqrt(p1 * p2);
    let zeta = (p1 + p2) / (2.0 * wn);
    let b = sigma / gpsnoise::model::Gm2 { a: 1.0 / zero, b: 1.0, zeta, omega_n_rad_s: wn }.variance().sqrt();
    AxisModel::Gm2 { a: b / zero, b, zeta, omega_n_rad_s: wn, white_m }
}
