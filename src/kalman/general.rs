//! The hybrid filter for the general partition of the paper's eq. 19 (dynamic sizes).
//!
//! States x = [x_c; x_n; x_s] (n_c, n_n, n_s rows); measurements z = [z_c; z_n] with
//! z_c = x_c + e_c, e_c(k+1) = Ψ e_c(k) + v_c(k), v_c ~ N(0, V) (Ψ, V are n_c×n_c; first-order
//! Gauss-Markov per channel when diagonal), and z_n = x_n + d, d ~ N(0, D). Any of the three
//! groups may be empty except x_c (e.g. an up axis with position only: n_c = 1, n_n = 0, n_s = 2).
//!
//! Augmented x_a = [x; e_c], Φ_a = diag(Φ, Ψ), Q_a = diag(Q, V), C_a = [[I 0 0 I]; [0 I 0 0]].
//! y(k) = [z_c(k) − Ψ z_c(k−1); z_n(k)] = H x_a(k) + s(k), with A = Ψ N C_a Φ_a⁻¹ computed as
//! [[Ψ (rows c of Φ⁻¹), I]; [0, 0]] (no Ψ⁻¹), H = C_a − A, R = A Q_a Aᵀ + diag(0, D),
//! S = Q_a Aᵀ; the update is Simon §7.1 in the same Joseph-like form as [`super::step`].
//! Start as in the module docs of [`super`]: e_c(0) ~ N(0, Σ_e) with Σ_e = Ψ Σ_e Ψᵀ + V
//! (stationary), an ordinary update with z(0), H0 = C_a, R0 = diag(0, D); then differencing.

use nalgebra::{DMatrix, DVector};

/// The model of the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneralModel {
    pub nc: usize,
    pub nn: usize,
    pub ns: usize,
    /// n×n state transition, n = n_c + n_n + n_s (invertible).
    pub phi: DMatrix<f64>,
    /// n×n process noise covariance.
    pub q: DMatrix<f64>,
    /// n_c×n_c Gauss-Markov transition (spectral radius < 1).
    pub psi: DMatrix<f64>,
    /// n_c×n_c driving noise covariance.
    pub v: DMatrix<f64>,
    /// n_n×n_n white measurement noise covariance.
    pub d: DMatrix<f64>,
}

impl GeneralModel {
    pub fn n(&self) -> usize {
        self.nc + self.nn + self.ns
    }

    /// C_a (m × (n + n_c), m = n_c + n_n).
    pub fn c_a(&self) -> DMatrix<f64> {
        let (nc, nn, n) = (self.nc, self.nn, self.n());
        let mut c = DMatrix::zeros(nc + nn, n + nc);
        for i in 0..nc + nn {
            c[(i, i)] = 1.0;
        }
        for i in 0..nc {
            c[(i, n + i)] = 1.0;
        }
        c
    }

    pub fn phi_a(&self) -> DMatrix<f64> {
        let (n, nc) = (self.n(), self.nc);
        let mut f = DMatrix::zeros(n + nc, n + nc);
        f.view_mut((0, 0), (n, n)).copy_from(&self.phi);
        f.view_mut((n, n), (nc, nc)).copy_from(&self.psi);
        f
    }

    pub fn q_a(&self) -> DMatrix<f64> {
        let (n, nc) = (self.n(), self.nc);
        let mut q = DMatrix::zeros(n + nc, n + nc);
        q.view_mut((0, 0), (n, n)).copy_from(&self.q);
        q.view_mut((n, n), (nc, nc)).copy_from(&self.v);
        q
    }

    /// Stationary covariance of e_c: the solution of Σ = Ψ Σ Ψᵀ + V.
    pub fn e_cov(&self) -> Result<DMatrix<f64>, String> {
        let nc = self.nc;
        let kron = self.psi.kronecker(&self.psi);
        let lhs = DMatrix::<f64>::identity(nc * nc, nc * nc) - kron;
        let rhs = DVector::from_column_slice(self.v.as_slice());
        let sol = lhs.lu().solve(&rhs).ok_or("Ψ has an eigenvalue on the unit circle: e has no stationary variance")?;
        let s = DMatrix::from_column_slice(nc, nc, sol.as_slice());
        let s = (&s + s.transpose()) * 0.5;
        if s.clone().cholesky().is_none() {
            return Err("the stationary covariance of e is not positive definite (spectral radius of Ψ ≥ 1, or V singular)".into());
        }
        Ok(s)
    }

