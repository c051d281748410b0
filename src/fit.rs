//! Fitting first- and second-order Gauss–Markov models to a PSD (the paper's section 2.4,
//! Tables 1–2), with standard errors, model choice and warnings.
//!
//! # Objective
//! Weighted least squares of the log-spectrum on log-spaced bins ([`FitBins`]):
//! r_i = (y_i − ln S_model(ω_i; θ))/s_i, with y_i = ln Ŝ_i − E[ln(χ²_ν/ν)] (the bin mean's log
//! with the log-χ² bias removed) and s_i = √ψ'(ν_i/2), the standard deviation of ln(χ²_ν/ν).
//! FFT bins k < 2 are left out: removing each segment's mean takes power from bin 1 (a sixth
//! with the periodic Hann window, whose DFT is nonzero only at 0 and ±1; none with the
//! rectangular one), which no model of the process describes.
//!
//! # Models (two-sided, per rad/s, sampled)
//! The models are the spectra of the *sampled* processes, so that aliasing does not bias β (a
//! continuous model fitted over the whole band biases β by tens of percent):
//! - `gm1`: S_d(ω) = Δt σ²(1 − Ψ²)/(1 − 2Ψ cos ωΔt + Ψ²), Ψ = e^{−βΔt}; θ = (ln σ, ln β).
//! - `gm2`: the sampled output of G(s) = (a s + b)/(s² + 2ζω_n s + ω_n²) under unit white
//!   noise: S_d(ω) = Δt (2 Re[c (I − Φe^{−iωΔt})⁻¹ P cᵀ] − c P cᵀ), Φ = e^{AΔt},
//!   P = diag(1/(4ζω_n³), 1/(4ζω_n)), c = [b, a]; θ = (ln a, ln b, ln ω_n, ln ζ). ζ > 1 is read
//!   as two real poles ω_n(ζ ± √(ζ² − 1)).
//! - either `+ white`: adds w²Δt (white noise of standard deviation w); θ gains ln w.
//!
//! # Uncertainty and choice
//! Levenberg–Marquardt (the levenberg-marquardt crate) from several automatic starts; the
//! Jacobian by central differences in θ. Cov θ = (JᵀJ)⁻¹·max(1, χ²/(n − p)) (the weights are
//! known from χ² theory; a misfit inflates them); the standard error of σ is σ·se(ln σ) (delta
//! method). Models are compared by AICc = χ² + 2p + 2p(p + 1)/(n − p − 1); the second order is
//! chosen only when it lowers AICc by at least 2 and all its parameters are determined
//! (standard error below half the value, the rule β's warning uses too).

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, Complex, DMatrix, DVector, Dyn, Matrix2};
use serde::{Deserialize, Serialize};

use crate::codes::{Warning, WarningCode as W};
use crate::model::{AxisModel, FitModels, ModelKind};
use crate::psd::{log_chi2_bias, Psd};
use crate::units;

/// ψ'(x), the trigamma function (recurrence to x ≥ 10, then the asymptotic series: relative
/// error below 1e-11).
pub fn trigamma(mut x: f64) -> f64 {
    let mut acc = 0.0;
    while x < 10.0 {
        acc += 1.0 / (x * x);
        x += 1.0;
    }
    let x2 = 1.0 / (x * x);
    acc + 1.0 / x + x2 / 2.0 + (1.0 / x) * x2 * (1.0 / 6.0 - x2 * (1.0 / 30.0 - x2 * (1.0 / 42.0 - x2 / 30.0)))
}

/// Log-spaced bins prepared for the fit, columnar.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FitBins {
    pub omega_rad_s: Vec<f64>,
    /// ln Ŝ − E[ln(χ²_ν/ν)]: the bias-corrected log of the bin mean (S two-sided per rad/s).
    pub y: Vec<f64>,
    /// √ψ'(ν/2): the standard deviation of y.
    pub s: Vec<f64>,
    /// Degrees of freedom of each bin.
    pub dof: Vec<f64>,
}

/// Options of [`bins_from_psd`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BinOptions {
    pub bins_per_decade: usize,
    /// First FFT bin used (default 2, see the module docs).
    pub k_min: usize,
    /// Highest angular frequency used, rad/s (default: Nyquist).
    pub omega_max_rad_s: Option<f64>,
}

impl Default for BinOptions {
    fn default() -> Self {
        BinOptions { bins_per_decade: 10, k_min: 2, omega_max_rad_s: None }
    }
}

/// Groups a PSD's FFT bins k ≥ k_min into log bins with [`crate::psd::log_bin_groups`] (as the
/// PSD's display `bins`, but from k_min), bias-corrected for the fit.
pub fn bins_from_psd(p: &Psd, o: &BinOptions) -> FitBins {
    // A least-squares line removed from each segment takes power from the low bins too
    // (falling as about k⁻³ under Hann): start higher then.
    let k0 = if p.detrend == crate::psd::Detrend::Linear { o.k_min.max(4) } else { o.k_min.max(1) };
    let wmax = o.omega_max_rad_s.unwrap_or(f64::INFINITY);
    let mut b = FitBins::default();
    for g in crate::psd::log_bin_groups(&p.omega_rad_s, &p.psd, p.dof, p.nperseg, p.window, k0, o.bins_per_decade, wmax) {
        if g.psd > 0.0 {
            b.omega_rad_s.push(g.omega_rad_s);
            b.y.push(g.psd.ln() - log_chi2_bias(g.dof));
            b.s.push(trigamma(g.dof / 2.0).sqrt());
            b.dof.push(g.dof);
        }
    }
    b
}

/// Which model a fit is of.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    Gm1,
    Gm1White,
    Gm2,
    Gm2White,
}

