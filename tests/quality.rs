//! What the receiver did (`receiver`) and the GST calibration (`receiver_accuracy`), against
//! what the logs were made to be: simulated logs whose truth is known (an honest GST σ, a held
//! position, a drive at a known speed), and the named logs of ../shared (skipped, saying so,
//! when absent).

use gpsnoise::codes::WarningCode;
use gpsnoise::quality::{ReceiverState, SpeedSource, GAUSSIAN};
use gpsnoise::series::Summary;
use gpsnoise::{nmea, sim, summarize_bytes};

fn summary(bytes: &[u8]) -> Summary {
    summarize_bytes(bytes, &Default::default()).0
}

fn codes(w: &[gpsnoise::codes::Warning]) -> Vec<WarningCode> {
    w.iter().map(|w| w.code).collect()
}

fn sentence(body: &str) -> String {
    format!("${body}*{:02X}\r\n", nmea::checksum_of(body.as_bytes()))
}

/// `n` epochs at 1 Hz at `lat_deg(k)`, `lon_deg(k)` with the RMC speed `knots`.
fn log(n: usize, knots: f64, pos: impl Fn(usize) -> (f64, f64)) -> Vec<u8> {
    let mut out = String::new();
    for k in 0..n {
        let (lat, lon) = pos(k);
        let (la, lo) = ((lat.trunc(), lat.fract() * 60.0), (lon.trunc(), lon.fract() * 60.0));
        let t = format!("12{:02}{:02}.00", k / 60, k % 60);
        let p = format!("{:02}{:09.6},N,{:03}{:09.6},E", la.0 as u32, la.1, lo.0 as u32, lo.1);
        out += &sentence(&format!("GPGGA,{t},{p},1,09,1.0,50.0,M,0.0,M,,"));
        out += &sentence(&format!("GPRMC,{t},A,{p},{knots:.2},0.0,010124,,,A"));
    }
    out.into_bytes()
}

#[test]
fn an_honest_gst_sigma_is_within_its_interval_and_a_halved_one_is_not() {
    let o = sim::SimOptions { gst_scale: Some(1.0), ..Default::default() };
    let honest = summary(&sim::simulate(&o).0);
    let a = honest.receiver_accuracy.expect("GST present");
    for (name, ax) in [("north", a.north), ("east", a.east), ("up", a.up)] {
        let ax = ax.expect(name);
        assert_eq!(ax.n, 86_400);
        // Table 2's β ≈ 0.002 /s at 1 Hz: n_eff ≈ n (1 − Ψ)/(1 + Ψ) ≈ 86 400 · β / 2, within a
        // factor of two (the sum is truncated, and the record's mean is removed).
        assert!((40.0..250.0).contains(&ax.n_eff), "{name}: n_eff {}", ax.n_eff);
        for (k, w) in [ax.within_1_sigma, ax.within_2_sigma, ax.within_3_sigma].into_iter().enumerate() {
            let [lo, hi] = ax.interval[k];
            assert!(lo <= w && w <= hi);
            assert!(lo <= GAUSSIAN[k] && GAUSSIAN[k] <= hi, "{name}: within {} σ {w} [{lo}, {hi}]", k + 1);
        }
    }
    let o = sim::SimOptions { gst_scale: Some(0.5), ..Default::default() };
    let claimed = summary(&sim::simulate(&o).0).receiver_accuracy.unwrap();
    for (name, ax) in [("north", claimed.north), ("east", claimed.east), ("up", claimed.up)] {
        let ax = ax.unwrap();
        for (k, w) in [ax.within_1_sigma, ax.within_2_sigma, ax.within_3_sigma].into_iter().enumerate() {
            assert!(ax.interval[k][1] < GAUSSIAN[k], "{name}: within {} σ {w}, interval {:?}", k + 1, ax.interval[k]);
        }
    }
    assert!(summary(&sim::simulate(&Default::default()).0).receiver_accuracy.is_none());
}

