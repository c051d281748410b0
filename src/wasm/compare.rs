//! Binding of `compare` (src/compare.rs): receivers side by side, the object of
//! `gpsnoise compare --json`.

use js_sys::{Array, Uint8Array};
use wasm_bindgen::prelude::*;

use super::{options, to_js};
use crate::analyze::AnalyzeOptions;
use crate::compare::{self, Member};

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &str = r#"
/** The model one axis' analysis uses (`method` null: neither the PSD fit nor ML is determined). */
export interface CompareAxis { method: "psd" | "ml" | null; kind: "gm1" | "gm1_white" | "gm2" | "gm2_white" | null;
  why: { code: string; message: string };
  sigma_m: number | null; sigma_m_se: number | null; beta_per_s: number | null; beta_per_s_se: number | null;
  tau_e_s: number | null; tau_e_s_se: number | null; white_m: number | null }
/** One log's row of `compare`. */
export interface CompareRow { file: string;
  receiver: { talkers: string[]; sentence_types: string[]; rate_hz: number | null;
    state: "static" | "moving" | "held" | "unknown"; extent_m: number | null; held_fraction: number | null };
  date_known: boolean; start_utc: string | null; end_utc: string | null; duration_s: number | null;
  fixed_epochs: number; fix_kinds: Summary["fix_kinds"]; cep50_m: number | null; cep95_m: number | null;
  vertical95_m: number | null; axes: Partial<Record<"north" | "east" | "up", CompareAxis>>;
  errors: Record<string, string>; warnings: Warning[] }
/** The correlation of two logs' errors on one axis, with its interval from n_eff (null without both models). */
export interface Correlation { r: number; n: number; n_eff: number | null; ci_low: number | null; ci_high: number | null; confidence: number }
/** Two logs recorded at the same time: e_a − e_b at their common epochs in the first log's frame. */
export interface ComparePair { a: number; b: number; common_epochs: number; interval_s: number; start_utc: string; end_utc: string;
  differences: Partial<Record<"north" | "east" | "up", AxisStats>>; horizontal: { p50_m: number; p95_m: number } | null;
  correlation: Partial<Record<"north" | "east" | "up", Correlation>> }
/** The object `gpsnoise compare --json` prints. */
export interface Comparison { logs: CompareRow[]; reference: Summary["reference"]; pairs: ComparePair[] }
"#;

/// Several logs side by side (`logs`: one Uint8Array each, `names` their file names): the object
/// of `gpsnoise compare --json`.
#[wasm_bindgen(unchecked_return_type = "Comparison")]
pub fn compare(
    #[wasm_bindgen(unchecked_param_type = "Uint8Array[]")] logs: Array,
    names: Vec<String>,
    #[wasm_bindgen(unchecked_optional_param_type = "AnalyzeOptions")] options_js: JsValue,
) -> Result<JsValue, JsError> {
    let o: AnalyzeOptions = options(options_js)?;
    if logs.length() as usize != names.len() {
        return Err(JsError::new(&format!("compare: {} logs but {} names", logs.length(), names.len())));
    }
    let read = o.log_options().read_options();
    let members: Vec<Member> = logs
        .iter()
        .zip(names)
        .map(|(bytes, name)| {
            let bytes = bytes.dyn_into::<Uint8Array>().map_err(|_| JsError::new(&format!("compare: {name} is not a Uint8Array")))?.to_vec();
            Ok(Member::new(name, crate::epochs::read(&bytes, read), &o))
        })
        .collect::<Result<_, JsError>>()?;
    to_js(&compare::compare(&members))
}
