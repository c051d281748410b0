//! Exact maximum likelihood (src/ml) against independent references: the dense
//! multivariate-normal likelihood and Fisher information of tests/reference/ml_ref.py, the
//! simulator's true parameters (recovery, coverage over seeds), the AR(1) Cramér–Rao bound, the
//! issue's held-back case and the PSD fit on a record without gaps.

mod ml_common;

use gpsnoise::fit::{Kind, ModelChoice};
use gpsnoise::ml::{self, MlFit, MlModel, MlOptions, Order};
use gpsnoise::codes::{Method, MethodReason, WarningCode};
use gpsnoise::model::{AxisModel, ModelKind};
use gpsnoise::sim;
use ml_common::{gappy, gm2_model};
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

#[test]
fn tau_e_is_where_the_analytic_autocorrelation_falls_to_one_over_e() {
    assert!(rel(ml::tau_e_s(&AxisModel::gm1(3.0, 0.004)).unwrap(), 250.0) < 1e-12);
    // GM2 with real poles: R(τ) = A₁e^{−p₁τ}/(2p₁) + A₂e^{−p₂τ}/(2p₂) by partial fractions of
    // S(ω) = (a²ω² + b²)/((ω² + p₁²)(ω² + p₂²)).
    for (a, b, p1, p2) in [(0.3, 0.02, 0.02, 0.5), (1.0, 0.001, 0.0013, 0.14), (0.0, 1.0, 0.01, 0.011), (2.0, 0.01, 0.001, 1.0)] {
        let wn = f64::sqrt(p1 * p2);
        let zeta = (p1 + p2) / (2.0 * wn);
        let (a1, a2) = ((b * b - a * a * p1 * p1) / (p2 * p2 - p1 * p1), (a * a * p2 * p2 - b * b) / (p2 * p2 - p1 * p1));
        let r = |t: f64| a1 * (-p1 * t).exp() / (2.0 * p1) + a2 * (-p2 * t).exp() / (2.0 * p2);
        let m = AxisModel::Gm2 { a: if a == 0.0 { 1e-12 } else { a }, b, zeta, omega_n_rad_s: wn, white_m: 0.0 };
        let tau = ml::tau_e_s(&m).unwrap();
        assert!((r(tau) / r(0.0) - (-1.0f64).exp()).abs() < 1e-9, "{m:?}: ρ(τ_e = {tau}) = {}", r(tau) / r(0.0));
        // The first crossing: above 1/e just before.
        assert!(r(0.999 * tau) / r(0.0) > (-1.0f64).exp());
    }
}

fn fit(x: &[f64], model: ModelChoice, white: Option<bool>) -> MlFit {
    ml::fit_ml(x, 1.0, &MlOptions { model, white, starts: vec![] })
}