#[test]
fn the_sample_is_static_a_pinned_position_held_a_drive_moving() {
    let s = summary(&sim::simulate(&sim::SimOptions { hours: 1.0, ..Default::default() }).0);
    assert_eq!(s.receiver.state, ReceiverState::Static);
    assert_eq!(s.receiver.speed_source, SpeedSource::Log);
    assert!(s.warnings.is_empty());

    // The position changes by a decimetre step at one epoch in ten.
    let held = log(300, 0.0, |k| (35.0 + (k / 10) as f64 * 1e-6, 129.0));
    let s = summary(&held);
    assert_eq!(s.receiver.state, ReceiverState::Held);
    assert!((s.receiver.held_fraction.unwrap() - 270.0 / 299.0).abs() < 1e-12);
    assert_eq!(codes(&s.warnings), [WarningCode::PositionHeld]);
    let a = gpsnoise::analyze::analyze(&held, &Default::default());
    for (axis, f) in &a.fits {
        assert!(codes(&f.fit.warnings).contains(&WarningCode::PositionHeld), "{axis}");
    }

    // North at 10 m/s (19.44 kn): 1e-4° of latitude is about 11.1 m, a step of 0.9e-4° ≈ 10 m.
    let drive = log(300, 10.0 / nmea::KNOT_MPS, |k| (35.0 + k as f64 * 0.9e-4, 129.0));
    let s = summary(&drive);
    assert_eq!(s.receiver.state, ReceiverState::Moving);
    assert!((s.receiver.median_speed_mps.unwrap() - 10.0).abs() < 0.01);
    assert!(s.receiver.extent_m.unwrap() > 1000.0);
    assert_eq!(codes(&s.warnings), [WarningCode::ReceiverMoving]);
    let f = gpsnoise::kalman::log::filter_log(&drive, &Default::default());
    assert!(!f.axes.is_empty());
    for (axis, a) in &f.axes {
        assert!(codes(&a.warnings).contains(&WarningCode::ReceiverMoving), "{axis}");
    }

    // Without speeds in the log: from the positions, over 10 s.
    let no_speed: Vec<u8> = String::from_utf8(drive).unwrap().lines().filter(|l| l.contains("GGA")).flat_map(|l| format!("{l}\r\n").into_bytes()).collect();
    let s = summary(&no_speed);
    assert_eq!(s.receiver.speed_source, SpeedSource::Positions);
    assert!((s.receiver.median_speed_mps.unwrap() - 10.0).abs() < 0.1, "{:?}", s.receiver);
    assert_eq!(summary(&log(5, 0.0, |_| (35.0, 129.0))).receiver.state, ReceiverState::Unknown);
}

#[test]
fn the_named_logs_of_shared() {
    let root = std::env::var("GPSNOISE_SHARED").unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/nmea").into());
    let want = [
        ("moving/google_MTV_ublox-F9K_20200206.nmea", ReceiverState::Moving),
        ("moving/aerorust_nmea1.log", ReceiverState::Moving),
        ("static/sim33_dfn_roof_cold_1.txt", ReceiverState::Held),
        ("static/sim33_roof_warm_20170525T150420.txt", ReceiverState::Held),
        ("static/sim33_roof_warm_20170525T160435.txt", ReceiverState::Held),
        ("static/sim33_roof_warm_20170525T163439.txt", ReceiverState::Held),
        ("static/sim33_roof_warm_20170525T170933.txt", ReceiverState::Held),
        ("static/uma_20220112_10hz.nmea", ReceiverState::Static),
    ];
    if !std::path::Path::new(&root).is_dir() {
        eprintln!("SKIPPED: {root} is absent (set GPSNOISE_SHARED)");
        return;
    }
    for (path, state) in want {
        let bytes = std::fs::read(format!("{root}/{path}")).unwrap();
        let s = summary(&bytes);
        assert_eq!(s.receiver.state, state, "{path}: {:?}", s.receiver);
    }
}
