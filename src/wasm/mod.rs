//! The JavaScript binding: the only module that knows about wasm-bindgen.
//!
//! Inputs arrive as `Uint8Array` (never a JS string: copying a string costs as much as the
//! parse) and option objects; outputs are plain objects made by serde-wasm-bindgen in its
//! JSON-compatible mode (so they equal `gpsnoise … --json`), with series as `Float64Array`s.

use js_sys::{Float64Array, Object, Reflect, Uint8Array};
use wasm_bindgen::prelude::*;

use crate::{epochs, series, sim, LogOptions};

// compare (issue 13)
mod compare;
mod identify;
mod kalman;
mod spectra;
mod truth;

pub use compare::*;
pub use identify::*;
pub use kalman::*;
pub use spectra::*;
pub use truth::*;

pub(crate) fn to_js<T: serde::Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}

/// Reads an options object. It goes through JSON (options are small) because
/// serde-wasm-bindgen looks up only the fields it knows, so a misspelt option would be ignored
/// silently; serde_json honours `deny_unknown_fields` and says which field it did not expect.
pub(crate) fn options<T: serde::de::DeserializeOwned + Default>(v: JsValue) -> Result<T, JsError> {
    if v.is_undefined() || v.is_null() {
        return Ok(T::default());
    }
    from_json(v, "options")
}

/// Reads an object through JSON (`JSON.stringify` + serde_json), as every object the binding
/// takes is read: it is then read exactly as the CLI's JSON would be (a NaN that JSON prints as
/// null is null, a misspelt field under `deny_unknown_fields` is an error). `what` names the
/// argument in the error ("bad <what>: …").
pub(crate) fn from_json<T: serde::de::DeserializeOwned>(v: JsValue, what: &str) -> Result<T, JsError> {
    // JSON.stringify throws on a cycle or a BigInt and gives undefined (no string) for
    // undefined or a function.
    let text = js_sys::JSON::stringify(&v).ok().and_then(|s| s.as_string()).ok_or_else(|| JsError::new(&format!("bad {what}: not a JSON object")))?;
    serde_json::from_str(&text).map_err(|e| JsError::new(&format!("bad {what}: {e}")))
}

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &str = r#"
/** Options for reading a log. */
export interface LogOptions {
  /** Reference point; default: the mean of the fixed positions. Height is ellipsoidal. */
  reference?: { lat_deg: number; lon_deg: number; height_m: number };
  /** Accept sentences whose checksum does not match (counted in a note). */
  ignore_checksums?: boolean;
  /** Take estimated (dead-reckoning) positions, GGA quality 6 / mode E, as fixes. */
  include_estimated?: boolean;
  /** Time window: seconds from the first fixed epoch, or ISO 8601 UTC text. */
  from?: number | string; to?: number | string;
}
export interface AxisStats { mean_m: number; std_m: number | null; rms_m: number; n: number }
export interface VelStats { mean_mps: number; std_mps: number | null; rms_mps: number; n: number }
/** `reason`: the stable code of a line reason or a note (src/codes.rs: Reason, Note). */
export interface Diagnostic {
  reason: string; kind: "rejected" | "not_used" | "note"; count: number; message: string;
  examples: { line: number; text: string }[];
}
export type ModelKind = "gm1" | "gm2";
/** A warning of a fit, an identification or a filter: `code` is stable snake_case (src/codes.rs:
 *  WarningCode; match on it, not on the message); `model` is the fit it is about, when it is
 *  about one (the message then begins "gm1: " or "gm2: "). */
