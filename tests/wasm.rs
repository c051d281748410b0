//! The core in WebAssembly (headless Node, via wasm-bindgen-test-runner): the same golden logs
//! must give the same summaries as the independent reference, through the core and through the
//! JavaScript binding (`summarize`, `LogReader`), as they do natively.
#![cfg(target_arch = "wasm32")]

mod common;

use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn core_in_wasm_matches_the_independent_reference() {
    let diffs = common::check_all();
    assert!(diffs.is_empty(), "{} differences:\n{}", diffs.len(), diffs.join("\n"));
}

fn js_to_json(v: &JsValue) -> serde_json::Value {
    let s: String = js_sys::JSON::stringify(v).unwrap().into();
    serde_json::from_str(&s).unwrap()
}

#[wasm_bindgen_test]
fn binding_returns_the_cli_object() {
    let mut diffs = Vec::new();
    for (name, bytes, expected) in common::GOLDEN {
        let want: serde_json::Value = serde_json::from_str(expected).unwrap();
        let got = js_to_json(&gpsnoise::wasm::summarize(bytes, JsValue::UNDEFINED).unwrap());
        common::compare("", &want, &got, &mut diffs);
        // Chunked reading through the binding gives the same summary object.
        let mut r = gpsnoise::wasm::LogReader::new(JsValue::UNDEFINED).unwrap();
        for c in bytes.chunks(100_003) {
            r.feed(c).unwrap();
        }
        let res = r.finish().unwrap();
        let summary = js_sys::Reflect::get(&res, &"summary".into()).unwrap();
        assert_eq!(js_to_json(&summary), got, "{name}: LogReader and summarize differ");
        let series = js_sys::Reflect::get(&res, &"series".into()).unwrap();
        let north: js_sys::Float64Array = js_sys::Reflect::get(&series, &"north_m".into()).unwrap().into();
        assert_eq!(north.length() as u64, want["fixed_epochs"].as_u64().unwrap(), "{name}");
    }
    assert!(diffs.is_empty(), "{}", diffs.join("\n"));
}

#[wasm_bindgen_test]
fn simulated_log_reads_back_in_wasm() {
    let opts = js_sys::Object::new();
    js_sys::Reflect::set(&opts, &"hours".into(), &JsValue::from_f64(0.5)).unwrap();
    let bytes = gpsnoise::wasm::simulate_log(opts.into()).unwrap().to_vec();
    let (s, _) = gpsnoise::summarize_bytes(&bytes, &Default::default());
    assert_eq!((s.epochs, s.fixed_epochs, s.lines, s.used), (1800, 1800, 3600, 3600));
    assert!(s.rejected.is_empty() && s.not_used.is_empty());
}

#[wasm_bindgen_test]
fn simulated_log_with_slower_heights_in_wasm() {
    let opts = js_sys::JSON::parse(r#"{"hours": 0.05, "rate_hz": 10, "gga_rate_hz": 1}"#).unwrap();
    let bytes = gpsnoise::wasm::simulate_log(opts).unwrap().to_vec();
    let (s, _) = gpsnoise::summarize_bytes(&bytes, &Default::default());
    assert_eq!((s.epochs, s.sentences["RMC"], s.sentences["GGA"]), (1800, 1800, 180));
    let bad = js_sys::JSON::parse(r#"{"rate_hz": 10, "gga_rate_hz": 4}"#).unwrap();
    assert!(gpsnoise::wasm::simulate_log(bad).is_err(), "a GGA rate that does not divide the rate");
}
