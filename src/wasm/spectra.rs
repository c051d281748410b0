//! Binding of gridding, spectra, Allan deviation, autocorrelation and the planner: `onGrid`,
//! `axisOnGrid`, `psd`, `allan`, `acf`, `spectraEnsemble`, `plan`, `planLog`, `planMonteCarlo`, `planFigure`. Columns come back as
//! `Float64Array`s; everything else is the object `gpsnoise … --json` prints.

use js_sys::{Float64Array, Object};
use wasm_bindgen::prelude::*;

use super::{options, set, to_js};
use crate::ensemble::Member;
use crate::series::Axis;
use crate::{allan, grid, plan, psd};

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &str = r#"
/** A column of a log: the CLI's --axis names. */
export type AxisName = "north" | "east" | "up" | "vel-north" | "vel-east" | "vel-up";
/** One axis on its regular grid: `values` every `dt_s` (its own interval), NaN at missing epochs. */
export interface AxisGrid { values: Float64Array; dt_s: number; off_grid: number }
/** Options of `psd`: give nperseg or n_segments (default: a power of two giving ≥ 8 segments). */
export interface PsdOptions {
  nperseg?: number; n_segments?: number;
  /** Fraction of nperseg, default 0.5 (noverlap = floor(overlap·nperseg)). */
  overlap?: number; noverlap?: number;
  window?: "hann" | "rect"; detrend?: "mean" | "linear" | "none";
  confidence?: number; bins_per_decade?: number;
  /** Bridge gaps of at most this many seconds of missing time by linear interpolation, within 1 % of a segment. */
  bridge_gaps_s?: number;
}
/** What set nperseg. */
export type SegmentLimit = "nperseg" | "n_segments" | "record" | "runs_between_gaps" | "lengthened_for_fit";
/** What bridging filled (present whenever bridge_gaps_s was given). */
export interface Bridged {
  limit_s: number; gaps: number; samples: number; samples_in_segments: number; max_gap_s: number;
  gaps_refused: number; max_segment_share: number; mean_segment_share: number; biased_above_rad_s: number;
  note: { code: "gaps_bridged"; message: string } | null;
}
/** A PSD: `psd` is S(ω), two-sided, per rad/s (x²·s); `psd_one_sided_per_hz` is scipy's P(f). */
export interface Psd {
  convention: string; dt_s: number; nperseg: number; noverlap: number; window: string; detrend: string;
  confidence: number; n_segments: number; n_runs: number; n_runs_used: number; n_samples: number;
  n_samples_used: number; n_samples_unused: number; n_gap_samples: number; dof: number;
  eps_r: number; eps_r_dof: number; resolution_rad_s: number; variance: number; integral: number;
  omega_rad_s: Float64Array; freq_hz: Float64Array; psd: Float64Array; psd_one_sided_per_hz: Float64Array;
  ci_low: Float64Array; ci_high: Float64Array; nperseg_limited_by: SegmentLimit; bridged?: Bridged;
  bins: { omega_rad_s: Float64Array; psd: Float64Array; ci_low: Float64Array; ci_high: Float64Array;
          dof: Float64Array; count: Float64Array; log_bias: Float64Array };
}
export interface AllanOptions { taus?: "octave" | "decade" | "all"; confidence?: number }
export interface Allan { convention: string; dt_s: number; confidence: number; tau_s: Float64Array; adev: Float64Array;
  ci_low: Float64Array; ci_high: Float64Array; n: Float64Array; edf: Float64Array; edf_rule: string }
export interface Acf { convention: string; dt_s: number; lag_s: Float64Array; acf: Float64Array; n: number; band95: number }
export interface PlanOptions { model?: "gm1" | "gm2"; beta_per_s?: number; time_constant_s?: number; zeta?: number;
  omega_n_rad_s?: number; a?: number; b?: number; eps_b?: number; eps_r?: number; at?: "largest" | "zero" | "peak";
  beta_accuracy?: number; dt_s?: number }
/** What `plan` returns without `beta_accuracy`: the PSD planner (eq. 4–6). */
export interface PsdPlan { model: ModelKind; at: "zero" | "peak"; at_asked: "largest" | "zero" | "peak"; omega_at_rad_s: number; sr_s2: number; eps_b: number;
  eps_r: number; W_rad_s: number; segment_s: number; n_segments: number; record_s: number }
/** What `plan` returns with `beta_accuracy`: the record for sd(β̂)/β, from the Cramér–Rao bound. */
export interface BetaPlan { model: ModelKind; beta_per_s: number; beta_accuracy: number; dt_s: number; bound: "cramer_rao";
  n_samples: number; record_s: number; record_s_continuous: number; record_time_constants: number }
