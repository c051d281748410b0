//! Issue 10's reading rules (docs/reading-nmea.md): fixes that are not fixes, height kinds, GLL
//! stamped apart, speeds without course, junk addresses, empty input. Synthetic fixtures
//! (tests/data/reader, written by hand to each rule) with the counts the rules give, and the
//! named real logs of ../shared (skipped, saying so, when absent).

use gpsnoise::codes::{FixKind, Note, Reason};
use gpsnoise::epochs::{self, HeightKind, Log};
use gpsnoise::series::{self, Summary};
use gpsnoise::LogOptions;

fn read(bytes: &[u8], opts: &LogOptions) -> (Log, Summary) {
    let log = epochs::read(bytes, opts.read_options());
    let (s, _) = series::summarize(&log, opts.reference);
    (log, s)
}

/// One line: `$body*hh` with its checksum.
fn sentence(body: &str) -> String {
    format!("${body}*{:02X}\r\n", gpsnoise::nmea::checksum_of(body.as_bytes()))
}

fn note_count(s: &Summary, n: Note) -> u64 {
    s.diagnostics.iter().find(|d| d.reason == n.code()).map_or(0, |d| d.count)
}

#[test]
fn simulated_manual_not_valid_and_estimated_fixes_are_counted_reasons() {
    let bytes = include_bytes!("data/reader/fix_kinds.nmea");
    let (log, s) = read(bytes, &LogOptions::default());
    // 13 epochs' sentences: GGA 1, 2, 4, 5 and RMC mode D are fixes; GGA 6 and RMC E estimated;
    // GGA 7 and RMC M manual; GGA 8, RMC S and GLL S simulated; RMC A with mode N not valid.
    assert_eq!((log.count(Reason::EstimatedFix), log.count(Reason::ManualFix)), (2, 2));
    assert_eq!((log.count(Reason::SimulatedFix), log.count(Reason::ModeNotValid)), (3, 1));
    assert_eq!(s.fixed_epochs, 5);
    let kinds: Vec<(FixKind, u64)> = s.fix_kinds.iter().map(|(k, n)| (*k, *n)).collect();
    assert_eq!(kinds, [(FixKind::Gps, 1), (FixKind::Dgps, 2), (FixKind::RtkFixed, 1), (FixKind::RtkFloat, 1)]);
    let d = s.diagnostics.iter().find(|d| d.reason == "simulated_fix").unwrap();
    assert_eq!((d.count, d.examples.len(), d.examples[0].line), (3, 3, 7));
    // Sentences not used for the fix stay counted as sentences.
    assert_eq!(s.sentences["GGA"] + s.sentences["RMC"] + s.sentences["GLL"], 13);
    let json = serde_json::to_value(&s).unwrap();
    assert_eq!(json["fix_kinds"], serde_json::json!({"gps": 1, "dgps": 2, "rtk_fixed": 1, "rtk_float": 1}));

    let (log, s) = read(bytes, &LogOptions { include_estimated: true, ..Default::default() });
    assert_eq!(log.count(Reason::EstimatedFix), 0);
    assert_eq!((s.fixed_epochs, s.fix_kinds[&FixKind::Estimated]), (7, 2));
}

#[test]
fn one_height_kind_on_the_up_axis() {
    let (log, s) = read(include_bytes!("data/reader/height_kinds.nmea"), &LogOptions::default());
    // Three ellipsoidal heights 70, 72, 74 m and two 50 m above MSL: the majority kind is kept,
    // the two others are left out of up (no 20 m geoid step).
    assert_eq!(log.height_kind, Some(HeightKind::Ellipsoidal));
    assert_eq!((log.note(Note::HeightAboveMsl), log.note(Note::HeightKindDropped)), (2, 2));
    let r = s.reference.unwrap();
    assert_eq!(r.height_kind, Some(HeightKind::Ellipsoidal));
    assert!((r.height_m - 72.0).abs() < 1e-6, "{}", r.height_m);
    let up = s.position.unwrap().up.unwrap();
    assert_eq!(up.n, 3);
    assert!((up.std_m.unwrap() - 2.0).abs() < 1e-6);
    // A user reference (ellipsoidal) against MSL heights is flagged.
    let msl = sentence("GPGGA,120000.00,3514.0400,N,12904.7400,E,1,08,0.9,50.0,M,,M,,");
    let user = gpsnoise::geodesy::Geodetic { lat_deg: 35.234, lon_deg: 129.079, height_m: 70.0 };
    let (_, s) = read(msl.as_bytes(), &LogOptions { reference: Some(user), ..Default::default() });
    assert_eq!(note_count(&s, Note::UserReferenceAgainstMsl), 1);
    let (_, s) = read(msl.as_bytes(), &LogOptions::default());
    assert_eq!(s.reference.unwrap().height_kind, Some(HeightKind::AboveMsl));
    assert_eq!(note_count(&s, Note::UserReferenceAgainstMsl), 0);
}

#[test]
fn gll_on_a_lattice_of_its_own_is_set_aside() {
    let (log, s) = read(include_bytes!("data/reader/gll_apart.nmea"), &LogOptions::default());
    // GLL at .295 s, GGA/RMC at .30 s: 4 fixes at 1 Hz, not 8 epochs at 2 Hz.
    assert_eq!((s.epochs, s.fixed_epochs, s.rate_hz), (4, 4, Some(1.0)));
    assert_eq!((log.note(Note::GllSetAside), s.time_backwards), (4, 0));
    // One GLL sharing a time with GGA keeps every GLL epoch.
    let mut shared = include_bytes!("data/reader/gll_apart.nmea").to_vec();
    shared.extend_from_slice(sentence("GPGGA,120004.295,3514.0400,N,12904.7400,E,1,08,0.9,50.0,M,20.0,M,,").as_bytes());
    shared.extend_from_slice(sentence("GPGLL,3514.0400,N,12904.7400,E,120004.295,A").as_bytes());
    let (log, _) = read(&shared, &LogOptions::default());
    assert_eq!(log.note(Note::GllSetAside), 0);
}

