//! Issue 12's truth log: a log's errors against a ground truth.
//!
//! - The u-blox F9K drive against its NovAtel SPAN truth (tests/data/logs, Apache-2.0) against
//!   tests/reference/truth_span_ref.py (plain-Python NMEA, pyproj, numpy: independent of this
//!   code), which writes tests/data/expected/truth/f9k_span.json, and the issue's measured
//!   facts (1 627 matched epochs with a height, CEP50 0.49 m, CEP95 0.83 m, a lever arm of
//!   about −0.47 m along-track with sd 0.04 m on RTK-fixed epochs above 3 m/s).
//! - Fixtures written by hand (tests/data/truth): a static log and its truth as a .pos in
//!   GPST (latitude/longitude/height), a .pos in UTC (ECEF, half a second off: interpolated)
//!   and a CSV with a gap; the counts and errors they must give are worked out in the tests.
//! - A truth that turns: the interpolation error stays within its stated bound.

use gpsnoise::codes::{FixKind, Note, Reason, WarningCode};
use gpsnoise::epochs::{self, ReadOptions};
use gpsnoise::geodesy::{Geodetic, LocalFrame};
use gpsnoise::series::{ReferenceKind, Series, Summary};
use gpsnoise::truth::{self, Aligned, Interpolation, Truth, TruthFormat, TruthOptions, TruthVelocity};

const LOG: &[u8] = include_bytes!("data/logs/google_MTV_ublox-F9K_20200206.nmea");
const SPAN: &[u8] = include_bytes!("data/logs/google_MTV_SPAN_reference_20200206.gga");
const STATIC_LOG: &[u8] = include_bytes!("data/truth/static_log.nmea");

fn against(log: &[u8], truth_bytes: &[u8], o: TruthOptions) -> (Truth, Summary, Series, Aligned) {
    let log = epochs::read(log, ReadOptions::default());
    let t = truth::read(truth_bytes, o);
    let (s, ser, a) = truth::summarize(&log, &t, "truth", &o);
    (t, s, ser, a)
}

fn expected() -> serde_json::Value {
    serde_json::from_str(include_str!("data/expected/truth/f9k_span.json")).expect("the reference's JSON")
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!((got - want).abs() <= tol, "{what}: {got} against {want} (± {tol})");
}

fn warned(s: &Summary, c: WarningCode) -> Option<&str> {
    s.warnings.iter().find(|w| w.code == c).map(|w| w.message.as_str())
}

fn note(s: &Summary, n: Note) -> u64 {
    let t = s.truth.as_ref().expect("a truth");
    t.diagnostics.iter().find(|d| d.reason == n.code()).map_or(0, |d| d.count)
}

fn reason(s: &Summary, r: Reason) -> u64 {
    let t = s.truth.as_ref().expect("a truth");
    t.diagnostics.iter().find(|d| d.reason == r.code()).map_or(0, |d| d.count)
}

