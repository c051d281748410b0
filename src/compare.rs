//! Receivers side by side (issue 13; `gpsnoise compare`, wasm `compare`): logs of different
//! receivers compared, not pooled.
//!
//! Each log is read and analysed on its own, exactly as `gpsnoise analyze` does ([`Member`]),
//! and gives one [`LogRow`]: the receiver (talkers, sentence types, rate, its state from
//! [`crate::quality`]), span, fixed epochs, fix kinds, CEP50/95, vertical 95 %, and per position
//! axis σ, β (first order) and τ_e with their standard errors from the model the analysis uses
//! ([`crate::analyze::MethodUsed`]).
//!
//! Two logs with at least [`MIN_COMMON_EPOCHS`] fixed epochs at the same UTC time (to the
//! millisecond; logs without dates match on the time of day, a log with a date never matches
//! one without) were recorded at the same time and get a [`Pair`]: both are put in one frame,
//! the first log's reference (the mean of its fixed positions, or `reference` when given), and
//! at the common epochs the difference d = e_a − e_b per axis has its statistics (mean, n − 1
//! standard deviation, RMS) and the horizontal difference its 50th and 95th percentiles. Up is
//! compared only when both logs' heights are of one kind.
//!
//! The correlation between the errors of one axis is Pearson's r over the common epochs where
//! both have the axis. Successive errors are correlated, so r has far fewer independent samples
//! than epochs: with each log's model reduced to a first-order correlation of time constant τ_e
//! and a white share, ρ(k) = c φ^k for lags k ≥ 1 (φ = e^{−Δt/τ_e}, c = σ²/(σ² + w²), Δt the
//! common epochs' median step), the effective number of independent pairs is Bartlett's
//! n_eff = n / (1 + 2 Σ_{k≥1} ρ_a(k) ρ_b(k)) = n / (1 + 2 c_a c_b q/(1 − q)), q = φ_a φ_b
//! (at most n), and the interval is Fisher's: tanh(atanh r ± z_{(1+C)/2} / √(n_eff − 3)).
//! Without a model on either axis (none determined) there is no n_eff and no interval.

use std::collections::{BTreeMap, HashMap};

use serde::Serialize;
use statrs::distribution::{ContinuousCDF, Normal};

use crate::analyze::{self, Analysis, AnalyzeOptions};
use crate::codes::{FixKind, Method, Warning, Why};
use crate::epochs::Log;
use crate::fit::Kind;
use crate::geodesy::Geodetic;
use crate::ml::Order;
use crate::model::ModelKind;
use crate::quality::ReceiverState;
use crate::series::{self, AxisStats, Axis, Reference, Series};

/// Fewest common epochs that make two logs simultaneous (a pair).
pub const MIN_COMMON_EPOCHS: usize = 10;

/// The confidence of the correlation intervals.
pub const CONFIDENCE: f64 = 0.95;

const POSITION_AXES: [Axis; 3] = [Axis::North, Axis::East, Axis::Up];

/// One log read and analysed on its own.
pub struct Member {
    pub file: String,
    pub log: Log,
    pub analysis: Analysis,
}

impl Member {
    /// Analyses `log` as `gpsnoise analyze` does (its own reference unless `o.reference`).
    pub fn new(file: String, log: Log, o: &AnalyzeOptions) -> Member {
        let (summary, s) = series::summarize(&log, o.reference);
        let analysis = analyze::analyze_series(summary, &s, o);
        Member { file, log, analysis }
    }
}

/// What a log says about its receiver.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReceiverFacts {
    /// Talkers of the accepted sentences (`GP`, `GN`, …), most frequent first.
    pub talkers: Vec<String>,
    /// Accepted sentence types (`GGA`, `RMC`, `PUBX,00`, …), most frequent first.
    pub sentence_types: Vec<String>,
    pub rate_hz: Option<f64>,
    pub state: ReceiverState,
    pub extent_m: Option<f64>,
    pub held_fraction: Option<f64>,
}

