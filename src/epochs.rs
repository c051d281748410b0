//! From lines to epochs: the streaming log reader.
//!
//! [`Reader`] takes bytes in chunks of any size, frames and parses each line (module
//! [`crate::nmea`]), groups sentences into epochs by UTC time of day, and keeps diagnostics of
//! every line it did not use. [`Reader::finish`] places the epochs on one time line (dates,
//! midnight crossings) and returns a [`Log`]. The rules are those of `docs/reading-nmea.md`.

use std::collections::BTreeMap;

use crate::calendar::{self, Days, DAY_MS};
use crate::codes::{FixKind, Note, Reason};
use crate::quality::{EpochQuality, SatLists};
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

/// What a height is measured from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HeightKind {
    /// Above the WGS-84 ellipsoid: GGA/GNS altitude plus geoid separation, PUBX,00 altRef.
    Ellipsoidal,
    /// Above mean sea level: GGA/GNS altitude without a geoid separation.
    AboveMsl,
}

/// One epoch: the sentences sharing one UTC time of day.
#[derive(Clone, Debug)]
pub struct Epoch {
    /// Line number of the sentence that opened the epoch.
    pub line: u64,
    pub tod_ms: TimeOfDayMs,
    pub date: Option<Days>,
    pub pos: Option<(LatLon, PosSource)>,
    /// Height, m, from the position source; `NaN` when not given (or of the log's minority
    /// kind, see [`Log::height_kind`]).
    pub height_m: f64,
    /// What `height_m` is measured from.
    pub height_kind: Option<HeightKind>,
    /// The kind of fix of the position source.
    pub fix_kind: Option<FixKind>,
    /// North, east velocity (m/s).
    pub vel_ne: Option<([f64; 2], VelSource)>,
    /// Up velocity, m/s; `NaN` when not given.
    pub vel_up_mps: f64,
    /// Ground speed, m/s, of the best velocity source that gives one, with or without a course;
    /// `NaN` when none does.
    pub speed_mps: f64,
    speed_src: Option<VelSource>,
    /// Milliseconds on the log's time line (see [`Log`]); set by [`Reader::finish`].
    pub t_ms: i64,
    /// Fix quality, satellites, DOPs, C/N0, GST σ (module `quality`).
    pub quality: EpochQuality,
    seen: u16,
    date_from_rmc: bool,
}

