//! Binding of identification: `analyze`, `analyzeEnsemble`, `rateGroups`, `fit`, `fitMl`, `simulateModel`, `simulateBeside`, `table2`.
//! The results are the objects `gpsnoise analyze --json` and `gpsnoise fit --json` print (their
//! columns are short: bins, curves, Bode, thinned autocorrelations); simulated series are
//! `Float64Array`s.

use js_sys::{Float64Array, Object};
use wasm_bindgen::prelude::*;

use super::{from_json, options, set, to_js};
use crate::analyze::{self, AnalyzeOptions, FitSeriesOptions};
use crate::ensemble::Member;
use crate::model::{AxisModel, FitModels, TABLE2};
use crate::sim;

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &str = r#"
/** Options of `analyze`: reading, PSD (see PsdOptions) and fit options, and the simulations' seed. */
export interface AnalyzeOptions {
  reference?: { lat_deg: number; lon_deg: number; height_m: number }; ignore_checksums?: boolean; include_estimated?: boolean;
  from?: number | string; to?: number | string; psd?: PsdOptions; fit?: FitOptions; seed?: number; ml?: boolean;
}
export interface FitOptions { model?: "gm1" | "gm2" | "auto"; white?: boolean | null;
  bins?: { bins_per_decade?: number; k_min?: number; omega_max_rad_s?: number | null }; dt_model_s?: number | null }
/** An axis error model: first order {sigma_m, beta_per_s} or second order {a, b, zeta, omega_n_rad_s}, each with white_m. */
export type AxisModel = { sigma_m: number; beta_per_s: number; white_m?: number }
  | { a: number; b: number; zeta: number; omega_n_rad_s: number; white_m?: number };
export interface Gm1 { sigma_m: number; beta_per_s: number }
/** The paper's Table 2 per axis, and the velocity noise paired with it (m/s). */
export interface Table2 { north: Gm1; east: Gm1; up: Gm1; vel_sigma_mps: number }
/** What `simulateBeside` reads of one axis' fit: `analyze(…).fits[axis]` as it is (other fields ignored). */
export interface AxisFit {
  selected: "gm1" | "gm2" | null;
  gm1?: { sigma_m: number; beta_per_s: number; white_m?: number } | null;
  gm2?: { a: number; b: number; zeta: number; omega_n_rad_s: number; white_m?: number } | null;
}
/** The spectrum a fit was made on (the `psd` facts without its columns). */
export interface SpectrumFacts { convention: string; nperseg: number; noverlap: number; window: "hann" | "rect";
  n_segments: number; n_runs: number; n_samples_used: number; dof: number; eps_r: number; resolution_rad_s: number;
  variance: number; off_grid: number; nperseg_limited_by: SegmentLimit;
  /** What bridging filled: absent unless `psd.bridge_gaps_s` was given. */
  bridged?: Bridged }
export interface FitStats { chi2: number; n_bins: number; n_params: number; aicc: number; converged: boolean }
/** A fitted first-order model; `_se` standard errors (NaN when not determined). */
export interface Gm1Fit { sigma_m: number; beta_per_s: number; sigma_m_se: number; beta_per_s_se: number;
  white_m: number; white_m_se: number; with_white: boolean; beta_at_bound: boolean; plateau_seen: boolean;
  time_constant_s: number; psd_numerator: number; psd_beta_sq: number; tf_gain: number;
  /** Correlation time: where the autocorrelation falls to 1/e (1/β), with its standard error. */
  tau_e_s: number; tau_e_s_se: number;
  discrete: { dt_s: number; psi: number; gain_m: number; paper_eq12_gain: number }; stats: FitStats }
/** A fitted second-order model (b s + a)/(s² + 2ζω_n s + ω_n²); `poles_rad_s` null when complex. */
export interface Gm2Fit { a: number; b: number; zeta: number; omega_n_rad_s: number; a_se: number; b_se: number;
  zeta_se: number; omega_n_rad_s_se: number; white_m: number; white_m_se: number; with_white: boolean;
  poles_rad_s: [number, number] | null; sigma_m: number; sigma_m_se: number; tau_e_s: number; tau_e_s_se: number;
  psd_coefficients: [number, number, number, number]; tf_coefficients: [number, number, number, number]; stats: FitStats }
