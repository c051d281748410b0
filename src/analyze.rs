//! The whole identification of a log (`gpsnoise analyze`, wasm `analyze`): summary, spectra of
//! every axis, first- and second-order fits of the position errors with their Table 1/2 forms,
//! Bode diagrams, the velocity noise's flatness, and a simulation of each identified model
//! compared with the data through their autocorrelations; beside the PSD fit, exact maximum
//! likelihood ([`crate::ml`]) on the same grid, and which of the two an axis' model comes from
//! ([`MethodUsed`], the one rule [`psd_undetermined`]).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::codes::{Method, MethodReason, Warning, WarningCode, Why};
use crate::fit::{self, Bode, FitOptions, Flatness, Gm1Fit, Kind, SeriesFit};
use crate::ml::{self, MlFit, MlModel, MlOptions};
use crate::ensemble::{axis_grids, records, Member};
use crate::model::{AxisModel, FitModels, ModelKind};
use crate::psd::{self, PsdOptions};
use crate::series::{Axis, Series, Summary};
use crate::units;
use crate::{allan, sim, LogOptions};

/// Options of [`analyze`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AnalyzeOptions {
    pub reference: Option<crate::geodesy::Geodetic>,
    pub ignore_checksums: bool,
    pub include_estimated: bool,
    pub from: Option<crate::epochs::TimeBound>,
    pub to: Option<crate::epochs::TimeBound>,
    pub psd: PsdOptions,
    pub fit: FitOptions,
    /// Seed of the simulations of the identified models.
    pub seed: u64,
    /// Fit by maximum likelihood beside the PSD fit (default true; false for speed).
    pub ml: bool,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        AnalyzeOptions {
            reference: None,
            ignore_checksums: false,
            include_estimated: false,
            from: None,
            to: None,
            psd: PsdOptions::default(),
            fit: FitOptions::default(),
            seed: 0,
            ml: true,
        }
    }
}

impl AnalyzeOptions {
    /// Refuses options no axis can be analysed with (the spectrum's and the fit's), so that a
    /// bad option is one error, not one per axis.
    pub fn validate(&self) -> Result<(), String> {
        self.log_options().validate()?;
        psd::validate(&self.psd).map_err(|e| e.to_string())?;
        self.fit.validate()
    }

    pub fn log_options(&self) -> LogOptions {
        LogOptions { reference: self.reference, ignore_checksums: self.ignore_checksums, include_estimated: self.include_estimated, from: self.from, to: self.to }
    }
}

/// The spectrum facts of one axis (the arrays are in `psd()`; here the bins the fit used).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpectrumFacts {
    pub convention: &'static str,
    pub nperseg: usize,
    /// What set `nperseg`.
    pub nperseg_limited_by: psd::SegmentLimit,
    pub noverlap: usize,
    pub window: psd::Window,
    pub n_segments: usize,
    pub n_runs: usize,
    pub n_samples_used: usize,
    pub dof: f64,
    pub eps_r: f64,
    pub resolution_rad_s: f64,
    pub variance: f64,
    /// Epochs off the regular grid, left out.
    pub off_grid: usize,
    /// What bridging filled; absent without `bridge_gaps_s`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bridged: Option<psd::Bridged>,
}

/// Fitted spectra on a log grid, with ±1.96 se bands (S two-sided per rad/s).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Curves {
    pub omega_rad_s: Vec<f64>,
    pub gm1: Vec<f64>,
    pub gm1_low: Vec<f64>,
    pub gm1_high: Vec<f64>,
    pub gm2: Vec<f64>,
    pub gm2_low: Vec<f64>,
    pub gm2_high: Vec<f64>,
    /// The ML fit's selected model (empty without one).
    pub ml: Vec<f64>,
}

/// The identified model simulated (seeded) beside the data, compared by autocorrelation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Simulation {
    pub model: ModelKind,
    pub seed: u64,
    pub lag_s: Vec<f64>,
    pub acf_data: Vec<f64>,
    pub acf_simulated: Vec<f64>,
    pub sd_data: f64,
    pub sd_simulated: f64,
}

