//! Power spectral density by segment averaging (Bartlett, Welch), with χ² confidence bands and
//! log-spaced bins.
//!
//! # Conventions (the ones people trip on)
//! - **Density**: the core's `psd` is the paper's S(ω): **two-sided, per rad/s**, units x²·s,
//!   normalised so that the variance is (1/2π)∫_{−∞}^{∞} S(ω) dω. Numerically it equals the
//!   two-sided density per Hz. `psd_one_sided_per_hz` is scipy.signal.welch's
//!   `scaling='density'`: P(f) = 2·S(2πf) at interior bins; the DC bin and (even segment
//!   length) the Nyquist bin are not doubled. Both arrays come in every result.
//! - **Frequencies**: ω_k = 2πk/(L·Δt), k = 0..⌊L/2⌋ for segment length L (the same bins as
//!   scipy, DC included).
//! - **Per segment**: detrend (mean, least-squares line, or none), multiply by the window (the
//!   periodic "DFT-even" Hann w_n = ½ − ½cos(2πn/L) as scipy's `get_window('hann', L)`, or
//!   rectangular), real FFT X_k = Σ w_n x_n e^{−2πikn/L} (unnormalised, RustFFT's convention),
//!   then S_k = Δt |X_k|² / Σw_n². The estimate is the plain mean over all segments.
//! - **Gaps**: NaN samples mark missing epochs (see [`crate::grid::on_grid`]). The series is
//!   split into contiguous runs; segments lie inside one run and never straddle a gap; nothing
//!   is interpolated. Runs shorter than one segment and the tail of each run past its last
//!   segment are counted in `n_samples_unused`.
//! - **Bridged gaps** (only with `bridge_gaps_s = Some(S)`; without it nothing below happens):
//!   a gap of g missing samples (g·Δt seconds of missing time) between two measured samples is
//!   filled by linear interpolation between them, x_{a+i} = x_a + (x_b − x_a)·i/(g+1), when
//!   g·Δt ≤ S and the bridged samples stay at most 1 % of a segment: the gaps are taken in time
//!   order, and a gap is bridged only if every segment of the run being extended (segments at
//!   the run's start + j·step, length L) that overlaps it then holds at most ⌊L/100⌋ bridged
//!   samples in total (counted on that segment, this gap's and the earlier ones'); otherwise it
//!   stays a gap and a new run starts after it (`gaps_refused`). Segments then lie inside the
//!   runs so joined exactly as without bridging. The automatic segment length is chosen on the
//!   runs each candidate L gives. `n_samples`, `n_samples_used` count measured samples only;
//!   [`Bridged`] counts what was filled. A linear bridge is a low-pass: across a gap of g
//!   samples it keeps only what varies slowly over (g+1)·Δt (the interpolating kernel's power
//!   transfer is about sinc⁴(f·(g+1)·Δt)), so the bins above 1/(2·g·Δt) lose the bridged
//!   samples' share of the power weighted by the window, Σ_bridged w_n²/Σ w_n² per segment:
//!   about `mean_segment_share` (at most 1 %) when the bridges fall anywhere in the segments, up
//!   to 8/3 of it for Hann when they sit at segment centres (tests/bridge.rs measures it); the
//!   note [`crate::codes::WarningCode::GapsBridged`] says so.
//! - **Confidence**: the mean of K segment periodograms is taken as S·χ²_ν/ν with the
//!   equivalent degrees of freedom ν of the window and overlap (Percival & Walden 1993,
//!   eq. 292b, summed over runs): ν = 2K² / (K + 2 Σ_runs Σ_{m=1}^{K_r−1} (K_r − m) ρ(m)²),
//!   ρ(m) = Σ_n w_n w_{n+mS} / Σ w_n² for segment step S. The two-sided interval at level c is
//!   [ν Ŝ/χ²_ν((1+c)/2), ν Ŝ/χ²_ν((1−c)/2)]; DC and Nyquist bins (real-valued) have ν/2.
//!   `eps_r` is the paper's 1/√n_d; `eps_r_dof` = √(2/ν) is the normalised random error the
//!   window and overlap actually give.
//! - **Log bins** ([`Bins`]): frequencies (DC excluded) grouped into `bins_per_decade` bins per
//!   decade; each bin holds the linear mean of its members at their mean ω, with its degrees of
//!   freedom (ν per member, less the correlation of adjacent bins the window causes) and
//!   `log_bias` = E[ln(χ²_ν/ν)] = ψ(ν/2) − ln(ν/2), the bias of ln Ŝ that a fit of log S must
//!   subtract.

use realfft::{RealFftPlanner, RealToComplex};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF};
use std::fmt;
use std::sync::Arc;

use crate::codes::{Warning, WarningCode};

/// Segment window.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// Periodic (DFT-even) Hann, scipy's `get_window('hann', L)`.
    #[default]
    Hann,
    /// Rectangular (boxcar): the paper's Bartlett averaging.
    #[serde(alias = "rectangular", alias = "boxcar")]
    Rect,
}

/// What is removed from each segment before windowing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Detrend {
    #[default]
    #[serde(alias = "constant")]
    Mean,
    Linear,
    None,
}

impl Detrend {
    pub fn name(self) -> &'static str {
        match self {
            Detrend::Mean => "mean",
            Detrend::Linear => "linear",
            Detrend::None => "none",
        }
    }
}

