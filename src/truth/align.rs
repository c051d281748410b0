//! The log's fixed epochs against the truth: matching by UTC time, interpolation with a bound,
//! errors in the truth's local North/East/Up, and the constant offsets that are not receiver
//! error (an antenna lever arm in the vehicle frame, a time offset).
//!
//! - **Time.** Both time lines are UTC; when one side has no dates (times of day from midnight
//!   of its first day), the truth is moved by the whole number of days nearest to the
//!   difference of the first epochs (noted: `truth_date_from_log`, `truth_date_not_used`).
//! - **Interpolation.** A log epoch at a truth epoch's time is *matched*. Otherwise the truth's
//!   ECEF position is interpolated between the two truth epochs around it when they are at
//!   most two truth intervals (the median step) apart: cubic (Lagrange through four
//!   neighbours, when the steps on both sides are within that limit too), else linear. A log
//!   epoch outside the truth or in a longer truth gap is *unmatched*: counted, never guessed.
//! - **Bound.** Linear interpolation between two points of a curve whose second derivative is
//!   at most A errs by at most s(1 − s)·h²·A/2 at the fraction s of a step h. A is estimated
//!   from the truth's second differences at both ends of the step (the larger) times
//!   [`BOUND_MARGIN`]: a second difference is an average of the second derivative over two
//!   steps, which the maximum exceeds (on a circle turning by θ per step, by 1/cos²(θ/4) − 1,
//!   6.5 % at θ = 1 rad). The bound is 0 at a matched epoch. The cubic's error is below the
//!   linear's where the second derivative varies slowly against the step, so the same bound
//!   is stated for it (conservative).
//! - **Errors.** Log ECEF − truth ECEF, rotated into the local North/East/Up at the truth's
//!   position at that epoch (an epoch without height takes the truth's, with `up_m` NaN).
//!   Velocity errors are against the truth's velocity: its own (RMC speed and course, `rmc`,
//!   north/east) or differences of its positions (central where both steps are within the
//!   limit, `differences`; always for up). `speed_mps` is the log's ground speed minus the
//!   truth's.
//! - **Offsets.** On epochs where the truth moves at least `min_speed_mps` (on the log's
//!   RTK-fixed epochs when at least [`MIN_OFFSET_EPOCHS`] of them do), the errors are resolved
//!   along and across the truth's heading (across: positive to the right of travel). A
//!   constant antenna offset gives a constant along/cross error; a log whose time stamps are
//!   late by τ gives an along-track error −v·τ. So along = a + b·v by least squares (b = 0
//!   when the speeds do not vary), `along_track_m` = a, `time_s` = τ = −b (positive: the log's
//!   time stamps are late against the truth's), `cross_track_m` = the mean across. By default
//!   they are removed from every matched epoch, turned by the truth's heading there (its own
//!   heading down to [`HOLD_HEADING_BELOW_MPS`], held from the last faster epoch when slower, so
//!   a stopped vehicle keeps its heading; a vehicle turning a corner slowly still turns the
//!   lever arm with it).

use std::collections::BTreeMap;

use serde::Serialize;

use crate::calendar::{self, DAY_MS};
use crate::codes::{FixKind, Note, Warning, WarningCode};
use crate::epochs::{Epoch, Log, Tally};
use crate::geodesy::{self, Ecef, Geodetic, LocalFrame};
use crate::series::{self, Diagnostic, Series};

use super::{tally, TimeSystem, Truth, TruthFormat, TruthOptions};

/// The factor on the second differences' acceleration in the interpolation bound (module docs).
pub const BOUND_MARGIN: f64 = 1.25;

/// The fewest RTK-fixed epochs above the speed on which the offsets are estimated alone.
pub const MIN_OFFSET_EPOCHS: usize = 10;

/// How the truth was brought to the log's epochs (the most elaborate used).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Every log epoch coincides with a truth epoch.
    Matched,
    Linear,
    Cubic,
}

/// Where the truth's velocity comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TruthVelocity {
    /// Its own RMC speed and course (north/east; up from differences).
    Rmc,
    /// Differences of its positions.
    Differences,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Interpolated {
    pub matched: u64,
    pub linear: u64,
    pub cubic: u64,
}

