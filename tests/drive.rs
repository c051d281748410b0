//! The simulated drive: its path is smooth and within a vehicle's bounds, its truth reads back
//! through the project's reader to the printed precision, its rover log holds the injected errors
//! (recovered through the truth with the geodesy module, not through the drive's own frames), and
//! those errors have their models' statistics.

use gpsnoise::drive::{self, DriveOptions, Outage, Path, LIMITS};
use gpsnoise::geodesy::{self, Geodetic, LocalFrame};
use gpsnoise::model::AxisModel;
use gpsnoise::series::Series;
use gpsnoise::sim::SimOptions;

fn opts(hours: f64, seed: u64) -> DriveOptions {
    DriveOptions { rover: SimOptions { hours, seed, ..SimOptions::default() }, ..DriveOptions::default() }
}

fn read(bytes: &[u8], reference: Geodetic) -> (gpsnoise::series::Summary, Series) {
    gpsnoise::summarize_bytes(bytes, &gpsnoise::LogOptions { reference: Some(reference), ..Default::default() })
}

#[test]
fn path_is_smooth_and_within_a_vehicles_bounds() {
    // Every 10 ms of two hours, for three seeds: the speed, accelerations, yaw rate and jerk stay
    // within the limits, the velocity and acceleration vectors have no jumps, and the drive
    // does what drives do (fast stretches, stops, turns both ways).
    let dt = 0.01;
    for seed in [1, 2, 3] {
        let p = Path::new(seed, 7200.0);
        let (mut prev_v, mut prev_a): (Option<[f64; 2]>, Option<[f64; 2]>) = (None, None);
        let (mut top, mut standing_s, mut left, mut right) = (0.0f64, 0.0, 0.0, 0.0);
        let mut max_jerk = 0.0f64;
        for k in 0..=720_000 {
            let m = p.motion_at(k as f64 * dt);
            let lat = m.speed_mps * m.yaw_rate_rad_s;
            assert!((0.0..=LIMITS.max_speed_mps + 1e-9).contains(&m.speed_mps), "seed {seed} t {}: speed {}", k as f64 * dt, m.speed_mps);
            assert!(m.accel_mps2 <= LIMITS.max_accel_mps2 + 1e-9 && m.accel_mps2 >= -LIMITS.max_brake_mps2 - 1e-9, "accel {}", m.accel_mps2);
            assert!(lat.abs() <= LIMITS.max_lateral_mps2 + 1e-9, "lateral {lat}");
            assert!(m.yaw_rate_rad_s.abs() <= LIMITS.max_yaw_rate_rad_s + 1e-9);
            let (s, c) = m.heading_rad.sin_cos();
            let v = [m.speed_mps * c, m.speed_mps * s];
            // Acceleration vector: along-track a, to the right v·ω.
            let a = [m.accel_mps2 * c - lat * s, m.accel_mps2 * s + lat * c];
            if let (Some(pv), Some(pa)) = (prev_v, prev_a) {
                let dv = (v[0] - pv[0]).hypot(v[1] - pv[1]) / dt;
                assert!(dv <= 3.7, "seed {seed}: velocity jumps ({dv} m/s²)");
                let j = (a[0] - pa[0]).hypot(a[1] - pa[1]) / dt;
                max_jerk = max_jerk.max(j);
            }
            prev_v = Some(v);
            prev_a = Some(a);
            top = top.max(m.speed_mps);
            if m.speed_mps == 0.0 {
                standing_s += dt;
            }
            if m.yaw_rate_rad_s > 0.05 {
                right += dt;
            } else if m.yaw_rate_rad_s < -0.05 {
                left += dt;
            }
        }
        // Turns are at constant speed, so the jerk is the longitudinal or the lateral one,
        // within the limit, plus the turning of the lateral acceleration itself (v·ω²).
        assert!(max_jerk <= LIMITS.max_jerk_mps3 + LIMITS.max_lateral_mps2 * LIMITS.max_yaw_rate_rad_s, "seed {seed}: jerk {max_jerk} m/s³");
        assert!(top > 20.0 && standing_s > 30.0 && left > 30.0 && right > 30.0, "seed {seed}: top {top}, standing {standing_s} s, left {left} s, right {right} s");
    }
}

