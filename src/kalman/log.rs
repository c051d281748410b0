//! Filtering a real log (issue 5, item 5): per axis of the log (north, east, up), the hybrid
//! filter of the module docs of [`super`] with the axis' own models, forward and smoothed, beside
//! the raw positions and the naive filter.
//!
//! # The model of one axis
//!
//! The log's North/East/Up error series ([`crate::series::Series`], on its regular grid by
//! [`crate::grid::axis_on_grid`]) are measurements of the receiver's true position p (relative
//! to the reference) plus a correlated error e and, when the error model has a white floor,
//! white noise w. The error model is any [`crate::model::AxisModel`] (first or second order,
//! with or without a white floor): the identification's selected fit
//! ([`crate::analyze::analyze_series`], `fits[axis].fit`) or one given by hand, discretised
//! exactly at the axis' own grid interval Δt (longer than the log's for heights written more
//! slowly than the positions). With textbook symbols, per epoch k:
//!
//! ```text
//! (1)  x(k+1) = Φ x(k) + w_x(k),  x = [p, v, a],  Φ, Q of the constant white-noise jerk (super)
//! (2)  ξ(k+1) = Φ_e ξ(k) + w_e(k),  w_e ~ N(0, Q_e),  ξ(0) ~ N(0, P_e) (stationary)
//! (3)  z_pos(k) = p(k) + e(k) + w(k),  e = cᵀξ,  w ~ N(0, W),  W = white_m²
//! (4)  z_vel(k) = v(k) + d(k),  d ~ N(0, D),  D = σ_v²
//! ```
//!
//! - **GM1** (σ, β): ξ = e, Φ_e = Ψ = e^{−βΔt}, Q_e = V = σ²(1−Ψ²) (the driving noise
//!   variance), c = 1, P_e = σ² (as [`crate::sim`] draws it).
//! - **GM2** (a, b, ζ, ω_n; eq. 9 of the paper, [`crate::model::Gm2`]): the state [ξ, ξ'] of
//!   ξ'' + 2ζω_nξ' + ω_n²ξ = u in the basis of unit stationary covariance of [`crate::ml`]
//!   (ξ/√P₁₁, ξ'/√P₂₂ with P₁₁ = 1/(4ζω_n³), P₂₂ = 1/(4ζω_n)): Φ_e = D⁻¹e^{AΔt}D with
//!   e^{AΔt} in closed form ([`crate::fit::gm2_transition`]), D = diag(√P₁₁, √P₂₂);
//!   Q_e = I − Φ_eΦ_eᵀ (stationarity: the Van Loan integral of [`crate::sim::Gm2Process`] in
//!   this basis); c = [b√P₁₁, a√P₂₂] (e = bξ + aξ'); P_e = I. Two error states, one
//!   combination cᵀξ measured.
//!
//! The velocity, where the log has it (north/east from RMC/VTG, up from PUBX,00), measures v
//! with white noise of variance D (σ_v from the identified velocity noise,
//! `velocity_noise[axis].flatness.sigma`, or by hand). Process model: constant white-noise
//! jerk [p, v, a] with jerk PSD `q` (m²/s⁵).
//!
//! **Default q = 1e-4 m²/s⁵** ([`DEFAULT_Q`]), for a static or slowly moving receiver: the
//! acceleration wanders by √q = 1 cm/s² in a second and about 10 cm/s² in 100 s. A static
//! receiver truly has q = 0, and a smaller q lets the filter average longer (it trusts the
//! stillness more); a receiver that walks or drives needs q of order 0.01–1 m²/s⁵, or the filter
//! lags and its ±σ are too narrow. **q = 0 is allowed**: the motion is then one trajectory of
//! constant acceleration through the whole record (p, v, a from the prior, learnt ever more
//! closely), and the filter and smoother stay exact (end of (8)).
//!
//! The identified model is the one `analyze` says the axis uses (`method_used`: the PSD fit
//! when its β is determined, else maximum likelihood's determined model, source `ml`); of a
//! second-order model the filter takes that method's first-order fit (warning `gm2_preferred`).
//! Models that cannot be had fall back to the paper's Table 2 ([`crate::model::TABLE2`], with
//! its velocity noise) with a warning: when identification fails, or neither method gives a
//! determined model ([`crate::analyze::psd_undetermined`], ML's rule), or ML's first-order fit
//! behind a selected second order is not determined.
//! A selected second order is used as it is, unless its slowest decay is a time constant
//! longer than the record: then the method's first-order fit, with `gm2_preferred`.
//!
//! # The augmented state and its exact update
//!
//! ```text
//! (5)  x_a = [p, v, a, ξ] (4 states for GM1, 5 for GM2),  Φ_a = diag(Φ, Φ_e),  Q_a = diag(Q, Q_e)
//! (6)  z = H x_a + n,  H = [[1, 0, 0, cᵀ], [0, 1, 0, 0ᵀ]],  n ~ N(0, R),  R = diag(W, D)
//! (7)  Σ = H P⁻ Hᵀ + R,  K = P⁻ Hᵀ Σ⁻¹,  x⁺ = x⁻ + K(z − H x⁻),
//!      P⁺ = (I − KH) P⁻ (I − KH)ᵀ + K R Kᵀ   (Joseph form, [`super::step::Gauss::update`])
//! ```
//!
//! With a white floor (W > 0) this is the ordinary Kalman filter. Without one (W = 0) the
//! position row is a perfect measurement and R is singular, but (7) stays exact: it needs Σ⁻¹,
//! not R⁻¹, and Σ ≻ 0 whenever P⁻ ≻ 0 (H has full row rank). P⁻ ≻ 0 holds at every update:
//!
//! ```text
//! (8)  P⁻(k) = Φ_a P⁺(k−1) Φ_aᵀ + Q_a ⪰ Q_a ≻ 0
//! ```
//!
//! because Q ≻ 0 for q, Δt > 0, V > 0, and I − Φ_eΦ_eᵀ ≻ 0 for a stable second order (the
//! spectral norm of Φ_e is below 1 in the stationary basis); at k = 0 and after a gap P⁻ is
//! the prior or a prediction, positive definite too. (7) is then the conditional mean and
//! covariance of the jointly Gaussian x_a and z, for any R ⪰ 0; the Joseph form equals
//! P⁻ − KΣKᵀ for this gain and stays symmetric positive semi-definite. P⁺ is singular when
//! W = 0 (h x_a = z_pos is known exactly, h = [1, 0, 0, cᵀ]: P⁺hᵀ = 0), which no step
//! inverts: only Σ (here) and P⁻ (in the smoother, (8)) are. No pseudo-inverse is needed.
//!
//! **With q = 0** Q is zero and (8) only gives P⁻ ⪰ Q_a = diag(0, Q_e), yet both inverses stay
//! defined. Σ: the position row of H Q_a Hᵀ is cᵀQ_e c = V > 0 for GM1 (cᵀ(I − Φ_eΦ_eᵀ)c > 0
//! for GM2), the velocity row adds D > 0, and H Q_a Hᵀ has no cross term (the velocity row
//! does not see ξ), so Σ ⪰ diag(cᵀQ_e c + W, D) ≻ 0 whatever P⁺ is. P⁻, by induction: if
//! P⁻(k) ≻ 0, an update with W = 0 leaves P⁺ singular only along hᵀ (one exact row: the null
//! space of P⁺ is span hᵀ; with W > 0 P⁺ ≻ 0), and uᵀP⁻(k+1)u = 0 would need u = [u_x, 0]
//! (Q_e ≻ 0) with Φ_aᵀu = [Φᵀu_x, 0] ∥ hᵀ = [1, 0, 0, c]: impossible, c ≠ 0. So P⁻ ≻ 0 at
//! every step, though no longer bounded below: its kinematic block shrinks as the trajectory
//! is learnt (a conditioning the smoother's Cholesky reports, per axis, should it fail).
//!
//! **GM1 without a white floor** keeps the hybrid filter of [`super`] (measurement
//! differencing y = z_pos(k) − Ψ z_pos(k−1) with H, R, S of its module docs, the position row
//! alone when there is no velocity) between consecutive positions, and (7) at k = 0 and after
//! a gap: the same estimates as (7) throughout in exact arithmetic (tests/filter_log.rs checks
//! both against the joint Gaussian), and the same numbers as before second orders were
//! filtered. With a white floor differencing would leave the noise w(k) − Ψw(k−1), correlated
//! from one epoch to the next, so (7) is used at every epoch.
//!
//! # The filter through a real log
//!
//! Per grid epoch k (NaN = missing), after the time update from k−1 (none at k = 0, where the
//! prior holds: p ~ N(0, P0_pp), v ~ N(0, P0_vv), a ~ N(0, P0_aa), ξ ~ N(0, P_e)):
//!
//! ```text
//! (9)  position and velocity: (7) with both rows; position alone: its row, R = W;
//!      velocity alone: H = [0, 1, 0, 0ᵀ], R = D; nothing: no update (the prediction holds)
//! ```
//!
//! (for GM1 without a white floor, a position that follows one is the hybrid's differenced
//! update instead). A position after a gap in the positions counts as a **restart**: the
//! augmented state has carried ξ through the gap (its prediction decays by Φ_e per epoch
//! towards the stationary P_e) and the update is (7) again.
//!
//! Each forward posterior is E[x_a(k) | all measurements up to k], so the Rauch–Tung–Striebel
//! backward pass ([`super::smoother::rts`]) smooths the whole log, gaps included. The naive
//! filter (e + w treated as white with variance σ² + W, σ² the stationary variance of e) runs
//! on the same epochs for comparison.
//!
//! # Errors against the mean
//!
//! For a static log the true position is (nearly) constant, so the mean of the raw positions
//! stands for it: `rms` holds, over the epochs with a position, the RMS of raw, filtered,
//! smoothed and naive positions minus that mean (meaningful for static logs only).

