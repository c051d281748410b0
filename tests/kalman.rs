//! The Kalman filters of issue 5 against independent references: the exact conditional mean
//! and covariance from the joint Gaussian of the whole trajectory (one big covariance matrix,
//! built here from the paper's section 4 written out anew), FilterPy's
//! `KalmanFilter.update_correlated` and a numpy batch estimator (tests/data/expected/kalman,
//! made by tests/reference/kalman_ref.py), the discrete Riccati equation (solved here by
//! doubling, and by scipy in the reference file), and Monte Carlo χ² bands for NEES and NIS.

mod kalman_common;

use gpsnoise::kalman::step::{Form, Gauss};
use gpsnoise::kalman::general::{GeneralHybrid, GeneralModel};
use gpsnoise::kalman::paper::{self, PaperSimOptions};
use gpsnoise::kalman::{self, smoother, AxisFilter, AxisModel, Hybrid, Method, Prior, Setup};
use kalman_common::{batch, paper_lgm, riccati, Lgm, PAPER};
use nalgebra::{DMatrix, DVector, Matrix4, Vector2};

fn setup(eps: f64) -> Setup {
    Setup { model: AxisModel::PAPER, prior: Prior::default(), eps }
}

fn sim(seed: u64, steps: usize) -> (paper::Truth, Vec<f64>, Vec<f64>) {
    let o = PaperSimOptions { seed, steps, ..Default::default() };
    paper::simulate_truth(&o).unwrap()
}

fn zs(z_pos: &[f64], z_vel: &[f64]) -> Vec<DVector<f64>> {
    z_pos.iter().zip(z_vel).map(|(&p, &v)| DVector::from_column_slice(&[p, v])).collect()
}

/// Largest error of a filter's p, v, a against the batch's, in units of the batch's standard
/// deviation, and largest relative error of the 3×3 covariance, over all steps.
fn worst_vs_batch(f: &mut dyn AxisFilter, z_pos: &[f64], z_vel: &[f64], b: &[(DVector<f64>, DMatrix<f64>)]) -> (f64, f64) {
    let (mut wx, mut wp) = (0.0f64, 0.0f64);
    for (k, (&zp, &zv)) in z_pos.iter().zip(z_vel).enumerate() {
        let s = f.step([zp, zv]).unwrap();
        let (m, c) = &b[k];
        for i in 0..3 {
            wx = wx.max((s.x[i] - m[i]).abs() / c[(i, i)].sqrt());
            for j in 0..3 {
                wp = wp.max((s.p3[(i, j)] - c[(i, j)]).abs() / (c[(i, i)] * c[(j, j)]).sqrt());
            }
        }
    }
    (wx, wp)
}

#[test]
fn hybrid_and_bryson_henrikson_equal_the_joint_gaussian_conditional_mean_and_covariance() {
    let (_, z_pos, z_vel) = sim(7, 300);
    let b = batch(&paper_lgm(&PAPER, [0.0; 3], [1.0, 0.01, 1e-4]), &zs(&z_pos, &z_vel), false);
    for m in [Method::Hybrid, Method::BrysonHenrikson] {
        let (wx, wp) = worst_vs_batch(&mut *kalman::filter(m, &setup(0.0)), &z_pos, &z_vel, &b.filtered);
        eprintln!("{}: worst estimate error {wx:.2e} sd, covariance {wp:.2e} (vs joint Gaussian)", m.name());
        assert!(wx < 1e-9, "{}: estimate vs joint-Gaussian conditional mean: worst {wx:e} sd", m.name());
        assert!(wp < 1e-9, "{}: covariance vs joint-Gaussian conditional covariance: worst {wp:e} (relative)", m.name());
    }
    // The hybrid's whole augmented state, e included, and its singular P⁺ (p + e known exactly).
    let mut h = Hybrid::new(&setup(0.0), false);
    let mut worst = 0.0f64;
    for (k, (&zp, &zv)) in z_pos.iter().zip(&z_vel).enumerate() {
        h.step([zp, zv]).unwrap();
        let g = h.gauss();
        let (m, c) = &b.filtered[k];
        for i in 0..4 {
            worst = worst.max((g.x[i] - m[i]).abs() / c[(i, i)].sqrt());
            for j in 0..4 {
                worst = worst.max((g.p[(i, j)] - c[(i, j)]).abs() / (c[(i, i)] * c[(j, j)]).sqrt());
            }
        }
        let c_pe = g.p[(0, 0)] + 2.0 * g.p[(0, 3)] + g.p[(3, 3)];
        assert!(c_pe.abs() < 1e-12 * g.p[(3, 3)], "step {k}: var(p + e | z) = {c_pe:e}, want 0");
    }
    assert!(worst < 1e-9, "hybrid augmented state vs joint Gaussian: worst {worst:e}");
}