#[test]
fn positions_are_the_integral_of_the_velocity() {
    // Central differences of the walker's positions over 0.1 s against the velocity midway
    // (a finite-difference error of at most jerk·h²/24 ≈ 1e-3 m/s), and the height's rate
    // against the hills' slope times the speed.
    let p = Path::new(5, 1800.0);
    let mut w = p.walker();
    let mut prev = w.at(0.0).0;
    for k in 1..18_000 {
        let t = k as f64 * 0.1;
        let (mid, m) = w.at(t - 0.05);
        let (next, _) = w.at(t);
        let v = m.vel_ne_mps();
        for i in 0..2 {
            assert!(((next[i] - prev[i]) / 0.1 - v[i]).abs() < 2e-3, "t {t}: {i} {} vs {}", (next[i] - prev[i]) / 0.1, v[i]);
        }
        assert!((mid[2] - m.up_m).abs() < 1e-12);
        prev = next;
    }
}

#[test]
fn truth_reads_back_to_the_path_at_the_printed_precision() {
    // With an outage and a time offset: the truth's epochs are the 10 Hz lattice from 2 s before
    // the rover to 2 s after, less the outage; each is the path at its stamp less the offset, to
    // 1e-6 minute of arc (0.93 mm) and 0.5 mm of height; its RMC velocity is the path's to the
    // printed 1e-4 knot and 1e-3 degree.
    let o = DriveOptions { truth_time_offset_s: 0.37, truth_outage: Some(Outage { start_s: 100.0, duration_s: 3.0 }), ..opts(0.25, 4) };
    drive::validate(&o).unwrap();
    let d = drive::simulate(&o);
    let (s, ser) = read(&d.truth, o.rover.truth);
    assert!(s.rejected.is_empty() && s.not_used.is_empty(), "{:?} {:?}", s.rejected, s.not_used);
    let want: u64 = (899 + 4) * 10 + 1 - 30;
    assert_eq!(s.fixed_epochs, want);
    assert_eq!(s.rate_hz, Some(10.0));
    assert_eq!(s.start_utc.as_deref(), Some("2012-02-29T23:59:58.000Z"));
    assert_eq!(s.end_utc.as_deref(), Some("2012-03-01T00:15:01.000Z"));
    let path = Path::new(o.rover.seed, 900.0 + 0.37);
    let mut w = path.walker();
    let (mut worst_h, mut worst_u, mut worst_v) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..ser.t_s.len() {
        let t = ser.t_s[i] - 2.0;
        assert!(!(100.0..103.0).contains(&t), "truth epoch in the outage at {t}");
        let (neu, m) = w.at(t - 0.37);
        worst_h = worst_h.max((ser.north_m[i] - neu[0]).abs()).max((ser.east_m[i] - neu[1]).abs());
        worst_u = worst_u.max((ser.up_m[i] - neu[2]).abs());
        let v = m.vel_ne_mps();
        worst_v = worst_v.max((ser.vel_north_mps[i] - v[0]).abs()).max((ser.vel_east_mps[i] - v[1]).abs());
    }
    assert!(worst_h < 1.0e-3 && worst_u < 0.51e-3, "horizontal {worst_h} m, up {worst_u} m");
    assert!(worst_v < 3e-4, "velocity {worst_v} m/s");
}

#[test]
fn rover_holds_path_plus_lever_arm_plus_the_injected_errors() {
    // The truth's epochs include the rover's (whole seconds, no offset): the rover's ECEF minus
    // the truth's, in the truth's own local frame, less the lever arm, is the injected error to
    // the printed precision of both files; the lever arm is along/cross of the truth's heading;
    // the RMC velocity is the truth's plus ω × arm plus the white error.
    let (along, cross) = (0.8, -0.35);
    let o = DriveOptions { lever_arm_along_m: along, lever_arm_cross_m: cross, ..opts(0.5, 6) };
    let d = drive::simulate(&o);
    let inj = &d.injected;
    assert_eq!(inj.t_s.len(), 1800);
    let (_, rover) = read(&d.log, o.rover.truth);
    let (_, truth) = read(&d.truth, o.rover.truth);
    let origin = LocalFrame::new(o.rover.truth);
    let ecef = |s: &Series, i: usize| geodesy::to_ecef(origin.geodetic_at([s.north_m[i], s.east_m[i], s.up_m[i]]));
    let path = Path::new(6, 1800.0);
    let (mut worst, mut worst_lever, mut worst_v) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..1800 {
        let j = 20 + 10 * k; // the truth epoch at the rover's
        assert!((truth.t_s[j] - 2.0 - rover.t_s[k]).abs() < 1e-9);
        let at = LocalFrame::new(geodesy::from_ecef(ecef(&truth, j)));
        let e = at.neu_of_ecef(ecef(&rover, k));
        let heading = truth.vel_east_mps[j].atan2(truth.vel_north_mps[j]);
        let m = path.motion_at(k as f64);
        if m.speed_mps > 3.0 {
            // Heading from the truth file (course to 1e-3 degree).
            let (s, c) = heading.sin_cos();
            let lever = [along * c - cross * s, along * s + cross * c];
            worst_lever = worst_lever.max((lever[0] - inj.lever_north_m[k]).abs()).max((lever[1] - inj.lever_east_m[k]).abs());
        }
        let got = [e[0] - inj.lever_north_m[k], e[1] - inj.lever_east_m[k], e[2]];
        let want = [inj.errors.north_m[k], inj.errors.east_m[k], inj.errors.up_m[k]];
        for i in 0..3 {
            worst = worst.max((got[i] - want[i]).abs());
        }
        let w = m.yaw_rate_rad_s;
        let turn = m.body_to_ne(-cross * w, along * w);
        let dv = [rover.vel_north_mps[k] - truth.vel_north_mps[j] - turn[0], rover.vel_east_mps[k] - truth.vel_east_mps[j] - turn[1]];
        worst_v = worst_v.max((dv[0] - inj.errors.vel_north_mps[k]).abs()).max((dv[1] - inj.errors.vel_east_mps[k]).abs());
    }
    // Two fixes each at 1e-6 minute (0.93 mm a side) and 1 mm of height.
    assert!(worst < 2.5e-3, "worst {worst} m");
    assert!(worst_lever < 1e-4, "lever arm {worst_lever} m");
    assert!(worst_v < 6e-4, "velocity {worst_v} m/s");
}

