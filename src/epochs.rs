//! From lines to epochs: the streaming log reader.
//!
//! [`Reader`] takes bytes in chunks of any size, frames and parses each line (module
//! [`crate::nmea`]), groups sentences into epochs by UTC time of day, and keeps diagnostics of
//! every line it did not use. [`Reader::finish`] places the epochs on one time line (dates,
//! midnight crossings) and returns a [`Log`]. The rules are those of `docs/reading-nmea.md`.

use std::collections::BTreeMap;

use crate::calendar::{self, Days, DAY_MS};
use crate::codes::{Note, Reason};
use crate::quality::EpochQuality;
use crate::nmea::{self, Checksum, ChecksumPolicy, Kind, LatLon, Sentence, TimeOfDayMs, KNOT_MPS};

/// How many example lines are kept per reason.
pub const EXAMPLES: usize = 5;
/// Example texts are cut to this many characters.
pub const EXAMPLE_CHARS: usize = 120;

/// Position sources, best first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PosSource {
    Gga,
    Gns,
    Pubx00,
    Rmc,
    Gll,
}

/// Velocity sources, best first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VelSource {
    Rmc,
    Vtg,
    Pubx00,
}

/// One epoch: the sentences sharing one UTC time of day.
#[derive(Clone, Debug)]
pub struct Epoch {
    /// Line number of the sentence that opened the epoch.
    pub line: u64,
    pub tod_ms: TimeOfDayMs,
    pub date: Option<Days>,
    pub pos: Option<(LatLon, PosSource)>,
    /// Ellipsoidal height, m, from the position source; `NaN` when not given.
    pub height_m: f64,
    /// North, east velocity (m/s).
    pub vel_ne: Option<([f64; 2], VelSource)>,
    /// Up velocity, m/s; `NaN` when not given.
    pub vel_up_mps: f64,
    /// Milliseconds on the log's time line (see [`Log`]); set by [`Reader::finish`].
    pub t_ms: i64,
    /// Fix quality, satellites, DOPs, C/N0, GST σ (module `quality`).
    pub quality: EpochQuality,
    seen: u16,
    date_from_rmc: bool,
}

impl Epoch {
    fn new(line: u64, tod_ms: TimeOfDayMs) -> Self {
        Epoch { line, tod_ms, date: None, pos: None, height_m: f64::NAN, vel_ne: None, vel_up_mps: f64::NAN, t_ms: 0, quality: EpochQuality::default(), seen: 0, date_from_rmc: false }
    }
    pub fn is_fixed(&self) -> bool {
        self.pos.is_some()
    }
    /// Seconds on the log's time line.
    pub fn t_s(&self) -> f64 {
        self.t_ms as f64 / 1000.0
    }
}

/// A line kept as an example of a reason.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Example {
    pub line: u64,
    pub text: String,
}

/// Counts and first examples of one reason or note.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    pub count: u64,
    pub examples: Vec<Example>,
}

impl Tally {
    fn add(&mut self, line: u64, text: &[u8]) {
        self.add_with(line, || example_text(text));
    }

    /// Counts one more; `text` makes the example's text, only while examples are still kept.
    fn add_with(&mut self, line: u64, text: impl FnOnce() -> String) {
        self.count += 1;
        if self.examples.len() < EXAMPLES {
            self.examples.push(Example { line, text: text() });
        }
    }
}

fn example_text(text: &[u8]) -> String {
    let s = String::from_utf8_lossy(text);
    let s = s.trim_end();
    let mut out: String = s.chars().take(EXAMPLE_CHARS).map(|c| if c.is_control() { '\u{fffd}' } else { c }).collect();
    if s.chars().count() > EXAMPLE_CHARS {
        out.push('…');
    }
    out
}

/// Options of the reader.
#[derive(Clone, Copy, Debug, Default)]
pub struct ReadOptions {
    pub checksums: ChecksumPolicy,
}