use std::collections::BTreeMap;

use nalgebra::{Matrix1, Matrix2, SMatrix, SVector, Vector1, Vector2};
use serde::{Deserialize, Serialize};

use super::step::Gauss;
use super::{smoother, AxisModel as AxisModel3, Method as Filter};
use crate::analyze::{self, AnalyzeOptions, Identification};
use crate::ensemble::Member;
use crate::codes::{Method, Warning, WarningCode as W};
use crate::fit::FitOptions;
use crate::grid::{self, AxisGrid};
use crate::model::{AxisModel, Gm1, Gm2, ModelKind, TABLE2};
use crate::psd::PsdOptions;
use crate::series::{Axis, Series, Summary};
use crate::units;

/// Default jerk PSD of the log filter (m²/s⁵): see the module docs.
pub const DEFAULT_Q: f64 = 1e-4;
/// Default prior variances of p, v, a (m², m²/s², m²/s⁴): position unknown to 100 m, velocity
/// to 1 m/s, acceleration to 0.1 m/s².
pub const DEFAULT_P0: [f64; 3] = [1e4, 1.0, 1e-2];
/// Largest grid a log filter takes per axis (20 numbers per epoch kept for the smoother).
pub const MAX_EPOCHS: usize = 20_000_000;

/// One value per axis, each optional.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields, bound(deserialize = "T: Deserialize<'de>"))]
pub struct PerAxis<T> {
    pub north: Option<T>,
    pub east: Option<T>,
    pub up: Option<T>,
}

impl<T> Default for PerAxis<T> {
    fn default() -> Self {
        PerAxis { north: None, east: None, up: None }
    }
}

impl<T: Copy> PerAxis<T> {
    pub fn get(&self, i: usize) -> Option<T> {
        [self.north, self.east, self.up][i]
    }
}

