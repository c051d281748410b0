//! The filter of a moving receiver against a ground truth (issue 12): the hybrid filter, the
//! RTS smoother and the naive filter of [`super::log`] run on the **vehicle**, the log's own
//! positions and velocities, with error models identified from the errors against the truth,
//! and every estimate compared with the truth.
//!
//! # The frame
//!
//! One local North/East/Up frame for the whole log, at the truth's position at the first
//! matched epoch ([`FilterTruth::frame_origin`]). Per matched epoch k with truth position
//! T(k) (ECEF, interpolated to the log's epoch by [`crate::truth::align`]) and error
//! e(k) = log − truth in the local frame at T(k) (with the lever arm and time offset removed
//! unless `keep_offsets`, [`FilterTruth::offsets_removed`]):
//!
//! ```text
//! z(k) = F₀(T(k) + R_kᵀ e(k)),  t(k) = F₀(T(k)),  v(k) = R₀ R_kᵀ v_log(k)
//! ```
//!
//! F₀ the frame's ECEF → North/East/Up, R_k the rotation of the frame at T(k). So z − t is
//! the error against the truth (up to the turn of the frames, below a millimetre per metre of
//! error over 6 km), and with the offsets kept z is the log's own position. An epoch without a
//! height has `up` NaN (its North/East use an up error of 0); a missing vertical velocity is
//! taken as 0 in the rotation (a term of the frames' turn, 10⁻³ of it over 6 km).
//!
//! The models: per axis the error model and velocity noise are identified on the errors
//! against the truth exactly as for a static log ([`super::log`]: analyze's `method_used`),
//! or given; the filter then runs on z and v, and its estimates are compared with t on the
//! axis' grid.
//!
//! # q of a vehicle: from the truth's motion
//!
//! A static receiver's q ([`super::log::DEFAULT_Q`]) would make the filter lag a car. With
//! `q_from_truth` each axis' jerk PSD is identified from the truth on the axis' own grid (step
//! h, the filter's): for a constant white-noise-jerk trajectory with jerk PSD q, the third
//! difference Δ³t(k) = t(k+3) − 3t(k+2) + 3t(k+1) − t(k) is the jerk weighted by the
//! convolution of three boxcars of width h (the quadratic B-spline, integral h³, ∫B² = 11h⁵/20),
//! so E[(Δ³t)²] = (11/20)·q·h⁵ and
//!
//! ```text
//! q̂ = mean over runs of four consecutive grid epochs of (Δ³t)² / (11 h⁵ / 20)
//! ```
//!
//! **Bias**: white noise of σ_t on the truth adds 20σ_t²/(11h⁵/20) ≈ 36σ_t²/h⁵ (1 mm at 1 s:
//! 3.6·10⁻⁵ m²/s⁵, small against a car's; at 10 Hz it would be 3.6 m²/s⁵, which is why the
//! filter's step is used, not the truth's own rate); interpolation error adds a little of the
//! same kind. A real vehicle's jerk is not white: q̂ is the average jerk power over the drive at
//! the filter's step, larger than needed on straights and smaller than needed in manoeuvres.
//! The source of q is said per axis (`truth.q_source`: `truth_motion`, `given` or `default`).
//!
//! # NEES against the truth
//!
//! Per axis and per epoch with a truth and a raw position, ε(k) = (x̂ − t)² / (P + σ_t²): the
//! estimate's variance plus the truth's own (its σ, e.g. `.pos` sdn/sde/sdu, where it has one;
//! in the truth's local frame, taken as the same in the filter's). If the filter's σ covers its
//! real error, ε is χ²(1): about 68.3 % within ±1σ, 95.4 % within ±2σ, mean 1. Successive ε are
//! correlated (the error of a filtered correlated error varies slowly), so the 95 % band of the
//! mean is that of χ²(n_eff)/n_eff with n_eff = N(1 − ρ²)/(1 + ρ²), ρ the lag-one correlation of
//! the normalised errors (x̂ − t)/√(P + σ_t²): the variance of the mean of squares of an AR(1)
//! Gaussian sequence (correlation ρ^|j| gives squares correlated ρ^{2|j|}).

