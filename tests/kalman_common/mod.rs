//! Independent references for the Kalman tests, shared by tests/kalman.rs (native) and
//! tests/wasm_kalman.rs (wasm): the model written out from the paper's section 4 (not taken
//! from the core), the exact conditional mean and covariance from the joint Gaussian of the
//! whole trajectory (one big covariance matrix), the discrete Riccati equation solved by
//! doubling, and the FilterPy reference vectors.
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};

/// The paper's section 4 model, written out here.
#[derive(Clone, Copy, Debug)]
pub struct Model {
    pub t: f64,
    pub q: f64,
    pub d: f64,
    pub v: f64,
    pub psi: f64,
}

pub const PAPER: Model = Model { t: 0.05, q: 1e-6, d: 1e-4, v: 9e-4, psi: 0.999925 };

impl Model {
    pub fn phi(&self) -> DMatrix<f64> {
        let t = self.t;
        DMatrix::from_row_slice(3, 3, &[1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0])
    }
    pub fn qm(&self) -> DMatrix<f64> {
        let t = self.t;
        let q = self.q;
        DMatrix::from_row_slice(
            3,
            3,
            &[
                q * t.powi(5) / 20.0,
                q * t.powi(4) / 8.0,
                q * t.powi(3) / 6.0,
                q * t.powi(4) / 8.0,
                q * t.powi(3) / 3.0,
                q * t.powi(2) / 2.0,
                q * t.powi(3) / 6.0,
                q * t.powi(2) / 2.0,
                q * t,
            ],
        )
    }
    pub fn phi_a(&self) -> DMatrix<f64> {
        let mut f = DMatrix::zeros(4, 4);
        f.view_mut((0, 0), (3, 3)).copy_from(&self.phi());
        f[(3, 3)] = self.psi;
        f
    }
    pub fn q_a(&self) -> DMatrix<f64> {
        let mut q = DMatrix::zeros(4, 4);
        q.view_mut((0, 0), (3, 3)).copy_from(&self.qm());
        q[(3, 3)] = self.v;
        q
    }
    pub fn c_a(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 4, &[1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0])
    }
    pub fn e_var(&self) -> f64 {
        self.v / (1.0 - self.psi * self.psi)
    }
    /// The hybrid's H, R, S by the paper's formulas, with Φ_a⁻¹ by explicit inversion.
    /// `printed` adds the paper's extra diag(V, 0) to R (67) and V at (4,1) of S (68).
    pub fn hybrid_hrs(&self, printed: bool) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
        let a = &n * self.c_a() * self.phi_a().try_inverse().unwrap() * self.psi;
        let h = self.c_a() - &a;
        let mut r = &a * self.q_a() * a.transpose();
        r[(1, 1)] += self.d;
        let mut s = self.q_a() * a.transpose();
        if printed {
            r[(0, 0)] += self.v;
            s[(3, 0)] += self.v;
        }
        (h, r, s)
    }
}

/// A linear Gaussian model with independent measurement noise:
/// x(k+1) = F x(k) + w, w ~ N(0, Q); z(k) = C x(k) + n(k), n ~ N(0, Rz) (Rz may be singular);
/// x(0) ~ N(m0, P0).
pub struct Lgm {
    pub f: DMatrix<f64>,
    pub q: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub rz: DMatrix<f64>,
    pub m0: DVector<f64>,
    pub p0: DMatrix<f64>,
}

/// The augmented model of the paper's section 4 with the prior of the core's docs.
pub fn paper_lgm(m: &Model, x0: [f64; 3], p0: [f64; 3]) -> Lgm {
    let mut pa = DMatrix::zeros(4, 4);
    for i in 0..3 {
        pa[(i, i)] = p0[i];
    }
    pa[(3, 3)] = m.e_var();
    Lgm {
        f: m.phi_a(),
        q: m.q_a(),
        c: m.c_a(),
        rz: DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, m.d]),
        m0: DVector::from_column_slice(&[x0[0], x0[1], x0[2], 0.0]),
        p0: pa,
    }
}

/// Conditional means and covariances from the joint Gaussian of the whole trajectory.
pub struct Batch {
    /// E[x(k) | z(0..k)] and its covariance, per k.
    pub filtered: Vec<(DVector<f64>, DMatrix<f64>)>,
    /// E[x(k) | z(0..N−1)] and its covariance, per k (when asked for).
    pub smoothed: Vec<(DVector<f64>, DMatrix<f64>)>,
}