/// Estimates of one quantity over seeds: coverage of ±1 se within the binomial 99.7 % limits,
/// at most one estimate beyond 3 se, and mean(se)/sd(estimates) near 1 (the sd of 40
/// estimates is itself uncertain by about 11 %).
fn check_coverage(name: &str, truth: f64, est: &[f64], se: &[f64]) {
    use statrs::distribution::{Binomial, DiscreteCDF};
    let n = est.len();
    let z: Vec<f64> = est.iter().zip(se).map(|(e, s)| (e - truth) / s).collect();
    let inside = z.iter().filter(|z| z.abs() <= 1.0).count() as u64;
    let b = Binomial::new(0.6827, n as u64).unwrap();
    let (lo, hi) = (b.inverse_cdf(0.0015), b.inverse_cdf(0.9985));
    let mean = est.iter().sum::<f64>() / n as f64;
    let sd = (est.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    let ratio = se.iter().sum::<f64>() / n as f64 / sd;
    let far = z.iter().filter(|z| z.abs() > 3.0).count();
    println!("{name}: truth {truth:.5}, mean {mean:.5}, ±1 se coverage {inside}/{n} (limits {lo}–{hi}), beyond 3 se {far}, mean se / sd {ratio:.3}");
    assert!(se.iter().all(|s| s.is_finite() && *s > 0.0), "{name}: standard errors {se:?}");
    assert!((lo..=hi).contains(&inside), "{name}: coverage {inside}/{n} outside {lo}–{hi}");
    assert!(far <= 1, "{name}: {far} estimates beyond 3 se: {z:?}");
    assert!((0.7..1.4).contains(&ratio), "{name}: mean se / sd = {ratio}");
}

fn gm1_beta(m: &MlModel) -> (f64, f64) {
    match m.order {
        Order::Gm1 { beta_per_s, beta_per_s_se } => (beta_per_s, beta_per_s_se),
        Order::Gm2 { .. } => panic!("not first order"),
    }
}

const SEEDS: u64 = 40;

#[test]
fn gm1_with_white_floor_and_gaps_recovered_with_honest_errors() {
    // τ = 100 s, a white floor a quarter of σ, 4 h with 48 short and 3 long gaps.
    let (sigma, beta, white) = (4.0, 0.01, 1.0);
    let truth = AxisModel::Gm1 { sigma_m: sigma, beta_per_s: beta, white_m: white };
    let (mut b, mut s, mut w, mut crb, mut ar1) = (vec![], vec![], vec![], vec![], vec![]);
    for seed in 0..SEEDS {
        let x = gappy(truth, 4.0, 48, 3, 100 + seed);
        let f = fit(&x, ModelChoice::Only(ModelKind::Gm1), Some(true));
        let m = f.model(Kind::Gm1White).unwrap();
        assert!(m.converged && m.warnings.is_empty(), "seed {seed}: {:?}", m.warnings);
        b.push(gm1_beta(m));
        s.push((m.sigma_m, m.sigma_m_se));
        w.push((m.white_m, m.white_m_se));
        crb.push(m.cramer_rao.tau_e_rel_sd);
        ar1.push(m.cramer_rao.tau_e_rel_sd_ar1);
        if seed < 5 {
            // Given all four models, the choice is the true one.
            let all = fit(&x, ModelChoice::Auto, None);
            assert_eq!(all.selected, Some(Kind::Gm1White), "seed {seed}: {:?}", all.models.iter().map(|m| (m.kind, m.aicc)).collect::<Vec<_>>());
        }
    }
    let col = |v: &[(f64, f64)], i: usize| v.iter().map(|p| if i == 0 { p.0 } else { p.1 }).collect::<Vec<f64>>();
    check_coverage("gm1+white beta_per_s", beta, &col(&b, 0), &col(&b, 1));
    check_coverage("gm1+white sigma_m", sigma, &col(&s, 0), &col(&s, 1));
    check_coverage("gm1+white white_m", white, &col(&w, 0), &col(&w, 1));
    // The Cramér–Rao bound of the likelihood's own information matches the spread of β̂ (for
    // GM1 the relative bounds of τ_e and β are equal); the AR(1) form, which knows no white
    // floor, is below it (by a few per cent here: β rests on frequencies near β, where the
    // floor is far below the correlated part).
    let est = col(&b, 0);
    let mean = est.iter().sum::<f64>() / est.len() as f64;
    let rel_sd = (est.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (est.len() - 1) as f64).sqrt() / beta;
    let (crb, ar1) = (crb.iter().sum::<f64>() / crb.len() as f64, ar1.iter().sum::<f64>() / ar1.len() as f64);
    println!("sd(β̂)/β {rel_sd:.4}, Cramér–Rao {crb:.4}, AR(1) form {ar1:.4}");
    assert!((0.7..1.4).contains(&(crb / rel_sd)), "bound {crb} vs spread {rel_sd}");
    assert!(ar1 < crb, "AR(1) form {ar1} vs the bound {crb}");
}

#[test]
fn gm2_with_white_floor_and_gaps_recovered_with_honest_errors() {
    // Poles 0.005 and 0.1 rad/s, zero b/a = 0.5 rad/s, σ = 3 m, white 0.5 m; 4 h, 48 short and
    // 3 long gaps.
    let (p1, p2, zero, sigma, white) = (0.005, 0.1, 0.5, 3.0, 0.5);
    let truth = gm2_model(p1, p2, zero, sigma, white);
    let tau = ml::tau_e_s(&truth).unwrap();
    let mut q: Vec<Vec<(f64, f64)>> = vec![vec![]; 5];
    for seed in 0..SEEDS {
        let x = gappy(truth, 4.0, 48, 3, 200 + seed);
        let f = fit(&x, ModelChoice::Only(ModelKind::Gm2), Some(true));
        let m = f.model(Kind::Gm2White).unwrap();
        assert!(m.converged, "seed {seed}: {:?}", m.warnings);
        if m.warnings.iter().any(|w| w.code == WarningCode::ParameterFlat) {
            println!("seed {seed}: {}", m.warnings.iter().map(|w| w.message.as_str()).collect::<Vec<_>>().join("; "));
        }
        let Order::Gm2 { poles_rad_s: Some(p), poles_rad_s_se: Some(pse), .. } = m.order else { panic!("seed {seed}: {:?}", m.order) };
        for (i, v) in [(m.sigma_m, m.sigma_m_se), (m.tau_e_s, m.tau_e_s_se), (p[0], pse[0]), (p[1], pse[1]), (m.white_m, m.white_m_se)].into_iter().enumerate() {
            q[i].push(v);
        }
    }
    for (i, (name, t)) in [("sigma_m", sigma), ("tau_e_s", tau), ("slow pole", p1), ("fast pole", p2), ("white_m", white)].into_iter().enumerate() {
        let (e, s): (Vec<f64>, Vec<f64>) = q[i].iter().copied().unzip();
        check_coverage(&format!("gm2+white {name}"), t, &e, &s);
    }
}

/// sd(β̂)/β at the Cramér–Rao bound: √(I⁻¹)_ββ of the information in (ln σ, ln β[, ln w]).
fn beta_rel_bound(kind: Kind, m: &AxisModel, x: &[f64]) -> f64 {
    let info = ml::fisher_information(kind, m, x, 1.0).unwrap();
    let p = info.params.len();
    let inv = nalgebra::DMatrix::from_row_slice(p, p, &info.matrix).try_inverse().unwrap();
    inv[(1, 1)].sqrt()
}

#[test]
fn cramer_rao_bound_against_the_ar1_form_with_gaps_and_a_white_floor() {
    let (sigma, beta) = (4.0, 0.01);
    let n = 8 * 3600;
    let ar1 = gpsnoise::plan::beta_bound(beta, n as f64, 1.0);
    let full = vec![0.0; n];
    let exact = beta_rel_bound(Kind::Gm1, &AxisModel::gm1(sigma, beta), &full);
    println!("gap-free first order: bound {exact:.5}, AR(1) form {ar1:.5}");
    assert!(rel(exact, ar1) < 0.01, "bound {exact} vs AR(1) form {ar1}");
    // Gaps of 6 s every 100 s (6 % of the samples) cost β next to nothing when they are short
    // against 1/β: the bound stays that of the full record, and the AR(1) form for the samples
    // present is pessimistic.
    let mut gaps = full.clone();
    for k in (0..n).step_by(100) {
        gaps[k..(k + 6).min(n)].fill(f64::NAN);
    }
    let present = gaps.iter().filter(|v| !v.is_nan()).count();
    let (with_gaps, ar1_present) = (beta_rel_bound(Kind::Gm1, &AxisModel::gm1(sigma, beta), &gaps), gpsnoise::plan::beta_bound(beta, present as f64, 1.0));
    println!("gaps: bound {with_gaps:.5}, AR(1) form for the samples present {ar1_present:.5}");
    assert!(rel(with_gaps, exact) < 0.005 && with_gaps < ar1_present);
    // A white floor as large as σ.
    let white = beta_rel_bound(Kind::Gm1White, &AxisModel::Gm1 { sigma_m: sigma, beta_per_s: beta, white_m: sigma }, &full);
    println!("white floor: bound {white:.5}, AR(1) form {ar1:.5}");
    assert!(white > 1.05 * ar1);
}

#[test]
fn issue_held_back_case_second_order_recovered_where_the_psd_fit_loses_beta() {
    // The issue's SA-era static record, reproduced: GM2 σ = 30 m with poles 0.0013 and
    // 0.14 rad/s (zero at 1 rad/s), a 0.5 m white floor, 1 Hz, 6 h, 48 gaps of 2–6 s.
    let (p1, p2, sigma) = (0.0013, 0.14, 30.0);
    let truth = gm2_model(p1, p2, 1.0, sigma, 0.5);
    let tau = ml::tau_e_s(&truth).unwrap();
    let x = gappy(truth, 6.0, 48, 0, 11);
    let f = fit(&x, ModelChoice::Auto, None);
    assert!(f.n_gaps > 40 && f.n_gaps <= 48, "{} gaps", f.n_gaps);
    let m = f.selected_model().unwrap();
    assert!(m.kind.model() == ModelKind::Gm2, "selected {:?}", m.kind);
    for k in [Kind::Gm1, Kind::Gm1White] {
        assert!(f.model(k).unwrap().aicc > m.aicc + 100.0, "{k:?} against {:?}", m.kind);
    }
    let Order::Gm2 { poles_rad_s: Some(p), poles_rad_s_se: Some(pse), .. } = m.order else { panic!("{:?}", m.order) };
    println!("{:?}: σ {:.1} ± {:.1} m, τ_e {:.0} ± {:.0} s (true {tau:.0}), poles {:.5} ± {:.5}, {:.4} ± {:.4} rad/s, white {:.3} m", m.kind, m.sigma_m, m.sigma_m_se, m.tau_e_s, m.tau_e_s_se, p[0], pse[0], p[1], pse[1], m.white_m);
    for o in &f.models {
        println!("  {:?}: ln L {:.1}, AICc {:.1}, σ {:.1} m, τ_e {:.0} s, Cramér–Rao sd(τ_e)/τ_e {:.3} (AR(1) form {:.3})", o.kind, o.log_likelihood, o.aicc, o.sigma_m, o.tau_e_s, o.cramer_rao.tau_e_rel_sd, o.cramer_rao.tau_e_rel_sd_ar1);
    }
    for (name, est, se, t) in [("sigma_m", m.sigma_m, m.sigma_m_se, sigma), ("tau_e_s", m.tau_e_s, m.tau_e_s_se, tau), ("slow pole", p[0], pse[0], p1), ("fast pole", p[1], pse[1], p2)] {
        assert!((est - t).abs() < 3.0 * se, "{name}: {est} ± {se} vs {t}");
    }
    // Why ML is needed: the PSD fit of the same record, whose segments may not straddle a gap,
    // does not see the plateau below β and puts β at (or, when its held refit fails, below) the
    // lower bound of its band.
    let r = gpsnoise::analyze::fit_series(&x, 1.0, &Default::default()).unwrap();
    let g = r.fit.gm1.as_ref().unwrap();
    let (lo, _) = gpsnoise::fit::gm1_beta_bounds(&r.fit.bins, 1.0);
    println!("PSD fit: gm1 σ {:.1} m, β {:.2e} /s (band from {lo:.2e}), at bound {}, plateau seen {}", g.sigma_m, g.beta_per_s, g.beta_at_bound, g.plateau_seen);
    assert!((g.beta_at_bound || g.beta_per_s < lo) && !g.plateau_seen);
    // Below the bound only when the held refit failed, and then it says so.
    let refit_failed = r.fit.warnings.iter().any(|w| w.code == WarningCode::BoundRefitFailed);
    assert_eq!(refit_failed, !g.beta_at_bound, "{:?}", r.fit.warnings);
    // So analyze's rule takes the ML fit's model, and ML beside the PSD fit is this record's.
    println!("method used: {:?}", r.method_used);
    assert_eq!((r.method_used.method, r.method_used.why.code), (Some(Method::Ml), MethodReason::MlWherePsdNot));
    assert_eq!(r.method_used.kind, Some(m.kind));
    // The PSD fit's models (and the truth) as starting points change nothing: the automatic
    // starts found the maximum.
    let g2 = r.fit.gm2.as_ref().unwrap();
    let starts = vec![
        AxisModel::Gm1 { sigma_m: g.sigma_m, beta_per_s: g.beta_per_s, white_m: g.white_m },
        AxisModel::Gm2 { a: g2.a, b: g2.b, zeta: g2.zeta, omega_n_rad_s: g2.omega_n_rad_s, white_m: g2.white_m },
        truth,
    ];
    let again = ml::fit_ml(&x, 1.0, &MlOptions { starts, ..Default::default() });
    let l = again.model(m.kind).unwrap().log_likelihood;
    assert!((l - m.log_likelihood).abs() < 0.01, "ln L {l} from the given starts, {} without", m.log_likelihood);
}

#[test]
fn without_gaps_ml_and_psd_first_order_estimates_agree() {
    let (sigma, beta) = (4.0, 0.01);
    let x = sim::series(AxisModel::gm1(sigma, beta), 1.0, 8 * 3600, 7);
    let f = fit(&x, ModelChoice::Only(ModelKind::Gm1), Some(false));
    let m = f.model(Kind::Gm1).unwrap();
    let (b_ml, b_ml_se) = gm1_beta(m);
    let o = gpsnoise::analyze::FitSeriesOptions { fit: gpsnoise::fit::FitOptions { model: ModelChoice::Only(ModelKind::Gm1), white: Some(false), ..Default::default() }, ml: false, ..Default::default() };
    let r = gpsnoise::analyze::fit_series(&x, 1.0, &o).unwrap();
    let g = r.fit.gm1.as_ref().unwrap();
    println!("ML σ {:.3} ± {:.3}, β {:.5} ± {:.5}; PSD σ {:.3} ± {:.3}, β {:.5} ± {:.5}", m.sigma_m, m.sigma_m_se, b_ml, b_ml_se, g.sigma_m, g.sigma_m_se, g.beta_per_s, g.beta_per_s_se);
    assert!(!g.beta_at_bound && g.plateau_seen, "{:?}", r.fit.warnings);
    assert!((b_ml - g.beta_per_s).abs() < 3.0 * b_ml_se.hypot(g.beta_per_s_se));
    assert!((m.sigma_m - g.sigma_m).abs() < 3.0 * m.sigma_m_se.hypot(g.sigma_m_se));
    // Both against the truth too.
    assert!((b_ml - beta).abs() < 3.0 * b_ml_se && (m.sigma_m - sigma).abs() < 3.0 * m.sigma_m_se);
}

#[test]
fn unusable_records_give_warnings_not_models() {
    let codes = |f: MlFit| {
        assert!(f.models.is_empty() && f.selected.is_none());
        f.warnings.iter().map(|w| w.code).collect::<Vec<_>>()
    };
    assert_eq!(codes(fit(&[0.1; 500], ModelChoice::Auto, None)), [WarningCode::ConstantRecord]);
    assert_eq!(codes(fit(&[f64::NAN; 500], ModelChoice::Auto, None)), [WarningCode::TooFewSamples]);
    let x = sim::series(AxisModel::gm1(1.0, 0.1), 1.0, 500, 1);
    assert_eq!(codes(fit(&x[..20], ModelChoice::Auto, None)), [WarningCode::TooFewSamples]);
    assert_eq!(codes(ml::fit_ml(&x, 0.0, &MlOptions::default())), [WarningCode::IntervalInvalid]);
}
