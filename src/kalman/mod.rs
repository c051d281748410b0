//! Kalman filtering with time-correlated plus white measurement noise (Kim & Suk 2012,
//! sections 3–4, derived again; see ../shared/paper/NOTES.md for the printed errata).
//!
//! # The model (one axis, the paper's section 4)
//!
//! Kinematic states x = [p, v, a] (m, m/s, m/s²), constant-white-noise-jerk model at step Δt = T:
//!
//! ```text
//! x(k+1) = Φ x(k) + w(k),   Φ = [[1, T, T²/2], [0, 1, T], [0, 0, 1]],
//! w ~ N(0, Q),  Q = q·[[T⁵/20, T⁴/8, T³/6], [T⁴/8, T³/3, T²/2], [T³/6, T²/2, T]]
//! z_pos(k) = p(k) + e(k),   e(k+1) = Ψ e(k) + v_c(k),  v_c ~ N(0, V)   (first-order Gauss-Markov)
//! z_vel(k) = v(k) + d(k),   d ~ N(0, D)                                 (white)
//! ```
//!
//! q is the jerk power spectral density (m²/s⁵), D the velocity noise variance (m²/s²), V the
//! variance of the Gauss-Markov driving noise (m²), Ψ = e^{−βΔt}; the stationary variance of e
//! is V/(1−Ψ²). All noises are mutually independent and independent of the start.
//!
//! The augmented state is x_a = [p, v, a, e], Φ_a = diag(Φ, Ψ), Q_a = diag(Q, V),
//! C_a = [[1, 0, 0, 1], [0, 1, 0, 0]], so z(k) = C_a x_a(k) + [0; d(k)]: the position
//! measurement is perfect (noise-free) in the augmented state.
//!
//! # The filters (all on this model; [`Method`])
//!
//! - **hybrid** (the paper's method, corrected): state augmentation plus measurement
//!   differencing. y(k) = [z_pos(k) − Ψ z_pos(k−1); z_vel(k)] = H x_a(k) + s(k) with
//!   A = Ψ N C_a Φ_a⁻¹ = [[Ψ·(row 1 of Φ⁻¹), 1], [0, 0, 0, 0]] (computed without Ψ⁻¹),
//!   H = C_a − A (its e column is zero), s(k) = A w_a(k−1) + [0; d(k)],
//!   R = A Q_a Aᵀ + diag(0, D), S = E[w_a(k−1) s(k)ᵀ] = Q_a Aᵀ. The printed eqs. (67)/(68) add
//!   diag(V, 0) to R and V at (4,1) of S, counting v_c twice ([`Method::HybridPrinted`] keeps
//!   them, for the lesson). The update is D. Simon, *Optimal State Estimation* (2006), §7.1:
//!   K = (P⁻Hᵀ + S)(HP⁻Hᵀ + HS + SᵀHᵀ + R)⁻¹, x⁺ = x⁻ + K(y − Hx⁻), P⁺ = P⁻ − K(HP⁻ + Sᵀ),
//!   symmetrised ([`step::Gauss::update_correlated`]; the Joseph-like alternative is measured
//!   against it in tests/kalman.rs).
//!   Because z_pos(k) is known exactly once z(0..k) is, p + e has zero posterior variance:
//!   the hybrid's P⁺ (4×4) is positive *semi*-definite with null vector [1, 0, 0, 1]; its 3×3
//!   kinematic block, which is what is reported, is positive definite.
//! - **bryson-henrikson**: measurement differencing on the three kinematic states alone
//!   (Bryson & Henrikson 1968; Simon §7.2.2): the noise vector [e; d] has Ψ_m = diag(Ψ, 0)
//!   (the white channel is the Ψ = 0 case), y(k) = z(k) − Ψ_m z(k−1)
//!   = H' x(k−1) + C w(k−1) + [v_c(k−1); d(k)], H' = CΦ − Ψ_m C, R' = C Q Cᵀ + diag(V, D),
//!   M = E[w(k−1) s'ᵀ] = Q Cᵀ; one-step predictor with same-time correlated noise:
//!   K = (Φ P H'ᵀ + M)(H' P H'ᵀ + R')⁻¹, x̂(k) = Φ x̂(k−1) + K(y(k) − H' x̂(k−1)). Its K equals
//!   the kinematic rows of the hybrid's gain (the two innovations are the same number).
//! - **augmented**: state augmentation with the perfect measurement, R = diag(ε, D), ε a small
//!   regularisation (m²); its conditioning is reported per step (condition number of the
//!   innovation covariance, and of P⁺). As ε → 0 it tends to the hybrid.
//! - **naive**: the three kinematic states, e treated as white with its stationary variance:
//!   R = diag(V/(1−Ψ²), D). Badly overconfident: the lesson.
//!
//! All four are exact for the model (hybrid, Bryson–Henrikson, augmented up to ε): their
//! estimates are the conditional mean E[x(k) | z(0..k)] and covariance (tests/kalman.rs checks
//! this against the joint Gaussian of the whole trajectory).
//!
//! # The start (the paper leaves it open)
//!
//! Prior x(0) ~ N(x0, P0) for the kinematic states; e(0) has zero mean and its stationary
//! variance V/(1−Ψ²), independent of x(0). At k = 0 an ordinary update with z(0), H0 = C_a,
//! R0 = diag(0, D) (hybrid, augmented; the augmented filter uses its diag(ε, D) throughout);
//! for the three-state filters the same update with e folded into R0 = diag(V/(1−Ψ²), D).
//! From k = 1 on, the differenced measurement (hybrid, Bryson–Henrikson) or z(k) itself
//! (augmented, naive), after the time update.
//!
//! # Output
//!
//! Per step the filtered estimate of p, v, a and the diagonal of their covariance (for the
//! hybrid and augmented filters, of the augmented state's covariance), the gain K of that step
//! (row-major, rows = states of the filter, columns = [position, velocity] measurement), the
//! normalised innovation squared and the innovation covariance's condition number.
//!
//! Submodules: [`step`] (the fixed-size update and time update, nalgebra `SMatrix`),
//! [`general`] (the hybrid for the general partition of eq. 19, dynamic sizes), [`smoother`]
//! (Rauch–Tung–Striebel on the hybrid's forward pass), [`paper`] (the section 4 simulation),
//! [`log`] (filtering a real log, per axis, with gaps).

