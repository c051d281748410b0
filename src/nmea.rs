//! NMEA 0183 lines and sentences, from bytes.
//!
//! The rules are those of `docs/reading-nmea.md`; this module covers its "Lines" part: splitting
//! bytes into lines (LF, CR or CRLF, across chunk boundaries), finding the sentence in a line
//! (logger prefixes, `$$`, GnssLogger's `NMEA,` wrapper), verifying the checksum, and turning the
//! fields of the sentences we use into [`Sentence`] values. Nothing here aborts: every line ends
//! as a [`Sentence`] or as a [`Reason`] it was not used for.

use crate::calendar::{self, Days};
use crate::codes::{FixKind, Reason};

/// Longest line accepted, in bytes. NMEA allows 82 characters; logger prefixes and
/// high-precision receivers make real lines longer, binary junk makes them much longer.
pub const MAX_LINE: usize = 1024;

/// Splits a byte stream into lines at LF, CR or CRLF, in chunks of any size.
///
/// Lines keep the number an editor would show (blank lines count, CRLF is one break).
/// Empty lines are not emitted. A line longer than [`MAX_LINE`] is emitted truncated to
/// `MAX_LINE + 1` bytes so that the caller can tell it was overlong without holding it all.
pub struct LineSplitter {
    carry: Vec<u8>,
    carry_len: usize,
    after_cr: bool,
    line_no: u64,
}

impl LineSplitter {
    pub fn new() -> Self {
        LineSplitter { carry: Vec::new(), carry_len: 0, after_cr: false, line_no: 1 }
    }

    /// Feeds a chunk; `f(line_number, bytes)` is called for each complete non-empty line.
    pub fn feed(&mut self, chunk: &[u8], mut f: impl FnMut(u64, &[u8])) {
        let mut start = 0;
        while let Some(off) = memchr::memchr2(b'\n', b'\r', &chunk[start..]) {
            let i = start + off;
            let seg = &chunk[start..i];
            let crlf = chunk[i] == b'\n' && self.after_cr && seg.is_empty() && self.carry_len == 0;
            if self.carry_len > 0 {
                self.push_carry(seg);
                f(self.line_no, &self.carry);
                self.carry.clear();
                self.carry_len = 0;
            } else if !seg.is_empty() {
                if seg.len() > MAX_LINE {
                    f(self.line_no, &seg[..MAX_LINE + 1]);
                } else {
                    f(self.line_no, seg);
                }
            }
            if !crlf {
                self.line_no += 1;
            }
            self.after_cr = chunk[i] == b'\r';
            start = i + 1;
        }
        let rest = &chunk[start..];
        if !rest.is_empty() {
            self.after_cr = false;
            self.push_carry(rest);
        }
    }

    fn push_carry(&mut self, seg: &[u8]) {
        let room = (MAX_LINE + 1).saturating_sub(self.carry.len());
        self.carry.extend_from_slice(&seg[..seg.len().min(room)]);
        self.carry_len += seg.len();
    }

    /// Emits the last line if the input did not end with a line break.
    pub fn finish(&mut self, mut f: impl FnMut(u64, &[u8])) {
        if self.carry_len > 0 {
            f(self.line_no, &self.carry);
            self.carry.clear();
            self.carry_len = 0;
        }
    }
}

/// How a line's checksum stood.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Checksum {
    Valid,
    Missing,
}

/// Whether checksums are enforced. `Ignore` accepts lines whose checksum does not match
/// (some reference systems write wrong ones); such lines are still counted as bad in the
/// diagnostics' notes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ChecksumPolicy {
    #[default]
    Verify,
    Ignore,
}

/// A framed sentence: the body between `$` and `*` (exclusive), verified.
#[derive(Debug, PartialEq, Eq)]
pub struct Framed<'a> {
    pub body: &'a [u8],
    pub checksum: Checksum,
    /// True when a wrong checksum was accepted under [`ChecksumPolicy::Ignore`].
    pub checksum_ignored: bool,
}

