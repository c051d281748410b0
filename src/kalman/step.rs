//! The fixed-size Kalman steps (nalgebra `SMatrix`, no allocation): time update, ordinary
//! update, the update with correlated process and measurement noise (D. Simon, *Optimal State
//! Estimation*, 2006, §7.1) and the one-step predictor with same-time correlated noise
//! (Bryson–Henrikson).
//!
//! Conventions: x(k) = F x(k−1) + w(k−1), y(k) = H x(k) + s(k), E[w wᵀ] = Q, E[s sᵀ] = R,
//! E[w(k−1) s(k)ᵀ] = S (FilterPy's `M` in `update_correlated`). Every covariance is
//! symmetrised after each step. The ordinary update (used with the near-singular R of the
//! augmented filter) and the predictor use Joseph forms, the covariance of the new error for
//! the gain used; the correlated update uses the textbook form, which measured as well (see
//! [`Form`]): P stays exactly symmetric and positive (semi-)definite up to rounding over 10⁶
//! steps (tests/kalman.rs).

use nalgebra::{Matrix2, SMatrix, SVector};

/// A Gaussian: mean `x`, covariance `p`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gauss<const N: usize> {
    pub x: SVector<f64, N>,
    pub p: SMatrix<f64, N, N>,
}

/// What an update computed: gain, innovation covariance Σ and νᵀΣ⁻¹ν.
#[derive(Clone, Copy, Debug)]
pub struct Update<const N: usize, const M: usize> {
    pub k: SMatrix<f64, N, M>,
    pub sigma: SMatrix<f64, M, M>,
    pub nis: f64,
}

/// How P⁺ is formed in [`Gauss::update_correlated_form`]. The filters use
/// [`Form::TextbookSymmetrised`]: over 10⁶ steps of the paper's example it kept P exactly
/// symmetric, the kinematic block positive definite and the smallest eigenvalue of the
/// (singular) 4×4 P⁺ above −2e-13 of the largest, as well as the Joseph-like form did
/// (tests/kalman.rs), at 1.6× the speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// P⁺ = (I−KH)P⁻(I−KH)ᵀ + KRKᵀ − (I−KH)SKᵀ − KSᵀ(I−KH)ᵀ, symmetrised.
    Joseph,
    /// The textbook P⁺ = P⁻ − K(HP⁻ + Sᵀ), as is.
    Textbook,
    /// The textbook form, symmetrised.
    TextbookSymmetrised,
}

#[inline(always)]
fn symmetrise<const N: usize>(p: &mut SMatrix<f64, N, N>) {
    for i in 0..N {
        for j in 0..i {
            let m = 0.5 * (p[(i, j)] + p[(j, i)]);
            p[(i, j)] = m;
            p[(j, i)] = m;
        }
    }
}

/// Inverse of a symmetric positive definite M×M matrix, None if it is not.
#[inline(always)]
fn spd_inverse<const M: usize>(s: &SMatrix<f64, M, M>) -> Option<SMatrix<f64, M, M>> {
    if M == 2 {
        let (a, b, d) = (s[(0, 0)], 0.5 * (s[(0, 1)] + s[(1, 0)]), s[(1, 1)]);
        let det = a * d - b * b;
        if !(a > 0.0 && det > 0.0) {
            return None;
        }
        let mut inv = SMatrix::<f64, M, M>::zeros();
        inv[(0, 0)] = d / det;
        inv[(1, 1)] = a / det;
        inv[(0, 1)] = -b / det;
        inv[(1, 0)] = -b / det;
        return Some(inv);
    }
    s.cholesky().map(|c| c.inverse())
}

/// Condition number (2-norm) of a symmetric 2×2 matrix.
pub fn cond2(s: &Matrix2<f64>) -> f64 {
    let (a, b, d) = (s[(0, 0)], 0.5 * (s[(0, 1)] + s[(1, 0)]), s[(1, 1)]);
    let m = 0.5 * (a + d);
    let r = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    let (hi, lo) = (m + r, m - r);
    if lo <= 0.0 {
        f64::INFINITY
    } else {
        hi / lo
    }
}

