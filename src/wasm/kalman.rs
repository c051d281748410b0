//! Binding of the Kalman filters (issue 5): `kalman`, `paperSim` and `filterLog`. Thin: all
//! logic is in `crate::kalman`.

#[allow(unused_imports)]
use super::{from_json, options, set, to_js};

use js_sys::{Array, Float64Array, Object};
use serde::Deserialize;
use wasm_bindgen::prelude::*;

use crate::kalman::{self, log, paper, AxisModel, Column, Columns, Method, Prior, Setup, DEFAULT_EPS};

#[wasm_bindgen(typescript_custom_section)]
const TS_KALMAN: &str = r#"
/** The one-axis model of the paper's section 4 (units: dt_s s, q m²/s⁵ jerk PSD, d m²/s²
 *  velocity noise variance, v m² Gauss-Markov driving noise variance, psi = e^{−βΔt}), with the
 *  prior of p, v, a (default x0 = 0, p0 = [1, 0.01, 0.0001]) and the augmented filter's ε (m²,
 *  default 1e-9). */
export interface KalmanParams { dt_s: number; q: number; d: number; v: number; psi: number;
  x0?: [number, number, number]; p0?: [number, number, number]; eps?: number }
export type KalmanMethod = "hybrid" | "bryson-henrikson" | "augmented" | "naive" | "hybrid-printed";
export type KalmanColumn = "p" | "v" | "a" | "var_p" | "var_v" | "var_a";
/** Filtered estimates per step and the diagonal of their covariance (a column not asked for is empty). */
export interface KalmanEstimates { p: Float64Array; v: Float64Array; a: Float64Array;
  var_p: Float64Array; var_v: Float64Array; var_a: Float64Array }
export interface PaperSimOptions { seed?: number; steps?: number; dt_s?: number; q?: number; d?: number;
  v?: number; psi?: number; x0?: [number, number, number]; p0?: [number, number, number]; eps?: number;
  methods?: KalmanMethod[]; smoother?: boolean;
  /** Monte Carlo runs of the exact filter for the band of a mean NEES (default 100; 0: none). */
  band_runs?: number }
/** One filter on the simulation; method "rts" is the smoother (no gains, NIS or conditioning). */
export interface PaperSimRun extends KalmanEstimates {
  method: KalmanMethod | "rts";
  /** gain_rows × 2 per step, row-major (rows p, v, a[, e]; columns position, velocity). */
  gain_rows: number; gains: Float64Array; nis: Float64Array; cond_innov: Float64Array; nees: Float64Array;
  rms_p_m: number; rms_v_mps: number; rms_a_mps2: number; mean_nees: number; mean_nis: number | null;
  max_cond_innov: number | null;
  /** Share of steps with NEES in the per-step χ²(3) band. */
  nees_inside: number;
  /** The mean NEES inside PaperSim.mean_nees_band95, the mean NIS inside mean_nis_band95 (null: no band / the smoother). */
  mean_nees_inside: boolean | null; mean_nis_inside: boolean | null;
  /** Largest |x̂ − x̂_hybrid|/σ_hybrid per p, v, a (null for the hybrid). */
  max_dev_sigma: [number, number, number] | null }
export interface PaperSim { options: Required<PaperSimOptions>; t_s: Float64Array;
  truth: { p: Float64Array; v: Float64Array; a: Float64Array; e: Float64Array };
  z_pos: Float64Array; z_vel: Float64Array; runs: PaperSimRun[];
  nees_dof: number; nees_band95: [number, number]; nis_dof: number; nis_band95: [number, number];
  /** The band of a mean NEES over the run: Monte Carlo quantiles of the exact filter's mean NEES (the values are correlated). */
  mean_nees_band95: [number, number] | null; mean_nees_band_runs: number;
  /** The band of a mean NIS: χ²(2N)/N. */
  mean_nis_band95: [number, number] }
type PerAxis<T> = { north?: T; east?: T; up?: T };
/** Options of `filterLog` (as `gpsnoise filter`): models by hand per axis (else identified, else
 *  the paper's Table 2 with a warning), jerk PSD q (m²/s⁵, default 1e-4), prior variances of
 *  p, v, a (default [1e4, 1, 0.01]), and the identification's psd/fit options. */
export interface FilterLogOptions extends LogOptions {
  models?: PerAxis<AxisModel>; vel_sigma_mps?: PerAxis<number>;
  q?: number; p0?: [number, number, number]; psd?: PsdOptions; fit?: FitOptions; seed?: number;
  smoother?: boolean; naive?: boolean;
  /** Against a truth: each axis' q from the truth's motion (`Truth.filterLog` sets it unless `q` is given). */
  q_from_truth?: boolean }
