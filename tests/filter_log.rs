//! Filtering a log (issue 5, item 5; `gpsnoise::kalman::log`): the per-axis filter with gaps,
//! restarts and position-only epochs against the exact conditional mean and covariance of the
//! joint Gaussian; simulated NMEA logs with known models (coverage of the ±σ bands, smoother
//! better than filter, naive filter overconfident, a gap, no vertical velocity); identification
//! and its fallback; the committed receiver logs run without failing; a second order and a
//! white floor filtered with their model: smaller errors than the first-order approximation
//! and a consistent NEES over seeds.

mod kalman_common;

use gpsnoise::codes::WarningCode;
use gpsnoise::kalman::log::{self, ErrorModel, FilterLogOptions, ModelSource, PerAxis};
use gpsnoise::model::AxisModel;
use gpsnoise::sim::{self, SimOptions};

#[test]
fn log_filter_with_gaps_and_missing_velocity_equals_the_joint_gaussian() {
    // q = 0 too: no jerk, one trajectory of constant acceleration (log.rs, (8) with q = 0).
    for q in [1e-3, 0.0] {
        for m in kalman_common::log_filter_models() {
            let [wf, ws, wp] = kalman_common::log_filter_vs_joint_gaussian(m, q);
            eprintln!("log filter ({m:?}, q = {q}) vs joint Gaussian: filtered {wf:.2e}, smoothed {ws:.2e}, position only {wp:.2e} (sd units / relative sd)");
            assert!(wf < 1e-8, "{m:?}, q = {q}: filtered vs joint Gaussian: {wf:e}");
            assert!(ws < 1e-8, "{m:?}, q = {q}: smoothed vs joint Gaussian: {ws:e}");
            assert!(wp < 1e-8, "{m:?}, q = {q}: position-only filter vs joint Gaussian: {wp:e}");
        }
    }
}

/// Coverage of the truth by ±1σ and ±1.96σ, and RMS error, of one estimate column.
#[derive(Default)]
struct Tally {
    n: f64,
    in1: f64,
    in2: f64,
    sq: f64,
}

impl Tally {
    fn add(&mut self, est: &[f64], sd: &[f64], truth: &[f64], from: usize) {
        for k in from..est.len() {
            let e = est[k] - truth[k];
            self.n += 1.0;
            self.in1 += (e.abs() <= sd[k]) as u8 as f64;
            self.in2 += (e.abs() <= 1.96 * sd[k]) as u8 as f64;
            self.sq += e * e;
        }
    }
    fn cov(&self) -> (f64, f64) {
        (self.in1 / self.n, self.in2 / self.n)
    }
    fn rms(&self) -> f64 {
        (self.sq / self.n).sqrt()
    }
}

fn sim_opts(seed: u64, hours: f64) -> SimOptions {
    SimOptions {
        hours,
        rate_hz: 1.0,
        seed,
        north: AxisModel::gm1(3.0, 0.01),
        east: AxisModel::gm1(2.0, 0.02),
        up: AxisModel::gm1(6.0, 0.005),
        vel_sigma_mps: 0.03,
        ..SimOptions::default()
    }
}

fn given(o: &SimOptions, q: f64) -> FilterLogOptions {
    FilterLogOptions {
        models: PerAxis { north: Some(o.north), east: Some(o.east), up: Some(o.up) },
        vel_sigma_mps: PerAxis { north: Some(o.vel_sigma_mps), east: Some(o.vel_sigma_mps), up: Some(o.vel_sigma_mps) },
        q,
        ..Default::default()
    }
}

/// The true position of a static receiver on an axis' grid: raw minus the true error (constant
/// up to the log's rounding), NaN where the raw is missing.
fn true_position(raw: &[f64], err: &[f64]) -> Vec<f64> {
    let d: Vec<f64> = raw.iter().zip(err).filter(|(r, _)| r.is_finite()).map(|(r, e)| r - e).collect();
    let p = d.iter().sum::<f64>() / d.len() as f64;
    assert!(d.iter().all(|x| (x - p).abs() < 0.01), "static truth");
    vec![p; raw.len()]
}