fn forward_solve(l: &DMatrix<f64>, len: usize, b: &DMatrix<f64>) -> DMatrix<f64> {
    // Solves L[..len, ..len] X = b[..len, :] for lower-triangular L (forward substitution).
    let mut x = b.rows(0, len).into_owned();
    for c in 0..x.ncols() {
        for i in 0..len {
            let mut s = x[(i, c)];
            for j in 0..i {
                s -= l[(i, j)] * x[(j, c)];
            }
            x[(i, c)] = s / l[(i, i)];
        }
    }
    x
}

/// Builds the joint covariance of all states and measurements and conditions on z(0..k) for
/// every k (leading blocks of one Cholesky factor of the measurements' covariance).
pub fn batch(model: &Lgm, z: &[DVector<f64>], smoothed: bool) -> Batch {
    let n = z.len();
    let nx = model.f.nrows();
    let m = model.c.nrows();
    // Prior means and covariances per step; cross-covariances Cov(x_i, x_j) = F^{i−j} P_j.
    let mut means = vec![model.m0.clone()];
    let mut covs = vec![model.p0.clone()];
    for k in 1..n {
        means.push(&model.f * &means[k - 1]);
        covs.push(&model.f * &covs[k - 1] * model.f.transpose() + &model.q);
    }
    let mut cross = vec![DMatrix::zeros(nx, nx); n * n]; // [i * n + j] = Cov(x_i, x_j)
    for j in 0..n {
        let mut c = covs[j].clone();
        for i in j..n {
            if i > j {
                c = &model.f * &c;
            }
            cross[i * n + j] = c.clone();
            cross[j * n + i] = c.transpose();
        }
    }
    let mut szz = DMatrix::zeros(m * n, m * n);
    for i in 0..n {
        for j in 0..n {
            let mut b = &model.c * &cross[i * n + j] * model.c.transpose();
            if i == j {
                b += &model.rz;
            }
            szz.view_mut((i * m, j * m), (m, m)).copy_from(&b);
        }
    }
    let l = szz.cholesky().expect("joint covariance of the measurements is positive definite").unpack();
    let mut resid = DMatrix::zeros(m * n, 1);
    for k in 0..n {
        let r = &z[k] - &model.c * &means[k];
        resid.view_mut((k * m, 0), (m, 1)).copy_from(&r);
    }
    let w = forward_solve(&l, m * n, &resid);
    // Σ_{z, x(k)}: rows of measurements j, columns of state k.
    let szx = |k: usize, upto: usize| {
        let mut b = DMatrix::zeros(m * upto, nx);
        for j in 0..upto {
            b.view_mut((j * m, 0), (m, nx)).copy_from(&(&model.c * &cross[j * n + k]));
        }
        b
    };
    let cond = |k: usize, upto: usize| {
        let x = forward_solve(&l, m * upto, &szx(k, upto));
        let mean = &means[k] + x.transpose() * w.rows(0, m * upto);
        let cov = &covs[k] - x.transpose() * &x;
        (DVector::from_column_slice(mean.as_slice()), cov)
    };
    let filtered = (0..n).map(|k| cond(k, k + 1)).collect();
    let smoothed = if smoothed { (0..n).map(|k| cond(k, n)).collect() } else { Vec::new() };
    Batch { filtered, smoothed }
}