/// The model one axis' analysis uses, with standard errors.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AxisRow {
    /// Which identification gives it (null: neither is determined) and why.
    pub method: Option<Method>,
    pub kind: Option<Kind>,
    pub why: Why,
    pub sigma_m: Option<f64>,
    pub sigma_m_se: Option<f64>,
    /// First-order models only.
    pub beta_per_s: Option<f64>,
    pub beta_per_s_se: Option<f64>,
    /// Correlation time of the correlated part (1/β for first order).
    pub tau_e_s: Option<f64>,
    pub tau_e_s_se: Option<f64>,
    pub white_m: Option<f64>,
}

/// One log's row of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogRow {
    pub file: String,
    pub receiver: ReceiverFacts,
    pub date_known: bool,
    pub start_utc: Option<String>,
    pub end_utc: Option<String>,
    pub duration_s: Option<f64>,
    pub fixed_epochs: u64,
    pub fix_kinds: BTreeMap<FixKind, u64>,
    pub cep50_m: Option<f64>,
    pub cep95_m: Option<f64>,
    pub vertical95_m: Option<f64>,
    /// Per position axis analysed; an axis that could not be is in `errors`.
    pub axes: BTreeMap<&'static str, AxisRow>,
    pub errors: BTreeMap<&'static str, String>,
    /// The summary's warnings (`receiver_moving`, `position_held`).
    pub warnings: Vec<Warning>,
}

/// Percentiles of the horizontal difference √(d_n² + d_e²).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Horizontal {
    pub p50_m: f64,
    pub p95_m: f64,
}

/// The correlation of two logs' errors on one axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Correlation {
    pub r: f64,
    /// Common epochs where both logs have the axis.
    pub n: usize,
    /// Effective number of independent pairs (module docs); null without both models.
    pub n_eff: Option<f64>,
    pub ci_low: Option<f64>,
    pub ci_high: Option<f64>,
    pub confidence: f64,
}

/// Two simultaneous logs (module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Pair {
    /// Indices into `logs`.
    pub a: usize,
    pub b: usize,
    pub common_epochs: usize,
    /// Median step between common epochs, s.
    pub interval_s: f64,
    pub start_utc: String,
    pub end_utc: String,
    /// Per axis: statistics of e_a − e_b in the common frame.
    pub differences: BTreeMap<&'static str, AxisStats>,
    pub horizontal: Option<Horizontal>,
    pub correlation: BTreeMap<&'static str, Correlation>,
}

/// What `gpsnoise compare --json` prints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    pub logs: Vec<LogRow>,
    /// The common frame of the pairs: the first log's reference (null when it has no fix).
    pub reference: Option<Reference>,
    pub pairs: Vec<Pair>,
}

fn by_count(m: &BTreeMap<String, u64>) -> Vec<String> {
    let mut v: Vec<(&String, &u64)> = m.iter().collect();
    v.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
    v.into_iter().map(|(k, _)| k.clone()).collect()
}

fn axis_row(a: &analyze::AxisAnalysis) -> AxisRow {
    let mut row = AxisRow {
        method: a.method_used.method,
        kind: a.method_used.kind,
        why: a.method_used.why.clone(),
        sigma_m: None,
        sigma_m_se: None,
        beta_per_s: None,
        beta_per_s_se: None,
        tau_e_s: None,
        tau_e_s_se: None,
        white_m: None,
    };
    // (σ, se), (τ_e, se), white, and β with its se for a first-order model.
    let values = match a.method_used.method {
        Some(Method::Psd) => match a.fit.selected {
            Some(ModelKind::Gm1) => a.fit.gm1.as_ref().map(|g| ((g.sigma_m, g.sigma_m_se), (g.tau_e_s, g.tau_e_s_se), g.white_m, Some((g.beta_per_s, g.beta_per_s_se)))),
            Some(ModelKind::Gm2) => a.fit.gm2.as_ref().map(|g| ((g.sigma_m, g.sigma_m_se), (g.tau_e_s, g.tau_e_s_se), g.white_m, None)),
            None => None,
        },
        Some(Method::Ml) => a.ml.as_ref().and_then(|m| m.selected_model()).map(|m| {
            let beta = match m.order {
                Order::Gm1 { beta_per_s, beta_per_s_se } => Some((beta_per_s, beta_per_s_se)),
                Order::Gm2 { .. } => None,
            };
            ((m.sigma_m, m.sigma_m_se), (m.tau_e_s, m.tau_e_s_se), m.white_m, beta)
        }),
        None => None,
    };
    if let Some(((s, s_se), (t, t_se), w, beta)) = values {
        (row.sigma_m, row.sigma_m_se, row.tau_e_s, row.tau_e_s_se, row.white_m) = (Some(s), Some(s_se), Some(t), Some(t_se), Some(w));
        (row.beta_per_s, row.beta_per_s_se) = (beta.map(|b| b.0), beta.map(|b| b.1));
    }
    row
}