impl Epoch {
    fn new(line: u64, tod_ms: TimeOfDayMs) -> Self {
        Epoch {
            line,
            tod_ms,
            date: None,
            pos: None,
            height_m: f64::NAN,
            height_kind: None,
            fix_kind: None,
            vel_ne: None,
            vel_up_mps: f64::NAN,
            speed_mps: f64::NAN,
            speed_src: None,
            t_ms: 0,
            quality: EpochQuality::default(),
            seen: 0,
            date_from_rmc: false,
        }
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
    pub(crate) fn add(&mut self, line: u64, text: &[u8]) {
        self.add_with(line, || example_text(text));
    }

    /// Counts one more; `text` makes the example's text, only while examples are still kept.
    pub(crate) fn add_with(&mut self, line: u64, text: impl FnOnce() -> String) {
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
    /// Take estimated (dead-reckoning) positions as fixes.
    pub include_estimated: bool,
    /// The time window: epochs before `from` or after `to` are cut (see [`Window`]).
    pub from: Option<TimeBound>,
    pub to: Option<TimeBound>,
}

/// One end of a time window: seconds from the first fixed epoch (a number in JSON and on the
/// command line), or a UTC time, ISO 8601 `YYYY-MM-DD[THH:MM:SS[.f]][Z]` (a string), held as
/// milliseconds since 1970 (a log without a date compares its time of day).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "BoundText", into = "BoundText")]
pub enum TimeBound {
    SinceFirstFixS(f64),
    UtcMs(i64),
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
enum BoundText {
    Seconds(f64),
    Utc(String),
}

impl TimeBound {
    /// A number of seconds, or an ISO 8601 UTC time; the error says what is wanted.
    pub fn parse(v: &str) -> Result<TimeBound, String> {
        if let Ok(s) = v.trim().parse::<f64>() {
            return if s.is_finite() { Ok(TimeBound::SinceFirstFixS(s)) } else { Err(format!("wants a finite number of seconds, got {v:?}")) };
        }
        let (_, unix_s) = calendar::parse_utc(v.trim()).map_err(|want| format!("wants seconds from the first fix or an ISO 8601 UTC time ({want}), got {v:?}"))?;
        Ok(TimeBound::UtcMs((unix_s * 1000.0).round() as i64))
    }
}

impl TryFrom<BoundText> for TimeBound {
    type Error = String;
    fn try_from(b: BoundText) -> Result<Self, String> {
        match b {
            BoundText::Seconds(s) => TimeBound::parse(&s.to_string()),
            BoundText::Utc(t) => TimeBound::parse(&t),
        }
    }
}

impl From<TimeBound> for BoundText {
    fn from(b: TimeBound) -> Self {
        match b {
            TimeBound::SinceFirstFixS(s) => BoundText::Seconds(s),
            TimeBound::UtcMs(ms) => BoundText::Utc(calendar::format_utc(ms, true)),
        }
    }
}

/// The time window a log was cut to, and what it cut.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Window {
    /// The ends on the log's time line, as seconds from the first fixed epoch and as UTC text
    /// (`null`: open).
    pub from_s: Option<f64>,
    pub to_s: Option<f64>,
    pub from_utc: Option<String>,
    pub to_utc: Option<String>,
    /// Epochs cut before `from` and after `to`, and how many of them were fixed.
    pub epochs_before: u64,
    pub epochs_after: u64,
    pub fixed_epochs_cut: u64,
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
    /// The kind of the heights the up axis uses: the majority kind of the fixed epochs'
    /// heights (ellipsoidal on a tie); `None` without heights.
    pub height_kind: Option<HeightKind>,
    /// The time window, when one was asked for.
    pub window: Option<Window>,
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
    /// The input's size when known ([`Reader::expect_bytes`]), until the epochs are reserved.
    expected_bytes: Option<u64>,
}

/// Epochs read before [`Reader::expect_bytes`] estimates the whole log's from the bytes per epoch.
const EPOCHS_TO_ESTIMATE: usize = 4096;

struct State {
    bytes: u64,
    lines: u64,
    sentences: Counter,
    talkers: Counter,
    missing_checksum: u64,
    reasons: [Tally; Reason::ALL.len()],
    notes: [Tally; Note::ALL.len()],
    epochs: Vec<Epoch>,
    current: Option<Epoch>,
    /// The satellites of `current`, until it ends.
    sats: SatLists,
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
                sats: SatLists::default(),
            },
            expected_bytes: None,
        }
    }

    /// Says how many bytes the input has: once a few thousand epochs are read, the epochs' storage
    /// is reserved for the whole log at the bytes per epoch so far (2 % over), so that it is not
    /// grown by doubling (which in wasm, without `mremap`, holds the old and the new block at once
    /// and leaves unused capacity). Storage only: what is read does not change.
    pub fn expect_bytes(&mut self, total: u64) {
        self.expected_bytes = Some(total);
    }

    /// Reads a chunk of any size.
    pub fn feed(&mut self, chunk: &[u8]) {
        let st = &mut self.state;
        let opts = self.opts;
        st.bytes += chunk.len() as u64;
        self.split.feed(chunk, |n, line| st.line(n, line, opts));
        if let Some(total) = self.expected_bytes.filter(|_| st.epochs.len() >= EPOCHS_TO_ESTIMATE) {
            let per_epoch = st.bytes as f64 / st.epochs.len() as f64;
            let estimate = (1.02 * total as f64 / per_epoch) as usize;
            st.epochs.reserve_exact(estimate.saturating_sub(st.epochs.len()));
            self.expected_bytes = None;
        }
    }

    /// Ends the input and builds the log.
    pub fn finish(mut self) -> Log {
        let st = &mut self.state;
        let opts = self.opts;
        self.split.finish(|n, line| st.line(n, line, opts));
        let mut st = self.state;
        st.close_epoch();
        st.epochs.shrink_to_fit();
        if st.lines == 0 {
            st.notes[Note::EmptyInput as usize].count = 1;
        }
        set_aside_gll(&mut st.epochs, &mut st.notes);
        let date_known = place_on_time_line(&mut st.epochs, &mut st.notes);
        let window = cut_window(&mut st.epochs, opts, date_known);
        let (interval_s, longest_gap_s) = timing(&st.epochs, &mut st.notes);
        for e in &st.epochs {
            if e.pos.is_some() && e.height_m.is_nan() {
                st.notes[Note::NoHeight as usize].add_with(e.line, || format!("epoch opened at line {}", e.line));
            }
        }
        let height_kind = one_height_kind(&mut st.epochs, &mut st.notes);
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
            height_kind,
            window,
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
    /// Ends the epoch being read: its quality settled (the satellite lists emptied), it is stored.
    fn close_epoch(&mut self) {
        if let Some(mut e) = self.current.take() {
            e.quality.settle(&mut self.sats);
            self.epochs.push(e);
        }
    }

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

    fn line(&mut self, n: u64, line: &[u8], opts: ReadOptions) {
        self.lines += 1;
        let framed = match nmea::frame(line, opts.checksums) {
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
        if let Some(r) = claimed_kind(&s).and_then(|k| k.not_a_fix(opts.include_estimated)) {
            return self.reject(r, n, line);
        }
        if let Some(t) = s.time() {
            if self.current.as_ref().is_none_or(|e| e.tod_ms != t) {
                self.close_epoch();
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
        epoch.quality.take(&mut self.sats, &s, addr.talker);
        apply(epoch, s, &mut self.notes[Note::SpeedWithoutCourse as usize], n, line);
    }
}

/// The kind of fix a sentence claims when it would give a position (GGA quality ≥ 1, RMC/GLL
/// status `A`, GNS mode not all `N`, PUBX,00 navStat not `NF`) or a velocity (VTG with a speed);
/// without a mode indicator a valid RMC/GLL/VTG is autonomous.
fn claimed_kind(s: &Sentence) -> Option<FixKind> {
    match *s {
        Sentence::Gga { pos: Some(_), quality, .. } => FixKind::from_quality(quality),
        Sentence::Gns { pos: Some(_), mode, .. } | Sentence::Pubx00 { pos: Some(_), mode, .. } => mode,
        Sentence::Rmc { valid: true, mode, .. } | Sentence::Gll { valid: true, pos: Some(_), mode, .. } => {
            Some(mode.unwrap_or(FixKind::Gps))
        }
        Sentence::Vtg { speed_mps: Some(_), mode, .. } => Some(mode.unwrap_or(FixKind::Gps)),
        _ => None,
    }
}

type Height = Option<(f64, HeightKind)>;

fn set_pos(e: &mut Epoch, pos: Option<LatLon>, kind: Option<FixKind>, src: PosSource, height: Height) {
    if let (Some(k), Some(p)) = (kind, pos) {
        if e.pos.is_none_or(|(_, s)| src < s) {
            e.pos = Some((p, src));
            e.fix_kind = Some(k);
            e.height_m = height.map_or(f64::NAN, |h| h.0);
            e.height_kind = height.map(|h| h.1);
        }
    }
}

/// Where a sentence gives a speed, the best source's speed; with a course also north/east.
/// A speed without a course counts in `no_course` and gives no north/east velocity.
fn set_vel(e: &mut Epoch, speed_mps: Option<f64>, course_deg: Option<f64>, src: VelSource, no_course: &mut Tally, n: u64, line: &[u8]) {
    let Some(speed) = speed_mps else { return };
    if e.speed_src.is_none_or(|s| src < s) {
        e.speed_mps = speed;
        e.speed_src = Some(src);
    }
    let Some(c) = course_deg else { return no_course.add(n, line) };
    let (sin, cos) = c.to_radians().sin_cos();
    if e.vel_ne.is_none_or(|(_, s)| src < s) {
        e.vel_ne = Some(([speed * cos, speed * sin], src));
    }
}

/// GGA/GNS height: altitude plus geoid separation (ellipsoidal), the altitude alone (above
/// mean sea level) when the separation is empty.
fn gga_height(alt: Option<f64>, sep: Option<f64>) -> Height {
    alt.map(|a| match sep {
        Some(s) => (a + s, HeightKind::Ellipsoidal),
        None => (a, HeightKind::AboveMsl),
    })
}

fn apply(e: &mut Epoch, s: Sentence, no_course: &mut Tally, n: u64, line: &[u8]) {
    let kind = claimed_kind(&s);
    match s {
        Sentence::Gga { pos, altitude_m, separation_m, .. } => set_pos(e, pos, kind, PosSource::Gga, gga_height(altitude_m, separation_m)),
        Sentence::Gns { pos, altitude_m, separation_m, .. } => set_pos(e, pos, kind, PosSource::Gns, gga_height(altitude_m, separation_m)),
        Sentence::Pubx00 { pos, height_m, sog_kmh, cog_deg, vvel_down_mps, .. } => {
            set_pos(e, pos, kind, PosSource::Pubx00, height_m.map(|h| (h, HeightKind::Ellipsoidal)));
            set_vel(e, sog_kmh.map(|k| k / 3.6), cog_deg, VelSource::Pubx00, no_course, n, line);
            if let Some(v) = vvel_down_mps {
                e.vel_up_mps = -v;
            }
        }
        Sentence::Rmc { valid, pos, speed_knots, course_deg, date, .. } => {
            set_pos(e, pos, kind, PosSource::Rmc, None);
            if valid {
                set_vel(e, speed_knots.map(|k| k * KNOT_MPS), course_deg, VelSource::Rmc, no_course, n, line);
            }
            // The RMC date outranks ZDA's.
            if date.is_some() {
                e.date = date;
                e.date_from_rmc = true;
            }
        }
        Sentence::Gll { pos, .. } => set_pos(e, pos, kind, PosSource::Gll, None),
        Sentence::Vtg { course_deg, speed_mps, .. } => set_vel(e, speed_mps, course_deg, VelSource::Vtg, no_course, n, line),
        Sentence::Zda { date, .. } => {
            if date.is_some() && !e.date_from_rmc {
                e.date = date;
            }
        }
        Sentence::Gst { .. } | Sentence::Gsa { .. } | Sentence::Gsv { .. } => {}
    }
}

/// Sentence kinds that give a position and a height: GGA, RMC, GNS, PUBX,00.
const MAIN_FIX: u16 = 1 << Kind::Gga as u16 | 1 << Kind::Rmc as u16 | 1 << Kind::Gns as u16 | 1 << Kind::Pubx00 as u16;

/// GLL on a time lattice of its own: when the log has GGA/RMC/GNS/PUBX,00 epochs and no GLL
/// shares an epoch with one of them, the GLL epochs (with whatever time-less sentences joined
/// them) are removed and counted in the `gll_set_aside` note.
fn set_aside_gll(epochs: &mut Vec<Epoch>, notes: &mut [Tally]) {
    const GLL: u16 = 1 << Kind::Gll as u16;
    let main = epochs.iter().any(|e| e.seen & MAIN_FIX != 0);
    let shared = epochs.iter().any(|e| e.seen & GLL != 0 && e.seen & MAIN_FIX != 0);
    if !main || shared {
        return;
    }
    let tally = &mut notes[Note::GllSetAside as usize];
    epochs.retain(|e| {
        let apart = e.seen & GLL != 0;
        if apart {
            tally.add_with(e.line, || format!("GLL epoch at {} set aside", calendar::format_utc(e.tod_ms as i64, false)));
        }
        !apart
    });
}

/// Keeps the heights of one kind, the majority among the fixed epochs (ellipsoidal on a tie),
/// and drops the others' (noted); notes the fixed epochs with above-MSL heights. Returns the
/// kind kept.
fn one_height_kind(epochs: &mut [Epoch], notes: &mut [Tally]) -> Option<HeightKind> {
    let count = |k| epochs.iter().filter(|e| e.pos.is_some() && e.height_kind == Some(k)).count();
    let (ell, msl) = (count(HeightKind::Ellipsoidal), count(HeightKind::AboveMsl));
    if ell + msl == 0 {
        return None;
    }
    let kept = if ell >= msl { HeightKind::Ellipsoidal } else { HeightKind::AboveMsl };
    for e in epochs.iter_mut().filter(|e| e.pos.is_some()) {
        if e.height_kind == Some(HeightKind::AboveMsl) {
            notes[Note::HeightAboveMsl as usize].add_with(e.line, || format!("epoch opened at line {}: {:.3} m above MSL", e.line, e.height_m));
        }
        if e.height_kind.is_some_and(|k| k != kept) {
            notes[Note::HeightKindDropped as usize].add_with(e.line, || format!("epoch opened at line {}", e.line));
            e.height_m = f64::NAN;
        }
    }
    Some(kept)
}

/// Cuts the epochs to the window of `opts` (both ends included); `None` without one. Seconds
/// count from the first fixed epoch (the first epoch when none is fixed).
fn cut_window(epochs: &mut Vec<Epoch>, opts: ReadOptions, date_known: bool) -> Option<Window> {
    if opts.from.is_none() && opts.to.is_none() {
        return None;
    }
    let origin = epochs.iter().find(|e| e.is_fixed()).or(epochs.first()).map_or(0, |e| e.t_ms);
    let at = |b: TimeBound| match b {
        TimeBound::SinceFirstFixS(s) => origin + (s * 1000.0).round() as i64,
        TimeBound::UtcMs(ms) if date_known => ms,
        TimeBound::UtcMs(ms) => ms.rem_euclid(DAY_MS),
    };
    let (lo, hi) = (opts.from.map(at), opts.to.map(at));
    let (mut before, mut after, mut fixed) = (0, 0, 0);
    epochs.retain(|e| {
        let (b, a) = (lo.is_some_and(|l| e.t_ms < l), hi.is_some_and(|h| e.t_ms > h));
        before += b as u64;
        after += a as u64;
        fixed += ((b || a) && e.is_fixed()) as u64;
        !(b || a)
    });
    let secs = |t: i64| (t - origin) as f64 / 1000.0;
    Some(Window {
        from_s: lo.map(secs),
        to_s: hi.map(secs),
        from_utc: lo.map(|t| calendar::format_utc(t, date_known)),
        to_utc: hi.map(|t| calendar::format_utc(t, date_known)),
        epochs_before: before,
        epochs_after: after,
        fixed_epochs_cut: fixed,
    })
}

/// Sets `t_ms` of every epoch; returns whether a date anchored the time line.
fn place_on_time_line(epochs: &mut [Epoch], notes: &mut [Tally]) -> bool {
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
fn timing(epochs: &[Epoch], notes: &mut [Tally]) -> (Option<f64>, Option<f64>) {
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
        // RMC's speed has no course: it is the speed, VTG gives the north/east velocity.
        assert_eq!((e.speed_mps, log.note(Note::SpeedWithoutCourse)), (0.0, 1));
        let (v, src) = e.vel_ne.unwrap();
        assert_eq!(src, VelSource::Vtg);
        assert!(v[0].abs() < 1e-15 && (v[1] - 1.852 / 3.6).abs() < 1e-15, "{v:?}");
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
    fn storage_reserved_from_the_size_reads_the_same_log() {
        // 20 000 epochs of GGA+RMC+GSA+GSV (the reader's satellite lists emptied at each epoch's
        // end), read whole and in 777-byte chunks after expect_bytes: the same epochs, and the
        // reservation holds them without growing (doubling would have reached 32 768).
        let mut text = String::new();
        for i in 0..20_000u32 {
            let t = format!("{:02}{:02}{:02}.00", i / 3600, i / 60 % 60, i % 60);
            text += &with_checksum(&format!("GPGGA,{t},3514.04,N,12904.74,E,1,08,0.9,50.0,M,0.0,M,,"));
            text += "\n";
            text += &with_checksum(&format!("GPRMC,{t},A,3514.04,N,12904.74,E,0.1,90.0,010124,,,A"));
            text += "\n";
            text += &with_checksum("GPGSA,A,3,01,02,03,,,,,,,,,,1.8,0.9,1.5");
            text += "\n";
            text += &with_checksum(&format!("GPGSV,1,1,03,01,40,083,{},02,17,308,41,03,07,344,39", 30 + i % 10));
            text += "\n";
        }
        let whole = read(text.as_bytes(), ReadOptions::default());
        let mut r = Reader::new(ReadOptions::default());
        r.expect_bytes(text.len() as u64);
        for chunk in text.as_bytes().chunks(777) {
            r.feed(chunk);
        }
        let reserved = r.state.epochs.capacity();
        let log = r.finish();
        assert_eq!(log.epochs.len(), 20_000);
        assert!((20_000..=20_600).contains(&reserved), "reserved {reserved}");
        for (a, b) in whole.epochs.iter().zip(&log.epochs) {
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
        // The mean C/N0 of the three used satellites of each epoch, from its own GSV only.
        assert_eq!(log.epochs[1].quality.cn0_mean_dbhz, (31.0 + 41.0 + 39.0) / 3.0);
        assert_eq!(log.epochs[1].quality.sats_used, Some(8));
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
