//! The text formats of a truth: RTKLIB `.pos` and the plain CSV.

use crate::calendar::{self, DAY_MS};
use crate::codes::{FixKind, Note, Reason};
use crate::epochs::{HeightKind, Tally};
use crate::geodesy::{self, Geodetic};
use crate::nmea::{LineSplitter, MAX_LINE};

use super::{tally, TimeSystem, Truth, TruthEpoch, TruthFormat};

/// GPS time minus UTC, in whole seconds, from the UTC date given on (IERS Bulletin C, the leap
/// seconds since GPS time began at 1980-01-06 00:00 UTC with a difference of 0; the last one
/// inserted at the end of 2016-12-31, none announced since, Bulletin C 70 of July 2025).
const GPS_MINUS_UTC: [(i32, u32, u32, i64); 18] = [
    (1981, 7, 1, 1),
    (1982, 7, 1, 2),
    (1983, 7, 1, 3),
    (1985, 7, 1, 4),
    (1988, 1, 1, 5),
    (1990, 1, 1, 6),
    (1991, 1, 1, 7),
    (1992, 7, 1, 8),
    (1993, 7, 1, 9),
    (1994, 7, 1, 10),
    (1996, 1, 1, 11),
    (1997, 7, 1, 12),
    (1999, 1, 1, 13),
    (2006, 1, 1, 14),
    (2009, 1, 1, 15),
    (2012, 7, 1, 16),
    (2015, 7, 1, 17),
    (2017, 1, 1, 18),
];

/// GPS − UTC, s, at a GPS time (ms since 1970 on the GPS time scale).
pub fn gps_minus_utc_s(gps_ms: i64) -> i64 {
    GPS_MINUS_UTC
        .iter()
        .rev()
        .find(|(y, m, d, leap)| gps_ms >= calendar::days_from_civil(*y, *m, *d) as i64 * DAY_MS + leap * 1000)
        .map_or(0, |e| e.3)
}

/// Start of GPS time, 1980-01-06, in days since 1970.
const GPS_EPOCH_DAYS: i64 = 3657;

/// What the columns of a `.pos` hold, from its column header (`%  GPST  latitude(deg) …`).
#[derive(Clone, Copy, Debug)]
struct PosColumns {
    system: TimeSystem,
    /// Seconds added to a time of the file's system to give UTC, where it is not GPST (JST is
    /// UTC + 9 h).
    utc_offset_ms: i64,
    ecef: bool,
    /// Field indices after the two time fields.
    pos: [usize; 3],
    q: Option<usize>,
    sd: Option<SdColumns>,
}

/// Where a `.pos` file's σ are: sdn, sde, sdu (lat/lon/height output), or the ECEF covariance
/// sdx, sdy, sdz, sdxy, sdyz, sdzx (x/y/z output; the off-diagonal ones RTKLIB's signed square
/// roots, sdxy = sign(c_xy)·√|c_xy|), rotated into North/East/Up at the epoch's position.
#[derive(Clone, Copy, Debug)]
enum SdColumns {
    Neu([usize; 3]),
    Ecef([usize; 6]),
}

impl SdColumns {
    fn indices(&self) -> &[usize] {
        match self {
            SdColumns::Neu(i) => i,
            SdColumns::Ecef(i) => i,
        }
    }
}

/// σ north, east, up (m) of an ECEF covariance given as RTKLIB's sdx, sdy, sdz, sdxy, sdyz,
/// sdzx at `g`: the diagonal of R C Rᵀ, R the rows north, east, up in ECEF.
fn sd_neu_of_ecef(sd: [f64; 6], g: Geodetic) -> [f64; 3] {
    let signed = |s: f64| s * s.abs();
    let [sx, sy, sz, sxy, syz, szx] = sd;
    let c = [[sx * sx, signed(sxy), signed(szx)], [signed(sxy), sy * sy, signed(syz)], [signed(szx), signed(syz), sz * sz]];
    let f = geodesy::LocalFrame::new(g);
    let rows = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].map(|u| f.delta_of_neu(u));
    rows.map(|r| (0..3).map(|i| (0..3).map(|j| r[i] * c[i][j] * r[j]).sum::<f64>()).sum::<f64>().max(0.0).sqrt())
}

