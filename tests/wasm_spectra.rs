//! The spectra checks of tests/spectra.rs, run in WebAssembly (headless Node): the same
//! scipy/allantools vectors, Parseval, Monte Carlo bands and planner values; plus the binding's
//! objects equal the core's.
#![cfg(target_arch = "wasm32")]

mod spectra_checks;
use spectra_checks as c;

use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn welch_matches_scipy() {
    c::welch_matches_scipy();
    c::overlap_fraction_rounds_like_scipy();
}

#[wasm_bindgen_test]
fn allan_and_acf_match_allantools_and_numpy() {
    c::allan_matches_allantools();
    c::acf_matches_numpy();
}

#[wasm_bindgen_test]
fn psd_integrates_to_the_variance() {
    c::psd_integrates_to_the_variance();
}

#[wasm_bindgen_test]
fn confidence_bands_hold_on_simulated_gm1() {
    c::confidence_bands_hold_on_simulated_gm1(10);
}

#[wasm_bindgen_test]
fn gaps_and_log_bins() {
    c::gaps_split_runs();
    c::log_bins_bias_is_accounted_for(1000);
}

#[wasm_bindgen_test]
fn planner_and_simulator() {
    c::planner_matches_hand_derivations();
    c::beta_planner_agrees_with_monte_carlo(200);
    c::allan_matches_analytic_curves();
    c::gm2_simulator_matches_eq_10();
}

fn get(o: &JsValue, k: &str) -> JsValue {
    js_sys::Reflect::get(o, &JsValue::from_str(k)).unwrap()
}

fn floats(v: &JsValue) -> Vec<f64> {
    js_sys::Float64Array::new(v).to_vec()
}

#[wasm_bindgen_test]
fn binding_returns_the_core_objects() {
    let (_, csv, _) = c::REFERENCES[0];
    let x = c::read_csv(csv);
    let opts = js_sys::JSON::parse(r#"{"nperseg": 1024, "window": "rect", "overlap": 0}"#).unwrap();
    let js = gpsnoise::wasm::psd(&x, 1.0, opts).unwrap();
    let core = gpsnoise::psd::welch(&x, 1.0, &gpsnoise::psd::PsdOptions { nperseg: Some(1024), window: gpsnoise::psd::Window::Rect, overlap: 0.0, ..Default::default() }).unwrap();
    assert_eq!(floats(&get(&js, "psd")), core.psd);
    assert_eq!(floats(&get(&js, "ci_high")), core.ci_high);
    assert_eq!(floats(&get(&get(&js, "bins"), "log_bias")), core.bins.log_bias);
    assert_eq!(get(&js, "n_segments").as_f64(), Some(core.n_segments as f64));
    assert_eq!(get(&js, "window").as_string().as_deref(), Some("rect"));
    // Unknown options are refused with a message, not ignored.
    let bad = js_sys::JSON::parse(r#"{"max_lag": 200}"#).unwrap();
    assert!(gpsnoise::wasm::acf(&x, 1.0, bad).is_err());
    // Gaps through onGrid: a missing epoch becomes NaN.
    let g = gpsnoise::wasm::on_grid(&[0.0, 1.0, 3.0], &[1.0, 2.0, 3.0], 1.0).unwrap().to_vec();
    assert!(g.len() == 4 && g[2].is_nan());
    let plan = gpsnoise::wasm::plan(js_sys::JSON::parse(r#"{"model":"gm1","beta_per_s":0.0023,"eps_b":0.01,"eps_r":0.2}"#).unwrap()).unwrap();
    assert_eq!(get(&plan, "n_segments").as_f64(), Some(25.0));
}