#[test]
fn f9k_against_span_matches_the_reference_with_offsets_removed() {
    let want = expected();
    let (t, s, ser, a) = against(LOG, SPAN, TruthOptions::default());
    let tr = s.truth.as_ref().unwrap();
    assert_eq!(s.reference.unwrap().kind, ReferenceKind::Truth);
    assert_eq!((t.format, tr.epochs, t.date_known), (TruthFormat::Nmea, 1748, false));
    // Without --truth-ignore-checksums the SPAN's RMC lines fail: no dates (the log's are taken,
    // noted), no velocity of its own (differences, said with the flag's name).
    assert_eq!(reason(&s, Reason::BadChecksum), 1748);
    assert_eq!(note(&s, Note::TruthDateFromLog), 1);
    assert_eq!(tr.velocity, Some(TruthVelocity::Differences));
    let msg = warned(&s, WarningCode::TruthVelocityFromDifferences).expect("the velocity warning");
    assert!(msg.contains("--truth-ignore-checksums"), "{msg}");
    assert!(warned(&s, WarningCode::ReceiverMoving).is_none(), "against a truth the errors are not the track");
    // Matching: the epochs coincide.
    assert_eq!(tr.matched, want["matched"].as_u64().unwrap());
    assert_eq!(tr.unmatched, want["unmatched"].as_u64().unwrap());
    assert!(warned(&s, WarningCode::TruthUnmatched).is_some());
    assert_eq!((tr.interpolation, tr.interpolated.matched), (Interpolation::Matched, tr.matched));
    assert_eq!((tr.interpolation_bound_m.median, tr.interpolation_bound_m.max), (Some(0.0), Some(0.0)));
    assert_eq!(ser.t_s.len() as u64, tr.matched);
    assert_eq!(a.log.fixed_epochs() as u64, tr.matched);
    // The issue's counts: 1 627 matched epochs with a height (one more has only a GLL).
    assert_eq!(s.position.as_ref().unwrap().up.unwrap().n, 1627);
    assert_eq!(want["matched_with_height"], 1627);
    // The offsets.
    let (f, w) = (&tr.offsets, &want["offsets"]);
    assert!(f.removed && f.rtk_fixed_only);
    assert_eq!(f.n, w["n"].as_u64().unwrap());
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    close("along_track_m", f.along_track_m.unwrap(), num(&w["along_track_m"]), 1e-6);
    close("along_track_mean_m", f.along_track_mean_m.unwrap(), num(&w["along_track_mean_m"]), 1e-6);
    close("cross_track_m", f.cross_track_m.unwrap(), num(&w["cross_track_m"]), 1e-6);
    close("time_s", f.time_s.unwrap(), num(&w["time_s"]), 1e-7);
    // The issue's lever arm: about −0.47 m along-track, sd 0.04 m.
    close("issue's lever arm", f.along_track_mean_m.unwrap(), -0.47, 0.01);
    close("issue's sd", num(&w["along_track_mean_sd_m"]), 0.04, 0.005);
    // What remains.
    let p = s.position.as_ref().unwrap();
    let r = &want["removed"];
    close("cep50", p.cep50_m, num(&r["cep50_m"]), 1e-6);
    close("cep95", p.cep95_m, num(&r["cep95_m"]), 1e-6);
    close("rms north", p.north.rms_m, num(&r["rms_north_m"]), 1e-6);
    close("rms east", p.east.rms_m, num(&r["rms_east_m"]), 1e-6);
    close("rms up", p.up.unwrap().rms_m, num(&r["rms_up_m"]), 1e-6);
    // Fix kinds against truth: every matched epoch once.
    assert_eq!(tr.fix_kinds.values().map(|k| k.n).sum::<u64>(), tr.matched);
    assert!(tr.fix_kinds[&FixKind::RtkFixed].cep50_m < tr.fix_kinds[&FixKind::Dgps].cep50_m);
}

#[test]
fn f9k_against_span_with_offsets_kept_gives_the_issues_ceps() {
    let want = expected();
    let o = TruthOptions { keep_offsets: true, ..Default::default() };
    let (_, s, _, _) = against(LOG, SPAN, o);
    let tr = s.truth.as_ref().unwrap();
    assert!(!tr.offsets.removed);
    let p = s.position.as_ref().unwrap();
    close("cep50", p.cep50_m, want["kept"]["cep50_m"].as_f64().unwrap(), 1e-6);
    close("cep95", p.cep95_m, want["kept"]["cep95_m"].as_f64().unwrap(), 1e-6);
    close("issue's CEP50", p.cep50_m, 0.49, 0.005);
    close("issue's CEP95", p.cep95_m, 0.83, 0.005);
}

#[test]
fn span_rmc_with_ignored_checksums_gives_dates_and_velocity() {
    let o = TruthOptions { ignore_checksums: true, ..Default::default() };
    let (t, s, ser, _) = against(LOG, SPAN, o);
    let tr = s.truth.as_ref().unwrap();
    assert!(t.date_known);
    assert_eq!(note(&s, Note::TruthDateFromLog), 0);
    assert_eq!(tr.velocity, Some(TruthVelocity::Rmc));
    assert!(warned(&s, WarningCode::TruthVelocityFromDifferences).is_none());
    assert_eq!(tr.matched, expected()["matched"].as_u64().unwrap());
    // RMC gives 0.1 kn and 0.1°: the log's velocity errors against it stay at a few dm/s.
    let rms = (ser.vel_north_mps.iter().filter(|v| v.is_finite()).map(|v| v * v).sum::<f64>() / ser.t_s.len() as f64).sqrt();
    assert!(rms < 0.5, "{rms}");
}