use serde::Serialize;
use statrs::distribution::{ChiSquared, ContinuousCDF};

use super::log::{filter_positions, FilterLog, FilterLogOptions, Rms, RmsAbout, DEFAULT_Q};
use crate::codes::{Warning, WarningCode};
use crate::geodesy::{self, Geodetic, LocalFrame};
use crate::grid;
use crate::series::{Axis, Series, Summary};
use crate::truth::Aligned;
use crate::units;

/// The fewest third differences q is identified from.
pub const MIN_THIRD_DIFFERENCES: usize = 10;

/// ∫B² of the quadratic B-spline of unit steps: E[(Δ³t)²] = Q3 · q · h⁵ (module docs).
const Q3: f64 = 11.0 / 20.0;

/// What the filter against a truth was done in (`FilterLog.truth`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FilterTruth {
    /// The local frame's origin: the truth at the first matched epoch.
    pub frame_origin: Geodetic,
    /// Whether the lever arm and time offset were removed from the log's positions first.
    pub offsets_removed: bool,
    /// Matched epochs (the rows filtered).
    pub matched: usize,
}

/// Where an axis' q comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum QSource {
    /// The truth's third differences (module docs).
    TruthMotion,
    /// The options' `q`.
    Given,
    /// [`DEFAULT_Q`] (the options' `q` left as it is).
    Default,
}

/// One axis against the truth (`axes[axis].truth`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AxisTruth {
    pub q_source: QSource,
    /// The third differences q was identified from (0 when not from the truth).
    pub q_third_differences: usize,
    pub nees_filtered: Nees,
    pub nees_smoothed: Option<Nees>,
}

/// NEES of an estimate against the truth on one axis (module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Nees {
    /// Epochs with a truth, a raw position and a finite estimate.
    pub epochs: usize,
    /// Of them, epochs where the truth's own σ was added.
    pub truth_sd_epochs: usize,
    /// Fraction of the epochs with |x̂ − t| ≤ σ (χ²(1): 0.683) and ≤ 2σ (0.954).
    pub within_1sigma: f64,
    pub within_2sigma: f64,
    pub mean: f64,
    /// Lag-one correlation of the normalised errors, and the n_eff it gives.
    pub lag1_correlation: f64,
    pub n_eff: f64,
    /// 95 % band of the mean: χ²(n_eff)/n_eff.
    pub band95: [f64; 2],
    pub inside_band: bool,
}

/// The vehicle's positions and velocities, and the truth's positions, in the frame (module
/// docs), one row per matched epoch.
struct Vehicle {
    frame_origin: Geodetic,
    positions: Series,
    truth: [Vec<f64>; 3],
    truth_sd: [Vec<f64>; 3],
}

fn vehicle(errors: &Series, a: &Aligned) -> Option<Vehicle> {
    let frame = LocalFrame::new(geodesy::from_ecef(*a.truth_ecef.first()?));
    let mut s = Series { t_s: errors.t_s.clone(), ..Default::default() };
    let mut truth: [Vec<f64>; 3] = Default::default();
    for (k, (&tx, e)) in a.truth_ecef.iter().zip(&a.log.epochs).enumerate() {
        let at = LocalFrame::new(geodesy::from_ecef(tx));
        let up = errors.up_m[k];
        let d = at.delta_of_neu([errors.north_m[k], errors.east_m[k], if up.is_nan() { 0.0 } else { up }]);
        let z = frame.neu_of_ecef([0, 1, 2].map(|i| tx[i] + d[i]));
        let t = frame.neu_of_ecef(tx);
        let v_ne = e.vel_ne.map_or([f64::NAN; 2], |(v, _)| v);
        let vu = e.vel_up_mps;
        let v = frame.neu_of_delta(at.delta_of_neu([v_ne[0], v_ne[1], if vu.is_nan() { 0.0 } else { vu }]));
        s.north_m.push(z[0]);
        s.east_m.push(z[1]);
        s.up_m.push(if up.is_nan() { f64::NAN } else { z[2] });
        s.vel_north_mps.push(v[0]);
        s.vel_east_mps.push(v[1]);
        s.vel_up_mps.push(if vu.is_nan() { f64::NAN } else { v[2] });
        s.speed_mps.push(e.speed_mps);
        for i in 0..3 {
            truth[i].push(t[i]);
        }
    }
    let truth_sd = [0, 1, 2].map(|i| a.truth_sd_neu_m.iter().map(|sd| sd[i]).collect());
    Some(Vehicle { frame_origin: frame.origin, positions: s, truth, truth_sd })
}

