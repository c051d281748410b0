//! The synthetic static log: written by the simulator, read back by the reader, compared with
//! the simulator's true errors (which never pass through NMEA) and with Monte Carlo bounds.

use gpsnoise::sim::{simulate, SimOptions};

#[test]
fn default_sample_reads_back_to_the_true_errors() {
    let o = SimOptions::default();
    let (bytes, truth) = simulate(&o);
    let (s, series) = gpsnoise::summarize_bytes(&bytes, &Default::default());
    assert_eq!((s.epochs, s.fixed_epochs, s.lines, s.used), (86_400, 86_400, 172_800, 172_800));
    assert!(s.rejected.is_empty() && s.not_used.is_empty(), "{:?} {:?}", s.rejected, s.not_used);
    assert_eq!(s.rate_hz, Some(1.0));
    assert_eq!(s.duration_s, Some(86_399.0));
    assert_eq!(s.start_utc.as_deref(), Some("2012-03-01T00:00:00.000Z"));
    assert_eq!(s.gaps.count + s.time_backwards, 0);
    // The reference is the mean position, so the read errors are the true errors less their
    // mean, up to the NMEA resolution (1e-6 minute ≈ 2 mm, 1 mm in height).
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    for (name, read, true_) in [
        ("north", &series.north_m, &truth.north_m),
        ("east", &series.east_m, &truth.east_m),
        ("up", &series.up_m, &truth.up_m),
    ] {
        let m = mean(true_);
        let worst = read.iter().zip(true_.iter()).map(|(r, t)| (r - (t - m)).abs()).fold(0.0, f64::max);
        assert!(worst < 3e-3, "{name}: worst {worst} m");
    }
    // Velocity: speed to 1e-4 knot and course to 1e-3 degree.
    for (read, true_) in [(&series.vel_north_mps, &truth.vel_north_mps), (&series.vel_east_mps, &truth.vel_east_mps)] {
        let worst = read.iter().zip(true_.iter()).map(|(r, t)| (r - t).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-4, "velocity worst {worst} m/s");
    }
    assert!(s.velocity.up.is_none());
}

#[test]
fn sample_statistics_within_monte_carlo_bounds_of_table_2() {
    // For a first-order Gauss-Markov record of length T ≫ 1/β the sample variance has relative
    // standard deviation ≈ √(2/(βT)); for white velocity noise, std/σ has sd ≈ 1/√(2N).
    for seed in [1, 2, 3] {
        let o = SimOptions { seed, ..SimOptions::default() };
        let (bytes, _) = simulate(&o);
        let (s, _) = gpsnoise::summarize_bytes(&bytes, &Default::default());
        let p = s.position.unwrap();
        let t = 86_400.0;
        for (name, axis, gm) in [("north", p.north, o.north), ("east", p.east, o.east), ("up", p.up.unwrap(), o.up)] {
            let gpsnoise::model::AxisModel::Gm1 { sigma_m, beta_per_s, .. } = gm else { unreachable!("Table 2 is first order") };
            let rel = (axis.std_m.unwrap() / sigma_m).powi(2) - 1.0;
            let bound = 4.0 * (2.0 / (beta_per_s * t)).sqrt();
            assert!(rel.abs() < bound, "seed {seed} {name}: s²/σ² − 1 = {rel:.3}, bound {bound:.3}");
        }
        for v in [s.velocity.north.unwrap(), s.velocity.east.unwrap()] {
            let rel = v.std_mps.unwrap() / o.vel_sigma_mps - 1.0;
            assert!(rel.abs() < 4.0 / (2.0 * 86_400f64).sqrt(), "seed {seed}: velocity std off by {rel:.4}");
        }
    }
}

#[test]
fn midnight_crossing_and_high_rate() {
    // 20 Hz across midnight: times stay monotonic, the date advances.
    let o = SimOptions { hours: 0.1, rate_hz: 20.0, start_unix_s: 1_330_560_000.0 - 180.0, ..SimOptions::default() };
    let (bytes, _) = simulate(&o);
    let (s, series) = gpsnoise::summarize_bytes(&bytes, &Default::default());
    assert_eq!(s.fixed_epochs, 7200);
    assert_eq!(s.time_backwards, 0);
    assert_eq!(s.gaps.count, 0);
    assert_eq!(s.rate_hz, Some(20.0));
    assert_eq!(s.start_utc.as_deref(), Some("2012-02-29T23:57:00.000Z"));
    assert_eq!(s.end_utc.as_deref(), Some("2012-03-01T00:02:59.950Z"));
    assert!(series.t_s.windows(2).all(|w| (w[1] - w[0] - 0.05).abs() < 1e-9));
}