impl Default for PosColumns {
    /// RTKLIB's default output: GPST, latitude, longitude, height, Q, ns, sdn, sde, sdu.
    fn default() -> Self {
        PosColumns { system: TimeSystem::Gpst, utc_offset_ms: 0, ecef: false, pos: [0, 1, 2], q: Some(3), sd: Some(SdColumns::Neu([5, 6, 7])) }
    }
}

fn pos_columns(header: &str) -> Option<PosColumns> {
    let mut words = header.split_whitespace();
    let (system, utc_offset_ms) = match words.next()? {
        "GPST" => (TimeSystem::Gpst, 0),
        "UTC" => (TimeSystem::Utc, 0),
        "JST" => (TimeSystem::Utc, -9 * 3600 * 1000),
        _ => return None,
    };
    let names: Vec<&str> = words.collect();
    let at = |prefix: &str| names.iter().position(|n| n.starts_with(prefix));
    let (pos, ecef) = match (at("latitude"), at("longitude"), at("height"), at("x-ecef"), at("y-ecef"), at("z-ecef")) {
        (Some(a), Some(b), Some(c), ..) => ([a, b, c], false),
        (.., Some(a), Some(b), Some(c)) => ([a, b, c], true),
        _ => return None,
    };
    let sd = if ecef {
        ["sdx(", "sdy(", "sdz(", "sdxy(", "sdyz(", "sdzx("].map(at).into_iter().collect::<Option<Vec<usize>>>().map(|i| SdColumns::Ecef([i[0], i[1], i[2], i[3], i[4], i[5]]))
    } else {
        ["sdn(", "sde(", "sdu("].map(at).into_iter().collect::<Option<Vec<usize>>>().map(|i| SdColumns::Neu([i[0], i[1], i[2]]))
    };
    Some(PosColumns { system, utc_offset_ms, ecef, pos, q: names.iter().position(|n| *n == "Q"), sd })
}

/// RTKLIB's Q: 1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP.
fn q_kind(q: u8) -> Option<FixKind> {
    Some(match q {
        1 => FixKind::RtkFixed,
        2 => FixKind::RtkFloat,
        3 | 4 => FixKind::Dgps,
        5 => FixKind::Gps,
        6 => FixKind::Other,
        _ => return None,
    })
}

/// Where the CSV's columns are.
#[derive(Clone, Copy, Debug)]
struct CsvColumns {
    t: usize,
    pos: [usize; 3],
}

fn csv_columns(header: &str) -> Option<CsvColumns> {
    let names: Vec<String> = header.split(',').map(|n| n.trim().trim_start_matches('\u{feff}').to_ascii_lowercase()).collect();
    let at = |n: &str| names.iter().position(|x| x == n);
    Some(CsvColumns { t: at("t_utc")?, pos: [at("lat_deg")?, at("lon_deg")?, at("height_m")?] })
}

enum Layout {
    Pos(Option<PosColumns>),
    Csv(Option<CsvColumns>),
}

/// The line reader of the text formats.
pub(super) struct TextReader {
    format: TruthFormat,
    split: LineSplitter,
    layout: Layout,
    bytes: u64,
    lines: u64,
    reasons: Vec<(Reason, Tally)>,
    notes: Vec<(Note, Tally)>,
    epochs: Vec<TruthEpoch>,
}

impl TextReader {
    pub(super) fn new(format: TruthFormat) -> Self {
        let layout = if format == TruthFormat::Csv { Layout::Csv(None) } else { Layout::Pos(None) };
        TextReader { format, split: LineSplitter::new(), layout, bytes: 0, lines: 0, reasons: Vec::new(), notes: Vec::new(), epochs: Vec::new() }
    }

    pub(super) fn feed(&mut self, chunk: &[u8]) {
        self.bytes += chunk.len() as u64;
        let mut split = std::mem::replace(&mut self.split, LineSplitter::new());
        split.feed(chunk, |n, l| self.line(n, l));
        self.split = split;
    }

    pub(super) fn finish(mut self) -> Truth {
        let mut split = std::mem::replace(&mut self.split, LineSplitter::new());
        split.finish(|n, l| self.line(n, l));
        if self.lines == 0 {
            tally(&mut self.notes, Note::EmptyInput, 0, String::new);
        }
        let time_system = match self.layout {
            Layout::Pos(c) => Some(c.unwrap_or_default().system),
            Layout::Csv(_) => None,
        };
        let mut t = Truth {
            format: self.format,
            bytes: self.bytes,
            lines: self.lines,
            epochs: self.epochs,
            date_known: true,
            time_system,
            height_kind: Some(HeightKind::Ellipsoidal),
            reasons: self.reasons,
            notes: self.notes,
        };
        super::in_time_order(&mut t);
        t
    }