/// Options of [`filter_log`] (JSON / wasm object fields). Defaults: models from
/// identification, q = [`DEFAULT_Q`], P0 = [`DEFAULT_P0`], the smoother and the naive filter on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilterLogOptions {
    pub reference: Option<crate::geodesy::Geodetic>,
    pub ignore_checksums: bool,
    pub include_estimated: bool,
    pub from: Option<crate::epochs::TimeBound>,
    pub to: Option<crate::epochs::TimeBound>,
    /// Position error models by hand (any [`AxisModel`]: first or second order, with a white
    /// floor); an axis without one is identified.
    pub models: PerAxis<AxisModel>,
    /// Velocity noise standard deviations by hand (m/s); an axis without one is identified.
    pub vel_sigma_mps: PerAxis<f64>,
    /// Jerk PSD (m²/s⁵).
    pub q: f64,
    /// Prior variances of p, v, a.
    pub p0: [f64; 3],
    /// Options of the identification (as for `analyze`).
    pub psd: PsdOptions,
    pub fit: FitOptions,
    pub seed: u64,
    pub smoother: bool,
    pub naive: bool,
    /// Against a truth: each axis' q identified from the truth's motion instead of `q`
    /// ([`super::vehicle`]); `q` stays the fallback. Left out of the JSON when false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub q_from_truth: bool,
}

impl FilterLogOptions {
    /// The options of reading the log.
    pub fn log_options(&self) -> crate::LogOptions {
        crate::LogOptions { reference: self.reference, ignore_checksums: self.ignore_checksums, include_estimated: self.include_estimated, from: self.from, to: self.to }
    }
}

impl Default for FilterLogOptions {
    fn default() -> Self {
        FilterLogOptions {
            reference: None,
            ignore_checksums: false,
            include_estimated: false,
            from: None,
            to: None,
            models: PerAxis::default(),
            vel_sigma_mps: PerAxis::default(),
            q: DEFAULT_Q,
            p0: DEFAULT_P0,
            psd: PsdOptions::default(),
            fit: FitOptions::default(),
            seed: 0,
            smoother: true,
            naive: true,
            q_from_truth: false,
        }
    }
}

impl FilterLogOptions {
    /// The options of the identification the filter makes (as `analyze`'s, with ML).
    pub fn analyze_options(&self) -> AnalyzeOptions {
        let o = self;
        AnalyzeOptions { reference: o.reference, ignore_checksums: o.ignore_checksums, include_estimated: o.include_estimated, from: o.from, to: o.to, psd: o.psd.clone(), fit: o.fit.clone(), seed: o.seed, ml: true }
    }

    pub fn validate(&self) -> Result<(), String> {
        if !(self.q.is_finite() && self.q >= 0.0) {
            return Err(format!("q must be a number, 0 or more (m²/s⁵), got {}", self.q));
        }
        if self.p0.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
            return Err(format!("p0 must be three positive variances, got {:?}", self.p0));
        }
        self.reference.as_ref().map_or(Ok(()), crate::geodesy::Geodetic::validate)?;
        crate::psd::validate(&self.psd).map_err(|e| format!("psd: {e}"))?;
        self.fit.validate().map_err(|e| format!("fit: {e}"))?;
        for (i, name) in ["north", "east", "up"].into_iter().enumerate() {
            if let Some(m) = self.models.get(i) {
                ErrorModel::new(&m, 1.0).map_err(|e| format!("models.{name}: {e}"))?;
            }
            if let Some(s) = self.vel_sigma_mps.get(i) {
                if !(s.is_finite() && s > 0.0) {
                    return Err(format!("vel_sigma_mps.{name} must be a positive number, got {s}"));
                }
            }
        }
        Ok(())
    }
}

/// Where a model (or a velocity noise) the filter uses comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(into = "&'static str")]
pub enum ModelSource {
    /// From the log's identification, the PSD fit.
    Identified,
    /// From the log's identification, maximum likelihood (where the PSD fit's β is not
    /// determined: `analyze::MethodUsed`).
    Ml,
    /// From the options.
    Given,
    /// The paper's fallback, [`TABLE2`].
    Table2,
}

impl ModelSource {
    pub fn code(self) -> &'static str {
        match self {
            ModelSource::Identified => "identified",
            ModelSource::Ml => "ml",
            ModelSource::Given => "given",
            ModelSource::Table2 => "table2",
        }
    }
}

impl From<ModelSource> for &'static str {
    fn from(s: ModelSource) -> Self {
        s.code()
    }
}

impl std::fmt::Display for ModelSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.code())
    }
}

/// The error model an axis was filtered with, discretised at its step `dt_s` (module docs,
/// (2)–(3)). In JSON the fields decide the kind, as in [`AxisModel`]'s JSON: `beta_per_s` a
/// first order, `zeta` a second; `white_m` is left out of a first order without a white
/// floor (the JSON of the filter before it took white floors).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ErrorModel {
    Gm1 {
        sigma_m: f64,
        beta_per_s: f64,
        dt_s: f64,
        /// Ψ = e^{−βΔt}.
        psi: f64,
        /// V = σ²(1−Ψ²), m².
        v_m2: f64,
        #[serde(skip_serializing_if = "no_white")]
        white_m: f64,
    },
    Gm2 {
        /// Stationary standard deviation of e (of the correlated part).
        sigma_m: f64,
        a: f64,
        b: f64,
        zeta: f64,
        omega_n_rad_s: f64,
        dt_s: f64,
        /// Φ_e, row-major, in the basis of unit stationary covariance.
        phi: [f64; 4],
        /// Q_e = I − Φ_eΦ_eᵀ, row-major.
        q_e: [f64; 4],
        /// c = [b√P₁₁, a√P₂₂] (m): e = cᵀξ.
        c_m: [f64; 2],
        white_m: f64,
    },
}

fn no_white(w: &f64) -> bool {
    *w == 0.0
}