/// Everything about one position axis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AxisAnalysis {
    pub spectrum: SpectrumFacts,
    #[serde(flatten)]
    pub fit: SeriesFit,
    pub curves: Curves,
    pub bode: Bode,
    pub simulation: Option<Simulation>,
    /// Maximum likelihood on the same grid (null when `ml` is off).
    pub ml: Option<MlAxis>,
    pub method_used: MethodUsed,
}

/// The ML fits of one axis, named as the PSD fit's: per order the variant (with or without a
/// white floor) that AICc prefers ([`MlFit::preferred`]), all four in `models`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MlAxis {
    pub gm1: Option<MlModel>,
    pub gm2: Option<MlModel>,
    pub selected: Option<ModelKind>,
    /// The selected model with its white-floor choice.
    pub selected_kind: Option<Kind>,
    pub warnings: Vec<Warning>,
    pub dt_s: f64,
    pub n_used: usize,
    pub n_gaps: usize,
    pub n_missing: usize,
    pub models: Vec<MlModel>,
}

impl From<MlFit> for MlAxis {
    fn from(f: MlFit) -> Self {
        MlAxis {
            gm1: f.preferred(ModelKind::Gm1).cloned(),
            gm2: f.preferred(ModelKind::Gm2).cloned(),
            selected: f.selected.map(Kind::model),
            selected_kind: f.selected,
            dt_s: f.dt_s,
            n_used: f.n_used,
            n_gaps: f.n_gaps,
            n_missing: f.n_missing,
            warnings: f.warnings,
            models: f.models,
        }
    }
}

impl MlAxis {
    pub fn selected_model(&self) -> Option<&MlModel> {
        self.selected_kind.and_then(|k| self.models.iter().find(|m| m.kind == k))
    }
}

/// Which identification an axis' model comes from, of which kind, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodUsed {
    /// Null when neither gives a model.
    pub method: Option<Method>,
    pub kind: Option<Kind>,
    pub why: Why,
}

impl AxisAnalysis {
    /// The model this axis' identification gives (any kind, white floor included) and the
    /// method it comes from ([`MethodUsed`]): what the log filter takes.
    pub fn model_used(&self) -> Option<(Method, AxisModel)> {
        match self.method_used.method? {
            Method::Psd => self.fit.selected_model().map(|m| (Method::Psd, m)),
            Method::Ml => self.ml.as_ref()?.selected_model().map(|m| (Method::Ml, m.axis_model())),
        }
    }
}

/// Why a PSD fit's first-order β is not determined (None: determined), on a grid of interval
/// `dt`: the one rule that decides whether the paper's method gives an axis' model.
pub fn psd_undetermined(g: &Gm1Fit, dt: f64) -> Option<String> {
    if !g.stats.converged {
        return Some("the first-order fit did not converge".into());
    }
    if !(g.sigma_m.is_finite() && g.sigma_m > 0.0 && g.beta_per_s.is_finite() && g.beta_per_s > 0.0) {
        return Some(format!("the first-order fit is degenerate (σ = {}, β = {})", g.sigma_m, g.beta_per_s));
    }
    if g.beta_per_s > 0.5 * std::f64::consts::PI / dt {
        return Some(format!("β = {} is near the Nyquist frequency: no correlated error resolved", units::rate(g.beta_per_s, "/s")));
    }
    if !g.plateau_seen {
        return Some(format!("β = {} rests on the segment length (the flat part of the spectrum below it is hardly seen): not identified", units::rate(g.beta_per_s, "/s")));
    }
    if g.beta_at_bound {
        return Some(format!("β is held at a bound of the band the spectrum covers ({}): not identified", units::rate(g.beta_per_s, "/s")));
    }
    if !(g.beta_per_s_se / g.beta_per_s < 0.5) {
        return Some(format!("β's standard error is {:.0} % of β: not determined", 100.0 * g.beta_per_s_se / g.beta_per_s));
    }
    None
}