/// Steady state of the Riccati recursion of the filter with correlated noise (x(k) = F x(k−1)
/// + w(k−1), y(k) = H x(k) + s(k), E[w(k−1) s(k)ᵀ] = S), solved by the structure-preserving
/// doubling algorithm on the equivalent predictor on x(k−1): y(k) = HF x(k−1) + (Hw + s),
/// with R' = HQHᵀ + HS + SᵀHᵀ + R and cross-covariance M' = QHᵀ + S. Returns the steady P⁺
/// and the filter gain K = (P⁻Hᵀ + S)(HP⁻Hᵀ + HS + SᵀHᵀ + R)⁻¹, P⁻ = F P⁺ Fᵀ + Q.
pub fn riccati(f: &DMatrix<f64>, q: &DMatrix<f64>, h: &DMatrix<f64>, r: &DMatrix<f64>, s: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let nx = f.nrows();
    let h1 = h * f;
    let r1 = h * q * h.transpose() + h * s + s.transpose() * h.transpose() + r;
    let m1 = q * h.transpose() + s;
    let r1i = r1.clone().try_inverse().unwrap();
    // Filter DARE X = F X Fᵀ + Q − (F X H1ᵀ + M1) (H1 X H1ᵀ + R1)⁻¹ (·)ᵀ; remove the cross term:
    // Fb = F − M1 R1⁻¹ H1, Qb = Q − M1 R1⁻¹ M1ᵀ; then SDA with A = Fbᵀ, G = H1ᵀ R1⁻¹ H1, H = Qb.
    let fb = f - &m1 * &r1i * &h1;
    let qb = q - &m1 * &r1i * m1.transpose();
    let mut a = fb.transpose();
    let mut g = h1.transpose() * &r1i * &h1;
    let mut hh = qb;
    let id = DMatrix::<f64>::identity(nx, nx);
    for _ in 0..200 {
        let wi = (&id + &g * &hh).try_inverse().unwrap();
        let a1 = &a * &wi * &a;
        let g1 = &g + &a * &wi * &g * a.transpose();
        let h1n = &hh + a.transpose() * &hh * &wi * &a;
        let done = (&h1n - &hh).abs().max() <= 1e-17 * hh.abs().max();
        a = a1;
        g = (&g1 + g1.transpose()) * 0.5;
        hh = (&h1n + h1n.transpose()) * 0.5;
        if done {
            break;
        }
    }
    let x = hh;
    let pm = f * &x * f.transpose() + q;
    let sigma = h * &pm * h.transpose() + h * s + s.transpose() * h.transpose() + r;
    let k = (&pm * h.transpose() + s) * sigma.try_inverse().unwrap();
    (x, k)
}

/// The FilterPy reference file (tests/reference/kalman_ref.py).
pub const FILTERPY_JSON: &str = include_str!("../data/expected/kalman/filterpy.json");