pub mod general;
pub mod log;
pub mod paper;
pub mod smoother;
pub mod step;
pub mod vehicle;

use nalgebra::{Matrix2, Matrix3, Matrix4, SMatrix, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use self::step::{cond2, Gauss, HybridConsts, Update};

type Mat4x2 = SMatrix<f64, 4, 2>;
type Mat3x2 = SMatrix<f64, 3, 2>;
type Mat2x4 = SMatrix<f64, 2, 4>;
type Mat2x3 = SMatrix<f64, 2, 3>;

/// The filters of the module docs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// State augmentation plus measurement differencing, R and S derived right.
    Hybrid,
    /// Measurement differencing on the three kinematic states.
    BrysonHenrikson,
    /// State augmentation with the perfect measurement regularised by ε.
    Augmented,
    /// e treated as white with its stationary variance.
    Naive,
    /// The hybrid with the paper's printed R (67) and S (68): v_c counted twice.
    HybridPrinted,
}

impl Method {
    pub const ALL: [Method; 5] = [Method::Hybrid, Method::BrysonHenrikson, Method::Augmented, Method::Naive, Method::HybridPrinted];

    pub fn name(self) -> &'static str {
        match self {
            Method::Hybrid => "hybrid",
            Method::BrysonHenrikson => "bryson-henrikson",
            Method::Augmented => "augmented",
            Method::Naive => "naive",
            Method::HybridPrinted => "hybrid-printed",
        }
    }

    pub fn parse(s: &str) -> Result<Method, String> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown method {s:?}: want hybrid, bryson-henrikson, augmented, naive or hybrid-printed"))
    }

    /// Number of states the filter carries (rows of its gain).
    pub fn states(self) -> usize {
        match self {
            Method::BrysonHenrikson | Method::Naive => 3,
            _ => 4,
        }
    }
}

/// The one-axis model of the module docs. Units: `dt_s` s, `q` m²/s⁵ (jerk PSD), `d` m²/s²
/// (velocity noise variance), `v` m² (Gauss-Markov driving noise variance), `psi` 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AxisModel {
    pub dt_s: f64,
    pub q: f64,
    pub d: f64,
    pub v: f64,
    pub psi: f64,
}