/// Why the ML fit gives no determined model (None: it does): none selected, none with σ and
/// τ_e determined, or the selected one is not ([`ml_model_undetermined`]).
fn ml_undetermined(f: &MlAxis) -> Option<String> {
    let Some(m) = f.selected_model() else { return Some("ML selected no model".into()) };
    if f.warnings.iter().any(|w| w.code == WarningCode::NoDeterminedModel) {
        return Some("no ML model has σ and τ_e determined".into());
    }
    ml_model_undetermined(m)
}

/// Why one ML model is not determined (None: it is): it did not converge, lies at the search's
/// limit, or σ or τ_e has no standard error below half its value.
pub fn ml_model_undetermined(m: &MlModel) -> Option<String> {
    let k = m.kind.code();
    if !m.converged || m.warnings.iter().any(|w| w.code == WarningCode::AtSearchLimit) {
        return Some(format!("the ML {k} fit did not converge or lies at the search's limit"));
    }
    if !(m.sigma_m_se < 0.5 * m.sigma_m && m.tau_e_s_se < 0.5 * m.tau_e_s) {
        return Some(format!("the ML {k} fit's σ or τ_e is not determined"));
    }
    None
}

/// The selected PSD model's kind, and its (σ, se) and (τ_e, se).
fn psd_selected(f: &SeriesFit) -> Option<(Kind, [(f64, f64); 2])> {
    let white = |w: bool, k: Kind, kw: Kind| if w { kw } else { k };
    match f.selected? {
        ModelKind::Gm1 => f.gm1.as_ref().map(|g| (white(g.with_white, Kind::Gm1, Kind::Gm1White), [(g.sigma_m, g.sigma_m_se), (g.tau_e_s, g.tau_e_s_se)])),
        ModelKind::Gm2 => f.gm2.as_ref().map(|g| (white(g.with_white, Kind::Gm2, Kind::Gm2White), [(g.sigma_m, g.sigma_m_se), (g.tau_e_s, g.tau_e_s_se)])),
    }
}

/// The method rule (module docs of [`MethodUsed`]): the PSD fit when its β is determined, else
/// ML when it selected a determined model, else none.
fn method_used(f: &SeriesFit, ml: Option<&MlAxis>, dt: f64) -> MethodUsed {
    let psd_why = match &f.gm1 {
        Some(g) => psd_undetermined(g, dt),
        None => Some("no first-order PSD fit".into()),
    };
    let Some(psd_why) = psd_why else {
        return MethodUsed {
            method: Some(Method::Psd),
            kind: psd_selected(f).map(|p| p.0),
            why: Why { code: MethodReason::PsdDetermined, message: "the PSD fit's β is determined (converged, inside its band, plateau seen, standard error below half of β): the paper's method is used".into() },
        };
    };
    let ml_why = ml.map_or(Some("ML was not run".into()), ml_undetermined);
    match ml_why {
        None => MethodUsed {
            method: Some(Method::Ml),
            kind: ml.and_then(|m| m.selected_kind),
            why: Why { code: MethodReason::MlWherePsdNot, message: format!("the PSD fit is not determined ({psd_why}); ML selected a model with σ and τ_e determined") },
        },
        Some(ml_why) => MethodUsed { method: None, kind: None, why: Why { code: MethodReason::NoneDetermined, message: format!("the PSD fit is not determined ({psd_why}), nor is ML ({ml_why})") } },
    }
}

