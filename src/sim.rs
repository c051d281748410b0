//! Synthetic static receiver logs with known error models.
//!
//! Position errors per axis are first-order Gauss-Markov processes, discretised exactly:
//! x(k+1) = Ψ x(k) + σ √(1 − Ψ²) u(k), Ψ = e^{−β Δt}, u ~ N(0, 1), x(0) ~ N(0, σ²), so the
//! process is stationary with variance σ² at any step Δt (the paper's eq. 12 gain is a
//! zero-order-hold approximation that is right only at Δt = 1 s; see the paper notes); or
//! second-order processes (eq. 9, [`Gm2`]) discretised exactly (Van Loan); each optionally
//! with added white noise of standard deviation `white_m`.
//! Velocity errors are white, N(0, σ_v²) per axis. The log is written as GGA + RMC (GGA, the
//! sentence with the height, optionally at a lower rate) and read back by the same reader as
//! any receiver's log. Randomness comes from a seeded ChaCha8 generator:
//! the same options give the same bytes on every platform.

use std::io::Write;

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::calendar;
use crate::geodesy::{Geodetic, LocalFrame};
use crate::model::{AxisModel, Gm1, Gm2, TABLE2};
use crate::nmea::{self, KNOT_MPS};

/// A second-order process, discretised exactly: the state x = [ξ, ξ'] of
/// ξ'' + 2ζω_n ξ' + ω_n² ξ = u obeys x(k+1) = Φ x(k) + w(k), Φ = e^{AΔt}, w ~ N(0, Q_d),
/// Q_d = ∫₀^Δt e^{As}BBᵀe^{Aᵀs} ds (Van Loan); the output is b ξ + a ξ'. The start is drawn
/// from the stationary covariance diag(1/(4ζω_n³), 1/(4ζω_n)).
pub struct Gm2Process {
    phi: nalgebra::Matrix2<f64>,
    /// Lower Cholesky factor of Q_d.
    l: nalgebra::Matrix2<f64>,
    c: nalgebra::RowVector2<f64>,
    x: nalgebra::Vector2<f64>,
}

impl Gm2Process {
    pub fn new(p: Gm2, dt_s: f64, rng: &mut ChaCha8Rng) -> Self {
        use nalgebra::{Matrix2, Matrix4, RowVector2, Vector2};
        let (z, w) = (p.zeta, p.omega_n_rad_s);
        let a = Matrix2::new(0.0, 1.0, -w * w, -2.0 * z * w);
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<2, 2>(0, 0).copy_from(&(-a * dt_s));
        m.fixed_view_mut::<2, 2>(2, 2).copy_from(&(a.transpose() * dt_s));
        m[(1, 3)] = dt_s; // the B Bᵀ block, B = [0, 1]ᵀ
        let e = m.exp();
        let phi: Matrix2<f64> = e.fixed_view::<2, 2>(2, 2).transpose();
        let q = phi * e.fixed_view::<2, 2>(0, 2);
        let q = (q + q.transpose()) * 0.5;
        let l11 = q[(0, 0)].max(0.0).sqrt();
        let l21 = if l11 > 0.0 { q[(1, 0)] / l11 } else { 0.0 };
        let l22 = (q[(1, 1)] - l21 * l21).max(0.0).sqrt();
        let u0: f64 = StandardNormal.sample(rng);
        let u1: f64 = StandardNormal.sample(rng);
        let x = Vector2::new(u0 / (4.0 * z * w.powi(3)).sqrt(), u1 / (4.0 * z * w).sqrt());
        Gm2Process { phi, l: Matrix2::new(l11, 0.0, l21, l22), c: RowVector2::new(p.b, p.a), x }
    }
    /// Returns the current output and steps once.
    pub fn next(&mut self, rng: &mut ChaCha8Rng) -> f64 {
        let y = (self.c * self.x)[0];
        let u = nalgebra::Vector2::new(StandardNormal.sample(rng), StandardNormal.sample(rng));
        self.x = self.phi * self.x + self.l * u;
        y
    }
}

/// The error process of one axis: the correlated part plus white noise.
pub struct AxisProcess {
    inner: Inner,
    white_m: f64,
}

enum Inner {
    Gm1(Gm1Process),
    Gm2(Gm2Process),
}

