//! The paper's simulation (section 4), seeded: constant-white-noise-jerk truth, a first-order
//! Gauss-Markov position error and a white velocity error, filtered by each requested filter,
//! with RMS errors and NEES per step.
//!
//! Random draws, all from one ChaCha8 generator seeded with `seed`, N(0, 1) by
//! `rand_distr::StandardNormal`, in this order: x(0) = x0 + √P0 ⊙ u (three draws);
//! e(0) = √(V/(1−Ψ²)) u; then for k = 0, 1, …: d(k) = √D u, and if k is not the last step
//! w(k) = L u (three draws, L the lower Cholesky factor of Q), e(k+1) = Ψ e(k) + √V u.
//! The truth's start is drawn from the filters' prior, so NEES is χ²(3) per step for an exact
//! filter. The same options give the same numbers on every platform (up to the last bits of
//! the maths library's functions; no clock, no OS entropy).

use nalgebra::{Matrix3, Vector3};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::{run_record, smoother, AxisModel, Estimates, Method, Prior, Setup, DEFAULT_EPS};

/// Largest number of steps of one simulation with its filters (about 0.8 kB per step).
pub const MAX_STEPS: usize = 1_000_000;
/// Largest number of steps of the truth and measurements alone ([`simulate_truth`]).
pub const MAX_TRUTH_STEPS: usize = 100_000_000;

/// Two-sided 95 % band of χ² with 3 degrees of freedom (NEES of p, v, a per step).
pub const NEES_BAND95: [f64; 2] = [0.2158, 9.3484];
/// Two-sided 95 % band of χ² with 2 degrees of freedom (NIS per step).
pub const NIS_BAND95: [f64; 2] = [0.0506, 7.3778];

/// Options (JSON / wasm object fields). Defaults: the paper's section 4 parameters, seed 1,
/// 20 000 steps (1000 s at 20 Hz), x0 = 0, P0 = diag(1, 0.01, 0.0001), ε = 1e-9 m², every filter
/// and the smoother.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PaperSimOptions {
    pub seed: u64,
    pub steps: usize,
    pub dt_s: f64,
    pub q: f64,
    pub d: f64,
    pub v: f64,
    pub psi: f64,
    pub x0: [f64; 3],
    pub p0: [f64; 3],
    pub eps: f64,
    pub methods: Vec<Method>,
    /// Adds the RTS smoother on the hybrid's forward pass, as the run named "rts".
    pub smoother: bool,
    /// Monte Carlo runs of the exact (hybrid) filter, seeds `seed + 1 …`, whose mean NEES give
    /// the band of a mean NEES over this many steps (0: none). At most
    /// [`MAX_BAND_STEPS`]/`steps` are run (but at least 20): [`PaperSim::mean_nees_band_runs`].
    pub band_runs: usize,
}

/// Steps of the Monte Carlo band's runs together, beyond which fewer runs are made.
pub const MAX_BAND_STEPS: usize = 2_000_000;

impl Default for PaperSimOptions {
    fn default() -> Self {
        let m = AxisModel::PAPER;
        let p = Prior::default();
        PaperSimOptions {
            seed: 1,
            steps: 20_000,
            dt_s: m.dt_s,
            q: m.q,
            d: m.d,
            v: m.v,
            psi: m.psi,
            x0: p.x0,
            p0: p.p0,
            eps: DEFAULT_EPS,
            methods: Method::ALL.to_vec(),
            smoother: true,
            band_runs: 100,
        }
    }
}

impl PaperSimOptions {
    pub fn setup(&self) -> Setup {
        Setup {
            model: AxisModel { dt_s: self.dt_s, q: self.q, d: self.d, v: self.v, psi: self.psi },
            prior: Prior { x0: self.x0, p0: self.p0 },
            eps: self.eps,
        }
    }
    pub fn validate(&self) -> Result<(), String> {
        self.validate_up_to(MAX_STEPS)
    }
    fn validate_up_to(&self, max: usize) -> Result<(), String> {
        if self.steps == 0 || self.steps > max {
            return Err(format!("steps must be between 1 and {max}, got {}", self.steps));
        }
        self.setup().validate()
    }
}

/// The true states and errors per step.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Truth {
    pub p: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    /// The Gauss-Markov position error.
    pub e: Vec<f64>,
}

