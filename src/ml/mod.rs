//! Exact maximum likelihood of Gauss–Markov error models on gap-riddled records.
//!
//! The paper's PSD fit ([`crate::fit`]) needs segments that never straddle a gap, so on a record
//! broken by short outages it sees only what varies within a few hundred seconds. The
//! likelihood has no such limit: it uses every sample, and the gaps cost only the information
//! they hold. Measured results are in docs/ml.md.
//!
//! # Models
//! One axis' record y(k) = y(kΔt) on its regular grid (NaN where missing) is
//! y(k) = μ + z(k) + v(k): an unknown constant mean μ, a stationary correlated error z and
//! white noise v ~ N(0, w²) (the `+ white` models; w = 0 otherwise). z is
//! - `gm1`: a first-order Gauss–Markov process, R(τ) = σ²e^{−β|τ|}, or
//! - `gm2`: the paper's eq. 9, the output of G(s) = (a s + b)/(s² + 2ζω_n s + ω_n²) driven by
//!   white noise of unit two-sided PSD (the convention of [`crate::sim::Gm2`]):
//!   ξ'' + 2ζω_n ξ' + ω_n² ξ = u, z = b ξ + a ξ', stationary covariance of [ξ, ξ']
//!   P = diag(P₁₁, P₂₂) = diag(1/(4ζω_n³), 1/(4ζω_n)), σ² = b²P₁₁ + a²P₂₂.
//!
//! # State-space forms (exact discretisation)
//! In a state basis whose stationary covariance is the identity,
//! x(k+1) = Φx(k) + w(k), w ~ N(0, Q), y(k) = μ + cᵀx(k) + v(k):
//! - GM1: x = z/σ, Φ = Ψ = e^{−βΔt}, Q = 1 − Ψ² (as `−expm1(−2βΔt)`), c = σ;
//! - GM2: x = [ξ/√P₁₁, ξ'/√P₂₂], Φ = D⁻¹e^{AΔt}D with e^{AΔt} the closed form
//!   [`crate::fit::gm2_transition`] of A = [[0, 1], [−ω_n², −2ζω_n]] and D = diag(√P₁₁, √P₂₂),
//!   c = [b√P₁₁, a√P₂₂] (|c|² = σ²), and Q = I − ΦΦᵀ: the stationarity identity
//!   P = ΦPΦᵀ + Q_d, which equals Van Loan's ∫₀^Δt e^{As}BBᵀe^{Aᵀs} ds (the simulator's) exactly.
//!   Its rounding error is about ε relative to the stationary variance, so the innovation
//!   variance F keeps about ε/F relative accuracy (F in units of σ²): below 10⁻¹⁰ unless the
//!   one-step prediction is better than 10⁻⁶ of the variance, which a white floor prevents.
//!
//! # Gaps
//! A missing sample is a prediction without an update: x⁻ ← Φx⁻, P ← ΦPΦᵀ + Q. The filter then
//! gives the exact likelihood of the samples present (the missing ones marginalised out, which is
//! what dropping their rows and columns from the dense covariance does): no interpolation, no
//! sample dropped, nothing restarted. Leading and trailing missing samples change nothing.
//!
//! # Mean: a diffuse constant (restricted likelihood)
//! μ is a constant state with a diffuse prior, computed by de Jong's augmented filter: the
//! filter (stationary start x⁻(0) ~ N(0, I)) runs on y and on the mean's regressor 1 with the
//! same gain, giving innovations e_y(k), e_1(k) of variance F(k); with S_11 = Σe_1²/F,
//! S_1y = Σe_1e_y/F, S_yy = Σe_y²/F over the n samples present, the GLS mean is
//! μ̂ = S_1y/S_11 (standard error 1/√S_11) and
//!
//!   −ln L_R = ½[(n − 1) ln 2π + Σ ln F + ln S_11 + S_yy − S_1y²/S_11],
//!
//! the limit of the likelihood with μ ~ N(0, κ) as κ → ∞ (after adding ½ ln 2πκ), which is the
//! restricted (REML) likelihood of the n − 1 contrasts of the record. Why diffuse and not
//! profiled: a static log's mean is unknown and has no prior, and on records only a few time
//! constants long the mean takes much of the slow variance. Removing the sample mean first, or
//! profiling μ out (the same as using the GLS mean as if known), treats that share as absent
//! and biases σ down and β up; the restricted likelihood accounts for the one degree of freedom
//! the mean costs (the correction is ln S_11, whose scale is that of Var μ̂). The record is
//! centred on its sample mean before filtering only to spare S_yy − S_1y²/S_11 a cancellation:
//! L_R is exactly invariant under y → y − c (the regressor absorbs any constant), and μ̂ is
//! reported about the raw values.
//!
//! # Parameters and search
//! The natural log-parameters θ are fit.rs's: GM1 (ln σ, ln β[, ln w]), GM2 (ln a, ln b, ln ω_n,
//! ln ζ[, ln w]). The search runs on ψ, θ with the scale profiled out: multiplying every
//! variance by s² multiplies F by s² and leaves the innovations alone, so
//! ŝ² = (S_yy − S_1y²/S_11)/(n − 1) and
//! −ln L_R(ψ) = ½[(n − 1)(ln 2π + ln ŝ² + 1) + Σ ln F + ln S_11] for the model of unit σ.
//! GM1 ψ = (ln β[, ln w/σ]) and GM2 ψ = (ln ω_n, ln ζ, ln a/b[, ln w/σ]): one dimension fewer.
//! Nelder–Mead (from the best start, the best two for GM1 + white; to 10⁻⁶ in −ln L and 10⁻⁴ in
//! ψ, far inside any standard error) runs within a region (`search::Region`: rates and poles
//! from 10⁻³ of the inverse span to ten times Nyquist, ζ in [0.02, 10⁴], the zero b/a within
//! 100 times that, w/σ in [10⁻⁶, 10³]); a model ending within 10⁻³ of a limit says so
//! (`at_limit`). Starts: GM1 from a grid of four rates per decade; GM1 + white from GM1's β with
//! w/σ = 10⁻³, 0.1, 0.5 and from 3β with 0.5; GM2 from GM1's and GM1 + white's β as slow pole
//! with fast poles 10, 100, 1000 β and the zero at or above the fast pole (the zero at the fast
//! pole cancels it: GM1 itself, so GM2 is never worse); GM2 + white from GM1 + white's poles and
//! from GM2; each also from the given models
//! ([`MlOptions::starts`], e.g. the PSD fit's).
//!
//! # Standard errors (observed information)
//! Cov θ̂ = H⁻¹, H the central-difference Hessian (step 10⁻³) of −ln L_R in θ. A parameter whose
//! information H_ii is below 10⁻² (a factor e in it moves ln L by less than 0.005: a white floor
//! or a GM2 zero negligible at its estimate, where ∂Σ/∂θ_i → 0) is held at its estimate: its
//! row and column are left out of the inversion and are zero in Cov θ̂, it has no standard
//! error (`parameter_flat`), and the others' are conditional on it. At the maximum the
//! gradient vanishes, so the inverse Hessian in the natural parameters is D H⁻¹ D with
//! D = diag(e^θ): se(β) = β se(ln β) and so on. Derived quantities (σ of GM2, τ_e, the poles)
//! take the delta method, gᵀ Cov θ̂ g with g their central-difference gradient in θ. The mean's
//! standard error is 1/√S_11.
//!
//! # Cramér–Rao bound (expected information)
//! I(θ) = ½ tr(Σ⁻¹∂ᵢΣ Σ⁻¹∂ⱼΣ), the Fisher information of this record with its gaps, is the
//! Hessian at θ' = θ of E_θ[−ln L(θ')] (the information inequality: that expectation is
//! smallest at θ' = θ). The expectation is computed exactly in O(n) by propagating the joint
//! second moments of the true state and the θ'-filter's prediction (`filter`); it leaves the
//! mean out, which is exact for the bound because the mean's information block is decoupled
//! (∂Σ/∂μ = 0). `cramer_rao` holds the bounds on σ and τ_e (delta method on I(θ̂)⁻¹) beside the
//! AR(1) form of [`crate::plan::beta_bound`] with β = 1/τ_e and the n samples present. That form
//! knows no white floor, no second order and no gaps: it is optimistic with a white floor (by a
//! few per cent for realistic floors, 15 % for one as large as σ), pessimistic with short gaps
//! (which cost β almost nothing), and either with a second order (docs/ml.md).
//!
//! # Choice
//! AICc = −2 ln L_R + 2k + 2k(k + 1)/(n − k − 1) with k the model's parameters plus the mean
//! (every model has the same mean, so the restricted likelihoods compare). Among the models
//! whose information is positive definite and whose σ and τ_e are determined (standard error
//! below half the value; failing that, among all with a positive-definite information, then
//! all, with `no_determined_model`), the one selected has the fewest parameters within 2 of the
//! lowest AICc (a difference below 2 is no evidence; the PSD fit asks the same of its second
//! order).
//!
//! # Correlation time
//! τ_e is the first lag where the correlated part's autocorrelation falls to 1/e: 1/β for
//! GM1; for GM2 the root of cᵀΦ(τ)c/cᵀc = 1/e from the closed-form transition over τ (the
//! white floor is not part of it), which compares models of different order at a glance.
//!
//! # Cost
//! One evaluation is one pass, O(n), fixed-size nalgebra (1×1 or 2×2), no allocation per step.
//! Within a run of samples the gain settles to its floating-point fixed point (`filter`): it is
//! then kept until the next gap, which leaves two state updates per sample (one once the mean's
//! regressor has settled too); the gains after a gap that follows a settled gain depend only on
//! the gap's length and are computed once per length. A model near a pole–zero cancellation
//! (a second order fitted to a first-order process) has a slowly converging Riccati recursion
//! whose gain may never settle within a run: such evaluations cost a covariance step per sample.