/// Φ_a P Φ_aᵀ for Φ_a = diag(Φ, Ψ…) with Φ the constant-white-noise-jerk transition
/// [[1, T, T²/2], [0, 1, T], [0, 0, 1]] on the first three states and Ψ on any fourth:
/// the same product as the dense one, in about a fifth of the operations.
#[inline(always)]
pub fn cwnj_congruence<const N: usize>(p: &SMatrix<f64, N, N>, t: f64, psi: f64) -> SMatrix<f64, N, N> {
    let h = 0.5 * t * t;
    // M = Φ_a P (rows).
    let mut m = *p;
    for j in 0..N {
        m[(0, j)] = p[(0, j)] + t * p[(1, j)] + h * p[(2, j)];
        m[(1, j)] = p[(1, j)] + t * p[(2, j)];
        if N == 4 {
            m[(3, j)] = psi * p[(3, j)];
        }
    }
    // M Φ_aᵀ (columns).
    let mut out = m;
    for i in 0..N {
        out[(i, 0)] = m[(i, 0)] + t * m[(i, 1)] + h * m[(i, 2)];
        out[(i, 1)] = m[(i, 1)] + t * m[(i, 2)];
        if N == 4 {
            out[(i, 3)] = psi * m[(i, 3)];
        }
    }
    out
}

impl<const N: usize> Gauss<N> {
    /// Time update with the constant-white-noise-jerk Φ_a of [`cwnj_congruence`]:
    /// the same as [`Gauss::predict`] with that F.
    #[inline]
    pub fn predict_cwnj(&mut self, t: f64, psi: f64, q: &SMatrix<f64, N, N>) {
        let x = self.x;
        self.x[0] = x[0] + t * x[1] + 0.5 * t * t * x[2];
        self.x[1] = x[1] + t * x[2];
        if N == 4 {
            self.x[3] = psi * x[3];
        }
        self.p = cwnj_congruence(&self.p, t, psi) + q;
        symmetrise(&mut self.p);
    }

    /// Time update: x⁻ = F x⁺, P⁻ = F P⁺ Fᵀ + Q.
    #[inline]
    pub fn predict(&mut self, f: &SMatrix<f64, N, N>, q: &SMatrix<f64, N, N>) {
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + q;
        symmetrise(&mut self.p);
    }

    /// Ordinary update with y = H x + n, n ~ N(0, R) independent of the prior:
    /// K = P⁻Hᵀ(HP⁻Hᵀ + R)⁻¹, P⁺ = (I−KH)P⁻(I−KH)ᵀ + KRKᵀ (Joseph form). R may be singular.
    #[inline]
    pub fn update<const M: usize>(&mut self, y: &SVector<f64, M>, h: &SMatrix<f64, M, N>, r: &SMatrix<f64, M, M>) -> Option<Update<N, M>> {
        let u = self.p * h.transpose();
        let sigma = h * u + r;
        let sigma_inv = spd_inverse(&sigma)?;
        let k = u * sigma_inv;
        let nu = y - h * self.x;
        let nis = (nu.transpose() * sigma_inv * nu)[(0, 0)];
        self.x += k * nu;
        let l = SMatrix::<f64, N, N>::identity() - k * h;
        self.p = l * self.p * l.transpose() + k * r * k.transpose();
        symmetrise(&mut self.p);
        Some(Update { k, sigma, nis })
    }

    /// Update with measurement noise correlated with the process noise of the last time update
    /// (Simon §7.1): Σ = HP⁻Hᵀ + HS + SᵀHᵀ + R, K = (P⁻Hᵀ + S)Σ⁻¹, x⁺ = x⁻ + K(y − Hx⁻),
    /// P⁺ = P⁻ − K(HP⁻ + Sᵀ), symmetrised ([`Form::TextbookSymmetrised`]).
    #[inline]
    pub fn update_correlated<const M: usize>(
        &mut self,
        y: &SVector<f64, M>,
        h: &SMatrix<f64, M, N>,
        r: &SMatrix<f64, M, M>,
        s: &SMatrix<f64, N, M>,
    ) -> Option<Update<N, M>> {
        self.update_correlated_form(y, h, r, s, Form::TextbookSymmetrised)
    }

