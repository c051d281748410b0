//! Filtering a log (issue 5, item 5; `gpsnoise::kalman::log`): the per-axis filter with gaps,
//! restarts and position-only epochs against the exact conditional mean and covariance of the
//! joint Gaussian; simulated NMEA logs with known models (coverage of the ±σ bands, smoother
//! better than filter, naive filter overconfident, a gap, no vertical velocity); identification
//! and its fallback; the committed receiver logs run without failing.

use gpsnoise::kalman::log::{self, FilterLogOptions, Gm1Model, PerAxis, UsedModel};
use gpsnoise::sim::{self, AxisModel, SimOptions};
use nalgebra::{DMatrix, DVector};

/// The augmented model [p, v, a, e] written out here (constant white-noise jerk, GM1 error).
fn model_mats(dt: f64, q: f64, psi: f64, v: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let t = dt;
    let mut f = DMatrix::zeros(4, 4);
    f.view_mut((0, 0), (3, 3)).copy_from(&DMatrix::from_row_slice(3, 3, &[1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0]));
    f[(3, 3)] = psi;
    let mut qa = DMatrix::zeros(4, 4);
    let qm = [t.powi(5) / 20.0, t.powi(4) / 8.0, t.powi(3) / 6.0, t.powi(4) / 8.0, t.powi(3) / 3.0, t * t / 2.0, t.powi(3) / 6.0, t * t / 2.0, t];
    qa.view_mut((0, 0), (3, 3)).copy_from(&(DMatrix::from_row_slice(3, 3, &qm) * q));
    qa[(3, 3)] = v;
    (f, qa)
}

/// E[x(k) | the measurements up to `upto`] and its covariance for every k, from the joint
/// Gaussian of the whole trajectory, with any measurement missing (NaN): position z = p + e
/// (exact), velocity z = v + d, d ~ N(0, D).
fn batch_masked(f: &DMatrix<f64>, q: &DMatrix<f64>, p0: &DMatrix<f64>, d: f64, z: &[f64], zv: &[f64], smoothed: bool) -> Vec<(DVector<f64>, DMatrix<f64>)> {
    let n = z.len();
    let mut covs = vec![p0.clone()];
    for k in 1..n {
        covs.push(f * &covs[k - 1] * f.transpose() + q);
    }
    // Cov(x_i, x_j) for i ≥ j is F^{i−j} P_j.
    let cross = |i: usize, j: usize| -> DMatrix<f64> {
        let (hi, lo) = if i >= j { (i, j) } else { (j, i) };
        let mut c = covs[lo].clone();
        for _ in lo..hi {
            c = f * c;
        }
        if i >= j {
            c
        } else {
            c.transpose()
        }
    };
    // Scalar measurements: (epoch, row of C, value, noise variance).
    let mut meas = Vec::new();
    for k in 0..n {
        if z[k].is_finite() {
            meas.push((k, [1.0, 0.0, 0.0, 1.0], z[k], 0.0));
        }
        if zv[k].is_finite() {
            meas.push((k, [0.0, 1.0, 0.0, 0.0], zv[k], d));
        }
    }
    let row = |c: &[f64; 4]| DMatrix::from_row_slice(1, 4, c);
    (0..n)
        .map(|k| {
            let used: Vec<_> = meas.iter().filter(|m| smoothed || m.0 <= k).collect();
            let m = used.len();
            let mut szz = DMatrix::zeros(m, m);
            let mut szx = DMatrix::zeros(m, 4);
            let mut zz = DVector::zeros(m);
            for (a, ma) in used.iter().enumerate() {
                zz[a] = ma.2;
                szx.row_mut(a).copy_from(&(row(&ma.1) * cross(ma.0, k)));
                for (b, mb) in used.iter().enumerate() {
                    szz[(a, b)] = (row(&ma.1) * cross(ma.0, mb.0) * row(&mb.1).transpose())[(0, 0)] + if a == b { ma.3 } else { 0.0 };
                }
            }
            let ch = szz.cholesky().expect("measurement covariance positive definite");
            let g = ch.solve(&szx);
            let mean = g.transpose() * zz;
            let cov = &covs[k] - szx.transpose() * &g;
            (mean, cov)
        })
        .collect()
}

fn used_model(sigma_m: f64, beta_per_s: f64, dt: f64, q: f64, vel_sigma: Option<f64>) -> UsedModel {
    let psi = (-beta_per_s * dt).exp();
    UsedModel {
        sigma_m,
        beta_per_s,
        dt_s: dt,
        psi,
        v_m2: sigma_m * sigma_m * (1.0 - psi * psi),
        source: "given",
        vel_sigma_mps: vel_sigma,
        d_m2_s2: vel_sigma.map(|s| s * s),
        vel_source: vel_sigma.map(|_| "given"),
        q_m2_s5: q,
    }
}

