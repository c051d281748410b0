//! Exact maximum likelihood (src/ml) against independent references: the dense
//! multivariate-normal likelihood and Fisher information of tests/reference/ml_ref.py, the
//! simulator's true parameters (recovery, coverage over seeds), the AR(1) Cramér–Rao bound, the
//! issue's held-back case and the PSD fit on a record without gaps.

use gpsnoise::fit::{Kind, ModelChoice};
use gpsnoise::ml::{self, MlFit, MlModel, MlOptions, Order};
use gpsnoise::sim::{self, AxisModel};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

const CASES: [(&str, &str); 5] = [
    ("gm1", include_str!("data/expected/ml/gm1.json")),
    ("gm1_white", include_str!("data/expected/ml/gm1_white.json")),
    ("gm2", include_str!("data/expected/ml/gm2.json")),
    ("gm2_white", include_str!("data/expected/ml/gm2_white.json")),
    ("gm2_underdamped_white", include_str!("data/expected/ml/gm2_underdamped_white.json")),
];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn log_likelihood_and_information_equal_the_dense_reference() {
    for (name, text) in CASES {
        let doc: Value = serde_json::from_str(text).unwrap();
        let dt = doc["dt_s"].as_f64().unwrap();
        let x: Vec<f64> = doc["x"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap_or(f64::NAN)).collect();
        assert!(x.iter().any(|v| v.is_nan()), "{name}: the case has gaps");
        for e in doc["evaluations"].as_array().unwrap() {
            let m: AxisModel = serde_json::from_value(e["model"].clone()).unwrap();
            let l = ml::log_likelihood(&m, &x, dt).unwrap();
            let want = e["log_likelihood"].as_f64().unwrap();
            assert!(rel(l.log_likelihood, want) < 1e-9, "{name} {m:?}: ln L {} vs dense {want}", l.log_likelihood);
            assert!(rel(l.mean_m, e["mean_m"].as_f64().unwrap()) < 1e-9, "{name}: mean {}", l.mean_m);
            assert!(rel(l.mean_m_se, e["mean_m_se"].as_f64().unwrap()) < 1e-9, "{name}: mean se {}", l.mean_m_se);
            let kind = match (&m, m.white_m() > 0.0) {
                (AxisModel::Gm1 { .. }, false) => Kind::Gm1,
                (AxisModel::Gm1 { .. }, true) => Kind::Gm1White,
                (AxisModel::Gm2 { .. }, false) => Kind::Gm2,
                (AxisModel::Gm2 { .. }, true) => Kind::Gm2White,
            };
            let info = ml::fisher_information(kind, &m, &x, dt).unwrap();
            let fi = &e["fisher_information"];
            let names: Vec<&str> = fi["params"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
            assert_eq!(info.params, names, "{name}");
            let p = names.len();
            let want: Vec<f64> = fi["matrix"].as_array().unwrap().iter().flat_map(|r| r.as_array().unwrap().iter().map(|v| v.as_f64().unwrap())).collect();
            for i in 0..p {
                for j in 0..p {
                    let scale = (want[i * p + i] * want[j * p + j]).sqrt();
                    let d = (info.matrix[i * p + j] - want[i * p + j]).abs() / scale;
                    assert!(d < 1e-5, "{name}: information [{i}][{j}] {} vs dense {} ({d:.1e})", info.matrix[i * p + j], want[i * p + j]);
                }
            }
        }
    }
}