/// A warning when the PSD and ML selected models' σ or τ_e differ by more than three combined
/// standard errors (quantities without a finite standard error on either side are not compared).
fn disagreement(f: &SeriesFit, ml: &MlAxis) -> Option<Warning> {
    let (pk, psd) = psd_selected(f)?;
    let m = ml.selected_model()?;
    let mlv = [(m.sigma_m, m.sigma_m_se), (m.tau_e_s, m.tau_e_s_se)];
    let quantities: [(&str, fn(f64) -> String); 2] = [("σ", units::length), ("τ_e", units::time)];
    let parts: Vec<String> = quantities
        .iter()
        .zip(psd.iter().zip(&mlv))
        .filter_map(|(&(name, q), (&(a, sa), &(b, sb)))| {
            let combined = (sa * sa + sb * sb).sqrt();
            (combined.is_finite() && (a - b).abs() > 3.0 * combined).then(|| {
                format!("{name} {} ± {} (PSD) against {} ± {} (ML): they differ by {}, {:.1} combined standard errors", q(a), q(sa), q(b), q(sb), q((a - b).abs()), (a - b).abs() / combined)
            })
        })
        .collect();
    (!parts.is_empty()).then(|| {
        Warning::new(WarningCode::PsdMlDisagree, format!("the PSD fit ({}) and the ML fit ({}) disagree beyond their errors: {}", pk.code(), m.kind.code(), parts.join("; ")))
    })
}

/// Velocity noise of one axis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VelocityNoise {
    pub spectrum: SpectrumFacts,
    #[serde(flatten)]
    pub flatness: Flatness,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analysis {
    pub summary: Summary,
    pub dt_s: Option<f64>,
    /// Per position axis present; an axis that could not be analysed is in `errors`.
    pub fits: BTreeMap<&'static str, AxisAnalysis>,
    pub velocity_noise: BTreeMap<&'static str, VelocityNoise>,
    pub errors: BTreeMap<&'static str, String>,
}

fn facts(p: &psd::Psd, off_grid: usize) -> SpectrumFacts {
    SpectrumFacts {
        convention: psd::CONVENTION,
        nperseg: p.nperseg,
        nperseg_limited_by: p.nperseg_limited_by,
        noverlap: p.noverlap,
        window: p.window,
        n_segments: p.n_segments,
        n_runs: p.n_runs,
        n_samples_used: p.n_samples_used,
        dof: p.dof,
        eps_r: p.eps_r,
        resolution_rad_s: p.resolution_rad_s,
        variance: p.variance,
        off_grid,
        bridged: p.bridged.clone(),
    }
}

/// The simulation beside the data that [`Simulation`] summarises: `model` (the
/// [`SeriesFit::selected_model`]) over as many samples as `grid` has, at the grid's interval `dt_s`, from
/// `seed`, with the data's gaps (NaN where `grid` is NaN, so that both autocorrelations see the
/// same pairs).
pub fn simulate_beside(model: AxisModel, grid: &[f64], dt_s: f64, seed: u64) -> Vec<f64> {
    let mut s = sim::series(model, dt_s, grid.len(), seed);
    for (v, d) in s.iter_mut().zip(grid) {
        if !d.is_finite() {
            *v = f64::NAN;
        }
    }
    s
}

/// The standard deviation (over n) of the samples present of records each about its own mean.
pub fn pooled_sd(records: &[&[f64]]) -> f64 {
    let (mut ss, mut n) = (0.0, 0usize);
    for x in records {
        let v: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
        let m = v.iter().sum::<f64>() / v.len() as f64;
        if !v.is_empty() {
            ss += v.iter().map(|x| (x - m).powi(2)).sum::<f64>();
        }
        n += v.len();
    }
    (ss / n as f64).sqrt()
}

/// The seed of the simulation beside record `r` of an ensemble (record 0: `seed` itself).
pub fn record_seed(seed: u64, r: usize) -> u64 {
    seed.wrapping_add((r as u64) << 32)
}

/// Analyses one position series on its grid (NaN = gap).
pub fn analyze_axis(x: &[f64], dt: f64, off_grid: usize, o: &AnalyzeOptions, seed: u64) -> Result<AxisAnalysis, String> {
    analyze_records(&[x], dt, off_grid, o, seed)
}