/// A read log: epochs on one time line, and what was not used.
#[derive(Clone, Debug)]
pub struct Log {
    pub bytes: u64,
    pub lines: u64,
    pub sentences: BTreeMap<String, u64>,
    pub talkers: BTreeMap<String, u64>,
    pub missing_checksum: u64,
    pub reasons: Vec<(Reason, Tally)>,
    pub notes: Vec<(Note, Tally)>,
    pub epochs: Vec<Epoch>,
    /// Nominal sample interval: the median positive step between consecutive epochs, s.
    pub interval_s: Option<f64>,
    /// The longest step counted as a gap (> 1.5 intervals), s.
    pub longest_gap_s: Option<f64>,
    /// True when epoch times are on a calendar (a date came from RMC or ZDA); then `t_ms` is
    /// milliseconds since 1970-01-01 UTC. Otherwise `t_ms` counts from midnight of the first day.
    pub date_known: bool,
}

impl Log {
    pub fn count(&self, r: Reason) -> u64 {
        self.reasons.iter().find(|(x, _)| *x == r).map_or(0, |(_, t)| t.count)
    }
    pub fn note(&self, n: Note) -> u64 {
        self.notes.iter().find(|(x, _)| *x == n).map_or(0, |(_, t)| t.count)
    }
    pub fn fixed_epochs(&self) -> usize {
        self.epochs.iter().filter(|e| e.is_fixed()).count()
    }
}

/// The streaming reader.
pub struct Reader {
    opts: ReadOptions,
    split: nmea::LineSplitter,
    state: State,
}

struct State {
    bytes: u64,
    lines: u64,
    sentences: Counter,
    talkers: Counter,
    missing_checksum: u64,
    reasons: [Tally; 10],
    notes: [Tally; 6],
    epochs: Vec<Epoch>,
    current: Option<Epoch>,
}

/// Counts by short string key. Keys of up to 7 bytes are packed into a `u64` with their length,
/// so a lookup is a few integer compares (a `BTreeMap<String, _>` lookup per line showed in the
/// reading profile); longer keys compare as strings.
#[derive(Default)]
struct Counter {
    entries: Vec<(u64, String, u64)>,
}

impl Counter {
    fn pack(key: &str) -> u64 {
        let b = key.as_bytes();
        if b.len() > 7 {
            return u64::MAX;
        }
        let mut v = (b.len() as u64) << 56;
        for (i, &c) in b.iter().enumerate() {
            v |= (c as u64) << (8 * i);
        }
        v
    }
    fn bump(&mut self, key: &str) {
        let p = Self::pack(key);
        let hit = self.entries.iter_mut().find(|(k, s, _)| *k == p && (p != u64::MAX || s == key));
        match hit {
            Some((_, _, n)) => *n += 1,
            None => self.entries.push((p, key.to_owned(), 1)),
        }
    }
    fn into_map(self) -> BTreeMap<String, u64> {
        self.entries.into_iter().map(|(_, k, n)| (k, n)).collect()
    }
}

impl Reader {
    pub fn new(opts: ReadOptions) -> Self {
        Reader {
            opts,
            split: nmea::LineSplitter::new(),
            state: State {
                bytes: 0,
                lines: 0,
                sentences: Counter::default(),
                talkers: Counter::default(),
                missing_checksum: 0,
                reasons: Default::default(),
                notes: Default::default(),
                epochs: Vec::new(),
                current: None,
            },
        }
    }

    /// Reads a chunk of any size.
    pub fn feed(&mut self, chunk: &[u8]) {
        let st = &mut self.state;
        let policy = self.opts.checksums;
        st.bytes += chunk.len() as u64;
        self.split.feed(chunk, |n, line| st.line(n, line, policy));
    }

    /// Ends the input and builds the log.
    pub fn finish(mut self) -> Log {
        let st = &mut self.state;
        let policy = self.opts.checksums;
        self.split.finish(|n, line| st.line(n, line, policy));
        let mut st = self.state;
        if let Some(e) = st.current.take() {
            st.epochs.push(e);
        }
        let date_known = place_on_time_line(&mut st.epochs, &mut st.notes);
        let (interval_s, longest_gap_s) = timing(&st.epochs, &mut st.notes);
        for e in &mut st.epochs {
            e.quality.settle();
            if e.pos.is_some() && e.height_m.is_nan() {
                st.notes[Note::NoHeight as usize].add_with(e.line, || format!("epoch opened at line {}", e.line));
            }
        }
        let reasons = Reason::ALL.iter().zip(st.reasons).filter(|(_, t)| t.count > 0).map(|(r, t)| (*r, t)).collect();
        let notes = Note::ALL.iter().zip(st.notes).filter(|(_, t)| t.count > 0).map(|(r, t)| (*r, t)).collect();
        Log {
            bytes: st.bytes,
            lines: st.lines,
            sentences: st.sentences.into_map(),
            talkers: st.talkers.into_map(),
            missing_checksum: st.missing_checksum,
            reasons,
            notes,
            epochs: st.epochs,
            interval_s,
            longest_gap_s,
            date_known,
        }
    }
}