impl AxisModel {
    /// Section 4 of the paper: q = 0.001², D = 0.01², V = 0.03², Ψ = 0.999925, Δt = 0.05 s.
    pub const PAPER: AxisModel = AxisModel { dt_s: 0.05, q: 1e-6, d: 1e-4, v: 9e-4, psi: 0.999925 };

    /// Checks the parameters; the message names the bad one. q must be positive (the paper's
    /// simulation draws the jerk through Q's Cholesky factor); the log filter also takes q = 0
    /// ([`Self::validate_zero_q`]).
    pub fn validate(&self) -> Result<(), String> {
        if !(self.q > 0.0) {
            return Err(format!("q must be a positive number, got {}", self.q));
        }
        self.validate_zero_q()
    }

    /// [`Self::validate`] allowing q = 0 (no jerk: one trajectory of constant acceleration, a
    /// static receiver among them), with which the log filter stays defined (log.rs, (8)).
    pub fn validate_zero_q(&self) -> Result<(), String> {
        let pos = |name: &str, x: f64| if x.is_finite() && x > 0.0 { Ok(()) } else { Err(format!("{name} must be a positive number, got {x}")) };
        pos("dt", self.dt_s)?;
        if !(self.q.is_finite() && self.q >= 0.0) {
            return Err(format!("q must be a number, 0 or more, got {}", self.q));
        }
        pos("d", self.d)?;
        pos("v", self.v)?;
        if !(self.psi.is_finite() && (0.0..1.0).contains(&self.psi)) {
            return Err(format!("psi must be in [0, 1), got {}", self.psi));
        }
        Ok(())
    }

    /// Φ of the constant-white-noise-jerk model.
    pub fn phi(&self) -> Matrix3<f64> {
        let t = self.dt_s;
        Matrix3::new(1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0)
    }

    /// Q of the constant-white-noise-jerk model (exact discretisation of white jerk of PSD q).
    pub fn q_matrix(&self) -> Matrix3<f64> {
        let t = self.dt_s;
        let (t2, t3, t4, t5) = (t * t, t * t * t, t * t * t * t, t * t * t * t * t);
        Matrix3::new(t5 / 20.0, t4 / 8.0, t3 / 6.0, t4 / 8.0, t3 / 3.0, t2 / 2.0, t3 / 6.0, t2 / 2.0, t) * self.q
    }

    /// Stationary variance of e, V/(1−Ψ²) (m²).
    pub fn e_var(&self) -> f64 {
        self.v / (1.0 - self.psi * self.psi)
    }

    pub fn phi_a(&self) -> Matrix4<f64> {
        let mut f = Matrix4::zeros();
        f.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.phi());
        f[(3, 3)] = self.psi;
        f
    }

    pub fn q_a(&self) -> Matrix4<f64> {
        let mut q = Matrix4::zeros();
        q.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.q_matrix());
        q[(3, 3)] = self.v;
        q
    }

    /// C_a = [[1, 0, 0, 1], [0, 1, 0, 0]].
    pub fn c_a() -> Mat2x4 {
        Mat2x4::new(1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0)
    }

    /// A = Ψ N C_a Φ_a⁻¹ of eq. 37, as [[Ψ·(row 1 of Φ⁻¹), 1], [0, 0, 0, 0]] (Ψ·Ψ⁻¹ = 1).
    pub fn a_matrix(&self) -> Mat2x4 {
        let phi_inv = self.phi().try_inverse().expect("Φ is unit upper triangular");
        let mut a = Mat2x4::zeros();
        for j in 0..3 {
            a[(0, j)] = self.psi * phi_inv[(0, j)];
        }
        a[(0, 3)] = 1.0;
        a
    }

    /// H, R and S of the hybrid filter (module docs). With `printed`, the paper's (67)/(68).
    pub fn hybrid_matrices(&self, printed: bool) -> (Mat2x4, Matrix2<f64>, Mat4x2) {
        let a = self.a_matrix();
        let h = Self::c_a() - a;
        let qa = self.q_a();
        let mut r = a * qa * a.transpose();
        r[(1, 1)] += self.d;
        let mut s = qa * a.transpose();
        if printed {
            r[(0, 0)] += self.v;
            s[(3, 0)] += self.v;
        }
        (h, r, s)
    }
}