/// One filter's results on the simulation.
#[derive(Clone, Debug, Default, Serialize)]
pub struct SimRun {
    /// The method's name, or "rts" for the smoother.
    pub method: String,
    pub estimates: Estimates,
    /// Rows of each step's gain (states); 0 for the smoother.
    pub gain_rows: usize,
    /// `gain_rows × 2` row-major per step.
    pub gains: Vec<f64>,
    pub nis: Vec<f64>,
    pub cond_innov: Vec<f64>,
    /// (x − x̂)ᵀ P⁻¹ (x − x̂) over p, v, a per step.
    pub nees: Vec<f64>,
    pub rms_p_m: f64,
    pub rms_v_mps: f64,
    pub rms_a_mps2: f64,
    pub mean_nees: f64,
    /// NaN (null in JSON) for the smoother.
    pub mean_nis: f64,
    pub max_cond_innov: f64,
    /// Share of the steps whose NEES is inside the per-step band [`NEES_BAND95`].
    pub nees_inside: f64,
    /// The mean NEES inside [`PaperSim::mean_nees_band95`] (None without the band, and for the
    /// smoother: the band is the filter's).
    pub mean_nees_inside: Option<bool>,
    /// The mean NIS inside [`PaperSim::mean_nis_band95`] (None for the smoother).
    pub mean_nis_inside: Option<bool>,
    /// The largest |x̂ − x̂_hybrid| over the run in units of the hybrid's σ, per p, v, a (None
    /// for the hybrid itself, or without it).
    pub max_dev_sigma: Option<[f64; 3]>,
}

/// The whole simulation.
#[derive(Clone, Debug, Serialize)]
pub struct PaperSim {
    pub options: PaperSimOptions,
    pub t_s: Vec<f64>,
    pub truth: Truth,
    pub z_pos: Vec<f64>,
    pub z_vel: Vec<f64>,
    pub runs: Vec<SimRun>,
    pub nees_dof: usize,
    pub nees_band95: [f64; 2],
    pub nis_dof: usize,
    pub nis_band95: [f64; 2],
    /// The 95 % band of the mean NEES over `steps` steps of an exact filter: the 2.5 % and
    /// 97.5 % quantiles of the hybrid's mean NEES over `mean_nees_band_runs` Monte Carlo runs.
    /// Not χ²(3N)/N: successive NEES values are correlated (the estimation error remembers the
    /// Gauss–Markov error for about 1/(1 − Ψ) steps, often more than the run), so a mean over N
    /// steps spreads far wider than one of N independent values. None without runs.
    pub mean_nees_band95: Option<[f64; 2]>,
    pub mean_nees_band_runs: usize,
    /// The 95 % band of the mean NIS over the steps: χ²(2N)/N (an exact filter's innovations
    /// are white, so here the N values are independent).
    pub mean_nis_band95: [f64; 2],
}

/// The two-sided 95 % band of the mean of `n` independent χ²(`dof`) values: χ²(dof·n)/n.
pub fn chi2_mean_band95(dof: usize, n: usize) -> [f64; 2] {
    use statrs::distribution::{ChiSquared, ContinuousCDF};
    match ChiSquared::new((dof * n) as f64) {
        Ok(c) => [c.inverse_cdf(0.025) / n as f64, c.inverse_cdf(0.975) / n as f64],
        Err(_) => [f64::NAN, f64::NAN],
    }
}

/// The Monte Carlo band of the exact filter's mean NEES (see [`PaperSim::mean_nees_band95`]).
fn mean_nees_band(o: &PaperSimOptions) -> Result<(Option<[f64; 2]>, usize), String> {
    let runs = o.band_runs.min((MAX_BAND_STEPS / o.steps).max(20));
    if runs == 0 {
        return Ok((None, 0));
    }
    let setup = o.setup();
    let mut means = Vec::with_capacity(runs);
    for i in 0..runs {
        let oi = PaperSimOptions { seed: o.seed.wrapping_add(1 + i as u64), ..o.clone() };
        let (truth, z_pos, z_vel) = simulate_truth(&oi)?;
        let rec = run_record(Method::Hybrid, &setup, &z_pos, &z_vel)?;
        means.push(mean(&nees(&rec.estimates, &rec.p3, &truth)));
    }
    means.sort_by(f64::total_cmp);
    // Type 7 quantiles (numpy's default).
    let q = |p: f64| {
        let h = p * (runs - 1) as f64;
        let (lo, f) = (h.floor() as usize, h - h.floor());
        means[lo] + f * (means[(lo + 1).min(runs - 1)] - means[lo])
    };
    Ok((Some([q(0.025), q(0.975)]), runs))
}