/// Analyses an ensemble of records of one position axis, each on its own grid of the same
/// interval (NaN = gap): one spectrum over the segments of every record, one fit, the
/// simulation beside each record (seeded by [`record_seed`]) and the autocorrelations pooled
/// over the records, maximum likelihood over the records each with its own mean
/// ([`ml::fit_ml_records`]).
/// One record is [`analyze_axis`].
pub fn analyze_records(records: &[&[f64]], dt: f64, off_grid: usize, o: &AnalyzeOptions, seed: u64) -> Result<AxisAnalysis, String> {
    o.validate()?;
    let mut p = psd::welch_records(records, dt, &o.psd).map_err(|e| e.to_string())?;
    let record_s = records.iter().map(|x| x.len()).sum::<usize>() as f64 * dt;
    let longest_s = records.iter().map(|x| x.len()).max().unwrap_or(0) as f64 * dt;
    let mut f = fit::fit_psd(&p, record_s, &o.fit);
    // With the automatic segment length, lengthen the segments while the fitted β sits below
    // twice the lowest frequency fitted (the flat part below β hardly seen, which makes β and σ
    // rest on the segment length and their standard errors optimistic) and at least four
    // segments remain.
    if o.psd.nperseg.is_none() && o.psd.n_segments.is_none() {
        for _ in 0..4 {
            let lo = f.bins.omega_rad_s.first().copied().unwrap_or(0.0);
            let Some(g) = f.gm1.as_ref() else { break };
            if g.beta_per_s >= 2.0 * lo {
                break;
            }
            let longer = psd::PsdOptions { nperseg: Some(p.nperseg * 2), ..o.psd.clone() };
            match psd::welch_records(records, dt, &longer) {
                Ok(q) if q.n_segments >= 4 => {
                    f = fit::fit_psd(&q, record_s, &o.fit);
                    p = psd::Psd { nperseg_limited_by: psd::SegmentLimit::LengthenedForFit, ..q };
                }
                _ => break,
            }
        }
    }
    // The segments see only what varies within them: a model that explains little of the whole
    // record's variance describes the fast part only.
    let var_total = pooled_sd(records).powi(2);
    let model_var = match f.selected {
        Some(ModelKind::Gm1) => f.gm1.as_ref().map(|g| g.sigma_m.powi(2) + g.white_m.powi(2)),
        Some(ModelKind::Gm2) => f.gm2.as_ref().map(|g| g.sigma_m.powi(2) + g.white_m.powi(2)),
        None => None,
    };
    if let Some(mv) = model_var {
        if mv < 0.5 * var_total {
            f.warnings.push(Warning::new(WarningCode::ModelExplainsLittle, format!(
                "the model's variance ({}) is {:.0} % of the record's ({}): most of the error varies more slowly than a segment ({}) and is not described; use longer segments or a longer record without gaps",
                units::rate(mv, "m²"),
                100.0 * mv / var_total,
                units::rate(var_total, "m²"),
                units::time(p.nperseg as f64 * dt)
            )));
        }
    }
    let mut curves = Curves::default();
    let nyq = std::f64::consts::PI / dt;
    let w0 = p.resolution_rad_s;
    curves.omega_rad_s = (0..80).map(|i| w0 * (nyq / w0).powf(i as f64 / 79.0)).collect();
    for r in &f.raw {
        let (c, lo, hi) = fit::curve(r, dt, &curves.omega_rad_s);
        if r.kind.model() == ModelKind::Gm2 {
            (curves.gm2, curves.gm2_low, curves.gm2_high) = (c, lo, hi);
        } else {
            (curves.gm1, curves.gm1_low, curves.gm1_high) = (c, lo, hi);
        }
    }
    let bode = match f.selected {
        Some(ModelKind::Gm2) => fit::bode(None, f.gm2.as_ref(), w0 / 10.0, nyq, 100),
        _ => fit::bode(f.gm1.as_ref(), None, w0 / 10.0, nyq, 100),
    };
    let simulation = f.selected_model().map(|m| {
        let s: Vec<Vec<f64>> = records.iter().enumerate().map(|(r, x)| simulate_beside(m, x, dt, record_seed(seed, r))).collect();
        let s: Vec<&[f64]> = s.iter().map(Vec::as_slice).collect();
        let tc = f.gm1.as_ref().map_or(100.0 * dt, |g| g.time_constant_s);
        let max_lag_s = (5.0 * tc).min(longest_s / 4.0);
        let ao = allan::AcfOptions { max_lag_s: Some(max_lag_s) };
        let (a, b) = (allan::acf_records(records, dt, &ao), allan::acf_records(&s, dt, &ao));
        let (lag, ad, asim) = match (a, b) {
            (Ok(a), Ok(b)) => (a.lag_s, a.acf, b.acf),
            _ => (vec![], vec![], vec![]),
        };
        // Thin to at most 400 lags for the output.
        let step = (lag.len() / 400).max(1);
        let thin = |v: &Vec<f64>| v.iter().step_by(step).copied().collect::<Vec<f64>>();
        Simulation {
            model: m.kind(),
            seed,
            lag_s: thin(&lag),
            acf_data: thin(&ad),
            acf_simulated: thin(&asim),
            sd_data: pooled_sd(records),
            sd_simulated: pooled_sd(&s),
        }
    });
    let ml = o.ml.then(|| {
        let psd_models = FitModels::from(&f);
        let starts = [psd_models.gm1, psd_models.gm2].into_iter().flatten().collect();
        MlAxis::from(ml::fit_ml_records(records, dt, &MlOptions { model: o.fit.model, white: o.fit.white, starts }))
    });
    if let Some(m) = ml.as_ref().and_then(|a| a.selected_model()) {
        curves.ml = fit::log_model(m.kind, &m.theta, dt, &curves.omega_rad_s).into_iter().map(f64::exp).collect();
    }
    if let Some(w) = ml.as_ref().and_then(|m| disagreement(&f, m)) {
        f.warnings.push(w);
    }
    let method_used = method_used(&f, ml.as_ref(), dt);
    Ok(AxisAnalysis { spectrum: facts(&p, off_grid), fit: f, curves, bode, simulation, ml, method_used })
}