/// Prior of the kinematic states: mean x0 = [p, v, a] and diagonal of P0 (m², m²/s², m²/s⁴).
/// Defaults: x0 = 0, P0 = diag(1, 0.01, 0.0001).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Prior {
    pub x0: [f64; 3],
    pub p0: [f64; 3],
}

impl Default for Prior {
    fn default() -> Self {
        Prior { x0: [0.0; 3], p0: [1.0, 0.01, 1e-4] }
    }
}

impl Prior {
    pub fn validate(&self) -> Result<(), String> {
        if self.x0.iter().any(|x| !x.is_finite()) {
            return Err(format!("x0 must be finite, got {:?}", self.x0));
        }
        if self.p0.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
            return Err(format!("p0 must be three positive variances, got {:?}", self.p0));
        }
        Ok(())
    }
    fn mean(&self) -> Vector3<f64> {
        Vector3::from(self.x0)
    }
    fn cov(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::from(self.p0))
    }
}

/// Everything a filter needs besides the measurements. `eps` (m²) is the augmented filter's
/// regularisation of the perfect position measurement, ignored by the others.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Setup {
    pub model: AxisModel,
    pub prior: Prior,
    pub eps: f64,
}

/// Default ε of the augmented filter (m²): 1e-9 m² (σ ≈ 0.03 mm).
pub const DEFAULT_EPS: f64 = 1e-9;

impl Setup {
    pub fn validate(&self) -> Result<(), String> {
        self.model.validate()?;
        self.prior.validate()?;
        if !(self.eps.is_finite() && self.eps >= 0.0) {
            return Err(format!("eps must be a non-negative number, got {}", self.eps));
        }
        Ok(())
    }
}

/// Per-step filtered estimates of the kinematic states and the diagonal of their covariance.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Estimates {
    pub p: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    pub var_p: Vec<f64>,
    pub var_v: Vec<f64>,
    pub var_a: Vec<f64>,
}

/// One column of [`Estimates`], by its field name (`var_p`, …).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Column {
    P,
    V,
    A,
    VarP,
    VarV,
    VarA,
}

/// The columns of [`Estimates`] a run fills, in the order p, v, a, var_p, var_v, var_a (the
/// others stay empty: a caller that keeps p and var_p, as FilterPy's users record them, does
/// not pay for building and copying four more).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Columns([bool; 6]);

impl Columns {
    pub const ALL: Columns = Columns([true; 6]);
    pub fn of(cols: &[Column]) -> Self {
        let mut c = [false; 6];
        for &k in cols {
            c[k as usize] = true;
        }
        Columns(c)
    }
}

impl Estimates {
    fn with_capacity(n: usize) -> Self {
        Self::with_columns(n, Columns::ALL)
    }
    fn with_columns(n: usize, cols: Columns) -> Self {
        let v = |i: usize| Vec::with_capacity(if cols.0[i] { n } else { 0 });
        Estimates { p: v(0), v: v(1), a: v(2), var_p: v(3), var_v: v(4), var_a: v(5) }
    }
    fn push(&mut self, x: &[f64; 3], var: &[f64; 3]) {
        self.push_columns(x, var, Columns::ALL);
    }
    #[inline(always)]
    fn push_columns(&mut self, x: &[f64; 3], var: &[f64; 3], cols: Columns) {
        let values = [x[0], x[1], x[2], var[0], var[1], var[2]];
        let columns = [&mut self.p, &mut self.v, &mut self.a, &mut self.var_p, &mut self.var_v, &mut self.var_a];
        for ((c, v), keep) in columns.into_iter().zip(values).zip(cols.0) {
            if keep {
                c.push(v);
            }
        }
    }
    pub fn len(&self) -> usize {
        self.p.len()
    }
    pub fn is_empty(&self) -> bool {
        self.p.is_empty()
    }
}

/// What one filter step gives.
#[derive(Clone, Copy, Debug)]
pub struct Step {
    /// Filtered p, v, a.
    pub x: [f64; 3],
    /// Covariance of the kinematic states (3×3 block of P⁺).
    pub p3: Matrix3<f64>,
    /// Gain, row-major, `states × 2` (the last two entries are 0 for three-state filters).
    pub gain: [f64; 8],
    /// Normalised innovation squared νᵀΣ⁻¹ν (2 degrees of freedom).
    pub nis: f64,
    /// Condition number of the innovation covariance Σ.
    pub cond_innov: f64,
}

