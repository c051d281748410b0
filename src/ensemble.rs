//! An ensemble of logs of one receiver (issue 13): several sessions pooled as the paper pools
//! its data sets (n_d = 25), each log on its own grid with its own gaps and reference.
//!
//! # Pooling
//! Every log must have the same sampling interval ([`common_interval`]: otherwise nothing is
//! pooled and the message names each log's rate), and so must each axis' grid
//! ([`axis_grids`]). The spectrum takes the segments of every log, which never straddle two logs
//! as they never straddle a gap ([`crate::psd::welch_records`]): `n_segments`, the degrees of
//! freedom and the χ² bands count all of them. The Allan deviation pools the runs of every log
//! ([`crate::allan::allan_records`]), the autocorrelation the pairs within each log, each about
//! its own mean ([`crate::allan::acf_records`]). The fits, their warnings, Bode and the
//! simulation beside the data (one per log) are the ensemble's ([`crate::analyze::identify`]);
//! maximum likelihood sums the logs' restricted log-likelihoods, each log with its own mean and
//! the filter restarted at each ([`crate::ml::fit_ml_records`]). One log is today's path
//! exactly.
//!
//! # Are they one population?
//! - **Spectra** ([`Homogeneity`]): each log's spectrum, at the ensemble's segment length, is
//!   held against the spectrum of the other logs of a pool pooled (independent of it) on their
//!   common log bins: with ν_a, ν_b the bins' degrees of freedom, ln Ŝ − (ψ(ν/2) − ln(ν/2)) is
//!   unbiased with variance ψ'(ν/2), so X = Σ_bins d²/(ψ'(ν_a/2) + ψ'(ν_b/2)) of the
//!   differences d of the bias-corrected log-bins is about χ² with as many degrees of freedom
//!   as bins under the null (one population). The pool starts with every log; while the most
//!   discrepant log of the pool (largest (X − k)/√(2k)) has a p-value below 1 % ([`LEVEL`]) it
//!   leaves the pool and stands out (`ensemble_log_stands_out`), so that one odd log does not
//!   make the others look odd through the pooled spectrum it contaminates. Every log is then
//!   reported against the final pool. Adjacent bins are slightly correlated through the
//!   window, which the χ² ignores: the level is approximate (somewhat liberal).
//! - **Mean positions** ([`MeanAgreement`]): each session's mean position in the frame of the
//!   first log's reference, with the standard error of a mean of correlated errors from the
//!   axis' model: Var = σ_c²/n_eff + w²/n with n_eff = T/(2τ_e) (at least 1), T = n Δt of the
//!   samples present, σ_c the correlated part and w the white floor. X = Σ (m_i − m̄)²/se_i²
//!   about the weighted mean is χ² with (logs − 1) degrees of freedom; the means agree at 1 %.
//!   When they agree and each log keeps its own mean (no common `--reference`), a common
//!   reference (their weighted mean, given) is preferred (`ensemble_common_reference`): removing
//!   a short session's own mean biases σ² down; for a first-order model
//!   E[s²] = σ²(1 − (2/(βT))(1 − (1 − e^{−βT})/(βT))), whose relative bias each session reports
//!   (`sigma2_bias`). When they do not agree (`ensemble_means_disagree`), the own means stay.
//! - **Receivers**: different talkers or sentence sets get one note each
//!   (`ensemble_receivers_differ`); the rate is already common.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;
use statrs::distribution::{ChiSquared, ContinuousCDF};

use crate::analyze::{self, AnalyzeOptions, Identification};
use crate::codes::{Warning, WarningCode};
use crate::fit::trigamma;
use crate::geodesy::{Geodetic, LocalFrame};
use crate::grid::{self, AxisGrid};
use crate::kalman::log::{filter_identified, FilterLog, FilterLogOptions};
use crate::model::{AxisModel, ModelKind};
use crate::psd::{self, Psd, PsdOptions};
use crate::series::{Axis, ReferenceKind, Series, Summary};

/// The level of the homogeneity and mean-agreement tests.
pub const LEVEL: f64 = 0.01;