/// The per-epoch interpolation bound over the matched epochs, m.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BoundStats {
    pub median: Option<f64>,
    pub max: Option<f64>,
    /// Epochs whose bound is above a tenth of their horizontal error: there the truth's
    /// interpolation is not small against the error.
    pub above_tenth_of_error: u64,
}

/// The constant offsets estimated (see the module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Offsets {
    /// Whether they were removed from the errors (`--keep-offsets` keeps them).
    pub removed: bool,
    pub along_track_m: Option<f64>,
    /// The mean along-track error on the epochs used: the lever arm if there were no time
    /// offset (it differs from `along_track_m` by `time_s` times the mean speed).
    pub along_track_mean_m: Option<f64>,
    pub cross_track_m: Option<f64>,
    /// Log time stamps minus the truth's for the same position, s (positive: the log is late).
    pub time_s: Option<f64>,
    /// Standard deviations of the along-track residuals and of the cross-track errors on the
    /// epochs used, m.
    pub along_track_sd_m: Option<f64>,
    pub cross_track_sd_m: Option<f64>,
    pub min_speed_mps: f64,
    /// Epochs the estimate is made on.
    pub n: u64,
    /// Whether only the log's RTK-fixed epochs were used.
    pub rtk_fixed_only: bool,
}

/// The errors of the log's epochs of one kind of fix against the truth.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KindErrors {
    pub n: u64,
    pub cep50_m: f64,
    pub cep95_m: f64,
    pub rms_north_m: f64,
    pub rms_east_m: f64,
    pub rms_up_m: Option<f64>,
}

/// What the summary says about the truth (`summary.truth`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TruthSummary {
    pub file: String,
    pub format: TruthFormat,
    pub lines: u64,
    pub bytes: u64,
    /// Truth epochs (with a position and a height, in time order).
    pub epochs: u64,
    pub date_known: bool,
    /// `.pos` only: the time system of its times (GPST is converted to UTC).
    pub time_system: Option<TimeSystem>,
    pub start_utc: Option<String>,
    pub end_utc: Option<String>,
    pub rate_hz: Option<f64>,
    pub interval_s: Option<f64>,
    /// Log fixed epochs with truth, and without.
    pub matched: u64,
    pub unmatched: u64,
    pub interpolation: Interpolation,
    pub interpolated: Interpolated,
    /// The longest step between truth epochs, s.
    pub max_gap_s: Option<f64>,
    pub interpolation_bound_m: BoundStats,
    /// `null` when the truth gives none (fewer than two epochs close enough).
    pub velocity: Option<TruthVelocity>,
    pub offsets: Offsets,
    /// The matched epochs by the log's kind of fix, with their errors against the truth.
    pub fix_kinds: BTreeMap<FixKind, KindErrors>,
    /// The truth's own kinds of fix (GGA quality, .pos Q).
    pub truth_fix_kinds: BTreeMap<FixKind, u64>,
    /// What the truth file's reading did not use, and notes about it and the alignment.
    pub diagnostics: Vec<Diagnostic>,
    /// Geodetic point of the mean truth ECEF position of the matched epochs (the summary's
    /// `reference`).
    #[serde(skip)]
    pub mean_truth: Option<Geodetic>,
}

/// The alignment: the error series (one row per matched epoch, in the log's order), the
/// per-epoch bound, and the log cut to the matched epochs (for the per-epoch export).
#[derive(Clone, Debug)]
pub struct Aligned {
    pub series: Series,
    /// Interpolation bound per row, m.
    pub bound_m: Vec<f64>,
    /// The truth's own σ north/east/up per row (NaN where it has none), m.
    pub truth_sd_neu_m: Vec<[f64; 3]>,
    /// The truth's ECEF position per row (interpolated to the log epoch), m: the errors are
    /// in the local North/East/Up at it.
    pub truth_ecef: Vec<Ecef>,
    /// The log with only its matched fixed epochs.
    pub log: Log,
    pub summary: TruthSummary,
    pub warnings: Vec<Warning>,
}

/// The truth at a log epoch.
struct AtEpoch {
    ecef: Ecef,
    /// North/east from the truth's own velocity (NaN without), ECEF velocity from differences.
    vel_ne: [f64; 2],
    vel_ecef: [f64; 3],
    bound_m: f64,
    how: Interpolation,
    sd: [f64; 3],
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

struct Track<'a> {
    t: &'a Truth,
    /// Truth times on the log's time line, ms.
    ms: Vec<i64>,
    limit_ms: i64,
}

