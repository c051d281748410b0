//! How long to record: the PSD-error planner of the paper (section 2.2–2.3) and, beyond it, the
//! record length for a wanted accuracy of the fitted β itself.
//!
//! # The PSD planner (eq. 4–6, with the corrections of the paper notes)
//! - SR(ω) = S''(ω)/S(ω), the second derivative in ω over the spectrum, units s². For the
//!   first-order model S = 2σ²β/(ω² + β²): SR = (6ω² − 2β²)/(ω² + β²)², so |SR(0)| = 2T²
//!   (T = 1/β) and the positive maximum is 9T²/8 at ω_s = √15/(3T). |SR| is largest at ω = 0,
//!   the conservative choice; the peak is the paper's. For the second-order model
//!   S = (a²ω² + b²)/(ω⁴ + 2ω_n²(2ζ² − 1)ω² + ω_n⁴) SR is evaluated analytically (quotient
//!   rule) and its peak found numerically.
//! - Bias error ε_b = (W²/24)|SR| (eq. 4) gives the resolution bandwidth W = √(24ε_b/|SR|)
//!   (rad/s) and the segment length 2π/W.
//! - Random error ε_r = 1/√n_d (eq. 5) gives n_d = ⌈1/ε_r²⌉ segments, and the record
//!   T_r = n_d · 2π/W (eq. 6, non-overlapping segments).
//! - Both hold for the paper's Bartlett averaging: rectangular, non-overlapping segments
//!   (`psd --window rect --overlap 0`). The Hann window's 1.5-bin noise bandwidth makes the
//!   bias about 2.25 times larger at the same segment length, and overlap changes ν
//!   (`psd`'s `dof` gives the real figure).
//!
//! # The β planner
//! For a first-order Gauss–Markov series sampled every Δt, Ψ = e^{−βΔt} is the coefficient of
//! an AR(1) process. The Cramér–Rao bound for Ψ from N samples (asymptotically attained by the
//! maximum-likelihood estimate, and unchanged by an unknown σ or mean) is var Ψ̂ ≥ (1 − Ψ²)/N;
//! through β = −ln Ψ/Δt, sd(β̂)/β ≥ √((1 − Ψ²)/N)/(Ψ β Δt) → √(2/(βT)) for βΔt ≪ 1 and
//! T = NΔt. [`monte_carlo_beta`] checks it by simulating records with the core's generator and
//! estimating β from the lag-one regression (the maximum-likelihood estimate to first order).
//! A white-noise floor or a PSD fit (less efficient than the likelihood) need more data.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF};

use crate::model::{Gm1, ModelKind, TABLE2};
use crate::sim::Gm1Process;

/// A spectrum model for SR.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spectrum {
    /// First-order Gauss–Markov; SR does not depend on σ.
    Gm1 { beta_per_s: f64 },
    /// Second-order model of eq. 9–10; SR depends on a/b, ζ and ω_n.
    Gm2 { a: f64, b: f64, zeta: f64, omega_n_rad_s: f64 },
}

impl Spectrum {
    pub fn kind(&self) -> ModelKind {
        match self {
            Spectrum::Gm1 { .. } => ModelKind::Gm1,
            Spectrum::Gm2 { .. } => ModelKind::Gm2,
        }
    }

    /// S''(ω)/S(ω), s².
    pub fn sr(&self, w: f64) -> f64 {
        match *self {
            Spectrum::Gm1 { beta_per_s: b } => {
                let d = w * w + b * b;
                (6.0 * w * w - 2.0 * b * b) / (d * d)
            }
            Spectrum::Gm2 { a, b, zeta, omega_n_rad_s: wn } => {
                // S = N/D: S''/S = N''/N − 2N'D'/(ND) − D''/D + 2D'²/D².
                let c = 2.0 * wn * wn * (2.0 * zeta * zeta - 1.0);
                let n = a * a * w * w + b * b;
                let n1 = 2.0 * a * a * w;
                let n2 = 2.0 * a * a;
                let d = w.powi(4) + c * w * w + wn.powi(4);
                let d1 = 4.0 * w.powi(3) + 2.0 * c * w;
                let d2 = 12.0 * w * w + 2.0 * c;
                n2 / n - 2.0 * n1 * d1 / (n * d) - d2 / d + 2.0 * d1 * d1 / (d * d)
            }
        }
    }