/// A filter of the module docs, fed one measurement pair per step.
pub trait AxisFilter {
    /// Feeds z(k) = [z_pos, z_vel]; the first call is k = 0.
    fn step(&mut self, z: [f64; 2]) -> Result<Step, String>;
    /// The same as [`AxisFilter::step`], keeping only the state (the fast path).
    fn feed(&mut self, z: [f64; 2]) -> Result<(), String>;
    /// Filtered p, v, a and the diagonal of their covariance after the last step.
    fn estimate(&self) -> ([f64; 3], [f64; 3]);
}

macro_rules! axis_filter {
    ($t:ty, $($gen:tt)*) => {
        impl<$($gen)*> AxisFilter for $t {
            fn step(&mut self, z: [f64; 2]) -> Result<Step, String> {
                let u = self.advance(z)?;
                Ok(step_out(&self.g, &u.k, u.nis, &u.sigma))
            }
            #[inline]
            fn feed(&mut self, z: [f64; 2]) -> Result<(), String> {
                self.advance(z).map(|_| ())
            }
            #[inline]
            fn estimate(&self) -> ([f64; 3], [f64; 3]) {
                let (x, p) = (&self.g.x, &self.g.p);
                ([x[0], x[1], x[2]], [p[(0, 0)], p[(1, 1)], p[(2, 2)]])
            }
        }
    };
}

fn var3(p: &Matrix3<f64>) -> [f64; 3] {
    [p[(0, 0)], p[(1, 1)], p[(2, 2)]]
}

fn step_out<const N: usize>(g: &Gauss<N>, gain: &SMatrix<f64, N, 2>, nis: f64, sigma: &Matrix2<f64>) -> Step {
    let mut k = [0.0; 8];
    for i in 0..N {
        k[2 * i] = gain[(i, 0)];
        k[2 * i + 1] = gain[(i, 1)];
    }
    Step {
        x: [g.x[0], g.x[1], g.x[2]],
        p3: g.p.fixed_view::<3, 3>(0, 0).into_owned(),
        gain: k,
        nis,
        cond_innov: cond2(sigma),
    }
}

fn singular(k: usize) -> String {
    format!("step {k}: innovation covariance not positive definite (check the model parameters)")
}

/// The hybrid filter (and, with `printed`, the paper's printed R and S).
#[derive(Clone, Debug)]
pub struct Hybrid {
    g: Gauss<4>,
    q_a: Matrix4<f64>,
    h: Mat2x4,
    r: Matrix2<f64>,
    s: Mat4x2,
    r0: Matrix2<f64>,
    psi: f64,
    dt_s: f64,
    /// The structure's constants for the fused step ([`step::Gauss::step_hybrid_cwnj`]).
    consts: HybridConsts,
    z_prev: f64,
    k: usize,
    /// Use the fused structured step (see [`step::Gauss::step_hybrid_cwnj`]).
    sparse: bool,
}

impl Hybrid {
    pub fn new(setup: &Setup, printed: bool) -> Self {
        let m = &setup.model;
        let (h, r, s) = m.hybrid_matrices(printed);
        let mut p = Matrix4::zeros();
        p.fixed_view_mut::<3, 3>(0, 0).copy_from(&setup.prior.cov());
        p[(3, 3)] = m.e_var();
        let x = setup.prior.mean().push(0.0);
        let consts = HybridConsts::new(m.dt_s, m.psi, &m.q_a(), &[h[(0, 0)], h[(0, 1)], h[(0, 2)]], &s.column(0).into_owned(), &r);
        Hybrid {
            consts,
            g: Gauss { x, p },
            q_a: m.q_a(),
            h,
            r,
            s,
            r0: Matrix2::new(0.0, 0.0, 0.0, m.d),
            psi: m.psi,
            dt_s: m.dt_s,
            z_prev: 0.0,
            k: 0,
            sparse: true,
        }
    }
    /// The same filter with the dense update of [`step::Gauss::update_correlated`] (the
    /// reference for the structured one).
    pub fn dense(mut self) -> Self {
        self.sparse = false;
        self
    }
    /// Mean and covariance of the augmented state after the last step.
    pub fn gauss(&self) -> &Gauss<4> {
        &self.g
    }
}

