//! The mixed-rate fixture, tests/data/logs/sim_10hz_rmc_1hz_gga.nmea (written by `gpsnoise
//! simulate --hours 0.18 --rate 10 --gga-rate 1 --north 1.5,0.3 --east 1.2,0.2 --up 4,0.1`, see
//! tests/data/README.md): RMC at 10 Hz and GGA,
//! the only sentence with a height, at 1 Hz, as real receivers write them. Each axis must be
//! analysed on the grid of its own interval (Up every 1 s, the others every 0.1 s, the rates
//! the command wrote), and every axis must give spectra, Allan deviations, autocorrelations and
//! fits; the simulation beside the data must be the one the analysis summarises.

use gpsnoise::analyze;
use gpsnoise::model::FitModels;
use gpsnoise::grid::axis_on_grid;
use gpsnoise::series::Axis;
use gpsnoise::{allan, psd};

const LOG: &[u8] = include_bytes!("data/logs/sim_10hz_rmc_1hz_gga.nmea");
/// The first-order models (σ m, β /s) of north, east and up the fixture was simulated with.
const TRUE_GM1: [(f64, f64); 3] = [(1.5, 0.3), (1.2, 0.2), (4.0, 0.1)];
/// 0.18 h at 10 Hz.
const EPOCHS: usize = 6480;

#[test]
fn each_axis_is_on_the_grid_of_its_own_rate() {
    let (s, series) = gpsnoise::summarize_bytes(LOG, &Default::default());
    assert_eq!((s.epochs, s.fixed_epochs, s.interval_s), (EPOCHS as u64, EPOCHS as u64, Some(0.1)));
    assert_eq!((s.sentences["RMC"], s.sentences["GGA"]), (EPOCHS as u64, EPOCHS as u64 / 10));
    for (axis, dt_s, n) in [(Axis::North, 0.1, EPOCHS), (Axis::East, 0.1, EPOCHS), (Axis::Up, 1.0, EPOCHS / 10), (Axis::VelNorth, 0.1, EPOCHS), (Axis::VelEast, 0.1, EPOCHS)] {
        let g = axis_on_grid(&s, &series, axis).unwrap();
        let name = axis.name();
        assert_eq!((g.dt_s, g.values.len(), g.off_grid), (dt_s, n, 0), "{name}");
        assert!(g.values.iter().all(|v| v.is_finite()), "{name}: no gap on its own grid");
        // Spectra up to the axis' own Nyquist frequency π/Δt, from segments without gaps.
        let p = psd::welch(&g.values, g.dt_s, &Default::default()).unwrap();
        assert!(p.n_segments >= 8 && p.n_samples == n && p.n_runs == 1, "{name}: {} segments, {} samples, {} runs", p.n_segments, p.n_samples, p.n_runs);
        let nyquist = *p.omega_rad_s.last().unwrap();
        assert!((nyquist - std::f64::consts::PI / dt_s).abs() < 1e-9 * nyquist, "{name}: Nyquist {nyquist} rad/s");
        let a = allan::allan(&g.values, g.dt_s, &Default::default()).unwrap();
        assert_eq!(a.tau_s[0], dt_s, "{name}: the shortest Allan τ is the interval");
        assert!(allan::acf(&g.values, g.dt_s, &Default::default()).is_ok(), "{name}");
    }
    let e = axis_on_grid(&s, &series, Axis::VelUp).unwrap_err();
    assert_eq!(e, "the log has no vel-up velocity values");
}