    /// Where SR has its largest positive value for ω > 0, and that value.
    pub fn sr_peak(&self) -> (f64, f64) {
        match *self {
            Spectrum::Gm1 { beta_per_s: b } => {
                let w = 15f64.sqrt() / 3.0 * b;
                (w, self.sr(w))
            }
            Spectrum::Gm2 { a, b, zeta, omega_n_rad_s: wn } => {
                // Scan a log grid spanning the poles and the zero, then refine by golden section.
                let r = (zeta * zeta - 1.0).max(0.0).sqrt();
                let mut lo = wn * (zeta - r).max(1e-3).min(1.0);
                let mut hi = wn * (zeta + r).max(1.0);
                if a != 0.0 && b != 0.0 {
                    lo = lo.min((b / a).abs());
                    hi = hi.max((b / a).abs());
                }
                let (lo, hi) = (lo * 1e-3, hi * 1e3);
                let n = 4000;
                let grid = |i: usize| lo * (hi / lo).powf(i as f64 / n as f64);
                let mut best = (0, f64::NEG_INFINITY);
                for i in 0..=n {
                    let v = self.sr(grid(i));
                    if v > best.1 {
                        best = (i, v);
                    }
                }
                let (mut x0, mut x1) = (grid(best.0.saturating_sub(1)).ln(), grid((best.0 + 1).min(n)).ln());
                let g = (5f64.sqrt() - 1.0) / 2.0;
                for _ in 0..100 {
                    let (u, v) = (x1 - g * (x1 - x0), x0 + g * (x1 - x0));
                    if self.sr(u.exp()) > self.sr(v.exp()) {
                        x1 = v;
                    } else {
                        x0 = u;
                    }
                }
                let w = ((x0 + x1) / 2.0).exp();
                (w, self.sr(w))
            }
        }
    }
}

/// Where SR is taken.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum At {
    /// ω = 0: |SR| is largest there for the first-order model.
    Zero,
    /// The positive maximum of SR (the paper's choice).
    Peak,
    /// Whichever of the two has the larger |SR|, so the longer record (the conservative
    /// choice): ω = 0 for the first-order model, often the peak for an underdamped second
    /// order (ζ 0.707, ω_n 0.051: 3.6 min at ω = 0, 4.09 h at the peak). The answer says which.
    #[default]
    Largest,
}

/// Options of [`plan`]; the model is `gm1` (β or time constant) or `gm2` (ζ, ω_n, a, b). With
/// `beta_accuracy` the β planner answers instead of the PSD planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanOptions {
    pub model: ModelKind,
    pub beta_per_s: Option<f64>,
    pub time_constant_s: Option<f64>,
    pub zeta: Option<f64>,
    pub omega_n_rad_s: Option<f64>,
    pub a: Option<f64>,
    pub b: Option<f64>,
    pub eps_b: Option<f64>,
    pub eps_r: Option<f64>,
    pub at: At,
    /// Wanted relative standard deviation of the fitted β (0.1 = 10 %).
    pub beta_accuracy: Option<f64>,
    /// Sampling interval for the β planner (default 1 s).
    pub dt_s: Option<f64>,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            model: ModelKind::Gm1,
            beta_per_s: None,
            time_constant_s: None,
            zeta: None,
            omega_n_rad_s: None,
            a: None,
            b: None,
            eps_b: None,
            eps_r: None,
            at: At::Largest,
            beta_accuracy: None,
            dt_s: None,
        }
    }
}

/// The PSD planner's answer.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PsdPlan {
    pub model: ModelKind,
    /// Where SR was taken: `zero` or `peak` (for `largest`, the one chosen).
    pub at: At,
    pub at_asked: At,
    /// The ω at which SR was taken, rad/s.
    pub omega_at_rad_s: f64,
    /// SR there, s² (signed; |SR| enters W).
    pub sr_s2: f64,
    pub eps_b: f64,
    pub eps_r: f64,
    #[serde(rename = "W_rad_s")]
    pub w_rad_s: f64,
    pub segment_s: f64,
    pub n_segments: usize,
    pub record_s: f64,
}