/** Both fits of one series, the selection (AICc) and why a fit cannot be trusted. */
export interface SeriesFit { gm1: Gm1Fit | null; gm2: Gm2Fit | null; selected: ModelKind | null; warnings: Warning[];
  bins: { omega_rad_s: number[]; y: number[]; s: number[]; dof: number[] }; record_s: number;
  beta_rel_sd_bound: number | null }
export interface FitCurves { omega_rad_s: number[]; gm1: number[]; gm1_low: number[]; gm1_high: number[];
  gm2: number[]; gm2_low: number[]; gm2_high: number[];
  /** The ML fit's selected model on the same ω (empty without one). */
  ml: number[] }
/** The kind of a model with its white-floor choice. */
export type MlKind = "gm1" | "gm1_white" | "gm2" | "gm2_white";
/** One model fitted by exact maximum likelihood (docs/ml.md); `_se` from the observed information. */
export type MlModel = { kind: MlKind; sigma_m: number; sigma_m_se: number; white_m: number; white_m_se: number;
  tau_e_s: number; tau_e_s_se: number; mean_m: number; mean_m_se: number; log_likelihood: number; aicc: number;
  n_params: number; n_used: number; n_gaps: number;
  cramer_rao: { sigma_m_sd: number; tau_e_s_sd: number; tau_e_rel_sd: number; tau_e_rel_sd_ar1: number };
  converged: boolean; evaluations: number; warnings: Warning[] }
  & ({ beta_per_s: number; beta_per_s_se: number }
    | { a: number; a_se: number; b: number; b_se: number; zeta: number; zeta_se: number; omega_n_rad_s: number;
        omega_n_rad_s_se: number; poles_rad_s: [number, number] | null; poles_rad_s_se: [number, number] | null });
/** The ML fits of one axis, named as the PSD fit's (per order the variant AICc prefers), all four in `models`. */
export interface MlAxis { gm1: MlModel | null; gm2: MlModel | null; selected: ModelKind | null; selected_kind: MlKind | null;
  warnings: Warning[]; dt_s: number; n_used: number; n_gaps: number; n_missing: number; models: MlModel[] }
/** Which identification an axis' model comes from, of which kind, and why (the one rule: docs/ml.md). */
export interface MethodUsed { method: "psd" | "ml" | null; kind: MlKind | null;
  why: { code: "psd_determined" | "ml_where_psd_not" | "none_determined"; message: string } }
export interface Bode { omega_rad_s: number[]; magnitude_db: number[]; phase_deg: number[] }
/** The object `gpsnoise fit --json` prints. */
export interface FitReport { dt_s: number; n_samples: number; record_s: number; spectrum: SpectrumFacts; fit: SeriesFit;
  curves: FitCurves; bode: Bode; ml: MlAxis | null; method_used: MethodUsed }
/** One axis of `analyze`: its fits, curves, Bode and the seeded simulation of the selected model. */
export interface AxisAnalysis extends SeriesFit { spectrum: SpectrumFacts; curves: FitCurves; bode: Bode;
  simulation: { model: ModelKind; seed: number; lag_s: number[]; acf_data: number[]; acf_simulated: number[];
    sd_data: number; sd_simulated: number } | null;
  /** Maximum likelihood on the same grid (null when `ml` is off). */
  ml: MlAxis | null; method_used: MethodUsed }
/** Is a velocity axis white (flat spectrum)? Its slope, level and σ. */
export interface VelocityNoise { spectrum: SpectrumFacts; slope_db_per_decade: number; slope_db_per_decade_se: number;
  flat: boolean; level: number; sigma_from_level: number; sigma: number; n_bins: number }
/** The object `gpsnoise analyze --json` prints; `errors` says why an axis is missing. */
export interface Analysis { summary: Summary; dt_s: number | null;
  fits: { north?: AxisAnalysis; east?: AxisAnalysis; up?: AxisAnalysis };
  velocity_noise: { north?: VelocityNoise; east?: VelocityNoise; up?: VelocityNoise };
  errors: Record<string, string> }
/** A log's spectrum against the pool of the logs that do not stand out (χ² of its log bins, 1 % level). */
export interface Homogeneity { chi2: number; dof: number; p_value: number; stands_out: boolean }
/** A session's mean on one axis in the frame of the first log's reference, its standard error (n_eff = T/2τ_e) and,
 *  for a first-order model about its own mean, E[s²]/σ² − 1. */