const AXES: [Axis; 3] = [Axis::North, Axis::East, Axis::Up];

/// `values` where the axis has a position (so that it lands on the positions' grid), else NaN.
fn where_position(values: &[f64], positions: &[f64]) -> Vec<f64> {
    values.iter().zip(positions).map(|(v, p)| if p.is_finite() { *v } else { f64::NAN }).collect()
}

/// q̂ from the truth on a grid of step `h_s` (module docs), with the third differences used.
pub fn q_from_motion(t: &[f64], h_s: f64) -> Option<(f64, usize)> {
    let d3: Vec<f64> = t.windows(4).map(|w| w[3] - 3.0 * w[2] + 3.0 * w[1] - w[0]).filter(|d| d.is_finite()).collect();
    (d3.len() >= MIN_THIRD_DIFFERENCES).then(|| (d3.iter().map(|d| d * d).sum::<f64>() / d3.len() as f64 / (Q3 * h_s.powi(5)), d3.len()))
}

/// The filter of the log's vehicle against the truth it was aligned to (module docs):
/// `summary` and `errors` are the log's against the truth ([`crate::truth::summarize`]).
pub fn filter_truth(summary: Summary, errors: &Series, aligned: &Aligned, o: &FilterLogOptions) -> FilterLog {
    let Some(v) = vehicle(errors, aligned) else {
        // No matched epoch: the filter says what is missing, as without a truth.
        return filter_positions(summary, errors, errors, [o.q; 3], o, None);
    };
    let given = if o.q == DEFAULT_Q { QSource::Default } else { QSource::Given };
    let mut q = [o.q; 3];
    let mut q_from: [(QSource, usize, Option<Warning>); 3] = [(given, 0, None), (given, 0, None), (given, 0, None)];
    if o.q_from_truth {
        for i in 0..3 {
            let col = where_position(&v.truth[i], v.positions.column(AXES[i]));
            let Ok(g) = grid::column_on_grid(summary.interval_s, &v.positions.t_s, &col, AXES[i]) else { continue };
            match q_from_motion(&g.values, g.dt_s) {
                Some((qi, n)) => {
                    q[i] = qi;
                    q_from[i] = (QSource::TruthMotion, n, None);
                }
                None => {
                    let w = Warning::new(
                        WarningCode::TruthQNotIdentified,
                        format!("q could not be identified from the truth's motion (fewer than {MIN_THIRD_DIFFERENCES} runs of four consecutive epochs with a truth at {}): q = {:e} m²/s⁵ is used", units::time(g.dt_s), o.q),
                    );
                    q_from[i].2 = Some(w);
                }
            }
        }
    }
    let mut f = filter_positions(summary, errors, &v.positions, q, o, None);
    for (i, axis) in AXES.iter().enumerate() {
        let Some(a) = f.axes.get_mut(axis.name()) else { continue };
        let Some(dt) = a.model.as_ref().map(|m| m.error.dt_s()) else { continue };
        let pos = v.positions.column(*axis);
        let n = a.raw_m.len();
        let on = |c: &[f64]| grid::on_grid(&v.positions.t_s, &where_position(c, pos), dt).map(|g| g.0).ok();
        let Some(t) = on(&v.truth[i]).filter(|t| t.len() == n) else { continue };
        // A truth without σ (none finite) grids to nothing: NaN throughout.
        let tsd = on(&v.truth_sd[i]).filter(|s| s.len() == n).unwrap_or_else(|| vec![f64::NAN; n]);
        let at = |k: usize| t[k].is_finite() && a.raw_m[k].is_finite();
        let minus = |c: &[f64]| c.iter().zip(&t).map(|(x, t)| x - t).collect::<Vec<f64>>();
        let rms = |e: &[f64]| {
            let (s, n) = (0..e.len()).filter(|&k| at(k)).fold((0.0, 0usize), |(s, n), k| (s + e[k] * e[k], n + 1));
            (s / n.max(1) as f64).sqrt()
        };
        a.raw_truth_error_m = minus(&a.raw_m);
        a.filtered_truth_error_m = minus(&a.filtered_m);
        a.smoothed_truth_error_m = minus(&a.smoothed_m);
        a.naive_truth_error_m = minus(&a.naive_m);
        a.rms = Rms {
            about: Some(RmsAbout::Truth),
            mean_m: None,
            raw_m: rms(&a.raw_truth_error_m),
            filtered_m: rms(&a.filtered_truth_error_m),
            smoothed_m: (!a.smoothed_m.is_empty()).then(|| rms(&a.smoothed_truth_error_m)),
            naive_m: (!a.naive_m.is_empty()).then(|| rms(&a.naive_truth_error_m)),
        };
        let idx: Vec<usize> = (0..t.len()).filter(|&k| at(k)).collect();
        let nees_filtered = nees(&idx, &a.filtered_truth_error_m, &a.filtered_sd_m, &tsd);
        let nees_smoothed = (!a.smoothed_m.is_empty()).then(|| nees(&idx, &a.smoothed_truth_error_m, &a.smoothed_sd_m, &tsd));
        let (q_source, q_third_differences, w) = q_from[i].clone();
        a.warnings.extend(w);
        a.truth = Some(AxisTruth { q_source, q_third_differences, nees_filtered, nees_smoothed });
        a.truth_m = t;
        a.truth_sd_m = tsd;
    }
    f.truth = Some(FilterTruth { frame_origin: v.frame_origin, offsets_removed: aligned.summary.offsets.removed, matched: aligned.truth_ecef.len() });
    f
}