export interface Warning { code: string; message: string; model?: ModelKind }
/** The object `gpsnoise summary --json` prints. */
export interface Summary {
  lines: number; bytes: number; sentences: Record<string, number>; talkers: Record<string, number>;
  used: number; missing_checksum: number;
  rejected: Record<string, number>; not_used: Record<string, number>; diagnostics: Diagnostic[];
  epochs: number; fixed_epochs: number; date_known: boolean;
  /** Fixed epochs by fix kind (src/codes.rs: FixKind). */
  fix_kinds: Partial<Record<"gps" | "dgps" | "pps" | "rtk_fixed" | "rtk_float" | "other" | "estimated" | "manual" | "simulator" | "not_valid", number>>;
  start_utc: string | null; end_utc: string | null; duration_s: number | null;
  rate_hz: number | null; interval_s: number | null; time_backwards: number;
  gaps: { count: number; longest_s: number | null };
  window: { from_s: number | null; to_s: number | null; from_utc: string | null; to_utc: string | null;
    epochs_before: number; epochs_after: number; fixed_epochs_cut: number } | null;
  reference: { lat_deg: number; lon_deg: number; height_m: number; kind: "mean" | "mean_horizontal" | "user" | "truth";
    height_kind: "ellipsoidal" | "above_msl" | null } | null;
  position: { north: AxisStats; east: AxisStats; up: AxisStats | null; cep50_m: number; cep95_m: number; drms2_m: number; vertical95_m: number | null } | null;
  velocity: { north: VelStats | null; east: VelStats | null; up: VelStats | null; speed: VelStats | null };
  // quality (issue 10): docs/receiver.md
  receiver: { state: "static" | "moving" | "held" | "unknown"; extent_m: number | null; median_speed_mps: number | null;
    speed_source: "log" | "positions"; held_fraction: number | null };
  quality: Record<"satellites_used" | "hdop" | "vdop" | "pdop" | "cn0_mean_dbhz", Distribution | null>;
  receiver_accuracy: Record<"north" | "east" | "up", AxisAccuracy | null> | null;
  warnings: Warning[];
  /** Against a truth only (issue 12). */
  truth?: TruthSummary;
}
export interface Distribution { min: number; median: number; p95: number; max: number; n: number }
/** The receiver's GST σ against the errors; `interval`: 95 % Wilson intervals on n_eff. */
export interface AxisAccuracy { mean_sigma_m: number; within_1_sigma: number; within_2_sigma: number; within_3_sigma: number;
  n: number; n_eff: number; interval: [number, number][]; gaussian: number[] }
/** Per fixed epoch, columnar; NaN where missing. t_s counts from the first epoch. */
export interface Series {
  t_s: Float64Array; north_m: Float64Array; east_m: Float64Array; up_m: Float64Array;
  vel_north_mps: Float64Array; vel_east_mps: Float64Array; vel_up_mps: Float64Array;
  /** Ground speed, also where no course gives north/east components. */
  speed_mps: Float64Array;
}
/** One row per fixed epoch (`gpsnoise series`): `utc` and `height_kind` are strings, the rest
 *  Float64Arrays (NaN where missing), in the order of `columns` of `gpsnoise series --csv`. */
export type EpochColumns = { utc: string[]; height_kind: string[] } & Record<string, Float64Array | string[]>;
export interface SimOptions { hours?: number; rate_hz?: number; gst_scale?: number;
  /** GGA (height) sentences per second, dividing rate_hz; default: one per epoch. */
  gga_rate_hz?: number; seed?: number; vel_sigma_mps?: number;
  north?: { sigma_m: number; beta_per_s: number }; east?: { sigma_m: number; beta_per_s: number };
  up?: { sigma_m: number; beta_per_s: number }; start_unix_s?: number;
  /** An error component shared by the logs simulated with the same one (its own seed): receivers side by side. */
  shared?: { seed: number; model: AxisModel } }
"#;

#[wasm_bindgen(start)]
fn start() {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&JsValue::from_str(&format!("gpsnoise panicked: {info}")));
    }));
}

/// The crate version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_owned()
}

/// Summarises a whole log: the same object as `gpsnoise summary --json`.
#[wasm_bindgen(unchecked_return_type = "Summary")]
pub fn summarize(bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "LogOptions")] options_js: JsValue) -> Result<JsValue, JsError> {
    let opts: LogOptions = options(options_js)?;
    opts.validate().map_err(|e| JsError::new(&e))?;
    let (summary, _) = crate::summarize_bytes(bytes, &opts);
    to_js(&summary)
}

pub(crate) fn set(obj: &Object, key: &str, v: &JsValue) {
    let _ = Reflect::set(obj, &JsValue::from_str(key), v);
}

fn series_js(s: &series::Series) -> Object {
    let o = Object::new();
    for (k, v) in [
        ("t_s", &s.t_s),
        ("north_m", &s.north_m),
        ("east_m", &s.east_m),
        ("up_m", &s.up_m),
        ("vel_north_mps", &s.vel_north_mps),
        ("vel_east_mps", &s.vel_east_mps),
        ("vel_up_mps", &s.vel_up_mps),
        ("speed_mps", &s.speed_mps),
    ] {
        set(&o, k, &Float64Array::from(v.as_slice()).into());
    }
    o
}