/// One log of an ensemble: its name (as given), summary and series.
#[derive(Clone, Copy, Debug)]
pub struct Member<'a> {
    pub file: &'a str,
    pub summary: &'a Summary,
    pub series: &'a Series,
}

/// The grids' values, as records.
pub fn records(g: &[AxisGrid]) -> Vec<&[f64]> {
    g.iter().map(|g| g.values.as_slice()).collect()
}

fn rate_text(dt: Option<f64>) -> String {
    dt.map_or("no interval".into(), |d| format!("{} Hz ({d} s)", 1.0 / d))
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The logs grouped by sampling interval, as indices into `intervals_s` (each log's
/// `interval_s`): a group per interval, in the order of its first log, each in input order. Only
/// the logs of one group are pooled (the page offers the groups; the CLI refuses more than one).
pub fn rate_groups(intervals_s: &[Option<f64>]) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, dt) in intervals_s.iter().enumerate() {
        let same_rate = |g: &&mut Vec<usize>| match (intervals_s[g[0]], dt) {
            (Some(a), Some(b)) => same(a, *b),
            (a, b) => a == *b,
        };
        match groups.iter_mut().find(same_rate) {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    groups
}

/// The one sampling interval of the logs, or why they are not pooled (the message names each
/// log's rate).
pub fn common_interval(logs: &[Member]) -> Result<Option<f64>, String> {
    let intervals: Vec<Option<f64>> = logs.iter().map(|l| l.summary.interval_s).collect();
    if rate_groups(&intervals).len() <= 1 {
        return Ok(intervals.first().copied().flatten());
    }
    let each: Vec<String> = logs.iter().map(|l| format!("{} {}", l.file, rate_text(l.summary.interval_s))).collect();
    Err(format!("logs at different sampling intervals are not pooled: {}", each.join(", ")))
}

/// Each log's grid of `axis` ([`grid::axis_on_grid`]), all of one interval; one log's error as
/// it is, several logs' named by file.
pub fn axis_grids(logs: &[Member], axis: Axis) -> Result<Vec<AxisGrid>, String> {
    if let [one] = logs {
        return grid::axis_on_grid(one.summary, one.series, axis).map(|g| vec![g]);
    }
    let grids = logs.iter().map(|l| grid::axis_on_grid(l.summary, l.series, axis).map_err(|e| format!("{}: {e}", l.file))).collect::<Result<Vec<_>, _>>()?;
    if grids.iter().any(|g| !same(g.dt_s, grids[0].dt_s)) {
        let each: Vec<String> = logs.iter().zip(&grids).map(|(l, g)| format!("{} {}", l.file, rate_text(Some(g.dt_s)))).collect();
        return Err(format!("the {} axis is sampled at different intervals and is not pooled: {}", axis.name(), each.join(", ")));
    }
    Ok(grids)
}

/// A log's spectrum against the other logs' (module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Homogeneity {
    pub chi2: f64,
    /// Log bins compared.
    pub dof: usize,
    pub p_value: f64,
    /// Left the pool: p below [`LEVEL`] when it was the most discrepant of the pool (module
    /// docs); its `chi2` is then against the final pool.
    pub stands_out: bool,
}

impl Homogeneity {
    /// (X − k)/√(2k): how far X lies in its null distribution's units.
    fn excess(&self) -> f64 {
        (self.chi2 - self.dof as f64) / (2.0 * self.dof as f64).sqrt()
    }
}

/// A session's mean on one axis, in the frame of the first log's reference.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SessionMean {
    pub offset_m: f64,
    pub se_m: f64,
    /// T/(2τ_e).
    pub n_eff: f64,
    /// E[s²]/σ² − 1 of a first-order model about the session's own mean (absent for a second
    /// order or a common reference).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma2_bias: Option<f64>,
}

/// What the ensemble knows of one log.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PerLog {
    pub file: String,
    pub summary: Summary,
    /// Segments this log gives at the ensemble's segment length, per axis.
    pub n_segments: BTreeMap<&'static str, usize>,
    pub homogeneity: BTreeMap<&'static str, Homogeneity>,
    /// The session's mean per axis (with a model of the axis).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub mean: BTreeMap<&'static str, SessionMean>,
}