/// The β planner's answer.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BetaPlan {
    pub model: ModelKind,
    pub beta_per_s: f64,
    pub beta_accuracy: f64,
    pub dt_s: f64,
    pub bound: &'static str,
    /// Samples and seconds for sd(β̂)/β = beta_accuracy at the bound.
    pub n_samples: f64,
    pub record_s: f64,
    /// 2/(β F²): the same for Δt → 0.
    pub record_s_continuous: f64,
    /// The record in time constants.
    pub record_time_constants: f64,
}

/// Either answer, as `gpsnoise plan --json` prints it.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Plan {
    Psd(PsdPlan),
    Beta(BetaPlan),
}

fn positive(name: &str, v: Option<f64>) -> Result<f64, String> {
    match v {
        Some(x) if x.is_finite() && x > 0.0 => Ok(x),
        Some(x) => Err(format!("{name} must be a positive number, not {x}")),
        None => Err(format!("{name} is missing")),
    }
}

fn gm1_beta(o: &PlanOptions) -> Result<f64, String> {
    match (o.beta_per_s, o.time_constant_s) {
        (Some(_), Some(_)) => Err("give beta_per_s or time_constant_s, not both".into()),
        (None, Some(t)) => positive("time_constant_s", Some(t)).map(|t| 1.0 / t),
        (b, None) => positive("beta_per_s", b),
    }
}

/// The spectrum the options describe.
pub fn spectrum(o: &PlanOptions) -> Result<Spectrum, String> {
    match o.model {
        ModelKind::Gm1 => Ok(Spectrum::Gm1 { beta_per_s: gm1_beta(o)? }),
        ModelKind::Gm2 => {
            let zeta = positive("zeta", o.zeta)?;
            let wn = positive("omega_n_rad_s", o.omega_n_rad_s)?;
            let a = o.a.unwrap_or(0.0);
            let b = o.b.unwrap_or(1.0);
            if !(a.is_finite() && b.is_finite()) || b == 0.0 {
                return Err("gm2 needs finite a and a nonzero b (S(0) = b²/ω_n⁴ must not vanish)".into());
            }
            Ok(Spectrum::Gm2 { a, b, zeta, omega_n_rad_s: wn })
        }
    }
}

/// The PSD planner of eq. 4–6 for one spectrum.
pub fn psd_plan(s: &Spectrum, eps_b: f64, eps_r: f64, at: At) -> PsdPlan {
    let (w_at, sr) = match at {
        At::Zero => (0.0, s.sr(0.0)),
        At::Peak => s.sr_peak(),
        At::Largest => {
            let (zero, peak) = ((0.0, s.sr(0.0)), s.sr_peak());
            if peak.1.abs() > zero.1.abs() {
                peak
            } else {
                zero
            }
        }
    };
    let at_used = if w_at == 0.0 { At::Zero } else { At::Peak };
    let w = (24.0 * eps_b / sr.abs()).sqrt();
    let segment_s = 2.0 * std::f64::consts::PI / w;
    let n_d = (1.0 / (eps_r * eps_r) - 1e-9).ceil().max(1.0) as usize;
    PsdPlan {
        model: s.kind(),
        at: at_used,
        at_asked: at,
        omega_at_rad_s: w_at,
        sr_s2: sr,
        eps_b,
        eps_r,
        w_rad_s: w,
        segment_s,
        n_segments: n_d,
        record_s: n_d as f64 * segment_s,
    }
}

/// The β planner: record length for sd(β̂)/β = `accuracy` at the Cramér–Rao bound.
pub fn beta_plan(beta_per_s: f64, accuracy: f64, dt_s: f64) -> BetaPlan {
    let psi = (-beta_per_s * dt_s).exp();
    let n = (1.0 - psi * psi) / (accuracy * psi * beta_per_s * dt_s).powi(2);
    BetaPlan {
        model: ModelKind::Gm1,
        beta_per_s,
        beta_accuracy: accuracy,
        dt_s,
        bound: "cramer_rao",
        n_samples: n,
        record_s: n * dt_s,
        record_s_continuous: 2.0 / (beta_per_s * accuracy * accuracy),
        record_time_constants: n * dt_s * beta_per_s,
    }
}