#[test]
fn injected_errors_have_their_models_statistics() {
    // Four hours at 1 Hz with short correlation times: the sample variance of a GM1 axis is
    // within 4 sd (≈ √(2/(βT)) relative) of σ², its lag-1 autocorrelation within 4 sd of
    // Ψ = e^{−βΔt}, the GM1 + white axis' variance σ² + w², the white velocity errors' within
    // 4/√(2N) of σ_v, uncorrelated.
    let north = AxisModel::Gm1 { sigma_m: 2.0, beta_per_s: 0.1, white_m: 0.0 };
    let east = AxisModel::Gm1 { sigma_m: 1.5, beta_per_s: 0.05, white_m: 0.0 };
    let up = AxisModel::Gm1 { sigma_m: 3.0, beta_per_s: 0.02, white_m: 1.0 };
    for seed in [1, 2] {
        let o = DriveOptions { rover: SimOptions { hours: 4.0, seed, north, east, up, vel_sigma_mps: 0.05, ..SimOptions::default() }, ..DriveOptions::default() };
        let inj = drive::simulate(&o).injected;
        let n = inj.t_s.len() as f64;
        let t = n;
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        let var = |x: &[f64]| {
            let m = mean(x);
            x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() as f64 - 1.0)
        };
        let rho1 = |x: &[f64]| {
            let m = mean(x);
            x.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<f64>() / (x.len() as f64 - 1.0) / var(x)
        };
        for (name, x, s2, beta) in [("north", &inj.errors.north_m, 4.0, 0.1), ("east", &inj.errors.east_m, 2.25, 0.05), ("up", &inj.errors.up_m, 10.0, 0.02)] {
            let rel = var(x) / s2 - 1.0;
            let bound = 4.0 * (2.0 / (beta * t)).sqrt();
            assert!(rel.abs() < bound, "seed {seed} {name}: s²/σ² − 1 = {rel:.3}, bound {bound:.3}");
        }
        for (name, x, beta) in [("north", &inj.errors.north_m, 0.1f64), ("east", &inj.errors.east_m, 0.05)] {
            let psi = (-beta).exp();
            let r = rho1(x);
            assert!((r - psi).abs() < 4.0 * ((1.0 - psi * psi) / n).sqrt() + 0.01, "seed {seed} {name}: rho1 {r:.4} vs {psi:.4}");
        }
        for v in [&inj.errors.vel_north_mps, &inj.errors.vel_east_mps] {
            let rel = var(v).sqrt() / 0.05 - 1.0;
            assert!(rel.abs() < 4.0 / (2.0 * n).sqrt(), "seed {seed}: velocity sd off by {rel:.4}");
            assert!(rho1(v).abs() < 4.0 / n.sqrt(), "seed {seed}: velocity errors correlated");
        }
    }
}