#[test]
fn log_filter_with_gaps_and_missing_velocity_equals_the_joint_gaussian() {
    let n = 120;
    let (dt, q, sigma, beta, sv) = (1.0, 1e-3, 3.0, 0.01, 0.05);
    let mut z: Vec<f64> = (0..n).map(|k| 2.0 * (0.05 * k as f64).sin() + 0.3 * (0.7 * k as f64).cos()).collect();
    let mut zv: Vec<f64> = (0..n).map(|k| 0.04 * (1.3 * k as f64).sin() + 0.01).collect();
    for k in 40..50 {
        z[k] = f64::NAN; // a gap in the positions: 40..45 with velocity, 45..50 with nothing
    }
    for k in (45..50).chain(70..90).chain(0..5) {
        zv[k] = f64::NAN;
    }
    z[100] = f64::NAN; // a one-epoch gap
    let m = used_model(sigma, beta, dt, q, Some(sv));
    let o = FilterLogOptions { q, ..Default::default() };
    let a = log::filter_axis(&z, &zv, &m, &o).unwrap();
    assert_eq!(a.restarts, 2, "restarts after the gap at 40..50 and at 100");
    assert_eq!((a.position_epochs, a.velocity_epochs), (n - 11, n - 30));
    let (f, qa) = model_mats(dt, q, m.psi, m.v_m2);
    let mut p0 = DMatrix::zeros(4, 4);
    for i in 0..3 {
        p0[(i, i)] = o.p0[i];
    }
    p0[(3, 3)] = sigma * sigma;
    let d = sv * sv;
    let bf = batch_masked(&f, &qa, &p0, d, &z, &zv, false);
    let bs = batch_masked(&f, &qa, &p0, d, &z, &zv, true);
    let (mut wf, mut ws) = (0.0f64, 0.0f64);
    for k in 0..n {
        let (mf, cf) = &bf[k];
        let (ms, cs) = &bs[k];
        let rel = |x: f64, m: f64, sd: f64| (x - m).abs() / sd;
        wf = wf.max(rel(a.filtered_m[k], mf[0], cf[(0, 0)].sqrt())).max(rel(a.velocity_mps[k], mf[1], cf[(1, 1)].sqrt()));
        wf = wf.max((a.filtered_sd_m[k] / cf[(0, 0)].sqrt() - 1.0).abs()).max((a.velocity_sd_mps[k] / cf[(1, 1)].sqrt() - 1.0).abs());
        ws = ws.max(rel(a.smoothed_m[k], ms[0], cs[(0, 0)].sqrt())).max(rel(a.smoothed_velocity_mps[k], ms[1], cs[(1, 1)].sqrt()));
        ws = ws.max((a.smoothed_sd_m[k] / cs[(0, 0)].sqrt() - 1.0).abs()).max((a.smoothed_velocity_sd_mps[k] / cs[(1, 1)].sqrt() - 1.0).abs());
    }
    eprintln!("log filter vs joint Gaussian: filtered {wf:.2e}, smoothed {ws:.2e} (sd units / relative sd)");
    assert!(wf < 1e-7, "filtered vs joint Gaussian: {wf:e}");
    assert!(ws < 1e-6, "smoothed vs joint Gaussian: {ws:e}");
    // Without any velocity (an up axis without PUBX,00): position alone, also exact.
    let none = vec![f64::NAN; n];
    let m = used_model(sigma, beta, dt, q, None);
    let a = log::filter_axis(&z, &none, &m, &o).unwrap();
    let bf = batch_masked(&f, &qa, &p0, d, &z, &none, false);
    let w = (0..n).map(|k| (a.filtered_m[k] - bf[k].0[0]).abs() / bf[k].1[(0, 0)].sqrt()).fold(0.0, f64::max);
    assert!(w < 1e-7, "position-only filter vs joint Gaussian: {w:e}");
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
    let gm = |m: AxisModel| match m {
        AxisModel::Gm1 { sigma_m, beta_per_s, .. } => Gm1Model { sigma_m, beta_per_s },
        _ => unreachable!(),
    };
    FilterLogOptions {
        models: PerAxis { north: Some(gm(o.north)), east: Some(gm(o.east)), up: Some(gm(o.up)) },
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
                assert!(a.warnings.iter().any(|w| w.contains("positions alone")), "{:?}", a.warnings);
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
        eprintln!("{name}: identified σ {:.3} β {:.4} ({}), σ_v {:?}; warnings {:?}", m.sigma_m, m.beta_per_s, m.source, m.vel_sigma_mps, f.axes[name].warnings);
        assert_eq!(m.source, "identified", "{name}");
        assert!((m.sigma_m / sigma - 1.0).abs() < 0.3 && (m.beta_per_s / beta - 1.0).abs() < 0.5, "{name}: σ {} β {}", m.sigma_m, m.beta_per_s);
        assert_eq!(m.q_m2_s5, log::DEFAULT_Q);
        if name != "up" {
            assert_eq!(m.vel_source, Some("identified"));
            assert!((m.vel_sigma_mps.unwrap() / 0.03 - 1.0).abs() < 0.1);
        }
    }
    // Two minutes of data: too short to identify anything; the paper's Table 2 is used.
    let (short, _) = sim::simulate(&SimOptions { hours: 2.0 / 60.0, ..so.clone() });
    let f = log::filter_log(&short, &FilterLogOptions::default());
    assert!(f.errors.is_empty(), "{:?}", f.errors);
    let a = &f.axes["north"];
    assert_eq!(a.model.as_ref().unwrap().source, "table2", "{:?}", a.warnings);
    assert!(a.warnings.iter().any(|w| w.contains("Table 2")), "{:?}", a.warnings);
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