impl Track<'_> {
    fn x(&self, j: usize) -> Ecef {
        self.t.epochs[j].ecef
    }
    /// Whether the step from j to j + 1 is within the limit.
    fn close(&self, j: usize) -> bool {
        j + 1 < self.ms.len() && self.ms[j + 1] - self.ms[j] <= self.limit_ms
    }
    fn secs(&self, a: usize, b: usize) -> f64 {
        (self.ms[b] - self.ms[a]) as f64 / 1000.0
    }
    /// Second derivative at epoch j from its neighbours, m/s² (norm), when both steps are close.
    fn accel(&self, j: usize) -> Option<f64> {
        if j == 0 || !self.close(j - 1) || !self.close(j) {
            return None;
        }
        let (h1, h2) = (self.secs(j - 1, j), self.secs(j, j + 1));
        let v1 = sub(self.x(j), self.x(j - 1)).map(|d| d / h1);
        let v2 = sub(self.x(j + 1), self.x(j)).map(|d| d / h2);
        Some(2.0 * norm(sub(v2, v1)) / (h1 + h2))
    }
    /// ECEF velocity at epoch j from differences (central where both steps are close).
    fn vel(&self, j: usize) -> [f64; 3] {
        let back = j > 0 && self.close(j - 1);
        let fwd = self.close(j);
        let (a, b) = match (back, fwd) {
            (true, true) => (j - 1, j + 1),
            (true, false) => (j - 1, j),
            (false, true) => (j, j + 1),
            (false, false) => return [f64::NAN; 3],
        };
        sub(self.x(b), self.x(a)).map(|d| d / self.secs(a, b))
    }
    fn vel_ne(&self, j: usize) -> [f64; 2] {
        self.t.epochs[j].vel_ne_mps.unwrap_or([f64::NAN; 2])
    }
    fn sd(&self, j: usize) -> [f64; 3] {
        self.t.epochs[j].sd_neu_m.unwrap_or([f64::NAN; 3])
    }

    /// The truth at `t_ms`, or `None` (unmatched).
    fn at(&self, t_ms: i64) -> Option<AtEpoch> {
        let j = self.ms.partition_point(|&x| x <= t_ms);
        let i = j.checked_sub(1)?;
        if self.ms[i] == t_ms {
            return Some(AtEpoch { ecef: self.x(i), vel_ne: self.vel_ne(i), vel_ecef: self.vel(i), bound_m: 0.0, how: Interpolation::Matched, sd: self.sd(i) });
        }
        if !self.close(i) {
            return None;
        }
        let h = self.secs(i, i + 1);
        let s = (t_ms - self.ms[i]) as f64 / 1000.0 / h;
        let lerp = |a: f64, b: f64| a + s * (b - a);
        let lerp3 = |a: [f64; 3], b: [f64; 3]| [lerp(a[0], b[0]), lerp(a[1], b[1]), lerp(a[2], b[2])];
        let cubic = i > 0 && self.close(i - 1) && self.close(i + 1);
        let ecef = if cubic {
            // Lagrange through i − 1 … i + 2, times in seconds from t.
            let idx = [i - 1, i, i + 1, i + 2];
            let tt = idx.map(|k| (self.ms[k] - t_ms) as f64 / 1000.0);
            let mut x = [0.0; 3];
            for (m, &k) in idx.iter().enumerate() {
                let w: f64 = (0..4).filter(|&l| l != m).map(|l| tt[l] / (tt[l] - tt[m])).product();
                let xk = self.x(k);
                for c in 0..3 {
                    x[c] += w * xk[c];
                }
            }
            x
        } else {
            lerp3(self.x(i), self.x(i + 1))
        };
        let a = [self.accel(i), self.accel(i + 1)].into_iter().flatten().reduce(f64::max);
        let bound_m = a.map_or(f64::NAN, |a| s * (1.0 - s) * h * h * BOUND_MARGIN * a / 2.0);
        let (na, nb) = (self.vel_ne(i), self.vel_ne(i + 1));
        Some(AtEpoch {
            ecef,
            vel_ne: [lerp(na[0], nb[0]), lerp(na[1], nb[1])],
            vel_ecef: lerp3(self.vel(i), self.vel(i + 1)),
            bound_m,
            how: if cubic { Interpolation::Cubic } else { Interpolation::Linear },
            sd: lerp3(self.sd(i), self.sd(i + 1)),
        })
    }
}