export interface MonteCarloOptions { beta_per_s?: number; sigma_m?: number; dt_s?: number; record_s?: number; runs?: number; seed?: number }
/** sd(β̂)/β over the runs (95 % interval) beside the bound; `failed` runs gave no β. */
export interface MonteCarlo { runs: number; failed: number; beta_mean_per_s: number; rel_sd: number; rel_sd_ci_low: number;
  rel_sd_ci_high: number; bound_rel_sd: number; estimator: string }
export interface FigureOptions { eps_r?: number; at?: "largest" | "zero" | "peak"; a?: number; b?: number; omega_n_rad_s?: number }
/** The paper's Fig. 1 (a)–(d): SR against the time constant, record against ε_b per time constant,
 *  SR against ζ, record against ε_b per ζ. */
export interface PlanFigure {
  a: { time_constant_s: number[]; sr_zero_s2: number[]; sr_peak_s2: number[] };
  b: { eps_b: number[]; eps_r: number; at: "largest" | "zero" | "peak"; curves: { time_constant_s: number; record_s: number[] }[] };
  c: { zeta: number[]; omega_n_rad_s: number; a: number; b: number; sr_zero_s2: number[]; sr_peak_s2: number[] };
  d: { eps_b: number[]; eps_r: number; at: "largest" | "zero" | "peak"; omega_n_rad_s: number; curves: { zeta: number; record_s: number[] }[] };
}
/** Options of `planLog`: β by hand (default: the record's first-order fit), ε_b 0.01, ε_r 0.2, accuracy 0.1. */
export interface LogPlanOptions { beta_per_s?: number; eps_b?: number; eps_r?: number; at?: "largest" | "zero" | "peak";
  beta_accuracy?: number; psd?: PsdOptions; fit?: FitOptions }
/** What `planLog` returns: what a recorded axis gives the planners and what more it needs. */
export interface LogPlan { dt_s: number; n_present: number; n_runs: number; longest_run_s: number; present_s: number;
  beta_per_s: number; beta_per_s_se: number | null; beta_source: "given" | "fitted" | "fitted_undetermined";
  psd: PsdPlan; segment_samples: number; n_segments_log: number;
  per_record: { n_present: number; n_runs: number; n_segments: number }[]; eps_r_log: number | null; more_gap_free_s: number;
  beta_rel_sd_bound: number; beta: BetaPlan; beta_more_s: number }
"#;

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// Serialises `v` (whose columns the caller has taken out, so that they are not first made
/// into JS arrays), then sets the columns as `Float64Array`s (also inside `nested`).
fn columnar<T: serde::Serialize>(v: &T, cols: &[(&str, &[f64])], nested: Option<(&str, &[(&str, &[f64])])>) -> Result<JsValue, JsError> {
    let o: Object = to_js(v)?.unchecked_into();
    for (k, c) in cols {
        set(&o, k, &Float64Array::from(*c).into());
    }
    if let Some((name, cols)) = nested {
        let inner: Object = js_sys::Reflect::get(&o, &JsValue::from_str(name)).map_err(|_| JsError::new("missing field"))?.unchecked_into();
        for (k, c) in cols {
            set(&inner, k, &Float64Array::from(*c).into());
        }
    }
    Ok(o.into())
}

/// Places samples taken at `t_s` on the grid t₀ + kΔt, NaN where none falls (gaps).
#[wasm_bindgen(js_name = onGrid)]
pub fn on_grid(t_s: &[f64], x: &[f64], dt_s: f64) -> Result<Float64Array, JsError> {
    let (g, _) = grid::on_grid(t_s, x, dt_s).map_err(err)?;
    Ok(Float64Array::from(g.as_slice()))
}

/// One column of a read log (`values` at the times `t_s`, as in `LogReader`'s series) on the
/// regular grid of its own interval, given the log's nominal interval (`summary.interval_s`):
/// the grid every `gpsnoise` command analyses (an axis sampled more slowly than the log, as 1 Hz
/// heights in a 10 Hz log, gets its own interval; a time line a date jump stretched is an
/// error). `axis` names the column in messages.
#[wasm_bindgen(js_name = axisOnGrid, unchecked_return_type = "AxisGrid")]
pub fn axis_on_grid(t_s: &[f64], values: &[f64], interval_s: Option<f64>, #[wasm_bindgen(unchecked_param_type = "AxisName")] axis: &str) -> Result<JsValue, JsError> {
    let axis = Axis::parse(axis).ok_or_else(|| JsError::new(&format!("unknown axis {axis:?}: one of {}", Axis::ALL.map(Axis::name).join(", "))))?;
    let mut g = grid::column_on_grid(interval_s, t_s, values, axis).map_err(err)?;
    let values = std::mem::take(&mut g.values);
    columnar(&g, &[("values", &values)], None)
}

