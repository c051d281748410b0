//! North/East/Up error series of a read log, and their statistics.
//!
//! [`Series`] is columnar (one `Vec<f64>` per quantity, `NaN` where an epoch lacks it), one entry
//! per fixed epoch. [`Summary`] is what `gpsnoise summary --json` prints and what the wasm
//! `summarize` returns; its field names carry units (`_m`, `_mps`, `_s`, `_hz`).

use std::collections::BTreeMap;

use serde::Serialize;

use crate::{calendar, quality};
use crate::codes::{FixKind, Note, Reason};
use crate::epochs::{Example, HeightKind, Log, Tally, Window};
use crate::geodesy::{self, Ecef, Geodetic, LocalFrame};

/// How the reference point was chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceKind {
    /// Geodetic point of the mean ECEF position of the fixed epochs with a height.
    Mean,
    /// No epoch had a height: mean of the horizontal positions, at height 0.
    MeanHorizontal,
    /// Given by the user.
    User,
    /// The errors are against a truth (`truth::summarize`); the point is the mean of the
    /// truth's positions at the matched epochs.
    Truth,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Reference {
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub height_m: f64,
    pub kind: ReferenceKind,
    /// What the reference's and the up axis' heights are measured from (a user's reference is
    /// ellipsoidal; `null` for `mean_horizontal`).
    pub height_kind: Option<HeightKind>,
}

/// Per-epoch errors of the fixed epochs, columnar.
#[derive(Clone, Debug, Default)]
pub struct Series {
    /// Seconds since the first epoch of the log.
    pub t_s: Vec<f64>,
    pub north_m: Vec<f64>,
    pub east_m: Vec<f64>,
    /// `NaN` for epochs without height.
    pub up_m: Vec<f64>,
    pub vel_north_mps: Vec<f64>,
    pub vel_east_mps: Vec<f64>,
    pub vel_up_mps: Vec<f64>,
    /// Ground speed (also where no course gives north/east components).
    pub speed_mps: Vec<f64>,
}

/// Chooses the reference and computes the series.
pub fn neu_series(log: &Log, user: Option<Geodetic>) -> (Option<Reference>, Series) {
    let fixed = || log.epochs.iter().filter_map(|e| e.pos.map(|(p, _)| (e, p)));
    // ECEF of every fixed epoch, computed once (at the reference height where an epoch has no
    // height, which needs the reference first: those are filled in below).
    let mut ecef: Vec<Ecef> = fixed()
        .map(|(e, p)| geodesy::to_ecef(Geodetic { lat_deg: p.lat_deg, lon_deg: p.lon_deg, height_m: if e.height_m.is_nan() { 0.0 } else { e.height_m } }))
        .collect();
    let mean = |with_height: bool| {
        let mut sum = [0.0; 3];
        let mut n = 0usize;
        for ((e, _), x) in fixed().zip(&ecef) {
            if with_height && e.height_m.is_nan() {
                continue;
            }
            for i in 0..3 {
                sum[i] += x[i];
            }
            n += 1;
        }
        (n > 0).then(|| geodesy::from_ecef(sum.map(|s| s / n as f64)))
    };
    let reference = match user {
        Some(g) => Some(Reference { lat_deg: g.lat_deg, lon_deg: g.lon_deg, height_m: g.height_m, kind: ReferenceKind::User, height_kind: Some(HeightKind::Ellipsoidal) }),
        None => match mean(true) {
            Some(g) => Some(Reference { lat_deg: g.lat_deg, lon_deg: g.lon_deg, height_m: g.height_m, kind: ReferenceKind::Mean, height_kind: log.height_kind }),
            None => mean(false).map(|g| Reference { lat_deg: g.lat_deg, lon_deg: g.lon_deg, height_m: 0.0, kind: ReferenceKind::MeanHorizontal, height_kind: None }),
        },
    };
    let mut s = Series::default();
    let Some(r) = reference else { return (None, s) };
    let frame = LocalFrame::new(Geodetic { lat_deg: r.lat_deg, lon_deg: r.lon_deg, height_m: r.height_m });
    let t0_ms = log.epochs.first().map_or(0, |e| e.t_ms);
    let n = ecef.len();
    for v in [&mut s.t_s, &mut s.north_m, &mut s.east_m, &mut s.up_m, &mut s.vel_north_mps, &mut s.vel_east_mps, &mut s.vel_up_mps, &mut s.speed_mps] {
        v.reserve_exact(n);
    }
    for ((e, p), x) in fixed().zip(ecef.iter_mut()) {
        if e.height_m.is_nan() && r.height_m != 0.0 {
            *x = geodesy::to_ecef(Geodetic { lat_deg: p.lat_deg, lon_deg: p.lon_deg, height_m: r.height_m });
        }
        let neu = frame.neu_of_ecef(*x);
        s.t_s.push((e.t_ms - t0_ms) as f64 / 1000.0);
        s.north_m.push(neu[0]);
        s.east_m.push(neu[1]);
        s.up_m.push(if e.height_m.is_nan() { f64::NAN } else { neu[2] });
        let v = e.vel_ne.map_or([f64::NAN; 2], |(v, _)| v);
        s.vel_north_mps.push(v[0]);
        s.vel_east_mps.push(v[1]);
        s.vel_up_mps.push(e.vel_up_mps);
        s.speed_mps.push(e.speed_mps);
    }
    (Some(r), s)
}