impl Kind {
    /// The JSON spelling.
    pub fn code(self) -> &'static str {
        match self {
            Kind::Gm1 => "gm1",
            Kind::Gm1White => "gm1_white",
            Kind::Gm2 => "gm2",
            Kind::Gm2White => "gm2_white",
        }
    }
    pub fn n_params(self) -> usize {
        match self {
            Kind::Gm1 => 2,
            Kind::Gm1White => 3,
            Kind::Gm2 => 4,
            Kind::Gm2White => 5,
        }
    }
    pub fn white(self) -> bool {
        matches!(self, Kind::Gm1White | Kind::Gm2White)
    }
    pub fn model(self) -> ModelKind {
        match self {
            Kind::Gm1 | Kind::Gm1White => ModelKind::Gm1,
            Kind::Gm2 | Kind::Gm2White => ModelKind::Gm2,
        }
    }
}

pub use crate::psd::gm1_sampled_psd as gm1_sampled;

/// e^{AΔt} for A = [[0, 1], [−ω_n², −2ζω_n]] in closed form (no iteration, no overflow for
/// large ζ): with μ = −ζω_n and q² = ω_n²(ζ² − 1), e^{At} = e^{μt}[C I + S (A − μI)], where
/// C = cosh qt, S = sinh(qt)/q (cos and sin for ζ < 1), written with e^{(μ±q)t}.
pub fn gm2_transition(zeta: f64, wn: f64, dt: f64) -> Matrix2<f64> {
    let mu = -zeta * wn;
    let q2 = wn * wn * (zeta * zeta - 1.0);
    let (c, s) = if q2 > 0.0 {
        let q = q2.sqrt();
        let (ep, em) = (((mu + q) * dt).exp(), ((mu - q) * dt).exp());
        let s = if q * dt < 1e-6 { dt * (mu * dt).exp() } else { (ep - em) / (2.0 * q) };
        ((ep + em) / 2.0, s)
    } else {
        let r = (-q2).sqrt();
        let e = (mu * dt).exp();
        let s = if r * dt < 1e-6 { dt * e } else { e * (r * dt).sin() / r };
        (e * (r * dt).cos(), s)
    };
    let a = Matrix2::new(0.0, 1.0, -wn * wn, -2.0 * zeta * wn);
    Matrix2::identity() * c + (a - Matrix2::identity() * mu) * s
}

/// The sampled second-order spectrum, two-sided per rad/s, at each ω.
pub fn gm2_sampled(a: f64, b: f64, zeta: f64, wn: f64, dt: f64, omega: &[f64]) -> Vec<f64> {
    gm2_sampled_trig(a, b, zeta, wn, dt, &trig_of(omega, dt))
}

/// cos ωΔt, sin ωΔt and sin²(ωΔt/2) of each ω: what the sampled spectra need, computed once
/// per set of bins rather than at every evaluation of the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trig {
    pub cos: f64,
    pub sin: f64,
    pub sin2_half: f64,
}

pub fn trig_of(omega: &[f64], dt: f64) -> Vec<Trig> {
    omega
        .iter()
        .map(|&w| {
            let h = (w * dt / 2.0).sin();
            Trig { cos: (w * dt).cos(), sin: (w * dt).sin(), sin2_half: h * h }
        })
        .collect()
}

fn gm2_sampled_trig(a: f64, b: f64, zeta: f64, wn: f64, dt: f64, trig: &[Trig]) -> Vec<f64> {
    let phi = gm2_transition(zeta, wn, dt);
    let (p11, p22) = (1.0 / (4.0 * zeta * wn.powi(3)), 1.0 / (4.0 * zeta * wn));
    let r0 = b * b * p11 + a * a * p22;
    // P cᵀ
    let (q1, q2) = (p11 * b, p22 * a);
    trig
        .iter()
        .map(|t| {
            let zi = Complex::new(t.cos, -t.sin);
            // M = I − Φ z⁻¹; solve M v = P cᵀ by the 2×2 inverse.
            let m11 = Complex::new(1.0, 0.0) - zi * phi[(0, 0)];
            let m12 = -zi * phi[(0, 1)];
            let m21 = -zi * phi[(1, 0)];
            let m22 = Complex::new(1.0, 0.0) - zi * phi[(1, 1)];
            let det = m11 * m22 - m12 * m21;
            let v1 = (m22 * q1 - m12 * q2) / det;
            let v2 = (-m21 * q1 + m11 * q2) / det;
            let cv = v1 * b + v2 * a;
            dt * (2.0 * cv.re - r0)
        })
        .collect()
}

/// ln S_model at every ω for parameters θ (logs, see the module docs); NaN when a parameter
/// leaves ±e^60 (the search then backs off).
pub fn log_model(kind: Kind, theta: &[f64], dt: f64, omega: &[f64]) -> Vec<f64> {
    log_model_trig(kind, theta, dt, &trig_of(omega, dt))
}

fn log_model_trig(kind: Kind, theta: &[f64], dt: f64, trig: &[Trig]) -> Vec<f64> {
    if theta.iter().any(|t| !(t.abs() < 60.0)) {
        return vec![f64::NAN; trig.len()];
    }
    let white = if kind.white() { (2.0 * theta[kind.n_params() - 1]).exp() * dt } else { 0.0 };
    match kind {
        Kind::Gm1 | Kind::Gm1White => {
            // The sampled GM1 spectrum in the cancellation-free form of psd::gm1_sampled_psd.
            let (s, b) = (theta[0].exp(), theta[1].exp());
            let one_minus_psi = -(-b * dt).exp_m1();
            let psi = 1.0 - one_minus_psi;
            let num = dt * s * s * one_minus_psi * (1.0 + psi);
            trig.iter().map(|t| (num / (one_minus_psi * one_minus_psi + 4.0 * psi * t.sin2_half) + white).ln()).collect()
        }
        Kind::Gm2 | Kind::Gm2White => {
            let v = gm2_sampled_trig(theta[0].exp(), theta[1].exp(), theta[3].exp(), theta[2].exp(), dt, trig);
            v.into_iter().map(|x| (x.max(1e-300) + white).ln()).collect()
        }
    }
}

struct Problem<'a> {
    kind: Kind,
    bins: &'a FitBins,
    dt: f64,
    /// The free parameters.
    theta: DVector<f64>,
    /// A parameter held at a bound: (index in the full θ, value).
    fixed: Option<(usize, f64)>,
    trig: Vec<Trig>,
}