#[test]
fn augmented_filter_tends_to_the_joint_gaussian_as_eps_goes_to_zero() {
    let (_, z_pos, z_vel) = sim(8, 300);
    let lgm = paper_lgm(&PAPER, [0.0; 3], [1.0, 0.01, 1e-4]);
    let b = batch(&lgm, &zs(&z_pos, &z_vel), false);
    let mut last = f64::INFINITY;
    for eps in [1e-3, 1e-5, 1e-7, 1e-9, 1e-11] {
        let (wx, wp) = worst_vs_batch(&mut *kalman::filter(Method::Augmented, &setup(eps)), &z_pos, &z_vel, &b.filtered);
        // The batch with the same ε is the exact answer for that regularised model.
        let mut lgm_eps = paper_lgm(&PAPER, [0.0; 3], [1.0, 0.01, 1e-4]);
        lgm_eps.rz[(0, 0)] = eps;
        let be = batch(&lgm_eps, &zs(&z_pos, &z_vel), false);
        let (ex, ep) = worst_vs_batch(&mut *kalman::filter(Method::Augmented, &setup(eps)), &z_pos, &z_vel, &be.filtered);
        let rec = kalman::run_record(Method::Augmented, &setup(eps), &z_pos, &z_vel).unwrap();
        let cond = rec.cond_innov.iter().copied().fold(0.0, f64::max);
        eprintln!("augmented ε = {eps:e}: vs ε = 0 batch {wx:.2e} sd, cov {wp:.2e}; vs same-ε batch {ex:.2e} / {ep:.2e}; max cond Σ {cond:.3e}");
        assert!(ex < 1e-8 && ep < 1e-8, "augmented ε = {eps:e} vs the joint Gaussian of the ε model: {ex:e} sd, {ep:e}");
        assert!(wx < last, "augmented vs ε = 0 batch must shrink as ε does: {wx:e} after {last:e}");
        last = wx;
    }
    assert!(last < 1e-5, "augmented ε = 1e-11 vs joint Gaussian with the perfect measurement: {last:e} sd");
}

#[test]
fn paper_printed_r_and_s_do_not_match_the_joint_gaussian() {
    let (_, z_pos, z_vel) = sim(7, 300);
    let b = batch(&paper_lgm(&PAPER, [0.0; 3], [1.0, 0.01, 1e-4]), &zs(&z_pos, &z_vel), false);
    let (wx, wp) = worst_vs_batch(&mut *kalman::filter(Method::HybridPrinted, &setup(0.0)), &z_pos, &z_vel, &b.filtered);
    eprintln!("printed (67)/(68): worst estimate error {wx:.3} sd, covariance {wp:.3}");
    assert!(wx > 1e-3 && wp > 1e-4, "printed R, S vs joint Gaussian: {wx:e} sd, {wp:e}: should differ by far more than the 1e-9 tolerance");
    // The core's R and S agree with the formulas written out in the test, and the printed
    // ones differ from them by exactly V at (1,1) of R and (4,1) of S.
    let (h, r, s) = PAPER.hybrid_hrs(false);
    let (hc, rc, sc) = AxisModel::PAPER.hybrid_matrices(false);
    let (_, rp, sp) = AxisModel::PAPER.hybrid_matrices(true);
    for i in 0..2 {
        for j in 0..4 {
            assert!((h[(i, j)] - hc[(i, j)]).abs() < 1e-12, "H core vs formula");
            assert!((s[(j, i)] - sc[(j, i)]).abs() < 1e-15, "S core vs formula");
        }
        for j in 0..2 {
            assert!((r[(i, j)] - rc[(i, j)]).abs() < 1e-15, "R core vs formula");
        }
    }
    assert!(((rp - rc)[(0, 0)] - PAPER.v).abs() < 1e-18 && ((sp - sc)[(3, 0)] - PAPER.v).abs() < 1e-18);
}