    fn reject(&mut self, r: Reason, n: u64, line: &[u8]) {
        match self.reasons.iter_mut().find(|(k, _)| *k == r) {
            Some((_, t)) => t.add(n, line),
            None => {
                let mut t = Tally::default();
                t.add(n, line);
                self.reasons.push((r, t));
            }
        }
    }

    fn line(&mut self, n: u64, raw: &[u8]) {
        self.lines += 1;
        if raw.len() > MAX_LINE {
            return self.reject(Reason::Overlong, n, raw);
        }
        let Ok(text) = std::str::from_utf8(raw) else { return self.reject(Reason::NonAscii, n, raw) };
        let t = text.trim();
        if t.is_empty() {
            self.lines -= 1;
            return;
        }
        let epoch = match &mut self.layout {
            Layout::Pos(cols) => {
                if let Some(h) = t.strip_prefix('%') {
                    if let Some(c) = pos_columns(h) {
                        *cols = Some(c);
                    }
                    return self.reject(Reason::TruthHeader, n, raw);
                }
                pos_line(t, cols.unwrap_or_default())
            }
            Layout::Csv(cols) => {
                if t.starts_with('#') {
                    return self.reject(Reason::TruthHeader, n, raw);
                }
                match cols {
                    None => {
                        *cols = csv_columns(t);
                        let r = if cols.is_some() { Reason::TruthHeader } else { Reason::TruthBadColumns };
                        return self.reject(r, n, raw);
                    }
                    Some(c) => csv_line(t, *c),
                }
            }
        };
        match epoch {
            Ok((t_ms, geodetic, sd_neu_m, fix_kind, gpst)) => {
                let t_ms = if gpst {
                    let leap = gps_minus_utc_s(t_ms);
                    tally(&mut self.notes, Note::TruthGpstToUtc, n, || format!("line {n}: GPST − UTC = {leap} s"));
                    t_ms - leap * 1000
                } else {
                    t_ms
                };
                self.epochs.push(TruthEpoch { line: n, t_ms, geodetic, ecef: geodesy::to_ecef(geodetic), vel_ne_mps: None, sd_neu_m, fix_kind });
            }
            Err(r) => self.reject(r, n, raw),
        }
    }
}

/// A line's time (ms since 1970 in its system), position, σ, kind, and whether the time is GPST.
type Parsed = Result<(i64, Geodetic, Option<[f64; 3]>, Option<FixKind>, bool), Reason>;

fn number(s: &str) -> Option<f64> {
    // The log reader's exact decimal path first (equal to `str::parse`, which was per line the
    // slowest step of reading a `.pos`), `str::parse` for the rest (exponents).
    let s = s.trim();
    crate::nmea::parse_decimal(s).or_else(|| s.parse::<f64>().ok()).filter(|v| v.is_finite())
}

fn geodetic(lat_deg: f64, lon_deg: f64, height_m: f64) -> Result<Geodetic, Reason> {
    let lon_deg = if lon_deg > 180.0 { lon_deg - 360.0 } else { lon_deg };
    if lat_deg.abs() > 90.0 || lon_deg.abs() > 180.0 || height_m.abs() > 1e7 {
        return Err(Reason::TruthBadPosition);
    }
    Ok(Geodetic { lat_deg, lon_deg, height_m })
}

/// `YYYY/MM/DD HH:MM:SS.SSS` or `WEEK TOW` to milliseconds since 1970.
fn pos_time(a: &str, b: &str) -> Option<i64> {
    if a.contains('/') {
        let (_, s) = calendar::civil_seconds(a.split(['/', '-']), b.trim_end_matches('Z')).ok()?;
        return Some((s * 1000.0).round() as i64);
    }
    let week: i64 = a.parse().ok()?;
    let tow = number(b).filter(|t| (0.0..604_800.0).contains(t))?;
    Some(GPS_EPOCH_DAYS * DAY_MS + week * 7 * DAY_MS + (tow * 1000.0).round() as i64)
}

