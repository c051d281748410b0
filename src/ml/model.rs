//! The four models in state-space form, their parameter vectors and their correlation times
//! (equations in the parent module's docs).

use crate::model::ModelKind;
use nalgebra::{Matrix1, Matrix2, SMatrix, SVector, Vector1, Vector2};

use crate::fit::{gm2_transition, Kind};
use crate::model::AxisModel;

/// A stationary linear Gaussian model of one axis about its mean, in a state basis whose
/// stationary covariance is the identity: x(k+1) = Φ x(k) + w(k), w ~ N(0, Q), Q = I − ΦΦᵀ;
/// y(k) − μ = cᵀ x(k) + v(k), v ~ N(0, r).
#[derive(Clone, Copy, Debug)]
pub(crate) struct StateSpace<const M: usize> {
    pub phi: SMatrix<f64, M, M>,
    pub q: SMatrix<f64, M, M>,
    pub c: SVector<f64, M>,
    pub r: f64,
}

/// The state-space form of the natural log-parameters θ (see [`theta_names`]).
pub(crate) trait FromTheta: Sized {
    fn from_theta(theta: &[f64], white: bool, dt: f64) -> Self;
}

fn white_variance(theta: &[f64], white: bool, i: usize) -> f64 {
    if white {
        (2.0 * theta[i]).exp()
    } else {
        0.0
    }
}

impl FromTheta for StateSpace<1> {
    /// GM1: x = e/σ, Φ = Ψ = e^{−βΔt}, Q = 1 − Ψ², c = σ.
    fn from_theta(t: &[f64], white: bool, dt: f64) -> Self {
        let (sigma, beta) = (t[0].exp(), t[1].exp());
        StateSpace {
            phi: Matrix1::new((-beta * dt).exp()),
            q: Matrix1::new(-(-2.0 * beta * dt).exp_m1()),
            c: Vector1::new(sigma),
            r: white_variance(t, white, 2),
        }
    }
}

impl FromTheta for StateSpace<2> {
    /// GM2: x = [ξ/√P₁₁, ξ'/√P₂₂], Φ = D⁻¹e^{AΔt}D, Q = I − ΦΦᵀ, c = [b√P₁₁, a√P₂₂].
    fn from_theta(t: &[f64], white: bool, dt: f64) -> Self {
        let (a, b, wn, zeta) = (t[0].exp(), t[1].exp(), t[2].exp(), t[3].exp());
        let phi = scaled_transition(zeta, wn, dt);
        let q = Matrix2::identity() - phi * phi.transpose();
        StateSpace { phi, q: (q + q.transpose()) * 0.5, c: gm2_output(a, b, zeta, wn), r: white_variance(t, white, 4) }
    }
}

/// e^{Aτ} of [`gm2_transition`] in the basis ξ/√P₁₁, ξ'/√P₂₂: D⁻¹e^{Aτ}D with
/// D = diag(√P₁₁, √P₂₂), √(P₂₂/P₁₁) = ω_n.
pub(crate) fn scaled_transition(zeta: f64, wn: f64, tau: f64) -> Matrix2<f64> {
    let p = gm2_transition(zeta, wn, tau);
    Matrix2::new(p[(0, 0)], p[(0, 1)] * wn, p[(1, 0)] / wn, p[(1, 1)])
}

/// The output row of the second-order model in the scaled basis: [b√P₁₁, a√P₂₂] with
/// P₁₁ = 1/(4ζω_n³), P₂₂ = 1/(4ζω_n); its squared norm is the stationary variance.
pub(crate) fn gm2_output(a: f64, b: f64, zeta: f64, wn: f64) -> Vector2<f64> {
    Vector2::new(b / (4.0 * zeta * wn.powi(3)).sqrt(), a / (4.0 * zeta * wn).sqrt())
}

/// Names of θ's entries, in the order of fit.rs: GM1 (ln σ, ln β[, ln w]), GM2 (ln a, ln b,
/// ln ω_n, ln ζ[, ln w]).
pub(crate) fn theta_names(kind: Kind) -> &'static [&'static str] {
    let all: &'static [&'static str] =
        if kind.model() == ModelKind::Gm2 { &["ln_a", "ln_b", "ln_omega_n", "ln_zeta", "ln_white_m"] } else { &["ln_sigma_m", "ln_beta", "ln_white_m"] };
    &all[..kind.n_params()]
}

