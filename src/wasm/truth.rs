//! The truth of a log (issue 12): `TruthReader` reads a truth file in chunks like `LogReader`
//! and gives a `Truth`. `LogReader.setTruth(truth)` makes the reader's result the errors
//! against it; `truth.summarize`, `truth.analyze`, `truth.filterLog` and `truth.filterLogCsv`
//! are the free functions of the same names on a log's errors against the truth (as the CLI's
//! `--truth FILE`).

use wasm_bindgen::prelude::*;

use js_sys::{Float64Array, Object};

use super::{options, set, to_js};
use crate::kalman::log::FilterLogOptions;
use crate::series::{Series, Summary};
use crate::truth::{self, TruthInput, TruthOptions};

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &str = r#"
/** Options of a truth: reading (`ignore_checksums`, NMEA truth) and alignment. */
export interface TruthOptions {
  /** Accept truth sentences whose checksum does not match. */
  ignore_checksums?: boolean;
  /** Keep the estimated lever arm and time offset in the errors (removed by default). */
  keep_offsets?: boolean;
  /** The offsets are estimated where the truth moves at least this fast, m/s (default 3). */
  min_speed_mps?: number;
}
/** `summary.truth` against a truth (`gpsnoise summary --truth FILE --json`). */
export interface TruthSummary {
  file: string; format: "nmea" | "rtklib_pos" | "csv"; lines: number; bytes: number; epochs: number;
  date_known: boolean; time_system: "gpst" | "utc" | null; start_utc: string | null; end_utc: string | null;
  rate_hz: number | null; interval_s: number | null; matched: number; unmatched: number;
  interpolation: "matched" | "linear" | "cubic"; interpolated: { matched: number; linear: number; cubic: number };
  max_gap_s: number | null;
  interpolation_bound_m: { median: number | null; max: number | null; above_tenth_of_error: number };
  velocity: "rmc" | "differences" | null;
  offsets: { removed: boolean; along_track_m: number | null; along_track_mean_m: number | null; cross_track_m: number | null;
    time_s: number | null; along_track_sd_m: number | null; cross_track_sd_m: number | null; min_speed_mps: number;
    n: number; rtk_fixed_only: boolean };
  fix_kinds: Record<string, { n: number; cep50_m: number; cep95_m: number; rms_north_m: number; rms_east_m: number; rms_up_m: number | null }>;
  truth_fix_kinds: Record<string, number>;
  diagnostics: Diagnostic[];
}
/** `LogReader.finish().track` against a truth: North/East metres from `summary.reference`; rows
 * of `north_m`, `east_m`, `horizontal_error_m` are those of `epochs`, rows of `truth_*` the truth's epochs. */
export interface TruthTrack {
  north_m: Float64Array; east_m: Float64Array; horizontal_error_m: Float64Array;
  truth_north_m: Float64Array; truth_east_m: Float64Array;
}
"#;

/// A truth file read in chunks: `feed` any number of times, then `finish` once, which returns
/// the `Truth`. The format (NMEA, RTKLIB .pos, CSV) is told from the content; `name` is what
/// `summary.truth.file` says.
#[wasm_bindgen]
pub struct TruthReader {
    reader: Option<truth::TruthReader>,
    opts: TruthOptions,
    name: String,
}

/// A read truth, for the functions that take one.
#[wasm_bindgen]
pub struct Truth {
    pub(crate) input: TruthInput,
}

#[wasm_bindgen]
impl TruthReader {
    #[wasm_bindgen(constructor)]
    pub fn new(name: String, #[wasm_bindgen(unchecked_optional_param_type = "TruthOptions")] options_js: JsValue) -> Result<TruthReader, JsError> {
        let opts: TruthOptions = options(options_js)?;
        Ok(TruthReader { reader: Some(truth::TruthReader::new(opts)), opts, name })
    }

    pub fn feed(&mut self, chunk: &[u8]) -> Result<(), JsError> {
        self.reader.as_mut().ok_or_else(|| JsError::new("TruthReader already finished"))?.feed(chunk);
        Ok(())
    }

    pub fn finish(&mut self) -> Result<Truth, JsError> {
        let reader = self.reader.take().ok_or_else(|| JsError::new("TruthReader already finished"))?;
        Ok(Truth { input: TruthInput { truth: reader.finish(), file: std::mem::take(&mut self.name), opts: self.opts } })
    }
}

#[wasm_bindgen]
impl Truth {
    /// Its format, epochs, lines and diagnostics before any alignment:
    /// `{format, epochs, lines, date_known, time_system}`.
    #[wasm_bindgen(unchecked_return_type = "{ format: string; epochs: number; lines: number; date_known: boolean; time_system: string | null }")]
    pub fn describe(&self) -> Result<JsValue, JsError> {
        let t = &self.input.truth;
        to_js(&serde_json::json!({ "format": t.format, "epochs": t.epochs.len(), "lines": t.lines, "date_known": t.date_known, "time_system": t.time_system }))
    }
}