#[test]
fn simulated_logs_filtered_and_smoothed_cover_the_truth_and_the_naive_filter_does_not() {
    // 24 logs of 2 h at 1 Hz (GGA + RMC: no vertical velocity, so up is filtered from its
    // positions alone), filtered with the true models; the receiver is static, so q is tiny.
    let names = ["north", "east", "up"];
    let mut t: Vec<[Tally; 3]> = (0..3).map(|_| Default::default()).collect(); // per axis: filter, smoother, naive
    for seed in 0..24 {
        let so = sim_opts(100 + seed, 2.0);
        let (bytes, truth) = sim::simulate(&so);
        let f = log::filter_log(&bytes, &given(&so, 1e-8));
        assert!(f.errors.is_empty(), "{:?}", f.errors);
        for (i, name) in names.iter().enumerate() {
            let a = &f.axes[name];
            let err = [&truth.north_m, &truth.east_m, &truth.up_m][i];
            assert_eq!(a.epochs, err.len());
            let p = true_position(&a.raw_m, err);
            if i == 2 {
                assert_eq!(a.velocity_epochs, 0);
                assert!(a.model.as_ref().unwrap().vel_sigma_mps.is_none());
                assert!(a.warnings.iter().any(|w| w.code == WarningCode::NoVelocity), "{:?}", a.warnings);
            } else {
                assert_eq!(a.velocity_epochs, a.epochs);
            }
            // From one minute on (the first epochs are dominated by the diffuse prior).
            t[i][0].add(&a.filtered_m, &a.filtered_sd_m, &p, 60);
            t[i][1].add(&a.smoothed_m, &a.smoothed_sd_m, &p, 60);
            t[i][2].add(&a.naive_m, &a.naive_sd_m, &p, 60);
        }
    }
    for (i, name) in names.iter().enumerate() {
        let [fi, sm, na] = &t[i];
        eprintln!(
            "{name}: filter coverage {:.3}/{:.3} RMS {:.3} m; smoother {:.3}/{:.3} RMS {:.3} m; naive {:.3}/{:.3} RMS {:.3} m",
            fi.cov().0, fi.cov().1, fi.rms(), sm.cov().0, sm.cov().1, sm.rms(), na.cov().0, na.cov().1, na.rms()
        );
        for (what, x) in [("filter", fi), ("smoother", sm)] {
            let (c1, c2) = x.cov();
            assert!((c1 - 0.683).abs() < 0.1 && (c2 - 0.95).abs() < 0.05, "{name} {what}: coverage {c1:.3} at 1σ, {c2:.3} at 1.96σ");
        }
        assert!(sm.rms() < 0.9 * fi.rms(), "{name}: the smoother's error {:.3} m is not below the filter's {:.3} m", sm.rms(), fi.rms());
        let (c1, c2) = na.cov();
        assert!(c1 < 0.3 && c2 < 0.5, "{name}: the naive filter should be overconfident, coverage {c1:.3}/{c2:.3}");
    }
}

/// The log's lines with the epochs `from..to` (GGA + RMC, two lines each) cut out.
fn cut_epochs(bytes: &[u8], from: usize, to: usize) -> Vec<u8> {
    let mut out = Vec::new();
    for (i, line) in bytes.split_inclusive(|&b| b == b'\n').enumerate() {
        if !(2 * from..2 * to).contains(&i) {
            out.extend_from_slice(line);
        }
    }
    out
}

#[test]
fn a_log_with_a_gap_predicts_through_it_and_restarts() {
    let so = sim_opts(7, 1.0);
    let (bytes, truth) = sim::simulate(&so);
    let cut = cut_epochs(&bytes, 1000, 1300);
    let f = log::filter_log(&cut, &given(&so, 1e-8));
    assert!(f.errors.is_empty(), "{:?}", f.errors);
    assert_eq!(f.summary.gaps.count, 1);
    for (i, name) in ["north", "east", "up"].into_iter().enumerate() {
        let a = &f.axes[name];
        assert_eq!(a.epochs, 3600, "{name}: the grid spans the gap");
        assert_eq!(a.position_epochs, 3300);
        assert_eq!(a.restarts, 1, "{name}: one restart after the gap");
        assert!(a.raw_m[1000..1300].iter().all(|v| v.is_nan()));
        for c in [&a.filtered_m, &a.filtered_sd_m, &a.smoothed_m, &a.smoothed_sd_m, &a.naive_m] {
            assert!(c.iter().all(|v| v.is_finite()), "{name}: estimates through the gap");
        }
        // The band widens through the gap and narrows again after it.
        assert!(a.filtered_sd_m[1299] > a.filtered_sd_m[999], "{name}");
        assert!(a.filtered_sd_m[1310] < a.filtered_sd_m[1299], "{name}");
        // Errors against the truth stay within a few σ everywhere, gap included.
        let err = [&truth.north_m, &truth.east_m, &truth.up_m][i];
        let p = true_position(&a.raw_m, err);
        let worst = (0..a.epochs).map(|k| (a.smoothed_m[k] - p[k]).abs() / a.smoothed_sd_m[k]).fold(0.0, f64::max);
        assert!(worst < 5.0, "{name}: smoothed error {worst:.1} σ");
    }
}

