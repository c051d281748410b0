//! Shared by the native golden test and the wasm test: the committed logs (real receivers' and
//! the simulated mixed-rate one) and their expected summaries (written by
//! tests/reference/summary_ref.py, an independent
//! implementation with pynmea2, pyproj and numpy), and the comparison.

#![allow(dead_code)]

use serde_json::Value;

/// (file name, log bytes, expected summary JSON)
pub const GOLDEN: &[(&str, &[u8], &str)] = &[
    ("aerorust_nmea1.log", include_bytes!("../data/logs/aerorust_nmea1.log"), include_str!("../data/expected/aerorust_nmea1.log.json")),
    ("google_MTV_ublox-F9K_20200206.nmea", include_bytes!("../data/logs/google_MTV_ublox-F9K_20200206.nmea"), include_str!("../data/expected/google_MTV_ublox-F9K_20200206.nmea.json")),
    ("gpsd_bt451.log", include_bytes!("../data/logs/gpsd_bt451.log"), include_str!("../data/expected/gpsd_bt451.log.json")),
    ("gpsd_com-1289.log", include_bytes!("../data/logs/gpsd_com-1289.log"), include_str!("../data/expected/gpsd_com-1289.log.json")),
    ("gpsd_ericsson-gru04-02-70sec.log", include_bytes!("../data/logs/gpsd_ericsson-gru04-02-70sec.log"), include_str!("../data/expected/gpsd_ericsson-gru04-02-70sec.log.json")),
    ("gpsd_firefly-II.log", include_bytes!("../data/logs/gpsd_firefly-II.log"), include_str!("../data/expected/gpsd_firefly-II.log.json")),
    ("gpsd_garmin48.log", include_bytes!("../data/logs/gpsd_garmin48.log"), include_str!("../data/expected/gpsd_garmin48.log.json")),
    ("gpsd_gpsdf.log", include_bytes!("../data/logs/gpsd_gpsdf.log"), include_str!("../data/expected/gpsd_gpsdf.log.json")),
    ("gpsd_nmea-rtk.log", include_bytes!("../data/logs/gpsd_nmea-rtk.log"), include_str!("../data/expected/gpsd_nmea-rtk.log.json")),
    ("gpsd_quectel-l76k-nmea.log", include_bytes!("../data/logs/gpsd_quectel-l76k-nmea.log"), include_str!("../data/expected/gpsd_quectel-l76k-nmea.log.json")),
    ("gpsd_skytraq-dgps.log", include_bytes!("../data/logs/gpsd_skytraq-dgps.log"), include_str!("../data/expected/gpsd_skytraq-dgps.log.json")),
    ("gpsd_st-teseo-liv4f.log", include_bytes!("../data/logs/gpsd_st-teseo-liv4f.log"), include_str!("../data/expected/gpsd_st-teseo-liv4f.log.json")),
    ("gpsd_telit-he910.log", include_bytes!("../data/logs/gpsd_telit-he910.log"), include_str!("../data/expected/gpsd_telit-he910.log.json")),
    ("gpsd_ublox-lea-5h.log", include_bytes!("../data/logs/gpsd_ublox-lea-5h.log"), include_str!("../data/expected/gpsd_ublox-lea-5h.log.json")),
    ("gpsd_ublox-zed-f9p_hpg1.11.log", include_bytes!("../data/logs/gpsd_ublox-zed-f9p_hpg1.11.log"), include_str!("../data/expected/gpsd_ublox-zed-f9p_hpg1.11.log.json")),
    ("sim_10hz_rmc_1hz_gga.nmea", include_bytes!("../data/logs/sim_10hz_rmc_1hz_gga.nmea"), include_str!("../data/expected/sim_10hz_rmc_1hz_gga.nmea.json")),
];

/// Maps whose key sets must be equal, not only contain the expected keys.
const EXACT_MAPS: [&str; 3] = ["sentences", "rejected", "not_used"];

fn close(key: &str, want: f64, got: f64) -> bool {
    if key.ends_with("_deg") {
        // 1e-10 degree is about 10 micrometres on the ground.
        return (want - got).abs() <= 1e-10;
    }
    // Means about a mean reference are zero up to rounding (1e-9 m of 1e6 m coordinates).
    (want - got).abs() <= 1e-6_f64.max(1e-9 * want.abs())
}

/// Compares `got` against `want` (every key of `want` must be in `got` and agree; floats within
/// the tolerance above). Returns the differences as readable lines.
pub fn compare(path: &str, want: &Value, got: &Value, out: &mut Vec<String>) {
    match (want, got) {
        (Value::Object(w), Value::Object(g)) => {
            let key = path.rsplit('.').next().unwrap_or("");
            if EXACT_MAPS.contains(&key) {
                let wk: Vec<_> = w.keys().collect();
                let gk: Vec<_> = g.keys().collect();
                if wk != gk {
                    out.push(format!("{path}: keys {wk:?} != {gk:?}"));
                }
            }
            for (k, wv) in w {
                if path.is_empty() && k == "file" {
                    continue;
                }
                let p = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
                match g.get(k) {
                    Some(gv) => compare(&p, wv, gv, out),
                    None => out.push(format!("{p}: missing (want {wv})")),
                }
            }
        }
        (Value::Number(w), Value::Number(g)) => {
            let (w, g) = (w.as_f64().unwrap(), g.as_f64().unwrap());
            let key = path.rsplit('.').next().unwrap_or("");
            if !close(key, w, g) {
                out.push(format!("{path}: want {w}, got {g} (diff {:e})", g - w));
            }
        }
        (w, g) if w == g => {}
        (w, g) => out.push(format!("{path}: want {w}, got {g}")),
    }
}

/// Checks every golden log; returns all differences.
pub fn check_all() -> Vec<String> {
    GOLDEN.iter().flat_map(|(name, bytes, expected)| check(name, bytes, expected)).collect()
}

/// Summarises one golden log with the library and returns the differences.
pub fn check(name: &str, bytes: &[u8], expected: &str) -> Vec<String> {
    let want: Value = serde_json::from_str(expected).expect("expected JSON parses");
    let (summary, _) = gpsnoise::summarize_bytes(bytes, &gpsnoise::LogOptions::default());
    let got = serde_json::to_value(&summary).expect("summary serialises");
    let mut out = Vec::new();
    compare("", &want, &got, &mut out);
    out.into_iter().map(|d| format!("{name}: {d}")).collect()
}