/// Finds and verifies the sentence in one line.
pub fn frame(line: &[u8], policy: ChecksumPolicy) -> Result<Framed<'_>, Reason> {
    if line.len() > MAX_LINE {
        return Err(Reason::Overlong);
    }
    let first_non_blank = line.iter().position(|b| !b.is_ascii_whitespace());
    match first_non_blank {
        None => return Err(Reason::NoSentence),
        Some(i) if line[i] == b'#' => return Err(Reason::Comment),
        _ => {}
    }
    let dollar = memchr::memchr(b'$', line).ok_or(Reason::NoSentence)?;
    let star = memchr::memchr(b'*', &line[dollar..]).map(|i| i + dollar);
    let end = match star {
        Some(s) => s,
        None => {
            // No checksum: the sentence runs to the end of the line (trailing blanks dropped).
            let mut e = line.len();
            while e > dollar && line[e - 1].is_ascii_whitespace() {
                e -= 1;
            }
            e
        }
    };
    let start = memchr::memrchr(b'$', &line[..end]).unwrap_or(dollar) + 1;
    let body = &line[start..end];
    let mut checksum_ignored = false;
    let checksum = match star {
        Some(s) => {
            let want = line.get(s + 1..s + 3).and_then(|h| {
                let hi = hex(h[0])?;
                let lo = hex(h[1])?;
                Some(hi << 4 | lo)
            });
            let (got, printable) = scan(body);
            if !printable && want == Some(got) {
                return Err(Reason::NonAscii);
            }
            match want {
                Some(w) if w == got => Checksum::Valid,
                Some(_) if policy == ChecksumPolicy::Ignore => {
                    checksum_ignored = true;
                    Checksum::Valid
                }
                _ => return Err(Reason::BadChecksum),
            }
        }
        None => Checksum::Missing,
    };
    if (checksum == Checksum::Missing || checksum_ignored) && !scan(body).1 {
        return Err(Reason::NonAscii);
    }
    Ok(Framed { body, checksum, checksum_ignored })
}

/// XOR of the bytes, and whether all are printable ASCII (0x20..=0x7E), in one pass.
fn scan(body: &[u8]) -> (u8, bool) {
    let mut x = 0u8;
    let mut ok = true;
    for &b in body {
        x ^= b;
        ok &= (0x20..=0x7e).contains(&b);
    }
    (x, ok)
}

fn hex(b: u8) -> Option<u8> {
    match b {
        b'0'..=b'9' => Some(b - b'0'),
        b'a'..=b'f' => Some(b - b'a' + 10),
        b'A'..=b'F' => Some(b - b'A' + 10),
        _ => None,
    }
}

/// The address of a sentence: its type (`GGA`, `PUBX,00`, `PGRME`) and talker (`GN`, or empty
/// for proprietary sentences).
#[derive(Debug, PartialEq, Eq)]
pub struct Address<'a> {
    pub talker: &'a str,
    pub kind: &'a str,
}

/// Splits the address off a framed body (printable ASCII).
pub fn address(body: &[u8]) -> Result<(Address<'_>, &str), Reason> {
    if !body.is_ascii() {
        return Err(Reason::NonAscii);
    }
    // SAFETY: ASCII is valid UTF-8 (checked just above; `frame` also guarantees it).
    let s = unsafe { std::str::from_utf8_unchecked(body) };
    let (addr, rest) = match memchr::memchr(b',', body) {
        Some(i) => (&s[..i], &s[i + 1..]),
        None => (s, ""),
    };
    if addr.len() < 3 || !addr.bytes().all(|b| b.is_ascii_uppercase() || b.is_ascii_digit()) {
        return Err(Reason::BadAddress);
    }
    if addr.starts_with('P') {
        if addr == "PUBX" {
            let id_end = memchr::memchr(b',', rest.as_bytes()).unwrap_or(rest.len());
            let kind_end = 5 + id_end; // "PUBX," + id
            let kind = &s[..kind_end.min(s.len())];
            let after = rest.get(id_end + 1..).unwrap_or("");
            return Ok((Address { talker: "", kind }, after));
        }
        return Ok((Address { talker: "", kind: addr }, rest));
    }
    let split = addr.len() - 3;
    Ok((Address { talker: &addr[..split], kind: &addr[split..] }, rest))
}

/// Milliseconds since midnight.
pub type TimeOfDayMs = u32;

/// A position as a receiver reported it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatLon {
    pub lat_deg: f64,
    pub lon_deg: f64,
}