    /// [`Gauss::update_correlated`] with the covariance form chosen.
    #[inline]
    pub fn update_correlated_form<const M: usize>(
        &mut self,
        y: &SVector<f64, M>,
        h: &SMatrix<f64, M, N>,
        r: &SMatrix<f64, M, M>,
        s: &SMatrix<f64, N, M>,
        form: Form,
    ) -> Option<Update<N, M>> {
        let u = self.p * h.transpose() + s; // P⁻Hᵀ + S: covariance of the prior error and ν
        // Σ = HP⁻Hᵀ + HS + SᵀHᵀ + R = H(P⁻Hᵀ + S) + (HS)ᵀ + R.
        let sigma = h * u + (h * s).transpose() + r;
        let sigma_inv = spd_inverse(&sigma)?;
        let k = u * sigma_inv;
        let nu = y - h * self.x;
        let nis = (nu.transpose() * sigma_inv * nu)[(0, 0)];
        self.x += k * nu;
        match form {
            Form::Joseph => {
                let l = SMatrix::<f64, N, N>::identity() - k * h;
                let ls = l * s * k.transpose();
                self.p = l * self.p * l.transpose() + k * r * k.transpose() - ls - ls.transpose();
                symmetrise(&mut self.p);
            }
            Form::Textbook => self.p -= k * u.transpose(),
            Form::TextbookSymmetrised => {
                self.p -= k * u.transpose();
                symmetrise(&mut self.p);
            }
        }
        Some(Update { k, sigma, nis })
    }

    /// One-step predictor with same-time correlated noise: x(k) = F x(k−1) + w(k−1),
    /// y = H x(k−1) + s, E[w(k−1) sᵀ] = M. From the estimate of x(k−1) given the measurements
    /// before y, gives that of x(k) given y too: Σ = HPHᵀ + R, K = (FPHᵀ + M)Σ⁻¹,
    /// x ← Fx + K(y − Hx), P ← (F−KH)P(F−KH)ᵀ + Q + KRKᵀ − MKᵀ − KMᵀ.
    #[inline]
    pub fn predict_correlated<const M: usize>(
        &mut self,
        y: &SVector<f64, M>,
        f: &SMatrix<f64, N, N>,
        q: &SMatrix<f64, N, N>,
        h: &SMatrix<f64, M, N>,
        r: &SMatrix<f64, M, M>,
        m: &SMatrix<f64, N, M>,
    ) -> Option<Update<N, M>> {
        let sigma = h * self.p * h.transpose() + r;
        let sigma_inv = spd_inverse(&sigma)?;
        let k = (f * self.p * h.transpose() + m) * sigma_inv;
        let nu = y - h * self.x;
        let nis = (nu.transpose() * sigma_inv * nu)[(0, 0)];
        self.x = f * self.x + k * nu;
        let l = f - k * h;
        let mk = m * k.transpose();
        self.p = l * self.p * l.transpose() + q + k * r * k.transpose() - mk - mk.transpose();
        symmetrise(&mut self.p);
        Some(Update { k, sigma, nis })
    }
}