impl Window {
    /// Correlation of periodogram values j bins apart for a locally flat spectrum, in closed
    /// form: the DFT of the periodic Hann's w² is nonzero only at 0, ±1, ±2 (3/8, −1/4, 1/16 of
    /// L), so ρ²(1) = 4/9, ρ²(2) = 1/36 and 0 beyond; the rectangular window's is 0 for j ≥ 1.
    /// (`bin_rho2` computes the same from the weights; a test holds them equal.)
    pub fn bin_rho2(self, j: usize) -> f64 {
        match (self, j) {
            (_, 0) => 1.0,
            (Window::Hann, 1) => 4.0 / 9.0,
            (Window::Hann, 2) => 1.0 / 36.0,
            _ => 0.0,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Rect => "rect",
        }
    }
    /// The L window weights.
    pub fn weights(self, l: usize) -> Vec<f64> {
        match self {
            Window::Rect => vec![1.0; l],
            Window::Hann => (0..l).map(|n| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * n as f64 / l as f64).cos()).collect(),
        }
    }
}

/// Options of [`welch`]. Give at most one of `nperseg` and `n_segments`; with neither, the
/// segment length is the largest power of two that gives at least 8 segments (at least 16
/// samples).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PsdOptions {
    /// Segment length L in samples.
    pub nperseg: Option<usize>,
    /// Wanted number of segments n_d: the longest L that gives at least this many.
    pub n_segments: Option<usize>,
    /// Overlap as a fraction of L in [0, 1): noverlap = ⌊overlap·L⌋ (0.5 gives scipy's L//2).
    pub overlap: f64,
    /// Overlap in samples; overrides `overlap`.
    pub noverlap: Option<usize>,
    pub window: Window,
    pub detrend: Detrend,
    /// Two-sided confidence level of `ci_low`/`ci_high`.
    pub confidence: f64,
    /// Log bins per decade (0: no bins).
    pub bins_per_decade: usize,
    /// Bridge gaps of at most this many seconds of missing time by linear interpolation,
    /// within 1 % of a segment (module docs, "Bridged gaps"); absent: nothing is interpolated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bridge_gaps_s: Option<f64>,
}

impl Default for PsdOptions {
    fn default() -> Self {
        PsdOptions {
            nperseg: None,
            n_segments: None,
            overlap: 0.5,
            noverlap: None,
            window: Window::Hann,
            detrend: Detrend::Mean,
            confidence: 0.95,
            bins_per_decade: 10,
            bridge_gaps_s: None,
        }
    }
}

/// Why a PSD could not be computed; each variant carries what was wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum PsdError {
    /// The sampling interval is not a positive finite number.
    BadInterval(f64),
    /// An option is out of range (the message names it).
    BadOption(String),
    /// No run of consecutive samples is as long as one segment.
    TooShort { longest_run: usize, nperseg: usize },
}

impl fmt::Display for PsdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PsdError::BadInterval(dt) => write!(f, "the sampling interval must be a positive number of seconds, not {dt}"),
            PsdError::BadOption(m) => f.write_str(m),
            PsdError::TooShort { longest_run, nperseg } => write!(
                f,
                "the longest run without gaps has {longest_run} samples, fewer than one segment of {nperseg}; use shorter segments"
            ),
        }
    }
}

impl std::error::Error for PsdError {}

/// Log-spaced bins of a PSD (DC excluded), columnar.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Bins {
    /// Mean angular frequency of the members, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Linear mean of the members' S (two-sided, per rad/s).
    pub psd: Vec<f64>,
    pub ci_low: Vec<f64>,
    pub ci_high: Vec<f64>,
    /// Equivalent degrees of freedom of the bin mean.
    pub dof: Vec<f64>,
    /// Number of FFT bins averaged.
    pub count: Vec<usize>,
    /// E[ln(χ²_ν/ν)] = ψ(ν/2) − ln(ν/2): subtract from ln(psd) for an unbiased log.
    pub log_bias: Vec<f64>,
}

/// A PSD estimate, columnar (see the module docs for every convention).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Psd {
    pub convention: &'static str,
    pub dt_s: f64,
    pub nperseg: usize,
    pub noverlap: usize,
    pub window: Window,
    pub detrend: Detrend,
    pub confidence: f64,
    /// n_d: segments averaged, over all runs.
    pub n_segments: usize,
    /// Contiguous runs between gaps, and how many of them held at least one segment.
    pub n_runs: usize,
    pub n_runs_used: usize,
    /// Finite samples; those inside at least one segment; the rest.
    pub n_samples: usize,
    pub n_samples_used: usize,
    pub n_samples_unused: usize,
    /// Missing samples (NaN) in the input.
    pub n_gap_samples: usize,
    /// Equivalent degrees of freedom of interior bins (DC and Nyquist: half).
    pub dof: f64,
    /// The paper's ε_r = 1/√n_d.
    pub eps_r: f64,
    /// √(2/ν): the normalised random error with the window and overlap used.
    pub eps_r_dof: f64,
    /// Frequency resolution 2π/(L Δt), rad/s.
    pub resolution_rad_s: f64,
    /// Mean over segments of the variance of the detrended samples (x² units).
    pub variance: f64,
    /// (1/2π)∫S dω over the two-sided band, as the discrete sum: equals `variance` exactly
    /// for the rectangular window.
    pub integral: f64,
    pub omega_rad_s: Vec<f64>,
    pub freq_hz: Vec<f64>,
    /// S(ω), two-sided, per rad/s (x²·s).
    pub psd: Vec<f64>,
    /// P(f), one-sided, per Hz (x²/Hz), as scipy.signal.welch.
    pub psd_one_sided_per_hz: Vec<f64>,
    /// Confidence bounds of `psd`.
    pub ci_low: Vec<f64>,
    pub ci_high: Vec<f64>,
    pub bins: Bins,
    /// What set `nperseg`.
    pub nperseg_limited_by: SegmentLimit,
    /// What bridging filled; absent without `bridge_gaps_s`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bridged: Option<Bridged>,
}