#[test]
fn filterpy_update_correlated_and_numpy_batch_give_the_same_estimates() {
    let diffs = kalman_common::check_filterpy();
    assert!(diffs.is_empty(), "core vs FilterPy / numpy reference:\n{}", diffs.join("\n"));
}

fn general_paper_axis() -> GeneralModel {
    let m = PAPER;
    GeneralModel {
        nc: 1,
        nn: 1,
        ns: 1,
        phi: m.phi(),
        q: m.qm(),
        psi: DMatrix::from_element(1, 1, m.psi),
        v: DMatrix::from_element(1, 1, m.v),
        d: DMatrix::from_element(1, 1, m.d),
    }
}

#[test]
fn general_partition_equals_the_fixed_hybrid_and_the_joint_gaussian() {
    // n_c = n_n = n_s = 1: the same as the fixed-size hybrid.
    let (_, z_pos, z_vel) = sim(9, 400);
    let gm = general_paper_axis();
    let p0 = DMatrix::from_diagonal(&DVector::from_column_slice(&[1.0, 0.01, 1e-4]));
    let mut g = GeneralHybrid::new(&gm, &DVector::zeros(3), &p0).unwrap();
    let mut h = Hybrid::new(&setup(0.0), false);
    for (&zp, &zv) in z_pos.iter().zip(&z_vel) {
        g.step(&[zp, zv]).unwrap();
        h.step([zp, zv]).unwrap();
        let f = h.gauss();
        for i in 0..4 {
            assert!((g.x[i] - f.x[i]).abs() < 1e-12 * (1.0 + f.x[i].abs()), "general vs fixed hybrid x[{i}]");
            for j in 0..4 {
                assert!((g.p[(i, j)] - f.p[(i, j)]).abs() < 1e-12 * (f.p[(i, i)] * f.p[(j, j)]).sqrt().max(1e-300), "general vs fixed hybrid P");
            }
        }
    }

    // An up axis with position only (n_c = 1, n_n = 0, n_s = 2) and a horizontal pair
    // (n_c = 2 positions with coupled, cross-correlated Gauss-Markov errors, n_n = 2
    // velocities, n_s = 2 accelerations), each against the joint Gaussian. (100 steps, small q:
    // the batch's covariance is a prior minus a nearly equal term, so its own rounding grows
    // with the ratio of prior to posterior variance; for the up axis a long-double run of the
    // same batch put the f64 batch's own error at 3e-10 by step 105 and 3e-9 by step 143.)
    let t = 1.0;
    let m1 = kalman_common::Model { t, q: 1e-6, d: 0.0, v: 0.03, psi: 0.998 };
    let up = GeneralModel {
        nc: 1,
        nn: 0,
        ns: 2,
        phi: m1.phi(),
        q: m1.qm(),
        psi: DMatrix::from_element(1, 1, m1.psi),
        v: DMatrix::from_element(1, 1, m1.v),
        d: DMatrix::zeros(0, 0),
    };
    // States for the pair: [pN, pE, vN, vE, aN, aE].
    let phi1 = m1.phi();
    let q1 = m1.qm();
    let mut phi2 = DMatrix::zeros(6, 6);
    let mut q2 = DMatrix::zeros(6, 6);
    for a in 0..2 {
        for i in 0..3 {
            for j in 0..3 {
                phi2[(2 * i + a, 2 * j + a)] = phi1[(i, j)];
                q2[(2 * i + a, 2 * j + a)] = q1[(i, j)] * if a == 0 { 1.0 } else { 2.0 };
            }
        }
    }
    let pair = GeneralModel {
        nc: 2,
        nn: 2,
        ns: 2,
        phi: phi2,
        q: q2,
        psi: DMatrix::from_row_slice(2, 2, &[0.9, 0.05, 0.0, 0.8]),
        v: DMatrix::from_row_slice(2, 2, &[0.02, 0.005, 0.005, 0.03]),
        d: DMatrix::from_row_slice(2, 2, &[0.05, 0.01, 0.01, 0.08]),
    };
    for (name, model) in [("up (1, 0, 2)", up), ("pair (2, 2, 2)", pair)] {
        let n = model.n();
        let (nc, nn) = (model.nc, model.nn);
        // A prior whose mean and covariance grow little over the record (the batch subtracts
        // nearly equal large numbers otherwise): positions, velocities, accelerations.
        let (p0d, x0d): (&[f64], &[f64]) = if n == 3 {
            (&[4.0, 0.5, 1e-4], &[1.0, 0.05, 0.0])
        } else {
            (&[4.0, 3.0, 0.5, 0.3, 1e-4, 2e-4], &[1.0, -1.0, 0.05, -0.02, 0.0, 0.0])
        };
        let p0 = DMatrix::from_diagonal(&DVector::from_column_slice(p0d));
        let x0 = DVector::from_column_slice(x0d);
        // Measurements: a deterministic wiggle (any numbers do for conditioning).
        let steps = if n == 3 { 100 } else { 60 };
        let z: Vec<DVector<f64>> = (0..steps)
            .map(|k| DVector::from_fn(nc + nn, |i, _| (0.3 + i as f64) * ((k as f64) * (0.05 + 0.02 * i as f64)).sin() + 0.01 * k as f64))
            .collect();
        let mut pa = DMatrix::zeros(n + nc, n + nc);
        pa.view_mut((0, 0), (n, n)).copy_from(&p0);
        pa.view_mut((n, n), (nc, nc)).copy_from(&model.e_cov().unwrap());
        let mut m0 = DVector::zeros(n + nc);
        m0.rows_mut(0, n).copy_from(&x0);
        let mut rz = DMatrix::zeros(nc + nn, nc + nn);
        rz.view_mut((nc, nc), (nn, nn)).copy_from(&model.d);
        let lgm = Lgm { f: model.phi_a(), q: model.q_a(), c: model.c_a(), rz, m0, p0: pa };
        let b = batch(&lgm, &z, false);
        let mut g = GeneralHybrid::new(&model, &x0, &p0).unwrap();
        let mut worst = 0.0f64;
        for (k, zk) in z.iter().enumerate() {
            g.step(zk.as_slice()).unwrap();
            let (m, c) = &b.filtered[k];
            for i in 0..n {
                worst = worst.max((g.x[i] - m[i]).abs() / c[(i, i)].sqrt());
                for j in 0..n {
                    worst = worst.max((g.p[(i, j)] - c[(i, j)]).abs() / (c[(i, i)] * c[(j, j)]).sqrt());
                }
            }
        }
        eprintln!("general {name}: worst {worst:.2e} vs joint Gaussian");
        assert!(worst < 1e-9, "general hybrid {name} vs joint-Gaussian conditional mean and covariance: worst {worst:e}");
    }
}