export interface SessionMean { offset_m: number; se_m: number; n_eff: number; sigma2_bias?: number }
export interface PerLog { file: string; summary: Summary; n_segments: Record<string, number>;
  homogeneity: Record<string, Homogeneity>; mean?: Record<string, SessionMean> }
export interface AxisAgreement { model: ModelKind; sigma_m: number; tau_e_s: number; mean_m: number; chi2: number;
  dof: number; p_value: number; agree: boolean }
export interface MeanAgreement { frame: { lat_deg: number; lon_deg: number; height_m: number };
  axes: Record<string, AxisAgreement>; agree: boolean; own_means: boolean;
  common_reference?: { lat_deg: number; lon_deg: number; height_m: number } }
/** The `ensemble` block of a pooled result (issue 13). */
export interface Ensemble { logs: number; dt_s: number | null; per_log: PerLog[]; n_segments: Record<string, number>;
  level: number; mean_agreement?: MeanAgreement; warnings: Warning[] }
/** The object `gpsnoise analyze LOG1 LOG2 … --json` prints: the ensemble's fits and its `ensemble` block. */
export interface EnsembleAnalysis { dt_s: number | null;
  fits: { north?: AxisAnalysis; east?: AxisAnalysis; up?: AxisAnalysis };
  velocity_noise: { north?: VelocityNoise; east?: VelocityNoise; up?: VelocityNoise };
  errors: Record<string, string>; ensemble: Ensemble }
"#;

/// Summary, spectra and fits of every axis of a log: the object of `gpsnoise analyze --json`.
#[wasm_bindgen(unchecked_return_type = "Analysis")]
pub fn analyze(bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "AnalyzeOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: AnalyzeOptions = options(options_js)?;
    o.validate().map_err(|e| JsError::new(&e))?;
    to_js(&analyze::analyze(bytes, &o))
}

/// Several logs of one receiver pooled (issue 13): the object of `gpsnoise analyze LOG1 LOG2 …
/// --json`. `logs` are the files' bytes, `names` their names (for messages; as many as logs).
/// Logs at different sampling intervals are refused: the error names each log's rate.
#[wasm_bindgen(js_name = analyzeEnsemble, unchecked_return_type = "EnsembleAnalysis")]
pub fn analyze_ensemble(
    #[wasm_bindgen(unchecked_param_type = "Uint8Array[]")] logs: js_sys::Array,
    #[wasm_bindgen(unchecked_param_type = "string[]")] names: js_sys::Array,
    #[wasm_bindgen(unchecked_optional_param_type = "AnalyzeOptions")] options_js: JsValue,
) -> Result<JsValue, JsError> {
    let o: AnalyzeOptions = options(options_js)?;
    let read = read_logs(&logs, &names, &o.log_options())?;
    let members: Vec<Member> = read.iter().map(|(file, summary, series)| Member { file, summary, series }).collect();
    to_js(&crate::ensemble::analyze_logs(&members, &o).map_err(|e| JsError::new(&e))?)
}

/// The logs of an ensemble read: `(name, summary, series)` of each of `logs` (bytes) with its name.
pub(super) fn read_logs(logs: &js_sys::Array, names: &js_sys::Array, o: &crate::LogOptions) -> Result<Vec<(String, crate::series::Summary, crate::series::Series)>, JsError> {
    if logs.length() != names.length() || logs.length() == 0 {
        return Err(JsError::new("an ensemble wants one name per log, and at least one log"));
    }
    logs.iter()
        .zip(names.iter())
        .map(|(bytes, name)| {
            let bytes = bytes.dyn_into::<js_sys::Uint8Array>().map_err(|_| JsError::new("every log must be a Uint8Array"))?.to_vec();
            let name = name.as_string().ok_or_else(|| JsError::new("every name must be a string"))?;
            let (summary, series) = crate::summarize_bytes(&bytes, o);
            Ok((name, summary, series))
        })
        .collect()
}

/// Several logs grouped by sampling interval (`intervals_s`: each log's summary `interval_s`,
/// null without one): the groups of log indices that may be pooled, in the order of their first
/// logs ([`crate::ensemble::rate_groups`]).
#[wasm_bindgen(js_name = rateGroups, unchecked_return_type = "number[][]")]
pub fn rate_groups(#[wasm_bindgen(unchecked_param_type = "(number | null)[]")] intervals_s: js_sys::Array) -> Result<JsValue, JsError> {
    let dt: Vec<Option<f64>> = intervals_s.iter().map(|v| v.as_f64()).collect();
    to_js(&crate::ensemble::rate_groups(&dt))
}