/// Whether the sessions' means agree on one axis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AxisAgreement {
    pub model: ModelKind,
    /// The model's correlated σ and τ_e behind the standard errors.
    pub sigma_m: f64,
    pub tau_e_s: f64,
    /// Weighted mean of the sessions' offsets.
    pub mean_m: f64,
    pub chi2: f64,
    pub dof: usize,
    pub p_value: f64,
    pub agree: bool,
}

/// Whether the sessions' mean positions agree within their errors (module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeanAgreement {
    /// The first log's reference: the origin of the offsets.
    pub frame: Geodetic,
    pub axes: BTreeMap<&'static str, AxisAgreement>,
    pub agree: bool,
    /// Every log about its own mean (no common reference given).
    pub own_means: bool,
    /// The weighted mean position, when the means agree: the common reference to prefer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub common_reference: Option<Geodetic>,
}

/// The `ensemble` block of a pooled result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ensemble {
    pub logs: usize,
    pub dt_s: Option<f64>,
    pub per_log: Vec<PerLog>,
    /// The ensemble's segments per axis (the sum of the logs').
    pub n_segments: BTreeMap<&'static str, usize>,
    /// The level of the homogeneity and mean tests.
    pub level: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_agreement: Option<MeanAgreement>,
    pub warnings: Vec<Warning>,
}

/// One pooled axis: its spectrum's segment length and, where identified, its model.
#[derive(Clone, Copy, Debug)]
pub struct PooledAxis {
    pub axis: Axis,
    pub nperseg: usize,
    pub model: Option<AxisModel>,
}

/// The p-value of X against χ²_k.
fn chi2_sf(x: f64, k: usize) -> f64 {
    ChiSquared::new(k as f64).map_or(f64::NAN, |d| 1.0 - d.cdf(x))
}

/// X of the bias-corrected log bins of `a` against `b` (same segment length, so same bins).
fn bins_chi2(a: &Psd, b: &Psd) -> Homogeneity {
    let (ba, bb) = (&a.bins, &b.bins);
    let (mut chi2, mut dof) = (0.0, 0usize);
    for j in 0..ba.psd.len().min(bb.psd.len()) {
        let (sa, sb) = (ba.psd[j], bb.psd[j]);
        if !(sa > 0.0 && sb > 0.0 && sa.is_finite() && sb.is_finite()) {
            continue;
        }
        let d = (sa.ln() - ba.log_bias[j]) - (sb.ln() - bb.log_bias[j]);
        chi2 += d * d / (trigamma(ba.dof[j] / 2.0) + trigamma(bb.dof[j] / 2.0));
        dof += 1;
    }
    let p_value = chi2_sf(chi2, dof);
    Homogeneity { chi2, dof, p_value, stands_out: p_value < LEVEL }
}

/// Each log's segments at the ensemble's length `nperseg`, and its spectrum against the pool of
/// the logs that do not stand out (module docs: the most discrepant log leaves the pool while
/// one is below the level), with whether it left.
fn homogeneity(x: &[&[f64]], dt: f64, nperseg: usize, o: &PsdOptions) -> Vec<(usize, Option<Homogeneity>)> {
    let fixed = PsdOptions { nperseg: Some(nperseg), n_segments: None, ..o.clone() };
    let own: Vec<Option<Psd>> = x.iter().map(|r| psd::welch(r, dt, &fixed).ok()).collect();
    let against = |r: usize, pool: &[usize]| -> Option<Homogeneity> {
        let rest: Vec<&[f64]> = pool.iter().filter(|&&i| i != r).map(|&i| x[i]).collect();
        let a = own[r].as_ref()?;
        (!rest.is_empty()).then_some(())?;
        Some(bins_chi2(a, &psd::welch_records(&rest, dt, &fixed).ok()?))
    };
    let mut pool: Vec<usize> = (0..x.len()).filter(|&r| own[r].is_some()).collect();
    let mut out_of_pool = Vec::new();
    while pool.len() > 1 {
        let worst = pool.iter().filter_map(|&r| against(r, &pool).map(|h| (r, h))).filter(|(_, h)| h.stands_out).max_by(|a, b| a.1.excess().total_cmp(&b.1.excess()));
        let Some((r, _)) = worst else { break };
        pool.retain(|&i| i != r);
        out_of_pool.push(r);
    }
    (0..x.len())
        .map(|r| {
            let h = against(r, &pool).map(|h| Homogeneity { stands_out: out_of_pool.contains(&r), ..h });
            (own[r].as_ref().map_or(0, |p| p.n_segments), h)
        })
        .collect()
}