impl AxisProcess {
    pub fn new(m: AxisModel, dt_s: f64, rng: &mut ChaCha8Rng) -> Self {
        let inner = match m {
            AxisModel::Gm1 { sigma_m, beta_per_s, .. } => Inner::Gm1(Gm1Process::new(Gm1 { sigma_m, beta_per_s }, dt_s, rng)),
            AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, .. } => Inner::Gm2(Gm2Process::new(Gm2 { a, b, zeta, omega_n_rad_s }, dt_s, rng)),
        };
        AxisProcess { inner, white_m: m.white_m() }
    }
    pub fn next(&mut self, rng: &mut ChaCha8Rng) -> f64 {
        let v = match &mut self.inner {
            Inner::Gm1(g) => g.next(rng),
            Inner::Gm2(g) => g.next(rng),
        };
        if self.white_m > 0.0 {
            let u: f64 = StandardNormal.sample(rng);
            v + self.white_m * u
        } else {
            v
        }
    }
}

/// `n` samples of one axis' error at step `dt_s` from `seed` (for checks and teaching).
pub fn series(m: AxisModel, dt_s: f64, n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = AxisProcess::new(m, dt_s, &mut rng);
    (0..n).map(|_| p.next(&mut rng)).collect()
}

/// Options of the synthetic static log. Defaults: the paper's Table 2 (Kim & Suk 2012).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimOptions {
    pub hours: f64,
    /// Epochs per second: an RMC each.
    pub rate_hz: f64,
    /// GGA sentences (the only ones with a height) per second: at every epoch when absent;
    /// lower, dividing `rate_hz`, for a log whose heights come more slowly than its horizontal
    /// positions, as many receivers write them (10 Hz RMC with 1 Hz GGA).
    pub gga_rate_hz: Option<f64>,
    pub seed: u64,
    pub north: AxisModel,
    pub east: AxisModel,
    pub up: AxisModel,
    /// Standard deviation of the white velocity error per horizontal axis, m/s.
    pub vel_sigma_mps: f64,
    /// Where the antenna truly is.
    pub truth: Geodetic,
    /// UTC start, seconds since 1970-01-01.
    pub start_unix_s: f64,
    /// Write a GST at every epoch whose σ per axis is this factor times the axis' true standard
    /// deviation (1: an honest receiver; 0.5: one that claims twice its accuracy).
    pub gst_scale: Option<f64>,
    /// An error component shared by every log simulated with the same one (receivers side by
    /// side that see the same slowly varying errors): added to each axis' error.
    pub shared: Option<Shared>,
}

/// A shared error component: per axis an independent process of `model`, drawn from its own
/// `seed`, so that logs with the same `Shared` (at the same start and rate) carry the same one
/// beside their own errors (`seed` of [`SimOptions`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shared {
    pub seed: u64,
    pub model: AxisModel,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            hours: 24.0,
            rate_hz: 1.0,
            gga_rate_hz: None,
            seed: 1,
            north: TABLE2.north.into(),
            east: TABLE2.east.into(),
            up: TABLE2.up.into(),
            vel_sigma_mps: TABLE2.vel_sigma_mps,
            // Busan, Korea (the paper's authors' region); ellipsoidal height.
            truth: Geodetic { lat_deg: 35.2340, lon_deg: 129.0790, height_m: 50.0 },
            // 2012-03-01T00:00:00Z
            start_unix_s: 1_330_560_000.0,
            gst_scale: None,
            shared: None,
        }
    }
}

/// A first-order Gauss-Markov sequence, exactly discretised (see the module docs).
pub struct Gm1Process {
    psi: f64,
    gain: f64,
    x: f64,
}

impl Gm1Process {
    pub fn new(p: Gm1, dt_s: f64, rng: &mut ChaCha8Rng) -> Self {
        let psi = (-p.beta_per_s * dt_s).exp();
        let x0: f64 = StandardNormal.sample(rng);
        Gm1Process { psi, gain: p.sigma_m * (1.0 - psi * psi).sqrt(), x: p.sigma_m * x0 }
    }
    /// Returns the current value and steps once.
    pub fn next(&mut self, rng: &mut ChaCha8Rng) -> f64 {
        let v = self.x;
        let u: f64 = StandardNormal.sample(rng);
        self.x = self.psi * self.x + self.gain * u;
        v
    }
}

