//! Binding of the Kalman filters (issue 5): `kalman` and `paperSim`. Thin: all logic is in
//! `crate::kalman`.

#[allow(unused_imports)]
use super::{options, set, to_js};

use js_sys::{Array, Float64Array, Object};
use serde::Deserialize;
use wasm_bindgen::prelude::*;

use crate::kalman::{self, paper, AxisModel, Method, Prior, Setup, DEFAULT_EPS};

#[wasm_bindgen(typescript_custom_section)]
const TS_KALMAN: &str = r#"
/** The one-axis model of the paper's section 4 (units: dt_s s, q m²/s⁵ jerk PSD, d m²/s²
 *  velocity noise variance, v m² Gauss-Markov driving noise variance, psi = e^{−βΔt}), with the
 *  prior of p, v, a (default x0 = 0, p0 = [1, 0.01, 0.0001]) and the augmented filter's ε (m²,
 *  default 1e-9). */
export interface KalmanParams { dt_s: number; q: number; d: number; v: number; psi: number;
  x0?: [number, number, number]; p0?: [number, number, number]; eps?: number }
export type KalmanMethod = "hybrid" | "bryson-henrikson" | "augmented" | "naive" | "hybrid-printed";
/** Filtered estimates per step and the diagonal of their covariance. */
export interface KalmanEstimates { p: Float64Array; v: Float64Array; a: Float64Array;
  var_p: Float64Array; var_v: Float64Array; var_a: Float64Array }
export interface PaperSimOptions { seed?: number; steps?: number; dt_s?: number; q?: number; d?: number;
  v?: number; psi?: number; x0?: [number, number, number]; p0?: [number, number, number]; eps?: number;
  methods?: KalmanMethod[]; smoother?: boolean }
/** One filter on the simulation; method "rts" is the smoother (no gains, NIS or conditioning). */
export interface PaperSimRun extends KalmanEstimates {
  method: KalmanMethod | "rts";
  /** gain_rows × 2 per step, row-major (rows p, v, a[, e]; columns position, velocity). */
  gain_rows: number; gains: Float64Array; nis: Float64Array; cond_innov: Float64Array; nees: Float64Array;
  rms_p_m: number; rms_v_mps: number; rms_a_mps2: number; mean_nees: number; mean_nis: number | null;
  max_cond_innov: number | null }
export interface PaperSim { options: Required<PaperSimOptions>; t_s: Float64Array;
  truth: { p: Float64Array; v: Float64Array; a: Float64Array; e: Float64Array };
  z_pos: Float64Array; z_vel: Float64Array; runs: PaperSimRun[];
  nees_dof: number; nees_band95: [number, number]; nis_dof: number; nis_band95: [number, number] }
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
/// var_a}` as Float64Arrays (the same numbers as `gpsnoise kf`).
#[wasm_bindgen(unchecked_return_type = "KalmanEstimates")]
pub fn kalman(
    #[wasm_bindgen(unchecked_param_type = "KalmanMethod")] method: &str,
    #[wasm_bindgen(unchecked_param_type = "KalmanParams")] params: JsValue,
    z_pos: &[f64],
    z_vel: &[f64],
) -> Result<Object, JsError> {
    let method = Method::parse(method).map_err(|e| JsError::new(&e))?;
    let p: Params = serde_wasm_bindgen::from_value(params).map_err(|e| JsError::new(&format!("bad params: {e}")))?;
    let defaults = Prior::default();
    let setup = Setup {
        model: AxisModel { dt_s: p.dt_s, q: p.q, d: p.d, v: p.v, psi: p.psi },
        prior: Prior { x0: p.x0.unwrap_or(defaults.x0), p0: p.p0.unwrap_or(defaults.p0) },
        eps: p.eps.unwrap_or(DEFAULT_EPS),
    };
    let e = kalman::run(method, &setup, z_pos, z_vel).map_err(|e| JsError::new(&e))?;
    let o = Object::new();
    estimates_into(&o, &e);
    Ok(o)
}

/// The paper's section 4 simulation with every requested filter (defaults: the paper's
/// parameters, seed 1, 20 000 steps, all filters and the smoother).
#[wasm_bindgen(js_name = paperSim, unchecked_return_type = "PaperSim")]
pub fn paper_sim(#[wasm_bindgen(unchecked_param_type = "PaperSimOptions | undefined")] options_js: JsValue) -> Result<Object, JsError> {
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
        ] {
            set(&o, k, &num(v));
        }
        runs.push(&o);
    }
    set(&out, "runs", &runs.into());
    set(&out, "nees_dof", &JsValue::from_f64(s.nees_dof as f64));
    set(&out, "nees_band95", &to_js(&s.nees_band95)?);
    set(&out, "nis_dof", &JsValue::from_f64(s.nis_dof as f64));
    set(&out, "nis_band95", &to_js(&s.nis_band95)?);
    Ok(out)
}
