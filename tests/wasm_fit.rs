//! The fit checks of tests/fit.rs in WebAssembly (headless Node): known parameters recovered
//! within honest standard errors, simulated logs identified, untrustworthy fits flagged; and
//! the binding's `analyze` object equals the core's.
#![cfg(target_arch = "wasm32")]

mod fit_checks;
use fit_checks as c;

use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn sampled_spectra_are_right() {
    c::sampled_spectra_are_right();
}

#[wasm_bindgen_test]
fn gm1_recovered_with_honest_errors() {
    c::gm1_recovered_with_honest_errors(40);
}

#[wasm_bindgen_test]
fn gm2_recovered_with_honest_errors() {
    c::gm2_recovered_with_honest_errors(30);
}

#[wasm_bindgen_test]
fn simulated_logs_are_identified_and_flags_raised() {
    c::simulated_logs_are_identified();
    c::untrustworthy_fits_are_flagged();
    c::fit_matches_curve_fit();
}

#[wasm_bindgen_test]
fn binding_analyze_equals_the_core() {
    let o = gpsnoise::sim::SimOptions { hours: 3.0, ..Default::default() };
    let (bytes, _) = gpsnoise::sim::simulate(&o);
    let js = gpsnoise::wasm::analyze(&bytes, JsValue::UNDEFINED).unwrap();
    let got: serde_json::Value = serde_json::from_str(&String::from(js_sys::JSON::stringify(&js).unwrap())).unwrap();
    let want = serde_json::to_value(gpsnoise::analyze::analyze(&bytes, &Default::default())).unwrap();
    // wasm's libm differs from the native one in the last bits: equal to 1e-9.
    let mut diffs = Vec::new();
    for axis in ["north", "east", "up"] {
        for k in ["sigma_m", "beta_per_s", "sigma_m_se", "beta_per_s_se", "white_m"] {
            // A value with no standard error (NaN) is null in both.
            match (got["fits"][axis]["gm1"][k].as_f64(), want["fits"][axis]["gm1"][k].as_f64()) {
                (Some(g), Some(w)) if (g - w).abs() <= 1e-9 * w.abs().max(1e-12) => {}
                (None, None) => {}
                (g, w) => diffs.push(format!("{axis} {k}: {g:?} vs {w:?}")),
            }
        }
        assert_eq!(got["fits"][axis]["selected"], want["fits"][axis]["selected"]);
        // The first-order fit's warnings by code (their numbers may differ in the last digits).
        let gm1_codes = |v: &serde_json::Value| v["fits"][axis]["warnings"].as_array().unwrap().iter().filter(|w| w["model"] == "gm1").map(|w| w["code"].clone()).collect::<Vec<_>>();
        assert_eq!(gm1_codes(&got), gm1_codes(&want), "{axis}: the first-order warnings");
    }
    assert!(diffs.is_empty(), "{diffs:?}");
    assert_eq!(got["velocity_noise"]["east"]["flat"], want["velocity_noise"]["east"]["flat"]);
    let bad = js_sys::JSON::parse(r#"{"psd": {"nperseg": 1024}, "fitt": {}}"#).unwrap();
    assert!(gpsnoise::wasm::analyze(&bytes, bad).is_err(), "a misspelt option is refused");
}

/// The binding's `table2` against the paper's Table 2 as printed (σ m, β /s per axis).
#[wasm_bindgen_test]
fn binding_table2_is_the_papers() {
    let js = gpsnoise::wasm::table2().unwrap();
    let t: serde_json::Value = serde_json::from_str(&String::from(js_sys::JSON::stringify(&js).unwrap())).unwrap();
    for (axis, sigma, beta) in [("north", 4.053, 0.0023), ("east", 3.023, 0.0020), ("up", 10.93, 0.0016)] {
        assert_eq!((t[axis]["sigma_m"].as_f64(), t[axis]["beta_per_s"].as_f64()), (Some(sigma), Some(beta)), "{axis}");
    }
    assert_eq!(t["vel_sigma_mps"].as_f64(), Some(0.03));
}

#[wasm_bindgen_test]
fn binding_simulate_beside_equals_the_core_on_the_mixed_rate_log() {
    use gpsnoise::analyze;
    use js_sys::Reflect;
    let bytes = include_bytes!("data/logs/sim_10hz_rmc_1hz_gga.nmea");
    let a_js = gpsnoise::wasm::analyze(bytes, JsValue::UNDEFINED).unwrap();
    let a = analyze::analyze(bytes, &Default::default());
    let (summary, series) = gpsnoise::summarize_bytes(bytes, &Default::default());
    for axis in [gpsnoise::series::Axis::North, gpsnoise::series::Axis::East, gpsnoise::series::Axis::Up] {
        let name = axis.name();
        let g = gpsnoise::grid::axis_on_grid(&summary, &series, axis).unwrap();
        let fit_js = Reflect::get(&Reflect::get(&a_js, &"fits".into()).unwrap(), &name.into()).unwrap();
        let r = &a.fits[name];
        let seed = r.simulation.as_ref().unwrap().seed;
        let js = gpsnoise::wasm::simulate_beside(fit_js, &g.values, g.dt_s, seed).unwrap();
        assert_eq!(Reflect::get(&js, &"model".into()).unwrap().as_string().as_deref(), r.fit.selected.map(|k| k.code()), "{name}");
        let got = js_sys::Float64Array::new(&Reflect::get(&js, &"values".into()).unwrap()).to_vec();
        let want = analyze::simulate_beside(r.fit.selected_model().unwrap(), &g.values, g.dt_s, seed);
        assert_eq!(got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), want.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), "{name}");
    }
    let none = js_sys::JSON::parse(r#"{"selected": null, "gm1": null, "gm2": null}"#).unwrap();
    assert!(gpsnoise::wasm::simulate_beside(none, &[1.0; 10], 1.0, 0).unwrap().is_null(), "no model selected: null");
    let bad = js_sys::JSON::parse(r#"{"selected": "gm1", "gm1": {"sigma_m": 1, "beta_per_s": -1}}"#).unwrap();
    assert!(gpsnoise::wasm::simulate_beside(bad, &[1.0; 10], 1.0, 0).is_err(), "a bad model is an error");
    // ML beside the PSD fit arrives through the binding, equal to the core in this build and
    // to the native build's within the search's tolerance (fit_checks).
    let got: serde_json::Value = serde_json::from_str(&String::from(js_sys::JSON::stringify(&a_js).unwrap())).unwrap();
    let want = serde_json::to_value(&a).unwrap();
    // Equal but for the last bit that serde_json's parsing of JSON.stringify's text may change.
    fn same(a: &serde_json::Value, b: &serde_json::Value, at: &str) {
        use serde_json::Value::*;
        match (a, b) {
            (Number(x), Number(y)) => {
                let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
                assert!((x - y).abs() <= 1e-14 * y.abs(), "{at}: {x} vs {y}");
            }
            (Array(x), Array(y)) => {
                assert_eq!(x.len(), y.len(), "{at}");
                x.iter().zip(y).enumerate().for_each(|(i, (x, y))| same(x, y, &format!("{at}[{i}]")));
            }
            (Object(x), Object(y)) => {
                assert_eq!(x.keys().collect::<Vec<_>>(), y.keys().collect::<Vec<_>>(), "{at}");
                x.iter().for_each(|(k, v)| same(v, &y[k], &format!("{at}.{k}")));
            }
            _ => assert_eq!(a, b, "{at}"),
        }
    }
    for axis in ["north", "east", "up"] {
        same(&got["fits"][axis]["ml"], &want["fits"][axis]["ml"], &format!("{axis}.ml"));
        same(&got["fits"][axis]["method_used"], &want["fits"][axis]["method_used"], &format!("{axis}.method_used"));
        same(&got["fits"][axis]["curves"]["ml"], &want["fits"][axis]["curves"]["ml"], &format!("{axis}.curves.ml"));
    }
    c::ml_in_analyze_equals_the_native_build(&got);
    let off = gpsnoise::wasm::analyze(bytes, js_sys::JSON::parse(r#"{"ml": false}"#).unwrap()).unwrap();
    let off: serde_json::Value = serde_json::from_str(&String::from(js_sys::JSON::stringify(&off).unwrap())).unwrap();
    assert!(off["fits"]["north"]["ml"].is_null(), "ml: false skips ML");
}