/// One log's row.
pub fn row(m: &Member) -> LogRow {
    let s = &m.analysis.summary;
    LogRow {
        file: m.file.clone(),
        receiver: ReceiverFacts {
            talkers: by_count(&s.talkers),
            sentence_types: by_count(&s.sentences),
            rate_hz: s.rate_hz,
            state: s.receiver.state,
            extent_m: s.receiver.extent_m,
            held_fraction: s.receiver.held_fraction,
        },
        date_known: s.date_known,
        start_utc: s.start_utc.clone(),
        end_utc: s.end_utc.clone(),
        duration_s: s.duration_s,
        fixed_epochs: s.fixed_epochs,
        fix_kinds: s.fix_kinds.clone(),
        cep50_m: s.position.as_ref().map(|p| p.cep50_m),
        cep95_m: s.position.as_ref().map(|p| p.cep95_m),
        vertical95_m: s.position.as_ref().and_then(|p| p.vertical95_m),
        axes: m.analysis.fits.iter().map(|(k, a)| (*k, axis_row(a))).collect(),
        errors: m.analysis.errors.clone(),
        warnings: s.warnings.clone(),
    }
}

/// Times (ms on the log's time line) of the fixed epochs, in the order of the series.
fn fixed_times(log: &Log) -> Vec<i64> {
    log.epochs.iter().filter(|e| e.pos.is_some()).map(|e| e.t_ms).collect()
}

/// The effective number of independent pairs of two axes' errors (module docs).
pub fn n_eff(n: usize, dt_s: f64, a: &AxisRow, b: &AxisRow) -> Option<f64> {
    let share = |r: &AxisRow| -> Option<(f64, f64)> {
        let (s, t, w) = (r.sigma_m?, r.tau_e_s?, r.white_m.unwrap_or(0.0));
        (s > 0.0 && t > 0.0).then(|| ((-dt_s / t).exp(), s * s / (s * s + w * w)))
    };
    let ((pa, ca), (pb, cb)) = (share(a)?, share(b)?);
    let q = pa * pb;
    Some((n as f64 / (1.0 + 2.0 * ca * cb * q / (1.0 - q))).min(n as f64))
}