impl Problem<'_> {
    fn full(&self, free: &[f64]) -> Vec<f64> {
        let mut t = free.to_vec();
        if let Some((i, v)) = self.fixed {
            t.insert(i, v);
        }
        t
    }
    fn res(&self, theta: &[f64]) -> DVector<f64> {
        let m = log_model_trig(self.kind, &self.full(theta), self.dt, &self.trig);
        DVector::from_iterator(m.len(), m.iter().enumerate().map(|(i, v)| (self.bins.y[i] - v) / self.bins.s[i]))
    }
    fn jac(&self, theta: &[f64]) -> DMatrix<f64> {
        let n = self.bins.y.len();
        let p = theta.len();
        let mut j = DMatrix::zeros(n, p);
        let mut t = theta.to_vec();
        for c in 0..p {
            let h = 1e-6 * (1.0 + theta[c].abs());
            t[c] = theta[c] + h;
            let up = self.res(&t);
            t[c] = theta[c] - h;
            let dn = self.res(&t);
            t[c] = theta[c];
            for r in 0..n {
                j[(r, c)] = (up[r] - dn[r]) / (2.0 * h);
            }
        }
        j
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;
    fn set_params(&mut self, x: &DVector<f64>) {
        self.theta.copy_from(x);
    }
    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }
    fn residuals(&self) -> Option<DVector<f64>> {
        let r = self.res(self.theta.as_slice());
        r.iter().all(|v| v.is_finite()).then_some(r)
    }
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let j = self.jac(self.theta.as_slice());
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

/// One least-squares fit: θ, its covariance and the fit statistics.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RawFit {
    pub kind: Kind,
    pub theta: Vec<f64>,
    /// Covariance of θ (row-major p×p), scaled as in the module docs; NaN when singular.
    pub cov: Vec<f64>,
    pub chi2: f64,
    pub n_bins: usize,
    pub aicc: f64,
    pub converged: bool,
    pub evaluations: usize,
    /// Index in θ of a parameter held at a bound.
    pub at_bound: Option<usize>,
    /// β left the band and the refit with β held at the bound failed: this is the unbounded
    /// fit ([`held_at_bound`]).
    pub bound_refit_failed: bool,
}

/// Fits `kind` from the start `theta0`; None when no finite residuals.
pub fn fit_from(kind: Kind, bins: &FitBins, dt: f64, theta0: &[f64]) -> Option<RawFit> {
    fit_with(kind, bins, dt, theta0, None)
}

/// As [`fit_from`], with one parameter of θ (full indexing) held at a value; its row and
/// column of the covariance are zero.
pub fn fit_with(kind: Kind, bins: &FitBins, dt: f64, theta0: &[f64], fixed: Option<(usize, f64)>) -> Option<RawFit> {
    let mut free0 = theta0.to_vec();
    if let Some((i, _)) = fixed {
        free0.remove(i);
    }
    let prob = Problem { kind, bins, dt, theta: DVector::from_column_slice(&free0), fixed, trig: trig_of(&bins.omega_rad_s, dt) };
    prob.residuals()?;
    let (prob, report) = LevenbergMarquardt::new().with_patience(200).minimize(prob);
    let theta: Vec<f64> = prob.theta.iter().copied().collect();
    let r = prob.res(&theta);
    let chi2 = r.norm_squared();
    if !chi2.is_finite() {
        return None;
    }
    let n = bins.y.len();
    let p = theta.len();
    let j = prob.jac(&theta);
    let jtj = j.transpose() * &j;
    let scale = if n > p { (chi2 / (n - p) as f64).max(1.0) } else { 1.0 };
    let cov = match jtj.clone().try_inverse() {
        Some(inv) if inv.iter().all(|v| v.is_finite()) && (0..p).all(|i| inv[(i, i)] > 0.0) => inv * scale,
        _ => DMatrix::from_element(p, p, f64::NAN),
    };
    // The penalty counts every parameter of the model, a held one too (as Stats.n_params).
    let pk = kind.n_params();
    let pf = pk as f64;
    let aicc = chi2 + 2.0 * pf + if n > pk + 1 { 2.0 * pf * (pf + 1.0) / (n - pk - 1) as f64 } else { f64::INFINITY };
    // Back to the full θ: the held parameter has no variance.
    let full = prob.full(&theta);
    let pn = full.len();
    let idx = |i: usize| -> Option<usize> {
        match fixed {
            Some((f, _)) if i == f => None,
            Some((f, _)) if i > f => Some(i - 1),
            _ => Some(i),
        }
    };
    let mut cov_full = vec![0.0; pn * pn];
    for a in 0..pn {
        for b in 0..pn {
            if let (Some(x), Some(y)) = (idx(a), idx(b)) {
                cov_full[a * pn + b] = cov[(x, y)];
            }
        }
    }
    let theta = full;
    Some(RawFit {
        kind,
        theta,
        cov: cov_full,
        chi2,
        n_bins: n,
        aicc,
        converged: report.termination.was_successful(),
        evaluations: report.number_of_evaluations,
        at_bound: fixed.map(|f| f.0),
        bound_refit_failed: false,
    })
}

fn best(fits: impl IntoIterator<Item = Option<RawFit>>) -> Option<RawFit> {
    fits.into_iter().flatten().min_by(|a, b| a.chi2.total_cmp(&b.chi2))
}

/// The range in which a first-order β is identified by these bins: [ω_lo/10, 10·π/Δt].
pub fn gm1_beta_bounds(bins: &FitBins, dt: f64) -> (f64, f64) {
    (bins.omega_rad_s.first().copied().unwrap_or(0.0) / 10.0, 10.0 * std::f64::consts::PI / dt)
}