/// Φ_e, Q_e, c and P_e of (2)–(3), the first m×m (m = 1 or 2) entries used.
struct ErrorBlock {
    m: usize,
    phi: [[f64; 2]; 2],
    q: [[f64; 2]; 2],
    c: [f64; 2],
    p: [[f64; 2]; 2],
}

impl ErrorModel {
    /// The model discretised at `dt_s` (module docs); an error names what is wrong.
    pub fn new(m: &AxisModel, dt_s: f64) -> Result<ErrorModel, String> {
        m.validate()?;
        Ok(match *m {
            AxisModel::Gm1 { sigma_m, beta_per_s, white_m } => {
                if !(sigma_m > 0.0) {
                    return Err("sigma_m must be a positive number".into());
                }
                let psi = (-beta_per_s * dt_s).exp();
                ErrorModel::Gm1 { sigma_m, beta_per_s, dt_s, psi, v_m2: sigma_m * sigma_m * (1.0 - psi * psi), white_m }
            }
            AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, white_m } => {
                if a == 0.0 && b == 0.0 {
                    return Err("a second-order model needs a or b non-zero".into());
                }
                let f = crate::ml::model::scaled_transition(zeta, omega_n_rad_s, dt_s);
                let q = nalgebra::Matrix2::identity() - f * f.transpose();
                let c = crate::ml::model::gm2_output(a, b, zeta, omega_n_rad_s);
                ErrorModel::Gm2 {
                    sigma_m: Gm2 { a, b, zeta, omega_n_rad_s }.variance().sqrt(),
                    a,
                    b,
                    zeta,
                    omega_n_rad_s,
                    dt_s,
                    phi: [f[(0, 0)], f[(0, 1)], f[(1, 0)], f[(1, 1)]],
                    q_e: [q[(0, 0)], 0.5 * (q[(0, 1)] + q[(1, 0)]), 0.5 * (q[(0, 1)] + q[(1, 0)]), q[(1, 1)]],
                    c_m: [c[0], c[1]],
                    white_m,
                }
            }
        })
    }
    pub fn kind(&self) -> ModelKind {
        match self {
            ErrorModel::Gm1 { .. } => ModelKind::Gm1,
            ErrorModel::Gm2 { .. } => ModelKind::Gm2,
        }
    }
    /// Stationary standard deviation of the correlated part e (m).
    pub fn sigma_m(&self) -> f64 {
        match *self {
            ErrorModel::Gm1 { sigma_m, .. } | ErrorModel::Gm2 { sigma_m, .. } => sigma_m,
        }
    }
    pub fn white_m(&self) -> f64 {
        match *self {
            ErrorModel::Gm1 { white_m, .. } | ErrorModel::Gm2 { white_m, .. } => white_m,
        }
    }
    pub fn dt_s(&self) -> f64 {
        match *self {
            ErrorModel::Gm1 { dt_s, .. } | ErrorModel::Gm2 { dt_s, .. } => dt_s,
        }
    }
    fn block(&self) -> ErrorBlock {
        match *self {
            ErrorModel::Gm1 { sigma_m, psi, v_m2, .. } => {
                ErrorBlock { m: 1, phi: [[psi, 0.0], [0.0, 0.0]], q: [[v_m2, 0.0], [0.0, 0.0]], c: [1.0, 0.0], p: [[sigma_m * sigma_m, 0.0], [0.0, 0.0]] }
            }
            ErrorModel::Gm2 { phi, q_e, c_m, .. } => {
                ErrorBlock { m: 2, phi: [[phi[0], phi[1]], [phi[2], phi[3]]], q: [[q_e[0], q_e[1]], [q_e[2], q_e[3]]], c: c_m, p: [[1.0, 0.0], [0.0, 1.0]] }
            }
        }
    }
}

/// The model an axis was filtered with: the error model and the velocity noise.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UsedModel {
    #[serde(flatten)]
    pub error: ErrorModel,
    pub source: ModelSource,
    /// Velocity noise σ_v (m/s) and D = σ_v² (m²/s²); null when the axis has no velocity.
    pub vel_sigma_mps: Option<f64>,
    pub d_m2_s2: Option<f64>,
    /// Null when the axis has no velocity.
    pub vel_source: Option<ModelSource>,
    pub q_m2_s5: f64,
}

/// What [`Rms`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RmsAbout {
    /// Each estimate minus the truth's position at the grid epochs with a truth and a raw
    /// position ([`super::vehicle`]).
    Truth,
}

/// RMS of each estimate (m): without a truth minus the mean of the raw positions (`mean_m`),
/// over the epochs with one (meaningful for a static log); with one (`about: "truth"`) minus
/// the truth ([`super::vehicle`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Rms {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub about: Option<RmsAbout>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_m: Option<f64>,
    pub raw_m: f64,
    pub filtered_m: f64,
    pub smoothed_m: Option<f64>,
    pub naive_m: Option<f64>,
}

/// One axis filtered. The per-epoch columns (grid epochs, NaN where a value is missing) are
/// `t_s` … `naive_sd_m`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct AxisFilterLog {
    pub model: Option<UsedModel>,
    /// The filter that ran: `hybrid` (a first order without a white floor: differencing
    /// between consecutive positions) or `augmented` (the exact update (7) at every epoch).
    pub filter: Option<Filter>,
    pub epochs: usize,
    pub position_epochs: usize,
    pub velocity_epochs: usize,
    /// Ordinary updates after the first (restarts after a gap in the positions).
    pub restarts: usize,
    pub rms: Rms,
    pub warnings: Vec<Warning>,
    pub t_s: Vec<f64>,
    pub raw_m: Vec<f64>,
    pub raw_velocity_mps: Vec<f64>,
    pub filtered_m: Vec<f64>,
    pub filtered_sd_m: Vec<f64>,
    pub velocity_mps: Vec<f64>,
    pub velocity_sd_mps: Vec<f64>,
    pub smoothed_m: Vec<f64>,
    pub smoothed_sd_m: Vec<f64>,
    pub smoothed_velocity_mps: Vec<f64>,
    pub smoothed_velocity_sd_mps: Vec<f64>,
    pub naive_m: Vec<f64>,
    pub naive_sd_m: Vec<f64>,
    /// Against a truth ([`super::vehicle`]; left out without one): the NEES and q of the axis,
    /// and per grid epoch the truth's position, its own σ (NaN where it has none) and each
    /// estimate minus the truth.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub truth: Option<super::vehicle::AxisTruth>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub truth_m: Vec<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub truth_sd_m: Vec<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub raw_truth_error_m: Vec<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub filtered_truth_error_m: Vec<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub smoothed_truth_error_m: Vec<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub naive_truth_error_m: Vec<f64>,
}