/// The true errors of a simulated log, per epoch (for tests and teaching).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Truth {
    pub north_m: Vec<f64>,
    pub east_m: Vec<f64>,
    pub up_m: Vec<f64>,
    pub vel_north_mps: Vec<f64>,
    pub vel_east_mps: Vec<f64>,
}

impl Truth {
    pub fn push(&mut self, e: &EpochErrors) {
        self.north_m.push(e.neu_m[0]);
        self.east_m.push(e.neu_m[1]);
        self.up_m.push(e.neu_m[2]);
        self.vel_north_mps.push(e.vel_ne_mps[0]);
        self.vel_east_mps.push(e.vel_ne_mps[1]);
    }
}

fn push_angle(out: &mut Vec<u8>, deg: f64, width: usize, pos: u8, neg: u8) {
    let hemi = if deg < 0.0 { neg } else { pos };
    let a = deg.abs();
    let mut d = a.trunc();
    let mut min = (a - d) * 60.0;
    // Round to the 6 decimals written, carrying into the degrees.
    if (min * 1e6).round() >= 60e6 {
        d += 1.0;
        min = 0.0;
    }
    let _ = write!(out, "{:0w$}{:09.6},{}", d as u32, min, hemi as char, w = width);
}

fn finish_sentence(out: &mut Vec<u8>, start: usize) {
    let cs = nmea::checksum_of(&out[start + 1..]);
    let _ = write!(out, "*{cs:02X}\r\n");
}

/// Largest number of epochs a simulation may write (about 1.5 GB of NMEA).
pub const MAX_EPOCHS: f64 = 1e7;

/// Checks options before a simulation; the message names the bad option.
pub fn validate(o: &SimOptions) -> Result<(), String> {
    let pos = |v: f64| v.is_finite() && v > 0.0;
    if !pos(o.hours) {
        return Err(format!("hours must be a positive number, not {}", o.hours));
    }
    if !pos(o.rate_hz) || o.rate_hz > 100.0 {
        return Err(format!("rate_hz must be in (0, 100], not {}", o.rate_hz));
    }
    if let Some(g) = o.gga_rate_hz {
        let k = o.rate_hz / g;
        if !(pos(g) && k >= 1.0 && (k - k.round()).abs() < 1e-9) {
            return Err(format!("gga_rate_hz must divide rate_hz ({} Hz) a whole number of times, not {g}", o.rate_hz));
        }
    }
    if o.hours * 3600.0 * o.rate_hz > MAX_EPOCHS {
        return Err(format!("{} h at {} Hz is more than {MAX_EPOCHS:e} epochs", o.hours, o.rate_hz));
    }
    for (name, g) in [("north", o.north), ("east", o.east), ("up", o.up)] {
        g.validate().map_err(|e| format!("{name}: {e}"))?;
    }
    if let Some(sh) = &o.shared {
        sh.model.validate().map_err(|e| format!("shared: {e}"))?;
    }
    if o.gst_scale.is_some_and(|g| !(g.is_finite() && g > 0.0)) {
        return Err("gst_scale must be a positive number".into());
    }
    if !(o.vel_sigma_mps.is_finite() && o.vel_sigma_mps >= 0.0) {
        return Err("vel_sigma_mps must be ≥ 0".into());
    }
    Ok(())
}

/// The error sources of one log, drawn in a fixed order from one generator: a process per
/// position axis (North, East, Up) and white velocity errors per horizontal axis.
pub struct ErrorSource {
    north: AxisProcess,
    east: AxisProcess,
    up: AxisProcess,
    vel_sigma_mps: f64,
    /// The shared component ([`Shared`]): its own generator and one process per axis.
    shared: Option<(ChaCha8Rng, [AxisProcess; 3])>,
}

/// One epoch's injected errors: position North/East/Up (m), velocity North/East (m/s).
#[derive(Clone, Copy, Debug)]
pub struct EpochErrors {
    pub neu_m: [f64; 3],
    pub vel_ne_mps: [f64; 2],
}

