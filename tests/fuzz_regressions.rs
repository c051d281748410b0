//! What the fuzzers found (docs/fuzzing.md), each a named test: the input libFuzzer wrote,
//! kept in tests/data/fuzz/, replayed through its target's property, and the fault itself
//! checked directly.

use gpsnoise::codes::WarningCode;
use gpsnoise::ml::{fit_ml, MlOptions};

fn input(name: &str) -> Vec<u8> {
    std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz").join(name)).unwrap()
}

/// `series`, 2026-12-15: an interval of `f64::MIN_POSITIVE` s made 10π/Δt infinite, so ML's
/// grid of first-order rates (four per decade up to that bound) never ended: the process grew
/// to 22 GB and was killed. Now such an interval is refused with `interval_invalid`.
#[test]
fn series_ml_interval_min_positive() {
    gpsnoise::fuzzing::series(&input("series_ml_interval_min_positive.bin"));
    let x: Vec<f64> = (0..200).map(|k| (k as f64 * 0.3).sin() + (k % 7) as f64 * 0.1).collect();
    for dt_s in [f64::MIN_POSITIVE, 1e-310, 1e308] {
        let fit = fit_ml(&x, dt_s, &MlOptions::default());
        assert!(fit.models.is_empty(), "dt {dt_s}: {:?}", fit.models);
        assert!(fit.warnings.iter().any(|w| w.code == WarningCode::IntervalInvalid), "dt {dt_s}: {:?}", fit.warnings);
    }
}