/// The per-epoch export (`export::epoch_table`), columnar: `Float64Array`s (NaN where missing)
/// and arrays of strings, in the order of `gpsnoise series`.
fn epochs_js(t: &crate::export::EpochTable) -> Object {
    let o = Object::new();
    for (k, c) in &t.columns {
        let v: JsValue = match c {
            crate::export::Column::Number(v) => Float64Array::from(v.as_slice()).into(),
            crate::export::Column::Text(v) => text_column(v).into(),
        };
        set(&o, k, &v);
    }
    o
}

/// The columns of the per-epoch table of a read log (`gpsnoise series`) that `keep` accepts, with
/// `truth_bound_m` against a truth.
fn epoch_table(log: &epochs::Log, s: &series::Series, aligned: Option<&crate::truth::Aligned>, keep: impl Fn(&str) -> bool) -> crate::export::EpochTable {
    let mut table = crate::export::epoch_columns(aligned.map_or(log, |a| &a.log), s, &keep);
    if let Some(a) = aligned.filter(|_| keep("truth_bound_m")) {
        table.columns.push(("truth_bound_m", crate::export::Column::Number(a.bound_m.clone())));
    }
    table
}

/// A column of text as a JS array of strings. It crosses into JS as one string split there: a
/// `JsValue` per row cost a call across the boundary each (72 000 rows of `utc` and
/// `height_kind` were a third of `LogReader.finish` on the reading benchmark's log).
fn text_column(v: &[String]) -> js_sys::Array {
    if v.is_empty() {
        return js_sys::Array::new();
    }
    debug_assert!(v.iter().all(|s| !s.contains('\n')), "a text cell with a line break");
    js_sys::JsString::from(v.join("\n")).split("\n")
}

/// A log read in chunks (for progress on large files): `feed` any number of times, then
/// `finish` once, which returns `{summary, series, epochs}` (`epochs`: the columns of
/// `gpsnoise series`, or those chosen by `epochColumns`; against a truth given by `setTruth`, the
/// matched epochs' errors and `truth_bound_m`, as `gpsnoise series --truth FILE`).
#[wasm_bindgen]
pub struct LogReader {
    reader: Option<epochs::Reader>,
    opts: LogOptions,
    truth: Option<crate::truth::TruthInput>,
    /// The columns of `epochs` that `finish` hands to JavaScript (`None`: all).
    epoch_columns: Option<Vec<String>>,
}

#[wasm_bindgen]
impl LogReader {
    #[wasm_bindgen(constructor)]
    pub fn new(#[wasm_bindgen(unchecked_optional_param_type = "LogOptions")] options_js: JsValue) -> Result<LogReader, JsError> {
        let opts: LogOptions = options(options_js)?;
        opts.validate().map_err(|e| JsError::new(&e))?;
        Ok(LogReader { reader: Some(epochs::Reader::new(opts.read_options())), opts, truth: None, epoch_columns: None })
    }

    /// The log's size in bytes, when known (a `File`'s `size`): the reader reserves its storage
    /// for the whole log instead of growing it (`epochs::Reader::expect_bytes`).
    #[wasm_bindgen(js_name = expectBytes)]
    pub fn expect_bytes(&mut self, total: f64) -> Result<(), JsError> {
        self.reader.as_mut().ok_or_else(|| JsError::new("LogReader already finished"))?.expect_bytes(total.max(0.0) as u64);
        Ok(())
    }

    /// Only these columns of the per-epoch table go into `finish`'s `epochs` (the page keeps the
    /// ones it draws and gets the whole table from `seriesCsv`/`seriesJson` when it exports).
    #[wasm_bindgen(js_name = epochColumns)]
    pub fn epoch_columns(&mut self, names: Vec<String>) -> Result<(), JsError> {
        if let Some(bad) = names.iter().find(|n| !crate::export::COLUMNS.contains(&n.as_str()) && *n != "truth_bound_m") {
            return Err(JsError::new(&format!("no per-epoch column {bad:?}; the columns are {}, truth_bound_m", crate::export::COLUMNS.join(", "))));
        }
        self.epoch_columns = Some(names);
        Ok(())
    }

    /// The truth the errors are against (before `finish`; the truth is copied).
    #[wasm_bindgen(js_name = setTruth)]
    pub fn set_truth(&mut self, truth: &Truth) {
        self.truth = Some(truth.input.clone());
    }