/// The relative sd of β̂ at the bound for a record of `record_s`.
pub fn beta_bound(beta_per_s: f64, record_s: f64, dt_s: f64) -> f64 {
    let psi = (-beta_per_s * dt_s).exp();
    let n = (record_s / dt_s).floor();
    ((1.0 - psi * psi) / n).sqrt() / (psi * beta_per_s * dt_s)
}

/// Either planner, from options (the CLI's and the wasm API's entry point).
pub fn plan(o: &PlanOptions) -> Result<Plan, String> {
    if let Some(f) = o.beta_accuracy {
        if o.model != ModelKind::Gm1 {
            return Err("the β planner is for the first-order model (model gm1)".into());
        }
        let f = positive("beta_accuracy", Some(f))?;
        let dt = positive("dt_s", Some(o.dt_s.unwrap_or(1.0)))?;
        return Ok(Plan::Beta(beta_plan(gm1_beta(o)?, f, dt)));
    }
    let s = spectrum(o)?;
    let eps_b = positive("eps_b", o.eps_b)?;
    let eps_r = positive("eps_r", o.eps_r)?;
    if eps_r > 1.0 {
        return Err(format!("eps_r must be at most 1 (one segment), not {eps_r}"));
    }
    Ok(Plan::Psd(psd_plan(&s, eps_b, eps_r, o.at)))
}

/// Options of [`log_plan`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LogPlanOptions {
    /// β by hand; None: the record's first-order fit (as `analyze` fits it).
    pub beta_per_s: Option<f64>,
    pub eps_b: f64,
    pub eps_r: f64,
    pub at: At,
    /// Wanted sd(β̂)/β.
    pub beta_accuracy: f64,
    pub psd: crate::psd::PsdOptions,
    pub fit: crate::fit::FitOptions,
}

impl Default for LogPlanOptions {
    fn default() -> Self {
        LogPlanOptions { beta_per_s: None, eps_b: 0.01, eps_r: 0.2, at: At::Largest, beta_accuracy: 0.1, psd: Default::default(), fit: Default::default() }
    }
}

/// Where the β of a [`LogPlan`] comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BetaSource {
    Given,
    /// The record's first-order PSD fit, determined (not at a bound, its plateau seen).
    Fitted,
    /// The record's first-order fit, which the record does not determine: the plan rests on a
    /// β that may be far off.
    FittedUndetermined,
}

/// What one record (one log's axis on its grid) gives the planners.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RecordGives {
    pub n_present: usize,
    pub n_runs: usize,
    /// Whole segments of the plan's length in its runs between gaps.
    pub n_segments: usize,
}

/// What recorded logs already give the planners, and what more they need.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogPlan {
    pub dt_s: f64,
    /// Samples present, runs between gaps, the longest run, the time present (over every
    /// record).
    pub n_present: usize,
    pub n_runs: usize,
    pub longest_run_s: f64,
    pub present_s: f64,
    pub beta_per_s: f64,
    /// The fit's standard error (None: given, or not determined).
    pub beta_per_s_se: Option<f64>,
    pub beta_source: BetaSource,
    /// The PSD planner at this β (first order).
    pub psd: PsdPlan,
    /// Segments of `psd.segment_s` the logs hold: runs between gaps cut into whole segments
    /// (a segment never straddles a gap or two logs, as in [`crate::psd::welch_records`]).
    pub segment_samples: usize,
    pub n_segments_log: usize,
    /// Each record's share (one entry per log).
    pub per_record: Vec<RecordGives>,
    /// 1/√n_d of those segments (∞ with none).
    pub eps_r_log: f64,
    /// Record still needed for `eps_r`: the missing segments, each gap-free.
    pub more_gap_free_s: f64,
    /// sd(β̂)/β at the Cramér–Rao bound for the samples present, of every record, at the
    /// pooled β (first order, no white floor: optimistic with gaps or a floor).
    pub beta_rel_sd_bound: f64,
    /// The β planner for `beta_accuracy`, and the record it needs beyond the present samples.
    pub beta: BetaPlan,
    pub beta_more_s: f64,
}