#[test]
fn pos_in_gpst_is_converted_with_the_leap_seconds() {
    let (t, s, ser, a) = against(STATIC_LOG, include_bytes!("data/truth/static_gpst.pos"), TruthOptions::default());
    let tr = s.truth.as_ref().unwrap();
    assert_eq!((t.format, t.time_system), (TruthFormat::RtklibPos, Some(truth::TimeSystem::Gpst)));
    // 12:00:18 … 12:00:21 GPST is 12:00:00 … 12:00:03 UTC (GPS − UTC = 18 s in 2024): the log's
    // first four epochs match, its last two are after the truth.
    assert_eq!((tr.matched, tr.unmatched, tr.epochs), (4, 2, 4));
    assert_eq!(tr.start_utc.as_deref(), Some("2024-03-10T12:00:00.000Z"));
    assert_eq!(note(&s, Note::TruthGpstToUtc), 4);
    // Five '%' lines, one bad time ("2x"), one latitude of 97°.
    assert_eq!((reason(&s, Reason::TruthHeader), reason(&s, Reason::TruthBadTime), reason(&s, Reason::TruthBadPosition)), (5, 1, 1));
    assert_eq!(t.lines, 11);
    // Same horizontal position, the truth 1 m higher: up error −1 m.
    for i in 0..ser.t_s.len() {
        close("north", ser.north_m[i], 0.0, 1e-6);
        close("east", ser.east_m[i], 0.0, 1e-6);
        close("up", ser.up_m[i], -1.0, 1e-6);
    }
    // Its σ and Q are read.
    assert_eq!(a.truth_sd_neu_m[0], [0.005, 0.004, 0.01]);
    assert_eq!(tr.truth_fix_kinds.get(&FixKind::RtkFixed), Some(&3));
    assert_eq!(tr.truth_fix_kinds.get(&FixKind::RtkFloat), Some(&1));
    // A static truth: no heading, no offsets estimated or removed.
    assert_eq!((tr.offsets.n, tr.offsets.removed), (0, false));
}

#[test]
fn pos_in_utc_ecef_half_a_second_off_is_interpolated() {
    let (t, s, ser, a) = against(STATIC_LOG, include_bytes!("data/truth/static_utc_ecef.pos"), TruthOptions::default());
    let tr = s.truth.as_ref().unwrap();
    assert_eq!(t.time_system, Some(truth::TimeSystem::Utc));
    assert_eq!(note(&s, Note::TruthGpstToUtc), 0);
    // Truth at 00.5 … 04.5 s: the log's 01 … 04 are inside, 00 and 05 outside. 01 and 04 have
    // a truth neighbour on one side only beyond the bracket: linear; 02 and 03 cubic.
    assert_eq!((tr.matched, tr.unmatched), (4, 2));
    assert_eq!((tr.interpolated.matched, tr.interpolated.linear, tr.interpolated.cubic), (0, 2, 2));
    assert_eq!(tr.interpolation, Interpolation::Cubic);
    assert_eq!(ser.t_s, vec![1.0, 2.0, 3.0, 4.0]);
    // The ECEF point is 37° N, 122° W, 12 m (pyproj, to 0.1 mm): up error −2 m.
    for i in 0..4 {
        close("north", ser.north_m[i], 0.0, 1e-3);
        close("east", ser.east_m[i], 0.0, 1e-3);
        close("up", ser.up_m[i], -2.0, 1e-3);
        assert_eq!(a.bound_m[i], 0.0, "a static truth has no second differences");
    }
    // The ECEF σ (3 mm on each axis, no correlation) rotated into NEU: 3 mm on each.
    assert!(a.truth_sd_neu_m.iter().all(|s| s.iter().all(|v| (v - 0.003).abs() < 1e-15)), "{:?}", a.truth_sd_neu_m);
}

#[test]
fn csv_with_a_gap_leaves_the_epochs_in_it_unmatched() {
    let (t, s, ser, _) = against(STATIC_LOG, include_bytes!("data/truth/static.csv"), TruthOptions::default());
    let tr = s.truth.as_ref().unwrap();
    assert_eq!(t.format, TruthFormat::Csv);
    // Truth at 00, 01, 02, (03 lacks columns), 05: the 3 s step is more than two intervals of
    // 1 s, so 03 and 04 have no truth; 00, 01, 02 and 05 match.
    assert_eq!((tr.matched, tr.unmatched), (4, 2));
    assert_eq!(ser.t_s, vec![0.0, 1.0, 2.0, 5.0]);
    assert_eq!((reason(&s, Reason::TruthHeader), reason(&s, Reason::TruthBadColumns)), (1, 1));
    assert_eq!(tr.max_gap_s, Some(3.0));
    assert!(ser.up_m.iter().all(|u| (u + 0.5).abs() < 1e-6));
}