#[test]
fn rts_smoother_equals_the_joint_gaussian_given_the_whole_record() {
    let (_, z_pos, z_vel) = sim(10, 200);
    let b = batch(&paper_lgm(&PAPER, [0.0; 3], [1.0, 0.01, 1e-4]), &zs(&z_pos, &z_vel), true);
    let s = smoother::smooth(Method::Hybrid, &setup(0.0), &z_pos, &z_vel).unwrap();
    let mut worst = 0.0f64;
    for k in 0..z_pos.len() {
        let (m, c) = &b.smoothed[k];
        let x = [s.estimates.p[k], s.estimates.v[k], s.estimates.a[k]];
        for i in 0..3 {
            worst = worst.max((x[i] - m[i]).abs() / c[(i, i)].sqrt());
            for j in 0..3 {
                worst = worst.max((s.p3[k][(i, j)] - c[(i, j)]).abs() / (c[(i, i)] * c[(j, j)]).sqrt());
            }
        }
    }
    eprintln!("RTS: worst {worst:.2e} vs joint Gaussian given all");
    assert!(worst < 1e-8, "RTS smoother vs joint-Gaussian conditional mean and covariance given z(0..N−1): worst {worst:e}");
    // The smoothed variance is below the filtered one, and equal at the last step.
    let f = kalman::run(Method::Hybrid, &setup(0.0), &z_pos, &z_vel).unwrap();
    assert!(s.estimates.var_p.iter().zip(&f.var_p).all(|(a, b)| *a <= *b * (1.0 + 1e-12)));
    assert!((s.estimates.p.last().unwrap() - f.p.last().unwrap()).abs() < 1e-12);
}