/// The planners applied to a recorded axis `x` on its grid (NaN = gap) of interval `dt_s`:
/// this log gives n_d = …, ε_r = …, sd(β̂)/β ≥ …; for the wanted ε_r and accuracy it needs …
/// more.
pub fn log_plan(x: &[f64], dt_s: f64, o: &LogPlanOptions) -> Result<LogPlan, String> {
    log_plan_records(&[x], dt_s, o)
}

/// The planners applied to an ensemble of records of one interval (several logs' axis, each on
/// its own grid): β from their pooled first-order fit ([`crate::analyze::fit_records`]), the
/// segments of every record's runs, the samples of all of them. One record is [`log_plan`].
pub fn log_plan_records(records: &[&[f64]], dt_s: f64, o: &LogPlanOptions) -> Result<LogPlan, String> {
    let dt = positive("dt_s", Some(dt_s))?;
    let eps_b = positive("eps_b", Some(o.eps_b))?;
    let eps_r = positive("eps_r", Some(o.eps_r))?;
    let accuracy = positive("beta_accuracy", Some(o.beta_accuracy))?;
    if eps_r > 1.0 {
        return Err(format!("eps_r must be at most 1 (one segment), not {eps_r}"));
    }
    let runs: Vec<Vec<usize>> = records.iter().map(|x| crate::psd::runs(x).into_iter().map(|(_, len)| len).collect()).collect();
    let n_present: usize = runs.iter().flatten().sum();
    if n_present < 2 {
        let whose = if records.len() == 1 { "the record has" } else { "the records have" };
        return Err(format!("{whose} {n_present} samples: nothing to plan from"));
    }
    let (beta_per_s, beta_per_s_se, beta_source) = match o.beta_per_s {
        Some(b) => (positive("beta_per_s", Some(b))?, None, BetaSource::Given),
        None => {
            // The first-order PSD fit is all the planner takes: no maximum likelihood.
            let fo = crate::analyze::FitSeriesOptions { psd: o.psd.clone(), fit: o.fit.clone(), ml: false };
            let r = crate::analyze::fit_records(records, dt, &fo)?;
            let g = r.fit.gm1.ok_or("the record has no first-order fit: give β")?;
            let determined = g.stats.converged && !g.beta_at_bound && g.plateau_seen && g.beta_per_s_se.is_finite();
            let src = if determined { BetaSource::Fitted } else { BetaSource::FittedUndetermined };
            (g.beta_per_s, determined.then_some(g.beta_per_s_se), src)
        }
    };
    let psd = psd_plan(&Spectrum::Gm1 { beta_per_s }, eps_b, eps_r, o.at);
    let segment_samples = ((psd.segment_s / dt).round() as usize).max(1);
    let per_record: Vec<RecordGives> =
        runs.iter().map(|r| RecordGives { n_present: r.iter().sum(), n_runs: r.len(), n_segments: r.iter().map(|r| r / segment_samples).sum() }).collect();
    let n_segments_log: usize = per_record.iter().map(|r| r.n_segments).sum();
    let beta = beta_plan(beta_per_s, accuracy, dt);
    let present_s = n_present as f64 * dt;
    Ok(LogPlan {
        dt_s: dt,
        n_present,
        n_runs: runs.iter().map(Vec::len).sum(),
        longest_run_s: runs.iter().flatten().max().copied().unwrap_or(0) as f64 * dt,
        present_s,
        beta_per_s,
        beta_per_s_se,
        beta_source,
        segment_samples,
        n_segments_log,
        per_record,
        eps_r_log: 1.0 / (n_segments_log as f64).sqrt(),
        more_gap_free_s: psd.n_segments.saturating_sub(n_segments_log) as f64 * segment_samples as f64 * dt,
        psd,
        beta_rel_sd_bound: beta_bound(beta_per_s, present_s, dt),
        beta_more_s: (beta.record_s - present_s).max(0.0),
        beta,
    })
}