/// Compares the core's filters on the reference file's data with the FilterPy and numpy-batch
/// vectors in it; returns the differences beyond tolerance, each saying what against what.
pub fn check_filterpy() -> Vec<String> {
    use gpsnoise::kalman::{self, AxisModel, Method, Prior, Setup};
    let j: serde_json::Value = serde_json::from_str(FILTERPY_JSON).expect("reference JSON");
    let vec = |v: &serde_json::Value| -> Vec<f64> { v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
    let mp = &j["model"];
    let model = AxisModel {
        dt_s: mp["dt_s"].as_f64().unwrap(),
        q: mp["q"].as_f64().unwrap(),
        d: mp["d"].as_f64().unwrap(),
        v: mp["v"].as_f64().unwrap(),
        psi: mp["psi"].as_f64().unwrap(),
    };
    let x0 = vec(&j["prior"]["x0"]);
    let p0 = vec(&j["prior"]["p0"]);
    let setup = Setup { model, prior: Prior { x0: [x0[0], x0[1], x0[2]], p0: [p0[0], p0[1], p0[2]] }, eps: j["eps"].as_f64().unwrap() };
    let z_pos = vec(&j["z_pos"]);
    let z_vel = vec(&j["z_vel"]);
    let mut diffs = Vec::new();
    let mut cmp = |what: &str, got: &[f64], want: &[f64], tol_abs: f64, tol_rel: f64| {
        assert_eq!(got.len(), want.len(), "{what}: lengths");
        let mut worst = (0.0, 0usize);
        for (k, (g, w)) in got.iter().zip(want).enumerate() {
            let e = (g - w).abs() / (tol_abs + tol_rel * w.abs());
            if e > worst.0 {
                worst = (e, k);
            }
        }
        if worst.0 > 1.0 {
            let k = worst.1;
            diffs.push(format!("{what}: step {k}: core {} vs reference {} (beyond {tol_abs} + {tol_rel}·|ref|)", got[k], want[k]));
        }
    };
    for (name, method) in [
        ("filterpy_update_correlated", Method::Hybrid),
        ("filterpy_augmented", Method::Augmented),
        ("filterpy_naive", Method::Naive),
        ("numpy_batch", Method::Hybrid),
        ("numpy_batch", Method::BrysonHenrikson),
    ] {
        let r = &j[name];
        let e = kalman::run(method, &setup, &z_pos, &z_vel).expect("filter");
        for (field, got) in [("p", &e.p), ("v", &e.v), ("a", &e.a), ("var_p", &e.var_p), ("var_v", &e.var_v), ("var_a", &e.var_a)] {
            let want = vec(&r[field]);
            let what = format!("{} {field} vs {name}", method.name());
            // Estimates in units of their standard deviation; variances relative.
            if field.starts_with("var") {
                cmp(&what, got, &want, 1e-12, 1e-8);
            } else {
                let sd = vec(&r[&format!("var_{field}")]).iter().map(|v| v.sqrt()).fold(f64::INFINITY, f64::min);
                cmp(&what, got, &want, 1e-8 * sd, 1e-12);
            }
        }
    }
    diffs
}

/// The steady-state gain and P⁺ of the hybrid filter that the reference script computed with
/// scipy.linalg.solve_discrete_are (row-major 4×2 and 4×4).
pub fn scipy_riccati() -> (Vec<f64>, Vec<f64>) {
    let j: serde_json::Value = serde_json::from_str(FILTERPY_JSON).expect("reference JSON");
    let vec = |v: &serde_json::Value| -> Vec<f64> { v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
    (vec(&j["scipy_riccati"]["gain"]), vec(&j["scipy_riccati"]["p_post"]))
}

/// The augmented model [p, v, a, ξ] written out here: constant white-noise jerk and the error
/// block (F_e, Q_e) of [`error_block`], block diagonal.
pub fn model_mats(dt: f64, q: f64, fe: &DMatrix<f64>, qe: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let t = dt;
    let n = 3 + fe.nrows();
    let mut f = DMatrix::zeros(n, n);
    f.view_mut((0, 0), (3, 3)).copy_from(&DMatrix::from_row_slice(3, 3, &[1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0]));
    f.view_mut((3, 3), fe.shape()).copy_from(fe);
    let mut qa = DMatrix::zeros(n, n);
    let qm = [t.powi(5) / 20.0, t.powi(4) / 8.0, t.powi(3) / 6.0, t.powi(4) / 8.0, t.powi(3) / 3.0, t * t / 2.0, t.powi(3) / 6.0, t * t / 2.0, t];
    qa.view_mut((0, 0), (3, 3)).copy_from(&(DMatrix::from_row_slice(3, 3, &qm) * q));
    qa.view_mut((3, 3), qe.shape()).copy_from(qe);
    (f, qa)
}

/// The error model's block written out here, in its natural states (not the core's basis):
/// F_e, Q_e, the stationary covariance P_e and the output row c (e = cᵀξ). GM1: ξ = e. GM2:
/// ξ = [ξ, ξ'] of ξ'' + 2ζω_nξ' + ω_n²ξ = u (unit white u), F_e = e^{AΔt} and
/// Q_e = ∫₀^Δt e^{As}BBᵀe^{Aᵀs} ds by Van Loan's block exponential (nalgebra's `exp`),
/// P_e = diag(1/(4ζω_n³), 1/(4ζω_n)), c = [b, a].
pub fn error_block(m: &gpsnoise::model::AxisModel, dt: f64) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, Vec<f64>) {
    use gpsnoise::model::AxisModel;
    match *m {
        AxisModel::Gm1 { sigma_m, beta_per_s, .. } => {
            let psi = (-beta_per_s * dt).exp();
            let s2 = sigma_m * sigma_m;
            (DMatrix::from_element(1, 1, psi), DMatrix::from_element(1, 1, s2 * (1.0 - psi * psi)), DMatrix::from_element(1, 1, s2), vec![1.0])
        }
        AxisModel::Gm2 { a, b, zeta, omega_n_rad_s: w, .. } => {
            let am = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * zeta * w]);
            let mut vl = DMatrix::zeros(4, 4);
            vl.view_mut((0, 0), (2, 2)).copy_from(&(-&am * dt));
            vl.view_mut((2, 2), (2, 2)).copy_from(&(am.transpose() * dt));
            vl[(1, 3)] = dt;
            let e = vl.exp();
            let fe = e.view((2, 2), (2, 2)).transpose();
            let qe = &fe * e.view((0, 2), (2, 2));
            let qe = (&qe + qe.transpose()) * 0.5;
            let pe = DMatrix::from_row_slice(2, 2, &[1.0 / (4.0 * zeta * w.powi(3)), 0.0, 0.0, 1.0 / (4.0 * zeta * w)]);
            (fe, qe, pe, vec![b, a])
        }
    }
}