/// PSD and model fits of one series sampled every `dt_s` (NaN = gap): the object of
/// `gpsnoise fit --json`. Options: `{psd: PsdOptions, fit: FitOptions}`.
#[wasm_bindgen(unchecked_return_type = "FitReport")]
pub fn fit(series: &[f64], dt_s: f64, #[wasm_bindgen(unchecked_optional_param_type = "{ psd?: PsdOptions; fit?: FitOptions }")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: FitSeriesOptions = options(options_js)?;
    to_js(&analyze::fit_series(series, dt_s, &o).map_err(|e| JsError::new(&e))?)
}

/// Exact maximum likelihood of one series sampled every `dt_s` (NaN = gap): `ml::fit_ml`'s
/// result (all four models unless the options narrow them: `{model, white, starts}`), the fit
/// `analyze` makes on every axis (`fits[axis].ml` holds it by order).
#[wasm_bindgen(js_name = fitMl)]
pub fn fit_ml(series: &[f64], dt_s: f64, #[wasm_bindgen(unchecked_param_type = "{ model?: \"gm1\" | \"gm2\" | \"auto\"; white?: boolean | null; starts?: AxisModel[] } | undefined")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: crate::ml::MlOptions = options(options_js)?;
    o.validate().map_err(|e| JsError::new(&e))?;
    to_js(&crate::ml::fit_ml(series, dt_s, &o))
}

/// The paper's Table 2: `{north, east, up: {sigma_m, beta_per_s}, vel_sigma_mps}`, the models the
/// simulator's defaults and the log filter's fallback use.
#[wasm_bindgen(unchecked_return_type = "Table2")]
pub fn table2() -> Result<JsValue, JsError> {
    to_js(&TABLE2)
}

/// `n` samples of an error model at step `dt_s` from `seed` (the identified model's
/// simulation beside the data).
#[wasm_bindgen(js_name = simulateModel)]
pub fn simulate_model(#[wasm_bindgen(unchecked_param_type = "AxisModel")] model_js: JsValue, dt_s: f64, n: usize, seed: u64) -> Result<Float64Array, JsError> {
    let m: AxisModel = from_json(model_js, "model")?;
    check_simulation(m, dt_s, n)?;
    Ok(Float64Array::from(sim::series(m, dt_s, n, seed).as_slice()))
}

fn check_simulation(m: AxisModel, dt_s: f64, n: usize) -> Result<(), JsError> {
    m.validate().map_err(|e| JsError::new(&e))?;
    if !(dt_s.is_finite() && dt_s > 0.0) || n as f64 > sim::MAX_EPOCHS {
        return Err(JsError::new("dt_s must be positive and n at most 1e7"));
    }
    Ok(())
}

/// The simulation beside the data of one axis: the model `analyze` selected for it (`fit` is
/// `analyze(…).fits[axis]`; the core's selection reads its `selected`, `gm1`, `gm2`) over as
/// many samples as `grid` has (the axis from `axisOnGrid`), every `dt_s` (its `dt_s`), from
/// `seed` (the analysis' own is `fits[axis].simulation.seed`), NaN where the grid is NaN:
/// `{model, values}`, or null when no model was selected.
#[wasm_bindgen(js_name = simulateBeside, unchecked_return_type = "{ model: \"gm1\" | \"gm2\"; values: Float64Array } | null")]
pub fn simulate_beside(#[wasm_bindgen(unchecked_param_type = "AxisFit")] fit_js: JsValue, grid: &[f64], dt_s: f64, seed: u64) -> Result<JsValue, JsError> {
    let f: FitModels = from_json(fit_js, "fit")?;
    let Some(m) = f.selected_model() else { return Ok(JsValue::NULL) };
    check_simulation(m, dt_s, grid.len())?;
    let o = Object::new();
    set(&o, "model", &JsValue::from_str(m.kind().code()));
    set(&o, "values", &Float64Array::from(analyze::simulate_beside(m, grid, dt_s, seed).as_slice()).into());
    Ok(o.into())
}