impl Truth {
    /// The summary and series of a log read from bytes against this truth, and the alignment.
    fn aligned(&self, bytes: &[u8], opts: &crate::LogOptions) -> Result<(Summary, Series, truth::Aligned), JsError> {
        let log = crate::epochs::read(bytes, opts.read_options());
        let (s, ser, a) = truth::summarize_log(&log, opts.reference, Some(&self.input)).map_err(JsError::new)?;
        Ok((s, ser, a.expect("aligned to the truth")))
    }
    /// The summary and series of a log read from bytes against this truth.
    fn against(&self, bytes: &[u8], opts: &crate::LogOptions) -> Result<(Summary, Series), JsError> {
        self.aligned(bytes, opts).map(|(s, ser, _)| (s, ser))
    }
    /// The vehicle of a log filtered against this truth (`gpsnoise filter --truth FILE`; q
    /// from the truth's motion unless the options give `q`).
    fn filtered(&self, bytes: &[u8], options_js: JsValue) -> Result<crate::kalman::log::FilterLog, JsError> {
        let given_q = js_sys::Reflect::get(&options_js, &JsValue::from_str("q")).is_ok_and(|q| !q.is_undefined());
        let mut o: FilterLogOptions = options(options_js)?;
        o.q_from_truth |= !given_q;
        let (s, ser, a) = self.aligned(bytes, &o.log_options())?;
        Ok(crate::kalman::vehicle::filter_truth(s, &ser, &a, &o))
    }
}

#[wasm_bindgen]
impl Truth {
    /// `summarize` against this truth (`gpsnoise summary --truth FILE --json`).
    #[wasm_bindgen(unchecked_return_type = "Summary")]
    pub fn summarize(&self, bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "LogOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
        let opts: crate::LogOptions = options(options_js)?;
        to_js(&self.against(bytes, &opts)?.0)
    }

    /// `analyze` against this truth (`gpsnoise analyze --truth FILE --json`).
    #[wasm_bindgen(unchecked_return_type = "Analysis")]
    pub fn analyze(&self, bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "AnalyzeOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
        let o: crate::analyze::AnalyzeOptions = options(options_js)?;
        let (s, ser) = self.against(bytes, &o.log_options())?;
        to_js(&crate::analyze::analyze_series(s, &ser, &o))
    }

    /// `filterLog` against this truth (`gpsnoise filter --truth FILE --json`): the vehicle filtered,
    /// its estimates against the truth (`kalman::vehicle`).
    #[wasm_bindgen(js_name = filterLog, unchecked_return_type = "FilterLog")]
    pub fn filter_log(&self, bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "FilterLogOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
        super::kalman::filter_js(self.filtered(bytes, options_js)?)
    }

    /// `seriesCsv` against this truth (`gpsnoise series --truth FILE --csv`: the matched epochs'
    /// errors and `truth_bound_m`).
    #[wasm_bindgen(js_name = seriesCsv)]
    pub fn series_csv(&self, bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "LogOptions")] options_js: JsValue) -> Result<String, JsError> {
        Ok(super::series_table(bytes, options_js, Some(&self.input))?.to_csv())
    }

    /// `seriesJson` against this truth (`gpsnoise series --truth FILE --json`).
    #[wasm_bindgen(js_name = seriesJson)]
    pub fn series_json(&self, bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "LogOptions")] options_js: JsValue) -> Result<String, JsError> {
        serde_json::to_string(&super::series_table(bytes, options_js, Some(&self.input))?).map_err(|e| JsError::new(&e.to_string()))
    }

    /// `filterLogCsv` against this truth (`gpsnoise filter --truth FILE --csv`).
    #[wasm_bindgen(js_name = filterLogCsv)]
    pub fn filter_log_csv(&self, bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "FilterLogOptions")] options_js: JsValue) -> Result<String, JsError> {
        super::kalman::filter_csv(&self.filtered(bytes, options_js)?)
    }
}

/// The `track` of `LogReader.finish()` against a truth (`truth::track` at the summary's reference).
pub(crate) fn track_js(a: &truth::Aligned, t: &truth::Truth, r: &crate::series::Reference) -> Object {
    let tr = truth::track(a, t, crate::geodesy::Geodetic { lat_deg: r.lat_deg, lon_deg: r.lon_deg, height_m: r.height_m });
    let o = Object::new();
    for (k, v) in [("north_m", &tr.north_m), ("east_m", &tr.east_m), ("horizontal_error_m", &tr.horizontal_error_m), ("truth_north_m", &tr.truth_north_m), ("truth_east_m", &tr.truth_east_m)] {
        set(&o, k, &Float64Array::from(v.as_slice()).into());
    }
    o
}
