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
        // summarises.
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
    }
}