pub const CONVENTION: &str = "psd: S(omega), two-sided, per rad/s (x^2*s), variance = (1/2pi) * integral of S over all omega; psd_one_sided_per_hz: P(f) = 2*S(2*pi*f) except at DC and Nyquist (scipy.signal.welch density)";

/// Contiguous runs of finite samples, as (start, length).
pub fn runs(x: &[f64]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, v) in x.iter().enumerate() {
        match (v.is_finite(), start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, i - s));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, x.len() - s));
    }
    out
}

fn segments_in(len: usize, l: usize, step: usize) -> usize {
    if len < l {
        0
    } else {
        (len - l) / step + 1
    }
}

fn noverlap_for(o: &PsdOptions, l: usize) -> usize {
    o.noverlap.unwrap_or((o.overlap * l as f64).floor() as usize)
}

/// The segment step for length `l` (at least 1, even for an overlap that `welch` refuses).
fn step_for(o: &PsdOptions, l: usize) -> usize {
    (l - noverlap_for(o, l).min(l - 1)).max(1)
}

/// What set the segment length: the option given, or what stopped the automatic choice from
/// doubling it (the stable codes of `nperseg_limited_by`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentLimit {
    /// `nperseg` was given.
    Nperseg,
    /// `n_segments` was given: the longest L that gives that many.
    NSegments,
    /// The record: even without its gaps, twice the length would give fewer than 8 segments
    /// (or the record is shorter than 16 samples).
    Record,
    /// The runs between gaps: the record without gaps would allow twice the length, its runs
    /// (after any bridging) do not give 8 segments of it.
    RunsBetweenGaps,
    /// `analyze` lengthened the automatic segments while the fitted β sat below twice the
    /// lowest frequency fitted (and at least four segments remained).
    LengthenedForFit,
}

impl SegmentLimit {
    pub const ALL: [SegmentLimit; 5] =
        [SegmentLimit::Nperseg, SegmentLimit::NSegments, SegmentLimit::Record, SegmentLimit::RunsBetweenGaps, SegmentLimit::LengthenedForFit];
}

/// The segment length the options ask for and what limited it, given the run lengths that
/// each candidate length gives (they depend on it only when gaps are bridged); `records` holds,
/// per record, the number of samples from its first measured one to its last.
fn choose_nperseg(o: &PsdOptions, run_lens: impl Fn(usize) -> Vec<usize>, records: &[usize]) -> Result<(usize, SegmentLimit), PsdError> {
    let record = records.iter().copied().max().unwrap_or(0);
    let total = |l: usize, lens: &[usize]| -> usize { lens.iter().map(|&r| segments_in(r, l, step_for(o, l))).sum() };
    let longest = |lens: &[usize]| lens.iter().copied().max().unwrap_or(0);
    if let Some(l) = o.nperseg {
        return Ok((l, SegmentLimit::Nperseg));
    }
    let wanted = o.n_segments.unwrap_or(8).max(1);
    if let Some(k) = o.n_segments {
        // Largest L with at least k segments, by bisection (the count falls as L grows; with
        // bridging only nearly so, and the L found gives at least k).
        let enough = |l: usize| total(l, &run_lens(l)) >= k;
        let (mut lo, mut hi) = (2usize, record.max(2));
        if !enough(lo) {
            return Err(PsdError::BadOption(format!("n_segments = {k} is more than segments of 2 samples give")));
        }
        while lo < hi {
            let mid = lo + (hi - lo).div_ceil(2);
            if enough(mid) {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        return Ok((lo, SegmentLimit::NSegments));
    }
    let allows = |l: usize, lens: &[usize]| l <= longest(lens) && total(l, lens) >= wanted;
    let mut l = 16usize;
    while allows(l * 2, &run_lens(l * 2)) {
        l *= 2;
    }
    let longest_run = longest(&run_lens(l));
    // Shorter than the minimum of 16 (the longest run is taken), or not doubled.
    let by_record = if l > longest_run { longest_run >= record } else { !allows(l * 2, records) };
    let limit = if by_record { SegmentLimit::Record } else { SegmentLimit::RunsBetweenGaps };
    Ok((l.min(longest_run.max(2)), limit))
}

/// What bridging filled, in a [`Psd`] (present whenever `bridge_gaps_s` was given).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bridged {
    /// The option: longest gap bridged, seconds of missing time.
    pub limit_s: f64,
    /// Gaps filled, and the samples filled in them (all of them, in segments or not).
    pub gaps: usize,
    pub samples: usize,
    /// Filled samples inside at least one segment.
    pub samples_in_segments: usize,
    /// The longest gap filled, g·Δt seconds (0 when none).
    pub max_gap_s: f64,
    /// Gaps short enough that were not filled because a segment would have held more than 1 %
    /// of bridged samples.
    pub gaps_refused: usize,
    /// The largest share of bridged samples in one segment (at most 0.01), and the mean share
    /// over all segments: about how much the bins above `biased_above_rad_s` are biased low
    /// (weighted by the window: up to 8/3 of it for bridges at Hann segments' centres).
    pub max_segment_share: f64,
    pub mean_segment_share: f64,
    /// 2π/(2·max_gap_s): above this the bridges removed power (0 when nothing was filled).
    pub biased_above_rad_s: f64,
    /// `gaps_bridged`, when something was filled.
    pub note: Option<Warning>,
}

/// A gap filled: its first missing sample and how many.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bridge {
    start: usize,
    len: usize,
}