impl Gauss<4> {
    /// [`Gauss::update_correlated`] for the hybrid filter's structure on the one-axis model:
    /// H = [[h₀, h₁, h₂, 0], [0, 1, 0, 0]] and S = [s, 0] (A's second row is zero). The same
    /// equations with the zeros left out and P⁺ formed on its upper triangle (exactly
    /// symmetric): about half the operations (the wasm benchmark's inner loop).
    #[inline]
    pub fn update_correlated_hybrid(&mut self, y: &nalgebra::Vector2<f64>, h: &[f64; 3], r: &Matrix2<f64>, s: &nalgebra::Vector4<f64>) -> Option<Update<4, 2>> {
        let p = &self.p;
        let mut u = SMatrix::<f64, 4, 2>::zeros(); // P⁻Hᵀ + S
        for i in 0..4 {
            u[(i, 0)] = p[(i, 0)] * h[0] + p[(i, 1)] * h[1] + p[(i, 2)] * h[2] + s[i];
            u[(i, 1)] = p[(i, 1)];
        }
        // Σ = HU + (HS)ᵀ + R, HS = [[h·s, 0], [s₁, 0]].
        let hs = h[0] * s[0] + h[1] * s[1] + h[2] * s[2];
        let mut sigma = Matrix2::zeros();
        sigma[(0, 0)] = h[0] * u[(0, 0)] + h[1] * u[(1, 0)] + h[2] * u[(2, 0)] + hs + r[(0, 0)];
        sigma[(0, 1)] = h[0] * u[(0, 1)] + h[1] * u[(1, 1)] + h[2] * u[(2, 1)] + s[1] + r[(0, 1)];
        sigma[(1, 0)] = u[(1, 0)] + r[(1, 0)];
        sigma[(1, 1)] = u[(1, 1)] + r[(1, 1)];
        let sigma_inv = spd_inverse(&sigma)?;
        let k = u * sigma_inv;
        let x = &self.x;
        let nu = nalgebra::Vector2::new(y[0] - (h[0] * x[0] + h[1] * x[1] + h[2] * x[2]), y[1] - x[1]);
        let nis = (nu.transpose() * sigma_inv * nu)[(0, 0)];
        self.x += k * nu;
        for i in 0..4 {
            for j in i..4 {
                let v = self.p[(i, j)] - (k[(i, 0)] * u[(j, 0)] + k[(i, 1)] * u[(j, 1)]);
                self.p[(i, j)] = v;
                self.p[(j, i)] = v;
            }
        }
        Some(Update { k, sigma, nis })
    }
}

/// The constants of [`Gauss::step_hybrid_cwnj`]: the one-axis hybrid filter's model in the
/// structure it has (module docs of [`super`]): Φ_a = diag([[1, t, t²/2], [0, 1, t], [0, 0, 1]], Ψ),
/// Q_a = diag(Q, V) with Q symmetric, H = [[h₀, h₁, h₂, 0], [0, 1, 0, 0]], S = [s, 0], R.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridConsts {
    pub t: f64,
    pub psi: f64,
    /// Upper triangle of Q_a: q00, q01, q02, q11, q12, q22, and q33 = V (Q_a's e row is 0 elsewhere).
    pub q: [f64; 7],
    pub h: [f64; 3],
    pub s: [f64; 4],
    /// R00, R01, R11.
    pub r: [f64; 3],
}

impl HybridConsts {
    pub fn new(t: f64, psi: f64, q_a: &nalgebra::Matrix4<f64>, h: &[f64; 3], s: &nalgebra::Vector4<f64>, r: &Matrix2<f64>) -> Self {
        HybridConsts {
            t,
            psi,
            q: [q_a[(0, 0)], q_a[(0, 1)], q_a[(0, 2)], q_a[(1, 1)], q_a[(1, 2)], q_a[(2, 2)], q_a[(3, 3)]],
            h: *h,
            s: [s[0], s[1], s[2], s[3]],
            r: [r[(0, 0)], 0.5 * (r[(0, 1)] + r[(1, 0)]), r[(1, 1)]],
        }
    }
}

