//! A ground truth beside a log (issue 12): reading it, aligning it to the log's epochs, and the
//! log's errors against it.
//!
//! A truth file is one of three formats, told apart by its content ([`TruthReader`]): NMEA 0183
//! (GGA positions, RMC velocities and dates; read by [`crate::epochs`], so it has the same
//! per-reason diagnostics and checksum policy as a log), an RTKLIB `.pos` solution (`%` header
//! lines; latitude/longitude/height or ECEF x/y/z; Q, ns, sdn/sde/sdu; GPST or UTC as its column
//! header says, GPST converted with the leap seconds of the date), or a plain CSV
//! `t_utc,lat_deg,lon_deg,height_m` (header required, any column order, more columns ignored;
//! `t_utc` ISO 8601). Every line not used is counted by reason ([`crate::codes::Reason`]'s
//! `truth_*` block for the text formats).
//!
//! [`align`] matches the log's fixed epochs to the truth by UTC time and computes the errors;
//! [`summarize`] gives the log's [`Summary`] and [`Series`] against the truth (the same
//! structs as without one, so gridding, spectra, fits and filters work unchanged on them).

mod align;
mod text;
mod track;

use std::collections::BTreeMap;

use serde::Serialize;

pub use align::{align, Aligned, BoundStats, Interpolation, KindErrors, Offsets, TruthSummary, TruthVelocity};
pub use track::{track, Track};

use crate::codes::{FixKind, Note, Reason, WarningCode};
use crate::epochs::{self, HeightKind, Log, Tally};
use crate::geodesy::{self, Ecef, Geodetic};
use crate::nmea::ChecksumPolicy;
use crate::series::{self, Reference, ReferenceKind, Series, Summary};

/// The format of a truth file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TruthFormat {
    Nmea,
    RtklibPos,
    Csv,
}

/// The time system of a `.pos` file's times (its column header's first word).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeSystem {
    Gpst,
    Utc,
}

/// One epoch of the truth.
#[derive(Clone, Debug, PartialEq)]
pub struct TruthEpoch {
    /// The line it was read from (the opening line of an NMEA epoch).
    pub line: u64,
    /// Milliseconds on the truth's time line: UTC since 1970 when `date_known`, else from
    /// midnight of its first day.
    pub t_ms: i64,
    pub geodetic: Geodetic,
    pub ecef: Ecef,
    /// North, east velocity, m/s, where the truth gives one (NMEA RMC/VTG).
    pub vel_ne_mps: Option<[f64; 2]>,
    /// The truth's own σ north, east, up, m (.pos sdn/sde/sdu, NMEA GST).
    pub sd_neu_m: Option<[f64; 3]>,
    /// The truth's own kind of fix (GGA quality, .pos Q).
    pub fix_kind: Option<FixKind>,
}

/// A read truth.
#[derive(Clone, Debug)]
pub struct Truth {
    pub format: TruthFormat,
    pub bytes: u64,
    pub lines: u64,
    /// In time order, each after the previous one.
    pub epochs: Vec<TruthEpoch>,
    pub date_known: bool,
    /// `.pos` only.
    pub time_system: Option<TimeSystem>,
    pub height_kind: Option<HeightKind>,
    pub reasons: Vec<(Reason, Tally)>,
    pub notes: Vec<(Note, Tally)>,
}

impl Truth {
    pub fn count(&self, r: Reason) -> u64 {
        self.reasons.iter().find(|(x, _)| *x == r).map_or(0, |(_, t)| t.count)
    }
    pub fn note(&self, n: Note) -> u64 {
        self.notes.iter().find(|(x, _)| *x == n).map_or(0, |(_, t)| t.count)
    }
    /// Whether any epoch has a velocity of its own.
    pub fn has_velocity(&self) -> bool {
        self.epochs.iter().any(|e| e.vel_ne_mps.is_some())
    }
}

/// Options of reading a truth and of aligning it.
#[derive(Clone, Copy, Debug, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TruthOptions {
    /// Accept truth sentences whose checksum does not match (NMEA truth).
    pub ignore_checksums: bool,
    /// Keep the estimated lever arm and time offset in the errors (they are removed by default).
    pub keep_offsets: bool,
    /// The offsets are estimated on epochs where the truth moves at least this fast, m/s.
    pub min_speed_mps: f64,
}

impl Default for TruthOptions {
    fn default() -> Self {
        TruthOptions { ignore_checksums: false, keep_offsets: false, min_speed_mps: 3.0 }
    }
}