/// The runs the segments lie in (start, length) when the gaps of at most `max_gap` samples
/// between the measured runs `rs` are bridged for segments of `l` samples every `step` (module
/// docs, "Bridged gaps"), the bridges, and how many short gaps the 1 % rule refused.
fn bridged_runs(rs: &[(usize, usize)], max_gap: usize, l: usize, step: usize) -> (Vec<(usize, usize)>, Vec<Bridge>, usize) {
    let per_segment = l / 100;
    let (mut out, mut bridges, mut refused) = (Vec::new(), Vec::new(), 0usize);
    let Some(&(first, first_len)) = rs.first() else { return (out, bridges, 0) };
    let (mut start, mut end) = (first, first + first_len);
    // Index in `bridges` of the current run's first bridge.
    let mut run_bridges = 0usize;
    for &(s, len) in &rs[1..] {
        let gap = Bridge { start: end, len: s - end };
        let mut ok = gap.len <= max_gap && gap.len <= per_segment;
        if ok {
            // Segments of this run overlapping the gap: offsets start + j·step with
            // offset ≤ gap end − 1 and offset + l > gap start.
            let last = (gap.start + gap.len - 1 - start) / step;
            let first_j = (gap.start + 1).saturating_sub(start + l).div_ceil(step);
            for j in first_j..=last {
                let (a, b) = (start + j * step, start + j * step + l);
                // This gap's samples in the segment, and the run's earlier bridges' (in time
                // order: from the latest back to the first that ends before the segment).
                let overlap = |g: &Bridge| (g.start + g.len).min(b).saturating_sub(g.start.max(a));
                let earlier: usize = bridges[run_bridges..].iter().rev().take_while(|g| g.start + g.len > a).map(overlap).sum();
                let held = overlap(&gap) + earlier;
                if held > per_segment {
                    ok = false;
                    break;
                }
            }
        }
        if ok {
            bridges.push(gap);
        } else {
            refused += usize::from(gap.len <= max_gap);
            out.push((start, end - start));
            start = s;
            run_bridges = bridges.len();
        }
        end = s + len;
    }
    out.push((start, end - start));
    (out, bridges, refused)
}

/// Refuses options no spectrum can be made with ([`welch`] checks them first; callers that
/// run several spectra check them once, before reading).
pub fn validate(o: &PsdOptions) -> Result<(), PsdError> {
    if o.nperseg.is_some() && o.n_segments.is_some() {
        return Err(PsdError::BadOption("give nperseg or n_segments, not both".into()));
    }
    if matches!(o.nperseg, Some(l) if l < 2) {
        return Err(PsdError::BadOption("nperseg must be at least 2".into()));
    }
    if matches!(o.n_segments, Some(0)) {
        return Err(PsdError::BadOption("n_segments must be at least 1".into()));
    }
    if !(o.overlap.is_finite() && (0.0..1.0).contains(&o.overlap)) {
        return Err(PsdError::BadOption(format!("overlap must be a fraction in [0, 1), not {}", o.overlap)));
    }
    if matches!(o.bridge_gaps_s, Some(g) if !(g.is_finite() && g >= 0.0)) {
        return Err(PsdError::BadOption(format!("bridge_gaps_s must be a number of seconds ≥ 0, not {}", o.bridge_gaps_s.unwrap_or_default())));
    }
    if !(o.confidence > 0.0 && o.confidence < 1.0) {
        return Err(PsdError::BadOption(format!("confidence must be in (0, 1), not {}", o.confidence)));
    }
    Ok(())
}

/// Reusable FFT plan and buffers for one segment length.
pub struct Welch {
    l: usize,
    fft: Arc<dyn RealToComplex<f64>>,
    w: Vec<f64>,
    wss: f64,
    input: Vec<f64>,
    spectrum: Vec<realfft::num_complex::Complex<f64>>,
    scratch: Vec<realfft::num_complex::Complex<f64>>,
    detrend: Detrend,
    /// Sum of |X_k|² over segments.
    acc: Vec<f64>,
    /// Sum of the segments' detrended variances.
    var_acc: f64,
    count: usize,
}

impl Welch {
    pub fn new(l: usize, window: Window, detrend: Detrend) -> Self {
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(l);
        let w = window.weights(l);
        let wss = w.iter().map(|v| v * v).sum();
        Welch {
            l,
            input: fft.make_input_vec(),
            spectrum: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
            w,
            wss,
            detrend,
            acc: vec![0.0; l / 2 + 1],
            var_acc: 0.0,
            count: 0,
        }
    }

    /// Adds the periodograms of the `k` segments of `run` that start every `step` samples (each
    /// of length L, all finite). The detrending sums and the variances of up to [`GROUP`]
    /// segments are taken in one pass, each in its own accumulator in the order of its samples
    /// (so each segment's numbers are those of one segment alone), which keeps the adders busy
    /// instead of waiting on one running sum; then each segment is windowed and transformed.
    pub fn add_run(&mut self, run: &[f64], k: usize, step: usize) {
        let l = self.l;
        for first in (0..k).step_by(GROUP) {
            let starts: Vec<usize> = (first..k.min(first + GROUP)).map(|j| j * step).collect();
            let segs: Vec<&[f64]> = starts.iter().map(|&a| &run[a..a + l]).collect();
            let trends = self.trends(&segs);
            let vars = variances(&segs, &trends);
            for ((seg, &(a, b)), ss) in segs.iter().zip(&trends).zip(vars) {
                self.var_acc += ss / l as f64;
                self.transform(seg, a, b);
            }
        }
    }