/** Options as a result repeats them: every field present, null where it has no value (none given, no default). */
export type Echoed<T> = { [K in keyof T]-?: (NonNullable<T[K]> extends readonly unknown[] ? NonNullable<T[K]>
  : NonNullable<T[K]> extends object ? Echoed<NonNullable<T[K]>> : NonNullable<T[K]>) | null };
/** The error model an axis was filtered with, discretised at its step dt_s (the fields decide the
 *  kind): a first order (white_m absent when it has no white floor) or a second order, with
 *  Φ_e, Q_e (row-major) and c in the basis of unit stationary covariance. */
export type FilterLogError =
  | { sigma_m: number; beta_per_s: number; dt_s: number; psi: number; v_m2: number; white_m?: number }
  | { sigma_m: number; a: number; b: number; zeta: number; omega_n_rad_s: number; dt_s: number;
      phi: [number, number, number, number]; q_e: [number, number, number, number]; c_m: [number, number]; white_m: number };
export type FilterLogModel = FilterLogError & {
  source: "identified" | "ml" | "given" | "table2"; vel_sigma_mps: number | null; d_m2_s2: number | null;
  vel_source: "identified" | "given" | "table2" | null; q_m2_s5: number }
/** One axis on the log's grid (t_s from the first epoch; NaN where the log has no value). The
 *  smoothed and naive columns are empty when switched off. `rms`: RMS about the mean of the raw
 *  positions (the errors of a static receiver), or against a truth (`about: "truth"`, no
 *  `mean_m`; then `truth` and the `*truth*` columns are present: `Truth.filterLog`). */
export interface FilterLogAxis { model: FilterLogModel; filter: "hybrid" | "augmented"; epochs: number; position_epochs: number;
  velocity_epochs: number; restarts: number; warnings: Warning[];
  rms: { about?: "truth"; mean_m?: number; raw_m: number; filtered_m: number; smoothed_m: number | null; naive_m: number | null };
  truth?: { q_source: "truth_motion" | "given" | "default"; q_third_differences: number;
    nees_filtered: FilterLogNees; nees_smoothed: FilterLogNees | null };
  truth_m?: Float64Array; truth_sd_m?: Float64Array; raw_truth_error_m?: Float64Array; filtered_truth_error_m?: Float64Array;
  smoothed_truth_error_m?: Float64Array; naive_truth_error_m?: Float64Array;
  t_s: Float64Array; raw_m: Float64Array; raw_velocity_mps: Float64Array; filtered_m: Float64Array;
  filtered_sd_m: Float64Array; velocity_mps: Float64Array; velocity_sd_mps: Float64Array;
  smoothed_m: Float64Array; smoothed_sd_m: Float64Array; smoothed_velocity_mps: Float64Array;
  smoothed_velocity_sd_mps: Float64Array; naive_m: Float64Array; naive_sd_m: Float64Array }
/** The options a filtered log repeats: every field, null where unset, except the PSD's
 *  `bridge_gaps_s`, absent unless given, and `q_from_truth`, absent unless set. */
export type FilterLogEcho = Echoed<Omit<FilterLogOptions, "psd" | "q_from_truth">> & { q_from_truth?: true;
  psd: Echoed<Omit<PsdOptions, "bridge_gaps_s">> & { bridge_gaps_s?: number } };
/** NEES of an estimate against the truth (its σ plus the truth's own where it has one). */
export interface FilterLogNees { epochs: number; truth_sd_epochs: number; within_1sigma: number; within_2sigma: number;
  mean: number; lag1_correlation: number; n_eff: number; band95: [number, number]; inside_band: boolean }
export interface FilterLog { summary: Summary; dt_s: number | null; options: FilterLogEcho;
  axes: PerAxis<FilterLogAxis>; errors: Record<string, string>;
  /** Against a truth: the frame the vehicle was filtered in. */
  truth?: { frame_origin: { lat_deg: number; lon_deg: number; height_m: number }; offsets_removed: boolean; matched: number } }
"#;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    #[serde(alias = "dt")]
    dt_s: f64,
    q: f64,
    d: f64,
    v: f64,
    psi: f64,
    #[serde(default)]
    x0: Option<[f64; 3]>,
    #[serde(default)]
    p0: Option<[f64; 3]>,
    #[serde(default)]
    eps: Option<f64>,
}

fn f64s(v: &[f64]) -> JsValue {
    Float64Array::from(v).into()
}

fn estimates_into(o: &Object, e: &kalman::Estimates) {
    for (k, v) in [("p", &e.p), ("v", &e.v), ("a", &e.a), ("var_p", &e.var_p), ("var_v", &e.var_v), ("var_a", &e.var_a)] {
        set(o, k, &f64s(v));
    }
}

