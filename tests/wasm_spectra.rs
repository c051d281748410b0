//! The spectra checks of tests/spectra.rs, run in WebAssembly (headless Node): the same
//! scipy/allantools vectors, Parseval, Monte Carlo bands and planner values; plus the binding's
//! objects equal the core's.
#![cfg(target_arch = "wasm32")]

mod spectra_checks;
use spectra_checks as c;

use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn welch_matches_scipy() {
    c::welch_matches_scipy();
    c::overlap_fraction_rounds_like_scipy();
    c::bridged_welch_matches_scipy();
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

#[wasm_bindgen_test]
fn binding_axis_on_grid_equals_the_core_on_the_mixed_rate_log() {
    // The page's path: the series from LogReader, each column through axisOnGrid, against the
    // core's grid of the same log (10 Hz RMC, 1 Hz GGA).
    use gpsnoise::series::Axis;
    let bytes = include_bytes!("data/logs/sim_10hz_rmc_1hz_gga.nmea");
    let (summary, series) = gpsnoise::summarize_bytes(bytes, &Default::default());
    let mut r = gpsnoise::wasm::LogReader::new(JsValue::UNDEFINED).unwrap();
    r.feed(bytes).unwrap();
    let read = get(&r.finish().unwrap(), "series");
    let t_s = floats(&get(&read, "t_s"));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    for (axis, key, dt_s) in [(Axis::North, "north_m", 0.1), (Axis::East, "east_m", 0.1), (Axis::Up, "up_m", 1.0), (Axis::VelNorth, "vel_north_mps", 0.1), (Axis::VelEast, "vel_east_mps", 0.1), (Axis::VelUp, "vel_up_mps", 0.0)] {
        let core = gpsnoise::grid::axis_on_grid(&summary, &series, axis);
        let js = gpsnoise::wasm::axis_on_grid(&t_s, &floats(&get(&read, key)), summary.interval_s, axis.name());
        match (core, js) {
            (Ok(c), Ok(j)) => {
                assert_eq!(c.dt_s, dt_s, "{key}: the axis' own interval");
                assert_eq!(get(&j, "dt_s").as_f64(), Some(c.dt_s), "{key}");
                assert_eq!(get(&j, "off_grid").as_f64(), Some(c.off_grid as f64), "{key}");
                assert_eq!(bits(&floats(&get(&j, "values"))), bits(&c.values), "{key}");
            }
            (Err(c), Err(j)) => {
                let message = js_sys::Error::from(JsValue::from(j)).message();
                assert_eq!(String::from(message), c, "{key}");
                assert_eq!(axis, Axis::VelUp, "{key}: {c}");
            }
            (c, j) => panic!("{key}: core {:?}, binding {:?}", c.map(|g| g.dt_s), j.map(|_| "a grid").map_err(|_| "an error")),
        }
    }
    assert!(gpsnoise::wasm::axis_on_grid(&t_s, &t_s, summary.interval_s, "height").is_err(), "an unknown axis is refused");
}

/// A simulated log (`opts` JSON) as a Uint8Array, and its bytes.
fn simulated(opts: &str) -> (js_sys::Uint8Array, Vec<u8>) {
    let bytes = gpsnoise::wasm::simulate_log(js_sys::JSON::parse(opts).unwrap()).unwrap().to_vec();
    (js_sys::Uint8Array::from(bytes.as_slice()), bytes)
}

fn array(items: &[JsValue]) -> js_sys::Array {
    items.iter().collect()
}

#[wasm_bindgen_test]
fn rate_groups_group_logs_by_interval() {
    let dt = array(&[1.0.into(), 1.0.into(), 0.2.into(), JsValue::NULL, 0.2.into()]);
    let groups: String = js_sys::JSON::stringify(&gpsnoise::wasm::rate_groups(dt).unwrap()).unwrap().into();
    assert_eq!(groups, "[[0,1],[2,4],[3]]");
}

#[wasm_bindgen_test]
fn spectra_ensemble_pools_every_logs_segments() {
    // A log pooled with itself: the same spectrum as its own at the same segment length, with
    // twice the segments (independent of the pooling code: the one-log Welch of the core).
    let (a, bytes) = simulated(r#"{"hours": 0.5, "seed": 4}"#);
    let names = array(&["a.nmea".into(), "a-again.nmea".into()]);
    let axes = array(&["north".into(), "vel-north".into()]);
    let out = gpsnoise::wasm::spectra_ensemble(array(&[a.clone().into(), a.clone().into()]), names, JsValue::UNDEFINED, "psd", axes, JsValue::UNDEFINED).unwrap();
    let (summary, series) = gpsnoise::summarize_bytes(&bytes, &Default::default());
    let g = gpsnoise::grid::axis_on_grid(&summary, &series, gpsnoise::series::Axis::parse("north").unwrap()).unwrap();
    let pooled = get(&out, "north");
    let nperseg = get(&pooled, "nperseg").as_f64().unwrap() as usize;
    let own = gpsnoise::psd::welch(&g.values, g.dt_s, &gpsnoise::psd::PsdOptions { nperseg: Some(nperseg), ..Default::default() }).unwrap();
    assert_eq!(get(&pooled, "n_segments").as_f64(), Some(2.0 * own.n_segments as f64));
    let s = floats(&get(&pooled, "psd"));
    assert_eq!(s.len(), own.psd.len());
    for (x, y) in s.iter().zip(&own.psd) {
        assert!((x - y).abs() <= 1e-9 * y.abs(), "pooled {x} against own {y}");
    }
    assert!(get(&get(&out, "vel-north"), "n_segments").as_f64().unwrap() > 0.0);

    // Logs at two rates are refused, each named with its rate.
    let (fast, _) = simulated(r#"{"hours": 0.1, "rate_hz": 5, "seed": 5}"#);
    let two = gpsnoise::wasm::spectra_ensemble(array(&[a.into(), fast.into()]), array(&["a.nmea".into(), "fast.nmea".into()]), JsValue::UNDEFINED, "allan", array(&["up".into()]), JsValue::UNDEFINED);
    let message: String = JsValue::from(two.err().expect("two rates refused")).unchecked_into::<js_sys::Error>().message().into();
    assert!(message.contains("a.nmea 1 Hz") && message.contains("fast.nmea 5 Hz"), "{message}");
}