impl Gauss<4> {
    /// One whole step of the hybrid filter from k ≥ 1 on: the time update
    /// [`Gauss::predict_cwnj`] followed by [`Gauss::update_correlated_hybrid`], fused on the ten
    /// numbers of P's upper triangle held in locals (no intermediate matrices, no separate
    /// symmetrisation: P is formed on its upper triangle and mirrored, so it is exactly
    /// symmetric). The same equations as the two, in a different order of the roundings
    /// (the dense update of [`Gauss::update_correlated`] is the reference, tests in
    /// `super::tests`); about 170 floating-point operations and one division per step: the
    /// inner loop of the wasm benchmark.
    #[inline(always)]
    pub fn step_hybrid_cwnj(&mut self, c: &HybridConsts, y: [f64; 2]) -> Option<Update<4, 2>> {
        let (t, psi) = (c.t, c.psi);
        let hh = 0.5 * t * t;
        let p = &self.p;
        // Upper triangle of P⁺(k−1).
        let (p00, p01, p02, p03) = (p[(0, 0)], p[(0, 1)], p[(0, 2)], p[(0, 3)]);
        let (p11, p12, p13) = (p[(1, 1)], p[(1, 2)], p[(1, 3)]);
        let (p22, p23, p33) = (p[(2, 2)], p[(2, 3)], p[(3, 3)]);
        // M = Φ_a P: row 0 (all columns), row 1 (columns 1..3); rows 2 and 3 are P's and Ψ P's.
        let m00 = p00 + t * p01 + hh * p02;
        let m01 = p01 + t * p11 + hh * p12;
        let m02 = p02 + t * p12 + hh * p22;
        let m03 = p03 + t * p13 + hh * p23;
        let m11 = p11 + t * p12;
        let m12 = p12 + t * p22;
        let m13 = p13 + t * p23;
        // P⁻ = M Φ_aᵀ + Q_a, upper triangle.
        let q = &c.q;
        let n00 = m00 + t * m01 + hh * m02 + q[0];
        let n01 = m01 + t * m02 + q[1];
        let n02 = m02 + q[2];
        let n03 = psi * m03;
        let n11 = m11 + t * m12 + q[3];
        let n12 = m12 + q[4];
        let n13 = psi * m13;
        let n22 = p22 + q[5];
        let n23 = psi * p23;
        let n33 = psi * (psi * p33) + q[6];
        // U = P⁻Hᵀ + S: column 0 is P⁻h + s, column 1 is P⁻'s column 1.
        let (h0, h1, h2) = (c.h[0], c.h[1], c.h[2]);
        let s = &c.s;
        let u0 = n00 * h0 + n01 * h1 + n02 * h2 + s[0];
        let u1 = n01 * h0 + n11 * h1 + n12 * h2 + s[1];
        let u2 = n02 * h0 + n12 * h1 + n22 * h2 + s[2];
        let u3 = n03 * h0 + n13 * h1 + n23 * h2 + s[3];
        let (w0, w1, w2, w3) = (n01, n11, n12, n13);
        // Σ = HU + (HS)ᵀ + R (symmetric: Σ01 = h·P⁻[:,1] + s₁ + R01 = u1 + R01).
        let hs = h0 * s[0] + h1 * s[1] + h2 * s[2];
        let a = h0 * u0 + h1 * u1 + h2 * u2 + hs + c.r[0];
        let b = u1 + c.r[1];
        let d = n11 + c.r[2];
        let det = a * d - b * b;
        if !(a > 0.0 && det > 0.0) {
            return None;
        }
        let inv = 1.0 / det;
        let (i00, i01, i11) = (d * inv, -b * inv, a * inv);
        // K = U Σ⁻¹.
        let (k00, k01) = (u0 * i00 + w0 * i01, u0 * i01 + w0 * i11);
        let (k10, k11) = (u1 * i00 + w1 * i01, u1 * i01 + w1 * i11);
        let (k20, k21) = (u2 * i00 + w2 * i01, u2 * i01 + w2 * i11);
        let (k30, k31) = (u3 * i00 + w3 * i01, u3 * i01 + w3 * i11);
        // State: x⁻ = Φ_a x⁺, ν = y − Hx⁻, x⁺ = x⁻ + Kν.
        let x = &mut self.x;
        let x0 = x[0] + t * x[1] + hh * x[2];
        let x1 = x[1] + t * x[2];
        let x2 = x[2];
        let x3 = psi * x[3];
        let nu0 = y[0] - (h0 * x0 + h1 * x1 + h2 * x2);
        let nu1 = y[1] - x1;
        x[0] = x0 + (k00 * nu0 + k01 * nu1);
        x[1] = x1 + (k10 * nu0 + k11 * nu1);
        x[2] = x2 + (k20 * nu0 + k21 * nu1);
        x[3] = x3 + (k30 * nu0 + k31 * nu1);
        let nis = nu0 * (i00 * nu0 + i01 * nu1) + nu1 * (i01 * nu0 + i11 * nu1);
        // P⁺ = P⁻ − K Uᵀ on the upper triangle, mirrored.
        let ku = |ki0: f64, ki1: f64, uj: f64, wj: f64| ki0 * uj + ki1 * wj;
        let v = [
            n00 - ku(k00, k01, u0, w0),
            n01 - ku(k00, k01, u1, w1),
            n02 - ku(k00, k01, u2, w2),
            n03 - ku(k00, k01, u3, w3),
            n11 - ku(k10, k11, u1, w1),
            n12 - ku(k10, k11, u2, w2),
            n13 - ku(k10, k11, u3, w3),
            n22 - ku(k20, k21, u2, w2),
            n23 - ku(k20, k21, u3, w3),
            n33 - ku(k30, k31, u3, w3),
        ];
        self.p = nalgebra::Matrix4::new(
            v[0], v[1], v[2], v[3], //
            v[1], v[4], v[5], v[6], //
            v[2], v[5], v[7], v[8], //
            v[3], v[6], v[8], v[9],
        );
        let k = SMatrix::<f64, 4, 2>::new(k00, k01, k10, k11, k20, k21, k30, k31);
        Some(Update { k, sigma: Matrix2::new(a, b, b, d), nis })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector2};

