//! The Kalman filters in WebAssembly (headless Node, via wasm-bindgen-test-runner): the same
//! independent checks as tests/kalman.rs (joint-Gaussian conditional mean and covariance,
//! FilterPy / numpy reference vectors, Riccati steady state), and the JavaScript binding
//! (`kalman`, `paperSim`) against the core.
#![cfg(target_arch = "wasm32")]

mod kalman_common;

use gpsnoise::kalman::paper::{self, PaperSimOptions};
use gpsnoise::kalman::{self, AxisModel, Method, Prior, Setup};
use js_sys::{Float64Array, Object, Reflect};
use kalman_common::{batch, paper_lgm, PAPER};
use nalgebra::DVector;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

fn setup() -> Setup {
    Setup { model: AxisModel::PAPER, prior: Prior::default(), eps: 0.0 }
}

fn sim(seed: u64, steps: usize) -> (Vec<f64>, Vec<f64>) {
    let (_, zp, zv) = paper::simulate_truth(&PaperSimOptions { seed, steps, ..Default::default() }).unwrap();
    (zp, zv)
}

#[wasm_bindgen_test]
fn wasm_hybrid_and_bryson_henrikson_equal_the_joint_gaussian() {
    let (z_pos, z_vel) = sim(7, 300);
    let z: Vec<DVector<f64>> = z_pos.iter().zip(&z_vel).map(|(&p, &v)| DVector::from_column_slice(&[p, v])).collect();
    let b = batch(&paper_lgm(&PAPER, [0.0; 3], [1.0, 0.01, 1e-4]), &z, false);
    for m in [Method::Hybrid, Method::BrysonHenrikson] {
        let mut f = kalman::filter(m, &setup());
        let (mut wx, mut wp) = (0.0f64, 0.0f64);
        for (k, (&zp, &zv)) in z_pos.iter().zip(&z_vel).enumerate() {
            let s = f.step([zp, zv]).unwrap();
            let (mean, c) = &b.filtered[k];
            for i in 0..3 {
                wx = wx.max((s.x[i] - mean[i]).abs() / c[(i, i)].sqrt());
                for j in 0..3 {
                    wp = wp.max((s.p3[(i, j)] - c[(i, j)]).abs() / (c[(i, i)] * c[(j, j)]).sqrt());
                }
            }
        }
        assert!(wx < 1e-9 && wp < 1e-9, "wasm {}: vs joint-Gaussian conditional mean {wx:e} sd, covariance {wp:e}", m.name());
    }
    // The printed R and S do not.
    let mut f = kalman::filter(Method::HybridPrinted, &setup());
    let mut wx = 0.0f64;
    for (k, (&zp, &zv)) in z_pos.iter().zip(&z_vel).enumerate() {
        let s = f.step([zp, zv]).unwrap();
        let (mean, c) = &b.filtered[k];
        wx = wx.max((s.x[0] - mean[0]).abs() / c[(0, 0)].sqrt());
    }
    assert!(wx > 1e-3, "wasm printed R, S vs joint Gaussian: {wx:e} sd, should be far off");
}

#[wasm_bindgen_test]
fn wasm_filters_match_filterpy_update_correlated_and_numpy_batch() {
    let diffs = kalman_common::check_filterpy();
    assert!(diffs.is_empty(), "wasm core vs FilterPy / numpy reference:\n{}", diffs.join("\n"));
}

#[wasm_bindgen_test]
fn wasm_steady_state_gain_equals_scipy_riccati() {
    let (k_scipy, _) = kalman_common::scipy_riccati();
    let mut f = kalman::filter(Method::Hybrid, &setup());
    let steps = 10_000_000;
    for _ in 1..steps {
        f.feed([0.0, 0.0]).unwrap();
    }
    let k = f.step([0.0, 0.0]).unwrap().gain;
    let scale = k_scipy.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for i in 0..8 {
        assert!((k[i] - k_scipy[i]).abs() < 1e-9 * scale, "wasm hybrid gain[{i}] after 10⁷ steps {} vs scipy solve_discrete_are {}", k[i], k_scipy[i]);
    }
}

fn get(o: &JsValue, k: &str) -> JsValue {
    Reflect::get(o, &k.into()).unwrap()
}

fn arr(o: &JsValue, k: &str) -> Vec<f64> {
    Float64Array::from(get(o, k)).to_vec()
}