/// What [`filter_log`] gives: the log's summary, per axis present the filtered axis, and
/// per axis that could not be filtered the reason.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FilterLog {
    pub summary: Summary,
    pub dt_s: Option<f64>,
    pub options: FilterLogOptions,
    pub axes: BTreeMap<&'static str, AxisFilterLog>,
    pub errors: BTreeMap<&'static str, String>,
    /// Against a truth: the frame the vehicle was filtered in and whether the offsets were
    /// removed ([`super::vehicle`]); left out without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub truth: Option<super::vehicle::FilterTruth>,
}

impl FilterLog {
    /// One row per grid epoch: t_s, then per axis its columns (those switched off left out), empty
    /// where an epoch has no value. `gpsnoise filter --csv` and wasm `filterLogCsv` (the Filter
    /// view's export) write this.
    pub fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let f = self;
        type Col = fn(&AxisFilterLog) -> &Vec<f64>;
        let cols: [(&str, Col); 18] = [
            ("raw_m", |a| &a.raw_m),
            ("raw_velocity_mps", |a| &a.raw_velocity_mps),
            ("filtered_m", |a| &a.filtered_m),
            ("filtered_sd_m", |a| &a.filtered_sd_m),
            ("velocity_mps", |a| &a.velocity_mps),
            ("velocity_sd_mps", |a| &a.velocity_sd_mps),
            ("smoothed_m", |a| &a.smoothed_m),
            ("smoothed_sd_m", |a| &a.smoothed_sd_m),
            ("smoothed_velocity_mps", |a| &a.smoothed_velocity_mps),
            ("smoothed_velocity_sd_mps", |a| &a.smoothed_velocity_sd_mps),
            ("naive_m", |a| &a.naive_m),
            ("naive_sd_m", |a| &a.naive_sd_m),
            ("truth_m", |a| &a.truth_m),
            ("truth_sd_m", |a| &a.truth_sd_m),
            ("raw_truth_error_m", |a| &a.raw_truth_error_m),
            ("filtered_truth_error_m", |a| &a.filtered_truth_error_m),
            ("smoothed_truth_error_m", |a| &a.smoothed_truth_error_m),
            ("naive_truth_error_m", |a| &a.naive_truth_error_m),
        ];
        let axes: Vec<(&str, &AxisFilterLog)> = ["north", "east", "up"].iter().filter_map(|n| f.axes.get(n).map(|a| (*n, a))).collect();
        let n = axes.iter().map(|(_, a)| a.epochs).max().unwrap_or(0);
        let mut head = vec!["t_s".to_owned()];
        for (name, a) in &axes {
            for (c, get) in &cols {
                if !get(a).is_empty() {
                    head.push(format!("{name}_{c}"));
                }
            }
        }
        writeln!(w, "{}", head.join(","))?;
        let t = axes.first().map(|(_, a)| a.t_s.as_slice()).unwrap_or(&[]);
        let mut row = String::new();
        for k in 0..n {
            use std::fmt::Write as _;
            row.clear();
            let _ = write!(row, "{}", t.get(k).copied().unwrap_or(f64::NAN));
            for (_, a) in &axes {
                for (_, get) in &cols {
                    let v = get(a);
                    if !v.is_empty() {
                        let x = v.get(k).copied().unwrap_or(f64::NAN);
                        if x.is_finite() {
                            let _ = write!(row, ",{x}");
                        } else {
                            row.push(',');
                        }
                    }
                }
            }
            writeln!(w, "{row}")?;
        }
        Ok(())
    }
}

const AXES: [Axis; 3] = [Axis::North, Axis::East, Axis::Up];
const VEL: [Axis; 3] = [Axis::VelNorth, Axis::VelEast, Axis::VelUp];

/// Why a selected second-order fit is not used (None: usable): its slowest decay (the slow
/// pole, or ζω_n for complex poles) is slower than the record shows.
fn flagged_gm2(m: &AxisModel, record_s: f64) -> Option<String> {
    let AxisModel::Gm2 { zeta, omega_n_rad_s: wn, .. } = *m else { return None };
    let slowest = crate::ml::model::poles(zeta, wn).map_or(zeta * wn, |p| p[0]);
    (!(slowest * record_s >= 1.0)).then(|| format!("its slow pole {} is a time constant longer than the record ({}): not identified", units::rate(slowest, "rad/s"), units::time(record_s)))
}

/// Reads, identifies (where the options give no model) and filters every axis of a log.
pub fn filter_log(bytes: &[u8], o: &FilterLogOptions) -> FilterLog {
    let (summary, series) = crate::summarize_bytes(bytes, &o.log_options());
    filter_series(summary, &series, o)
}

/// [`filter_log`] on a read log.
pub fn filter_series(summary: Summary, s: &Series, o: &FilterLogOptions) -> FilterLog {
    filter_identified(summary, s, o, None)
}

/// [`filter_series`] with the models of a given identification (an ensemble's,
/// [`crate::ensemble::filter_logs`]) where the options leave them open; `None`: the log's own.
pub fn filter_identified(summary: Summary, s: &Series, o: &FilterLogOptions, identified: Option<&Identification>) -> FilterLog {
    filter_positions(summary, s, s, [o.q; 3], o, identified)
}

