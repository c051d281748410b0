//! `gpsnoise series` (the per-epoch export, `export::epoch_table`) against the independent
//! reference tests/reference/series_ref.py (pynmea2 field layout, pyproj, numpy), whose CSVs are
//! in tests/data/expected/series/.

use gpsnoise::export::{epoch_table, COLUMNS};

const CASES: [(&str, &[u8], &str); 4] = [
    ("gpsd_skytraq-dgps.log", include_bytes!("data/logs/gpsd_skytraq-dgps.log"), include_str!("data/expected/series/gpsd_skytraq-dgps.log.csv")),
    ("gpsd_st-teseo-liv4f.log", include_bytes!("data/logs/gpsd_st-teseo-liv4f.log"), include_str!("data/expected/series/gpsd_st-teseo-liv4f.log.csv")),
    ("gpsd_quectel-l76k-nmea.log", include_bytes!("data/logs/gpsd_quectel-l76k-nmea.log"), include_str!("data/expected/series/gpsd_quectel-l76k-nmea.log.csv")),
    (
        "google_MTV_ublox-F9K_20200206.nmea",
        include_bytes!("data/logs/google_MTV_ublox-F9K_20200206.nmea"),
        include_str!("data/expected/series/google_MTV_ublox-F9K_20200206.nmea.csv"),
    ),
];

fn same(col: &str, want: &str, got: &str) -> bool {
    if want == got {
        return true;
    }
    let (Ok(w), Ok(g)) = (want.parse::<f64>(), got.parse::<f64>()) else { return false };
    let tol = if col.ends_with("_deg") { 1e-10 } else { 1e-6_f64.max(1e-9 * w.abs()) };
    (w - g).abs() <= tol
}

#[test]
fn the_csv_equals_the_independent_reference() {
    for (name, bytes, want) in CASES {
        let log = gpsnoise::epochs::read(bytes, Default::default());
        let (_, s) = gpsnoise::series::summarize(&log, None);
        let got = epoch_table(&log, &s).to_csv();
        let (want, got): (Vec<&str>, Vec<&str>) = (want.lines().collect(), got.lines().collect());
        assert_eq!(got[0], COLUMNS.join(","), "{name}: header");
        assert_eq!(want[0], got[0], "{name}: header");
        assert_eq!(want.len(), got.len(), "{name}: rows");
        let mut filled = [0usize; COLUMNS.len()];
        for (r, (w, g)) in want.iter().zip(&got).enumerate().skip(1) {
            let (w, g): (Vec<&str>, Vec<&str>) = (w.split(',').collect(), g.split(',').collect());
            assert_eq!(w.len(), COLUMNS.len(), "{name} row {r}");
            for (i, col) in COLUMNS.iter().enumerate() {
                assert!(same(col, w[i], g[i]), "{name} row {r} {col}: reference {:?}, gpsnoise {:?}", w[i], g[i]);
                filled[i] += !g[i].is_empty() as usize;
            }
        }
        // Not vacuous: the quality columns hold values (C/N0 needs GSA and GSV matched).
        let at = |c: &str| filled[COLUMNS.iter().position(|x| *x == c).unwrap()];
        assert!(at("satellites_used") > 0 && at("hdop") > 0 && at("cn0_mean_dbhz") > 0, "{name}: {filled:?}");
        if name.contains("skytraq") || name.contains("teseo") {
            assert!(at("gst_sigma_north_m") > 0, "{name}: GST");
        }
    }
}