/// Automatic starting values and multi-start fit of one model.
pub fn fit_kind(kind: Kind, bins: &FitBins, dt: f64, variance: f64) -> Option<RawFit> {
    let n = bins.y.len();
    if n < kind.n_params() + 2 {
        return None;
    }
    // Low-frequency level and high-frequency floor from the lowest and highest bins.
    let lo = bins.y[..3.min(n)].iter().sum::<f64>() / 3.0f64.min(n as f64);
    let hi = bins.y[n.saturating_sub(3)..].iter().sum::<f64>() / 3.0f64.min(n as f64);
    let (s0, s_hi) = (lo.exp(), hi.exp());
    let var = variance.max(1e-300);
    let w0 = (0.5 * s_hi / dt).sqrt().max(1e-12);
    // S(0) = 2σ²/β for GM1.
    let beta0 = (2.0 * var / s0).clamp(bins.omega_rad_s[0] * 0.1, std::f64::consts::PI / dt);
    let sig0 = var.sqrt();
    let gm1_starts: Vec<Vec<f64>> = [0.3, 1.0, 3.0]
        .iter()
        .map(|m: &f64| {
            let mut t = vec![sig0.ln(), (beta0 * m).ln()];
            if kind.white() {
                t.push(w0.ln());
            }
            t
        })
        .collect();
    match kind {
        Kind::Gm1 | Kind::Gm1White => {
            let r = best(gm1_starts.iter().map(|t| fit_from(kind, bins, dt, t)))?;
            // β is identified only inside the band the bins cover: below a tenth of the lowest
            // frequency (no flattening seen) or above ten times Nyquist (flat spectrum) it is
            // held at that bound and flagged.
            let (lo, hi) = gm1_beta_bounds(bins, dt);
            let b = r.theta[1].exp();
            let bound = if b < lo { Some(lo) } else if b > hi { Some(hi) } else { None };
            Some(match bound {
                Some(v) => held_at_bound(r, v, |t| fit_with(kind, bins, dt, t, Some((1, v.ln())))),
                None => r,
            })
        }
        Kind::Gm2 | Kind::Gm2White => {
            let g1 = fit_kind(if kind.white() { Kind::Gm1White } else { Kind::Gm1 }, bins, dt, variance)?;
            fit_gm2_from(kind, bins, dt, &g1)
        }
    }
}

/// A first-order fit `r` whose β left the band, refitted by `refit` from θ with β at the bound
/// `v`; when the refit fails, `r` itself marked `bound_refit_failed` (which [`fit_bins`] warns
/// about and the PSD fit's rule in [`crate::analyze`] rejects): never silently the unbounded fit.
fn held_at_bound(r: RawFit, v: f64, refit: impl FnOnce(&[f64]) -> Option<RawFit>) -> RawFit {
    let mut t = r.theta.clone();
    t[1] = v.ln();
    refit(&t).unwrap_or(RawFit { bound_refit_failed: true, ..r })
}

/// The second-order fit started from a first-order one (of the same white-floor choice): the
/// slow pole at β, a fast pole p2 = r·β; S(0) = b²/ω_n⁴ matches 2σ²/β, and the zero b/a sits at
/// the fast pole.
pub fn fit_gm2_from(kind: Kind, bins: &FitBins, dt: f64, g1: &RawFit) -> Option<RawFit> {
    if bins.y.len() < kind.n_params() + 2 {
        return None;
    }
    let (sig, beta) = (g1.theta[0].exp(), g1.theta[1].exp());
    let nyq = std::f64::consts::PI / dt;
    let mut starts = Vec::new();
    for r in [3.0, 30.0, 300.0] {
        let p2 = (beta * r).min(10.0 * nyq);
        let wn = (beta * p2).sqrt();
        let zeta = (beta + p2) / (2.0 * wn);
        let b = (2.0 * sig * sig / beta).sqrt() * wn * wn;
        for za in [0.3, 3.0] {
            let a = b / (p2 * za);
            let mut t = vec![a.ln(), b.ln(), wn.ln(), zeta.ln()];
            if kind.white() {
                t.push(g1.theta[2]);
            }
            starts.push(t);
        }
    }
    best(starts.iter().map(|t| fit_from(kind, bins, dt, t)))
}

/// A first-order fit in the paper's forms (Table 1 and Table 2).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Gm1Fit {
    pub sigma_m: f64,
    pub beta_per_s: f64,
    pub sigma_m_se: f64,
    pub beta_per_s_se: f64,
    /// White-noise floor (standard deviation); 0 when the fit has none.
    pub white_m: f64,
    pub white_m_se: f64,
    pub with_white: bool,
    /// β held at a bound of the band the bins cover (its standard error is then NaN).
    pub beta_at_bound: bool,
    /// β at least twice the lowest frequency fitted: the flat part below β is in the data.
    pub plateau_seen: bool,
    pub time_constant_s: f64,
    /// Correlation time (the first lag where the autocorrelation is 1/e: 1/β) and its standard
    /// error, as every model reports it ([`crate::ml::sigma_tau_se`]).
    pub tau_e_s: f64,
    pub tau_e_s_se: f64,
    /// S(ω) = psd_numerator/(ω² + psd_pole²): 2σ²β and β² (Table 1's first-order row).
    pub psd_numerator: f64,
    pub psd_beta_sq: f64,
    /// G(s) = tf_gain/(s + β): √(2σ²β).
    pub tf_gain: f64,
    /// Exact discretisation at `discrete.dt_s`: x(k+1) = psi x(k) + gain_m u(k).
    pub discrete: Discrete,
    pub stats: Stats,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Discrete {
    pub dt_s: f64,
    pub psi: f64,
    pub gain_m: f64,
    /// The paper's eq. 12 gain (1/β)√(2σ²β)(1 − e^{−βΔt}), a zero-order-hold approximation
    /// (variance σ²Δt, not σ²): shown for comparison.
    pub paper_eq12_gain: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stats {
    pub chi2: f64,
    pub n_bins: usize,
    pub n_params: usize,
    pub aicc: f64,
    pub converged: bool,
}

/// A second-order fit (Table 1's second-order row).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Gm2Fit {
    pub a: f64,
    pub b: f64,
    pub zeta: f64,
    pub omega_n_rad_s: f64,
    pub a_se: f64,
    pub b_se: f64,
    pub zeta_se: f64,
    pub omega_n_rad_s_se: f64,
    pub white_m: f64,
    pub white_m_se: f64,
    pub with_white: bool,
    /// Real poles ω_n(ζ ± √(ζ² − 1)) when ζ ≥ 1 (overdamped), rad/s.
    pub poles_rad_s: Option<[f64; 2]>,
    /// Standard deviation of the second-order part, √(b²/(4ζω_n³) + a²/(4ζω_n)), with its
    /// standard error (delta method).
    pub sigma_m: f64,
    pub sigma_m_se: f64,
    /// Correlation time: the first lag where the second-order part's autocorrelation is 1/e
    /// ([`crate::ml::sigma_tau_se`]), with its standard error.
    pub tau_e_s: f64,
    pub tau_e_s_se: f64,
    /// S(ω) = (a²ω² + b²)/(ω⁴ + 2ω_n²(2ζ² − 1)ω² + ω_n⁴): [a², b², 2ω_n²(2ζ² − 1), ω_n⁴].
    pub psd_coefficients: [f64; 4],
    /// G(s) = (a s + b)/(s² + 2ζω_n s + ω_n²): [a, b, 2ζω_n, ω_n²].
    pub tf_coefficients: [f64; 4],
    pub stats: Stats,
}