/// The filter of every axis of `positions` (and its velocities) with the error models
/// identified on `errors` (the same series for a static log; against a truth, the errors are
/// the log minus the truth and the positions the vehicle's, [`super::vehicle`]), with jerk PSD
/// `q[axis]`. Both series have the same epochs.
pub(crate) fn filter_positions(summary: Summary, errors: &Series, positions: &Series, q: [f64; 3], o: &FilterLogOptions, identified: Option<&Identification>) -> FilterLog {
    let s = positions;
    let mut out = FilterLog { dt_s: summary.interval_s, options: o.clone(), axes: BTreeMap::new(), errors: BTreeMap::new(), summary, truth: None };
    if let Err(e) = o.validate() {
        out.errors.insert("options", e);
        return out;
    }
    let present: Vec<usize> = (0..3).filter(|&i| s.column(AXES[i]).iter().any(|v| v.is_finite())).collect();
    if present.is_empty() {
        out.errors.insert("log", "the log has no position fix".into());
        return out;
    }
    let Some(dt) = out.summary.interval_s else {
        out.errors.insert("log", "the log has no regular sampling interval (fewer than two epochs on its time line)".into());
        return out;
    };
    // Identification only where the options leave something open.
    let has_vel = |i: usize| s.column(VEL[i]).iter().any(|v| v.is_finite());
    let need = present.iter().any(|&i| o.models.get(i).is_none() || (has_vel(i) && o.vel_sigma_mps.get(i).is_none()));
    let own = (need && identified.is_none()).then(|| analyze::identify(&[Member { file: "", summary: &out.summary, series: errors }], &o.analyze_options()));
    let analysis = identified.or(own.as_ref());
    for &i in &present {
        let name = AXES[i].name();
        let mut warnings = Vec::new();
        // The axis on its own grid (an axis may be sampled more slowly than the log, e.g. 1 Hz
        // heights in a 10 Hz log), the grid analyze identified it on: its interval is the
        // filter's step.
        let on_grid = grid::axis_on_grid(&out.summary, s, AXES[i]);
        let dt_own = on_grid.as_ref().map_or(dt, |g| g.dt_s);
        let (model, source) = match o.models.get(i) {
            Some(m) => (m, ModelSource::Given),
            None => {
                let a = analysis.expect("identified");
                // The identification's selected model (with its white floor) unless flagged; a
                // flagged second order gives way to the first-order fit.
                let why = match (a.fits.get(name), a.errors.get(name)) {
                    // The axis' model by analyze's one rule (`method_used`). A second order whose
                    // slowest decay the record does not hold gives way to that method's first-order
                    // fit, when it is determined.
                    (Some(f), _) => match f.model_used() {
                        Some((method, m)) => {
                            let source = if method == Method::Psd { ModelSource::Identified } else { ModelSource::Ml };
                            let gm2_why = flagged_gm2(&m, f.fit.record_s);
                            let chosen = match &gm2_why {
                                None => Ok(m),
                                Some(why) => {
                                    let g1 = match method {
                                        Method::Psd => f.fit.gm1.as_ref().filter(|g| analyze::psd_undetermined(g, dt_own).is_none()).map(|g| AxisModel::Gm1 { sigma_m: g.sigma_m, beta_per_s: g.beta_per_s, white_m: g.white_m }),
                                        Method::Ml => f.ml.as_ref().and_then(|ml| ml.gm1.as_ref()).filter(|g| analyze::ml_model_undetermined(g).is_none()).map(|g| g.axis_model()),
                                    };
                                    match g1 {
                                        Some(g1) => {
                                            warnings.push(Warning::new(W::Gm2Preferred, format!("identification prefers the second-order model, but {why}: the filter uses the first-order fit")));
                                            Ok(g1)
                                        }
                                        None => Err(format!("the second order is not usable ({why}) and the first-order fit is not determined")),
                                    }
                                }
                            };
                            chosen.map(|m| {
                                if method == Method::Psd {
                                    warnings.extend(
                                        f.fit.warnings.iter().filter(|w| w.model == Some(m.kind())).map(|w| Warning { message: format!("identification: {}", w.message), ..w.clone() }),
                                    );
                                }
                                (m, source)
                            })
                        }
                        None => Err(f.method_used.why.message.clone()),
                    },
                    (None, Some(e)) => Err(e.clone()),
                    (None, None) => Err("not identified".into()),
                };
                match why {
                    Ok(v) => v,
                    Err(why) => {
                        let Gm1 { sigma_m: s, beta_per_s: b } = TABLE2.axes()[i];
                        warnings.push(Warning::new(
                            W::Table2Used,
                            format!("identification of the {name} error failed ({why}): the paper's Table 2 model (σ = {}, β = {}) is used instead", units::length(s), units::rate(b, "/s")),
                        ));
                        (AxisModel::gm1(s, b), ModelSource::Table2)
                    }
                }
            }
        };
        let vel = if has_vel(i) {
            Some(match o.vel_sigma_mps.get(i) {
                Some(v) => (v, ModelSource::Given),
                None => {
                    let a = analysis.expect("identified");
                    let vname = &VEL[i].name()[4..];
                    match a.velocity_noise.get(vname) {
                        Some(vn) if vn.flatness.sigma.is_finite() && vn.flatness.sigma > 1e-4 => {
                            if !vn.flatness.flat {
                                warnings.push(Warning::new(W::VelocityNotWhite, format!(
                                    "the {vname} velocity noise is not white (PSD slope {:.1} ± {:.1} dB/decade); the filter takes it as white",
                                    vn.flatness.slope_db_per_decade, vn.flatness.slope_db_per_decade_se
                                )));
                            }
                            (vn.flatness.sigma, ModelSource::Identified)
                        }
                        other => {
                            let why = match other {
                                Some(vn) => format!("its standard deviation is {}, too small to be noise (a receiver that reports 0 when still?)", units::speed(vn.flatness.sigma)),
                                None => a.errors.get(VEL[i].name()).cloned().unwrap_or_else(|| "not identified".into()),
                            };
                            let v = TABLE2.vel_sigma_mps;
                            warnings.push(Warning::new(W::VelocityNotIdentified, format!("the {vname} velocity noise could not be identified ({why}): σ_v = {v} m/s (the paper's) is used")));
                            (v, ModelSource::Table2)
                        }
                    }
                }
            })
        } else {
            None
        };
        if vel.is_none() {
            warnings.push(Warning::new(
                W::NoVelocity,
                format!("the log has no {} velocity: {name} is filtered from its positions alone", if i == 2 { "vertical (PUBX,00)" } else { "horizontal (RMC/VTG)" }),
            ));
        }
        // The axis on its own grid, the velocity on the same grid.
        let r = on_grid.and_then(|AxisGrid { values: z, dt_s: dt_axis, off_grid: off }| {
            if off > 0 {
                warnings.push(Warning::new(W::OffGrid, format!("{off} epochs off the regular grid were left out")));
            }
            if dt_axis != dt {
                warnings.push(Warning::new(W::SlowerAxis, format!("{name} is sampled every {dt_axis} s, more slowly than the log ({dt} s): filtered on its own grid")));
            }
            let zv = match vel {
                Some(_) => grid::on_grid(&s.t_s, s.column(VEL[i]), dt_axis).map_err(|e| e.to_string())?.0,
                None => vec![f64::NAN; z.len()],
            };
            let zv = if zv.len() == z.len() { zv } else { vec![f64::NAN; z.len()] };
            let model = UsedModel {
                error: ErrorModel::new(&model, dt_axis)?,
                source,
                vel_sigma_mps: vel.map(|v| v.0),
                d_m2_s2: vel.map(|v| v.0 * v.0),
                vel_source: vel.map(|v| v.1),
                q_m2_s5: q[i],
            };
            filter_axis(&z, &zv, &model, o)
        });
        match r {
            Ok(mut a) => {
                warnings.append(&mut a.warnings);
                // What the receiver did (moving, held), said again for every axis.
                warnings.extend(out.summary.warnings.iter().cloned());
                a.warnings = warnings;
                out.axes.insert(name, a);
            }
            Err(e) => {
                out.errors.insert(name, e);
            }
        }
    }
    out
}