mod filter;
pub(crate) mod model;
mod optim;
mod search;

use crate::codes::{Warning, WarningCode};
use crate::model::ModelKind;
use serde::{Deserialize, Serialize};

use crate::fit::{Kind, ModelChoice};
use crate::model::AxisModel;
use filter::{expected_of, sums_of, Data};
use model::{poles, theta_of, theta_of_model};
use optim::{covariance, delta_sd, gradient, hessian, Covariance};
use search::{profile, search, Found, Region, Wanted};

/// Options of [`fit_ml`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MlOptions {
    /// Which orders to fit (`auto`: both).
    pub model: ModelChoice,
    /// With a white floor, without, or both (None).
    pub white: Option<bool>,
    /// Starting models (e.g. the PSD fit's), each used for the models of its order.
    pub starts: Vec<AxisModel>,
}

impl MlOptions {
    /// Refuses a starting model that is no model.
    pub fn validate(&self) -> Result<(), String> {
        self.starts.iter().try_for_each(|m| m.validate().map_err(|e| format!("starts: {e}")))
    }
}

/// The order-specific parameters, with standard errors.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Order {
    Gm1 {
        beta_per_s: f64,
        beta_per_s_se: f64,
    },
    Gm2 {
        a: f64,
        a_se: f64,
        b: f64,
        b_se: f64,
        zeta: f64,
        zeta_se: f64,
        omega_n_rad_s: f64,
        omega_n_rad_s_se: f64,
        /// Real poles ω_n(ζ ∓ √(ζ² − 1)) when ζ ≥ 1, rad/s.
        poles_rad_s: Option<[f64; 2]>,
        poles_rad_s_se: Option<[f64; 2]>,
    },
}