/// The fields of the sentences used, parsed. `None` means the field was empty.
#[derive(Clone, Debug, PartialEq)]
pub enum Sentence {
    Gga { time: Option<TimeOfDayMs>, pos: Option<LatLon>, quality: u8, altitude_m: Option<f64>, separation_m: Option<f64>, sats_used: Option<u32>, hdop: Option<f64> },
    Rmc { time: Option<TimeOfDayMs>, valid: bool, pos: Option<LatLon>, speed_knots: Option<f64>, course_deg: Option<f64>, date: Option<Days>, mode: Option<FixKind> },
    Vtg { course_deg: Option<f64>, speed_mps: Option<f64>, mode: Option<FixKind> },
    /// `fix`: a mode other than all `N`; `mode`: the kind of its first letter that is not `N`.
    Gns { time: Option<TimeOfDayMs>, pos: Option<LatLon>, fix: bool, mode: Option<FixKind>, altitude_m: Option<f64>, separation_m: Option<f64> },
    Gll { time: Option<TimeOfDayMs>, pos: Option<LatLon>, valid: bool, mode: Option<FixKind> },
    Gst { time: Option<TimeOfDayMs>, sd_lat_m: Option<f64>, sd_lon_m: Option<f64>, sd_alt_m: Option<f64> },
    /// `used`: the PRNs of the satellites used (0 = empty slot); `system`: the NMEA 4.10
    /// system ID when present.
    Gsa { fix_type: Option<u8>, pdop: Option<f64>, hdop: Option<f64>, vdop: Option<f64>, used: [u16; 12], system: Option<u8> },
    /// Up to four satellites in view: PRN and C/N0 (dB-Hz; `None` when not tracked).
    Gsv { sats: [Option<(u16, Option<f64>)>; 4] },
    Zda { time: Option<TimeOfDayMs>, date: Option<Days> },
    /// `mode`: navStat `DR` is estimated, `D2`/`D3` differential, any other fix autonomous.
    Pubx00 { time: Option<TimeOfDayMs>, pos: Option<LatLon>, fix: bool, mode: Option<FixKind>, height_m: Option<f64>, sog_kmh: Option<f64>, cog_deg: Option<f64>, vvel_down_mps: Option<f64> },
}

/// Kinds of used sentences, for per-epoch duplicate detection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Gga = 0,
    Rmc,
    Vtg,
    Gns,
    Gll,
    Gst,
    Gsa,
    Zda,
    Pubx00,
    Gsv,
}

impl Kind {
    pub fn from_type(kind: &str) -> Option<Kind> {
        Some(match kind {
            "GGA" => Kind::Gga,
            "RMC" => Kind::Rmc,
            "VTG" => Kind::Vtg,
            "GNS" => Kind::Gns,
            "GLL" => Kind::Gll,
            "GST" => Kind::Gst,
            "GSA" => Kind::Gsa,
            "ZDA" => Kind::Zda,
            "PUBX,00" => Kind::Pubx00,
            "GSV" => Kind::Gsv,
            _ => return None,
        })
    }
}

impl Sentence {
    /// The UTC time of day this sentence carries, if any.
    pub fn time(&self) -> Option<TimeOfDayMs> {
        match *self {
            Sentence::Gga { time, .. }
            | Sentence::Rmc { time, .. }
            | Sentence::Gns { time, .. }
            | Sentence::Gll { time, .. }
            | Sentence::Gst { time, .. }
            | Sentence::Zda { time, .. }
            | Sentence::Pubx00 { time, .. } => time,
            Sentence::Vtg { .. } | Sentence::Gsa { .. } | Sentence::Gsv { .. } => None,
        }
    }
}

/// A field cursor over comma-separated fields.
struct Fields<'a> {
    rest: Option<&'a str>,
}

impl<'a> Fields<'a> {
    fn new(s: &'a str) -> Self {
        Fields { rest: Some(s) }
    }
    /// Next field, empty string when past the end. (A byte loop: `str::split(',')` was the
    /// largest item in the reading profile.)
    fn next(&mut self) -> &'a str {
        let Some(s) = self.rest else { return "" };
        match s.as_bytes().iter().position(|&b| b == b',') {
            Some(i) => {
                self.rest = Some(&s[i + 1..]);
                &s[..i]
            }
            None => {
                self.rest = None;
                s
            }
        }
    }
    fn skip(&mut self, n: usize) {
        for _ in 0..n {
            self.next();
        }
    }
}

/// Exact powers of ten for the fast decimal path.
const POW10: [f64; 20] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19];

/// Parses a plain decimal, `[+-]?(\d+\.?\d*|\.\d+)` (no exponent, no inf/NaN).
/// Clinger's fast path: when the digits (at most 19, so at most 19 decimals) fit in 2^53,
/// mantissa / 10^k is one correctly rounded IEEE division of two exact values, hence equal to
/// `str::parse`; otherwise `str::parse`.
pub(crate) fn parse_decimal(s: &str) -> Option<f64> {
    let b = s.as_bytes();
    let (neg, digits) = match b.first() {
        Some(b'-') => (true, &b[1..]),
        Some(b'+') => (false, &b[1..]),
        _ => (false, b),
    };
    // The integer part, then the fraction: one loop each, a digit check and a multiply-add per
    // byte (one loop with a state per byte was a tenth of reading a log).
    let dot = digits.iter().position(|&c| c == b'.').unwrap_or(digits.len());
    let (int, frac) = (&digits[..dot], digits.get(dot + 1..).unwrap_or(&[]));
    let n = int.len() + frac.len();
    if n == 0 {
        return None;
    }
    if n > 19 {
        return if int.iter().chain(frac).all(u8::is_ascii_digit) { s.parse().ok() } else { None };
    }
    let mut m: u64 = 0;
    for part in [int, frac] {
        for &c in part {
            let d = c.wrapping_sub(b'0');
            if d > 9 {
                return None;
            }
            m = m * 10 + u64::from(d);
        }
    }
    if m >= 1 << 53 {
        return s.parse().ok();
    }
    let v = m as f64 / POW10[frac.len()];
    Some(if neg { -v } else { v })
}