/// Filters one axis on its grid: `z` positions and `zv` velocities (NaN = missing), both of
/// the same length.
pub fn filter_axis(z: &[f64], zv: &[f64], m: &UsedModel, o: &FilterLogOptions) -> Result<AxisFilterLog, String> {
    let n = z.len();
    if zv.len() != n {
        return Err(format!("{} positions but {} velocities", n, zv.len()));
    }
    if n > MAX_EPOCHS {
        return Err(format!("{n} epochs on the grid: more than the {MAX_EPOCHS} the filter takes"));
    }
    match m.error {
        ErrorModel::Gm1 { .. } => filter_augmented::<4>(z, zv, m, o),
        ErrorModel::Gm2 { .. } => filter_augmented::<5>(z, zv, m, o),
    }
}

/// The hybrid's differenced update of a GM1 error without a white floor (module docs):
/// H, R, S of both rows and of the position row alone.
struct Differencing<const N: usize> {
    psi: f64,
    h: SMatrix<f64, 2, N>,
    r: Matrix2<f64>,
    s: SMatrix<f64, N, 2>,
}

/// [`filter_axis`] with N = 3 + the error model's states (module docs, (5)–(9)).
fn filter_augmented<const N: usize>(z: &[f64], zv: &[f64], m: &UsedModel, o: &FilterLogOptions) -> Result<AxisFilterLog, String> {
    let n = z.len();
    let e = m.error.block();
    assert_eq!(3 + e.m, N, "the error model's states");
    let d = m.d_m2_s2.unwrap_or(TABLE2.vel_sigma_mps * TABLE2.vel_sigma_mps);
    let dt = m.error.dt_s();
    let w_var = m.error.white_m().powi(2);
    let (sigma_m, psi) = (m.error.sigma_m(), e.phi[0][0]);
    // The kinematic model of super (its v and Ψ only matter to the GM1 hybrid's matrices).
    let am = AxisModel3 { dt_s: dt, q: m.q_m2_s5, d, v: e.q[0][0], psi };
    am.validate_zero_q()?;
    let q3 = am.q_matrix();
    // (5): Φ_a, Q_a, the position row h and the prior.
    let (mut phi_a, mut q_a) = (SMatrix::<f64, N, N>::zeros(), SMatrix::<f64, N, N>::zeros());
    phi_a.fixed_view_mut::<3, 3>(0, 0).copy_from(&am.phi());
    q_a.fixed_view_mut::<3, 3>(0, 0).copy_from(&q3);
    let mut h_pos = SMatrix::<f64, 1, N>::zeros();
    h_pos[0] = 1.0;
    let mut g = Gauss::<N> { x: SVector::zeros(), p: SMatrix::zeros() };
    for i in 0..3 {
        g.p[(i, i)] = o.p0[i];
    }
    for i in 0..e.m {
        h_pos[3 + i] = e.c[i];
        for j in 0..e.m {
            phi_a[(3 + i, 3 + j)] = e.phi[i][j];
            q_a[(3 + i, 3 + j)] = e.q[i][j];
            g.p[(3 + i, 3 + j)] = e.p[i][j];
        }
    }
    let mut h_vel = SMatrix::<f64, 1, N>::zeros();
    h_vel[1] = 1.0;
    let mut c2 = SMatrix::<f64, 2, N>::zeros();
    c2.set_row(0, &h_pos);
    c2.set_row(1, &h_vel);
    let r2 = Matrix2::new(w_var, 0.0, 0.0, d);
    let diff = (e.m == 1 && w_var == 0.0).then(|| {
        let (h, r, s) = am.hybrid_matrices(false);
        Differencing::<N> { psi, h: SMatrix::from_fn(|i, j| h[(i, j)]), r, s: SMatrix::from_fn(|i, j| s[(i, j)]) }
    });
    let diff1 = diff.as_ref().map(|df| (df.h.fixed_view::<1, N>(0, 0).into_owned(), Matrix1::new(df.r[(0, 0)]), df.s.fixed_view::<N, 1>(0, 0).into_owned()));
    // The naive filter: e + w as white noise of variance σ² + W.
    let e_var = sigma_m * sigma_m + w_var;
    let mut naive = Gauss::<3> { x: nalgebra::Vector3::zeros(), p: nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::from(o.p0)) };
    let nh = SMatrix::<f64, 2, 3>::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let nr = Matrix2::new(e_var, 0.0, 0.0, d);
    let nh_pos = SMatrix::<f64, 1, 3>::new(1.0, 0.0, 0.0);
    let nh_vel = SMatrix::<f64, 1, 3>::new(0.0, 1.0, 0.0);

    let filter = if diff.is_some() { Filter::Hybrid } else { Filter::Augmented };
    let mut a = AxisFilterLog { model: Some(m.clone()), filter: Some(filter), epochs: n, ..Default::default() };
    let col = || Vec::with_capacity(n);
    (a.filtered_m, a.filtered_sd_m, a.velocity_mps, a.velocity_sd_mps) = (col(), col(), col(), col());
    let mut fw: Vec<Gauss<N>> = if o.smoother { Vec::with_capacity(n) } else { Vec::new() };
    let mut prev_pos = false;
    let mut started = false;
    let singular = |k: usize| format!("epoch {k}: innovation covariance not positive definite (check the model)");
    for k in 0..n {
        let (zp, zvk) = (z[k], zv[k]);
        let (has_p, has_v) = (zp.is_finite(), zvk.is_finite() && m.d_m2_s2.is_some());
        if k > 0 {
            // The structured time update of super for the first order, the dense one else.
            if N == 4 {
                g.predict_cwnj(dt, psi, &q_a);
            } else {
                g.predict(&phi_a, &q_a);
            }
            naive.predict_cwnj(dt, psi, &q3);
        }
        let restart = has_p && !prev_pos;
        if restart {
            a.restarts += started as usize;
            started = true;
        }
        // (9), or the hybrid's differenced update between consecutive positions.
        let ok = match (has_p, has_v, &diff, &diff1) {
            (true, true, Some(df), _) if !restart => g.update_correlated(&Vector2::new(zp - df.psi * z[k - 1], zvk), &df.h, &df.r, &df.s).is_some(),
            (true, false, Some(df), Some((h1, r1, s1))) if !restart => g.update_correlated(&Vector1::new(zp - df.psi * z[k - 1]), h1, r1, s1).is_some(),
            (true, true, ..) => g.update(&Vector2::new(zp, zvk), &c2, &r2).is_some(),
            (true, false, ..) => g.update(&Vector1::new(zp), &h_pos, &Matrix1::new(w_var)).is_some(),
            (false, true, ..) => g.update(&Vector1::new(zvk), &h_vel, &Matrix1::new(d)).is_some(),
            (false, false, ..) => true,
        };
        if !ok {
            return Err(singular(k));
        }
        if o.naive {
            let ok = match (has_p, has_v) {
                (true, true) => naive.update(&Vector2::new(zp, zvk), &nh, &nr).is_some(),
                (true, false) => naive.update(&Vector1::new(zp), &nh_pos, &Matrix1::new(e_var)).is_some(),
                (false, true) => naive.update(&Vector1::new(zvk), &nh_vel, &Matrix1::new(d)).is_some(),
                (false, false) => true,
            };
            if !ok {
                return Err(format!("naive filter: {}", singular(k)));
            }
            a.naive_m.push(naive.x[0]);
            a.naive_sd_m.push(naive.p[(0, 0)].max(0.0).sqrt());
        }
        prev_pos = has_p;
        a.position_epochs += has_p as usize;
        a.velocity_epochs += has_v as usize;
        a.filtered_m.push(g.x[0]);
        a.filtered_sd_m.push(g.p[(0, 0)].max(0.0).sqrt());
        a.velocity_mps.push(g.x[1]);
        a.velocity_sd_mps.push(g.p[(1, 1)].max(0.0).sqrt());
        if o.smoother {
            fw.push(g);
        }
    }
    if o.smoother {
        let (xs, ps) = smoother::rts(&fw, &phi_a, &q_a)?;
        drop(fw);
        a.smoothed_m = xs.iter().map(|x| x[0]).collect();
        a.smoothed_velocity_mps = xs.iter().map(|x| x[1]).collect();
        a.smoothed_sd_m = ps.iter().map(|p| p[(0, 0)].max(0.0).sqrt()).collect();
        a.smoothed_velocity_sd_mps = ps.iter().map(|p| p[(1, 1)].max(0.0).sqrt()).collect();
    }
    a.t_s = (0..n).map(|k| k as f64 * dt).collect();
    a.raw_m = z.to_vec();
    a.raw_velocity_mps = zv.to_vec();
    // Errors against the mean of the raw positions, over the epochs with a position.
    let idx: Vec<usize> = (0..n).filter(|&k| z[k].is_finite()).collect();
    let mean = idx.iter().map(|&k| z[k]).sum::<f64>() / idx.len().max(1) as f64;
    let rms = |c: &[f64]| (idx.iter().map(|&k| (c[k] - mean).powi(2)).sum::<f64>() / idx.len().max(1) as f64).sqrt();
    a.rms = Rms {
        about: None,
        mean_m: Some(mean),
        raw_m: rms(z),
        filtered_m: rms(&a.filtered_m),
        smoothed_m: o.smoother.then(|| rms(&a.smoothed_m)),
        naive_m: o.naive.then(|| rms(&a.naive_m)),
    };
    Ok(a)
}