#[test]
fn identification_supplies_the_models_and_a_failed_one_falls_back_to_table_2() {
    let so = sim_opts(3, 6.0);
    let (bytes, _) = sim::simulate(&so);
    let f = log::filter_log(&bytes, &FilterLogOptions::default());
    assert!(f.errors.is_empty(), "{:?}", f.errors);
    for (name, sigma, beta) in [("north", 3.0, 0.01), ("east", 2.0, 0.02), ("up", 6.0, 0.005)] {
        let m = f.axes[name].model.as_ref().unwrap();
        let ErrorModel::Gm1 { sigma_m, beta_per_s, .. } = m.error else { panic!("{name}: a first order is identified, not {:?}", m.error) };
        eprintln!("{name}: identified σ {sigma_m:.3} β {beta_per_s:.4} ({}), σ_v {:?}; warnings {:?}", m.source, m.vel_sigma_mps, f.axes[name].warnings);
        assert_eq!(m.source, ModelSource::Identified, "{name}");
        assert!((sigma_m / sigma - 1.0).abs() < 0.3 && (beta_per_s / beta - 1.0).abs() < 0.5, "{name}: σ {sigma_m} β {beta_per_s}");
        assert_eq!(m.q_m2_s5, log::DEFAULT_Q);
        if name != "up" {
            assert_eq!(m.vel_source, Some(ModelSource::Identified));
            assert!((m.vel_sigma_mps.unwrap() / 0.03 - 1.0).abs() < 0.1);
        }
    }
    // Two minutes of data: too short to identify anything; the paper's Table 2 is used.
    let (short, _) = sim::simulate(&SimOptions { hours: 2.0 / 60.0, ..so.clone() });
    let f = log::filter_log(&short, &FilterLogOptions::default());
    assert!(f.errors.is_empty(), "{:?}", f.errors);
    let a = &f.axes["north"];
    assert_eq!(a.model.as_ref().unwrap().source, ModelSource::Table2, "{:?}", a.warnings);
    assert!(a.warnings.iter().any(|w| w.code == WarningCode::Table2Used), "{:?}", a.warnings);
    // Bad options are reported, not panicked on.
    let f = log::filter_log(&short, &FilterLogOptions { q: -1.0, ..Default::default() });
    assert!(f.errors["options"].contains("q must be"));
}

#[test]
fn committed_receiver_logs_filter_without_failing() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/logs");
    let mut filtered = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        let f = log::filter_log(&bytes, &FilterLogOptions::default());
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        for (axis, a) in &f.axes {
            let finite = |c: &[f64]| c.iter().all(|v| v.is_finite());
            assert!(finite(&a.filtered_m) && finite(&a.filtered_sd_m) && finite(&a.smoothed_m) && finite(&a.smoothed_sd_m), "{name} {axis}");
            assert_eq!(a.t_s.len(), a.epochs);
            filtered += 1;
        }
        eprintln!("{name}: {} axes filtered, errors {:?}", f.axes.len(), f.errors);
    }
    assert!(filtered >= 10, "only {filtered} axes filtered over the committed logs");
}

/// The first lag (s, on a 0.1 s grid) at which the second order's autocorrelation falls to 1/e,
/// from the natural-state block of the joint-Gaussian check: ρ(τ) = c e^{Aτ} P_e cᵀ / c P_e cᵀ.
fn gm2_tau_e(m: &AxisModel) -> f64 {
    let (fe, _, pe, c) = kalman_common::error_block(m, 0.1);
    let c = nalgebra::DVector::from_vec(c);
    let var = (c.transpose() * &pe * &c)[(0, 0)];
    let mut cov = pe.clone();
    for k in 1.. {
        cov = &fe * cov;
        if (c.transpose() * &cov * &c)[(0, 0)] <= var / std::f64::consts::E {
            return k as f64 * 0.1;
        }
    }
    unreachable!()
}