#[wasm_bindgen_test]
fn binding_kalman_returns_the_core_estimates() {
    let (z_pos, z_vel) = sim(3, 2000);
    let params = Object::new();
    for (k, v) in [("dt_s", 0.05), ("q", 1e-6), ("d", 1e-4), ("v", 9e-4), ("psi", 0.999925)] {
        Reflect::set(&params, &k.into(), &v.into()).unwrap();
    }
    for m in Method::ALL {
        let got: JsValue = gpsnoise::wasm::kalman(m.name(), params.clone().into(), &z_pos, &z_vel, JsValue::UNDEFINED).unwrap().into();
        let s = Setup { eps: kalman::DEFAULT_EPS, ..setup() };
        let want = kalman::run(m, &s, &z_pos, &z_vel).unwrap();
        for (k, w) in [("p", &want.p), ("v", &want.v), ("a", &want.a), ("var_p", &want.var_p), ("var_v", &want.var_v), ("var_a", &want.var_a)] {
            assert_eq!(&arr(&got, k), w, "binding kalman({}) {k} vs core run", m.name());
        }
    }
    // Only the columns asked for: the same numbers, the others empty.
    let cols = js_sys::Array::of2(&"p".into(), &"var_p".into());
    let got: JsValue = gpsnoise::wasm::kalman("hybrid", params.clone().into(), &z_pos, &z_vel, cols.into()).unwrap().into();
    let want = kalman::run(Method::Hybrid, &Setup { eps: kalman::DEFAULT_EPS, ..setup() }, &z_pos, &z_vel).unwrap();
    assert_eq!((arr(&got, "p"), arr(&got, "var_p")), (want.p, want.var_p));
    assert!(arr(&got, "v").is_empty() && arr(&got, "var_a").is_empty());
    let bad = js_sys::Array::of1(&"sd_p".into());
    assert!(gpsnoise::wasm::kalman("hybrid", params.clone().into(), &z_pos, &z_vel, bad.into()).is_err());
    // Bad input is an Error, not a panic.
    assert!(gpsnoise::wasm::kalman("kalman", params.clone().into(), &z_pos, &z_vel, JsValue::UNDEFINED).is_err());
    assert!(gpsnoise::wasm::kalman("hybrid", params.into(), &z_pos[..10], &z_vel, JsValue::UNDEFINED).is_err());
    assert!(gpsnoise::wasm::kalman("hybrid", Object::new().into(), &z_pos, &z_vel, JsValue::UNDEFINED).is_err());
}

#[wasm_bindgen_test]
fn binding_paper_sim_has_every_filter_with_consistent_nees() {
    let o = Object::new();
    Reflect::set(&o, &"steps".into(), &JsValue::from_f64(4000.0)).unwrap();
    Reflect::set(&o, &"seed".into(), &JsValue::from_f64(5.0)).unwrap();
    let s: JsValue = gpsnoise::wasm::paper_sim(o.into()).unwrap().into();
    let runs = js_sys::Array::from(&get(&s, "runs"));
    let names: Vec<String> = runs.iter().map(|r| get(&r, "method").as_string().unwrap()).collect();
    assert_eq!(names, ["hybrid", "bryson-henrikson", "augmented", "naive", "hybrid-printed", "rts"]);
    let native = paper::paper_sim(&PaperSimOptions { steps: 4000, seed: 5, ..Default::default() }).unwrap();
    assert_eq!(arr(&s, "z_pos"), native.z_pos, "paperSim measurements vs native core (same seed)");
    for (r, n) in runs.iter().zip(&native.runs) {
        let nees = arr(&r, "nees");
        assert_eq!(nees.len(), 4000);
        let rows = get(&r, "gain_rows").as_f64().unwrap() as usize;
        assert_eq!(arr(&r, "gains").len(), if n.method == "rts" { 0 } else { rows * 2 * 4000 }, "{}: gains per step", n.method);
        let mean = get(&r, "mean_nees").as_f64().unwrap();
        assert!((mean - n.mean_nees).abs() <= 1e-9 * n.mean_nees, "{}: wasm mean NEES {mean} vs native {}", n.method, n.mean_nees);
    }
    // One run: the exact filters' time-averaged NEES is near 3, the naive filter's far above.
    let mean = |i: u32| get(&runs.get(i), "mean_nees").as_f64().unwrap();
    assert!(mean(0) < 10.0 && mean(3) > 30.0, "mean NEES hybrid {} naive {}", mean(0), mean(3));
}