/// Reads a whole buffer.
pub fn read(bytes: &[u8], opts: ReadOptions) -> Log {
    let mut r = Reader::new(opts);
    r.feed(bytes);
    r.finish()
}

impl State {
    fn reject(&mut self, r: Reason, n: u64, line: &[u8]) {
        self.reasons[r.index()].add(n, line);
    }

    /// Counts a sentence that passed every check (it is in `sentences`).
    fn accept(&mut self, framed: &nmea::Framed, addr: &nmea::Address, n: u64, line: &[u8]) {
        if framed.checksum == Checksum::Missing {
            self.missing_checksum += 1;
            self.notes[Note::MissingChecksum as usize].add(n, line);
        }
        if framed.checksum_ignored {
            self.notes[Note::ChecksumIgnored as usize].add(n, line);
        }
        self.sentences.bump(addr.kind);
        if !addr.talker.is_empty() {
            self.talkers.bump(addr.talker);
        }
    }

    fn line(&mut self, n: u64, line: &[u8], policy: ChecksumPolicy) {
        self.lines += 1;
        let framed = match nmea::frame(line, policy) {
            Ok(f) => f,
            Err(r) => return self.reject(r, n, line),
        };
        let (addr, rest) = match nmea::address(framed.body) {
            Ok(a) => a,
            Err(r) => return self.reject(r, n, line),
        };
        let Some(kind) = Kind::from_type(addr.kind) else {
            self.accept(&framed, &addr, n, line);
            return self.reject(Reason::UnusedType, n, line);
        };
        let s = match nmea::parse(kind, rest) {
            Ok(s) => s,
            Err(r) => return self.reject(r, n, line),
        };
        self.accept(&framed, &addr, n, line);
        if let Some(t) = s.time() {
            if self.current.as_ref().is_none_or(|e| e.tod_ms != t) {
                if let Some(e) = self.current.take() {
                    self.epochs.push(e);
                }
                self.current = Some(Epoch::new(n, t));
            }
        }
        let Some(epoch) = self.current.as_mut() else {
            return self.reject(Reason::BeforeFirstEpoch, n, line);
        };
        let bit = 1u16 << kind as u16;
        if epoch.seen & bit != 0 && !matches!(kind, Kind::Gsa | Kind::Gst | Kind::Gsv) {
            return self.reject(Reason::DuplicateInEpoch, n, line);
        }
        epoch.seen |= bit;
        epoch.quality.take(&s, addr.talker);
        apply(epoch, s);
    }
}

fn set_pos(e: &mut Epoch, pos: Option<LatLon>, ok: bool, src: PosSource, height: Option<f64>) {
    if let (true, Some(p)) = (ok, pos) {
        if e.pos.is_none_or(|(_, s)| src < s) {
            e.pos = Some((p, src));
            e.height_m = height.unwrap_or(f64::NAN);
        }
    }
}

fn set_vel(e: &mut Epoch, speed_mps: Option<f64>, course_deg: Option<f64>, src: VelSource) {
    let v = match (speed_mps, course_deg) {
        (Some(s), Some(c)) => {
            let (sin, cos) = c.to_radians().sin_cos();
            [s * cos, s * sin]
        }
        (Some(s), None) if s == 0.0 => [0.0, 0.0],
        _ => return,
    };
    if e.vel_ne.is_none_or(|(_, s)| src < s) {
        e.vel_ne = Some((v, src));
    }
}