    #[test]
    fn correlated_update_with_zero_s_is_the_ordinary_update_and_forms_agree() {
        let p = Matrix3::new(2.0, 0.3, 0.1, 0.3, 1.0, 0.2, 0.1, 0.2, 0.5);
        let h = SMatrix::<f64, 2, 3>::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        let r = Matrix2::new(0.4, 0.0, 0.0, 0.1);
        let s = SMatrix::<f64, 3, 2>::new(0.05, 0.0, 0.0, 0.02, 0.01, 0.01);
        let y = Vector2::new(0.7, -0.2);
        // Textbook ordinary update, written out.
        let sig = h * p * h.transpose() + r;
        let k = p * h.transpose() * sig.try_inverse().unwrap();
        let want_p = p - k * h * p;
        let mut g = Gauss { x: nalgebra::Vector3::zeros(), p };
        g.update(&y, &h, &r).unwrap();
        assert!((g.p - want_p).abs().max() < 1e-14, "Joseph form vs P − KHP");
        assert!((g.x - k * y).abs().max() < 1e-14);
        // With S ≠ 0 the three forms agree for the optimal gain.
        let mut a = Gauss { x: nalgebra::Vector3::zeros(), p };
        let mut b = a;
        a.update_correlated_form(&y, &h, &r, &s, Form::Joseph).unwrap();
        b.update_correlated_form(&y, &h, &r, &s, Form::Textbook).unwrap();
        assert!((a.p - b.p).abs().max() < 1e-14, "Joseph-like vs textbook P⁺ with S");
        assert!((a.x - b.x).abs().max() < 1e-14);
    }

    #[test]
    fn cwnj_congruence_equals_dense_product() {
        let (t, psi) = (0.05, 0.99);
        let f = nalgebra::Matrix4::new(1.0, t, t * t / 2.0, 0.0, 0.0, 1.0, t, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, psi);
        let a = nalgebra::Matrix4::from_fn(|i, j| ((i * 4 + j) as f64 * 0.37).sin());
        let p = a * a.transpose();
        assert!((cwnj_congruence(&p, t, psi) - f * p * f.transpose()).abs().max() < 1e-14);
        let p3 = p.fixed_view::<3, 3>(0, 0).into_owned();
        let f3 = f.fixed_view::<3, 3>(0, 0).into_owned();
        assert!((cwnj_congruence(&p3, t, psi) - f3 * p3 * f3.transpose()).abs().max() < 1e-14);
    }

    #[test]
    fn cond2_of_diagonal() {
        assert!((cond2(&Matrix2::new(4.0, 0.0, 0.0, 0.5)) - 8.0).abs() < 1e-12);
        assert_eq!(cond2(&Matrix2::new(1.0, 1.0, 1.0, 1.0)), f64::INFINITY);
    }
}