fn pos_line(t: &str, c: PosColumns) -> Parsed {
    let f: Vec<&str> = t.split_whitespace().collect();
    let need = 2 + c.pos.iter().chain(c.q.iter()).chain(c.sd.iter().flat_map(|s| s.indices())).max().copied().unwrap_or(0) + 1;
    if f.len() < 2 + c.pos.iter().max().unwrap() + 1 {
        return Err(Reason::TruthBadColumns);
    }
    let t_ms = pos_time(f[0], f[1]).ok_or(Reason::TruthBadTime)? - c.utc_offset_ms;
    let x = c.pos.map(|i| number(f[2 + i]));
    let [Some(x0), Some(x1), Some(x2)] = x else { return Err(Reason::TruthBadPosition) };
    let g = if c.ecef {
        let r = (x0 * x0 + x1 * x1 + x2 * x2).sqrt();
        if !(6.0e6..7.0e6).contains(&r) {
            return Err(Reason::TruthBadPosition);
        }
        geodesy::from_ecef([x0, x1, x2])
    } else {
        geodetic(x0, x1, x2)?
    };
    let field = |i: usize| f.get(2 + i).copied();
    let q = c.q.and_then(field).and_then(|q| q.parse::<u8>().ok()).and_then(q_kind);
    let value = |i: usize| field(i).and_then(number).unwrap_or(f64::NAN);
    let sd = match c.sd.filter(|_| f.len() >= need) {
        Some(SdColumns::Neu(i)) => Some(i.map(value)),
        Some(SdColumns::Ecef(i)) => Some(sd_neu_of_ecef(i.map(value), g)),
        None => None,
    }
    .filter(|s| s.iter().all(|v| v.is_finite()));
    Ok((t_ms, g, sd, q, c.system == TimeSystem::Gpst))
}

fn csv_line(t: &str, c: CsvColumns) -> Parsed {
    let f: Vec<&str> = t.split(',').map(str::trim).collect();
    if f.len() <= *c.pos.iter().chain([&c.t]).max().unwrap() {
        return Err(Reason::TruthBadColumns);
    }
    let (_, s) = calendar::parse_utc(f[c.t]).map_err(|_| Reason::TruthBadTime)?;
    let [Some(lat), Some(lon), Some(h)] = c.pos.map(|i| number(f[i])) else { return Err(Reason::TruthBadPosition) };
    Ok(((s * 1000.0).round() as i64, geodetic(lat, lon, h)?, None, None, false))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leap_seconds_of_the_date() {
        let at = |y, m, d| calendar::days_from_civil(y, m, d) as i64 * DAY_MS;
        assert_eq!(gps_minus_utc_s(at(1980, 1, 6)), 0);
        assert_eq!(gps_minus_utc_s(at(2020, 2, 7)), 18);
        assert_eq!(gps_minus_utc_s(at(2016, 12, 31) + DAY_MS - 1000 + 17_000), 17);
        assert_eq!(gps_minus_utc_s(at(2017, 1, 1) + 18_000), 18);
        assert_eq!(gps_minus_utc_s(at(2012, 3, 1)), 15);
    }

    #[test]
    fn ecef_covariance_rotated_into_neu() {
        // A hand-made ECEF covariance (sdxy < 0: a negative covariance), positive definite; the
        // σ north, east, up from numpy: R C Rᵀ with R the rows −sinφcosλ … at the point,
        // sqrt(diag) printed by numpy .tolist().
        let g = Geodetic { lat_deg: 37.4263978, lon_deg: -122.0936433, height_m: -25.8 };
        let sd = sd_neu_of_ecef([0.012, 0.025, 0.018, -0.011, 0.014, 0.006], g);
        let want = [0.022880850269683315, 0.019715622261651876, 0.013444736136205499];
        for i in 0..3 {
            assert!((sd[i] - want[i]).abs() < 1e-12, "{sd:?} vs {want:?}");
        }
    }

    #[test]
    fn gps_week_and_seconds() {
        // GPS week 2091, day 5 (Friday 2020-02-07), 02:14:35 GPST.
        let t = pos_time("2091", &format!("{}", 5.0 * 86400.0 + 2.0 * 3600.0 + 14.0 * 60.0 + 35.0)).unwrap();
        assert_eq!(t, calendar::days_from_civil(2020, 2, 7) as i64 * DAY_MS + (2 * 3600 + 14 * 60 + 35) * 1000);
    }
}