/// NEES of the errors `e` with the estimate's σ `sd` and the truth's `tsd` at the epochs `idx`.
fn nees(idx: &[usize], e: &[f64], sd: &[f64], tsd: &[f64]) -> Nees {
    let var = |k: usize| sd[k] * sd[k] + if tsd[k].is_finite() { tsd[k] * tsd[k] } else { 0.0 };
    let u: Vec<(usize, f64)> = idx.iter().map(|&k| (k, e[k] / var(k).sqrt())).filter(|(_, u)| u.is_finite()).collect();
    let n = u.len();
    let frac = |lim: f64| u.iter().filter(|(_, x)| x.abs() <= lim).count() as f64 / n.max(1) as f64;
    let mean = u.iter().map(|(_, x)| x * x).sum::<f64>() / n.max(1) as f64;
    // Lag one: consecutive grid epochs both present.
    let pairs: Vec<(f64, f64)> = u.windows(2).filter(|w| w[1].0 == w[0].0 + 1).map(|w| (w[0].1, w[1].1)).collect();
    let rho = if pairs.len() >= 2 {
        let (sxy, sxx, syy) = pairs.iter().fold((0.0, 0.0, 0.0), |(a, b, c), (x, y)| (a + x * y, b + x * x, c + y * y));
        (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let n_eff = (n as f64 * (1.0 - rho * rho) / (1.0 + rho * rho)).clamp(1.0_f64.min(n as f64), n as f64);
    let band95 = match ChiSquared::new(n_eff) {
        Ok(c) if n > 0 => [c.inverse_cdf(0.025) / n_eff, c.inverse_cdf(0.975) / n_eff],
        _ => [f64::NAN, f64::NAN],
    };
    Nees {
        epochs: n,
        truth_sd_epochs: u.iter().filter(|(k, _)| tsd[*k].is_finite()).count(),
        within_1sigma: frac(1.0),
        within_2sigma: frac(2.0),
        mean,
        lag1_correlation: rho,
        n_eff,
        band95,
        inside_band: band95[0] <= mean && mean <= band95[1],
    }
}