/// θ of an [`AxisModel`] of the same order as `kind` (ln w only when `kind` has a white floor).
pub(crate) fn theta_of_model(kind: Kind, m: &AxisModel) -> Result<Vec<f64>, String> {
    m.validate()?;
    let mut t = match (*m, (kind.model() == ModelKind::Gm2)) {
        (AxisModel::Gm1 { sigma_m, beta_per_s, .. }, false) if sigma_m > 0.0 => vec![sigma_m.ln(), beta_per_s.ln()],
        // The likelihood depends on a² and b² only.
        (AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, .. }, true) if a != 0.0 && b != 0.0 => vec![a.abs().ln(), b.abs().ln(), omega_n_rad_s.ln(), zeta.ln()],
        _ => return Err(format!("the model does not fit {kind:?} (or has a zero sigma_m, a or b)")),
    };
    if kind.white() {
        if m.white_m() <= 0.0 {
            return Err("a model with a white floor needs white_m > 0".into());
        }
        t.push(m.white_m().ln());
    }
    Ok(t)
}

/// ln(1 + eˣ) without overflow.
fn softplus(x: f64) -> f64 {
    if x > 40.0 {
        x
    } else {
        x.exp().ln_1p()
    }
}

/// ln of the stationary variance of the second-order model with b = 1 and a = ρ:
/// P₁₁ + ρ²P₂₂ = (1/ω_n² + ρ²)/(4ζω_n).
fn gm2_ln_unit_variance(ln_rho: f64, ln_wn: f64, ln_zeta: f64) -> f64 {
    -(4.0f64.ln() + ln_zeta + ln_wn) - 2.0 * ln_wn + softplus(2.0 * (ln_rho + ln_wn))
}

/// ln σ, the stationary standard deviation of the correlated part.
pub(crate) fn ln_sigma(kind: Kind, t: &[f64]) -> f64 {
    if kind.model() == ModelKind::Gm2 {
        t[1] + 0.5 * gm2_ln_unit_variance(t[0] - t[1], t[2], t[3])
    } else {
        t[0]
    }
}

/// θ from the search vector ψ (the scale profiled out) and ln σ:
/// GM1 ψ = (ln β[, ln w/σ]); GM2 ψ = (ln ω_n, ln ζ, ln a/b[, ln w/σ]).
pub(crate) fn theta_of(kind: Kind, psi: &[f64], ln_sig: f64) -> Vec<f64> {
    let mut t = if kind.model() == ModelKind::Gm2 {
        let ln_b = ln_sig - 0.5 * gm2_ln_unit_variance(psi[2], psi[0], psi[1]);
        vec![ln_b + psi[2], ln_b, psi[0], psi[1]]
    } else {
        vec![ln_sig, psi[0]]
    };
    if kind.white() {
        t.push(psi[psi.len() - 1] + ln_sig);
    }
    t
}

/// The inverse of [`theta_of`]: (ψ, ln σ).
pub(crate) fn psi_of(kind: Kind, t: &[f64]) -> (Vec<f64>, f64) {
    let ls = ln_sigma(kind, t);
    let mut psi = if kind.model() == ModelKind::Gm2 { vec![t[2], t[3], t[0] - t[1]] } else { vec![t[1]] };
    if kind.white() {
        psi.push(t[t.len() - 1] - ls);
    }
    (psi, ls)
}

/// The real poles ω_n(ζ ∓ √(ζ² − 1)) when ζ ≥ 1 (the slow one written without cancellation).
pub(crate) fn poles(zeta: f64, wn: f64) -> Option<[f64; 2]> {
    (zeta >= 1.0).then(|| {
        let s = zeta + (zeta * zeta - 1.0).sqrt();
        [wn / s, wn * s]
    })
}

/// The correlation time τ_e of the correlated part: the first lag at which its autocorrelation
/// falls to 1/e. GM1: 1/β. GM2: the root of ρ(τ) = cᵀΦ(τ)c/cᵀc = 1/e, with Φ(τ) the closed-form
/// transition over τ, bracketed on lags growing by 5 % from a twentieth of the fast time
/// constant (finer than any oscillation before the first 1/e crossing) and bisected to rounding.
pub(crate) fn tau_e(kind: Kind, t: &[f64]) -> f64 {
    if !(kind.model() == ModelKind::Gm2) {
        return (-t[1]).exp();
    }
    let (a, b, wn, zeta) = (t[0].exp(), t[1].exp(), t[2].exp(), t[3].exp());
    let c = gm2_output(a, b, zeta, wn);
    let target = (-1.0f64).exp() * c.norm_squared();
    let below = |tau: f64| c.dot(&(scaled_transition(zeta, wn, tau) * c)) <= target;
    let fast = poles(zeta, wn).map_or(wn, |p| p[1]);
    let h = 0.05 / fast;
    let (mut lo, mut hi) = (0.0, h);
    let mut found = false;
    for _ in 0..100_000 {
        if below(hi) {
            found = true;
            break;
        }
        lo = hi;
        hi = hi * 1.05 + h;
    }
    if !found {
        return f64::INFINITY;
    }
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return hi;
        }
        if below(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
}