/// Counts one more of `key` in a list of tallies (kept in first-seen order; sorted by
/// [`sorted`]).
pub(crate) fn tally<K: PartialEq + Copy>(list: &mut Vec<(K, Tally)>, key: K, line: u64, text: impl FnOnce() -> String) {
    match list.iter_mut().find(|(k, _)| *k == key) {
        Some((_, t)) => t.add_with(line, text),
        None => {
            let mut t = Tally::default();
            t.add_with(line, text);
            list.push((key, t));
        }
    }
}

fn sorted<K: Ord + Copy>(mut list: Vec<(K, Tally)>) -> Vec<(K, Tally)> {
    list.sort_by_key(|(k, _)| *k);
    list
}

/// Which format the first line with content says.
fn detect(first_line: &[u8]) -> TruthFormat {
    let line = first_line.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(first_line);
    let text = String::from_utf8_lossy(line);
    let t = text.trim();
    if t.starts_with('%') {
        TruthFormat::RtklibPos
    } else if t.split(',').next().is_some_and(|f| f.trim().eq_ignore_ascii_case("t_utc")) {
        TruthFormat::Csv
    } else {
        TruthFormat::Nmea
    }
}

enum Inner {
    Undecided(Vec<u8>),
    Nmea(epochs::Reader),
    Text(text::TextReader),
}

/// The streaming truth reader: `feed` chunks of any size, then `finish`. The format is decided
/// on the first line with content.
pub struct TruthReader {
    opts: TruthOptions,
    inner: Inner,
}

/// Bytes held before a format is decided without a line break (then it is NMEA, whose reader
/// counts whatever the bytes are).
const DETECT_LIMIT: usize = 4096;

impl TruthReader {
    pub fn new(opts: TruthOptions) -> Self {
        TruthReader { opts, inner: Inner::Undecided(Vec::new()) }
    }

    fn start(&self, head: &[u8], eof: bool) -> Option<Inner> {
        let mut lines = head.split(|&b| b == b'\n' || b == b'\r');
        let complete = |l: &[u8]| eof || head.len() >= DETECT_LIMIT || l.as_ptr_range().end < head.as_ptr_range().end;
        let first = lines.find(|l| l.iter().any(|b| !b.is_ascii_whitespace()));
        let format = match first {
            Some(l) if complete(l) => detect(l),
            None if eof || head.len() >= DETECT_LIMIT => TruthFormat::Nmea,
            _ => return None,
        };
        Some(match format {
            TruthFormat::Nmea => {
                let checksums = if self.opts.ignore_checksums { ChecksumPolicy::Ignore } else { ChecksumPolicy::Verify };
                Inner::Nmea(epochs::Reader::new(epochs::ReadOptions { checksums, ..Default::default() }))
            }
            f => Inner::Text(text::TextReader::new(f)),
        })
    }

    pub fn feed(&mut self, chunk: &[u8]) {
        if let Inner::Undecided(head) = &mut self.inner {
            head.extend_from_slice(chunk);
            let head = std::mem::take(head);
            match self.start(&head, false) {
                Some(inner) => {
                    self.inner = inner;
                    self.feed(&head);
                }
                None => self.inner = Inner::Undecided(head),
            }
            return;
        }
        match &mut self.inner {
            Inner::Nmea(r) => r.feed(chunk),
            Inner::Text(r) => r.feed(chunk),
            Inner::Undecided(_) => unreachable!("decided above"),
        }
    }

    pub fn finish(mut self) -> Truth {
        if let Inner::Undecided(head) = &mut self.inner {
            let head = std::mem::take(head);
            self.inner = self.start(&head, true).expect("decided at the end of the input");
            self.feed(&head);
        }
        match self.inner {
            Inner::Nmea(r) => from_log(r.finish()),
            Inner::Text(r) => r.finish(),
            Inner::Undecided(_) => unreachable!("decided above"),
        }
    }
}

/// Reads a whole truth file.
pub fn read(bytes: &[u8], opts: TruthOptions) -> Truth {
    let mut r = TruthReader::new(opts);
    r.feed(bytes);
    r.finish()
}