/// χ²(ν) quantile by Wilson–Hilferty (accurate to < 1 % for ν ≥ 30).
fn chi2_quantile(nu: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * nu);
    nu * (1.0 - a + z * a.sqrt()).powi(3)
}

#[test]
fn monte_carlo_nees_and_nis_within_chi2_bands_and_naive_far_outside() {
    let runs = 100;
    let steps = 4000;
    let methods = vec![Method::Hybrid, Method::BrysonHenrikson, Method::Augmented, Method::Naive];
    let checks = [0usize, 1, 10, 100, 1000, 2000, 3999];
    // Sums over runs at the checked steps, per method (smoother last).
    let mut nees = vec![vec![0.0; checks.len()]; methods.len() + 1];
    let mut nis = vec![vec![0.0; checks.len()]; methods.len()];
    for seed in 0..runs {
        let o = PaperSimOptions { seed: 1000 + seed, steps, methods: methods.clone(), smoother: true, band_runs: 0, ..Default::default() };
        let s = paper::paper_sim(&o).unwrap();
        for (mi, r) in s.runs.iter().enumerate() {
            for (ci, &k) in checks.iter().enumerate() {
                nees[mi][ci] += r.nees[k];
                if mi < methods.len() {
                    nis[mi][ci] += r.nis[k];
                }
            }
        }
    }
    // 99.9 % two-sided bands of the run-averaged statistic (7 steps × 5 filters checked).
    let band = |dof: f64| {
        let nu = dof * runs as f64;
        (chi2_quantile(nu, -3.29) / runs as f64, chi2_quantile(nu, 3.29) / runs as f64)
    };
    let (lo3, hi3) = band(3.0);
    let (lo2, hi2) = band(2.0);
    let names: Vec<&str> = methods.iter().map(|m| m.name()).chain(["rts"]).collect();
    for (mi, name) in names.iter().enumerate() {
        let avg: Vec<f64> = nees[mi].iter().map(|s| s / runs as f64).collect();
        eprintln!("{name}: mean NEES at steps {checks:?}: {avg:.2?} (band {lo3:.2}..{hi3:.2})");
        if *name == "naive" {
            // The naive filter is consistent at k = 0 (same first update) and then badly
            // overconfident.
            assert!(avg[4] > 10.0 * hi3 && avg[6] > 10.0 * hi3, "naive NEES should be far above the χ²(3) band: {avg:?}");
        } else {
            for (ci, a) in avg.iter().enumerate() {
                assert!(*a > lo3 && *a < hi3, "{name}: Monte Carlo mean NEES at step {} = {a:.3}, outside the χ²(3·{runs})/{runs} band {lo3:.3}..{hi3:.3}", checks[ci]);
            }
        }
        if mi < methods.len() {
            let avg: Vec<f64> = nis[mi].iter().map(|s| s / runs as f64).collect();
            eprintln!("{name}: mean NIS at steps {checks:?}: {avg:.2?} (band {lo2:.2}..{hi2:.2})");
            if *name == "naive" {
                assert!(avg[4] < lo2 || avg[4] > hi2, "naive NIS should leave the χ²(2) band: {avg:?}");
            } else {
                for (ci, a) in avg.iter().enumerate() {
                    assert!(*a > lo2 && *a < hi2, "{name}: Monte Carlo mean NIS at step {} = {a:.3}, outside the χ²(2·{runs})/{runs} band {lo2:.3}..{hi2:.3}", checks[ci]);
                }
            }
        }
    }
}