    /// A, H, R and S of the module docs.
    pub fn hybrid_matrices(&self) -> Result<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>), String> {
        let (nc, nn, n) = (self.nc, self.nn, self.n());
        let phi_inv = self.phi.clone().try_inverse().ok_or("Φ is not invertible")?;
        let mut a = DMatrix::zeros(nc + nn, n + nc);
        a.view_mut((0, 0), (nc, n)).copy_from(&(&self.psi * phi_inv.rows(0, nc)));
        for i in 0..nc {
            a[(i, n + i)] = 1.0;
        }
        let h = self.c_a() - &a;
        let qa = self.q_a();
        let mut r = &a * &qa * a.transpose();
        let mut rd = r.view_mut((nc, nc), (nn, nn));
        rd += &self.d;
        let s = &qa * a.transpose();
        Ok((a, h, r, s))
    }

    fn validate(&self) -> Result<(), String> {
        let n = self.n();
        let shape = |name: &str, m: &DMatrix<f64>, r: usize, c: usize| {
            if m.shape() != (r, c) {
                Err(format!("{name} is {}×{}, want {r}×{c}", m.nrows(), m.ncols()))
            } else if m.iter().any(|x| !x.is_finite()) {
                Err(format!("{name} has a value that is not a finite number"))
            } else {
                Ok(())
            }
        };
        if self.nc == 0 {
            return Err("the general hybrid needs at least one measurement with correlated noise (n_c ≥ 1)".into());
        }
        shape("Φ", &self.phi, n, n)?;
        shape("Q", &self.q, n, n)?;
        shape("Ψ", &self.psi, self.nc, self.nc)?;
        shape("V", &self.v, self.nc, self.nc)?;
        shape("D", &self.d, self.nn, self.nn)?;
        Ok(())
    }
}

/// The hybrid filter on a [`GeneralModel`].
#[derive(Clone, Debug)]
pub struct GeneralHybrid {
    pub x: DVector<f64>,
    pub p: DMatrix<f64>,
    /// Gain of the last step, (n + n_c) × m.
    pub k: DMatrix<f64>,
    phi_a: DMatrix<f64>,
    q_a: DMatrix<f64>,
    c_a: DMatrix<f64>,
    h: DMatrix<f64>,
    r: DMatrix<f64>,
    s: DMatrix<f64>,
    r0: DMatrix<f64>,
    psi: DMatrix<f64>,
    nc: usize,
    z_prev: DVector<f64>,
    step: usize,
}

fn symmetrise(p: &mut DMatrix<f64>) {
    let t = p.transpose();
    *p += t;
    *p *= 0.5;
}

impl GeneralHybrid {
    /// A filter with prior x(0) ~ N(x0, P0) for the n kinematic states.
    pub fn new(model: &GeneralModel, x0: &DVector<f64>, p0: &DMatrix<f64>) -> Result<Self, String> {
        model.validate()?;
        let (n, nc, nn) = (model.n(), model.nc, model.nn);
        if x0.len() != n || p0.shape() != (n, n) {
            return Err(format!("prior: x0 must have {n} values and P0 be {n}×{n}"));
        }
        let (_, h, r, s) = model.hybrid_matrices()?;
        let mut x = DVector::zeros(n + nc);
        x.rows_mut(0, n).copy_from(x0);
        let mut p = DMatrix::zeros(n + nc, n + nc);
        p.view_mut((0, 0), (n, n)).copy_from(p0);
        p.view_mut((n, n), (nc, nc)).copy_from(&model.e_cov()?);
        let mut r0 = DMatrix::zeros(nc + nn, nc + nn);
        r0.view_mut((nc, nc), (nn, nn)).copy_from(&model.d);
        Ok(GeneralHybrid {
            x,
            p,
            k: DMatrix::zeros(n + nc, nc + nn),
            phi_a: model.phi_a(),
            q_a: model.q_a(),
            c_a: model.c_a(),
            h,
            r,
            s,
            r0,
            psi: model.psi.clone(),
            nc,
            z_prev: DVector::zeros(nc),
            step: 0,
        })
    }

    /// Feeds z(k) = [z_c; z_n]; the first call is k = 0.
    pub fn step(&mut self, z: &[f64]) -> Result<(), String> {
        let m = self.c_a.nrows();
        if z.len() != m {
            return Err(format!("step {}: {} measurements, want {m}", self.step, z.len()));
        }
        let z = DVector::from_column_slice(z);
        let zc = z.rows(0, self.nc).into_owned();
        let zero_s = DMatrix::zeros(self.x.len(), m);
        let (y, h, r, s) = if self.step == 0 {
            (z.clone(), &self.c_a, &self.r0, &zero_s)
        } else {
            self.x = &self.phi_a * &self.x;
            self.p = &self.phi_a * &self.p * self.phi_a.transpose() + &self.q_a;
            symmetrise(&mut self.p);
            let mut y = z.clone();
            let d = &zc - &self.psi * &self.z_prev;
            y.rows_mut(0, self.nc).copy_from(&d);
            (y, &self.h, &self.r, &self.s)
        };
        let u = &self.p * h.transpose() + s;
        let hs = h * s;
        let sigma = h * &self.p * h.transpose() + &hs + hs.transpose() + r;
        let chol = sigma.cholesky().ok_or_else(|| format!("step {}: innovation covariance not positive definite", self.step))?;
        let k = chol.solve(&u.transpose()).transpose();
        let nu = &y - h * &self.x;
        self.x += &k * nu;
        let l = DMatrix::<f64>::identity(self.x.len(), self.x.len()) - &k * h;
        let ls = &l * s * k.transpose();
        self.p = &l * &self.p * l.transpose() + &k * r * k.transpose() - &ls - ls.transpose();
        symmetrise(&mut self.p);
        self.k = k;
        self.z_prev = zc;
        self.step += 1;
        Ok(())
    }
}