fn se_of(cov: &[f64], p: usize, i: usize) -> f64 {
    cov[i * p + i].sqrt()
}

fn stats(r: &RawFit) -> Stats {
    Stats { chi2: r.chi2, n_bins: r.n_bins, n_params: r.kind.n_params(), aicc: r.aicc, converged: r.converged }
}

pub fn gm1_from(r: &RawFit, dt_model_s: f64) -> Gm1Fit {
    let p = r.theta.len();
    let (s, b) = (r.theta[0].exp(), r.theta[1].exp());
    let (w, wse) = if r.kind.white() { (r.theta[2].exp(), r.theta[2].exp() * se_of(&r.cov, p, 2)) } else { (0.0, 0.0) };
    let psi = (-b * dt_model_s).exp();
    let [_, (tau_e_s, tau_se)] = crate::ml::sigma_tau_se(r.kind, &r.theta, &r.cov);
    Gm1Fit {
        sigma_m: s,
        beta_per_s: b,
        sigma_m_se: s * se_of(&r.cov, p, 0),
        beta_per_s_se: if r.at_bound == Some(1) { f64::NAN } else { b * se_of(&r.cov, p, 1) },
        white_m: w,
        white_m_se: wse,
        with_white: r.kind.white(),
        beta_at_bound: r.at_bound == Some(1),
        plateau_seen: true,
        time_constant_s: 1.0 / b,
        tau_e_s,
        tau_e_s_se: if r.at_bound == Some(1) { f64::NAN } else { tau_se },
        psd_numerator: 2.0 * s * s * b,
        psd_beta_sq: b * b,
        tf_gain: (2.0 * s * s * b).sqrt(),
        discrete: Discrete {
            dt_s: dt_model_s,
            psi,
            gain_m: s * (1.0 - psi * psi).sqrt(),
            paper_eq12_gain: (2.0 * s * s * b).sqrt() / b * (1.0 - psi),
        },
        stats: stats(r),
    }
}

pub fn gm2_from(r: &RawFit) -> Gm2Fit {
    let p = r.theta.len();
    let e = |i: usize| r.theta[i].exp();
    let (a, b, wn, z) = (e(0), e(1), e(2), e(3));
    let (w, wse) = if r.kind.white() { (e(4), e(4) * se_of(&r.cov, p, 4)) } else { (0.0, 0.0) };
    let poles = (z >= 1.0).then(|| {
        let q = (z * z - 1.0).sqrt();
        [wn * (z - q), wn * (z + q)]
    });
    let [(_, sigma_m_se), (tau_e_s, tau_e_s_se)] = crate::ml::sigma_tau_se(r.kind, &r.theta, &r.cov);
    Gm2Fit {
        a,
        b,
        zeta: z,
        omega_n_rad_s: wn,
        a_se: a * se_of(&r.cov, p, 0),
        b_se: b * se_of(&r.cov, p, 1),
        omega_n_rad_s_se: wn * se_of(&r.cov, p, 2),
        zeta_se: z * se_of(&r.cov, p, 3),
        white_m: w,
        white_m_se: wse,
        with_white: r.kind.white(),
        poles_rad_s: poles,
        sigma_m: (b * b / (4.0 * z * wn.powi(3)) + a * a / (4.0 * z * wn)).sqrt(),
        sigma_m_se,
        tau_e_s,
        tau_e_s_se,
        psd_coefficients: [a * a, b * b, 2.0 * wn * wn * (2.0 * z * z - 1.0), wn.powi(4)],
        tf_coefficients: [a, b, 2.0 * z * wn, wn * wn],
        stats: stats(r),
    }
}

/// Which model to report as selected: `"auto"` (by AICc, see the module docs) or one model's
/// code (`"gm1"`: the second order is then not fitted; `"gm2"`: selected when it can be fitted).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "&'static str", try_from = "String")]
pub enum ModelChoice {
    #[default]
    Auto,
    Only(ModelKind),
}

impl From<ModelChoice> for &'static str {
    fn from(c: ModelChoice) -> Self {
        match c {
            ModelChoice::Auto => "auto",
            ModelChoice::Only(m) => m.code(),
        }
    }
}

impl std::str::FromStr for ModelChoice {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(ModelChoice::Auto),
            m => m.parse().map(ModelChoice::Only).map_err(|_| format!("model must be gm1, gm2 or auto, not {s:?}")),
        }
    }
}

impl TryFrom<String> for ModelChoice {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        s.parse()
    }
}

/// Options of [`fit_psd`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FitOptions {
    pub model: ModelChoice,
    /// Fit a white-noise floor: None decides by AICc.
    pub white: Option<bool>,
    pub bins: BinOptions,
    /// Δt for the discrete model (Ψ and gain); default the series' interval.
    pub dt_model_s: Option<f64>,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions { model: ModelChoice::Auto, white: None, bins: BinOptions::default(), dt_model_s: None }
    }
}