/// The band of a mean NEES over one run (Monte Carlo of the exact filter) covers the hybrid's
/// mean NEES of independent runs (seeds apart from the band's) about 95 % of the time, holds
/// the expectation 3, and is far wider than χ²(3N)/N of N independent values; the mean-NIS band
/// is χ²(2N)/N (Wilson–Hilferty here, independent of statrs).
#[test]
fn mean_nees_band_covers_independent_runs_and_mean_nis_band_is_chi2() {
    let steps = 2000;
    let base = PaperSimOptions { steps, methods: vec![Method::Hybrid], smoother: false, ..Default::default() };
    let s = paper::paper_sim(&PaperSimOptions { band_runs: 400, ..base.clone() }).unwrap();
    let [lo, hi] = s.mean_nees_band95.unwrap();
    assert_eq!(s.mean_nees_band_runs, 400);
    let naive = (chi2_quantile(3.0 * steps as f64, -1.96) / steps as f64, chi2_quantile(3.0 * steps as f64, 1.96) / steps as f64);
    assert!(lo < 3.0 && hi > 3.0 && lo < naive.0 - 0.3 && hi > naive.1 + 0.3, "band {lo}..{hi} against χ²(3N)/N {naive:?}");
    let n = 300;
    let inside = (0..n)
        .filter(|i| {
            let r = paper::paper_sim(&PaperSimOptions { seed: 100_000 + i, band_runs: 0, ..base.clone() }).unwrap();
            (lo..=hi).contains(&r.runs[0].mean_nees)
        })
        .count() as f64
        / n as f64;
    // 95 % of 300: binomial sd 1.3 %, and the band's own Monte Carlo error.
    assert!((0.90..=0.99).contains(&inside), "coverage {inside}");
    let [nlo, nhi] = s.mean_nis_band95;
    let (wlo, whi) = (chi2_quantile(2.0 * steps as f64, -1.959964) / steps as f64, chi2_quantile(2.0 * steps as f64, 1.959964) / steps as f64);
    assert!((nlo / wlo - 1.0).abs() < 1e-4 && (nhi / whi - 1.0).abs() < 1e-4, "{nlo}..{nhi} vs {wlo}..{whi}");
}

fn min_eig4(p: &Matrix4<f64>) -> (f64, f64) {
    let e = p.symmetric_eigen().eigenvalues;
    (e.min(), e.max())
}

/// Runs the hybrid's covariance recursion `steps` times with the given form (zero
/// measurements: P and K do not depend on the data), returning the last gain and P⁺.
fn hybrid_recursion(form: Form, steps: usize) -> (nalgebra::SMatrix<f64, 4, 2>, Matrix4<f64>) {
    let m = AxisModel::PAPER;
    let (hc, rc, sc) = m.hybrid_matrices(false);
    let mut g = Gauss { x: nalgebra::Vector4::zeros(), p: Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 0.01, 1e-4, m.e_var())) };
    g.update(&Vector2::zeros(), &AxisModel::c_a(), &nalgebra::Matrix2::new(0.0, 0.0, 0.0, m.d)).unwrap();
    let mut k_last = nalgebra::SMatrix::<f64, 4, 2>::zeros();
    for _ in 1..steps {
        g.predict(&m.phi_a(), &m.q_a());
        k_last = g.update_correlated_form(&Vector2::zeros(), &hc, &rc, &sc, form).unwrap().k;
    }
    (k_last, g.p)
}

#[test]
fn p_stays_symmetric_and_positive_semidefinite_over_a_million_steps() {
    let n = 1_000_000;
    let (_, z_pos, z_vel) = sim(11, n);
    let m = AxisModel::PAPER;
    let (hc, rc, sc) = m.hybrid_matrices(false);
    let mut finals = Vec::new();
    for form in [Form::TextbookSymmetrised, Form::Joseph, Form::Textbook] {
        let mut g = Gauss { x: nalgebra::Vector4::zeros(), p: Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 0.01, 1e-4, m.e_var())) };
        g.update(&Vector2::new(z_pos[0], z_vel[0]), &AxisModel::c_a(), &nalgebra::Matrix2::new(0.0, 0.0, 0.0, m.d)).unwrap();
        let (mut worst_asym, mut worst_neg, mut kin_pd, mut worst_pe) = (0.0f64, 0.0f64, true, 0.0f64);
        for k in 1..n {
            g.predict(&m.phi_a(), &m.q_a());
            let y = Vector2::new(z_pos[k] - m.psi * z_pos[k - 1], z_vel[k]);
            g.update_correlated_form(&y, &hc, &rc, &sc, form).unwrap();
            let p = &g.p;
            worst_asym = worst_asym.max((p - p.transpose()).abs().max() / p.abs().max());
            kin_pd &= p.fixed_view::<3, 3>(0, 0).into_owned().cholesky().is_some();
            if k % 1000 == 0 || k == n - 1 {
                let (lo, hi) = min_eig4(p);
                worst_neg = worst_neg.min(lo / hi);
                // var(p + e | z) = 0 exactly: the null vector [1, 0, 0, 1].
                worst_pe = worst_pe.max((p[(0, 0)] + 2.0 * p[(0, 3)] + p[(3, 3)]).abs() / p[(3, 3)]);
            }
        }
        eprintln!("{form:?} over {n} steps: max asymmetry {worst_asym:.1e}, min eigenvalue / max {worst_neg:.1e}, var(p+e)/var(e) {worst_pe:.1e}, kinematic block PD {kin_pd}");
        if form != Form::Textbook {
            // (the unsymmetrised textbook form is measured as the baseline, not asserted)
            assert_eq!(worst_asym, 0.0, "{form:?}: P not exactly symmetric");
            assert!(kin_pd, "{form:?}: kinematic block of P lost positive definiteness");
            assert!(worst_neg > -1e-12, "{form:?}: P⁺ eigenvalue {worst_neg:e} (relative to the largest) below zero beyond rounding");
            assert!(worst_pe < 1e-10, "{form:?}: var(p + e | z) relative {worst_pe:e}, want 0");
        }
        finals.push((form, g));
    }
    // The three forms give the same estimates after 10⁶ steps, and the core's filter too.
    let e = kalman::run(Method::Hybrid, &setup(0.0), &z_pos, &z_vel).unwrap();
    for (form, g) in &finals {
        let sd = g.p[(0, 0)].sqrt();
        assert!((g.x[0] - e.p[n - 1]).abs() < 1e-6 * sd, "{form:?} vs core hybrid: p after 10⁶ steps {} vs {}", g.x[0], e.p[n - 1]);
        assert!((g.p[(0, 0)] - e.var_p[n - 1]).abs() < 1e-9 * e.var_p[n - 1], "{form:?} vs core hybrid: var_p after 10⁶ steps");
    }
}