/// Cramér–Rao bounds (from the expected information of this record's likelihood) and the AR(1)
/// form for comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CramerRao {
    pub sigma_m_sd: f64,
    pub tau_e_s_sd: f64,
    /// tau_e_s_sd/tau_e_s; for GM1 also the bound on sd(β̂)/β.
    pub tau_e_rel_sd: f64,
    /// [`crate::plan::beta_bound`] at β = 1/τ_e for the samples present: first order, no white
    /// floor, no gaps.
    pub tau_e_rel_sd_ar1: f64,
}

/// One model fitted by maximum likelihood.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MlModel {
    pub kind: Kind,
    /// Stationary standard deviation of the correlated part.
    pub sigma_m: f64,
    pub sigma_m_se: f64,
    /// The white floor's standard deviation (0 without one).
    pub white_m: f64,
    pub white_m_se: f64,
    /// Correlation time: the first lag where the correlated part's autocorrelation is 1/e.
    pub tau_e_s: f64,
    pub tau_e_s_se: f64,
    #[serde(flatten)]
    pub order: Order,
    /// The record's mean (GLS) and its standard error.
    pub mean_m: f64,
    pub mean_m_se: f64,
    /// The restricted log-likelihood (module docs) and AICc with k = `n_params`.
    pub log_likelihood: f64,
    pub aicc: f64,
    /// The model's parameters plus the mean.
    pub n_params: usize,
    pub n_used: usize,
    pub n_gaps: usize,
    pub cramer_rao: CramerRao,
    pub converged: bool,
    pub evaluations: usize,
    pub warnings: Vec<Warning>,
    /// θ (module docs) and Cov θ̂ (row-major; NaN when the information is singular, zero rows
    /// and columns for a parameter the likelihood does not see).
    #[serde(skip)]
    pub theta: Vec<f64>,
    #[serde(skip)]
    pub cov: Vec<f64>,
}