impl ErrorSource {
    /// The processes of `o`'s axes at step `dt_s`, their starts drawn from `rng`.
    pub fn new(o: &SimOptions, dt_s: f64, rng: &mut ChaCha8Rng) -> Self {
        let north = AxisProcess::new(o.north, dt_s, rng);
        let east = AxisProcess::new(o.east, dt_s, rng);
        let up = AxisProcess::new(o.up, dt_s, rng);
        let shared = o.shared.map(|sh| {
            let mut r = ChaCha8Rng::seed_from_u64(sh.seed);
            let p: [AxisProcess; 3] = std::array::from_fn(|_| AxisProcess::new(sh.model, dt_s, &mut r));
            (r, p)
        });
        ErrorSource { north, east, up, vel_sigma_mps: o.vel_sigma_mps, shared }
    }
    /// The current epoch's errors; steps every process once.
    pub fn next(&mut self, rng: &mut ChaCha8Rng) -> EpochErrors {
        let mut neu_m = [self.north.next(rng), self.east.next(rng), self.up.next(rng)];
        if let Some((r, p)) = self.shared.as_mut() {
            for (x, q) in neu_m.iter_mut().zip(p) {
                *x += q.next(r);
            }
        }
        let (un, ue): (f64, f64) = (StandardNormal.sample(rng), StandardNormal.sample(rng));
        EpochErrors { neu_m, vel_ne_mps: [self.vel_sigma_mps * un, self.vel_sigma_mps * ue] }
    }
}

/// The UTC time of an epoch as NMEA writes it (to the centisecond).
#[derive(Clone, Copy, Debug)]
pub struct Stamp {
    /// Centiseconds since 1970-01-01T00:00:00Z.
    pub t_cs: i64,
}

impl Stamp {
    /// Epoch `k` at step `dt_s` from `start_unix_s`: exact for steps of whole centiseconds.
    pub fn of_epoch(start_unix_s: f64, k: usize, dt_s: f64) -> Self {
        let step_cs = (dt_s * 100.0).round() as i64;
        let t_cs = if step_cs > 0 && (dt_s * 100.0 - step_cs as f64).abs() < 1e-9 {
            (start_unix_s * 100.0).round() as i64 + k as i64 * step_cs
        } else {
            ((start_unix_s + k as f64 * dt_s) * 100.0).round() as i64
        };
        Stamp { t_cs }
    }
    /// Seconds since 1970 of the stamp.
    pub fn unix_s(self) -> f64 {
        self.t_cs as f64 / 100.0
    }
    fn time_of_day(self) -> String {
        let cs = self.t_cs.rem_euclid(8_640_000);
        format!("{:02}{:02}{:02}.{:02}", cs / 360_000, cs / 6000 % 60, cs / 100 % 60, cs % 100)
    }
}

/// What a written fix says of its own kind (read back as a [`crate::codes::FixKind`]): the GGA
/// quality digit and the RMC mode indicator.
#[derive(Clone, Copy, Debug)]
pub struct FixQuality {
    pub gga_quality: u8,
    pub rmc_mode: u8,
}

/// An autonomous GPS fix (GGA quality 1, RMC mode A).
pub const GPS_FIX: FixQuality = FixQuality { gga_quality: 1, rmc_mode: b'A' };
/// An RTK-fixed one (GGA quality 4, RMC mode R), as a truth writes.
pub const RTK_FIXED: FixQuality = FixQuality { gga_quality: 4, rmc_mode: b'R' };

/// One written epoch: the position, the horizontal velocity (North, East, m/s), and whether the
/// GGA (the sentence with the height) and a GST with σ North/East/Up are written with the RMC.
pub struct Fix {
    pub stamp: Stamp,
    pub position: Geodetic,
    pub vel_ne_mps: [f64; 2],
    pub quality: FixQuality,
    pub gga: bool,
    pub gst_sigma_m: Option<[f64; 3]>,
}