impl PaperSim {
    /// One row per step: k, t_s, the truth (p, v, a, e), the measurements, and per run its
    /// estimates, variances, NEES (and for a filter its NIS and gains). `gpsnoise paper-sim
    /// --csv` and wasm `paperSimCsv` (the Teaching view's export) write this.
    pub fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        let s = self;
        let state = ["p", "v", "a", "e"];
        let mut head = vec!["k".to_owned(), "t_s".into(), "p".into(), "v".into(), "a".into(), "e".into(), "z_pos".into(), "z_vel".into()];
        for r in &s.runs {
            let m = r.method.replace('-', "_");
            for c in ["p", "v", "a", "var_p", "var_v", "var_a", "nees"] {
                head.push(format!("{m}_{c}"));
            }
            if r.gain_rows > 0 {
                head.push(format!("{m}_nis"));
                for st in &state[..r.gain_rows] {
                    head.push(format!("{m}_k_{st}_pos"));
                    head.push(format!("{m}_k_{st}_vel"));
                }
            }
        }
        writeln!(w, "{}", head.join(","))?;
        let t = &s.truth;
        let mut row = String::new();
        for k in 0..s.t_s.len() {
            use std::fmt::Write as _;
            row.clear();
            let _ = write!(row, "{k},{},{},{},{},{},{},{}", s.t_s[k], t.p[k], t.v[k], t.a[k], t.e[k], s.z_pos[k], s.z_vel[k]);
            for r in &s.runs {
                let e = &r.estimates;
                let _ = write!(row, ",{},{},{},{},{},{},{}", e.p[k], e.v[k], e.a[k], e.var_p[k], e.var_v[k], e.var_a[k], r.nees[k]);
                if r.gain_rows > 0 {
                    let _ = write!(row, ",{}", r.nis[k]);
                    for g in &r.gains[k * 2 * r.gain_rows..(k + 1) * 2 * r.gain_rows] {
                        let _ = write!(row, ",{g}");
                    }
                }
            }
            writeln!(w, "{row}")?;
        }
        Ok(())
    }
}

/// Draws the truth and the measurements (module docs).
pub fn simulate_truth(o: &PaperSimOptions) -> Result<(Truth, Vec<f64>, Vec<f64>), String> {
    o.validate_up_to(MAX_TRUTH_STEPS)?;
    let s = o.setup();
    let m = &s.model;
    let n = o.steps;
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    let mut u = || -> f64 { StandardNormal.sample(&mut rng) };
    let phi = m.phi();
    let l = m.q_matrix().cholesky().ok_or("Q is not positive definite")?.l();
    let mut x = Vector3::new(o.x0[0] + o.p0[0].sqrt() * u(), o.x0[1] + o.p0[1].sqrt() * u(), o.x0[2] + o.p0[2].sqrt() * u());
    let mut e = m.e_var().sqrt() * u();
    let (sd, sv) = (m.d.sqrt(), m.v.sqrt());
    let mut t = Truth { p: Vec::with_capacity(n), v: Vec::with_capacity(n), a: Vec::with_capacity(n), e: Vec::with_capacity(n) };
    let (mut z_pos, mut z_vel) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        t.p.push(x[0]);
        t.v.push(x[1]);
        t.a.push(x[2]);
        t.e.push(e);
        z_pos.push(x[0] + e);
        z_vel.push(x[1] + sd * u());
        if k + 1 < n {
            let w = l * Vector3::new(u(), u(), u());
            x = phi * x + w;
            e = m.psi * e + sv * u();
        }
    }
    Ok((t, z_pos, z_vel))
}