type R<T> = Result<T, Reason>;

fn opt_f64(s: &str) -> R<Option<f64>> {
    if s.is_empty() {
        return Ok(None);
    }
    parse_decimal(s).map(Some).ok_or(Reason::Malformed)
}

/// A number where one is wanted but a bad one is no reason to drop the sentence.
fn lenient_f64(s: &str) -> Option<f64> {
    opt_f64(s).ok().flatten()
}

fn opt_time(s: &str) -> R<Option<TimeOfDayMs>> {
    if s.is_empty() {
        return Ok(None);
    }
    let b = s.as_bytes();
    if b.len() < 6 || !b[..6].iter().all(u8::is_ascii_digit) {
        return Err(Reason::Malformed);
    }
    let d = |i: usize| (b[i] - b'0') as u32;
    let (h, m, sec) = (d(0) * 10 + d(1), d(2) * 10 + d(3), d(4) * 10 + d(5));
    if h > 23 || m > 59 || sec > 59 {
        return Err(Reason::Malformed);
    }
    let mut ms = 0u32;
    if b.len() > 6 {
        if b[6] != b'.' || !b[7..].iter().all(u8::is_ascii_digit) {
            return Err(Reason::Malformed);
        }
        // Milliseconds from the first three fraction digits (truncated, not rounded).
        for i in 0..3 {
            ms = ms * 10 + b.get(7 + i).map_or(0, |c| (c - b'0') as u32);
        }
    }
    Ok(Some((h * 3600 + m * 60 + sec) * 1000 + ms))
}

/// `ddmm.mmmm` or `dddmm.mmmm` with its hemisphere letter.
fn opt_angle(value: &str, hemi: &str, pos: char, neg: char, max_deg: f64) -> R<Option<f64>> {
    if value.is_empty() {
        return Ok(None);
    }
    // At least one degree digit and two minute digits before the point.
    let dot = memchr::memchr(b'.', value.as_bytes()).unwrap_or(value.len());
    if dot < 3 || !value[..dot].bytes().all(|b| b.is_ascii_digit()) || !value[dot..].bytes().skip(1).all(|b| b.is_ascii_digit()) {
        return Err(Reason::Malformed);
    }
    let (deg_s, min_s) = value.split_at(dot - 2);
    // Whole degrees, digits checked above: exact as an integer (parse_decimal gives the same).
    let deg = deg_s.bytes().fold(0.0, |v, b| v * 10.0 + f64::from(b - b'0'));
    let min = parse_decimal(min_s).ok_or(Reason::Malformed)?;
    if min >= 60.0 {
        return Err(Reason::Malformed);
    }
    let v = deg + min / 60.0;
    if v > max_deg {
        return Err(Reason::Malformed);
    }
    let sign = match hemi.chars().next() {
        Some(c) if c == pos && hemi.len() == 1 => 1.0,
        Some(c) if c == neg && hemi.len() == 1 => -1.0,
        _ => return Err(Reason::Malformed),
    };
    Ok(Some(sign * v))
}

fn opt_latlon(lat: &str, ns: &str, lon: &str, ew: &str) -> R<Option<LatLon>> {
    let lat = opt_angle(lat, ns, 'N', 'S', 90.0)?;
    let lon = opt_angle(lon, ew, 'E', 'W', 180.0)?;
    Ok(match (lat, lon) {
        (Some(lat_deg), Some(lon_deg)) => Some(LatLon { lat_deg, lon_deg }),
        _ => None,
    })
}

fn date(day: u32, month: u32, year: i32) -> R<Days> {
    match calendar::days_in_month(year, month) {
        Some(n) if year >= 1 && (1..=n).contains(&day) => Ok(calendar::days_from_civil(year, month, day)),
        _ => Err(Reason::Malformed),
    }
}

fn opt_ddmmyy(s: &str) -> R<Option<Days>> {
    if s.is_empty() {
        return Ok(None);
    }
    let b = s.as_bytes();
    if b.len() != 6 || !b.iter().all(u8::is_ascii_digit) {
        return Err(Reason::Malformed);
    }
    let d = |i: usize| (b[i] - b'0') as u32;
    let yy = (d(4) * 10 + d(5)) as i32;
    let year = if yy < 80 { 2000 + yy } else { 1900 + yy };
    date(d(0) * 10 + d(1), d(2) * 10 + d(3), year).map(Some)
}