impl MlModel {
    /// The fitted model (its white floor included).
    pub fn axis_model(&self) -> AxisModel {
        match self.order {
            Order::Gm1 { beta_per_s, .. } => AxisModel::Gm1 { sigma_m: self.sigma_m, beta_per_s, white_m: self.white_m },
            Order::Gm2 { a, b, zeta, omega_n_rad_s, .. } => AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, white_m: self.white_m },
        }
    }
}

/// σ and τ_e (module docs) of the model θ of `kind` (fit.rs's log-parameters, which the PSD fit
/// shares) with their delta-method standard errors from Cov θ (`cov`, row-major; NaN in it
/// gives NaN): `[(σ, se), (τ_e, se)]`, so that the PSD fit's models report what ML's do.
pub fn sigma_tau_se(kind: Kind, theta: &[f64], cov: &[f64]) -> [(f64, f64); 2] {
    let sigma = |t: &[f64]| model::ln_sigma(kind, t).exp();
    let tau = |t: &[f64]| model::tau_e(kind, t);
    let se = |g: &dyn Fn(&[f64]) -> f64| delta_sd(&gradient(g, theta, 1e-5), cov);
    [(sigma(theta), se(&sigma)), (tau(theta), se(&tau))]
}

/// The maximum-likelihood fits of one record.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MlFit {
    pub dt_s: f64,
    /// Samples present, runs of missing samples between them and their samples.
    pub n_used: usize,
    pub n_gaps: usize,
    pub n_missing: usize,
    pub models: Vec<MlModel>,
    pub selected: Option<Kind>,
    pub warnings: Vec<Warning>,
}

impl MlFit {
    pub fn model(&self, kind: Kind) -> Option<&MlModel> {
        self.models.iter().find(|m| m.kind == kind)
    }
    pub fn selected_model(&self) -> Option<&MlModel> {
        self.selected.and_then(|k| self.model(k))
    }
    /// The model of one order, with or without a white floor: the selected one when it is of
    /// this order, else the one the selection's AICc rule prefers among this order's.
    pub fn preferred(&self, order: ModelKind) -> Option<&MlModel> {
        if let Some(m) = self.selected_model().filter(|m| m.kind.model() == order) {
            return Some(m);
        }
        let pool: Vec<&MlModel> = self.models.iter().filter(|m| m.kind.model() == order).collect();
        preferred(pool.iter().copied(), lowest_aicc(&pool)?)
    }
}

/// The fewest samples fitted.
pub const MIN_SAMPLES: usize = 30;

