//! Issue 12's truth through the JavaScript binding (headless Node): `TruthReader` in chunks,
//! `LogReader.setTruth` and `Truth.summarize` give the F9K drive's errors against the SPAN as
//! the independent reference (tests/reference/truth_span_ref.py) has them, as natively.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

const LOG: &[u8] = include_bytes!("data/logs/google_MTV_ublox-F9K_20200206.nmea");
const SPAN: &[u8] = include_bytes!("data/logs/google_MTV_SPAN_reference_20200206.gga");

fn js_to_json(v: &JsValue) -> serde_json::Value {
    let s: String = js_sys::JSON::stringify(v).unwrap().into();
    serde_json::from_str(&s).unwrap()
}

fn close(what: &str, got: &serde_json::Value, want: &serde_json::Value) {
    let (g, w) = (got.as_f64().unwrap(), want.as_f64().unwrap());
    assert!((g - w).abs() <= 1e-6, "{what}: {g} against {w}");
}

#[wasm_bindgen_test]
fn the_binding_aligns_the_f9k_to_the_span_like_the_reference() {
    let want: serde_json::Value = serde_json::from_str(include_str!("data/expected/truth/f9k_span.json")).unwrap();
    let mut tr = gpsnoise::wasm::TruthReader::new("span.gga".into(), JsValue::UNDEFINED).unwrap();
    for c in SPAN.chunks(4099) {
        tr.feed(c).unwrap();
    }
    let truth = tr.finish().unwrap();
    assert_eq!(js_to_json(&truth.describe().unwrap())["format"], "nmea");
    let mut r = gpsnoise::wasm::LogReader::new(JsValue::UNDEFINED).unwrap();
    for c in LOG.chunks(100_003) {
        r.feed(c).unwrap();
    }
    r.set_truth(&truth);
    let res = r.finish().unwrap();
    let summary = js_to_json(&js_sys::Reflect::get(&res, &"summary".into()).unwrap());
    let t = &summary["truth"];
    assert_eq!((t["file"].as_str(), &t["matched"], &t["velocity"]), (Some("span.gga"), &want["matched"], &serde_json::json!("differences")));
    assert_eq!(summary["reference"]["kind"], "truth");
    close("along", &t["offsets"]["along_track_m"], &want["offsets"]["along_track_m"]);
    close("cep50", &summary["position"]["cep50_m"], &want["removed"]["cep50_m"]);
    close("cep95", &summary["position"]["cep95_m"], &want["removed"]["cep95_m"]);
    let epochs = js_sys::Reflect::get(&res, &"epochs".into()).unwrap();
    let bound: js_sys::Float64Array = js_sys::Reflect::get(&epochs, &"truth_bound_m".into()).unwrap().into();
    assert_eq!(bound.length() as u64, want["matched"].as_u64().unwrap());
    // The Truth's own summarize is the same object.
    assert_eq!(js_to_json(&truth.summarize(LOG, JsValue::UNDEFINED).unwrap()), summary);
}