/// The fits, velocity noise and errors of the axes of one log or of an ensemble of logs of one
/// interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Identification {
    /// Per position axis present; an axis that could not be analysed is in `errors`.
    pub fits: BTreeMap<&'static str, AxisAnalysis>,
    pub velocity_noise: BTreeMap<&'static str, VelocityNoise>,
    pub errors: BTreeMap<&'static str, String>,
}

/// Identifies every axis of the logs pooled ([`analyze_records`] over each log's grid of the
/// axis, [`crate::ensemble::axis_grids`]); what each receiver did qualifies every fit (a
/// warning of several logs is prefixed with its file).
pub fn identify(logs: &[Member], o: &AnalyzeOptions) -> Identification {
    let mut a = Identification { fits: BTreeMap::new(), velocity_noise: BTreeMap::new(), errors: BTreeMap::new() };
    let present = |axis: Axis| logs.iter().any(|l| l.series.column(axis).iter().any(|v| v.is_finite()));
    for (i, axis) in [Axis::North, Axis::East, Axis::Up].into_iter().enumerate() {
        if !present(axis) {
            continue;
        }
        let r = axis_grids(logs, axis).and_then(|g| analyze_records(&records(&g), g[0].dt_s, g.iter().map(|g| g.off_grid).sum(), o, o.seed.wrapping_add(i as u64)));
        match r {
            Ok(mut v) => {
                for l in logs {
                    v.fit.warnings.extend(l.summary.warnings.iter().map(|w| match logs {
                        [_] => w.clone(),
                        _ => Warning { message: format!("{}: {}", l.file, w.message), ..w.clone() },
                    }));
                }
                a.fits.insert(axis.name(), v);
            }
            Err(e) => {
                a.errors.insert(axis.name(), e);
            }
        }
    }
    for axis in [Axis::VelNorth, Axis::VelEast, Axis::VelUp] {
        let name = &axis.name()[4..];
        if !present(axis) {
            continue;
        }
        let r = axis_grids(logs, axis).and_then(|g| {
            let (x, dt) = (records(&g), g[0].dt_s);
            let p = psd::welch_records(&x, dt, &o.psd).map_err(|e| e.to_string())?;
            let bins = fit::bins_from_psd(&p, &o.fit.bins);
            let fl = fit::flatness(&bins, dt, pooled_sd(&x)).ok_or("too few frequency bins for the flatness test")?;
            Ok(VelocityNoise { spectrum: facts(&p, g.iter().map(|g| g.off_grid).sum()), flatness: fl })
        });
        match r {
            Ok(v) => {
                a.velocity_noise.insert(name, v);
            }
            Err(e) => {
                a.errors.insert(axis.name(), e);
            }
        }
    }
    a
}