#[test]
fn steady_state_gains_equal_the_riccati_solution() {
    // The Riccati solution by doubling, from the formulas written out in the test, and by
    // scipy.linalg.solve_discrete_are in the reference file.
    let (h, r, s) = PAPER.hybrid_hrs(false);
    let (x_ric, k_ric) = riccati(&PAPER.phi_a(), &PAPER.q_a(), &h, &r, &s);
    let (k_scipy, p_scipy) = kalman_common::scipy_riccati();
    for i in 0..4 {
        for j in 0..2 {
            let (a, b) = (k_ric[(i, j)], k_scipy[2 * i + j]);
            assert!((a - b).abs() < 1e-8 * k_ric.abs().max(), "steady gain K[{i},{j}]: doubling {a} vs scipy solve_discrete_are {b}");
        }
        for j in 0..4 {
            let (a, b) = (x_ric[(i, j)], p_scipy[4 * i + j]);
            assert!((a - b).abs() < 1e-8 * (x_ric[(i, i)] * x_ric[(j, j)]).sqrt(), "steady P⁺[{i},{j}]: doubling {a} vs scipy {b}");
        }
    }
    // The slowest closed-loop mode of the paper's example is 1 − 1.25e-6 per step (time
    // constant 8·10⁵ steps, 11 hours at 20 Hz): the gain is within 1e-3 of its steady value
    // after 10⁶ steps and within 1e-11 after 10⁷.
    let steps = 10_000_000;
    for form in [Form::TextbookSymmetrised, Form::Joseph] {
        let (k, p) = hybrid_recursion(form, steps);
        let dk = (0..8).map(|i| (k[(i / 2, i % 2)] - k_ric[(i / 2, i % 2)]).abs()).fold(0.0, f64::max) / k_ric.abs().max();
        let dp = (0..16).map(|i| (p[(i / 4, i % 4)] - x_ric[(i / 4, i % 4)]).abs() / (x_ric[(i / 4, i / 4)] * x_ric[(i % 4, i % 4)]).sqrt()).fold(0.0, f64::max);
        eprintln!("{form:?} after {steps} steps: gain vs Riccati {dk:.1e}, P⁺ vs Riccati {dp:.1e}");
        assert!(dk < 1e-9, "{form:?}: gain after 10⁷ steps vs the Riccati solution: {dk:e}");
        assert!(dp < 1e-9, "{form:?}: P⁺ after 10⁷ steps vs the Riccati solution: {dp:e}");
    }
    // The core's filters as they run: hybrid (4×2) and Bryson–Henrikson (its 3×2 gain is the
    // kinematic rows of the hybrid's).
    let last_gain = |m: Method| {
        let mut f = kalman::filter(m, &setup(0.0));
        for _ in 1..steps {
            f.feed([0.0, 0.0]).unwrap();
        }
        f.step([0.0, 0.0]).unwrap().gain
    };
    let (kh, kb) = (last_gain(Method::Hybrid), last_gain(Method::BrysonHenrikson));
    for i in 0..4 {
        for j in 0..2 {
            let want = k_ric[(i, j)];
            assert!((kh[2 * i + j] - want).abs() < 1e-9 * k_ric.abs().max(), "hybrid K[{i},{j}] after 10⁷ steps {} vs Riccati {want}", kh[2 * i + j]);
            if i < 3 {
                assert!((kb[2 * i + j] - want).abs() < 1e-9 * k_ric.abs().max(), "Bryson–Henrikson K[{i},{j}] after 10⁷ steps {} vs Riccati {want}", kb[2 * i + j]);
            }
        }
    }
}