fn ellipsoidal(alt: Option<f64>, sep: Option<f64>) -> Option<f64> {
    alt.map(|a| a + sep.unwrap_or(0.0))
}

fn apply(e: &mut Epoch, s: Sentence) {
    match s {
        Sentence::Gga { pos, quality, altitude_m, separation_m, .. } => {
            set_pos(e, pos, quality >= 1, PosSource::Gga, ellipsoidal(altitude_m, separation_m))
        }
        Sentence::Gns { pos, fix, altitude_m, separation_m, .. } => {
            set_pos(e, pos, fix, PosSource::Gns, ellipsoidal(altitude_m, separation_m))
        }
        Sentence::Pubx00 { pos, fix, height_m, sog_kmh, cog_deg, vvel_down_mps, .. } => {
            set_pos(e, pos, fix, PosSource::Pubx00, height_m);
            set_vel(e, sog_kmh.map(|k| k / 3.6), cog_deg, VelSource::Pubx00);
            if let Some(v) = vvel_down_mps {
                e.vel_up_mps = -v;
            }
        }
        Sentence::Rmc { valid, pos, speed_knots, course_deg, date, .. } => {
            set_pos(e, pos, valid, PosSource::Rmc, None);
            if valid {
                set_vel(e, speed_knots.map(|k| k * KNOT_MPS), course_deg, VelSource::Rmc);
            }
            // The RMC date outranks ZDA's.
            if date.is_some() {
                e.date = date;
                e.date_from_rmc = true;
            }
        }
        Sentence::Gll { pos, valid, .. } => set_pos(e, pos, valid, PosSource::Gll, None),
        Sentence::Vtg { course_deg, speed_mps } => set_vel(e, speed_mps, course_deg, VelSource::Vtg),
        Sentence::Zda { date, .. } => {
            if date.is_some() && !e.date_from_rmc {
                e.date = date;
            }
        }
        Sentence::Gst { .. } | Sentence::Gsa { .. } | Sentence::Gsv { .. } => {}
    }
}

/// Sets `t_ms` of every epoch; returns whether a date anchored the time line.
fn place_on_time_line(epochs: &mut [Epoch], notes: &mut [Tally; 6]) -> bool {
    let mut day = 0i64;
    let mut days = Vec::with_capacity(epochs.len());
    for (i, e) in epochs.iter().enumerate() {
        if i > 0 {
            let d = e.tod_ms as i64 - epochs[i - 1].tod_ms as i64;
            if d < -DAY_MS / 2 {
                day += 1;
            } else if d > DAY_MS / 2 {
                day -= 1;
            }
        }
        days.push(day);
    }
    let mut offsets: BTreeMap<i64, usize> = BTreeMap::new();
    for (e, d) in epochs.iter().zip(&days) {
        if let Some(date) = e.date {
            *offsets.entry(date as i64 - d).or_default() += 1;
        }
    }
    // Most common offset; ties go to the later (larger) one.
    let anchor = offsets.iter().max_by_key(|(off, n)| (**n, **off)).map(|(off, _)| *off);
    for (e, d) in epochs.iter_mut().zip(&days) {
        let base = anchor.unwrap_or(0) + d;
        e.t_ms = base * DAY_MS + e.tod_ms as i64;
        if let (Some(a), Some(date)) = (anchor, e.date) {
            if date as i64 - d != a {
                notes[Note::DateDisagrees as usize].add_with(e.line, || {
                    let (y, m, dd) = calendar::civil_from_days(date as i64);
                    format!("epoch dated {y:04}-{m:02}-{dd:02}")
                });
            }
        }
    }
    anchor.is_some()
}