/// A satellite number, 0 when empty or not a number.
fn lenient_prn(s: &str) -> u16 {
    opt_uint(s).ok().flatten().map_or(0, |v| v.min(u16::MAX as u32) as u16)
}

fn opt_uint(s: &str) -> R<Option<u32>> {
    opt_digits(s, 1, 9)
}

/// An unsigned integer of `min..=max` digits (`max` at most 9: it fits a u32).
fn opt_digits(s: &str, min: usize, max: usize) -> R<Option<u32>> {
    debug_assert!(max <= 9);
    if s.is_empty() {
        return Ok(None);
    }
    if s.len() < min || s.len() > max || !s.bytes().all(|b| b.is_ascii_digit()) {
        return Err(Reason::Malformed);
    }
    Ok(Some(s.bytes().fold(0, |v, b| v * 10 + u32::from(b - b'0'))))
}

/// Parses the fields after the address of a used sentence.
pub fn parse(kind: Kind, fields: &str) -> Result<Sentence, Reason> {
    let mut f = Fields::new(fields);
    Ok(match kind {
        Kind::Gga => {
            let time = opt_time(f.next())?;
            let (lat, ns, lon, ew) = (f.next(), f.next(), f.next(), f.next());
            let pos = opt_latlon(lat, ns, lon, ew)?;
            let quality = opt_uint(f.next())?.unwrap_or(0).min(255) as u8;
            let sats_used = opt_uint(f.next()).ok().flatten();
            let hdop = lenient_f64(f.next());
            let altitude_m = opt_f64(f.next())?;
            f.skip(1);
            let separation_m = opt_f64(f.next())?;
            Sentence::Gga { time, pos, quality, altitude_m, separation_m, sats_used, hdop }
        }
        Kind::Rmc => {
            let time = opt_time(f.next())?;
            let valid = f.next() == "A";
            let (lat, ns, lon, ew) = (f.next(), f.next(), f.next(), f.next());
            let pos = opt_latlon(lat, ns, lon, ew)?;
            let speed_knots = opt_f64(f.next())?;
            let course_deg = opt_f64(f.next())?;
            let date = opt_ddmmyy(f.next())?;
            f.skip(2);
            let mode = mode_of(f.next());
            Sentence::Rmc { time, valid, pos, speed_knots, course_deg, date, mode }
        }
        Kind::Vtg => {
            let v: Vec<&str> = (0..9).map(|_| f.next()).collect();
            // NMEA 2.x: course,T,course,M,knots,N,km/h,K[,mode]; NMEA 1.x: course true,
            // course magnetic, knots, km/h.
            let modern = v[1] == "T" || v[3] == "M" || v[5] == "N" || v[7] == "K";
            let (course, knots, kmh) = if modern { (v[0], v[4], v[6]) } else { (v[0], v[2], v[3]) };
            let course_deg = opt_f64(course)?;
            let knots = opt_f64(knots)?;
            let kmh = opt_f64(kmh)?;
            let speed_mps = kmh.map(|k| k / 3.6).or(knots.map(|k| k * KNOT_MPS));
            let mode = if modern { mode_of(v[8]) } else { None };
            Sentence::Vtg { course_deg, speed_mps, mode }
        }
        Kind::Gns => {
            let time = opt_time(f.next())?;
            let (lat, ns, lon, ew) = (f.next(), f.next(), f.next(), f.next());
            let pos = opt_latlon(lat, ns, lon, ew)?;
            let mode = f.next();
            let first = mode.bytes().find(|&c| c != b'N');
            let fix = first.is_some();
            let mode = first.map(|c| FixKind::from_mode(c).unwrap_or(FixKind::Other));
            f.skip(2);
            let altitude_m = opt_f64(f.next())?;
            let separation_m = opt_f64(f.next())?;
            Sentence::Gns { time, pos, fix, mode, altitude_m, separation_m }
        }
        Kind::Gll => {
            let (lat, ns, lon, ew) = (f.next(), f.next(), f.next(), f.next());
            let pos = opt_latlon(lat, ns, lon, ew)?;
            let time = opt_time(f.next())?;
            let valid = f.next() == "A";
            let mode = mode_of(f.next());
            Sentence::Gll { time, pos, valid, mode }
        }
        Kind::Gst => {
            let time = opt_time(f.next())?;
            f.skip(4);
            let sd_lat_m = lenient_f64(f.next());
            let sd_lon_m = lenient_f64(f.next());
            let sd_alt_m = lenient_f64(f.next());
            Sentence::Gst { time, sd_lat_m, sd_lon_m, sd_alt_m }
        }
        Kind::Gsa => {
            // Quality only: read what parses, never reject.
            f.skip(1);
            let fix_type = opt_uint(f.next()).ok().flatten().map(|v| v.min(255) as u8);
            let used = std::array::from_fn(|_| lenient_prn(f.next()));
            let pdop = lenient_f64(f.next());
            let hdop = lenient_f64(f.next());
            let vdop = lenient_f64(f.next());
            let system = opt_uint(f.next()).ok().flatten().filter(|v| (1..=15).contains(v)).map(|v| v as u8);
            Sentence::Gsa { fix_type, pdop, hdop, vdop, used, system }
        }
        Kind::Gsv => {
            // Quality only: read what parses, never reject. Total, number, satellites in
            // view; then (PRN, elevation, azimuth, C/N0) four times at most.
            f.skip(3);
            let sats = std::array::from_fn(|_| {
                let prn = lenient_prn(f.next());
                f.skip(2);
                let cn0 = lenient_f64(f.next()).filter(|c| *c > 0.0);
                (prn != 0).then_some((prn, cn0))
            });
            Sentence::Gsv { sats }
        }
        Kind::Zda => {
            let time = opt_time(f.next())?;
            let (d, m, y) = (opt_digits(f.next(), 1, 2)?, opt_digits(f.next(), 1, 2)?, opt_digits(f.next(), 4, 4)?);
            let date = match (d, m, y) {
                (Some(d), Some(m), Some(y)) => Some(date(d, m, y as i32)?),
                _ => None,
            };
            Sentence::Zda { time, date }
        }
        Kind::Pubx00 => {
            let time = opt_time(f.next())?;
            let (lat, ns, lon, ew) = (f.next(), f.next(), f.next(), f.next());
            let pos = opt_latlon(lat, ns, lon, ew)?;
            let height_m = opt_f64(f.next())?;
            let nav = f.next();
            let fix = !nav.is_empty() && nav != "NF";
            let mode = fix.then_some(match nav {
                "DR" => FixKind::Estimated,
                "D2" | "D3" => FixKind::Dgps,
                _ => FixKind::Gps,
            });
            f.skip(2);
            let sog_kmh = opt_f64(f.next())?;
            let cog_deg = opt_f64(f.next())?;
            let vvel_down_mps = opt_f64(f.next())?;
            Sentence::Pubx00 { time, pos, fix, mode, height_m, sog_kmh, cog_deg, vvel_down_mps }
        }
    })
}