#[test]
fn same_seed_same_bytes_and_checksums_verify() {
    let o = DriveOptions { lever_arm_along_m: 0.5, truth_time_offset_s: -0.2, ..opts(0.05, 9) };
    let (a, b) = (drive::simulate(&o), drive::simulate(&o));
    assert_eq!((&a.log, &a.truth, &a.injected), (&b.log, &b.truth, &b.injected));
    let c = drive::simulate(&DriveOptions { rover: SimOptions { seed: 10, ..o.rover.clone() }, ..o.clone() });
    assert_ne!(a.log, c.log);
    assert_ne!(a.truth, c.truth);
    for line in a.log.split(|&b| b == b'\n').chain(a.truth.split(|&b| b == b'\n')).filter(|l| !l.is_empty()) {
        assert!(gpsnoise::nmea::frame(line, gpsnoise::nmea::ChecksumPolicy::Verify).is_ok(), "{}", String::from_utf8_lossy(line));
    }
}

#[test]
fn validate_names_the_bad_option() {
    let o = DriveOptions::default();
    for (bad, word) in [
        (DriveOptions { truth_rate_hz: 0.0, ..o.clone() }, "truth_rate_hz"),
        (DriveOptions { truth_time_offset_s: f64::NAN, ..o.clone() }, "truth_time_offset_s"),
        (DriveOptions { truth_outage: Some(Outage { start_s: 10.0, duration_s: -1.0 }), ..o.clone() }, "truth_outage"),
        (DriveOptions { lever_arm_cross_m: 20.0, ..o.clone() }, "lever arm"),
        (DriveOptions { rover: SimOptions { hours: -1.0, ..o.rover.clone() }, ..o.clone() }, "hours"),
    ] {
        let e = drive::validate(&bad).unwrap_err();
        assert!(e.contains(word), "{e}");
    }
}

#[test]
fn cli_writes_the_drive_of_its_flags() {
    // `gpsnoise simulate --drive` with every drive flag writes the bytes of the same options
    // through the library, and an --errors-out CSV whose numbers parse back to the injected
    // values bit for bit; the drive's flags without --drive are refused.
    let dir = std::env::temp_dir().join(format!("gpsnoise-drive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let [log, truth, errors] = ["log.nmea", "truth.nmea", "errors.csv"].map(|f| dir.join(f));
    let run = |args: &[&std::ffi::OsStr]| std::process::Command::new(env!("CARGO_BIN_EXE_gpsnoise")).args(args).output().unwrap();
    let args: Vec<&std::ffi::OsStr> = ["simulate", "--drive", "--hours", "0.02", "--rate", "2", "--seed", "4", "--north", "1,0.1,0.2"]
        .iter()
        .map(std::ffi::OsStr::new)
        .chain(["--lever-arm", "0.5,0.1", "--truth-rate", "20", "--truth-time-offset", "0.1", "--truth-outage", "10,2"].iter().map(std::ffi::OsStr::new))
        .chain([("--out", &log), ("--truth-out", &truth), ("--errors-out", &errors)].into_iter().flat_map(|(f, p)| [std::ffi::OsStr::new(f), p.as_os_str()]))
        .collect();
    let out = run(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty());
    let o = DriveOptions {
        rover: SimOptions { hours: 0.02, rate_hz: 2.0, seed: 4, north: AxisModel::Gm1 { sigma_m: 1.0, beta_per_s: 0.1, white_m: 0.2 }, ..SimOptions::default() },
        truth_rate_hz: 20.0,
        truth_time_offset_s: 0.1,
        truth_outage: Some(Outage { start_s: 10.0, duration_s: 2.0 }),
        lever_arm_along_m: 0.5,
        lever_arm_cross_m: 0.1,
    };
    let d = drive::simulate(&o);
    assert_eq!(std::fs::read(&log).unwrap(), d.log);
    assert_eq!(std::fs::read(&truth).unwrap(), d.truth);
    let csv = std::fs::read_to_string(&errors).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("t_s,north_m,east_m,up_m,vel_north_mps,vel_east_mps,lever_north_m,lever_east_m"));
    let inj = &d.injected;
    let e = &inj.errors;
    let mut n = 0;
    for (k, line) in lines.enumerate() {
        let got: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let want = [inj.t_s[k], e.north_m[k], e.east_m[k], e.up_m[k], e.vel_north_mps[k], e.vel_east_mps[k], inj.lever_north_m[k], inj.lever_east_m[k]];
        assert_eq!(got, want, "row {k}");
        n += 1;
    }
    assert_eq!(n, 144);
    let refused = run(&["simulate", "--truth-out", "x.nmea"].map(std::ffi::OsStr::new));
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("need --drive"));
    std::fs::remove_dir_all(&dir).unwrap();
}