/// Mean, standard deviation (n − 1) and RMS of one axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AxisStats {
    pub mean_m: f64,
    pub std_m: Option<f64>,
    pub rms_m: f64,
    pub n: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct VelStats {
    pub mean_mps: f64,
    pub std_mps: Option<f64>,
    pub rms_mps: f64,
    pub n: usize,
}

/// Mean, sample standard deviation, RMS of the finite values; `None` if there are none.
pub fn moments(x: &[f64]) -> Option<(f64, Option<f64>, f64, usize)> {
    let (mut n, mut sum, mut sq) = (0usize, 0.0, 0.0);
    for &v in x.iter().filter(|v| v.is_finite()) {
        n += 1;
        sum += v;
        sq += v * v;
    }
    if n == 0 {
        return None;
    }
    let mean = sum / n as f64;
    // Second pass for the variance: stable when the mean is large against the spread.
    let ss: f64 = x.iter().filter(|v| v.is_finite()).map(|v| (v - mean) * (v - mean)).sum();
    let std = (n > 1).then(|| (ss / (n - 1) as f64).sqrt());
    Some((mean, std, (sq / n as f64).sqrt(), n))
}

/// Percentile with linear interpolation between order statistics (numpy's default, "type 7"),
/// by selection (O(n); reorders `x`). `x` must be non-empty and free of NaN.
pub fn percentile(x: &mut [f64], q: f64) -> f64 {
    let h = (x.len() - 1) as f64 * q / 100.0;
    let lo = h.floor() as usize;
    let (_, &mut a, right) = x.select_nth_unstable_by(lo, f64::total_cmp);
    let b = right.iter().copied().min_by(f64::total_cmp).unwrap_or(a);
    a + (h - lo as f64) * (b - a)
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PositionStats {
    pub north: AxisStats,
    pub east: AxisStats,
    pub up: Option<AxisStats>,
    /// Median horizontal radial error, m (empirical).
    pub cep50_m: f64,
    /// 95th percentile of the horizontal radial error, m (empirical).
    pub cep95_m: f64,
    /// Twice the RMS horizontal radial error, m.
    pub drms2_m: f64,
    /// 95th percentile of |up|, m.
    pub vertical95_m: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VelocityStats {
    pub north: Option<VelStats>,
    pub east: Option<VelStats>,
    pub up: Option<VelStats>,
    /// Ground speed, m/s (`speed_mps`), over the fixed epochs that give one.
    pub speed: Option<VelStats>,
}

pub fn position_stats(s: &Series) -> Option<PositionStats> {
    let axis = |x: &[f64]| moments(x).map(|(mean_m, std_m, rms_m, n)| AxisStats { mean_m, std_m, rms_m, n });
    let north = axis(&s.north_m)?;
    let east = axis(&s.east_m)?;
    let mut r: Vec<f64> = s.north_m.iter().zip(&s.east_m).map(|(n, e)| n.hypot(*e)).collect();
    let drms2_m = 2.0 * (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt();
    let mut au: Vec<f64> = s.up_m.iter().filter(|v| v.is_finite()).map(|v| v.abs()).collect();
    Some(PositionStats {
        north,
        east,
        up: axis(&s.up_m),
        cep50_m: percentile(&mut r, 50.0),
        cep95_m: percentile(&mut r, 95.0),
        drms2_m,
        vertical95_m: (!au.is_empty()).then(|| percentile(&mut au, 95.0)),
    })
}

pub fn velocity_stats(s: &Series) -> VelocityStats {
    let axis = |x: &[f64]| moments(x).map(|(mean_mps, std_mps, rms_mps, n)| VelStats { mean_mps, std_mps, rms_mps, n });
    VelocityStats { north: axis(&s.vel_north_mps), east: axis(&s.vel_east_mps), up: axis(&s.vel_up_mps), speed: axis(&s.speed_mps) }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Gaps {
    pub count: u64,
    pub longest_s: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DiagnosticKind {
    Rejected,
    NotUsed,
    Note,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnostic {
    /// The code of a [`crate::codes::Reason`] or a [`crate::codes::Note`].
    pub reason: &'static str,
    pub kind: DiagnosticKind,
    pub count: u64,
    pub message: &'static str,
    pub examples: Vec<Example>,
}

/// The log summary: what `gpsnoise summary --json` prints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub lines: u64,
    pub bytes: u64,
    /// Accepted sentences by type (`GGA`, `PUBX,00`, …), any talker.
    pub sentences: BTreeMap<String, u64>,
    pub talkers: BTreeMap<String, u64>,
    /// Lines that went into epochs (all lines less rejected and not used).
    pub used: u64,
    pub missing_checksum: u64,
    /// Input errors, by reason (only reasons that occurred).
    pub rejected: BTreeMap<&'static str, u64>,
    /// Valid lines not used, by reason.
    pub not_used: BTreeMap<&'static str, u64>,
    pub diagnostics: Vec<Diagnostic>,
    pub epochs: u64,
    pub fixed_epochs: u64,
    /// Fixed epochs by the kind of fix of their position (only kinds that occur).
    pub fix_kinds: BTreeMap<FixKind, u64>,
    pub date_known: bool,
    pub start_utc: Option<String>,
    pub end_utc: Option<String>,
    pub duration_s: Option<f64>,
    /// Nominal sample rate: inverse of the median positive interval between epochs.
    pub rate_hz: Option<f64>,
    pub interval_s: Option<f64>,
    pub time_backwards: u64,
    pub gaps: Gaps,
    /// The time window the log was cut to (`null` without one).
    pub window: Option<Window>,
    pub reference: Option<Reference>,
    pub position: Option<PositionStats>,
    pub velocity: VelocityStats,
    // quality (issue 10, items 6 and 8): what the receiver did, the log's own quality figures.
    pub receiver: quality::Receiver,
    pub quality: quality::QualityStats,
    /// The GST σ held against the errors; `None` when the log has no GST.
    pub receiver_accuracy: Option<quality::ReceiverAccuracy>,
    /// About the whole log: `receiver_moving`, `position_held` (from `receiver`), and against a
    /// truth its `truth_*` warnings.
    pub warnings: Vec<crate::codes::Warning>,
    /// The truth the errors are against (`truth::summarize`); absent without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub truth: Option<Box<crate::truth::TruthSummary>>,
}

/// The diagnostics of what a reading did not use, by reason, then its notes.
pub fn diagnostics(reasons: &[(Reason, Tally)], notes: &[(Note, Tally)]) -> Vec<Diagnostic> {
    let kind = |r: Reason| if r.is_rejection() { DiagnosticKind::Rejected } else { DiagnosticKind::NotUsed };
    let reasons = reasons.iter().map(|(r, t)| Diagnostic { reason: r.code(), kind: kind(*r), count: t.count, message: r.message(), examples: t.examples.clone() });
    let notes = notes.iter().map(|(n, t)| Diagnostic { reason: n.code(), kind: DiagnosticKind::Note, count: t.count, message: n.message(), examples: t.examples.clone() });
    reasons.chain(notes).collect()
}

/// Builds the summary and the series of a log.
pub fn summarize(log: &Log, user: Option<Geodetic>) -> (Summary, Series) {
    let (reference, series) = neu_series(log, user);
    let mut rejected = BTreeMap::new();
    let mut not_used = BTreeMap::new();
    let mut lost = 0;
    for (r, tally) in &log.reasons {
        lost += tally.count;
        if r.is_rejection() {
            rejected.insert(r.code(), tally.count);
        } else {
            not_used.insert(r.code(), tally.count);
        }
    }
    let mut diagnostics = diagnostics(&log.reasons, &log.notes);
    if user.is_some() && log.height_kind == Some(HeightKind::AboveMsl) {
        let n = Note::UserReferenceAgainstMsl;
        diagnostics.push(Diagnostic { reason: n.code(), kind: DiagnosticKind::Note, count: 1, message: n.message(), examples: Vec::new() });
    }
    let mut fix_kinds = BTreeMap::new();
    for k in log.epochs.iter().filter_map(|e| e.pos.and(e.fix_kind)) {
        *fix_kinds.entry(k).or_insert(0) += 1;
    }
    let (first, last) = (log.epochs.first(), log.epochs.last());
    let summary = Summary {
        lines: log.lines,
        bytes: log.bytes,
        sentences: log.sentences.clone(),
        talkers: log.talkers.clone(),
        used: log.lines - lost,
        missing_checksum: log.missing_checksum,
        rejected,
        not_used,
        diagnostics,
        epochs: log.epochs.len() as u64,
        fixed_epochs: series.t_s.len() as u64,
        fix_kinds,
        date_known: log.date_known,
        start_utc: first.map(|e| calendar::format_utc(e.t_ms, log.date_known)),
        end_utc: last.map(|e| calendar::format_utc(e.t_ms, log.date_known)),
        duration_s: first.zip(last).map(|(a, b)| (b.t_ms - a.t_ms) as f64 / 1000.0),
        rate_hz: log.interval_s.map(|i| 1.0 / i),
        interval_s: log.interval_s,
        time_backwards: log.note(Note::TimeBackwards),
        gaps: Gaps { count: log.note(Note::Gap), longest_s: log.longest_gap_s },
        window: log.window.clone(),
        reference,
        position: position_stats(&series),
        velocity: velocity_stats(&series),
        receiver: quality::receiver(log, &series),
        quality: quality::quality_stats(log),
        receiver_accuracy: quality::receiver_accuracy(log, &series),
        warnings: vec![],
        truth: None,
    };
    let summary = Summary { warnings: summary.receiver.warnings(), ..summary };
    (summary, series)
}

/// Whether a summary holds anything to analyse (the CLI exits 2 otherwise): a fixed epoch, with
/// truth when against one.
pub fn usable(s: &Summary) -> bool {
    s.truth.as_ref().map_or(s.fixed_epochs > 0, |t| t.matched > 0)
}


#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_like_numpy() {
        // numpy.percentile([1, 2, 3, 4], [50, 95]) == [2.5, 3.85]
        let mut x = [4.0, 1.0, 3.0, 2.0];
        assert_eq!(percentile(&mut x, 50.0), 2.5);
        assert!((percentile(&mut x, 95.0) - 3.85).abs() < 1e-12);
        assert_eq!(percentile(&mut [7.0], 95.0), 7.0);
        assert_eq!(percentile(&mut [3.0, 1.0, 2.0], 100.0), 3.0);
    }

    #[test]
    fn moments_ignore_nan_and_use_n_minus_1() {
        let (mean, std, rms, n) = moments(&[1.0, f64::NAN, 3.0]).unwrap();
        assert_eq!((mean, n), (2.0, 2));
        assert!((std.unwrap() - 2f64.sqrt()).abs() < 1e-15);
        assert!((rms - 5f64.sqrt()).abs() < 1e-15);
        assert!(moments(&[f64::NAN]).is_none());
    }

    #[test]
    fn reason_keys_unique() {
        let mut keys: Vec<_> = Reason::ALL.iter().map(|r| r.code()).collect();
        keys.sort();
        assert!(keys.windows(2).all(|w| w[0] != w[1]));
    }
}

/// One error series of a log: position error per axis or velocity error per axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Axis {
    #[serde(rename = "north")]
    North,
    #[serde(rename = "east")]
    East,
    #[serde(rename = "up")]
    Up,
    #[serde(rename = "vel-north")]
    VelNorth,
    #[serde(rename = "vel-east")]
    VelEast,
    #[serde(rename = "vel-up")]
    VelUp,
}

impl Axis {
    pub const ALL: [Axis; 6] = [Axis::North, Axis::East, Axis::Up, Axis::VelNorth, Axis::VelEast, Axis::VelUp];
    pub fn name(self) -> &'static str {
        match self {
            Axis::North => "north",
            Axis::East => "east",
            Axis::Up => "up",
            Axis::VelNorth => "vel-north",
            Axis::VelEast => "vel-east",
            Axis::VelUp => "vel-up",
        }
    }
    pub fn parse(s: &str) -> Option<Axis> {
        Axis::ALL.into_iter().find(|a| a.name() == s)
    }
    /// Unit of the series: "m" or "m/s".
    pub fn unit(self) -> &'static str {
        match self {
            Axis::North | Axis::East | Axis::Up => "m",
            _ => "m/s",
        }
    }
}

impl Series {
    pub fn column(&self, a: Axis) -> &[f64] {
        match a {
            Axis::North => &self.north_m,
            Axis::East => &self.east_m,
            Axis::Up => &self.up_m,
            Axis::VelNorth => &self.vel_north_mps,
            Axis::VelEast => &self.vel_east_mps,
            Axis::VelUp => &self.vel_up_mps,
        }
    }
}