/// Filters one axis: `z_pos`, `z_vel` one value per step; returns `{p, v, a, var_p, var_v,
/// var_a}` as Float64Arrays (the same numbers as `gpsnoise kf`). `columns` (default all) names
/// the ones to compute and return; the others are empty.
#[wasm_bindgen(unchecked_return_type = "KalmanEstimates")]
pub fn kalman(
    #[wasm_bindgen(unchecked_param_type = "KalmanMethod")] method: &str,
    #[wasm_bindgen(unchecked_param_type = "KalmanParams")] params: JsValue,
    z_pos: &[f64],
    z_vel: &[f64],
    #[wasm_bindgen(unchecked_optional_param_type = "KalmanColumn[]")] columns: JsValue,
) -> Result<Object, JsError> {
    let method = Method::parse(method).map_err(|e| JsError::new(&e))?;
    let p: Params = from_json(params, "params")?;
    let defaults = Prior::default();
    let setup = Setup {
        model: AxisModel { dt_s: p.dt_s, q: p.q, d: p.d, v: p.v, psi: p.psi },
        prior: Prior { x0: p.x0.unwrap_or(defaults.x0), p0: p.p0.unwrap_or(defaults.p0) },
        eps: p.eps.unwrap_or(DEFAULT_EPS),
    };
    let columns = if columns.is_undefined() { Columns::ALL } else { Columns::of(&from_json::<Vec<Column>>(columns, "columns")?) };
    let e = kalman::run_columns(method, &setup, z_pos, z_vel, columns).map_err(|e| JsError::new(&e))?;
    let o = Object::new();
    estimates_into(&o, &e);
    Ok(o)
}

/// The simulation of `paperSim` as `gpsnoise paper-sim --csv` writes it: one row per step
/// (the Teaching view's export; no Monte Carlo band, which the CSV does not hold).
#[wasm_bindgen(js_name = paperSimCsv)]
pub fn paper_sim_csv(#[wasm_bindgen(unchecked_optional_param_type = "PaperSimOptions")] options_js: JsValue) -> Result<String, JsError> {
    let o: paper::PaperSimOptions = options(options_js)?;
    let s = paper::paper_sim(&paper::PaperSimOptions { band_runs: 0, ..o }).map_err(|e| JsError::new(&e))?;
    let mut out = Vec::new();
    s.write_csv(&mut out).map_err(|e| JsError::new(&e.to_string()))?;
    String::from_utf8(out).map_err(|e| JsError::new(&e.to_string()))
}

/// The paper's section 4 simulation with every requested filter (defaults: the paper's
/// parameters, seed 1, 20 000 steps, all filters and the smoother).
#[wasm_bindgen(js_name = paperSim, unchecked_return_type = "PaperSim")]
pub fn paper_sim(#[wasm_bindgen(unchecked_optional_param_type = "PaperSimOptions")] options_js: JsValue) -> Result<Object, JsError> {
    let o: paper::PaperSimOptions = options(options_js)?;
    let s = paper::paper_sim(&o).map_err(|e| JsError::new(&e))?;
    let out = Object::new();
    set(&out, "options", &to_js(&s.options)?);
    set(&out, "t_s", &f64s(&s.t_s));
    let truth = Object::new();
    for (k, v) in [("p", &s.truth.p), ("v", &s.truth.v), ("a", &s.truth.a), ("e", &s.truth.e)] {
        set(&truth, k, &f64s(v));
    }
    set(&out, "truth", &truth.into());
    set(&out, "z_pos", &f64s(&s.z_pos));
    set(&out, "z_vel", &f64s(&s.z_vel));
    let runs = Array::new();
    for r in &s.runs {
        let o = Object::new();
        set(&o, "method", &JsValue::from_str(&r.method));
        estimates_into(&o, &r.estimates);
        set(&o, "gain_rows", &JsValue::from_f64(r.gain_rows as f64));
        for (k, v) in [("gains", &r.gains), ("nis", &r.nis), ("cond_innov", &r.cond_innov), ("nees", &r.nees)] {
            set(&o, k, &f64s(v));
        }
        let num = |x: f64| if x.is_finite() { JsValue::from_f64(x) } else { JsValue::NULL };
        for (k, v) in [
            ("rms_p_m", r.rms_p_m),
            ("rms_v_mps", r.rms_v_mps),
            ("rms_a_mps2", r.rms_a_mps2),
            ("mean_nees", r.mean_nees),
            ("mean_nis", r.mean_nis),
            ("max_cond_innov", r.max_cond_innov),
            ("nees_inside", r.nees_inside),
        ] {
            set(&o, k, &num(v));
        }
        set(&o, "mean_nees_inside", &to_js(&r.mean_nees_inside)?);
        set(&o, "mean_nis_inside", &to_js(&r.mean_nis_inside)?);
        set(&o, "max_dev_sigma", &to_js(&r.max_dev_sigma)?);
        runs.push(&o);
    }
    set(&out, "runs", &runs.into());
    set(&out, "nees_dof", &JsValue::from_f64(s.nees_dof as f64));
    set(&out, "nees_band95", &to_js(&s.nees_band95)?);
    set(&out, "nis_dof", &JsValue::from_f64(s.nis_dof as f64));
    set(&out, "nis_band95", &to_js(&s.nis_band95)?);
    set(&out, "mean_nees_band95", &to_js(&s.mean_nees_band95)?);
    set(&out, "mean_nees_band_runs", &JsValue::from_f64(s.mean_nees_band_runs as f64));
    set(&out, "mean_nis_band95", &to_js(&s.mean_nis_band95)?);
    Ok(out)
}