#[wasm_bindgen_test]
fn wasm_log_filter_with_gaps_equals_the_joint_gaussian() {
    for q in [1e-3, 0.0] {
        for m in kalman_common::log_filter_models() {
            let [wf, ws, wp] = kalman_common::log_filter_vs_joint_gaussian(m, q);
            assert!(wf < 1e-8 && ws < 1e-8 && wp < 1e-8, "wasm log filter ({m:?}, q = {q}) vs joint Gaussian: filtered {wf:e}, smoothed {ws:e}, position only {wp:e}");
        }
    }
}

#[wasm_bindgen_test]
fn binding_filter_log_returns_the_core_columns() {
    use gpsnoise::kalman::log::{self, FilterLogOptions, PerAxis};
    use gpsnoise::model::AxisModel;
    let so = gpsnoise::sim::SimOptions { hours: 0.5, seed: 4, ..Default::default() };
    let (bytes, _) = gpsnoise::sim::simulate(&so);
    // Ten minutes cut out of the middle (GGA + RMC per epoch): a gap and a restart.
    let cut: Vec<u8> = bytes.split_inclusive(|&b| b == b'\n').enumerate().filter(|(i, _)| !(1200..2400).contains(i)).flat_map(|(_, l)| l.to_vec()).collect();
    let json = r#"{"models": {"north": {"sigma_m": 4.053, "beta_per_s": 0.0023}, "east": {"sigma_m": 3.023, "beta_per_s": 0.002},
                   "up": {"sigma_m": 10.93, "beta_per_s": 0.0016}}, "vel_sigma_mps": {"north": 0.03, "east": 0.03}, "q": 1e-6}"#;
    let got = gpsnoise::wasm::filter_log(&cut, js_sys::JSON::parse(json).unwrap()).unwrap();
    let gm = |s, b| Some(AxisModel::gm1(s, b));
    let o = FilterLogOptions {
        models: PerAxis { north: gm(4.053, 0.0023), east: gm(3.023, 0.002), up: gm(10.93, 0.0016) },
        vel_sigma_mps: PerAxis { north: Some(0.03), east: Some(0.03), up: None },
        q: 1e-6,
        ..Default::default()
    };
    let want = log::filter_log(&cut, &o);
    let axes = get(&got, "axes");
    for name in ["north", "east", "up"] {
        let a = get(&axes, name);
        let w = &want.axes[name];
        assert_eq!(get(&a, "restarts").as_f64(), Some(1.0), "{name}");
        assert_eq!(get(&get(&a, "model"), "source").as_string().as_deref(), Some("given"));
        // The warnings as {code, message}: the same as the core's.
        let shown: Vec<(JsValue, JsValue)> = js_sys::Array::from(&get(&a, "warnings")).iter().map(|x| (get(&x, "code"), get(&x, "message"))).collect();
        let core: Vec<(JsValue, JsValue)> = w.warnings.iter().map(|x| (JsValue::from_str(serde_json::to_value(x.code).unwrap().as_str().unwrap()), JsValue::from_str(&x.message))).collect();
        assert_eq!(shown, core, "binding filterLog {name} warnings");
        for (k, c) in [("t_s", &w.t_s), ("filtered_m", &w.filtered_m), ("filtered_sd_m", &w.filtered_sd_m), ("smoothed_m", &w.smoothed_m), ("naive_sd_m", &w.naive_sd_m)] {
            assert_eq!(arr(&a, k), *c, "binding filterLog {name} {k} vs core");
        }
        let raw = arr(&a, "raw_m");
        assert_eq!(raw.len(), 1800);
        assert!(raw[600..1200].iter().all(|v| v.is_nan()) && raw[..600].iter().all(|v| v.is_finite()));
    }
    assert!(arr(&get(&axes, "up"), "raw_velocity_mps").iter().all(|v| v.is_nan()), "no vertical velocity in GGA + RMC");
    // A misspelt option is an Error.
    assert!(gpsnoise::wasm::filter_log(&cut, js_sys::JSON::parse(r#"{"qq": 1}"#).unwrap()).is_err());
}