/// Backward steps and gaps between consecutive epochs, counted in `notes`; returns the nominal
/// interval (median positive step) and the longest gap, in seconds.
fn timing(epochs: &[Epoch], notes: &mut [Tally; 6]) -> (Option<f64>, Option<f64>) {
    let dt_s = |w: &[Epoch]| (w[1].t_ms - w[0].t_ms) as f64 / 1000.0;
    let mut dts: Vec<f64> = epochs.windows(2).map(dt_s).filter(|d| *d > 0.0).collect();
    dts.sort_unstable_by(f64::total_cmp);
    let interval = (!dts.is_empty()).then(|| {
        let m = dts.len() / 2;
        if dts.len() % 2 == 1 { dts[m] } else { 0.5 * (dts[m - 1] + dts[m]) }
    });
    let mut longest: Option<f64> = None;
    for w in epochs.windows(2) {
        let d = dt_s(w);
        if d < 0.0 {
            notes[Note::TimeBackwards as usize].add_with(w[1].line, || format!("{:.3} s back", -d));
        } else if interval.is_some_and(|iv| d > 1.5 * iv) {
            longest = Some(longest.map_or(d, |l| l.max(d)));
            notes[Note::Gap as usize].add_with(w[1].line, || format!("{d:.3} s since the previous epoch"));
        }
    }
    (interval, longest)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_checksum(body: &str) -> String {
        format!("${body}*{:02X}", nmea::checksum_of(body.as_bytes()))
    }

    #[test]
    fn groups_by_time_and_keeps_gn_over_gp_once() {
        let text = [
            with_checksum("GNGGA,120000.00,3514.04,N,12904.74,E,1,08,0.9,50.0,M,0.0,M,,"),
            with_checksum("GPGGA,120000.00,3514.05,N,12904.74,E,1,08,0.9,50.0,M,0.0,M,,"),
            with_checksum("GNRMC,120000.00,A,3514.04,N,12904.74,E,0.0,,010124,,,A"),
            with_checksum("GNVTG,90.0,T,,M,1.0,N,1.852,K,A"),
            with_checksum("GPTXT,01,01,02,hello"),
            with_checksum("GNGGA,120001.00,3514.04,N,12904.74,E,0,08,0.9,50.0,M,0.0,M,,"),
        ]
        .join("\r\n");
        let log = read(text.as_bytes(), ReadOptions::default());
        assert_eq!(log.lines, 6);
        assert_eq!(log.epochs.len(), 2);
        assert_eq!(log.fixed_epochs(), 1);
        assert_eq!(log.count(Reason::DuplicateInEpoch), 1);
        assert_eq!(log.count(Reason::UnusedType), 1);
        let e = &log.epochs[0];
        assert_eq!(e.pos.unwrap().0.lat_deg, 35.0 + 14.04 / 60.0);
        // RMC (speed 0, no course) outranks VTG.
        assert_eq!(e.vel_ne, Some(([0.0, 0.0], VelSource::Rmc)));
        assert!(log.date_known);
        assert_eq!(e.t_s(), (calendar::days_from_civil(2024, 1, 1) as f64) * 86400.0 + 43200.0);
        assert_eq!(log.sentences["GGA"], 3);
    }

    #[test]
    fn midnight_and_default_dates() {
        let mut lines = vec![with_checksum("GPRMC,235959.00,V,,,,,,,060180,,,N")];
        lines.push(with_checksum("GPRMC,235959.50,A,3514.04,N,12904.74,E,0.0,0.0,311223,,,A"));
        lines.push(with_checksum("GPRMC,000000.00,A,3514.04,N,12904.74,E,0.0,0.0,010124,,,A"));
        lines.push(with_checksum("GPGGA,000000.50,3514.04,N,12904.74,E,1,08,0.9,50.0,M,0.0,M,,"));
        let log = read(lines.join("\n").as_bytes(), ReadOptions::default());
        let t: Vec<f64> = log.epochs.iter().map(|e| e.t_s()).collect();
        let base = calendar::days_from_civil(2024, 1, 1) as f64 * 86400.0;
        assert_eq!(t, vec![base - 1.0, base - 0.5, base, base + 0.5]);
        assert_eq!(log.note(Note::DateDisagrees), 1);
    }

    #[test]
    fn never_panics_on_junk_and_counts_everything() {
        let mut junk = Vec::new();
        for i in 0..20_000u32 {
            junk.push((i.wrapping_mul(2_654_435_761) >> 13) as u8);
            if i % 97 == 0 {
                junk.extend_from_slice(b"\n$GPGGA,1");
            }
        }
        let log = read(&junk, ReadOptions::default());
        let used: u64 = log.reasons.iter().map(|(_, t)| t.count).sum();
        assert!(used <= log.lines);
    }
}