/// Welch/Bartlett PSD of a series sampled every `dt_s` (NaN = gap): the object of
/// `gpsnoise psd --json`.
#[wasm_bindgen(unchecked_return_type = "Psd")]
pub fn psd(series: &[f64], dt_s: f64, #[wasm_bindgen(unchecked_optional_param_type = "PsdOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: psd::PsdOptions = options(options_js)?;
    psd_js(psd::welch(series, dt_s, &o).map_err(err)?)
}

/// A PSD with its columns as `Float64Array`s.
fn psd_js(mut p: psd::Psd) -> Result<JsValue, JsError> {
    let t = std::mem::take;
    let (om, f, s, s1, lo, hi) = (t(&mut p.omega_rad_s), t(&mut p.freq_hz), t(&mut p.psd), t(&mut p.psd_one_sided_per_hz), t(&mut p.ci_low), t(&mut p.ci_high));
    let b = std::mem::take(&mut p.bins);
    let count: Vec<f64> = b.count.iter().map(|&c| c as f64).collect();
    columnar(
        &p,
        &[("omega_rad_s", &om), ("freq_hz", &f), ("psd", &s), ("psd_one_sided_per_hz", &s1), ("ci_low", &lo), ("ci_high", &hi)],
        Some((
            "bins",
            &[
                ("omega_rad_s", &b.omega_rad_s),
                ("psd", &b.psd),
                ("ci_low", &b.ci_low),
                ("ci_high", &b.ci_high),
                ("dof", &b.dof),
                ("count", &count),
                ("log_bias", &b.log_bias),
            ],
        )),
    )
}

/// Overlapping Allan deviation (series as rate data; NaN = gap).
#[wasm_bindgen(unchecked_return_type = "Allan")]
pub fn allan(series: &[f64], dt_s: f64, #[wasm_bindgen(unchecked_optional_param_type = "AllanOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: allan::AllanOptions = options(options_js)?;
    allan_js(allan::allan(series, dt_s, &o).map_err(err)?)
}

fn allan_js(mut a: allan::Allan) -> Result<JsValue, JsError> {
    let t = std::mem::take;
    let (tau, ad, lo, hi, edf) = (t(&mut a.tau_s), t(&mut a.adev), t(&mut a.ci_low), t(&mut a.ci_high), t(&mut a.edf));
    let n = std::mem::take(&mut a.n);
    let n: Vec<f64> = n.iter().map(|&c| c as f64).collect();
    columnar(&a, &[("tau_s", &tau), ("adev", &ad), ("ci_low", &lo), ("ci_high", &hi), ("n", &n), ("edf", &edf)], None)
}

/// Biased autocorrelation (NaN = gap).
#[wasm_bindgen(unchecked_return_type = "Acf")]
pub fn acf(series: &[f64], dt_s: f64, #[wasm_bindgen(unchecked_optional_param_type = "{ max_lag_s?: number }")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: allan::AcfOptions = options(options_js)?;
    acf_js(allan::acf(series, dt_s, &o).map_err(err)?)
}

fn acf_js(mut a: allan::Acf) -> Result<JsValue, JsError> {
    let (lag, r) = (std::mem::take(&mut a.lag_s), std::mem::take(&mut a.acf));
    columnar(&a, &[("lag_s", &lag), ("acf", &r)], None)
}

/// One estimate of `spectraEnsemble`.
enum Estimate {
    Psd(Box<psd::Psd>),
    Allan(allan::Allan),
    Acf(allan::Acf),
}

/// How `spectraEnsemble` estimates from the logs' records at their interval.
type Estimator = Box<dyn Fn(&[&[f64]], f64) -> Result<Estimate, String>>;