/// The truth epochs of an NMEA log: its fixed epochs with a height.
fn from_log(log: Log) -> Truth {
    let mut notes = log.notes;
    let mut epochs = Vec::with_capacity(log.epochs.len());
    for e in log.epochs.iter() {
        let Some((p, _)) = e.pos else { continue };
        if e.height_m.is_nan() {
            tally(&mut notes, Note::TruthNoHeight, e.line, || format!("epoch opened at line {}", e.line));
            continue;
        }
        let geodetic = Geodetic { lat_deg: p.lat_deg, lon_deg: p.lon_deg, height_m: e.height_m };
        let sd = e.quality.gst_sd_m;
        epochs.push(TruthEpoch {
            line: e.line,
            t_ms: e.t_ms,
            geodetic,
            ecef: geodesy::to_ecef(geodetic),
            vel_ne_mps: e.vel_ne.map(|(v, _)| v),
            sd_neu_m: sd.iter().all(|s| s.is_finite()).then_some(sd),
            fix_kind: e.fix_kind,
        });
    }
    let mut t = Truth {
        format: TruthFormat::Nmea,
        bytes: log.bytes,
        lines: log.lines,
        epochs,
        date_known: log.date_known,
        time_system: None,
        height_kind: log.height_kind,
        reasons: log.reasons,
        notes,
    };
    in_time_order(&mut t);
    t
}

/// Leaves out the epochs not after the previous one (noted).
fn in_time_order(t: &mut Truth) {
    let mut last = i64::MIN;
    let notes = &mut t.notes;
    t.epochs.retain(|e| {
        let keep = e.t_ms > last;
        if keep {
            last = e.t_ms;
        } else {
            tally(notes, Note::TruthTimeBackwards, e.line, || format!("line {}: {} ms after the previous epoch", e.line, e.t_ms - last));
        }
        keep
    });
    t.notes = sorted(std::mem::take(&mut t.notes));
    t.reasons = sorted(std::mem::take(&mut t.reasons));
}

/// The summary and the error series of a log against a truth: `reference.kind = "truth"`, the
/// statistics of the errors, `truth` (what was matched, the interpolation, the offsets) and its
/// warnings. `receiver` still describes what the receiver did (from its positions about their
/// mean); its `receiver_moving` warning is not raised, the errors being against the truth.
pub fn summarize(log: &Log, truth: &Truth, file: &str, o: &TruthOptions) -> (Summary, Series, Aligned) {
    let (base, _) = series::summarize(log, None);
    let a = align(log, truth, file, o);
    let mut warnings: Vec<_> = base.warnings.iter().filter(|w| w.code != WarningCode::ReceiverMoving).cloned().collect();
    warnings.extend(a.warnings.iter().cloned());
    let mean = a.summary.mean_truth;
    let reference = mean.map(|g| Reference { lat_deg: g.lat_deg, lon_deg: g.lon_deg, height_m: g.height_m, kind: ReferenceKind::Truth, height_kind: truth.height_kind });
    let summary = Summary {
        reference,
        position: series::position_stats(&a.series),
        velocity: series::velocity_stats(&a.series),
        receiver_accuracy: crate::quality::receiver_accuracy(&a.log, &a.series),
        warnings,
        truth: Some(Box::new(a.summary.clone())),
        ..base
    };
    let series = a.series.clone();
    (summary, series, a)
}

/// A truth ready to be aligned: what was read, the name it is reported by and its options.
#[derive(Clone, Debug)]
pub struct TruthInput {
    pub truth: Truth,
    pub file: String,
    pub opts: TruthOptions,
}

/// The summary and series of a log: about its reference (`reference`, or the mean), or with a
/// truth against it (then `reference` must be `None`: the errors are about the truth).
pub fn summarize_log(log: &Log, reference: Option<Geodetic>, truth: Option<&TruthInput>) -> Result<(Summary, Series, Option<Aligned>), &'static str> {
    match truth {
        None => {
            let (s, ser) = series::summarize(log, reference);
            Ok((s, ser, None))
        }
        Some(_) if reference.is_some() => Err("a reference and a truth exclude each other: against a truth the errors are about it"),
        Some(t) => {
            let (s, ser, a) = summarize(log, &t.truth, &t.file, &t.opts);
            Ok((s, ser, Some(a)))
        }
    }
}

/// Fix kinds of the truth's epochs.
pub fn fix_kinds(t: &Truth) -> BTreeMap<FixKind, u64> {
    let mut m = BTreeMap::new();
    for k in t.epochs.iter().filter_map(|e| e.fix_kind) {
        *m.entry(k).or_insert(0) += 1;
    }
    m
}