/// Analyses a read log.
pub fn analyze_series(summary: Summary, s: &Series, o: &AnalyzeOptions) -> Analysis {
    let Identification { fits, velocity_noise, errors } = identify(&[Member { file: "", summary: &summary, series: s }], o);
    Analysis { dt_s: summary.interval_s, fits, velocity_noise, errors, summary }
}

/// Reads and analyses a whole log.
pub fn analyze(bytes: &[u8], o: &AnalyzeOptions) -> Analysis {
    let (summary, s) = crate::summarize_bytes(bytes, &o.log_options());
    analyze_series(summary, &s, o)
}

/// Options of [`fit_series`]: the PSD, the fit, and ML beside it (default true).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FitSeriesOptions {
    pub psd: PsdOptions,
    pub fit: FitOptions,
    pub ml: bool,
}

impl Default for FitSeriesOptions {
    fn default() -> Self {
        FitSeriesOptions { psd: PsdOptions::default(), fit: FitOptions::default(), ml: true }
    }
}

/// What `gpsnoise fit --json` prints and the wasm `fit` returns.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitReport {
    pub dt_s: f64,
    pub n_samples: usize,
    pub record_s: f64,
    pub spectrum: SpectrumFacts,
    pub fit: SeriesFit,
    pub curves: Curves,
    pub bode: Bode,
    pub ml: Option<MlAxis>,
    pub method_used: MethodUsed,
}

/// PSD and fits of one series (NaN = gap).
pub fn fit_series(x: &[f64], dt: f64, o: &FitSeriesOptions) -> Result<FitReport, String> {
    fit_records(&[x], dt, o)
}

/// PSD and fits of an ensemble of series of one interval ([`analyze_records`]); `n_samples`
/// and `record_s` are their sums.
pub fn fit_records(records: &[&[f64]], dt: f64, o: &FitSeriesOptions) -> Result<FitReport, String> {
    let ao = AnalyzeOptions { psd: o.psd.clone(), fit: o.fit.clone(), ml: o.ml, ..Default::default() };
    let a = analyze_records(records, dt, 0, &ao, 0)?;
    Ok(FitReport {
        dt_s: dt,
        n_samples: records.iter().map(|x| x.iter().filter(|v| v.is_finite()).count()).sum(),
        record_s: records.iter().map(|x| x.len()).sum::<usize>() as f64 * dt,
        spectrum: a.spectrum,
        fit: a.fit,
        curves: a.curves,
        bode: a.bode,
        ml: a.ml,
        method_used: a.method_used,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_simulation_beside_has_the_gaps_of_the_data() {
        let m = AxisModel::gm1(2.0, 0.05);
        let grid: Vec<f64> = (0..1000).map(|k| if (300..350).contains(&k) || k == 999 { f64::NAN } else { 1.0 }).collect();
        let s = simulate_beside(m, &grid, 0.5, 7);
        assert_eq!(s.len(), grid.len());
        assert!(s.iter().zip(&grid).all(|(v, d)| v.is_nan() == d.is_nan()));
        // Elsewhere the simulator's own draws at the grid's interval, gaps or not.
        let whole = sim::series(m, 0.5, grid.len(), 7);
        assert!(s.iter().zip(&whole).all(|(v, w)| v.is_nan() || v == w));
    }
}
