//! `compare` (src/compare.rs) on simulated logs against the simulator's true errors: receivers
//! side by side that share an error component (`SimOptions::shared`), one at another rate, one
//! recorded on another day. The statistics of the correlation itself (n_eff, the interval's
//! coverage) are checked against numpy in tests/reference/compare_ref.py.

use gpsnoise::analyze::AnalyzeOptions;
use gpsnoise::compare::{compare, Member};
use gpsnoise::model::AxisModel;
use gpsnoise::sim::{simulate, Shared, SimOptions, Truth};

fn log(seed: u64, rate_hz: f64, start_unix_s: f64, shared: Option<Shared>) -> (Member, Truth) {
    let o = SimOptions {
        hours: 1.0,
        rate_hz,
        seed,
        start_unix_s,
        north: AxisModel::Gm1 { sigma_m: 1.5, beta_per_s: 0.02, white_m: 0.2 },
        east: AxisModel::gm1(1.5, 0.03),
        up: AxisModel::gm1(3.0, 0.02),
        shared,
        ..SimOptions::default()
    };
    let (bytes, truth) = simulate(&o);
    let read = gpsnoise::epochs::read(&bytes, Default::default());
    (Member::new(format!("seed{seed}.nmea"), read, &AnalyzeOptions::default()), truth)
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn corr(x: &[f64], y: &[f64]) -> f64 {
    let (mx, my) = (mean(x), mean(y));
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    sxy / (sxx * syy).sqrt()
}

const START: f64 = 1_330_560_000.0;

#[test]
fn simultaneous_logs_differ_and_correlate_as_their_true_errors() {
    let shared = Some(Shared { seed: 7, model: AxisModel::gm1(2.0, 0.01) });
    let (a, ta) = log(11, 1.0, START, shared);
    let (b, tb) = log(12, 1.0, START, shared);
    // Another receiver at 2 Hz over the same hour, sharing nothing: its 1 Hz epochs are common.
    let (c, tc) = log(13, 2.0, START, None);
    let (d, _) = log(14, 1.0, START + 86_400.0, shared);
    let cmp = compare(&[a, b, c, d]);
    assert_eq!(cmp.logs.len(), 4);
    assert_eq!(cmp.logs.iter().map(|r| r.fixed_epochs).collect::<Vec<_>>(), [3600, 3600, 7200, 3600]);
    assert_eq!(cmp.logs[2].receiver.rate_hz, Some(2.0));
    assert_eq!(cmp.logs[0].receiver.sentence_types, ["GGA", "RMC"]);
    for r in &cmp.logs {
        assert_eq!(r.axes.len(), 3, "{}: {:?}", r.file, r.errors);
    }
    // The day-later log overlaps no other: three pairs, of the first three.
    assert_eq!(cmp.pairs.iter().map(|p| (p.a, p.b, p.common_epochs)).collect::<Vec<_>>(), [(0, 1, 3600), (0, 2, 3600), (1, 2, 3600)]);
    let every_other = |x: &[f64]| x.iter().step_by(2).copied().collect::<Vec<f64>>();
    let tc1 = Truth { north_m: every_other(&tc.north_m), east_m: every_other(&tc.east_m), up_m: every_other(&tc.up_m), ..Default::default() };
    for (p, (t1, t2)) in cmp.pairs.iter().zip([(&ta, &tb), (&ta, &tc1), (&tb, &tc1)]) {
        assert_eq!(p.interval_s, 1.0);
        assert_eq!(p.start_utc, "2012-03-01T00:00:00.000Z");
        for (axis, x, y) in [("north", &t1.north_m, &t2.north_m), ("east", &t1.east_m, &t2.east_m), ("up", &t1.up_m, &t2.up_m)] {
            // In one frame the difference of the read errors is the difference of the true
            // errors, up to the NMEA resolution (about 2 mm horizontally, 1 mm in height).
            let diff: Vec<f64> = x.iter().zip(y.iter()).map(|(u, v)| u - v).collect();
            let m = mean(&diff);
            let sd = (diff.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (diff.len() - 1) as f64).sqrt();
            let got = &p.differences[axis];
            assert_eq!(got.n, 3600);
            assert!((got.mean_m - m).abs() < 3e-3 && (got.std_m.unwrap() - sd).abs() < 3e-3, "{axis}: {got:?} against {m} ± {sd}");
            let k = &p.correlation[axis];
            assert!((k.r - corr(x, y)).abs() < 1e-3, "{axis}: r {} against {}", k.r, corr(x, y));
            let n_eff = k.n_eff.unwrap();
            assert!(n_eff > 3.0 && n_eff < 3600.0 / 10.0, "{axis}: n_eff {n_eff}");
            assert!(k.ci_low.unwrap() < k.r && k.r < k.ci_high.unwrap());
        }
    }
    // The shared component (σ 2 m against 1.5 m of their own horizontally, 3 m in height:
    // true correlations 0.64 and 0.31) correlates the first two.
    let k = &cmp.pairs[0].correlation;
    assert!(k["north"].ci_low.unwrap() > 0.3 && k["east"].ci_low.unwrap() > 0.3 && k["up"].ci_low.unwrap() > 0.0, "{k:?}");
}

#[test]
fn a_log_without_a_date_is_never_simultaneous_with_one_with_a_date() {
    let (a, _) = log(11, 1.0, START, None);
    let (mut b, _) = log(12, 1.0, START, None);
    assert_eq!(compare(&[a, log(12, 1.0, START, None).0]).pairs.len(), 1);
    b.log.date_known = false;
    let (a, _) = log(11, 1.0, START, None);
    assert!(compare(&[a, b]).pairs.is_empty());
}