impl Hybrid {
    #[inline]
    fn advance(&mut self, z: [f64; 2]) -> Result<Update<4, 2>, String> {
        let u = if self.k == 0 {
            self.g.update(&Vector2::from(z), &AxisModel::c_a(), &self.r0)
        } else if self.sparse {
            self.g.step_hybrid_cwnj(&self.consts, [z[0] - self.psi * self.z_prev, z[1]])
        } else {
            self.g.predict_cwnj(self.dt_s, self.psi, &self.q_a);
            let y = Vector2::new(z[0] - self.psi * self.z_prev, z[1]);
            self.g.update_correlated(&y, &self.h, &self.r, &self.s)
        };
        let u = u.ok_or_else(|| singular(self.k))?;
        self.z_prev = z[0];
        self.k += 1;
        Ok(u)
    }
}

axis_filter!(Hybrid,);

/// The Bryson–Henrikson filter on the kinematic states.
#[derive(Clone, Debug)]
pub struct BrysonHenrikson {
    g: Gauss<3>,
    phi: Matrix3<f64>,
    q: Matrix3<f64>,
    h1: Mat2x3,
    r1: Matrix2<f64>,
    m: Mat3x2,
    r0: Matrix2<f64>,
    psi: f64,
    z_prev: f64,
    k: usize,
}

impl BrysonHenrikson {
    pub fn new(setup: &Setup) -> Self {
        let md = &setup.model;
        let phi = md.phi();
        let q = md.q_matrix();
        let c = Mat2x3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        let psi_m = Matrix2::new(md.psi, 0.0, 0.0, 0.0);
        let h1 = c * phi - psi_m * c;
        let r1 = c * q * c.transpose() + Matrix2::new(md.v, 0.0, 0.0, md.d);
        let m = q * c.transpose();
        BrysonHenrikson {
            g: Gauss { x: setup.prior.mean(), p: setup.prior.cov() },
            phi,
            q,
            h1,
            r1,
            m,
            r0: Matrix2::new(md.e_var(), 0.0, 0.0, md.d),
            psi: md.psi,
            z_prev: 0.0,
            k: 0,
        }
    }
}

impl BrysonHenrikson {
    #[inline]
    fn advance(&mut self, z: [f64; 2]) -> Result<Update<3, 2>, String> {
        let c = Mat2x3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        let u = if self.k == 0 {
            self.g.update(&Vector2::from(z), &c, &self.r0)
        } else {
            let y = Vector2::new(z[0] - self.psi * self.z_prev, z[1]);
            self.g.predict_correlated(&y, &self.phi, &self.q, &self.h1, &self.r1, &self.m)
        };
        let u = u.ok_or_else(|| singular(self.k))?;
        self.z_prev = z[0];
        self.k += 1;
        Ok(u)
    }
}

axis_filter!(BrysonHenrikson,);

/// An ordinary Kalman filter on N states measuring z = H x + n, n ~ N(0, R): the augmented
/// filter (N = 4, R = diag(ε, D)) and the naive one (N = 3, R = diag(V/(1−Ψ²), D)).
#[derive(Clone, Debug)]
pub struct Ordinary<const N: usize> {
    g: Gauss<N>,
    dt_s: f64,
    psi: f64,
    q: SMatrix<f64, N, N>,
    h: SMatrix<f64, 2, N>,
    r: Matrix2<f64>,
    k: usize,
}

/// The augmented filter.
pub fn augmented(setup: &Setup) -> Ordinary<4> {
    let m = &setup.model;
    let mut p = Matrix4::zeros();
    p.fixed_view_mut::<3, 3>(0, 0).copy_from(&setup.prior.cov());
    p[(3, 3)] = m.e_var();
    Ordinary {
        g: Gauss { x: setup.prior.mean().push(0.0), p },
        dt_s: m.dt_s,
        psi: m.psi,
        q: m.q_a(),
        h: AxisModel::c_a(),
        r: Matrix2::new(setup.eps, 0.0, 0.0, m.d),
        k: 0,
    }
}

/// The naive filter.
pub fn naive(setup: &Setup) -> Ordinary<3> {
    let m = &setup.model;
    Ordinary {
        g: Gauss { x: setup.prior.mean(), p: setup.prior.cov() },
        dt_s: m.dt_s,
        psi: m.psi,
        q: m.q_matrix(),
        h: Mat2x3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
        r: Matrix2::new(m.e_var(), 0.0, 0.0, m.d),
        k: 0,
    }
}