    pub fn feed(&mut self, chunk: &[u8]) -> Result<(), JsError> {
        self.reader.as_mut().ok_or_else(|| JsError::new("LogReader already finished"))?.feed(chunk);
        Ok(())
    }

    #[wasm_bindgen(unchecked_return_type = "{ summary: Summary; series: Series; epochs: EpochColumns; track?: TruthTrack }")]
    pub fn finish(&mut self) -> Result<JsValue, JsError> {
        let reader = self.reader.take().ok_or_else(|| JsError::new("LogReader already finished"))?;
        let log = reader.finish();
        let (summary, s, aligned) = crate::truth::summarize_log(&log, self.opts.reference, self.truth.as_ref()).map_err(JsError::new)?;
        let keep = |k: &str| self.epoch_columns.as_ref().is_none_or(|c| c.iter().any(|n| n == k));
        let table = epoch_table(&log, &s, aligned.as_ref(), keep);
        let o = Object::new();
        if let (Some(a), Some(t), Some(r)) = (&aligned, &self.truth, &summary.reference) {
            set(&o, "track", &truth::track_js(a, &t.truth, r).into());
        }
        drop((log, aligned));
        set(&o, "summary", &to_js(&summary)?);
        set(&o, "series", &series_js(&s).into());
        set(&o, "epochs", &epochs_js(&table).into());
        Ok(o.into())
    }
}

/// A synthetic static log (NMEA bytes): `{hours, rate_hz, seed, …}`, defaults 24 h, 1 Hz,
/// seed 1, the paper's Table 2 errors.
#[wasm_bindgen(js_name = simulateLog)]
pub fn simulate_log(#[wasm_bindgen(unchecked_optional_param_type = "SimOptions")] options_js: JsValue) -> Result<Uint8Array, JsError> {
    let o: sim::SimOptions = options(options_js)?;
    sim::validate(&o).map_err(|e| JsError::new(&e))?;
    let (bytes, _) = sim::simulate(&o);
    Ok(Uint8Array::from(bytes.as_slice()))
}

/// The per-epoch table of a log as `gpsnoise series --csv` writes it (the Log view's export).
#[wasm_bindgen(js_name = seriesCsv)]
pub fn series_csv(bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "LogOptions")] options_js: JsValue) -> Result<String, JsError> {
    Ok(series_table(bytes, options_js, None)?.to_csv())
}

/// The per-epoch table of a log as `gpsnoise series --json` writes it (without its newline).
#[wasm_bindgen(js_name = seriesJson)]
pub fn series_json(bytes: &[u8], #[wasm_bindgen(unchecked_optional_param_type = "LogOptions")] options_js: JsValue) -> Result<String, JsError> {
    serde_json::to_string(&series_table(bytes, options_js, None)?).map_err(|e| JsError::new(&e.to_string()))
}

/// The per-epoch table of a log read from bytes (`gpsnoise series`), against `truth` when given
/// (`Truth.seriesCsv`/`seriesJson`: the matched epochs' errors and `truth_bound_m`).
fn series_table(bytes: &[u8], options_js: JsValue, truth: Option<&crate::truth::TruthInput>) -> Result<crate::export::EpochTable, JsError> {
    let opts: LogOptions = options(options_js)?;
    opts.validate().map_err(|e| JsError::new(&e))?;
    let log = epochs::read(bytes, opts.read_options());
    let (_, s, aligned) = crate::truth::summarize_log(&log, opts.reference, truth).map_err(JsError::new)?;
    Ok(epoch_table(&log, &s, aligned.as_ref(), |_| true))
}

/// Fails on purpose, as a bug or an exhausted memory would, so that the page's recovery can be
/// tested (tests/e2e/memory.test.mjs): `"panic"` panics, `"alloc"` takes the path of a failed
/// allocation (`handle_alloc_error`). Either traps: the instance is unusable afterwards and the
/// worker that holds it must be replaced.
#[wasm_bindgen(js_name = testFault)]
pub fn test_fault(kind: &str) -> Result<(), JsError> {
    match kind {
        "panic" => panic!("testFault(\"panic\")"),
        "alloc" => std::alloc::handle_alloc_error(std::alloc::Layout::from_size_align(1 << 30, 8).expect("a valid layout")),
        _ => Err(JsError::new(&format!("testFault wants \"panic\" or \"alloc\", not {kind:?}"))),
    }
}