    /// The detrending line x ≈ a + b (n − n̄), n̄ = (L−1)/2, of each segment (b = 0 but for a
    /// linear detrend; a = b = 0 for none): least squares.
    fn trends(&self, segs: &[&[f64]]) -> Vec<(f64, f64)> {
        let lf = self.l as f64;
        let nbar = (lf - 1.0) / 2.0;
        match self.detrend {
            Detrend::None => vec![(0.0, 0.0); segs.len()],
            Detrend::Mean => sums(segs, -0.0, |_, v| v).into_iter().map(|s| (s / lf, 0.0)).collect(),
            Detrend::Linear => {
                let sxx = lf * (lf * lf - 1.0) / 12.0;
                let sxy = sums(segs, 0.0, |n, v| (n as f64 - nbar) * v);
                sums(segs, -0.0, |_, v| v).into_iter().zip(sxy).map(|(s, sxy)| (s / lf, if sxx > 0.0 { sxy / sxx } else { 0.0 })).collect()
            }
        }
    }

    /// Adds the periodogram of one segment, detrended by a + b (n − n̄) and windowed.
    fn transform(&mut self, seg: &[f64], a: f64, b: f64) {
        let nbar = (self.l as f64 - 1.0) / 2.0;
        for (n, ((dst, &v), &w)) in self.input.iter_mut().zip(seg).zip(&self.w).enumerate() {
            *dst = detrended(v, n, a, b, nbar) * w;
        }
        // Lengths match by construction: the buffers come from the plan.
        let _ = self.fft.process_with_scratch(&mut self.input, &mut self.spectrum, &mut self.scratch);
        for (acc, c) in self.acc.iter_mut().zip(&self.spectrum) {
            *acc += c.norm_sqr();
        }
        self.count += 1;
    }
}

/// Segments whose sums [`Welch::add_run`] takes in one pass.
const GROUP: usize = 8;

/// Sample n of a segment less its trend a + b (n − n̄).
#[inline(always)]
fn detrended(v: f64, n: usize, a: f64, b: f64, nbar: f64) -> f64 {
    v - a - b * (n as f64 - nbar)
}

/// Σₙ f(n, segₙ) of each segment (all of one length), each summed from `init` in the order of n
/// (−0 is where `Iterator::sum` starts), the segments side by side.
fn sums(segs: &[&[f64]], init: f64, f: impl Fn(usize, f64) -> f64) -> Vec<f64> {
    let mut acc = [init; GROUP];
    let l = segs.first().map_or(0, |s| s.len());
    for n in 0..l {
        for (a, s) in acc.iter_mut().zip(segs) {
            *a += f(n, s[n]);
        }
    }
    acc[..segs.len()].to_vec()
}

/// Σₙ dₙ² of each segment's detrended samples dₙ, summed from 0 in the order of n.
fn variances(segs: &[&[f64]], trends: &[(f64, f64)]) -> Vec<f64> {
    let l = segs.first().map_or(0, |s| s.len());
    let nbar = (l as f64 - 1.0) / 2.0;
    let mut acc = [0.0f64; GROUP];
    for n in 0..l {
        for ((a, s), &(ta, tb)) in acc.iter_mut().zip(segs).zip(trends) {
            let d = detrended(s[n], n, ta, tb, nbar);
            *a += d * d;
        }
    }
    acc[..segs.len()].to_vec()
}

/// Periodogram correlation of segments m steps apart, ρ(m) = Σ w_n w_{n+mS} / Σ w².
fn overlap_rho(w: &[f64], shift: usize) -> f64 {
    if shift >= w.len() {
        return 0.0;
    }
    let wss: f64 = w.iter().map(|v| v * v).sum();
    w.iter().zip(&w[shift..]).map(|(a, b)| a * b).sum::<f64>() / wss
}

/// Correlation of periodogram values j bins apart for a locally flat spectrum:
/// |Σ w_n² e^{−2πijn/L}|² / (Σ w_n²)².
pub fn bin_rho2(w: &[f64], j: usize) -> f64 {
    let l = w.len() as f64;
    let (mut re, mut im, mut s) = (0.0, 0.0, 0.0);
    for (n, v) in w.iter().enumerate() {
        let p = v * v;
        let ang = -2.0 * std::f64::consts::PI * (j as f64) * (n as f64) / l;
        re += p * ang.cos();
        im += p * ang.sin();
        s += p;
    }
    (re * re + im * im) / (s * s)
}

fn chi2_interval(nu: f64, confidence: f64) -> (f64, f64) {
    // Multipliers of Ŝ: [ν/χ²_ν((1+c)/2), ν/χ²_ν((1−c)/2)].
    match ChiSquared::new(nu) {
        Ok(d) => {
            let a = (1.0 - confidence) / 2.0;
            (nu / d.inverse_cdf(1.0 - a), nu / d.inverse_cdf(a))
        }
        Err(_) => (f64::NAN, f64::NAN),
    }
}

/// ψ(ν/2) − ln(ν/2): E[ln(χ²_ν/ν)].
pub fn log_chi2_bias(nu: f64) -> f64 {
    statrs::function::gamma::digamma(nu / 2.0) - (nu / 2.0).ln()
}

/// Welch (Hann, overlap) or Bartlett (rectangular, no overlap) PSD of `x` sampled every
/// `dt_s` seconds; NaN samples are gaps. See the module docs for the conventions.
pub fn welch(x: &[f64], dt_s: f64, o: &PsdOptions) -> Result<Psd, PsdError> {
    welch_records(&[x], dt_s, o)
}

