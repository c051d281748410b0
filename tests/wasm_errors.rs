//! Bad inputs of every wasm function (issue 14), in headless Node under wasm-bindgen-test: an
//! options value that is not an object, an unknown field, a number out of range, a string where
//! a number belongs, an empty or all-gap series, a bad interval, arguments that do not fit
//! together. Each must come back as a thrown JS `Error` whose message is one line and says what
//! is wrong, never a panic (which in wasm is an `unreachable` trap that would end this test run).
//! Bytes that are not a log are no error: the summary is returned and its diagnostics say why.
#![cfg(target_arch = "wasm32")]

use gpsnoise::wasm as w;
use wasm_bindgen::{JsError, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

fn js(text: &str) -> JsValue {
    js_sys::JSON::parse(text).unwrap()
}

/// Asserts the call threw an `Error` with a one-line message containing `says`.
#[track_caller]
fn throws<T>(r: Result<T, JsError>, says: &str) {
    let Err(e) = r else { panic!("no error; wanted one saying {says:?}") };
    let e = js_sys::Error::from(JsValue::from(e));
    let m = String::from(e.message());
    assert!(!m.is_empty() && !m.contains('\n'), "not one line: {m:?}");
    assert!(m.contains(says), "{m:?} does not say {says:?}");
}

/// The bad options values every function that takes an options object refuses.
#[track_caller]
fn bad_options<T>(call: impl Fn(JsValue) -> Result<T, JsError>, out_of_range: &str, says: &str) {
    throws(call(JsValue::from_f64(5.0)), "bad options");
    throws(call(JsValue::from_str("fast")), "bad options");
    throws(call(js(r#"{"no_such_option": 1}"#)), "unknown field");
    throws(call(js(out_of_range)), says);
}

fn series() -> Vec<f64> {
    gpsnoise::sim::series(gpsnoise::model::AxisModel::gm1(1.0, 0.05), 1.0, 600, 1)
}

fn log() -> Vec<u8> {
    w::simulate_log(js(r#"{"hours": 0.1}"#)).unwrap().to_vec()
}

#[wasm_bindgen_test]
fn reading() {
    bad_options(|o| w::summarize(&log(), o), r#"{"reference": {"lat_deg": 95, "lon_deg": 0, "height_m": 0}}"#, "out of range");
    throws(w::summarize(&log(), js(r#"{"from": "soon"}"#)), "bad options");
    throws(w::summarize(&log(), js(r#"{"ignore_checksums": "yes"}"#)), "bad options");
    throws(w::LogReader::new(js(r#"{"include_estimated": 1}"#)), "bad options");
    let mut r = w::LogReader::new(JsValue::UNDEFINED).unwrap();
    r.feed(b"\x7fELF\x02\x01\x01\0\0\0").unwrap();
    let s = r.finish().unwrap();
    throws(r.finish(), "already finished");
    throws(r.feed(b"$GPGGA"), "already finished");
    // Not a log, or nothing at all: a summary that says so.
    let summary = js_sys::Reflect::get(&s, &"summary".into()).unwrap();
    assert_eq!(js_sys::Reflect::get(&summary, &"fixed_epochs".into()).unwrap().as_f64(), Some(0.0));
    let empty = w::summarize(b"", JsValue::UNDEFINED).unwrap();
    let text = String::from(js_sys::JSON::stringify(&empty).unwrap());
    assert!(text.contains("empty_input"), "{text}");
}

#[wasm_bindgen_test]
fn simulation() {
    bad_options(w::simulate_log, r#"{"hours": -1}"#, "hours");
    throws(w::simulate_log(js(r#"{"rate_hz": 0}"#)), "rate");
    throws(w::simulate_log(js(r#"{"hours": 1e9}"#)), "epochs");
    throws(w::simulate_log(js(r#"{"hours": "two"}"#)), "bad options");
    throws(w::simulate_log(js(r#"{"north": {"sigma_m": 1, "beta_per_s": -1}}"#)), "beta");
    throws(w::simulate_model(js(r#"{"sigma_m": -1, "beta_per_s": 0.1}"#), 1.0, 10, 1), "sigma");
    throws(w::simulate_model(js(r#"{"sigma": 1}"#), 1.0, 10, 1), "bad model");
    throws(w::simulate_model(js(r#"{"sigma_m": 1, "beta_per_s": 0.1}"#), 0.0, 10, 1), "dt_s");
    throws(w::simulate_model(js(r#"{"sigma_m": 1, "beta_per_s": 0.1}"#), 1.0, 100_000_000, 1), "1e7");
    throws(w::simulate_beside(js(r#"{"selected": "gm3"}"#), &series(), 1.0, 1), "bad fit");
    throws(w::simulate_beside(js(r#"{"selected": "gm1", "gm1": {"sigma_m": 1, "beta_per_s": 0.1}}"#), &series(), f64::NAN, 1), "dt_s");
}

#[wasm_bindgen_test]
fn grids() {
    throws(w::on_grid(&[0.0, 1.0], &[1.0], 1.0), "");
    throws(w::on_grid(&[0.0, 1.0], &[1.0, 2.0], 0.0), "");
    throws(w::on_grid(&[0.0, 1e12], &[1.0, 2.0], 1e-3), "grid points");
    throws(w::axis_on_grid(&[0.0, 1.0], &[1.0, 2.0], Some(1.0), "sideways"), "unknown axis");
    throws(w::axis_on_grid(&[0.0, 1.0], &[1.0], Some(1.0), "north"), "");
    throws(w::axis_on_grid(&[0.0, 1.0], &[1.0, 2.0], Some(-1.0), "north"), "");
}

#[wasm_bindgen_test]
fn spectra() {
    let x = series();
    bad_options(|o| w::psd(&x, 1.0, o), r#"{"overlap": 1.5}"#, "overlap");
    throws(w::psd(&x, 1.0, js(r#"{"confidence": 2}"#)), "confidence");
    throws(w::psd(&x, 1.0, js(r#"{"nperseg": -4}"#)), "bad options");
    throws(w::psd(&x, 1.0, js(r#"{"window": "kaiser"}"#)), "bad options");
    throws(w::psd(&x, 0.0, JsValue::UNDEFINED), "");
    throws(w::psd(&[], 1.0, JsValue::UNDEFINED), "");
    throws(w::psd(&[f64::NAN; 100], 1.0, JsValue::UNDEFINED), "");
    bad_options(|o| w::allan(&x, 1.0, o), r#"{"confidence": -1}"#, "confidence");
    throws(w::allan(&x, -1.0, JsValue::UNDEFINED), "");
    throws(w::allan(&[], 1.0, JsValue::UNDEFINED), "");
    bad_options(|o| w::acf(&x, 1.0, o), r#"{"max_lag_s": -5}"#, "lag");
    throws(w::acf(&x, f64::INFINITY, JsValue::UNDEFINED), "");
    throws(w::acf(&[], 1.0, JsValue::UNDEFINED), "");
}

#[wasm_bindgen_test]
fn planners() {
    bad_options(w::plan, r#"{"model": "gm1", "beta_per_s": -1, "eps_b": 0.01, "eps_r": 0.2}"#, "beta");
    throws(w::plan(JsValue::UNDEFINED), "");
    throws(w::plan(js(r#"{"model": "gm3"}"#)), "bad options");
    throws(w::plan(js(r#"{"model": "gm2", "zeta": 0.5, "eps_b": 0.01, "eps_r": 0.2}"#)), "omega");
    let x = series();
    bad_options(|o| w::plan_log(&x, 1.0, o), r#"{"eps_r": 7}"#, "eps");
    throws(w::plan_log(&[], 1.0, JsValue::UNDEFINED), "");
    throws(w::plan_log(&x, 0.0, JsValue::UNDEFINED), "");
    bad_options(w::plan_monte_carlo, r#"{"runs": 0}"#, "runs");
    throws(w::plan_monte_carlo(js(r#"{"beta_per_s": -0.1}"#)), "beta");
    throws(w::plan_figure(JsValue::from_f64(1.0)), "bad options");
    throws(w::plan_figure(js(r#"{"eps_r": "small"}"#)), "bad options");
}

#[wasm_bindgen_test]
fn identification() {
    let x = series();
    bad_options(|o| w::fit(&x, 1.0, o), r#"{"fit": {"bins": {"omega_max_rad_s": -1}}}"#, "omega");
    throws(w::fit(&x, 1.0, js(r#"{"fit": {"model": "gm7"}}"#)), "bad options");
    throws(w::fit(&x, 0.0, JsValue::UNDEFINED), "");
    throws(w::fit(&[], 1.0, JsValue::UNDEFINED), "");
    throws(w::fit(&[f64::NAN; 50], 1.0, JsValue::UNDEFINED), "");
    bad_options(|o| w::fit_ml(&x, 1.0, o), r#"{"model": "gm9"}"#, "bad options");
    throws(w::fit_ml(&x, 1.0, js(r#"{"starts": [{"sigma_m": -1, "beta_per_s": 0.1}]}"#)), "sigma");
    let bytes = log();
    bad_options(|o| w::analyze(&bytes, o), r#"{"psd": {"overlap": -0.5}}"#, "overlap");
    throws(w::analyze(&bytes, js(r#"{"seed": -1}"#)), "bad options");
}

const PARAMS: &str = r#"{"dt_s": 0.05, "q": 1e-6, "d": 1e-4, "v": 9e-4, "psi": 0.999925}"#;

#[wasm_bindgen_test]
fn filters() {
    let (zp, zv) = (vec![0.0; 20], vec![0.0; 20]);
    throws(w::kalman("magic", js(PARAMS), &zp, &zv, JsValue::UNDEFINED), "method");
    throws(w::kalman("hybrid", JsValue::UNDEFINED, &zp, &zv, JsValue::UNDEFINED), "bad params");
    throws(w::kalman("hybrid", js(r#"{"dt_s": 0.05}"#), &zp, &zv, JsValue::UNDEFINED), "bad params");
    throws(w::kalman("hybrid", js(r#"{"dt_s": 0.05, "q": 1e-6, "d": 1e-4, "v": 9e-4, "psi": 1.5}"#), &zp, &zv, JsValue::UNDEFINED), "psi");
    throws(w::kalman("hybrid", js(r#"{"dt_s": 0.05, "q": 1e-6, "d": 1e-4, "v": 9e-4, "psi": 0.9, "p0": [1, -1, 1]}"#), &zp, &zv, JsValue::UNDEFINED), "p0");
    throws(w::kalman("hybrid", js(r#"{"dt_s": 0.05, "q": 1e-6, "d": 1e-4, "v": 9e-4, "psi": 0.9, "extra": 1}"#), &zp, &zv, JsValue::UNDEFINED), "unknown field");
    throws(w::kalman("hybrid", js(PARAMS), &zp, &zv[..10], JsValue::UNDEFINED), "");
    throws(w::kalman("hybrid", js(PARAMS), &[f64::NAN], &[0.0], JsValue::UNDEFINED), "finite");
    throws(w::kalman("hybrid", js(PARAMS), &zp, &zv, js(r#"["p", "sd_p"]"#)), "bad columns");
    bad_options(w::paper_sim, r#"{"steps": 0}"#, "steps");
    throws(w::paper_sim(js(r#"{"psi": 2}"#)), "psi");
    throws(w::paper_sim(js(r#"{"methods": ["best"]}"#)), "bad options");
    bad_options(w::paper_sim_csv, r#"{"steps": 0}"#, "steps");
    let bytes = log();
    bad_options(|o| w::filter_log(&bytes, o), r#"{"q": -1}"#, "q");
    throws(w::filter_log(&bytes, js(r#"{"models": {"north": {"sigma_m": 1, "beta_per_s": 0}}}"#)), "beta");
    throws(w::filter_log(&bytes, js(r#"{"vel_sigma_mps": {"up": -0.1}}"#)), "vel");
    throws(w::filter_log(&bytes, js(r#"{"p0": [1, 2]}"#)), "bad options");
    bad_options(|o| w::filter_log_csv(&bytes, o), r#"{"q": -1}"#, "q");
}

#[wasm_bindgen_test]
fn objects_that_are_not_json() {
    // undefined and a function stringify to no string, a cycle and a BigInt make JSON.stringify
    // throw: each is "bad params: not a JSON object", not a conversion failure.
    let cycle = js_sys::Object::new();
    js_sys::Reflect::set(&cycle, &"self".into(), &cycle).unwrap();
    let function = js_sys::Function::new_no_args("return 1");
    for v in [JsValue::UNDEFINED, function.into(), cycle.into(), js_sys::BigInt::from(1u64).into()] {
        throws(w::kalman("hybrid", v.clone(), &[0.0], &[0.0], JsValue::UNDEFINED), "bad params: not a JSON object");
        throws(w::simulate_model(v, 1.0, 10, 1), "bad model");
    }
}