/// Fits the models of `o` to a record on its grid (NaN = missing) of interval `dt_s`.
pub fn fit_ml(x: &[f64], dt_s: f64, o: &MlOptions) -> MlFit {
    fit_ml_records(&[x], dt_s, o)
}

/// Fits the models of `o` to independent records of one interval (an ensemble of logs), each
/// with its own mean: the sum of their restricted log-likelihoods (the filter restarts at each
/// record; `mean_m` is the first record's). One record is [`fit_ml`].
pub fn fit_ml_records(xs: &[&[f64]], dt_s: f64, o: &MlOptions) -> MlFit {
    let d = Data::of_records(xs, dt_s);
    let (n_gaps, n_missing) = d.gaps();
    let mut out = MlFit { dt_s, n_used: d.n_used, n_gaps, n_missing, models: vec![], selected: None, warnings: vec![] };
    if !(dt_s.is_finite() && dt_s > 0.0) {
        out.warnings.push(Warning::new(WarningCode::IntervalInvalid, format!("the interval {dt_s} s is not a positive number of seconds")));
        return out;
    }
    if d.n_used < MIN_SAMPLES {
        out.warnings.push(Warning::new(WarningCode::TooFewSamples, format!("{} samples: at least {MIN_SAMPLES} are needed", d.n_used)));
        return out;
    }
    let mut present = xs.iter().flat_map(|x| x.iter()).filter(|v| v.is_finite());
    let first = present.next();
    if present.all(|v| Some(v) == first) {
        out.warnings.push(Warning::new(WarningCode::ConstantRecord, "every sample has the same value: no error to model"));
        return out;
    }
    let region = Region::new(d.span_s(), dt_s);
    if !region.is_finite() {
        out.warnings.push(Warning::new(
            WarningCode::IntervalInvalid,
            format!("the interval {dt_s} s over a record of {} s leaves no finite range of rates to search", d.span_s()),
        ));
        return out;
    }
    let w = Wanted { second_order: o.model != ModelChoice::Only(ModelKind::Gm1), without_white: o.white != Some(true), with_white: o.white != Some(false) };
    let first_order = o.model != ModelChoice::Only(ModelKind::Gm2);
    for f in search(&d, &region, &o.starts, w) {
        let order_wanted = if f.kind.model() == ModelKind::Gm2 { w.second_order } else { first_order };
        let white_wanted = if f.kind.white() { w.with_white } else { w.without_white };
        if order_wanted && white_wanted {
            out.models.push(report(&f, &d, &region));
        }
    }
    // Tiers: information positive definite with σ and τ_e determined; positive definite; any.
    let tiers: [&dyn Fn(&MlModel) -> bool; 3] = [&|m| has_errors(m) && m.sigma_m_se < 0.5 * m.sigma_m && m.tau_e_s_se < 0.5 * m.tau_e_s, &has_errors, &|_| true];
    for (t, ok) in tiers.iter().enumerate() {
        let pool: Vec<&MlModel> = out.models.iter().filter(|m| ok(m)).collect();
        let Some(best) = lowest_aicc(&pool) else { continue };
        out.selected = preferred(pool.into_iter(), best).map(|m| m.kind);
        if t > 0 {
            out.warnings.push(Warning::new(
                WarningCode::NoDeterminedModel,
                format!("no model has σ and τ_e determined{}: {} is selected anyway", if t == 2 { " nor a positive-definite information" } else { "" }, out.selected.map_or("none".into(), |k| format!("{k:?}"))),
            ));
        }
        break;
    }
    out
}

fn lowest_aicc(pool: &[&MlModel]) -> Option<f64> {
    pool.iter().map(|m| m.aicc).min_by(f64::total_cmp)
}

/// The fewest parameters within 2 of the lowest AICc `best` (a difference below 2 is no
/// evidence).
fn preferred<'a>(pool: impl Iterator<Item = &'a MlModel>, best: f64) -> Option<&'a MlModel> {
    pool.filter(|m| m.aicc <= best + 2.0).min_by(|a, b| a.n_params.cmp(&b.n_params).then(a.aicc.total_cmp(&b.aicc)))
}