/// The Welch PSD of an ensemble of records of one interval (each on its own grid, NaN = gap):
/// the segments of every record, which never straddle two records as they never straddle a
/// gap, averaged together, so that `n_segments`, the degrees of freedom and the bands count all
/// of them (runs of different records are as independent as runs between gaps). Gaps are
/// bridged within a record only. One record is [`welch`].
pub fn welch_records(records: &[&[f64]], dt_s: f64, o: &PsdOptions) -> Result<Psd, PsdError> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(PsdError::BadInterval(dt_s));
    }
    validate(o)?;
    // The records end to end; runs, bridges and segments index into this, within one record.
    let joined: std::borrow::Cow<[f64]> = match records {
        [one] => std::borrow::Cow::Borrowed(*one),
        _ => std::borrow::Cow::Owned(records.concat()),
    };
    let x: &[f64] = &joined;
    let mut per_record = Vec::with_capacity(records.len());
    let mut offset = 0;
    for r in records {
        per_record.push(runs(r).into_iter().map(|(s, len)| (s + offset, len)).collect::<Vec<_>>());
        offset += r.len();
    }
    let measured: Vec<(usize, usize)> = per_record.concat();
    let spans: Vec<usize> = per_record.iter().map(|rs| rs.last().map_or(0, |&(s, len)| s + len - rs[0].0)).collect();
    // Longest gap bridged, in samples (the small tolerance keeps 0.3 s / 0.1 s at 3).
    let max_gap = o.bridge_gaps_s.map(|s| (s / dt_s + 1e-9).floor() as usize);
    let layout = |l: usize| match max_gap {
        Some(g) if l >= 2 => per_record.iter().fold((Vec::new(), Vec::new(), 0), |(mut rs, mut bs, n), r| {
            let (r, b, refused) = bridged_runs(r, g, l, step_for(o, l));
            rs.extend(r);
            bs.extend(b);
            (rs, bs, n + refused)
        }),
        _ => (measured.clone(), Vec::new(), 0),
    };
    let lens_of = |rs: &[(usize, usize)]| -> Vec<usize> { rs.iter().map(|r| r.1).collect() };
    let (l, limited_by) = choose_nperseg(o, |l| lens_of(&layout(l).0), &spans)?;
    let (rs, bridges, refused) = layout(l);
    let longest = rs.iter().map(|r| r.1).max().unwrap_or(0);
    if l < 2 || longest < l {
        return Err(PsdError::TooShort { longest_run: longest, nperseg: l.max(2) });
    }
    let noverlap = noverlap_for(o, l);
    if noverlap >= l {
        return Err(PsdError::BadOption(format!("noverlap = {noverlap} must be less than nperseg = {l}")));
    }
    let step = l - noverlap;
    // The series with the bridges filled, and the running count of bridged samples.
    let mut filled = Vec::new();
    let mut bridged_before = Vec::new();
    if !bridges.is_empty() {
        filled = x.to_vec();
        let mut is_bridged = vec![false; x.len()];
        for g in &bridges {
            let (xa, xb) = (x[g.start - 1], x[g.start + g.len]);
            for i in 0..g.len {
                filled[g.start + i] = xa + (xb - xa) * (i + 1) as f64 / (g.len + 1) as f64;
                is_bridged[g.start + i] = true;
            }
        }
        bridged_before = std::iter::once(0).chain(is_bridged.iter().scan(0usize, |c, &b| { *c += usize::from(b); Some(*c) })).collect();
    }
    let data: &[f64] = if bridges.is_empty() { x } else { &filled };
    let bridged_in = |a: usize, b: usize| if bridged_before.is_empty() { 0 } else { bridged_before[b] - bridged_before[a] };
    let mut wl = Welch::new(l, o.window, o.detrend);
    let (mut used, mut bridged_used, mut share_max, mut share_sum) = (0usize, 0usize, 0.0f64, 0.0f64);
    let mut per_run = Vec::new();
    for &(s, len) in &rs {
        let k = segments_in(len, l, step);
        if k == 0 {
            continue;
        }
        wl.add_run(&data[s..], k, step);
        for j in 0..k {
            let a = s + j * step;
            let share = bridged_in(a, a + l) as f64 / l as f64;
            share_max = share_max.max(share);
            share_sum += share;
        }
        let covered = (k - 1) * step + l;
        let b = bridged_in(s, s + covered);
        used += covered - b;
        bridged_used += b;
        per_run.push(k);
    }
    let k_total = wl.count;
    let kf = k_total as f64;
    // Equivalent degrees of freedom (Percival & Walden eq. 292b, runs independent).
    let rho2: Vec<f64> = (1..per_run.iter().copied().max().unwrap_or(1)).map(|m| overlap_rho(&wl.w, m * step).powi(2)).collect();
    let mut corr = 0.0;
    for &kr in &per_run {
        for m in 1..kr {
            if rho2[m - 1] < 1e-16 {
                break;
            }
            corr += (kr - m) as f64 * rho2[m - 1];
        }
    }
    let nu = 2.0 * kf * kf / (kf + 2.0 * corr);
    let nb = l / 2 + 1;
    let scale = dt_s / (wl.wss * kf);
    let psd: Vec<f64> = wl.acc.iter().map(|a| a * scale).collect();
    let edge = |k: usize| k == 0 || (l % 2 == 0 && k == l / 2);
    let d_omega = 2.0 * std::f64::consts::PI / (l as f64 * dt_s);
    let omega: Vec<f64> = (0..nb).map(|k| k as f64 * d_omega).collect();
    let freq: Vec<f64> = (0..nb).map(|k| k as f64 / (l as f64 * dt_s)).collect();
    let one_sided: Vec<f64> = psd.iter().enumerate().map(|(k, s)| if edge(k) { *s } else { 2.0 * s }).collect();
    let (lo_i, hi_i) = chi2_interval(nu, o.confidence);
    let (lo_e, hi_e) = chi2_interval(nu / 2.0, o.confidence);
    let ci_low = psd.iter().enumerate().map(|(k, s)| s * if edge(k) { lo_e } else { lo_i }).collect();
    let ci_high = psd.iter().enumerate().map(|(k, s)| s * if edge(k) { hi_e } else { hi_i }).collect();
    let integral = one_sided.iter().sum::<f64>() / (l as f64 * dt_s);
    let n_samples = measured.iter().map(|r| r.1).sum();
    let bins = if o.bins_per_decade > 0 { log_bins(&omega, &psd, nu, l, o.window, o.bins_per_decade, o.confidence) } else { Bins::default() };
    let bridged = o.bridge_gaps_s.map(|limit_s| {
        let samples: usize = bridges.iter().map(|g| g.len).sum();
        // g·Δt rounded to 1e-9 s, so that 3 × 0.1 s reads 0.3 s.
        let max_gap_s = (bridges.iter().map(|g| g.len).max().unwrap_or(0) as f64 * dt_s * 1e9).round() / 1e9;
        let biased_above_rad_s = if max_gap_s > 0.0 { std::f64::consts::PI / max_gap_s } else { 0.0 };
        let mean_segment_share = share_sum / kf;
        let note = (!bridges.is_empty()).then(|| {
            Warning::new(WarningCode::GapsBridged, format!(
                "{} gaps ({samples} samples, the longest {max_gap_s} s) were filled by linear interpolation, which keeps only what varies slowly across a gap: the bins above 1/(2·{max_gap_s} s) ({}) are biased low by about the bridged share of the segments weighted by the window, {} % on average unweighted (at most {} % in one; a bridge at a Hann segment's centre weighs up to 8/3 of its count, at its ends nothing)",
                bridges.len(),
                crate::units::rate(biased_above_rad_s, "rad/s"),
                crate::units::significant(100.0 * mean_segment_share, 3),
                crate::units::significant(100.0 * share_max, 3)
            ))
        });
        Bridged {
            limit_s,
            gaps: bridges.len(),
            samples,
            samples_in_segments: bridged_used,
            max_gap_s,
            gaps_refused: refused,
            max_segment_share: share_max,
            mean_segment_share,
            biased_above_rad_s,
            note,
        }
    });
    Ok(Psd {
        convention: CONVENTION,
        dt_s,
        nperseg: l,
        noverlap,
        window: o.window,
        detrend: o.detrend,
        confidence: o.confidence,
        n_segments: k_total,
        n_runs: rs.len(),
        n_runs_used: per_run.len(),
        n_samples,
        n_samples_used: used,
        n_samples_unused: n_samples - used,
        n_gap_samples: x.len() - n_samples,
        dof: nu,
        eps_r: 1.0 / kf.sqrt(),
        eps_r_dof: (2.0 / nu).sqrt(),
        resolution_rad_s: d_omega,
        variance: wl.var_acc / kf,
        integral,
        omega_rad_s: omega,
        freq_hz: freq,
        psd,
        psd_one_sided_per_hz: one_sided,
        ci_low,
        ci_high,
        bins,
        nperseg_limited_by: limited_by,
        bridged,
    })
}