fn correlation(x: &[f64], y: &[f64], n_eff: impl FnOnce(usize) -> Option<f64>) -> Option<Correlation> {
    let pairs: Vec<(f64, f64)> = x.iter().zip(y).filter(|(a, b)| a.is_finite() && b.is_finite()).map(|(a, b)| (*a, *b)).collect();
    let n = pairs.len();
    if n < 3 {
        return None;
    }
    let (mx, my) = (pairs.iter().map(|p| p.0).sum::<f64>() / n as f64, pairs.iter().map(|p| p.1).sum::<f64>() / n as f64);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in &pairs {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    let r = (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0);
    let n_eff = n_eff(n);
    let z = Normal::standard().inverse_cdf(0.5 + CONFIDENCE / 2.0);
    let ci = n_eff.filter(|&m| m > 3.0 && r.is_finite()).map(|m| {
        let h = z / (m - 3.0).sqrt();
        ((r.atanh() - h).tanh(), (r.atanh() + h).tanh())
    });
    Some(Correlation { r, n, n_eff, ci_low: ci.map(|c| c.0), ci_high: ci.map(|c| c.1), confidence: CONFIDENCE })
}

fn median_step_s(t_ms: &[i64]) -> f64 {
    let mut d: Vec<f64> = t_ms.windows(2).map(|w| (w[1] - w[0]) as f64 / 1000.0).filter(|d| *d > 0.0).collect();
    if d.is_empty() {
        return f64::NAN;
    }
    series::percentile(&mut d, 50.0)
}

/// The pair of logs `a` and `b` (indices into `members`) when they are simultaneous; `frames`
/// holds every log's fixed-epoch times and series in the common frame.
fn pair(members: &[Member], rows: &[LogRow], frames: &[(Vec<i64>, Series)], a: usize, b: usize) -> Option<Pair> {
    let (ma, mb) = (&members[a], &members[b]);
    if ma.log.date_known != mb.log.date_known {
        return None;
    }
    let ((ta, sa), (tb, sb)) = (&frames[a], &frames[b]);
    let mut at: HashMap<i64, usize> = HashMap::with_capacity(tb.len());
    for (j, t) in tb.iter().enumerate() {
        at.entry(*t).or_insert(j);
    }
    let common: Vec<(usize, usize)> = ta.iter().enumerate().filter_map(|(i, t)| at.get(t).map(|&j| (i, j))).collect();
    if common.len() < MIN_COMMON_EPOCHS {
        return None;
    }
    let times: Vec<i64> = common.iter().map(|&(i, _)| ta[i]).collect();
    let dt = median_step_s(&times);
    let same_heights = ma.analysis.summary.reference.and_then(|r| r.height_kind) == mb.analysis.summary.reference.and_then(|r| r.height_kind);
    let mut differences = BTreeMap::new();
    let mut correlations = BTreeMap::new();
    let mut diff_cols: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    for axis in POSITION_AXES {
        if axis == Axis::Up && !same_heights {
            continue;
        }
        let (x, y): (Vec<f64>, Vec<f64>) = common.iter().map(|&(i, j)| (sa.column(axis)[i], sb.column(axis)[j])).unzip();
        let d: Vec<f64> = x.iter().zip(&y).map(|(p, q)| p - q).collect();
        if let Some((mean_m, std_m, rms_m, n)) = series::moments(&d) {
            differences.insert(axis.name(), AxisStats { mean_m, std_m, rms_m, n });
        }
        let (ra, rb) = (rows[a].axes.get(axis.name()), rows[b].axes.get(axis.name()));
        if let Some(c) = correlation(&x, &y, |n| n_eff(n, dt, ra?, rb?)) {
            correlations.insert(axis.name(), c);
        }
        diff_cols.insert(axis.name(), d);
    }
    let mut h: Vec<f64> = diff_cols["north"].iter().zip(&diff_cols["east"]).map(|(n, e)| n.hypot(*e)).filter(|v| v.is_finite()).collect();
    let horizontal = (!h.is_empty()).then(|| Horizontal { p50_m: series::percentile(&mut h, 50.0), p95_m: series::percentile(&mut h, 95.0) });
    let utc = |t: i64| crate::calendar::format_utc(t, ma.log.date_known);
    Some(Pair {
        a,
        b,
        common_epochs: common.len(),
        interval_s: dt,
        start_utc: utc(times[0]),
        end_utc: utc(times[times.len() - 1]),
        differences,
        horizontal,
        correlation: correlations,
    })
}

/// Compares analysed logs: their rows, and the pairs of those recorded at the same time in the
/// frame of the first log's reference (its mean, or the reference the logs were read with).
pub fn compare(members: &[Member]) -> Comparison {
    let rows: Vec<LogRow> = members.iter().map(row).collect();
    let common = members.first().and_then(|m| m.analysis.summary.reference);
    let mut pairs = Vec::new();
    if let Some(r) = common {
        let g = Geodetic { lat_deg: r.lat_deg, lon_deg: r.lon_deg, height_m: r.height_m };
        let frames: Vec<(Vec<i64>, Series)> = members.iter().map(|m| (fixed_times(&m.log), series::neu_series(&m.log, Some(g)).1)).collect();
        for a in 0..members.len() {
            for b in a + 1..members.len() {
                pairs.extend(pair(members, &rows, &frames, a, b));
            }
        }
    }
    Comparison { logs: rows, reference: common, pairs }
}