/// Appends the epoch's GGA (when asked), RMC and GST (when asked), with valid checksums. The GGA
/// has an altitude above the geoid with separation 0, so the height is ellipsoidal.
pub fn write_fix(out: &mut Vec<u8>, f: &Fix) {
    let hms = f.stamp.time_of_day();
    let g = f.position;
    if f.gga {
        let s = out.len();
        let _ = write!(out, "$GPGGA,{hms},");
        push_angle(out, g.lat_deg, 2, b'N', b'S');
        out.push(b',');
        push_angle(out, g.lon_deg, 3, b'E', b'W');
        let _ = write!(out, ",{},10,0.9,{:.3},M,0.0,M,,", f.quality.gga_quality, g.height_m);
        finish_sentence(out, s);
    }
    let [vn, ve] = f.vel_ne_mps;
    let speed_kn = vn.hypot(ve) / KNOT_MPS;
    // + 0.0 turns the −0.0 of a standing receiver (no velocity) into 0.
    let mut course = ve.atan2(vn).to_degrees() + 0.0;
    if course < 0.0 {
        course += 360.0;
    }
    let (y, mo, d) = calendar::civil_from_days(f.stamp.t_cs.div_euclid(8_640_000));
    let s = out.len();
    let _ = write!(out, "$GPRMC,{hms},A,");
    push_angle(out, g.lat_deg, 2, b'N', b'S');
    out.push(b',');
    push_angle(out, g.lon_deg, 3, b'E', b'W');
    let _ = write!(out, ",{speed_kn:.4},{course:.3},{d:02}{mo:02}{:02},,,{}", y % 100, f.quality.rmc_mode as char);
    finish_sentence(out, s);
    if let Some([sn, se, su]) = f.gst_sigma_m {
        let s = out.len();
        let _ = write!(out, "$GPGST,{hms},,,,,{sn:.3},{se:.3},{su:.3}");
        finish_sentence(out, s);
    }
}

/// Writes the log; returns the NMEA bytes and the true errors (of every epoch, also the heights
/// of epochs without a GGA).
pub fn simulate(o: &SimOptions) -> (Vec<u8>, Truth) {
    let dt = 1.0 / o.rate_hz;
    let n = (o.hours * 3600.0 * o.rate_hz).round().max(0.0) as usize;
    let gga_every = o.gga_rate_hz.map_or(1, |g| (o.rate_hz / g).round().max(1.0) as usize);
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    let mut errors = ErrorSource::new(o, dt, &mut rng);
    let frame = LocalFrame::new(o.truth);
    let mut out = Vec::with_capacity(n * 150);
    let mut truth = Truth::default();
    let gst_sigma_m = o.gst_scale.map(|k| [o.north, o.east, o.up].map(|m| k * m.sd_m()));
    for k in 0..n {
        let e = errors.next(&mut rng);
        truth.push(&e);
        let fix = Fix {
            stamp: Stamp::of_epoch(o.start_unix_s, k, dt),
            position: frame.geodetic_at(e.neu_m),
            vel_ne_mps: e.vel_ne_mps,
            quality: GPS_FIX,
            gga: k % gga_every == 0,
            gst_sigma_m,
        };
        write_fix(&mut out, &fix);
    }
    (out, truth)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gm1_has_stationary_variance_and_lag_one_correlation() {
        // Monte Carlo bounds: with N = 200 000 and Ψ = e^{-0.05}, the sample variance and the
        // lag-1 autocorrelation are within a few standard errors of σ² and Ψ.
        let p = Gm1 { sigma_m: 2.0, beta_per_s: 0.5 };
        let dt = 0.1;
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut g = Gm1Process::new(p, dt, &mut rng);
        let x: Vec<f64> = (0..200_000).map(|_| g.next(&mut rng)).collect();
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        let c1 = x.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>() / (n - 1.0);
        let psi = (-p.beta_per_s * dt).exp();
        // Effective sample size of a GM1 series for the variance: N (1 − Ψ²)/(1 + Ψ²).
        let neff = n * (1.0 - psi * psi) / (1.0 + psi * psi);
        assert!((var / 4.0 - 1.0).abs() < 4.0 * (2.0 / neff).sqrt(), "var {var}");
        assert!((c1 / var - psi).abs() < 4.0 * ((1.0 - psi * psi) / n).sqrt() + 0.01, "rho1 {}", c1 / var);
    }

    #[test]
    fn same_seed_same_bytes_and_checksums_verify() {
        let o = SimOptions { hours: 0.01, ..SimOptions::default() };
        let (a, _) = simulate(&o);
        let (b, _) = simulate(&o);
        assert_eq!(a, b);
        let (c, _) = simulate(&SimOptions { seed: 2, ..o });
        assert_ne!(a, c);
        for line in a.split(|&b| b == b'\n').filter(|l| !l.is_empty()) {
            assert!(nmea::frame(line, nmea::ChecksumPolicy::Verify).is_ok());
        }
    }
}