/// One log-spaced bin: the FFT bins k..k + count, their mean ω and S (two-sided per rad/s),
/// and the degrees of freedom of that mean.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogBin {
    pub k: usize,
    pub count: usize,
    pub omega_rad_s: f64,
    pub psd: f64,
    pub dof: f64,
}

/// Groups the FFT bins k ≥ `k0` with ω ≤ `omega_max` into `per_decade` bins per decade
/// (counted from bin k0). Each FFT bin has ν degrees of freedom; the mean of m adjacent ones has
/// ν m²/c with c = m + 2Σ_d (m − d)ρ²(d), ρ² the window's bin correlation; a Nyquist bin alone
/// (real-valued) has ν/2. Shared by the PSD's display bins and the fit's bins.
pub fn log_bin_groups(omega: &[f64], psd: &[f64], nu: f64, nperseg: usize, window: Window, k0: usize, per_decade: usize, omega_max: f64) -> Vec<LogBin> {
    let mut out = Vec::new();
    if omega.len() <= k0 {
        return out;
    }
    let rho2: Vec<f64> = (0..3.min(nperseg)).map(|j| window.bin_rho2(j)).collect();
    let first = omega[k0];
    let per = per_decade.max(1) as f64;
    let edge_of = |k: usize| ((omega[k] / first).log10() * per + 1e-9).floor() as i64;
    let mut k = k0;
    while k < omega.len() && omega[k] <= omega_max {
        let e = edge_of(k);
        let mut j = k;
        while j < omega.len() && edge_of(j) == e && omega[j] <= omega_max {
            j += 1;
        }
        let m = j - k;
        let mf = m as f64;
        let mut c = mf;
        for (d, r) in rho2.iter().enumerate().skip(1).take(m.saturating_sub(1)) {
            c += 2.0 * (mf - d as f64) * r;
        }
        // Var of the mean of m bins = (S²·2/ν)·c/m²; so ν_bin = ν m²/c.
        let nyq_only = m == 1 && nperseg % 2 == 0 && k == nperseg / 2;
        out.push(LogBin {
            k,
            count: m,
            omega_rad_s: omega[k..j].iter().sum::<f64>() / mf,
            psd: psd[k..j].iter().sum::<f64>() / mf,
            dof: if nyq_only { nu / 2.0 } else { nu * mf * mf / c },
        });
        k = j;
    }
    out
}