impl<const N: usize> Ordinary<N> {
    pub fn gauss(&self) -> &Gauss<N> {
        &self.g
    }
}

impl<const N: usize> Ordinary<N> {
    #[inline]
    fn advance(&mut self, z: [f64; 2]) -> Result<Update<N, 2>, String> {
        if self.k > 0 {
            self.g.predict_cwnj(self.dt_s, self.psi, &self.q);
        }
        let u = self.g.update(&Vector2::from(z), &self.h, &self.r).ok_or_else(|| singular(self.k))?;
        self.k += 1;
        Ok(u)
    }
}

axis_filter!(Ordinary<N>, const N: usize);

/// A boxed filter of the given method.
pub fn filter(method: Method, setup: &Setup) -> Box<dyn AxisFilter> {
    match method {
        Method::Hybrid => Box::new(Hybrid::new(setup, false)),
        Method::HybridPrinted => Box::new(Hybrid::new(setup, true)),
        Method::BrysonHenrikson => Box::new(BrysonHenrikson::new(setup)),
        Method::Augmented => Box::new(augmented(setup)),
        Method::Naive => Box::new(naive(setup)),
    }
}

fn check_lengths(z_pos: &[f64], z_vel: &[f64]) -> Result<(), String> {
    if z_pos.len() != z_vel.len() {
        return Err(format!("z_pos has {} values but z_vel has {}", z_pos.len(), z_vel.len()));
    }
    if let Some(k) = z_pos.iter().zip(z_vel).position(|(a, b)| !(a.is_finite() && b.is_finite())) {
        return Err(format!("step {k}: measurements must be finite numbers"));
    }
    Ok(())
}

fn run_with<F: AxisFilter>(mut f: F, z_pos: &[f64], z_vel: &[f64], cols: Columns) -> Result<Estimates, String> {
    // Columns filled by push on reserved capacity: no zeroing pass over the output first.
    let mut o = Estimates::with_columns(z_pos.len(), cols);
    for (&zp, &zv) in z_pos.iter().zip(z_vel) {
        f.feed([zp, zv])?;
        let (x, var) = f.estimate();
        o.push_columns(&x, &var, cols);
    }
    Ok(o)
}

/// Runs one filter over a whole record: the fast path (no gains kept).
pub fn run(method: Method, setup: &Setup, z_pos: &[f64], z_vel: &[f64]) -> Result<Estimates, String> {
    run_columns(method, setup, z_pos, z_vel, Columns::ALL)
}

/// [`run`] filling only the columns `cols` of the estimates (the others are empty).
pub fn run_columns(method: Method, setup: &Setup, z_pos: &[f64], z_vel: &[f64], cols: Columns) -> Result<Estimates, String> {
    setup.validate()?;
    check_lengths(z_pos, z_vel)?;
    match method {
        Method::Hybrid => run_with(Hybrid::new(setup, false), z_pos, z_vel, cols),
        Method::HybridPrinted => run_with(Hybrid::new(setup, true), z_pos, z_vel, cols),
        Method::BrysonHenrikson => run_with(BrysonHenrikson::new(setup), z_pos, z_vel, cols),
        Method::Augmented => run_with(augmented(setup), z_pos, z_vel, cols),
        Method::Naive => run_with(naive(setup), z_pos, z_vel, cols),
    }
}

/// A whole record filtered with everything kept per step.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Record {
    pub estimates: Estimates,
    /// Rows of each step's gain (states of the filter); columns are always 2.
    pub gain_rows: usize,
    /// Gains, `gain_rows × 2` row-major per step, steps one after the other.
    pub gains: Vec<f64>,
    pub nis: Vec<f64>,
    pub cond_innov: Vec<f64>,
    /// Kinematic covariance per step, 3×3 row-major (for NEES).
    #[serde(skip)]
    pub p3: Vec<Matrix3<f64>>,
}

