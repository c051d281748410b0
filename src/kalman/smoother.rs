//! Rauch–Tung–Striebel smoother for whole records, on the augmented state x_a = [p, v, a, e]
//! (beyond the paper).
//!
//! The forward pass is the hybrid filter (or the augmented one): its x⁺(k), P⁺(k) are the
//! mean and covariance of x_a(k) given z(0..k), and its time update x⁻(k+1) = Φ_a x⁺(k),
//! P⁻(k+1) = Φ_a P⁺(k) Φ_aᵀ + Q_a is that of the augmented model, whose measurements
//! z(k) = C_a x_a(k) + [0; d(k)] have noise independent of the process noise. Given x_a(k+1),
//! x_a(k) is thus independent of z(k+1..), which is what RTS needs; so the usual backward pass
//! G = P⁺(k) Φ_aᵀ P⁻(k+1)⁻¹, x̂ˢ(k) = x⁺(k) + G(x̂ˢ(k+1) − x⁻(k+1)),
//! Pˢ(k) = P⁺(k) + G(Pˢ(k+1) − P⁻(k+1))Gᵀ gives E[x_a(k) | z(0..N−1)] and its covariance
//! (P⁻ is positive definite because Q_a is). Memory: 20 numbers per step.

use nalgebra::{Matrix3, SMatrix, SVector};

use super::step::Gauss;
use super::{augmented, check_lengths, var3, AxisFilter, Estimates, Hybrid, Method, Setup};

/// Smoothed estimates and the kinematic covariance per step (3×3 block of Pˢ).
#[derive(Clone, Debug, Default)]
pub struct Smoothed {
    pub estimates: Estimates,
    pub p3: Vec<Matrix3<f64>>,
}

/// Smooths a whole record, the forward pass by `forward` (hybrid or augmented).
pub fn smooth(forward: Method, setup: &Setup, z_pos: &[f64], z_vel: &[f64]) -> Result<Smoothed, String> {
    setup.validate()?;
    check_lengths(z_pos, z_vel)?;
    let n = z_pos.len();
    let mut fw: Vec<Gauss<4>> = Vec::with_capacity(n);
    match forward {
        Method::Hybrid | Method::HybridPrinted => {
            let mut f = Hybrid::new(setup, forward == Method::HybridPrinted);
            for (&zp, &zv) in z_pos.iter().zip(z_vel) {
                f.step([zp, zv])?;
                fw.push(*f.gauss());
            }
        }
        Method::Augmented => {
            let mut f = augmented(setup);
            for (&zp, &zv) in z_pos.iter().zip(z_vel) {
                f.step([zp, zv])?;
                fw.push(*f.gauss());
            }
        }
        m => return Err(format!("the smoother runs on the four-state filters (hybrid, augmented), not {}", m.name())),
    }
    let (xs, ps) = rts(&fw, &setup.model.phi_a(), &setup.model.q_a())?;
    let mut out = Smoothed { estimates: Estimates::with_capacity(n), p3: Vec::with_capacity(n) };
    for (x, p) in xs.iter().zip(&ps) {
        let p3 = p.fixed_view::<3, 3>(0, 0).into_owned();
        out.estimates.push(&[x[0], x[1], x[2]], &var3(&p3));
        out.p3.push(p3);
    }
    Ok(out)
}

/// The backward pass alone: from the forward posteriors x⁺(k), P⁺(k) of the augmented model
/// (one per step, a step without a measurement holding its prediction), the smoothed means
/// and covariances, for any augmented state (N = 4: a first-order error, N = 5: a second).
/// Used by [`smooth`] and by the log filter (`super::log`, whose forward pass has gaps and
/// restarts: RTS needs only that each forward posterior be E[x_a(k) | z(0..k)]).
pub fn rts<const N: usize>(fw: &[Gauss<N>], phi: &SMatrix<f64, N, N>, q: &SMatrix<f64, N, N>) -> Result<(Vec<SVector<f64, N>>, Vec<SMatrix<f64, N, N>>), String> {
    let n = fw.len();
    let mut xs = Vec::with_capacity(n);
    let mut ps = Vec::with_capacity(n);
    if let Some(last) = fw.last() {
        xs.push(last.x);
        ps.push(last.p);
    }
    for k in (0..n.saturating_sub(1)).rev() {
        let g = &fw[k];
        let x_pred = phi * g.x;
        let p_pred = phi * g.p * phi.transpose() + q;
        let chol = p_pred.cholesky().ok_or_else(|| format!("step {k}: predicted covariance not positive definite"))?;
        // G = P⁺ Φᵀ (P⁻)⁻¹, i.e. Gᵀ = (P⁻)⁻¹ Φ P⁺.
        let gain = chol.solve(&(phi * g.p)).transpose();
        let (x_next, p_next) = (xs.last().unwrap(), ps.last().unwrap());
        let x = g.x + gain * (x_next - x_pred);
        let mut p = g.p + gain * (p_next - p_pred) * gain.transpose();
        p = (p + p.transpose()) * 0.5;
        xs.push(x);
        ps.push(p);
    }
    xs.reverse();
    ps.reverse();
    Ok((xs, ps))
}