/// E[x(k) | the measurements up to `upto`] and its covariance for every k, from the joint
/// Gaussian of the whole trajectory, with any measurement missing (NaN): position
/// z = h x + w, w ~ N(0, W) (exact when W = 0), velocity z = v + d, d ~ N(0, D).
#[allow(clippy::too_many_arguments)]
pub fn batch_masked(f: &DMatrix<f64>, q: &DMatrix<f64>, p0: &DMatrix<f64>, h: &[f64], w: f64, d: f64, z: &[f64], zv: &[f64], smoothed: bool) -> Vec<(DVector<f64>, DMatrix<f64>)> {
    let n = z.len();
    let ns = f.nrows();
    let mut covs = vec![p0.clone()];
    for k in 1..n {
        covs.push(f * &covs[k - 1] * f.transpose() + q);
    }
    // Cov(x_i, x_j) for i ≥ j is F^{i−j} P_j: a table, row i from row i − 1.
    let mut table: Vec<Vec<DMatrix<f64>>> = Vec::with_capacity(n);
    for i in 0..n {
        let mut row: Vec<DMatrix<f64>> = (0..i).map(|j| f * &table[i - 1][j]).collect();
        row.push(covs[i].clone());
        table.push(row);
    }
    let cross = |i: usize, j: usize| -> DMatrix<f64> {
        if i >= j {
            table[i][j].clone()
        } else {
            table[j][i].transpose()
        }
    };
    // Scalar measurements: (epoch, row of C, value, noise variance).
    let mut vel_row = vec![0.0; ns];
    vel_row[1] = 1.0;
    let mut meas = Vec::new();
    for k in 0..n {
        if z[k].is_finite() {
            meas.push((k, DMatrix::from_row_slice(1, ns, h), z[k], w));
        }
        if zv[k].is_finite() {
            meas.push((k, DMatrix::from_row_slice(1, ns, &vel_row), zv[k], d));
        }
    }
    (0..n)
        .map(|k| {
            let used: Vec<_> = meas.iter().filter(|m| smoothed || m.0 <= k).collect();
            let m = used.len();
            let mut szz = DMatrix::zeros(m, m);
            let mut szx = DMatrix::zeros(m, ns);
            let mut zz = DVector::zeros(m);
            for (a, ma) in used.iter().enumerate() {
                zz[a] = ma.2;
                szx.row_mut(a).copy_from(&(&ma.1 * cross(ma.0, k)));
                for (b, mb) in used.iter().enumerate() {
                    szz[(a, b)] = (&ma.1 * cross(ma.0, mb.0) * mb.1.transpose())[(0, 0)] + if a == b { ma.3 } else { 0.0 };
                }
            }
            let ch = szz.cholesky().expect("measurement covariance positive definite");
            let g = ch.solve(&szx);
            let mean = g.transpose() * zz;
            let cov = &covs[k] - szx.transpose() * &g;
            (mean, cov)
        })
        .collect()
}

pub fn used_model(m: gpsnoise::model::AxisModel, dt: f64, q: f64, vel_sigma: Option<f64>) -> gpsnoise::kalman::log::UsedModel {
    gpsnoise::kalman::log::UsedModel {
        error: gpsnoise::kalman::log::ErrorModel::new(&m, dt).unwrap(),
        source: gpsnoise::kalman::log::ModelSource::Given,
        vel_sigma_mps: vel_sigma,
        d_m2_s2: vel_sigma.map(|s| s * s),
        vel_source: vel_sigma.map(|_| gpsnoise::kalman::log::ModelSource::Given),
        q_m2_s5: q,
    }
}

/// The error models the log filter is checked with against the joint Gaussian: a first
/// order without and with a white floor, a second order (real poles) without and with one,
/// and a lightly damped second order (complex poles).
pub fn log_filter_models() -> Vec<gpsnoise::model::AxisModel> {
    use gpsnoise::model::AxisModel;
    vec![
        AxisModel::gm1(3.0, 0.01),
        AxisModel::Gm1 { sigma_m: 3.0, beta_per_s: 0.01, white_m: 0.4 },
        AxisModel::Gm2 { a: 0.5, b: 0.01, zeta: 2.5, omega_n_rad_s: 0.02, white_m: 0.0 },
        AxisModel::Gm2 { a: 0.5, b: 0.01, zeta: 2.5, omega_n_rad_s: 0.02, white_m: 0.3 },
        AxisModel::Gm2 { a: 1.0, b: 0.05, zeta: 0.4, omega_n_rad_s: 0.1, white_m: 0.0 },
    ]
}