/// Groups interior frequencies (and Nyquist) into log-spaced bins.
fn log_bins(omega: &[f64], psd: &[f64], nu: f64, nperseg: usize, window: Window, per_decade: usize, confidence: f64) -> Bins {
    let mut b = Bins::default();
    for g in log_bin_groups(omega, psd, nu, nperseg, window, 1, per_decade, f64::INFINITY) {
        let (lo, hi) = chi2_interval(g.dof, confidence);
        b.omega_rad_s.push(g.omega_rad_s);
        b.psd.push(g.psd);
        b.ci_low.push(g.psd * lo);
        b.ci_high.push(g.psd * hi);
        b.dof.push(g.dof);
        b.count.push(g.count);
        b.log_bias.push(log_chi2_bias(g.dof));
    }
    b
}

/// Two-sided PSD per rad/s of a sampled first-order Gauss–Markov process (variance σ²,
/// Ψ = e^{−βΔt}) at angular frequency ω: the aliased spectrum
/// S_d(ω) = Δt σ² (1 − Ψ²)/(1 − 2Ψ cos ωΔt + Ψ²), which the continuous 2σ²β/(ω² + β²) only
/// approaches for ω ≪ π/Δt.
pub fn gm1_sampled_psd(sigma_m: f64, beta_per_s: f64, dt_s: f64, omega_rad_s: f64) -> f64 {
    // 1 − 2Ψcos ωΔt + Ψ² = (1 − Ψ)² + 4Ψ sin²(ωΔt/2), with 1 − Ψ by expm1: no cancellation
    // when βΔt and ωΔt are small.
    let one_minus_psi = -(-beta_per_s * dt_s).exp_m1();
    let psi = 1.0 - one_minus_psi;
    let s = (omega_rad_s * dt_s / 2.0).sin();
    dt_s * sigma_m * sigma_m * one_minus_psi * (1.0 + psi) / (one_minus_psi * one_minus_psi + 4.0 * psi * s * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_split_at_nan() {
        let n = f64::NAN;
        assert_eq!(runs(&[1.0, 2.0, n, 3.0, n, n, 4.0, 5.0, 6.0]), vec![(0, 2), (3, 1), (6, 3)]);
        assert_eq!(runs(&[n, n]), vec![]);
    }

    #[test]
    fn hann_overlap_half_dof() {
        // Periodic Hann at 50 % overlap: over the L/2 overlapping samples w_n w_{n+L/2} =
        // sin²cos² = sin²(2πn/L)/4 sums to L/16, and w² = sin⁴ sums to 3L/8 over the segment,
        // so ρ(1) = 1/6 and ρ² = 1/36 ≈ 0.028 (Percival & Walden's figure for Hann).
        let w = Window::Hann.weights(1024);
        let r = overlap_rho(&w, 512);
        assert!((r - 1.0 / 6.0).abs() < 1e-12, "{r}");
        // Adjacent-bin correlation of a Hann periodogram: (2/3)² (W² transform at lag 1).
        assert!((bin_rho2(&w, 1) - 4.0 / 9.0).abs() < 1e-9);
        assert!((bin_rho2(&w, 2) - 1.0 / 36.0).abs() < 1e-9);
        assert!(bin_rho2(&Window::Rect.weights(64), 1) < 1e-20);
        for l in [16, 999, 1024] {
            for win in [Window::Hann, Window::Rect] {
                for j in 0..6 {
                    assert!((bin_rho2(&win.weights(l), j) - win.bin_rho2(j)).abs() < 1e-12, "{win:?} L={l} j={j}");
                }
            }
        }
    }

    /// `nperseg_limited_by`'s codes are a JSON contract (the page matches on them): frozen.
    #[test]
    fn segment_limit_codes_are_frozen() {
        for (i, &c) in SegmentLimit::ALL.iter().enumerate() {
            let at = match c {
                SegmentLimit::Nperseg => 0,
                SegmentLimit::NSegments => 1,
                SegmentLimit::Record => 2,
                SegmentLimit::RunsBetweenGaps => 3,
                SegmentLimit::LengthenedForFit => 4,
            };
            assert_eq!(at, i, "{c:?}");
        }
        let codes: Vec<String> = SegmentLimit::ALL.iter().map(|c| serde_json::to_value(c).unwrap().as_str().unwrap().to_owned()).collect();
        assert_eq!(codes, ["nperseg", "n_segments", "record", "runs_between_gaps", "lengthened_for_fit"]);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let x = vec![1.0; 100];
        assert!(matches!(welch(&x, 0.0, &PsdOptions::default()), Err(PsdError::BadInterval(_))));
        let o = PsdOptions { nperseg: Some(200), ..Default::default() };
        assert_eq!(welch(&x, 1.0, &o), Err(PsdError::TooShort { longest_run: 100, nperseg: 200 }));
        assert!(welch(&[f64::NAN; 10], 1.0, &PsdOptions::default()).is_err());
        let o = PsdOptions { overlap: 1.0, ..Default::default() };
        assert!(matches!(welch(&x, 1.0, &o), Err(PsdError::BadOption(_))));
    }
}