/// Several logs of one receiver pooled (issue 13): `kind` ("psd", "allan" or "acf") of each of
/// `axes`, with every log's segments (runs, lags) in one estimate, never straddling two logs, as
/// `gpsnoise psd|allan LOG1 LOG2 …` (`logs` the files' bytes, `names` theirs, for messages;
/// `read_js` the reading options). Each axis' result is that of `psd`/`allan`/`acf`, or
/// `{error}` (e.g. an axis sampled at different intervals in different logs).
#[wasm_bindgen(js_name = spectraEnsemble, unchecked_return_type = "Record<string, Psd | Allan | Acf | { error: string }>")]
pub fn spectra_ensemble(
    #[wasm_bindgen(unchecked_param_type = "Uint8Array[]")] logs: js_sys::Array,
    #[wasm_bindgen(unchecked_param_type = "string[]")] names: js_sys::Array,
    #[wasm_bindgen(unchecked_param_type = "LogOptions | undefined")] read_js: JsValue,
    #[wasm_bindgen(unchecked_param_type = "\"psd\" | \"allan\" | \"acf\"")] kind: &str,
    #[wasm_bindgen(unchecked_param_type = "AxisName[]")] axes: js_sys::Array,
    #[wasm_bindgen(unchecked_optional_param_type = "PsdOptions | AllanOptions | { max_lag_s?: number }")] options_js: JsValue,
) -> Result<JsValue, JsError> {
    let read: crate::LogOptions = options(read_js)?;
    read.validate().map_err(|e| JsError::new(&e))?;
    let logs = super::identify::read_logs(&logs, &names, &read)?;
    let members: Vec<Member> = logs.iter().map(|(file, summary, series)| Member { file, summary, series }).collect();
    let estimate: Estimator = match kind {
        "psd" => {
            let o: psd::PsdOptions = options(options_js)?;
            Box::new(move |r, dt| psd::welch_records(r, dt, &o).map(|p| Estimate::Psd(Box::new(p))).map_err(|e| e.to_string()))
        }
        "allan" => {
            let o: allan::AllanOptions = options(options_js)?;
            Box::new(move |r, dt| allan::allan_records(r, dt, &o).map(Estimate::Allan).map_err(|e| e.to_string()))
        }
        "acf" => {
            let o: allan::AcfOptions = options(options_js)?;
            Box::new(move |r, dt| allan::acf_records(r, dt, &o).map(Estimate::Acf).map_err(|e| e.to_string()))
        }
        _ => return Err(JsError::new(&format!("unknown kind {kind:?}: psd, allan or acf"))),
    };
    crate::ensemble::common_interval(&members).map_err(|e| JsError::new(&e))?;
    let out = Object::new();
    for name in axes.iter() {
        let name = name.as_string().ok_or_else(|| JsError::new("spectraEnsemble: every axis must be a string"))?;
        let axis = Axis::parse(&name).ok_or_else(|| JsError::new(&format!("unknown axis {name:?}")))?;
        let value = match crate::ensemble::axis_grids(&members, axis).and_then(|g| estimate(&crate::ensemble::records(&g), g[0].dt_s)) {
            Ok(Estimate::Psd(p)) => psd_js(*p)?,
            Ok(Estimate::Allan(a)) => allan_js(a)?,
            Ok(Estimate::Acf(a)) => acf_js(a)?,
            Err(e) => {
                let o = Object::new();
                set(&o, "error", &JsValue::from_str(&e));
                o.into()
            }
        };
        set(&out, &name, &value);
    }
    Ok(out.into())
}

/// The PSD planner (eq. 4–6) or, with `beta_accuracy`, the β planner: the object of
/// `gpsnoise plan --json`.
#[wasm_bindgen(unchecked_return_type = "PsdPlan | BetaPlan")]
pub fn plan(#[wasm_bindgen(unchecked_param_type = "PlanOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: plan::PlanOptions = options(options_js)?;
    to_js(&plan::plan(&o).map_err(|e| JsError::new(&e))?)
}

/// The planners applied to a recorded axis on its grid (NaN = gap): the object of
/// `gpsnoise plan FILE --json` (what the record gives, what more it needs).
#[wasm_bindgen(js_name = planLog, unchecked_return_type = "LogPlan")]
pub fn plan_log(series: &[f64], dt_s: f64, #[wasm_bindgen(unchecked_optional_param_type = "LogPlanOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: plan::LogPlanOptions = options(options_js)?;
    to_js(&plan::log_plan(series, dt_s, &o).map_err(|e| JsError::new(&e))?)
}

/// Monte Carlo check of the β planner: `{beta_per_s, sigma_m, dt_s, record_s, runs, seed}`.
#[wasm_bindgen(js_name = planMonteCarlo, unchecked_return_type = "MonteCarlo")]
pub fn plan_monte_carlo(#[wasm_bindgen(unchecked_optional_param_type = "MonteCarloOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: plan::MonteCarloOptions = options(options_js)?;
    to_js(&plan::monte_carlo_beta(&o).map_err(|e| JsError::new(&e))?)
}

/// The curves of the paper's Fig. 1 (a)–(d) from the formulas.
#[wasm_bindgen(js_name = planFigure, unchecked_return_type = "PlanFigure")]
pub fn plan_figure(#[wasm_bindgen(unchecked_optional_param_type = "FigureOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: plan::FigureOptions = options(options_js)?;
    to_js(&plan::figure(&o))
}