#[test]
fn a_second_order_error_and_a_white_floor_filtered_with_their_model_beat_the_first_order_and_are_consistent() {
    use statrs::distribution::{ChiSquared, ContinuousCDF};
    // North: a second order with real poles (0.0012 and 0.14 rad/s, the SA-era record
    // scaled to a 2.7 m error); east: a first order (2 m) plus a 1.5 m white floor. Each filtered with its
    // true model and with the first-order approximation the filter used before (north: GM1 of
    // the same σ and correlation time; east: the white floor left out).
    let gm2 = AxisModel::Gm2 { a: 0.8, b: 0.015, zeta: 5.4, omega_n_rad_s: 0.0128, white_m: 0.0 };
    let (white, sigma_e, beta_e) = (1.5, 2.0, 0.01);
    let sigma_n = gm2_sigma(&gm2);
    let approx_n = AxisModel::gm1(sigma_n, 1.0 / gm2_tau_e(&gm2));
    let runs = 40;
    let checks = [600usize, 1800, 3599];
    // Per axis and model: squared error sum, count, NEES sums at the check epochs (filter, smoother).
    let mut sq = [[0.0f64; 2]; 2];
    let mut cnt = 0.0;
    let mut nees = [[[0.0f64; 3]; 2]; 2]; // [axis][filter, smoother][check]
    let mut nees_approx = [[0.0f64; 3]; 2];
    for seed in 0..runs {
        let so = SimOptions { north: gm2, east: AxisModel::Gm1 { sigma_m: sigma_e, beta_per_s: beta_e, white_m: white }, ..sim_opts(500 + seed, 1.0) };
        let (bytes, truth) = sim::simulate(&so);
        let true_models = given(&so, 1e-8);
        let approx = FilterLogOptions { models: PerAxis { north: Some(approx_n), east: Some(AxisModel::gm1(sigma_e, beta_e)), up: Some(so.up) }, ..true_models.clone() };
        let (ft, fa) = (log::filter_log(&bytes, &true_models), log::filter_log(&bytes, &approx));
        assert!(ft.errors.is_empty() && fa.errors.is_empty(), "{:?} {:?}", ft.errors, fa.errors);
        for (i, name) in ["north", "east"].into_iter().enumerate() {
            let (t, a) = (&ft.axes[name], &fa.axes[name]);
            assert!(t.warnings.is_empty(), "{name}: {:?}", t.warnings);
            let p = true_position(&t.raw_m, [&truth.north_m, &truth.east_m][i]);
            for k in 60..t.epochs {
                sq[i][0] += (t.filtered_m[k] - p[k]).powi(2);
                sq[i][1] += (a.filtered_m[k] - p[k]).powi(2);
            }
            for (j, &k) in checks.iter().enumerate() {
                nees[i][0][j] += ((t.filtered_m[k] - p[k]) / t.filtered_sd_m[k]).powi(2);
                nees[i][1][j] += ((t.smoothed_m[k] - p[k]) / t.smoothed_sd_m[k]).powi(2);
                nees_approx[i][j] += ((a.filtered_m[k] - p[k]) / a.filtered_sd_m[k]).powi(2);
            }
        }
        cnt += (3600 - 60) as f64;
    }
    // Σ of `runs` independent χ²(1): inside the two-sided 99.9 % band of χ²(runs).
    let chi = ChiSquared::new(runs as f64).unwrap();
    let (lo, hi) = (chi.inverse_cdf(0.0005), chi.inverse_cdf(0.9995));
    for (i, name) in ["north", "east"].into_iter().enumerate() {
        let (rt, ra) = ((sq[i][0] / cnt).sqrt(), (sq[i][1] / cnt).sqrt());
        eprintln!(
            "{name}: RMS error {rt:.3} m with the true model, {ra:.3} m with the first-order approximation; NEES sums at epochs {checks:?} over {runs} runs (band {lo:.1}–{hi:.1}): filter {:.1?}, smoother {:.1?}, approximation {:.1?}",
            nees[i][0], nees[i][1], nees_approx[i]
        );
        assert!(rt < [0.95, 0.97][i] * ra, "{name}: the true model's RMS error {rt:.3} m is not below the approximation's {ra:.3} m");
        for (what, sums) in [("filter", nees[i][0]), ("smoother", nees[i][1])] {
            for (j, s) in sums.iter().enumerate() {
                assert!((lo..=hi).contains(s), "{name} {what}: NEES sum {s:.1} at epoch {} outside the χ²({runs}) band {lo:.1}–{hi:.1}", checks[j]);
            }
        }
    }
}

/// The stationary standard deviation of a second order, from the natural-state block.
fn gm2_sigma(m: &AxisModel) -> f64 {
    let (_, _, pe, c) = kalman_common::error_block(m, 1.0);
    let c = nalgebra::DVector::from_vec(c);
    (c.transpose() * pe * c)[(0, 0)].sqrt()
}