#[test]
fn paper_sim_truth_has_the_model_statistics() {
    let n = 200_000;
    let (t, z_pos, z_vel) = sim(12, n);
    let m = PAPER;
    // e(k+1) − Ψ e(k) ~ N(0, V); z_vel − v ~ N(0, D); z_pos − p = e: sample variances within
    // 5 standard errors (relative sd √(2/n)).
    let var = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>() / x.len() as f64;
    let dv: Vec<f64> = (0..n - 1).map(|k| t.e[k + 1] - m.psi * t.e[k]).collect();
    let dd: Vec<f64> = (0..n).map(|k| z_vel[k] - t.v[k]).collect();
    let se = 5.0 * (2.0 / n as f64).sqrt();
    assert!((var(&dv) / m.v - 1.0).abs() < se, "GM driving noise variance {} vs V {}", var(&dv), m.v);
    assert!((var(&dd) / m.d - 1.0).abs() < se, "velocity noise variance {} vs D {}", var(&dd), m.d);
    assert!((0..n).all(|k| z_pos[k] - t.p[k] == t.e[k] || ((z_pos[k] - t.p[k]) - t.e[k]).abs() < 1e-9 * (1.0 + t.p[k].abs())));
    // x(k+1) − Φ x(k) ~ N(0, Q): sample covariance entrywise within 5 standard errors.
    let phi = m.phi();
    let q = m.qm();
    let mut cov = DMatrix::<f64>::zeros(3, 3);
    for k in 0..n - 1 {
        let x1 = DVector::from_column_slice(&[t.p[k + 1], t.v[k + 1], t.a[k + 1]]);
        let x0 = DVector::from_column_slice(&[t.p[k], t.v[k], t.a[k]]);
        let w = x1 - &phi * x0;
        cov += &w * w.transpose();
    }
    cov /= (n - 1) as f64;
    for i in 0..3 {
        for j in 0..3 {
            let sd = ((q[(i, i)] * q[(j, j)] + q[(i, j)] * q[(i, j)]) / n as f64).sqrt();
            assert!((cov[(i, j)] - q[(i, j)]).abs() < 5.0 * sd, "process noise sample covariance [{i},{j}] {} vs Q {}", cov[(i, j)], q[(i, j)]);
        }
    }
}

#[test]
fn bad_input_gives_clear_errors_not_panics() {
    let s = setup(0.0);
    assert!(kalman::run(Method::Hybrid, &s, &[1.0, 2.0], &[0.0]).unwrap_err().contains("z_vel has 1"));
    assert!(kalman::run(Method::Hybrid, &s, &[1.0, f64::NAN], &[0.0, 0.0]).unwrap_err().contains("step 1"));
    let mut bad = s;
    bad.model.psi = 1.0;
    assert!(kalman::run(Method::Naive, &bad, &[1.0], &[0.0]).unwrap_err().contains("psi"));
    bad = s;
    bad.prior.p0[1] = 0.0;
    assert!(kalman::run(Method::Naive, &bad, &[1.0], &[0.0]).unwrap_err().contains("p0"));
    assert_eq!(kalman::run(Method::Hybrid, &s, &[], &[]).unwrap().len(), 0);
    let o = PaperSimOptions { steps: 0, ..Default::default() };
    assert!(paper::paper_sim(&o).unwrap_err().contains("steps"));
}