impl FitOptions {
    /// Refuses options no fit can be made with.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |v: Option<f64>| v.is_none_or(|v| v.is_finite() && v > 0.0);
        if !positive(self.bins.omega_max_rad_s) {
            return Err(format!("omega_max_rad_s must be a positive number of rad/s, not {}", self.bins.omega_max_rad_s.unwrap_or_default()));
        }
        if !positive(self.dt_model_s) {
            return Err(format!("dt_model_s must be a positive number of seconds, not {}", self.dt_model_s.unwrap_or_default()));
        }
        if self.bins.bins_per_decade == 0 {
            return Err("bins_per_decade must be at least 1 for a fit".into());
        }
        Ok(())
    }
}

/// The fits of one series.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeriesFit {
    pub gm1: Option<Gm1Fit>,
    pub gm2: Option<Gm2Fit>,
    /// The selected model; null when nothing could be fitted.
    pub selected: Option<ModelKind>,
    pub warnings: Vec<Warning>,
    pub bins: FitBins,
    /// The record length the spectrum came from, s.
    pub record_s: f64,
    /// Cramér–Rao bound of sd(β̂)/β for this record (first-order model), for comparison with
    /// beta_per_s_se/beta_per_s.
    pub beta_rel_sd_bound: Option<f64>,
    #[serde(skip)]
    pub raw: Vec<RawFit>,
}

impl SeriesFit {
    /// The selected fit as an axis model (for simulation).
    pub fn selected_model(&self) -> Option<AxisModel> {
        FitModels::from(self).selected_model()
    }
}

impl From<&SeriesFit> for FitModels {
    fn from(f: &SeriesFit) -> Self {
        FitModels {
            selected: f.selected,
            gm1: f.gm1.as_ref().map(|g| AxisModel::Gm1 { sigma_m: g.sigma_m, beta_per_s: g.beta_per_s, white_m: g.white_m }),
            gm2: f.gm2.as_ref().map(|g| AxisModel::Gm2 { a: g.a, b: g.b, zeta: g.zeta, omega_n_rad_s: g.omega_n_rad_s, white_m: g.white_m }),
        }
    }
}

/// Fits the models to a PSD of a series sampled every `p.dt_s`; `record_s` is the record's
/// length (for the warnings and the bound).
pub fn fit_psd(p: &Psd, record_s: f64, o: &FitOptions) -> SeriesFit {
    let bins = bins_from_psd(p, &o.bins);
    let mut f = fit_bins(bins, p.dt_s, p.variance, record_s, p.resolution_rad_s, o);
    // The bound counts the samples present, not the span with its gaps.
    if let (Some(g), Some(_)) = (f.gm1.as_ref(), f.beta_rel_sd_bound) {
        f.beta_rel_sd_bound = Some(crate::plan::beta_bound(g.beta_per_s, p.n_samples as f64 * p.dt_s, p.dt_s));
    }
    f
}