fn has_errors(m: &MlModel) -> bool {
    m.cov.iter().all(|v| v.is_finite())
}

/// The restricted log-likelihood of one model at given parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Likelihood {
    pub log_likelihood: f64,
    pub mean_m: f64,
    pub mean_m_se: f64,
    pub n_used: usize,
}

/// ln L_R (module docs) of `m` (white floor included when `white_m` > 0) on a record.
pub fn log_likelihood(m: &AxisModel, x: &[f64], dt_s: f64) -> Result<Likelihood, String> {
    let kind = kind_of(m);
    let theta = theta_of_model(kind, m)?;
    let d = Data::new(x, dt_s);
    if d.n_used < 2 {
        return Err("fewer than two samples".into());
    }
    let s = sums_of(kind, &theta, &d);
    Ok(Likelihood { log_likelihood: -s.neg_log_lik(), mean_m: d.centre() + s.mean(), mean_m_se: s.s11.powf(-0.5), n_used: s.n })
}

/// The Fisher information of a record's pattern (NaN = missing) at `m`, in the natural
/// log-parameters of `kind` (module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Information {
    pub params: Vec<&'static str>,
    /// Row-major.
    pub matrix: Vec<f64>,
}

/// The Fisher information of `m` (of `kind`'s order and white floor) for the pattern of `x`.
pub fn fisher_information(kind: Kind, m: &AxisModel, x: &[f64], dt_s: f64) -> Result<Information, String> {
    let theta = theta_of_model(kind, m)?;
    let d = Data::new(x, dt_s);
    let matrix = hessian(&mut |t| expected_of(kind, t, &theta, &d), &theta, 1e-3);
    Ok(Information { params: model::theta_names(kind).to_vec(), matrix })
}

/// The correlation time τ_e of a model's correlated part (module docs).
pub fn tau_e_s(m: &AxisModel) -> Result<f64, String> {
    let kind = if matches!(m, AxisModel::Gm1 { .. }) { Kind::Gm1 } else { Kind::Gm2 };
    Ok(model::tau_e(kind, &theta_of_model(kind, m)?))
}

fn kind_of(m: &AxisModel) -> Kind {
    match (m, m.white_m() > 0.0) {
        (AxisModel::Gm1 { .. }, false) => Kind::Gm1,
        (AxisModel::Gm1 { .. }, true) => Kind::Gm1White,
        (AxisModel::Gm2 { .. }, false) => Kind::Gm2,
        (AxisModel::Gm2 { .. }, true) => Kind::Gm2White,
    }
}