fn median_of(x: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
    (!v.is_empty()).then(|| series::percentile(&mut v, 50.0))
}

/// Below this truth speed (m/s) the heading is taken as the last one above it: a standing
/// vehicle does not turn, and its course is then noise. Above it, the truth's own heading turns
/// the lever arm, also at the slow speeds of corners where the offsets are not estimated.
pub const HOLD_HEADING_BELOW_MPS: f64 = 0.5;

/// One matched epoch before the offsets are removed.
struct Row<'a> {
    e: &'a Epoch,
    neu: [f64; 3],
    /// Truth speed, m/s, and heading (radians from north, clockwise), NaN where unknown.
    speed: f64,
    heading: f64,
}

/// Aligns a log to a truth (see the module docs); `file` names the truth in the summary.
pub fn align(log: &Log, truth: &Truth, file: &str, o: &TruthOptions) -> Aligned {
    let mut notes: Vec<(Note, Tally)> = Vec::new();
    let fixed: Vec<&Epoch> = log.epochs.iter().filter(|e| e.is_fixed()).collect();
    // Days between the time lines when one side has no date.
    let shift_ms = match (truth.epochs.first(), fixed.first()) {
        (Some(t), Some(e)) if truth.date_known != log.date_known => {
            let days = ((e.t_ms - t.t_ms) as f64 / DAY_MS as f64).round() as i64;
            let n = if log.date_known { Note::TruthDateFromLog } else { Note::TruthDateNotUsed };
            tally(&mut notes, n, t.line, || format!("truth moved by {days} days to the log's time line"));
            days * DAY_MS
        }
        _ => 0,
    };
    let ms: Vec<i64> = truth.epochs.iter().map(|e| e.t_ms + shift_ms).collect();
    let mut steps: Vec<i64> = ms.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_unstable();
    let interval_ms = (!steps.is_empty()).then(|| steps[steps.len() / 2]);
    let track = Track { t: truth, ms, limit_ms: interval_ms.map_or(-1, |i| 2 * i) };
    let own_velocity = truth.has_velocity();

    let t0_ms = log.epochs.first().map_or(0, |e| e.t_ms);
    let mut s = Series::default();
    let (mut bound_m, mut truth_sd, mut truth_ecef, mut rows, mut kept) = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut interpolated = Interpolated { matched: 0, linear: 0, cubic: 0 };
    let mut how_most = Interpolation::Matched;
    let mut sum = [0.0; 3];
    for e in &fixed {
        let Some(at) = track.at(e.t_ms) else { continue };
        match at.how {
            Interpolation::Matched => interpolated.matched += 1,
            Interpolation::Linear => interpolated.linear += 1,
            Interpolation::Cubic => interpolated.cubic += 1,
        }
        how_most = how_most.max(at.how);
        for c in 0..3 {
            sum[c] += at.ecef[c];
        }
        let tg = geodesy::from_ecef(at.ecef);
        let frame = LocalFrame::new(tg);
        let p = e.pos.expect("a fixed epoch").0;
        let height_m = if e.height_m.is_nan() { tg.height_m } else { e.height_m };
        let mut neu = frame.neu_of_ecef(geodesy::to_ecef(Geodetic { lat_deg: p.lat_deg, lon_deg: p.lon_deg, height_m }));
        if e.height_m.is_nan() {
            neu[2] = f64::NAN;
        }
        let v_diff = frame.neu_of_delta(at.vel_ecef);
        let v_ne = if own_velocity { at.vel_ne } else { [v_diff[0], v_diff[1]] };
        let log_v = e.vel_ne.map_or([f64::NAN; 2], |(v, _)| v);
        let speed = v_ne[0].hypot(v_ne[1]);
        s.t_s.push((e.t_ms - t0_ms) as f64 / 1000.0);
        s.vel_north_mps.push(log_v[0] - v_ne[0]);
        s.vel_east_mps.push(log_v[1] - v_ne[1]);
        s.vel_up_mps.push(e.vel_up_mps - v_diff[2]);
        s.speed_mps.push(e.speed_mps - speed);
        bound_m.push(at.bound_m);
        truth_sd.push(at.sd);
        truth_ecef.push(at.ecef);
        let heading = if speed >= HOLD_HEADING_BELOW_MPS { v_ne[1].atan2(v_ne[0]) } else { f64::NAN };
        rows.push(Row { e, neu, speed, heading });
        kept.push((*e).clone());
    }
    let matched = rows.len();

    // Headings held through slow epochs (the first known one before the first).
    let mut held = rows.iter().map(|r| r.heading).find(|h| h.is_finite());
    let headings: Vec<Option<f64>> = rows
        .iter()
        .map(|r| {
            if r.heading.is_finite() {
                held = Some(r.heading);
            }
            held
        })
        .collect();

    // The offsets, on the epochs above the speed (RTK-fixed ones when there are enough).
    let fast = |r: &&Row| r.speed >= o.min_speed_mps && r.heading.is_finite() && r.neu[0].is_finite() && r.neu[1].is_finite();
    let fixed_fast = rows.iter().filter(fast).filter(|r| r.e.fix_kind == Some(FixKind::RtkFixed)).count();
    let rtk_fixed_only = fixed_fast >= MIN_OFFSET_EPOCHS;
    let used: Vec<&Row> = rows.iter().filter(fast).filter(|r| !rtk_fixed_only || r.e.fix_kind == Some(FixKind::RtkFixed)).collect();
    let resolve = |r: &Row, h: f64| {
        let (sn, cs) = h.sin_cos();
        (r.neu[0] * cs + r.neu[1] * sn, -r.neu[0] * sn + r.neu[1] * cs)
    };
    let along: Vec<f64> = used.iter().map(|r| resolve(r, r.heading).0).collect();
    let cross: Vec<f64> = used.iter().map(|r| resolve(r, r.heading).1).collect();
    let speeds: Vec<f64> = used.iter().map(|r| r.speed).collect();
    let n = used.len();
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let (a, b) = if n == 0 {
        (None, None)
    } else {
        let (mv, ma) = (mean(&speeds), mean(&along));
        let var: f64 = speeds.iter().map(|v| (v - mv) * (v - mv)).sum();
        let cov: f64 = speeds.iter().zip(&along).map(|(v, x)| (v - mv) * (x - ma)).sum();
        let b = if n >= 3 && var > 1e-6 * n as f64 { cov / var } else { 0.0 };
        (Some(ma - b * mv), Some(b))
    };
    let c = (n > 0).then(|| mean(&cross));
    let sd = |x: Vec<f64>| series::moments(&x).and_then(|m| m.1);
    let along_res: Vec<f64> = along.iter().zip(&speeds).map(|(x, v)| x - a.unwrap_or(0.0) - b.unwrap_or(0.0) * v).collect();
    let removed = !o.keep_offsets && n > 0;
    for (r, h) in rows.iter().zip(&headings) {
        let mut neu = r.neu;
        if let (true, Some(h), Some(a), Some(b), Some(c)) = (removed, h, a, b, c) {
            let speed = if r.speed.is_finite() { r.speed } else { 0.0 };
            let (sn, cs) = h.sin_cos();
            let al = a + b * speed;
            neu[0] -= al * cs - c * sn;
            neu[1] -= al * sn + c * cs;
        }
        s.north_m.push(neu[0]);
        s.east_m.push(neu[1]);
        s.up_m.push(neu[2]);
    }
    let offsets = Offsets {
        removed,
        along_track_m: a,
        along_track_mean_m: (n > 0).then(|| mean(&along)),
        cross_track_m: c,
        time_s: b.map(|b| -b),
        along_track_sd_m: sd(along_res),
        cross_track_sd_m: sd(cross),
        min_speed_mps: o.min_speed_mps,
        n: n as u64,
        rtk_fixed_only,
    };

    // Errors by the log's kind of fix.
    let mut fix_kinds = BTreeMap::new();
    let kinds: std::collections::BTreeSet<FixKind> = rows.iter().filter_map(|r| r.e.fix_kind).collect();
    for k in kinds {
        let pick = |x: &[f64]| rows.iter().zip(x).filter(|(r, _)| r.e.fix_kind == Some(k)).map(|(_, v)| *v).collect::<Vec<f64>>();
        let part = Series { north_m: pick(&s.north_m), east_m: pick(&s.east_m), up_m: pick(&s.up_m), ..Default::default() };
        if let Some(p) = series::position_stats(&part) {
            fix_kinds.insert(k, KindErrors { n: p.north.n as u64, cep50_m: p.cep50_m, cep95_m: p.cep95_m, rms_north_m: p.north.rms_m, rms_east_m: p.east.rms_m, rms_up_m: p.up.map(|u| u.rms_m) });
        }
    }

    let above = bound_m.iter().zip(s.north_m.iter().zip(&s.east_m)).filter(|(b, (n, e))| **b > 0.1 * n.hypot(**e)).count() as u64;
    let mut warnings = Vec::new();
    let velocity = if own_velocity {
        Some(TruthVelocity::Rmc)
    } else {
        (truth.epochs.len() >= 2).then_some(TruthVelocity::Differences)
    };
    if velocity == Some(TruthVelocity::Differences) {
        let bad = truth.reasons.iter().find(|(r, _)| *r == crate::codes::Reason::BadChecksum).map(|(_, t)| t);
        let why = if let Some(bad) = bad.filter(|_| truth.format == TruthFormat::Nmea) {
            let rmc = bad.examples.iter().find(|e| e.text.contains("RMC,")).map_or(String::new(), |e| format!(", RMC among them (line {})", e.line));
            format!("{} lines of the truth failed their checksums{rmc}, so the truth has no velocity of its own (--truth-ignore-checksums accepts them)", bad.count)
        } else {
            "the truth has no velocity of its own (no RMC)".to_owned()
        };
        warnings.push(Warning::new(WarningCode::TruthVelocityFromDifferences, format!("{why}: its velocity and heading come from differences of its positions")));
    }
    let unmatched = fixed.len() - matched;
    if matched == 0 {
        warnings.push(Warning::new(WarningCode::TruthNoOverlap, format!("no fixed epoch of the log ({}) has truth on both sides within two truth intervals: no errors against the truth", fixed.len())));
    } else if unmatched > 0 {
        warnings.push(Warning::new(WarningCode::TruthUnmatched, format!("{unmatched} of {} fixed epochs have no truth within two truth intervals on both sides: left out", fixed.len())));
    }
    if let (Some(a), Some(b)) = (log.height_kind, truth.height_kind) {
        if a != b {
            warnings.push(Warning::new(WarningCode::TruthHeightKindDiffers, "the log's heights and the truth's are of different kinds (ellipsoidal, above mean sea level): the up errors include the geoid separation"));
        }
    }

    let mut all_notes = truth.notes.clone();
    all_notes.extend(notes);
    let first_last = |e: Option<&super::TruthEpoch>| e.map(|e| calendar::format_utc(e.t_ms, truth.date_known));
    let summary = TruthSummary {
        file: file.to_owned(),
        format: truth.format,
        lines: truth.lines,
        bytes: truth.bytes,
        epochs: truth.epochs.len() as u64,
        date_known: truth.date_known,
        time_system: truth.time_system,
        start_utc: first_last(truth.epochs.first()),
        end_utc: first_last(truth.epochs.last()),
        rate_hz: interval_ms.filter(|&i| i > 0).map(|i| 1000.0 / i as f64),
        interval_s: interval_ms.map(|i| i as f64 / 1000.0),
        matched: matched as u64,
        unmatched: unmatched as u64,
        interpolation: how_most,
        interpolated,
        max_gap_s: steps.last().map(|&m| m as f64 / 1000.0),
        interpolation_bound_m: BoundStats { median: median_of(&bound_m), max: bound_m.iter().copied().filter(|b| b.is_finite()).reduce(f64::max), above_tenth_of_error: above },
        velocity,
        offsets,
        fix_kinds,
        truth_fix_kinds: super::fix_kinds(truth),
        diagnostics: series::diagnostics(&truth.reasons, &all_notes),
        mean_truth: (matched > 0).then(|| geodesy::from_ecef(sum.map(|x| x / matched as f64))),
    };
    let matched_log = Log {
        bytes: log.bytes,
        lines: log.lines,
        sentences: log.sentences.clone(),
        talkers: log.talkers.clone(),
        missing_checksum: log.missing_checksum,
        reasons: log.reasons.clone(),
        notes: log.notes.clone(),
        epochs: kept,
        interval_s: log.interval_s,
        longest_gap_s: log.longest_gap_s,
        date_known: log.date_known,
        height_kind: log.height_kind,
        window: log.window.clone(),
    };
    Aligned { series: s, bound_m, truth_sd_neu_m: truth_sd, truth_ecef, log: matched_log, summary, warnings }
}