#[test]
fn heights_at_a_lower_rate_read_back_on_their_own_epochs() {
    // 10 Hz RMC with 1 Hz GGA: heights only at whole seconds, horizontal positions everywhere.
    let o = SimOptions { hours: 0.05, rate_hz: 10.0, gga_rate_hz: Some(1.0), ..SimOptions::default() };
    let (bytes, truth) = simulate(&o);
    let (s, series) = gpsnoise::summarize_bytes(&bytes, &Default::default());
    assert_eq!((s.epochs, s.fixed_epochs, s.used), (1800, 1800, 1980));
    assert_eq!((s.sentences["RMC"], s.sentences["GGA"]), (1800, 180));
    assert_eq!(s.interval_s, Some(0.1));
    let has_height: Vec<bool> = series.up_m.iter().map(|v| v.is_finite()).collect();
    assert!(has_height.iter().enumerate().all(|(k, h)| *h == (k % 10 == 0)));
    assert!(series.north_m.iter().chain(&series.east_m).all(|v| v.is_finite()));
    // The heights read are the true errors of their epochs less their mean, to 1 mm.
    let sampled: Vec<f64> = truth.up_m.iter().step_by(10).copied().collect();
    let m = sampled.iter().sum::<f64>() / sampled.len() as f64;
    let read: Vec<f64> = series.up_m.iter().copied().filter(|v| v.is_finite()).collect();
    let worst = read.iter().zip(&sampled).map(|(r, t)| (r - (t - m)).abs()).fold(0.0, f64::max);
    assert!(read.len() == 180 && worst < 2e-3, "{} heights, worst {worst} m", read.len());
    // A GGA rate equal to the log's is the default: a GGA at every epoch.
    let (all, _) = simulate(&SimOptions { gga_rate_hz: None, ..o.clone() });
    let (every, _) = simulate(&SimOptions { gga_rate_hz: Some(10.0), ..o.clone() });
    assert_eq!(all, every);
    for bad in [0.0, 3.0, 20.0, f64::NAN] {
        assert!(gpsnoise::sim::validate(&SimOptions { gga_rate_hz: Some(bad), ..o.clone() }).is_err(), "gga_rate_hz {bad}");
    }
}

/// `gpsnoise simulate --start` refuses what the log cannot carry or what would roll over: a year
/// outside 1980–2079 (RMC's two-digit year, read back in that window), a time of day out of
/// range, a date that does not exist. Exit 2, one line on stderr naming the flag, nothing on
/// stdout. In range, the log starts where asked.
#[test]
fn simulate_refuses_a_start_out_of_range() {
    use std::process::Command;
    let run = |start: &str| Command::new(env!("CARGO_BIN_EXE_gpsnoise")).args(["simulate", "--hours", "0.001", "--start", start]).output().unwrap();
    for start in [
        "4294967295-01-01",
        "2080-01-01T00:00:00",
        "1979-12-31T23:59:59",
        "2023-01-01T99:99:99",
        "2023-01-01T24:00:00",
        "2023-01-01T23:60:00",
        "2023-01-01T23:59:60",
        "2023-01-01T12:00:-1",
        "2023-01-01T12:00:NaN",
        "2023-02-29T00:00:00",
        "2023-01-01T12:00",
    ] {
        let o = run(start);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{start}: {err}");
        assert!(o.stdout.is_empty(), "{start}: wrote to stdout");
        assert_eq!(err.lines().count(), 1, "{start}: {err}");
        assert!(err.contains("--start wants"), "{start}: {err}");
    }
    for (start, want) in [("1980-01-01", "010180"), ("2079-12-31T23:59:59.5Z", "311279"), ("2024-02-29T12:34:56", "290224")] {
        let o = run(start);
        assert_eq!(o.status.code(), Some(0), "{start}: {}", String::from_utf8_lossy(&o.stderr));
        let log = String::from_utf8(o.stdout).unwrap();
        let rmc = log.lines().find(|l| l.contains("RMC,")).expect("an RMC sentence");
        assert_eq!(rmc.split(',').nth(9), Some(want), "{start}: {rmc}");
    }
}
