//! Checks of the model fits against known truth: simulated series and simulated NMEA logs with
//! known parameters over several seeds (unbiased within the reported standard errors, and the
//! standard errors match the scatter: about 68 % of ±1 se intervals hold the truth), and fits
//! that cannot be trusted say so. Shared by tests/fit.rs (native) and tests/wasm_fit.rs.
#![allow(dead_code)]

use gpsnoise::codes::{Warning, WarningCode as W};
use gpsnoise::fit::{self, FitOptions, ModelChoice};
use gpsnoise::model::{AxisModel, ModelKind};
use gpsnoise::psd::{self, PsdOptions};
use gpsnoise::sim;

pub struct Coverage {
    pub n: usize,
    pub inside_1se: usize,
    pub mean: f64,
    pub sd: f64,
    pub mean_se: f64,
}

impl Coverage {
    fn of(truth: f64, est: &[(f64, f64)]) -> Coverage {
        let n = est.len();
        let mean = est.iter().map(|e| e.0).sum::<f64>() / n as f64;
        let sd = (est.iter().map(|e| (e.0 - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        Coverage { n, inside_1se: est.iter().filter(|e| (e.0 - truth).abs() <= e.1).count(), mean, sd, mean_se: est.iter().map(|e| e.1).sum::<f64>() / n as f64 }
    }
    /// Unbiased within the scatter, honest standard errors, coverage near 68 %.
    fn check(&self, what: &str, truth: f64) {
        let frac = self.inside_1se as f64 / self.n as f64;
        let band = 3.0 * (0.68f64 * 0.32 / self.n as f64).sqrt();
        assert!((frac - 0.683).abs() < band + 0.02, "{what}: {} of {} ±1 se intervals hold the truth ({frac:.2})", self.inside_1se, self.n);
        assert!((self.mean - truth).abs() < 3.0 * self.sd / (self.n as f64).sqrt() + 0.02 * truth.abs(), "{what}: mean {} vs truth {truth} (sd {})", self.mean, self.sd);
        let ratio = self.mean_se / self.sd;
        assert!((0.6..1.45).contains(&ratio), "{what}: mean se {} vs scatter {} (ratio {ratio:.2})", self.mean_se, self.sd);
    }
}

/// First order (with and without a white floor): σ, β and w across seeds.
pub fn gm1_recovered_with_honest_errors(seeds: u64) {
    for (white, hours) in [(0.0, 6.0), (0.3, 6.0), (0.0, 4.0), (0.3, 12.0)] {
        let (sigma, beta, dt) = (2.0, 0.01, 1.0);
        let m = AxisModel::Gm1 { sigma_m: sigma, beta_per_s: beta, white_m: white };
        let n = (hours * 3600.0 / dt) as usize;
        let (mut s, mut b, mut w) = (vec![], vec![], vec![]);
        for seed in 0..seeds {
            let x = sim::series(m, dt, n, 1000 + seed);
            // Through fit_series: the automatic segment length, lengthened while the plateau
            // below β is hardly seen.
            let o = gpsnoise::analyze::FitSeriesOptions { fit: FitOptions { model: ModelChoice::Only(ModelKind::Gm1), white: Some(white > 0.0), ..Default::default() }, ml: false, ..Default::default() };
            let f = gpsnoise::analyze::fit_series(&x, dt, &o).unwrap().fit;
            let g = f.gm1.expect("gm1 fit");
            s.push((g.sigma_m, g.sigma_m_se));
            b.push((g.beta_per_s, g.beta_per_s_se));
            w.push((g.white_m, g.white_m_se));
        }
        Coverage::of(sigma, &s).check(&format!("σ (white {white}, {hours} h)"), sigma);
        Coverage::of(beta, &b).check(&format!("β (white {white}, {hours} h)"), beta);
        if white > 0.0 {
            Coverage::of(white, &w).check("white", white);
        }
    }
}

/// Second order: ζ and ω_n across seeds (a well-separated pair of real poles).
pub fn gm2_recovered_with_honest_errors(seeds: u64) {
    let (a, b, zeta, wn, dt) = (0.5, 0.2, 1.5, 0.2, 0.5);
    for (white, n) in [(0.0, 40_000), (0.1, 60_000)] {
        let m = AxisModel::Gm2 { a, b, zeta, omega_n_rad_s: wn, white_m: white };
        let (mut zs, mut ws, mut bs) = (vec![], vec![], vec![]);
        for seed in 0..seeds {
            let x = sim::series(m, dt, n, 2000 + seed);
            let p = psd::welch(&x, dt, &PsdOptions::default()).unwrap();
            let f = fit::fit_psd(&p, n as f64 * dt, &FitOptions { model: ModelChoice::Only(ModelKind::Gm2), white: Some(white > 0.0), ..Default::default() });
            let g = f.gm2.expect("gm2 fit");
            zs.push((g.zeta, g.zeta_se));
            ws.push((g.omega_n_rad_s, g.omega_n_rad_s_se));
            bs.push((g.b, g.b_se));
        }
        Coverage::of(zeta, &zs).check(&format!("ζ (white {white})"), zeta);
        Coverage::of(wn, &ws).check(&format!("ω_n (white {white})"), wn);
        Coverage::of(b, &bs).check(&format!("b (white {white})"), b);
    }
}

/// Simulated NMEA logs with known per-axis models: `analyze` recovers each within 3 se and
/// prefers the first-order model when the truth is first order. And issue 15's test through
/// `analyze`: on this log without gaps, the PSD and ML selected models (all four fitted, each
/// side choosing its own) agree in σ and τ_e within three combined standard errors, no
/// disagreement is raised, and the PSD fit is the method used.
pub fn simulated_logs_are_identified() {
    let o = sim::SimOptions {
        hours: 8.0,
        north: AxisModel::gm1(3.0, 0.01),
        east: AxisModel::Gm1 { sigma_m: 2.0, beta_per_s: 0.02, white_m: 0.2 },
        up: AxisModel::gm1(6.0, 0.005),
        ..Default::default()
    };
    let (bytes, _) = sim::simulate(&o);
    let a = gpsnoise::analyze::analyze(&bytes, &Default::default());
    for (name, m) in [("north", o.north), ("east", o.east), ("up", o.up)] {
        let AxisModel::Gm1 { sigma_m, beta_per_s, .. } = m else { unreachable!() };
        let f = &a.fits[name].fit;
        let g = f.gm1.as_ref().unwrap();
        assert!((g.beta_per_s - beta_per_s).abs() < 3.0 * g.beta_per_s_se, "{name}: β {} ± {} vs {beta_per_s}", g.beta_per_s, g.beta_per_s_se);
        assert!((g.sigma_m - sigma_m).abs() < 3.0 * g.sigma_m_se, "{name}: σ {} ± {} vs {sigma_m}", g.sigma_m, g.sigma_m_se);
        assert_eq!(f.selected, Some(ModelKind::Gm1), "{name}: {:?}", f.warnings);
        let s = a.fits[name].simulation.as_ref().unwrap();
        assert!((s.sd_simulated / s.sd_data - 1.0).abs() < 0.5, "{name}: simulated sd {} vs data {}", s.sd_simulated, s.sd_data);
        let psd = serde_json::to_value(&f.gm1).unwrap();
        let ml = serde_json::to_value(a.fits[name].ml.as_ref().unwrap().selected_model().unwrap()).unwrap();
        for q in ["sigma_m", "tau_e_s"] {
            let v = |m: &serde_json::Value, k: &str| m[k].as_f64().unwrap();
            let (d, se) = ((v(&psd, q) - v(&ml, q)).abs(), v(&psd, &format!("{q}_se")).hypot(v(&ml, &format!("{q}_se"))));
            assert!(d < 3.0 * se, "{name} {q}: PSD {} ML {} ({}): |Δ| = {:.2} combined se", v(&psd, q), v(&ml, q), ml["kind"], d / se);
        }
        assert!(!f.warnings.iter().any(|w| w.code == W::PsdMlDisagree), "{name}: {:?}", f.warnings);
        let mu = &a.fits[name].method_used;
        assert_eq!((mu.method, mu.why.code), (Some(gpsnoise::codes::Method::Psd), gpsnoise::codes::MethodReason::PsdDetermined), "{name}");
        assert_eq!(a.fits[name].curves.ml.len(), a.fits[name].curves.omega_rad_s.len(), "{name}: ML's curve on the curves' grid");
    }
    // White velocity noise is found flat, with its σ.
    for name in ["north", "east"] {
        let v = &a.velocity_noise[name];
        assert!(v.flatness.flat, "{name}: slope {} ± {}", v.flatness.slope_db_per_decade, v.flatness.slope_db_per_decade_se);
        assert!((v.flatness.sigma_from_level / o.vel_sigma_mps - 1.0).abs() < 0.1, "{name}: σ_v {}", v.flatness.sigma_from_level);
    }
}

/// Fits that cannot be trusted say so.
pub fn untrustworthy_fits_are_flagged() {
    let has = |w: &[Warning], c: W| w.iter().any(|x| x.code == c);
    // A record of a few time constants.
    let x = sim::series(AxisModel::gm1(3.0, 0.002), 1.0, 3000, 9);
    let p = psd::welch(&x, 1.0, &PsdOptions { nperseg: Some(512), ..Default::default() }).unwrap();
    let f = fit::fit_psd(&p, 3000.0, &FitOptions::default());
    assert!(has(&f.warnings, W::RecordTooShort) || has(&f.warnings, W::PlateauNotSeen) || has(&f.warnings, W::BetaNotDetermined), "{:?}", f.warnings);
    // Segments much shorter than the time constant: β rests on the segment length.
    let x = sim::series(AxisModel::gm1(3.0, 0.001), 1.0, 86_400, 13);
    let p = psd::welch(&x, 1.0, &PsdOptions { nperseg: Some(256), ..Default::default() }).unwrap();
    let f = fit::fit_psd(&p, 86_400.0, &FitOptions::default());
    assert!(has(&f.warnings, W::PlateauNotSeen) || has(&f.warnings, W::BetaNotDetermined), "{:?}", f.warnings);
    // White noise: no correlated component.
    let x = sim::series(AxisModel::Gm1 { sigma_m: 0.0, beta_per_s: 1.0, white_m: 1.0 }, 1.0, 20_000, 10);
    let p = psd::welch(&x, 1.0, &PsdOptions::default()).unwrap();
    let f = fit::fit_psd(&p, 20_000.0, &FitOptions { white: Some(false), model: ModelChoice::Only(ModelKind::Gm1), ..Default::default() });
    // Flat: β pushed to or past Nyquist (held at the upper bound, or warned as near Nyquist).
    assert!(has(&f.warnings, W::BetaAtUpperBound) || has(&f.warnings, W::BetaNearNyquist), "{:?}", f.warnings);
    // Too few bins to fit anything.
    let x = sim::series(AxisModel::gm1(1.0, 0.1), 1.0, 40, 11);
    let p = psd::welch(&x, 1.0, &PsdOptions { nperseg: Some(8), ..Default::default() }).unwrap();
    let f = fit::fit_psd(&p, 40.0, &FitOptions::default());
    assert!(f.selected.is_none() && has(&f.warnings, W::TooFewBins), "{:?}", f.warnings);
    // A receiver that holds its position (metre steps every 10 minutes, a millimetre change at
    // one epoch in ten): `position_held` is decided per log from the receiver's state
    // (tests/quality.rs), not from a bare series.
    let jitter = sim::series(AxisModel::Gm1 { sigma_m: 0.0, beta_per_s: 1.0, white_m: 0.001 }, 1.0, 20_000, 14);
    let steps = sim::series(AxisModel::Gm1 { sigma_m: 0.0, beta_per_s: 1.0, white_m: 3.0 }, 1.0, 40, 15);
    let held: Vec<f64> = (0..20_000).map(|i| steps[i / 600] + jitter[i - i % 10]).collect();
    // Millimetre jitter without the steps: segments of 64 s see the jitter only, so the model
    // explains almost none of the record's variance, and says so.
    let f = gpsnoise::analyze::fit_series(&held, 1.0, &gpsnoise::analyze::FitSeriesOptions { psd: PsdOptions { nperseg: Some(64), ..Default::default() }, ..Default::default() }).unwrap().fit;
    assert!(has(&f.warnings, W::ModelExplainsLittle), "{:?}", f.warnings);
    // A first-order truth: the second order adds nothing.
    let x = sim::series(AxisModel::gm1(2.0, 0.01), 1.0, 43_200, 12);
    let p = psd::welch(&x, 1.0, &PsdOptions::default()).unwrap();
    let f = fit::fit_psd(&p, 43_200.0, &FitOptions::default());
    assert_eq!(f.selected, Some(ModelKind::Gm1), "{:?}", f.warnings);
}

/// The sampled spectra the fit uses against the analytic sums: GM1 against the closed form
/// of psd::gm1_sampled_psd, GM2 against Δt Σ R(kΔt)e^{−iωkΔt} with the continuous
/// autocovariance from the partial-fraction (two real poles) form.
pub fn sampled_spectra_are_right() {
    // GM1: against Δt Σ_k σ²Ψ^|k| cos(ωkΔt) summed directly, and against the continuous
    // 2σ²β/(ω² + β²) where βΔt and ωΔt are tiny (where the textbook closed form cancels).
    for (s, b, dt) in [(2.0f64, 0.01f64, 1.0f64), (3.0, 5.0, 0.5), (1.0, 0.2, 0.1)] {
        let psi = (-b * dt).exp();
        for w in [1e-4, 0.01, 1.0, 3.0] {
            let mut sum = 1.0;
            let mut pk = 1.0;
            for k in 1..200_000 {
                pk *= psi;
                if pk < 1e-18 {
                    break;
                }
                sum += 2.0 * pk * (w * k as f64 * dt).cos();
            }
            let want = dt * s * s * sum;
            let got = fit::gm1_sampled(s, b, dt, w);
            assert!((got / want - 1.0).abs() < 1e-9, "gm1 {s} {b} {dt} {w}: {got} vs sum {want}");
        }
    }
    let (s, b, dt, w) = (1.0, 1e-6, 0.05, 1e-4);
    let cont = 2.0 * s * s * b / (w * w + b * b);
    assert!((fit::gm1_sampled(s, b, dt, w) / cont - 1.0).abs() < 1e-6, "gm1 tiny βΔt: {} vs {cont}", fit::gm1_sampled(s, b, dt, w));
    // Overdamped: poles p1, p2; y = b ξ + a ξ'. R(τ) from the spectrum's partial fractions:
    // S(ω) = Σ_i c_i 2p_i/(ω² + p_i²) ⇒ R(τ) = Σ_i c_i e^{−p_i|τ|}.
    let (a, b, z, wn, dt) = (0.5, 0.2, 1.5, 0.2, 0.5);
    let q = (z * z - 1.0f64).sqrt();
    let (p1, p2) = (wn * (z - q), wn * (z + q));
    // (a²ω² + b²)/((ω²+p1²)(ω²+p2²)) = A/(ω²+p1²) + B/(ω²+p2²)
    let big_a = (b * b - a * a * p1 * p1) / (p2 * p2 - p1 * p1);
    let big_b = (a * a * p2 * p2 - b * b) / (p2 * p2 - p1 * p1);
    let r = |t: f64| big_a / (2.0 * p1) * (-p1 * t.abs()).exp() + big_b / (2.0 * p2) * (-p2 * t.abs()).exp();
    let omegas = [0.001, 0.05, 0.5, 2.0, 6.0];
    let got = fit::gm2_sampled(a, b, z, wn, dt, &omegas);
    for (i, &w) in omegas.iter().enumerate() {
        let mut sum = r(0.0);
        for k in 1..20_000 {
            sum += 2.0 * r(k as f64 * dt) * (w * k as f64 * dt).cos();
        }
        let want = dt * sum;
        assert!((got[i] / want - 1.0).abs() < 1e-6, "gm2 at {w}: {} vs sum {want}", got[i]);
    }
}

/// The same bins and objective through scipy.optimize.curve_fit (absolute sigma, method lm,
/// many starts; tests/data/expected/fit/*.curve_fit.json from tests/reference/fit_ref.py):
/// the same optimum and standard errors.
pub fn fit_matches_curve_fit() {
    use serde_json::Value;
    let bins: Value = serde_json::from_str(include_str!("../data/expected/fit/gm1_white.bins.json")).unwrap();
    let refs: Value = serde_json::from_str(include_str!("../data/expected/fit/gm1_white.curve_fit.json")).unwrap();
    let col = |k: &str| -> Vec<f64> { bins["bins"][k].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect() };
    let b = fit::FitBins { omega_rad_s: col("omega_rad_s"), y: col("y"), s: col("s"), dof: col("dof") };
    let num = |v: &Value, k: &str| v[k].as_f64().unwrap();
    let dt = num(&bins, "dt_s");
    let f = fit::fit_bins(b, dt, num(&bins, "variance"), num(&bins, "record_s"), num(&bins, "resolution_rad_s"), &FitOptions { white: Some(true), ..Default::default() });
    let close = |what: &str, got: f64, want: f64, rel: f64| assert!((got / want - 1.0).abs() < rel, "{what}: {got} vs curve_fit {want}");
    let (g, r) = (f.gm1.as_ref().unwrap(), &refs["gm1"]);
    assert!((g.stats.chi2 - num(r, "chi2")).abs() < 1e-8 * num(r, "chi2"), "χ² {} vs {}", g.stats.chi2, num(r, "chi2"));
    for (what, got, key) in [("σ", g.sigma_m, "sigma_m"), ("β", g.beta_per_s, "beta_per_s"), ("w", g.white_m, "white_m")] {
        close(what, got, num(r, key), 1e-5);
    }
    for (what, got, key) in [("se σ", g.sigma_m_se, "sigma_m_se"), ("se β", g.beta_per_s_se, "beta_per_s_se"), ("se w", g.white_m_se, "white_m_se")] {
        close(what, got, num(r, key), 1e-3);
    }
    let (g, r) = (f.gm2.as_ref().unwrap(), &refs["gm2"]);
    assert!((g.stats.chi2 - num(r, "chi2")).abs() < 1e-6 * num(r, "chi2"), "gm2 χ² {} vs {}", g.stats.chi2, num(r, "chi2"));
    for (what, got, key) in [("a", g.a, "a"), ("b", g.b, "b"), ("ζ", g.zeta, "zeta"), ("ω_n", g.omega_n_rad_s, "omega_n_rad_s"), ("w2", g.white_m, "white_m")] {
        close(what, got, num(r, key), 1e-4);
    }
    // The trigamma behind s: ψ'(1) = π²/6, ψ'(1/2) = π²/2.
    let pi2 = std::f64::consts::PI.powi(2);
    assert!((fit::trigamma(1.0) / (pi2 / 6.0) - 1.0).abs() < 1e-11);
    assert!((fit::trigamma(0.5) / (pi2 / 2.0) - 1.0).abs() < 1e-11);
}

/// ML beside the PSD fit in `analyze` on the committed mixed-rate fixture against the native
/// build's (tests/data/expected/ml/sim_10hz_rmc_1hz_gga.analyze_ml.json, the CLI's output): the
/// same selected kind and method; the maximised ln L to 1e-9 relative; σ and τ_e and their
/// standard errors within 1e-3 of a standard error. Not bit for bit, and not 1e-9 on the
/// estimates: the search stops within 1e-4 in its log-parameters, and the native and the wasm
/// build's sin/exp differ in the last bits, so the two searches stop at nearby points of a
/// flat maximum (measured: up to 1e-8 relative on this fixture, 7e-6 on the 24 h sample).
pub fn ml_in_analyze_equals_the_native_build(a: &serde_json::Value) {
    let want: serde_json::Value = serde_json::from_str(include_str!("../data/expected/ml/sim_10hz_rmc_1hz_gga.analyze_ml.json")).unwrap();
    for (axis, w) in want["fits"].as_object().unwrap() {
        let f = &a["fits"][axis];
        let ml = &f["ml"];
        assert_eq!(ml["selected_kind"], w["selected_kind"], "{axis}");
        assert_eq!(f["method_used"]["method"], w["method_used"], "{axis}");
        let got = ml["models"].as_array().unwrap().iter().find(|m| m["kind"] == w["selected_kind"]).unwrap();
        let v = |m: &serde_json::Value, k: &str| m[k].as_f64().unwrap();
        let (wm, l) = (&w["model"], v(&w["model"], "log_likelihood"));
        assert!((v(got, "log_likelihood") - l).abs() <= 1e-9 * l.abs(), "{axis}: ln L {} vs {l}", v(got, "log_likelihood"));
        for (k, se) in [("sigma_m", "sigma_m_se"), ("tau_e_s", "tau_e_s_se"), ("sigma_m_se", "sigma_m_se"), ("tau_e_s_se", "tau_e_s_se")] {
            assert!((v(got, k) - v(wm, k)).abs() <= 1e-3 * v(wm, se), "{axis} {k}: {} vs {}", v(got, k), v(wm, k));
        }
        assert_eq!((&got["n_used"], &got["n_gaps"]), (&wm["n_used"], &wm["n_gaps"]), "{axis}");
    }
}