/// σ_c² and w² of a model, and its τ_e.
fn parts(m: &AxisModel) -> Option<(f64, f64, f64)> {
    let w2 = m.white_m().powi(2);
    let tau = crate::ml::tau_e_s(m).ok()?;
    Some((m.sd_m().powi(2) - w2, w2, tau))
}

/// E[s²]/σ² − 1 for a first-order process of rate β over T seconds about its own mean.
pub fn gm1_own_mean_bias(beta_per_s: f64, t_s: f64) -> f64 {
    let x = beta_per_s * t_s;
    -(2.0 / x) * (1.0 + (-x).exp_m1() / x)
}

/// The `ensemble` block: per log its summary, segments and homogeneity per pooled axis; with
/// the axes' models, whether the sessions' means agree; the receivers' differences.
pub fn ensemble(logs: &[Member], axes: &[PooledAxis], o: &PsdOptions) -> Ensemble {
    let mut per_log: Vec<PerLog> = logs
        .iter()
        .map(|l| PerLog { file: l.file.to_owned(), summary: l.summary.clone(), n_segments: BTreeMap::new(), homogeneity: BTreeMap::new(), mean: BTreeMap::new() })
        .collect();
    let mut warnings = Vec::new();
    let mut n_segments = BTreeMap::new();
    let frame = logs.first().and_then(|l| l.summary.reference).map(|r| LocalFrame::new(Geodetic { lat_deg: r.lat_deg, lon_deg: r.lon_deg, height_m: r.height_m }));
    let own_means = logs.iter().all(|l| l.summary.reference.is_some_and(|r| r.kind != ReferenceKind::User));
    let mut agreement: BTreeMap<&'static str, AxisAgreement> = BTreeMap::new();
    for pa in axes {
        let Ok(grids) = axis_grids(logs, pa.axis) else { continue };
        let x = records(&grids);
        let dt = grids[0].dt_s;
        let name = pa.axis.name();
        let mut total = 0;
        for (pl, (n, h)) in per_log.iter_mut().zip(homogeneity(&x, dt, pa.nperseg, o)) {
            total += n;
            pl.n_segments.insert(name, n);
            if let Some(h) = h {
                if h.stands_out {
                    warnings.push(Warning::new(
                        WarningCode::EnsembleLogStandsOut,
                        format!("{}, {name}: its spectrum stands out of the ensemble's (χ² = {:.1} on {} bins against the logs that do not, p = {:.2e}; level {LEVEL}): not one population; leave it out or explain it", pl.file, h.chi2, h.dof, h.p_value),
                    ));
                }
                pl.homogeneity.insert(name, h);
            }
        }
        n_segments.insert(name, total);
        // The sessions' means on this axis.
        let (Some(m), Some(frame)) = (pa.model, frame) else { continue };
        let Some((var_c, w2, tau)) = parts(&m) else { continue };
        let Some(k) = [Axis::North, Axis::East, Axis::Up].iter().position(|&a| a == pa.axis) else { continue };
        let mut means = Vec::new();
        for ((l, pl), x) in logs.iter().zip(per_log.iter_mut()).zip(&x) {
            let (Some(r), Some(p)) = (l.summary.reference, l.summary.position.as_ref()) else { continue };
            let axis_mean = match pa.axis {
                Axis::North => Some(p.north.mean_m),
                Axis::East => Some(p.east.mean_m),
                _ => p.up.as_ref().map(|u| u.mean_m),
            };
            let Some(axis_mean) = axis_mean else { continue };
            let n = x.iter().filter(|v| v.is_finite()).count() as f64;
            let t = n * dt;
            let n_eff = t / (2.0 * tau);
            let se_m = (var_c / n_eff.max(1.0) + w2 / n).sqrt();
            let offset_m = frame.neu(Geodetic { lat_deg: r.lat_deg, lon_deg: r.lon_deg, height_m: r.height_m })[k] + axis_mean;
            let sigma2_bias = match m {
                AxisModel::Gm1 { beta_per_s, .. } if own_means => Some(gm1_own_mean_bias(beta_per_s, t)),
                _ => None,
            };
            pl.mean.insert(name, SessionMean { offset_m, se_m, n_eff, sigma2_bias });
            means.push((offset_m, se_m));
        }
        if means.len() < 2 {
            continue;
        }
        let wsum: f64 = means.iter().map(|(_, s)| s.powi(-2)).sum();
        let mean_m = means.iter().map(|(m, s)| m / (s * s)).sum::<f64>() / wsum;
        let chi2: f64 = means.iter().map(|(m, s)| ((m - mean_m) / s).powi(2)).sum();
        let dof = means.len() - 1;
        let p_value = chi2_sf(chi2, dof);
        agreement.insert(name, AxisAgreement { model: m.kind(), sigma_m: var_c.sqrt(), tau_e_s: tau, mean_m, chi2, dof, p_value, agree: p_value >= LEVEL });
    }
    let mean_agreement = frame.filter(|_| !agreement.is_empty()).map(|frame| {
        let agree = agreement.values().all(|a| a.agree);
        let at = |a: &str| agreement.get(a).map_or(0.0, |a| a.mean_m);
        let common_reference = agree.then(|| frame.geodetic_at([at("north"), at("east"), at("up")]));
        for (name, a) in agreement.iter().filter(|(_, a)| !a.agree) {
            warnings.push(Warning::new(
                WarningCode::EnsembleMeansDisagree,
                format!("{name}: the sessions' mean positions differ beyond their errors (χ² = {:.1} on {} degrees of freedom, p = {:.2e}; errors from the {} model, τ_e = {:.0} s): the antenna moved between sessions or the errors are slower than the model; each log keeps its own mean", a.chi2, a.dof, a.p_value, a.model.code(), a.tau_e_s),
            ));
        }
        if let (Some(c), true) = (common_reference, own_means) {
            let biases: Vec<String> = per_log
                .iter()
                .filter_map(|pl| {
                    let b: Vec<String> = pl.mean.iter().filter_map(|(a, m)| m.sigma2_bias.map(|b| format!("{a} {:+.1} %", 100.0 * b))).collect();
                    (!b.is_empty()).then(|| format!("{} {}", pl.file, b.join(", ")))
                })
                .collect();
            warnings.push(Warning::new(
                WarningCode::EnsembleCommonReference,
                format!(
                    "the sessions' mean positions agree within their errors: a common reference is preferred to each session's own mean (--reference {:.9},{:.9},{:.3}){}",
                    c.lat_deg,
                    c.lon_deg,
                    c.height_m,
                    if biases.is_empty() { String::new() } else { format!("; each own mean biases σ² by {}", biases.join("; ")) }
                ),
            ));
        }
        MeanAgreement { frame: frame.origin, axes: agreement, agree, own_means, common_reference }
    });
    warnings.extend(receiver_differences(logs));
    Ensemble { logs: logs.len(), dt_s: logs.first().and_then(|l| l.summary.interval_s), per_log, n_segments, level: LEVEL, mean_agreement, warnings }
}