/// Fits the models to prepared bins (the entry point the curve_fit comparison uses).
pub fn fit_bins(bins: FitBins, dt: f64, variance: f64, record_s: f64, resolution_rad_s: f64, o: &FitOptions) -> SeriesFit {
    use ModelKind::{Gm1, Gm2};
    let mut warnings = Vec::new();
    let dt_model = match o.dt_model_s {
        Some(d) if d.is_finite() && d > 0.0 => d,
        Some(d) => {
            warnings.push(Warning::new(W::DtModelInvalid, format!("dt_model_s = {d} is not a positive number of seconds: the series' interval {dt} s is used")));
            dt
        }
        None => dt,
    };
    let n = bins.y.len();
    let mut out = SeriesFit { gm1: None, gm2: None, selected: None, warnings: vec![], bins, record_s, beta_rel_sd_bound: None, raw: vec![] };
    if n < 6 {
        // The warnings so far (a `dt_model_invalid` above) are kept beside `too_few_bins`: both
        // are true of this call. (Before, this path returned `too_few_bins` alone.)
        warnings.push(Warning::new(W::TooFewBins, format!("only {n} frequency bins: too short a record or too few samples per segment to fit a model")));
        out.warnings = warnings;
        return out;
    }
    let whites: &[bool] = match o.white {
        Some(true) => &[true],
        Some(false) => &[false],
        None => &[false, true],
    };
    // Each first-order fit once: the second-order fits start from them.
    let firsts: Vec<(bool, RawFit)> = whites
        .iter()
        .filter_map(|&w| fit_kind(if w { Kind::Gm1White } else { Kind::Gm1 }, &out.bins, dt, variance).map(|r| (w, r)))
        .collect();
    let g1 = best_aicc(firsts.iter().map(|(_, r)| r.clone()));
    let g2 = if o.model == ModelChoice::Only(Gm1) {
        None
    } else {
        best_aicc(firsts.iter().filter_map(|(w, r)| fit_gm2_from(if *w { Kind::Gm2White } else { Kind::Gm2 }, &out.bins, dt, r)))
    };
    let nyq = std::f64::consts::PI / dt;
    if let Some(r) = &g1 {
        let mut f = gm1_from(r, dt_model);
        if !r.converged {
            warnings.push(Warning::about(Gm1, W::NoConvergence, "the least-squares search did not converge"));
        }
        if r.bound_refit_failed {
            warnings.push(Warning::about(Gm1, W::BoundRefitFailed, format!(
                "β = {} left the band the bins cover and the refit with β held at its bound failed: the unbounded fit is shown, β is not identified",
                units::rate(f.beta_per_s, "/s")
            )));
        }
        if r.at_bound == Some(1) {
            let (lo, _) = gm1_beta_bounds(&out.bins, dt);
            if (f.beta_per_s - lo).abs() <= 1e-9 * lo {
                warnings.push(Warning::about(Gm1, W::BetaAtLowerBound, format!(
                    "β is held at its lower bound {} (a tenth of the lowest frequency fitted): the spectrum does not flatten in the band, so the time constant is longer than {} and only 2σ²β = {} (the in-band level, as for a random walk) is determined",
                    units::rate(lo, "/s"),
                    units::time(1.0 / lo),
                    units::rate(f.psd_numerator, "m²/s")
                )));
            } else {
                warnings.push(Warning::about(Gm1, W::BetaAtUpperBound, format!("β is held at its upper bound {} (ten times Nyquist): the spectrum is flat, white noise", units::rate(f.beta_per_s, "/s"))));
            }
        }
        if f.beta_per_s > 0.5 * nyq {
            warnings.push(Warning::about(
                Gm1,
                W::BetaNearNyquist,
                format!("β = {} is near or above the Nyquist frequency {}: the spectrum is flat, no correlated component is resolved", units::rate(f.beta_per_s, "/s"), units::rate(nyq, "rad/s")),
            ));
        }
        let w_lo = out.bins.omega_rad_s[0].max(resolution_rad_s);
        f.plateau_seen = f.beta_per_s >= 2.0 * w_lo;
        if !f.plateau_seen {
            warnings.push(Warning::about(Gm1, W::PlateauNotSeen, format!(
                "β = {} is below twice the lowest frequency fitted ({}): the flat part of the spectrum below β is hardly seen, so β rests on the segment length; use longer segments",
                units::rate(f.beta_per_s, "/s"),
                units::rate(w_lo, "rad/s")
            )));
        }
        if f.time_constant_s > record_s / 10.0 {
            warnings.push(Warning::about(Gm1, W::RecordTooShort, format!(
                "the time constant 1/β = {} exceeds a tenth of the record ({}): β is poorly determined (record at least {})",
                units::time(f.time_constant_s),
                units::time(record_s),
                units::time(10.0 * f.time_constant_s)
            )));
        }
        if !f.beta_at_bound && !(f.beta_per_s_se / f.beta_per_s < 0.5) {
            warnings.push(Warning::about(Gm1, W::BetaNotDetermined, format!("β's standard error is {:.0} % of β: not determined", 100.0 * f.beta_per_s_se / f.beta_per_s)));
        }
        if f.with_white && !(f.white_m_se / f.white_m < 0.5) {
            warnings.push(Warning::about(Gm1, W::WhiteNotDetermined, "the white-noise floor is not determined (standard error above half its value)"));
        }
        out.beta_rel_sd_bound = Some(crate::plan::beta_bound(f.beta_per_s, record_s, dt));
        out.gm1 = Some(f);
    } else {
        warnings.push(Warning::about(Gm1, W::NoFit, "no fit (the least-squares search found no finite solution)"));
    }
    let mut gm2_determined = false;
    if let Some(r) = &g2 {
        let f = gm2_from(r);
        if !r.converged {
            warnings.push(Warning::about(Gm2, W::NoConvergence, "the least-squares search did not converge"));
        }
        let rel = [f.a_se / f.a, f.b_se / f.b, f.zeta_se / f.zeta, f.omega_n_rad_s_se / f.omega_n_rad_s];
        gm2_determined = rel.iter().all(|v| *v < 0.5);
        if !gm2_determined {
            warnings.push(Warning::about(
                Gm2,
                W::ParametersNotDetermined,
                "some parameters are not determined (standard error above half their value): the data do not support a second-order model",
            ));
        }
        if let Some([_, p2]) = f.poles_rad_s {
            if p2 > 2.0 * nyq {
                warnings.push(Warning::about(Gm2, W::FastPoleAboveNyquist, format!("the fast pole {} lies above the Nyquist frequency: it only shapes the aliased tail", units::rate(p2, "rad/s"))));
            }
        }
        out.gm2 = Some(f);
    }
    out.selected = match (&g1, &g2, o.model) {
        (Some(_), _, ModelChoice::Only(Gm1)) => Some(Gm1),
        (_, Some(_), ModelChoice::Only(Gm2)) => Some(Gm2),
        (Some(a), Some(b), ModelChoice::Auto) => {
            if b.aicc < a.aicc - 2.0 && gm2_determined {
                Some(Gm2)
            } else if b.aicc < a.aicc - 2.0 {
                warnings.push(Warning::new(
                    W::Gm2Rejected,
                    format!("the second-order fit lowers AICc ({:.1} vs {:.1}) but its parameters are not determined: the first order is kept", b.aicc, a.aicc),
                ));
                Some(Gm1)
            } else {
                warnings.push(Warning::new(W::Gm2AddsNothing, format!("the second-order fit adds nothing over the first (AICc {:.1} vs {:.1})", b.aicc, a.aicc)));
                Some(Gm1)
            }
        }
        (Some(_), None, _) => Some(Gm1),
        (None, Some(_), _) => Some(Gm2),
        (None, None, _) => None,
    };
    let chi = |r: &RawFit| r.chi2 / (r.n_bins - r.kind.n_params()).max(1) as f64;
    if let Some(r) = match out.selected {
        Some(Gm1) => g1.as_ref(),
        Some(Gm2) => g2.as_ref(),
        None => None,
    } {
        if chi(r) > 3.0 {
            warnings.push(Warning::new(W::PoorChi2, format!("the selected model fits poorly (χ²/dof = {:.1}): its standard errors are inflated accordingly", chi(r))));
        }
    }
    out.raw = g1.into_iter().chain(g2).collect();
    out.warnings = warnings;
    out
}

fn best_aicc(fits: impl Iterator<Item = RawFit>) -> Option<RawFit> {
    fits.min_by(|a, b| a.aicc.total_cmp(&b.aicc))
}

/// Velocity error as band-limited white noise: the weighted slope of ln S against ln ω and
/// the level.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Flatness {
    /// Slope of the PSD in dB per decade, with its standard error.
    pub slope_db_per_decade: f64,
    pub slope_db_per_decade_se: f64,
    /// |slope| below 3 standard errors or 1 dB/decade.
    pub flat: bool,
    /// Weighted mean level of S (two-sided per rad/s) and the σ it implies for white noise
    /// sampled at Δt: √(S/Δt).
    pub level: f64,
    pub sigma_from_level: f64,
    /// Standard deviation of the series itself.
    pub sigma: f64,
    pub n_bins: usize,
}