#[test]
fn reading_in_chunks_of_one_byte_reads_the_same() {
    for bytes in [&include_bytes!("data/truth/static_gpst.pos")[..], include_bytes!("data/truth/static.csv"), &SPAN[..2000]] {
        let whole = truth::read(bytes, TruthOptions::default());
        let mut r = truth::TruthReader::new(TruthOptions::default());
        for b in bytes.chunks(1) {
            r.feed(b);
        }
        let bytewise = r.finish();
        assert_eq!((bytewise.format, bytewise.lines, &bytewise.epochs), (whole.format, whole.lines, &whole.epochs));
    }
}

#[test]
fn a_file_of_junk_is_counted_not_a_panic() {
    let t = truth::read(b"\x00\x01garbage\n%\n\n", TruthOptions::default());
    assert!(t.epochs.is_empty());
    let log = epochs::read(STATIC_LOG, ReadOptions::default());
    let (s, ser, _) = truth::summarize(&log, &t, "junk", &TruthOptions::default());
    assert!(ser.t_s.is_empty() && s.position.is_none());
    assert!(warned(&s, WarningCode::TruthNoOverlap).is_some());
}

/// One GGA + RMC epoch at `g` (7 decimals of minutes: 0.2 mm), with its checksums.
fn nmea_epoch(tod_s: f64, g: Geodetic) -> String {
    let hms = |s: f64| format!("{:02}{:02}{:05.2}", (s / 3600.0) as u32, ((s % 3600.0) / 60.0) as u32, s % 60.0);
    let (lat, lon) = (g.lat_deg.abs(), g.lon_deg.abs());
    let lat = format!("{:02}{:010.7}", lat as u32, (lat - lat.floor()) * 60.0);
    let lon = format!("{:03}{:010.7}", lon as u32, (lon - lon.floor()) * 60.0);
    let line = |b: String| format!("${b}*{:02X}\n", gpsnoise::nmea::checksum_of(b.as_bytes()));
    line(format!("GPGGA,{},{lat},N,{lon},W,4,12,0.8,{:.4},M,0.0,M,,", hms(tod_s), g.height_m)) + &line(format!("GPRMC,{},A,{lat},N,{lon},W,0.0,0.0,100324,,,R", hms(tod_s)))
}

#[test]
fn interpolation_stays_within_its_bound_on_a_truth_that_turns() {
    // A vehicle on a circle of 40 m at 12 m/s (3.6 m/s² inward), truth at 1 Hz, the log at the
    // half seconds exactly on the circle: the errors are the interpolation's own.
    let frame = LocalFrame::new(Geodetic { lat_deg: 37.0, lon_deg: -122.0, height_m: 10.0 });
    let (r, v) = (40.0, 12.0);
    let at = |t: f64| {
        let a = v * t / r;
        frame.geodetic_at([r * a.sin(), r * (1.0 - a.cos()), 0.0])
    };
    let t0 = 12.0 * 3600.0;
    let mut csv = String::from("t_utc,lat_deg,lon_deg,height_m\n");
    for k in 0..40 {
        let g = at(k as f64);
        csv += &format!("2024-03-10T12:00:{k:02}Z,{},{},{}\n", g.lat_deg, g.lon_deg, g.height_m);
    }
    let log: String = (0..39).map(|k| nmea_epoch(t0 + k as f64 + 0.5, at(k as f64 + 0.5))).collect();
    let o = TruthOptions { keep_offsets: true, ..Default::default() };
    let (_, s, ser, a) = against(log.as_bytes(), csv.as_bytes(), o);
    let tr = s.truth.as_ref().unwrap();
    assert_eq!((tr.matched, tr.interpolated.linear, tr.interpolated.cubic), (39, 2, 37));
    // Linear at s = ½, h = 1 s: the chord misses the arc by r(1 − cos(v/2r)) = 0.449 m; the
    // second differences give 2r(1 − cos(v/r)) = 3.57 m/s², the bound 1.25·3.57/8 = 0.558 m; the
    // cubic is far closer.
    for i in 0..ser.t_s.len() {
        let e = ser.north_m[i].hypot(ser.east_m[i]);
        assert!(e <= a.bound_m[i] + 1e-3, "epoch {i}: error {e} m above its bound {} m", a.bound_m[i]);
        close("bound", a.bound_m[i], 1.25 * 2.0 * r * (1.0 - (v / r).cos()) / 8.0, 1e-3);
    }
    let worst_cubic = (1..38).map(|i| ser.north_m[i].hypot(ser.east_m[i])).fold(0.0, f64::max);
    assert!(worst_cubic < 0.05, "{worst_cubic}");
    assert!(tr.interpolation_bound_m.above_tenth_of_error > 0);
}