/// Options of the Monte Carlo check of the β planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MonteCarloOptions {
    pub beta_per_s: f64,
    pub sigma_m: f64,
    pub dt_s: f64,
    pub record_s: f64,
    pub runs: usize,
    pub seed: u64,
}

impl Default for MonteCarloOptions {
    fn default() -> Self {
        MonteCarloOptions { beta_per_s: 0.002, sigma_m: 1.0, dt_s: 1.0, record_s: 100_000.0, runs: 200, seed: 1 }
    }
}

/// What the Monte Carlo found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MonteCarlo {
    pub runs: usize,
    /// Runs whose lag-one estimate was not in (0, 1) (no β).
    pub failed: usize,
    pub beta_mean_per_s: f64,
    /// sd(β̂)/β over the runs, with its 95 % interval (χ² with runs − 1 dof).
    pub rel_sd: f64,
    pub rel_sd_ci_low: f64,
    pub rel_sd_ci_high: f64,
    pub bound_rel_sd: f64,
    pub estimator: &'static str,
}

/// Simulates `runs` records and estimates β by the lag-one regression of the demeaned series.
pub fn monte_carlo_beta(o: &MonteCarloOptions) -> Result<MonteCarlo, String> {
    positive("beta_per_s", Some(o.beta_per_s))?;
    positive("sigma_m", Some(o.sigma_m))?;
    positive("dt_s", Some(o.dt_s))?;
    positive("record_s", Some(o.record_s))?;
    let n = (o.record_s / o.dt_s).floor() as usize;
    if n < 3 || o.runs < 2 {
        return Err("need at least 3 samples per record and 2 runs".into());
    }
    if n > 100_000_000 || (n as f64) * (o.runs as f64) > 2e9 {
        return Err(format!("{} runs of {n} samples is too much work (at most 1e8 samples a run and 2e9 in all)", o.runs));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    let p = Gm1 { sigma_m: o.sigma_m, beta_per_s: o.beta_per_s };
    let mut x = vec![0.0; n];
    let mut est = Vec::with_capacity(o.runs);
    let mut failed = 0;
    for _ in 0..o.runs {
        let mut g = Gm1Process::new(p, o.dt_s, &mut rng);
        for v in x.iter_mut() {
            *v = g.next(&mut rng);
        }
        let m = x.iter().sum::<f64>() / n as f64;
        let (mut num, mut den) = (0.0, 0.0);
        for w in x.windows(2) {
            num += (w[0] - m) * (w[1] - m);
            den += (w[0] - m) * (w[0] - m);
        }
        let phi = num / den;
        if phi > 0.0 && phi < 1.0 {
            est.push(-phi.ln() / o.dt_s);
        } else {
            failed += 1;
        }
    }
    let k = est.len() as f64;
    if k < 2.0 {
        return Err("fewer than 2 runs gave an estimate".into());
    }
    let mean = est.iter().sum::<f64>() / k;
    let var = est.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / (k - 1.0);
    let rel = var.sqrt() / o.beta_per_s;
    let chi = ChiSquared::new(k - 1.0).map_err(|e| e.to_string())?;
    Ok(MonteCarlo {
        runs: o.runs,
        failed,
        beta_mean_per_s: mean,
        rel_sd: rel,
        rel_sd_ci_low: rel * ((k - 1.0) / chi.inverse_cdf(0.975)).sqrt(),
        rel_sd_ci_high: rel * ((k - 1.0) / chi.inverse_cdf(0.025)).sqrt(),
        bound_rel_sd: beta_bound(o.beta_per_s, o.record_s, o.dt_s),
        estimator: "lag-one regression of the demeaned series, beta = -ln(phi)/dt",
    })
}

/// The curves of the paper's Fig. 1 (a)–(d), recomputed from the formulas.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figure {
    pub a: FigA,
    pub b: FigB,
    pub c: FigC,
    pub d: FigD,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FigA {
    pub time_constant_s: Vec<f64>,
    /// |SR(0)| = 2T².
    pub sr_zero_s2: Vec<f64>,
    /// SR at its peak = 9T²/8.
    pub sr_peak_s2: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Curve<K: Serialize> {
    #[serde(flatten)]
    pub key: K,
    pub record_s: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimeConstant {
    pub time_constant_s: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Damping {
    pub zeta: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FigB {
    pub eps_b: Vec<f64>,
    pub eps_r: f64,
    pub at: At,
    pub curves: Vec<Curve<TimeConstant>>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FigC {
    pub zeta: Vec<f64>,
    pub omega_n_rad_s: f64,
    pub a: f64,
    pub b: f64,
    pub sr_zero_s2: Vec<f64>,
    pub sr_peak_s2: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FigD {
    pub eps_b: Vec<f64>,
    pub eps_r: f64,
    pub at: At,
    pub omega_n_rad_s: f64,
    pub curves: Vec<Curve<Damping>>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FigureOptions {
    pub eps_r: f64,
    pub at: At,
    /// The second-order example: by default Table 1's Easting row
    /// (0.6641 s + 0.2481)/(s² + 1.299 s + 0.002596).
    pub a: f64,
    pub b: f64,
    pub omega_n_rad_s: f64,
}

impl Default for FigureOptions {
    fn default() -> Self {
        FigureOptions { eps_r: 0.2, at: At::Zero, a: 0.6641, b: 0.2481, omega_n_rad_s: 0.002596f64.sqrt() }
    }
}

fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| a * (b / a).powf(i as f64 / (n - 1) as f64)).collect()
}

/// Fig. 1 (a)–(d) from the formulas: (a) first-order SR against T; (b) first-order record
/// length against ε_b for Table 2's time constants and 100 s; (c) second-order SR against ζ;
/// (d) second-order record length against ε_b for several ζ.
pub fn figure(o: &FigureOptions) -> Figure {
    let ts = logspace(10.0, 1e4, 61);
    let a = FigA {
        sr_zero_s2: ts.iter().map(|t| Spectrum::Gm1 { beta_per_s: 1.0 / t }.sr(0.0).abs()).collect(),
        sr_peak_s2: ts.iter().map(|t| Spectrum::Gm1 { beta_per_s: 1.0 / t }.sr_peak().1).collect(),
        time_constant_s: ts,
    };
    let eb = logspace(1e-3, 1e-1, 41);
    let b = FigB {
        curves: std::iter::once(100.0)
            .chain(TABLE2.axes().map(|m| 1.0 / m.beta_per_s))
            .map(|t| Curve {
                key: TimeConstant { time_constant_s: t },
                record_s: eb.iter().map(|&e| psd_plan(&Spectrum::Gm1 { beta_per_s: 1.0 / t }, e, o.eps_r, o.at).record_s).collect(),
            })
            .collect(),
        eps_b: eb.clone(),
        eps_r: o.eps_r,
        at: o.at,
    };
    let zs = logspace(0.05, 30.0, 61);
    let gm2 = |z: f64| Spectrum::Gm2 { a: o.a, b: o.b, zeta: z, omega_n_rad_s: o.omega_n_rad_s };
    let c = FigC {
        sr_zero_s2: zs.iter().map(|&z| gm2(z).sr(0.0)).collect(),
        sr_peak_s2: zs.iter().map(|&z| gm2(z).sr_peak().1).collect(),
        zeta: zs,
        omega_n_rad_s: o.omega_n_rad_s,
        a: o.a,
        b: o.b,
    };
    let d = FigD {
        curves: [0.2, 0.5, 0.707, 2.0, 12.7]
            .iter()
            .map(|&z| Curve { key: Damping { zeta: z }, record_s: eb.iter().map(|&e| psd_plan(&gm2(z), e, o.eps_r, o.at).record_s).collect() })
            .collect(),
        eps_b: eb,
        eps_r: o.eps_r,
        at: o.at,
        omega_n_rad_s: o.omega_n_rad_s,
    };
    Figure { a, b, c, d }
}