/// The log filter (`gpsnoise::kalman::log::filter_axis`) with error model `em` on a short
/// record with a gap in the positions (with and without velocity), stretches without velocity
/// and a one-epoch gap, against [`batch_masked`]: the worst errors of the filtered and
/// smoothed p, v and their sd (in sd, and relative), and of the filter with no velocity at all.
/// `q` the jerk PSD: 0 (a trajectory of constant acceleration) is allowed.
pub fn log_filter_vs_joint_gaussian(em: gpsnoise::model::AxisModel, q: f64) -> [f64; 3] {
    use gpsnoise::kalman::log::{self, FilterLogOptions};
    let n = 120;
    let (dt, sv) = (1.0, 0.05);
    let mut z: Vec<f64> = (0..n).map(|k| 2.0 * (0.05 * k as f64).sin() + 0.3 * (0.7 * k as f64).cos()).collect();
    let mut zv: Vec<f64> = (0..n).map(|k| 0.04 * (1.3 * k as f64).sin() + 0.01).collect();
    for k in 40..50 {
        z[k] = f64::NAN; // a gap in the positions: 40..45 with velocity, 45..50 with nothing
    }
    for k in (45..50).chain(70..90).chain(0..5) {
        zv[k] = f64::NAN;
    }
    z[100] = f64::NAN; // a one-epoch gap
    let m = used_model(em, dt, q, Some(sv));
    let o = FilterLogOptions { q, ..Default::default() };
    let a = log::filter_axis(&z, &zv, &m, &o).unwrap();
    let hybrid = matches!(em, gpsnoise::model::AxisModel::Gm1 { white_m, .. } if white_m == 0.0);
    assert_eq!(a.filter, Some(if hybrid { gpsnoise::kalman::Method::Hybrid } else { gpsnoise::kalman::Method::Augmented }), "the filter named");
    assert_eq!(a.restarts, 2, "restarts after the gap at 40..50 and at 100");
    assert_eq!((a.position_epochs, a.velocity_epochs), (n - 11, n - 30));
    let (fe, qe, pe, c) = error_block(&em, dt);
    let (f, qa) = model_mats(dt, q, &fe, &qe);
    let ns = f.nrows();
    let mut p0 = DMatrix::zeros(ns, ns);
    for i in 0..3 {
        p0[(i, i)] = o.p0[i];
    }
    p0.view_mut((3, 3), pe.shape()).copy_from(&pe);
    let h: Vec<f64> = [1.0, 0.0, 0.0].into_iter().chain(c).collect();
    let (w, d) = (em.white_m().powi(2), sv * sv);
    let bf = batch_masked(&f, &qa, &p0, &h, w, d, &z, &zv, false);
    let bs = batch_masked(&f, &qa, &p0, &h, w, d, &z, &zv, true);
    let (mut wf, mut ws) = (0.0f64, 0.0f64);
    for k in 0..n {
        let (mf, cf) = &bf[k];
        let (ms, cs) = &bs[k];
        let rel = |x: f64, m: f64, sd: f64| (x - m).abs() / sd;
        wf = wf.max(rel(a.filtered_m[k], mf[0], cf[(0, 0)].sqrt())).max(rel(a.velocity_mps[k], mf[1], cf[(1, 1)].sqrt()));
        wf = wf.max((a.filtered_sd_m[k] / cf[(0, 0)].sqrt() - 1.0).abs()).max((a.velocity_sd_mps[k] / cf[(1, 1)].sqrt() - 1.0).abs());
        ws = ws.max(rel(a.smoothed_m[k], ms[0], cs[(0, 0)].sqrt())).max(rel(a.smoothed_velocity_mps[k], ms[1], cs[(1, 1)].sqrt()));
        ws = ws.max((a.smoothed_sd_m[k] / cs[(0, 0)].sqrt() - 1.0).abs()).max((a.smoothed_velocity_sd_mps[k] / cs[(1, 1)].sqrt() - 1.0).abs());
    }
    // Without any velocity (an up axis without PUBX,00): position alone, also exact.
    let none = vec![f64::NAN; n];
    let m = used_model(em, dt, q, None);
    let a = log::filter_axis(&z, &none, &m, &o).unwrap();
    let bf = batch_masked(&f, &qa, &p0, &h, w, d, &z, &none, false);
    let wp = (0..n).map(|k| (a.filtered_m[k] - bf[k].0[0]).abs() / bf[k].1[(0, 0)].sqrt()).fold(0.0, f64::max);
    [wf, ws, wp]
}