#[test]
fn a_speed_without_course_is_a_speed_not_a_velocity() {
    let (log, s) = read(include_bytes!("data/reader/speed_no_course.nmea"), &LogOptions::default());
    assert_eq!(log.note(Note::SpeedWithoutCourse), 3);
    // Speeds 0, 1.944 and 3.888 kn (RMC outranks VTG for the speed); only the last epoch has a
    // north/east velocity, from VTG's course 90° and 7.2 km/h.
    let v = &s.velocity;
    assert_eq!(v.north.unwrap().n, 1);
    assert!((v.east.unwrap().mean_mps - 2.0).abs() < 1e-12);
    let speed = v.speed.unwrap();
    assert_eq!(speed.n, 3);
    assert!((speed.mean_mps - 1.944 * 1852.0 / 3600.0).abs() < 1e-12);
}

#[test]
fn junk_addresses_and_empty_input() {
    let (log, s) = read(include_bytes!("data/reader/junk_addresses.nmea"), &LogOptions::default());
    assert_eq!((log.count(Reason::BadAddress), log.count(Reason::UnusedType)), (5, 0));
    assert_eq!(s.fixed_epochs, 1);
    for empty in [&b""[..], b"\r\n\n"] {
        let (log, s) = read(empty, &LogOptions::default());
        assert_eq!((log.note(Note::EmptyInput), s.lines), (1, 0));
    }
}

/// A log of ../shared/data/nmea (GPSNOISE_SHARED overrides the path), or None, saying so.
fn shared(rel: &str) -> Option<Vec<u8>> {
    let root = std::env::var("GPSNOISE_SHARED").unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/nmea").into());
    let path = format!("{root}/{rel}");
    match std::fs::read(&path) {
        Ok(b) => Some(b),
        Err(_) => {
            eprintln!("SKIPPED: {path} is absent (../shared holds the real logs; set GPSNOISE_SHARED)");
            None
        }
    }
}

#[test]
fn named_logs_of_shared() {
    let gpsd = |name: &str| shared(&format!("robustness/gpsd/{name}.log"));
    for name in ["GPSmap-76S", "garmin-geko201"] {
        let Some(b) = gpsd(name) else { return };
        let (log, s) = read(&b, &LogOptions::default());
        assert_eq!(s.fixed_epochs, 0, "{name}");
        assert!(log.count(Reason::SimulatedFix) >= s.epochs && s.epochs > 0, "{name}");
    }
    for (name, fixed, rate) in [("eXplorist210", 4, 1.0), ("garmin48", 7, 0.5)] {
        let Some(b) = gpsd(name) else { return };
        let (log, s) = read(&b, &LogOptions::default());
        assert_eq!((s.fixed_epochs, s.rate_hz), (fixed, Some(rate)), "{name}");
        assert_eq!(log.note(Note::GllSetAside), fixed, "{name}");
        assert_eq!(s.time_backwards, 0, "{name}");
    }
    for name in ["magellan315", "quectelLC79D", "telit-he910", "unicore-um621", "eXplorist210", "humminbird-M37", "rst39"] {
        let Some(b) = gpsd(name) else { return };
        let (log, s) = read(&b, &LogOptions::default());
        assert_eq!(s.reference.unwrap().height_kind, Some(HeightKind::AboveMsl), "{name}");
        assert!(log.note(Note::HeightAboveMsl) > 0, "{name}");
    }
    let Some(b) = shared("static/uma_20220112_10hz.nmea") else { return };
    let (log, s) = read(&b, &LogOptions::default());
    assert_eq!(log.note(Note::SpeedWithoutCourse), 4600);
    assert!(s.velocity.north.is_none());
    assert_eq!(s.velocity.speed.unwrap().n, 4600);
}

#[test]
fn a_time_window_cuts_epochs_and_says_what_it_cut() {
    // Four fixes at 12:00:00.3 … 12:00:03.3 on 2024-01-01.
    let bytes = include_bytes!("data/reader/gll_apart.nmea");
    let opts: LogOptions = serde_json::from_str(r#"{"from": 1, "to": "2024-01-01T12:00:02.3Z"}"#).unwrap();
    let (_, s) = read(bytes, &opts);
    assert_eq!((s.epochs, s.fixed_epochs), (2, 2));
    assert_eq!(s.start_utc.as_deref(), Some("2024-01-01T12:00:01.300Z"));
    let w = s.window.unwrap();
    assert_eq!((w.from_s, w.to_s), (Some(1.0), Some(2.0)));
    assert_eq!((w.epochs_before, w.epochs_after, w.fixed_epochs_cut), (1, 1, 2));
    assert_eq!(w.to_utc.as_deref(), Some("2024-01-01T12:00:02.300Z"));
    // Without a window the summary says none; a bad bound is refused with what is wanted.
    assert!(read(bytes, &LogOptions::default()).1.window.is_none());
    assert!(serde_json::from_str::<LogOptions>(r#"{"from": "2024-02-30T00:00:00Z"}"#).unwrap_err().to_string().contains("date that exists"));
}