pub fn flatness(bins: &FitBins, dt: f64, series_sd: f64) -> Option<Flatness> {
    let n = bins.y.len();
    if n < 3 {
        return None;
    }
    let (mut sw, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let w = 1.0 / (bins.s[i] * bins.s[i]);
        let x = bins.omega_rad_s[i].ln();
        sw += w;
        sx += w * x;
        sy += w * bins.y[i];
        sxx += w * x * x;
        sxy += w * x * bins.y[i];
    }
    let d = sw * sxx - sx * sx;
    let slope = (sw * sxy - sx * sy) / d;
    let se = (sw / d).sqrt();
    // Residual scatter beyond the χ² weights inflates the error.
    let icpt = (sy - slope * sx) / sw;
    let chi2: f64 = (0..n).map(|i| ((bins.y[i] - icpt - slope * bins.omega_rad_s[i].ln()) / bins.s[i]).powi(2)).sum();
    let se = se * (chi2 / (n - 2).max(1) as f64).max(1.0).sqrt();
    let level = (sy / sw).exp();
    // 10·log10 S against log10 ω: dB per decade = 10 × the ln-ln slope.
    let db = 10.0;
    Some(Flatness {
        slope_db_per_decade: slope * db,
        slope_db_per_decade_se: se * db,
        flat: (slope * db).abs() < (3.0 * se * db).max(1.0),
        level,
        sigma_from_level: (level / dt).sqrt(),
        sigma: series_sd,
        n_bins: n,
    })
}

/// Bode diagram of a fitted model's G(s): magnitude in dB and phase in degrees on a log grid.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Bode {
    pub omega_rad_s: Vec<f64>,
    pub magnitude_db: Vec<f64>,
    pub phase_deg: Vec<f64>,
}

/// G(s) of the first-order fit, √(2σ²β)/(s + β), or of the second-order one.
pub fn bode(gm1: Option<&Gm1Fit>, gm2: Option<&Gm2Fit>, omega_min: f64, omega_max: f64, n: usize) -> Bode {
    let mut b = Bode::default();
    for i in 0..n {
        let w = omega_min * (omega_max / omega_min).powf(i as f64 / (n - 1).max(1) as f64);
        let s = Complex::new(0.0, w);
        let g = match (gm1, gm2) {
            (_, Some(f)) => (s * f.a + f.b) / (s * s + s * (2.0 * f.zeta * f.omega_n_rad_s) + f.omega_n_rad_s * f.omega_n_rad_s),
            (Some(f), None) => Complex::new(f.tf_gain, 0.0) / (s + f.beta_per_s),
            (None, None) => return b,
        };
        b.omega_rad_s.push(w);
        b.magnitude_db.push(20.0 * g.norm().log10());
        b.phase_deg.push(g.arg().to_degrees());
    }
    b
}

/// The fitted ln S on `omega` with a pointwise band of ±1.96 standard errors from Cov θ (delta
/// method, derivatives by central differences): (centre, low, high), as S (not logs).
pub fn curve(r: &RawFit, dt: f64, omega: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let p = r.theta.len();
    let c = log_model(r.kind, &r.theta, dt, omega);
    let mut g = vec![vec![0.0; p]; omega.len()];
    let mut t = r.theta.clone();
    for j in 0..p {
        let h = 1e-6 * (1.0 + r.theta[j].abs());
        t[j] = r.theta[j] + h;
        let up = log_model(r.kind, &t, dt, omega);
        t[j] = r.theta[j] - h;
        let dn = log_model(r.kind, &t, dt, omega);
        t[j] = r.theta[j];
        for i in 0..omega.len() {
            g[i][j] = (up[i] - dn[i]) / (2.0 * h);
        }
    }
    let mut lo = Vec::with_capacity(omega.len());
    let mut hi = Vec::with_capacity(omega.len());
    for i in 0..omega.len() {
        let mut v = 0.0;
        for a in 0..p {
            for b in 0..p {
                v += g[i][a] * r.cov[a * p + b] * g[i][b];
            }
        }
        let sd = v.max(0.0).sqrt();
        lo.push((c[i] - 1.96 * sd).exp());
        hi.push((c[i] + 1.96 * sd).exp());
    }
    (c.iter().map(|v| v.exp()).collect(), lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_refit_at_the_bound_is_marked_not_silently_the_unbounded_fit() {
        let r = RawFit { kind: Kind::Gm1, theta: vec![1.0, -20.0], cov: vec![0.0; 4], chi2: 5.0, n_bins: 20, aicc: 9.0, converged: true, evaluations: 10, at_bound: None, bound_refit_failed: false };
        let lo = 1e-4f64;
        // The refit starts from θ with β at the bound.
        let failed = held_at_bound(r.clone(), lo, |t| {
            assert_eq!(t, [1.0, lo.ln()]);
            None
        });
        assert!(failed.bound_refit_failed);
        assert_eq!((failed.theta.clone(), failed.at_bound), (r.theta.clone(), None));
        let held = RawFit { theta: vec![1.2, lo.ln()], at_bound: Some(1), ..r.clone() };
        assert_eq!(held_at_bound(r, lo, |_| Some(held.clone())), held);
    }

    #[test]
    fn model_choice_is_auto_or_a_model_code() {
        for (text, c) in [("auto", ModelChoice::Auto), ("gm1", ModelChoice::Only(ModelKind::Gm1)), ("gm2", ModelChoice::Only(ModelKind::Gm2))] {
            assert_eq!(serde_json::from_value::<ModelChoice>(text.into()).unwrap(), c);
            assert_eq!(serde_json::to_value(c).unwrap(), text);
            assert_eq!(text.parse::<ModelChoice>().unwrap(), c);
        }
        let e = serde_json::from_str::<FitOptions>(r#"{"model": "gm3"}"#).unwrap_err().to_string();
        assert!(e.contains("gm1, gm2 or auto"), "{e}");
    }
}