/// The mode indicator (NMEA 2.3) of RMC, GLL and VTG: one letter, else `None` (not given, or
/// unknown: the status decides alone).
fn mode_of(field: &str) -> Option<FixKind> {
    match field.as_bytes() {
        [c] => FixKind::from_mode(*c),
        _ => None,
    }
}

/// One international knot in m/s.
pub const KNOT_MPS: f64 = 1852.0 / 3600.0;

/// The NMEA checksum (XOR of the bytes between `$` and `*`).
pub fn checksum_of(body: &[u8]) -> u8 {
    body.iter().fold(0u8, |x, b| x ^ b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(chunks: &[&[u8]]) -> Vec<(u64, Vec<u8>)> {
        let mut s = LineSplitter::new();
        let mut out = Vec::new();
        for c in chunks {
            s.feed(c, |n, l| out.push((n, l.to_vec())));
        }
        s.finish(|n, l| out.push((n, l.to_vec())));
        out
    }

    #[test]
    fn line_endings_and_numbers_like_an_editor() {
        let want = vec![(1, b"a".to_vec()), (2, b"b".to_vec()), (4, b"c".to_vec()), (5, b"d".to_vec())];
        assert_eq!(lines(&[b"a\r\nb\n\nc\rd"]), want);
        // Same bytes split at every position give the same lines.
        let all = b"a\r\nb\n\nc\rd";
        for cut in 0..all.len() {
            assert_eq!(lines(&[&all[..cut], &all[cut..]]), want, "cut at {cut}");
        }
    }

    #[test]
    fn overlong_lines_are_cut_but_flagged() {
        let long = vec![b'x'; 5000];
        let out = lines(&[&long[..2000], &long[2000..], b"\n$GPGGA"]);
        assert_eq!(out.len(), 2);
        assert_eq!(out[0].1.len(), MAX_LINE + 1);
        assert_eq!(frame(&out[0].1, ChecksumPolicy::Verify), Err(Reason::Overlong));
        assert_eq!(out[1], (2, b"$GPGGA".to_vec()));
    }

    #[test]
    fn framing_prefixes_doubling_and_checksums() {
        let gga = b"$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";
        let f = frame(gga, ChecksumPolicy::Verify).unwrap();
        assert_eq!(f.checksum, Checksum::Valid);
        assert!(f.body.starts_with(b"GPGGA,"));
        let prefixed = b"2017-05-25T15:04:20.081 -->> $GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";
        assert_eq!(frame(prefixed, ChecksumPolicy::Verify).unwrap().body, f.body);
        let logger = b"NMEA,$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47,1496123456789";
        assert_eq!(frame(logger, ChecksumPolicy::Verify).unwrap().body, f.body);
        let doubled = b"$$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";
        assert_eq!(frame(doubled, ChecksumPolicy::Verify).unwrap().body, f.body);
        let bad = b"$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48";
        assert_eq!(frame(bad, ChecksumPolicy::Verify), Err(Reason::BadChecksum));
        assert!(frame(bad, ChecksumPolicy::Ignore).unwrap().checksum_ignored);
        let lower = b"$GPRMC,,V,,,,,,,,,,N*53";
        assert_eq!(frame(lower, ChecksumPolicy::Verify).unwrap().checksum, Checksum::Valid);
        let missing = b"$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,, ";
        assert_eq!(frame(missing, ChecksumPolicy::Verify).unwrap().checksum, Checksum::Missing);
        assert_eq!(frame(b"# comment $GPGGA", ChecksumPolicy::Verify), Err(Reason::Comment));
        assert_eq!(frame(b"\xb5b\x01\x07garbage", ChecksumPolicy::Verify), Err(Reason::NoSentence));
        assert_eq!(frame(b"$GPGGA*zz", ChecksumPolicy::Verify), Err(Reason::BadChecksum));
        assert_eq!(frame(b"$GPGGA*4", ChecksumPolicy::Verify), Err(Reason::BadChecksum));
        assert_eq!(frame(b"$GP\xffGGA", ChecksumPolicy::Verify), Err(Reason::NonAscii));
    }

    #[test]
    fn addresses() {
        assert_eq!(address(b"GNGGA,1").unwrap().0, Address { talker: "GN", kind: "GGA" });
        assert_eq!(address(b"PUBX,00,1,2").unwrap(), (Address { talker: "", kind: "PUBX,00" }, "1,2"));
        assert_eq!(address(b"PGRME,1").unwrap().0, Address { talker: "", kind: "PGRME" });
        assert_eq!(address(b"GPGSV").unwrap().0.kind, "GSV");
        assert_eq!(address(b",1,2"), Err(Reason::BadAddress));
        // Only upper-case letters and digits (proprietary addresses too): junk out of binary
        // lines and /bin/ls is no sentence of an unused type.
        for junk in [&b"@A?NX,1"[..], b"ErfY&6X!", b"L9", b"PGRMe,1", b"GP GGA,1"] {
            assert_eq!(address(junk), Err(Reason::BadAddress), "{}", String::from_utf8_lossy(junk));
        }
        assert_eq!(address(b"PMTK001,1").unwrap().0.kind, "PMTK001");
    }

    #[test]
    fn gga_fields() {
        let s = parse(Kind::Gga, "123519.25,4807.038,N,01131.000,W,1,08,0.9,545.4,M,46.9,M,,").unwrap();
        let Sentence::Gga { time, pos, quality, altitude_m, separation_m, sats_used, hdop } = s else { panic!() };
        assert_eq!((sats_used, hdop), (Some(8), Some(0.9)));
        assert_eq!(time, Some(((12 * 3600 + 35 * 60 + 19) * 1000) + 250));
        let p = pos.unwrap();
        assert!((p.lat_deg - (48.0 + 7.038 / 60.0)).abs() < 1e-15);
        assert!((p.lon_deg + (11.0 + 31.0 / 60.0)).abs() < 1e-15);
        assert_eq!((quality, altitude_m, separation_m), (1, Some(545.4), Some(46.9)));
        assert_eq!(parse(Kind::Gga, "123519,48x7.038,N,01131.000,E,1"), Err(Reason::Malformed));
        assert_eq!(parse(Kind::Gga, "253519,4807.038,N,01131.000,E,1"), Err(Reason::Malformed));
        assert_eq!(parse(Kind::Gga, "123519,4807.038,X,01131.000,E,1"), Err(Reason::Malformed));
        assert_eq!(parse(Kind::Gga, "123519,4867.038,N,01131.000,E,1"), Err(Reason::Malformed));
        let empty = parse(Kind::Gga, ",,,,,0,00,99.99,,,,,,").unwrap();
        assert_eq!(empty, Sentence::Gga { time: None, pos: None, quality: 0, altitude_m: None, separation_m: None, sats_used: Some(0), hdop: Some(99.99) });
    }

    #[test]
    fn rmc_vtg_zda_pubx_fields() {
        let s = parse(Kind::Rmc, "225446,A,4916.45,N,12311.12,W,000.5,054.7,191194,020.3,E").unwrap();
        let Sentence::Rmc { valid, speed_knots, course_deg, date, mode, .. } = s else { panic!() };
        assert!(valid);
        assert_eq!(mode, None);
        let Sentence::Rmc { mode, .. } = parse(Kind::Rmc, "125106,V,3854.5087,N,07726.4523,W,0.0,0.0,241011,10.5,W,S").unwrap() else { panic!() };
        assert_eq!(mode, Some(FixKind::Simulator));
        let Sentence::Gll { mode, .. } = parse(Kind::Gll, "3854.5087,N,07726.4523,W,125106,A,M").unwrap() else { panic!() };
        assert_eq!(mode, Some(FixKind::Manual));
        let Sentence::Gns { fix, mode, .. } = parse(Kind::Gns, "112257.00,3844.24011,N,00908.43828,W,NRN,10,1.2,60.0,50.0,,").unwrap() else { panic!() };
        assert_eq!((fix, mode), (true, Some(FixKind::RtkFixed)));
        assert_eq!((speed_knots, course_deg), (Some(0.5), Some(54.7)));
        assert_eq!(date, Some(calendar::days_from_civil(1994, 11, 19)));
        let Sentence::Vtg { course_deg, speed_mps, mode } = parse(Kind::Vtg, "054.7,T,034.4,M,005.5,N,010.2,K,A").unwrap() else { panic!() };
        assert_eq!((course_deg, mode), (Some(54.7), Some(FixKind::Gps)));
        assert!((speed_mps.unwrap() - 10.2 / 3.6).abs() < 1e-15);
        let Sentence::Vtg { speed_mps, .. } = parse(Kind::Vtg, "054.7,034.4,005.5,010.2").unwrap() else { panic!() };
        assert!((speed_mps.unwrap() - 10.2 / 3.6).abs() < 1e-15);
        let Sentence::Zda { date, .. } = parse(Kind::Zda, "213712.000,12,02,2026,,").unwrap() else { panic!() };
        assert_eq!(date, Some(calendar::days_from_civil(2026, 2, 12)));
        let p = parse(Kind::Pubx00, "081350.00,4717.113210,N,00833.915187,E,546.589,G3,2.1,2.0,0.007,77.52,0.007,,0.92,1.19,0.77,9,0,0").unwrap();
        let Sentence::Pubx00 { fix, height_m, sog_kmh, vvel_down_mps, .. } = p else { panic!() };
        assert!(fix);
        assert_eq!((height_m, sog_kmh, vvel_down_mps), (Some(546.589), Some(0.007), Some(0.007)));
    }

    #[test]
    fn gsa_gsv_fields() {
        // NMEA 4.10 GSA with its system ID; a GSV of three satellites, one not tracked.
        let Sentence::Gsa { used, system, pdop, hdop, vdop, .. } = parse(Kind::Gsa, "A,3,05,13,,,,,,,,,,,1.6,0.9,1.3,1").unwrap() else { panic!() };
        assert_eq!((&used[..3], system, pdop, hdop, vdop), (&[5, 13, 0][..], Some(1), Some(1.6), Some(0.9), Some(1.3)));
        let Sentence::Gsv { sats } = parse(Kind::Gsv, "2,1,07,05,40,083,46,13,12,200,,21,07,310,38").unwrap() else { panic!() };
        assert_eq!(sats, [Some((5, Some(46.0))), Some((13, None)), Some((21, Some(38.0))), None]);
        // Junk fields are no reason to drop a quality sentence.
        assert!(parse(Kind::Gsv, "x,y,z,ab,,,zz").is_ok());
    }

    #[test]
    fn fast_decimals_equal_std_parse() {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let digits = (x % 1_000_000_000_000_000) as u64;
            let point = (x >> 60) as usize % 17;
            let mut s = digits.to_string();
            if point < s.len() {
                s.insert(s.len() - point, '.');
            }
            if x & 1 == 1 {
                s.insert(0, '-');
            }
            assert_eq!(parse_decimal(&s).unwrap().to_bits(), s.parse::<f64>().unwrap().to_bits(), "{s}");
        }
        for s in ["0", "0.", ".5", "00012.500", "12345678901234567890.5", "1.00000000000000000000000001"] {
            assert_eq!(parse_decimal(s), Some(s.parse::<f64>().unwrap()), "{s}");
        }
        for s in ["", ".", "+", "1e5", "inf", "NaN", "1.2.3", "1,2", " 1"] {
            assert_eq!(parse_decimal(s), None, "{s}");
        }
    }
}