fn rms(est: &[f64], truth: &[f64]) -> f64 {
    (est.iter().zip(truth).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / est.len().max(1) as f64).sqrt()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

fn nees(est: &Estimates, p3: &[Matrix3<f64>], t: &Truth) -> Vec<f64> {
    (0..est.len())
        .map(|k| {
            let err = Vector3::new(t.p[k] - est.p[k], t.v[k] - est.v[k], t.a[k] - est.a[k]);
            p3[k].cholesky().map_or(f64::INFINITY, |c| err.dot(&c.solve(&err)))
        })
        .collect()
}

fn finish(mut r: SimRun, p3: &[Matrix3<f64>], t: &Truth) -> SimRun {
    let e = &r.estimates;
    r.rms_p_m = rms(&e.p, &t.p);
    r.rms_v_mps = rms(&e.v, &t.v);
    r.rms_a_mps2 = rms(&e.a, &t.a);
    r.nees = nees(e, p3, t);
    r.mean_nees = mean(&r.nees);
    r.mean_nis = if r.nis.is_empty() { f64::NAN } else { mean(&r.nis) };
    r.max_cond_innov = r.cond_innov.iter().copied().fold(f64::NAN, f64::max);
    r.nees_inside = r.nees.iter().filter(|v| (NEES_BAND95[0]..=NEES_BAND95[1]).contains(*v)).count() as f64 / r.nees.len().max(1) as f64;
    r
}

/// The largest |x̂ − x̂_ref| in units of the reference's σ, per p, v, a.
fn max_dev_sigma(e: &Estimates, reference: &Estimates) -> [f64; 3] {
    let dev = |x: &[f64], r: &[f64], var: &[f64]| x.iter().zip(r).zip(var).map(|((a, b), v)| (a - b).abs() / v.sqrt()).fold(0.0, f64::max);
    [dev(&e.p, &reference.p, &reference.var_p), dev(&e.v, &reference.v, &reference.var_v), dev(&e.a, &reference.a, &reference.var_a)]
}

/// Runs the simulation and every requested filter.
pub fn paper_sim(o: &PaperSimOptions) -> Result<PaperSim, String> {
    o.validate()?;
    let (truth, z_pos, z_vel) = simulate_truth(o)?;
    let setup = o.setup();
    let mut runs = Vec::new();
    for &m in &o.methods {
        let rec = run_record(m, &setup, &z_pos, &z_vel)?;
        let r = SimRun {
            method: m.name().to_owned(),
            estimates: rec.estimates,
            gain_rows: rec.gain_rows,
            gains: rec.gains,
            nis: rec.nis,
            cond_innov: rec.cond_innov,
            ..Default::default()
        };
        runs.push(finish(r, &rec.p3, &truth));
    }
    if o.smoother {
        let s = smoother::smooth(Method::Hybrid, &setup, &z_pos, &z_vel)?;
        let r = SimRun { method: "rts".to_owned(), estimates: s.estimates, ..Default::default() };
        runs.push(finish(r, &s.p3, &truth));
    }
    if let Some(h) = runs.iter().position(|r| r.method == Method::Hybrid.name()) {
        let devs: Vec<_> = runs.iter().enumerate().map(|(i, r)| (i != h).then(|| max_dev_sigma(&r.estimates, &runs[h].estimates))).collect();
        for (r, d) in runs.iter_mut().zip(devs) {
            r.max_dev_sigma = d;
        }
    }
    let (mean_nees_band95, mean_nees_band_runs) = mean_nees_band(o)?;
    let mean_nis_band95 = chi2_mean_band95(2, o.steps);
    for r in &mut runs {
        // The band is the filter's; the smoother's errors remember differently.
        r.mean_nees_inside = mean_nees_band95.filter(|_| r.method != "rts").map(|b| (b[0]..=b[1]).contains(&r.mean_nees));
        r.mean_nis_inside = r.mean_nis.is_finite().then(|| (mean_nis_band95[0]..=mean_nis_band95[1]).contains(&r.mean_nis));
    }
    Ok(PaperSim {
        options: o.clone(),
        t_s: (0..o.steps).map(|k| k as f64 * o.dt_s).collect(),
        truth,
        z_pos,
        z_vel,
        runs,
        nees_dof: 3,
        nees_band95: NEES_BAND95,
        nis_dof: 2,
        nis_band95: NIS_BAND95,
        mean_nees_band95,
        mean_nees_band_runs,
        mean_nis_band95,
    })
}