/// Filters every axis of a log as `gpsnoise filter --csv` writes it (the Filter view's export).
#[wasm_bindgen(js_name = filterLogCsv)]
pub fn filter_log_csv(bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "FilterLogOptions")] options_js: JsValue) -> Result<String, JsError> {
    let o: log::FilterLogOptions = options(options_js)?;
    o.validate().map_err(|e| JsError::new(&e))?;
    filter_csv(&log::filter_log(bytes, &o))
}

/// `gpsnoise filter --csv` of a filtered log.
pub(crate) fn filter_csv(f: &log::FilterLog) -> Result<String, JsError> {
    let mut out = Vec::new();
    f.write_csv(&mut out).map_err(|e| JsError::new(&e.to_string()))?;
    String::from_utf8(out).map_err(|e| JsError::new(&e.to_string()))
}

/// Filters every axis of a log (`gpsnoise filter --json`), the per-epoch columns as
/// Float64Arrays.
#[wasm_bindgen(js_name = filterLog, unchecked_return_type = "FilterLog")]
pub fn filter_log(bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "FilterLogOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
    let o: log::FilterLogOptions = options(options_js)?;
    o.validate().map_err(|e| JsError::new(&e))?;
    filter_js(log::filter_log(bytes, &o))
}

/// The object of `filterLog`: the JSON of `gpsnoise filter --json`, its columns Float64Arrays.
pub(crate) fn filter_js(mut f: log::FilterLog) -> Result<JsValue, JsError> {
    // Take the columns out so that serde does not make them into JS arrays first.
    let mut cols: Vec<(&'static str, Vec<(&'static str, Vec<f64>)>)> = Vec::new();
    for (name, a) in f.axes.iter_mut() {
        let t = std::mem::take;
        cols.push((
            name,
            vec![
                ("t_s", t(&mut a.t_s)),
                ("raw_m", t(&mut a.raw_m)),
                ("raw_velocity_mps", t(&mut a.raw_velocity_mps)),
                ("filtered_m", t(&mut a.filtered_m)),
                ("filtered_sd_m", t(&mut a.filtered_sd_m)),
                ("velocity_mps", t(&mut a.velocity_mps)),
                ("velocity_sd_mps", t(&mut a.velocity_sd_mps)),
                ("smoothed_m", t(&mut a.smoothed_m)),
                ("smoothed_sd_m", t(&mut a.smoothed_sd_m)),
                ("smoothed_velocity_mps", t(&mut a.smoothed_velocity_mps)),
                ("smoothed_velocity_sd_mps", t(&mut a.smoothed_velocity_sd_mps)),
                ("naive_m", t(&mut a.naive_m)),
                ("naive_sd_m", t(&mut a.naive_sd_m)),
                ("truth_m", t(&mut a.truth_m)),
                ("truth_sd_m", t(&mut a.truth_sd_m)),
                ("raw_truth_error_m", t(&mut a.raw_truth_error_m)),
                ("filtered_truth_error_m", t(&mut a.filtered_truth_error_m)),
                ("smoothed_truth_error_m", t(&mut a.smoothed_truth_error_m)),
                ("naive_truth_error_m", t(&mut a.naive_truth_error_m)),
            ],
        ));
    }
    let out: Object = to_js(&f)?.unchecked_into();
    let axes = js_sys::Reflect::get(&out, &JsValue::from_str("axes")).map_err(|_| JsError::new("missing axes"))?;
    for (name, mut cs) in cols {
        // The columns against a truth are absent without one (as in the JSON).
        cs.retain(|(k, v)| !(v.is_empty() && k.contains("truth")));
        let a: Object = js_sys::Reflect::get(&axes, &JsValue::from_str(name)).map_err(|_| JsError::new("missing axis"))?.unchecked_into();
        for (k, v) in cs {
            set(&a, k, &f64s(&v));
        }
    }
    Ok(out.into())
}