/// The estimates, standard errors, bounds and warnings of a search's result.
fn report(f: &Found, d: &Data, region: &Region) -> MlModel {
    let kind = f.kind;
    let (_, s2) = profile(kind, &f.psi, d, region);
    let theta = theta_of(kind, &f.psi, 0.5 * s2.ln());
    let p = theta.len();
    let s = sums_of(kind, &theta, d);
    let cov = covariance(&hessian(&mut |t| sums_of(kind, t, d).neg_log_lik(), &theta, 1e-3), p);
    let crb = covariance(&hessian(&mut |t| expected_of(kind, t, &theta, d), &theta, 1e-3), p);
    let sd = |c: &Option<Covariance>, g: &dyn Fn(&[f64]) -> f64| c.as_ref().map_or(f64::NAN, |c| delta_sd(&gradient(g, &theta, 1e-5), &c.matrix));
    let se = |g: &dyn Fn(&[f64]) -> f64| sd(&cov, g);
    let pinned = |i: usize| cov.as_ref().is_some_and(|c| c.pinned[i]);
    // A parameter's own standard error; none for one the likelihood does not see.
    let se_of = |i: usize| if pinned(i) { f64::NAN } else { se(&|t: &[f64]| t[i].exp()) };
    let e = |i: usize| theta[i].exp();
    let sigma = |t: &[f64]| model::ln_sigma(kind, t).exp();
    let tau = |t: &[f64]| model::tau_e(kind, t);
    let (white_m, white_m_se) = if kind.white() { (e(p - 1), se_of(p - 1)) } else { (0.0, 0.0) };
    let order = if kind.model() == ModelKind::Gm2 {
        let pole = |i: usize| move |t: &[f64]| poles(t[3].exp(), t[2].exp()).map_or(f64::NAN, |q| q[i]);
        let poles_rad_s = poles(e(3), e(2));
        Order::Gm2 {
            a: e(0),
            a_se: se_of(0),
            b: e(1),
            b_se: se_of(1),
            zeta: e(3),
            zeta_se: se_of(3),
            omega_n_rad_s: e(2),
            omega_n_rad_s_se: se_of(2),
            poles_rad_s,
            poles_rad_s_se: poles_rad_s.map(|_| [se(&pole(0)), se(&pole(1))]),
        }
    } else {
        Order::Gm1 { beta_per_s: e(1), beta_per_s_se: se_of(1) }
    };
    let (sigma_m, tau_e_s) = (sigma(&theta), tau(&theta));
    let n = s.n as f64;
    let k = kind.n_params() + 1;
    let kf = k as f64;
    let log_likelihood = -s.neg_log_lik();
    let aicc = -2.0 * log_likelihood + 2.0 * kf + if s.n > k + 1 { 2.0 * kf * (kf + 1.0) / (n - kf - 1.0) } else { f64::INFINITY };
    let tau_e_s_sd = sd(&crb, &tau);
    let cramer_rao = CramerRao {
        sigma_m_sd: sd(&crb, &sigma),
        tau_e_s_sd,
        tau_e_rel_sd: tau_e_s_sd / tau_e_s,
        tau_e_rel_sd_ar1: crate::plan::beta_bound(1.0 / tau_e_s, n * d.dt, d.dt),
    };
    let mut warnings = Vec::new();
    if !f.converged {
        warnings.push(Warning::new(WarningCode::NoConvergence, format!("{kind:?}: the search stopped after {} evaluations without converging", f.evaluations)));
    }
    let limits = region.at_limits(kind, &f.psi);
    if !limits.is_empty() {
        warnings.push(Warning::new(
            WarningCode::AtSearchLimit,
            format!("{kind:?}: {} at the limit of the region searched (rates from 1e-3 of the inverse span to ten times Nyquist, w/σ from 1e-6): the data do not bound it", limits.join(", ")),
        ));
    }
    let names = model::theta_names(kind);
    let name = |i: usize| names[i].trim_start_matches("ln_");
    match &cov {
        None => warnings.push(Warning::new(WarningCode::InformationSingular, format!("{kind:?}: the observed information is not positive definite: no standard errors"))),
        Some(c) => {
            let flat: Vec<&str> = (0..p).filter(|&i| c.pinned[i]).map(name).collect();
            if !flat.is_empty() {
                warnings.push(Warning::new(
                    WarningCode::ParameterFlat,
                    format!("{kind:?}: the likelihood does not see {} (negligible at its estimate): held there without a standard error, the others' errors are conditional on it", flat.join(", ")),
                ));
            }
            let loose: Vec<&str> = (0..p).filter(|&i| !c.pinned[i] && c.matrix[i * p + i].sqrt() >= 0.5).map(name).collect();
            if !loose.is_empty() {
                warnings.push(Warning::new(WarningCode::ParametersNotDetermined, format!("{kind:?}: not determined (standard error above half the value): {}", loose.join(", "))));
            }
        }
    }
    MlModel {
        kind,
        sigma_m,
        sigma_m_se: se(&sigma),
        white_m,
        white_m_se,
        tau_e_s,
        tau_e_s_se: se(&tau),
        order,
        mean_m: d.centre() + s.mean(),
        mean_m_se: s.s11.powf(-0.5),
        log_likelihood,
        aicc,
        n_params: k,
        n_used: s.n,
        n_gaps: d.gaps().0,
        cramer_rao,
        converged: f.converged,
        evaluations: f.evaluations,
        warnings,
        theta,
        cov: cov.map_or_else(|| vec![f64::NAN; p * p], |c| c.matrix),
    }
}