/// One note per way the logs' receivers differ: talkers, sentence sets.
fn receiver_differences(logs: &[Member]) -> Vec<Warning> {
    let mut out = Vec::new();
    let sets: [(&str, fn(&Summary) -> BTreeSet<String>); 2] =
        [("talkers", |s| s.talkers.keys().cloned().collect()), ("sentences", |s| s.sentences.keys().cloned().collect())];
    for (what, of) in sets {
        let each: Vec<BTreeSet<String>> = logs.iter().map(|l| of(l.summary)).collect();
        if each.windows(2).any(|w| w[0] != w[1]) {
            let text: Vec<String> = logs.iter().zip(&each).map(|(l, s)| format!("{} {}", l.file, s.iter().cloned().collect::<Vec<_>>().join(" "))).collect();
            out.push(Warning::new(WarningCode::EnsembleReceiversDiffer, format!("the logs' {what} differ ({}): perhaps not one receiver or not one configuration", text.join("; "))));
        }
    }
    out
}

/// The PSD of one axis of the logs pooled, with the `ensemble` block.
pub fn psd_logs(logs: &[Member], axis: Axis, o: &PsdOptions) -> Result<(Psd, Ensemble), String> {
    common_interval(logs)?;
    let grids = axis_grids(logs, axis)?;
    let p = psd::welch_records(&records(&grids), grids[0].dt_s, o).map_err(|e| e.to_string())?;
    let e = ensemble(logs, &[PooledAxis { axis, nperseg: p.nperseg, model: None }], o);
    Ok((p, e))
}