/// Runs one filter over a whole record keeping gains, NIS, conditioning and covariances.
pub fn run_record(method: Method, setup: &Setup, z_pos: &[f64], z_vel: &[f64]) -> Result<Record, String> {
    setup.validate()?;
    check_lengths(z_pos, z_vel)?;
    let mut f = filter(method, setup);
    let n = z_pos.len();
    let rows = method.states();
    let mut r = Record {
        estimates: Estimates::with_capacity(n),
        gain_rows: rows,
        gains: Vec::with_capacity(n * rows * 2),
        nis: Vec::with_capacity(n),
        cond_innov: Vec::with_capacity(n),
        p3: Vec::with_capacity(n),
    };
    for (&zp, &zv) in z_pos.iter().zip(z_vel) {
        let s = f.step([zp, zv])?;
        r.estimates.push(&s.x, &var3(&s.p3));
        r.gains.extend_from_slice(&s.gain[..rows * 2]);
        r.nis.push(s.nis);
        r.cond_innov.push(s.cond_innov);
        r.p3.push(s.p3);
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hybrid_h_has_zero_e_column_and_a_matches_psi_n_ca_phi_a_inverse() {
        let m = AxisModel::PAPER;
        let (h, _, _) = m.hybrid_matrices(false);
        assert_eq!(h[(0, 3)], 0.0);
        assert_eq!(h[(1, 3)], 0.0);
        // A = Ψ N C_a Φ_a⁻¹ with N = diag(1, 0), by explicit inversion.
        let n = Matrix2::new(1.0, 0.0, 0.0, 0.0);
        let a = m.psi * n * AxisModel::c_a() * m.phi_a().try_inverse().unwrap();
        assert!((a - m.a_matrix()).abs().max() < 1e-12, "A by formula vs A by inversion");
    }

    #[test]
    fn structured_hybrid_update_equals_the_dense_one() {
        let setup = Setup { model: AxisModel::PAPER, prior: Prior::default(), eps: DEFAULT_EPS };
        let (_, zp, zv) = paper::simulate_truth(&paper::PaperSimOptions { steps: 20_000, ..Default::default() }).unwrap();
        let mut a = Hybrid::new(&setup, false);
        let mut b = Hybrid::new(&setup, false).dense();
        for (&p, &v) in zp.iter().zip(&zv) {
            let (sa, sb) = (a.step([p, v]).unwrap(), b.step([p, v]).unwrap());
            for i in 0..8 {
                assert!((sa.gain[i] - sb.gain[i]).abs() < 1e-12 * (1.0 + sb.gain[i].abs()), "gain {i}");
            }
            let (ga, gb) = (a.gauss(), b.gauss());
            for i in 0..4 {
                assert!((ga.x[i] - gb.x[i]).abs() < 1e-9 * gb.p[(i, i)].sqrt(), "x[{i}]");
                for j in 0..4 {
                    assert!((ga.p[(i, j)] - gb.p[(i, j)]).abs() < 1e-11 * (gb.p[(i, i)] * gb.p[(j, j)]).sqrt(), "P[{i},{j}]");
                }
            }
        }
    }

    #[test]
    fn bryson_henrikson_gain_equals_kinematic_rows_of_hybrid_gain() {
        let setup = Setup { model: AxisModel::PAPER, prior: Prior::default(), eps: DEFAULT_EPS };
        let z: Vec<[f64; 2]> = (0..50).map(|k| [0.3 * (k as f64 * 0.1).sin(), 0.01 * k as f64]).collect();
        let mut h = Hybrid::new(&setup, false);
        let mut b = BrysonHenrikson::new(&setup);
        for zk in z {
            let sh = h.step(zk).unwrap();
            let sb = b.step(zk).unwrap();
            for i in 0..6 {
                assert!((sh.gain[i] - sb.gain[i]).abs() < 1e-9 * (1.0 + sh.gain[i].abs()), "gain {i}: {} vs {}", sh.gain[i], sb.gain[i]);
            }
        }
    }

    #[test]
    fn columns_asked_are_the_columns_of_the_whole_run() {
        let setup = Setup { model: AxisModel::PAPER, prior: Prior::default(), eps: DEFAULT_EPS };
        let (_, zp, zv) = paper::simulate_truth(&paper::PaperSimOptions { steps: 1000, ..Default::default() }).unwrap();
        let all = run(Method::Hybrid, &setup, &zp, &zv).unwrap();
        let some = run_columns(Method::Hybrid, &setup, &zp, &zv, Columns::of(&[Column::P, Column::VarP])).unwrap();
        assert_eq!(some, Estimates { p: all.p, var_p: all.var_p, ..Default::default() });
    }
}