#[test]
fn every_position_axis_is_identified_at_its_own_interval() {
    let a = analyze::analyze(LOG, &Default::default());
    assert!(a.errors.is_empty(), "{:?}", a.errors);
    let (s, series) = gpsnoise::summarize_bytes(LOG, &Default::default());
    for (i, (axis, dt_s)) in [(Axis::North, 0.1), (Axis::East, 0.1), (Axis::Up, 1.0)].into_iter().enumerate() {
        let name = axis.name();
        let r = &a.fits[name];
        let g1 = r.fit.gm1.as_ref().unwrap_or_else(|| panic!("{name}: no first-order fit"));
        assert_eq!(g1.discrete.dt_s, dt_s, "{name}: the model is discretised at the axis' interval");
        assert!((r.fit.record_s - EPOCHS as f64 * 0.1).abs() < 1e-9, "{name}: record {} s", r.fit.record_s);
        assert!(r.fit.selected.is_some(), "{name}: {:?}", r.fit.warnings);
        // The models the fixture was written with, recovered within three standard errors.
        let (sigma, beta) = TRUE_GM1[i];
        assert!((g1.sigma_m - sigma).abs() < 3.0 * g1.sigma_m_se, "{name}: σ {} ± {} against {sigma}", g1.sigma_m, g1.sigma_m_se);
        assert!((g1.beta_per_s - beta).abs() < 3.0 * g1.beta_per_s_se, "{name}: β {} ± {} against {beta}", g1.beta_per_s, g1.beta_per_s_se);
        // The fit as printed reads back to the same models, and the simulation beside the data
        // over the axis' grid with the analysis' seed is the one its `simulation` block
        // summarises. This is a consistency check (both come from `simulate_beside`): it pins the
        // seed convention, so the series the page draws is the one the analysis summarises.
        let printed = serde_json::to_value(r).unwrap();
        let models: FitModels = serde_json::from_value(printed).unwrap();
        assert_eq!(models, FitModels::from(&r.fit), "{name}");
        let summary = r.simulation.as_ref().unwrap();
        assert_eq!(summary.seed, i as u64, "{name}: the analysis' seed (0) plus the axis' index");
        let g = axis_on_grid(&s, &series, axis).unwrap();
        let sim = analyze::simulate_beside(models.selected_model().unwrap(), &g.values, g.dt_s, summary.seed);
        assert_eq!(sim.len(), g.values.len());
        let n = sim.len() as f64;
        let mean = sim.iter().sum::<f64>() / n;
        let sd = (sim.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        assert!((sd / summary.sd_simulated - 1.0).abs() < 1e-12, "{name}: sd {sd} vs the analysis' {}", summary.sd_simulated);
        // Independently of the analysis: the series is a draw of the model it was simulated
        // from, at the axis' own interval.
        let m = models.selected_model().unwrap();
        if let Err(e) = agrees_with_gm1(&sim, m, g.dt_s) {
            panic!("{name}: the simulation beside the data does not follow its model: {e}");
        }
        if axis == Axis::Up {
            // The check sees the interval: Up simulated every 0.1 s (the log's interval, not the
            // axis') is refused against the 1 s model.
            let wrong = analyze::simulate_beside(m, &g.values, 0.1, summary.seed);
            assert!(agrees_with_gm1(&wrong, m, g.dt_s).is_err(), "{name}: a series simulated every 0.1 s passes as one every 1 s");
        }
    }
}

/// Whether `x` (no gaps) is a plausible draw of the first-order model `m` (plus its white floor)
/// sampled every `dt_s`: its sample variance against σ² + white² and its lag-1 autocorrelation
/// against ρ₁ = σ² e^{−βΔt} / (σ² + white²) (the white floor lowers it), each within 4 standard
/// deviations of the estimator. With model autocorrelations ρ_k (ρ₀ = 1, ρ_k = σ²e^{−βkΔt}/(σ²+w²)):
/// - the sample variance of N Gaussian samples has variance 2γ₀²/N_eff with N_eff =
///   N / Σ_{k=−∞}^{∞} ρ_k², the effective number of independent samples (N(1−φ²)/(1+φ²) for pure
///   first order, φ = e^{−βΔt}: 648 samples of Up at Δt = 1 s, β ≈ 0.1 /s, count as about 64);
/// - the lag-1 autocorrelation has Bartlett's variance (1/N) Σ_{k≥1} (ρ_{k+1} + ρ_{k−1} − 2ρ₁ρ_k)²
///   ((1−φ²)/N for pure first order);
/// - both are biased by removing the sample mean, whose variance is v̄ = (γ₀/N) Σ_{|k|<N}
///   (1 − |k|/N) ρ_k: E[s²] ≈ γ₀ − v̄, E[r₁] ≈ (γ₁ − v̄)/(γ₀ − v̄) to first order in 1/N.
/// Four standard deviations: a true draw fails with probability about 1e-4 per check, while a
/// series simulated at a tenth of Δt (φ = e^{−0.01} instead of e^{−0.1}) is off ρ₁ by about 5
/// (the fixture's Up: z = 5.0; north and east, at 0.1 s, sit within 0.5).
fn agrees_with_gm1(x: &[f64], m: gpsnoise::model::AxisModel, dt_s: f64) -> Result<(), String> {
    let gpsnoise::model::AxisModel::Gm1 { sigma_m, beta_per_s, white_m } = m else {
        return Err(format!("the fixture's axes select first-order models, not {m:?}"));
    };
    assert!(x.iter().all(|v| v.is_finite()), "no gaps");
    let n = x.len();
    let nf = n as f64;
    let g0 = sigma_m.powi(2) + white_m.powi(2);
    let phi = (-beta_per_s * dt_s).exp();
    let rho = |k: usize| if k == 0 { 1.0 } else { sigma_m.powi(2) * phi.powi(k as i32) / g0 };
    // Sums over lags until the correlation has died out (ρ_k below 1e-12) or the record ends.
    let lags = (1..n).take_while(|&k| rho(k) > 1e-12).count() + 2;
    let sum_rho2 = 1.0 + 2.0 * (1..lags).map(|k| rho(k).powi(2)).sum::<f64>();
    let n_eff = nf / sum_rho2;
    let var_mean = g0 / nf * (1.0 + 2.0 * (1..lags.min(n)).map(|k| (1.0 - k as f64 / nf) * rho(k)).sum::<f64>());
    let bartlett = (1..lags).map(|k| (rho(k + 1) + rho(k - 1) - 2.0 * rho(1) * rho(k)).powi(2)).sum::<f64>() / nf;

    let mean = x.iter().sum::<f64>() / nf;
    let c0 = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / nf;
    let c1 = x.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>() / nf;
    let r1 = c1 / c0;

    let (want_var, sd_var) = (g0 - var_mean, g0 * (2.0 / n_eff).sqrt());
    let (want_r1, sd_r1) = ((g0 * rho(1) - var_mean) / (g0 - var_mean), bartlett.sqrt());
    let (z_var, z_r1) = ((c0 - want_var) / sd_var, (r1 - want_r1) / sd_r1);
    if z_var.abs() > 4.0 || z_r1.abs() > 4.0 {
        return Err(format!(
            "variance {c0:.4} m² against {want_var:.4} ± {sd_var:.4} (N_eff {n_eff:.0}: z = {z_var:.1}), lag-1 autocorrelation {r1:.4} against {want_r1:.4} ± {sd_r1:.4} (z = {z_r1:.1})"
        ));
    }
    Ok(())
}