/// `analyze` of the logs pooled.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnsembleAnalysis {
    pub dt_s: Option<f64>,
    #[serde(flatten)]
    pub identification: Identification,
    pub ensemble: Ensemble,
}

/// Identifies every axis of the logs pooled, with the `ensemble` block.
pub fn analyze_logs(logs: &[Member], o: &AnalyzeOptions) -> Result<EnsembleAnalysis, String> {
    let dt_s = common_interval(logs)?;
    let identification = analyze::identify(logs, o);
    let axes: Vec<PooledAxis> = identification
        .fits
        .iter()
        .filter_map(|(name, a)| Some(PooledAxis { axis: Axis::parse(name)?, nperseg: a.spectrum.nperseg, model: a.model_used().map(|(_, m)| m).or_else(|| a.fit.selected_model()) }))
        .collect();
    let ensemble = ensemble(logs, &axes, &o.psd);
    Ok(EnsembleAnalysis { dt_s, identification, ensemble })
}

/// `filter` of several logs: each log filtered with the ensemble's models.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnsembleFilter {
    pub per_log: Vec<FilterLog>,
    pub ensemble: Ensemble,
}

/// Filters each log with the models identified on the logs pooled (where the options leave
/// them open), with the `ensemble` block.
pub fn filter_logs(logs: &[Member], o: &FilterLogOptions) -> Result<EnsembleFilter, String> {
    let ao = o.analyze_options();
    let EnsembleAnalysis { identification, ensemble, .. } = analyze_logs(logs, &ao)?;
    let per_log = logs.iter().map(|l| filter_identified(l.summary.clone(), l.series, o, Some(&identification))).collect();
    Ok(EnsembleFilter { per_log, ensemble })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Groups by interval, in the order of their first logs: 1 s, 0.2 s (5 Hz as 1/5 and as
    /// 0.2 written differently), none.
    #[test]
    fn rate_groups_by_interval_in_input_order() {
        let g = rate_groups(&[Some(1.0), Some(0.2), Some(1.0), None, Some(1.0 / 5.0), Some(1.0 + 1e-12)]);
        assert_eq!(g, vec![vec![0, 2, 5], vec![1, 4], vec![3]]);
        assert!(rate_groups(&[]).is_empty());
    }

    /// The bias of σ² about a record's own mean against the direct double integral
    /// E[s²]/σ² = 1 − (1/T²)∫∫e^{−β|t−u|} dt du, evaluated numerically.
    #[test]
    fn own_mean_bias_is_the_double_integral() {
        for (beta, t) in [(0.01, 100.0), (0.002, 1800.0), (1.0, 3.0)] {
            let n = 2000;
            let h = t / n as f64;
            let mut s = 0.0;
            for i in 0..n {
                for j in 0..n {
                    s += (-beta * ((i as f64 - j as f64) * h).abs()).exp();
                }
            }
            let direct = -s * h * h / (t * t);
            let b = gm1_own_mean_bias(beta, t);
            assert!((b - direct).abs() < 2e-3 * direct.abs().max(1e-3), "{beta} {t}: {b} vs {direct}");
        }
    }
}
