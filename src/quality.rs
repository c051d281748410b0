//! What the receiver did and what the log says about its own quality (issue 10, items 6 and 8).
//!
//! * [`Receiver`]: the one definition of a static, moving or held receiver (thresholds in
//!   [`Thresholds`], written out in docs/receiver.md); analyze's `position_held` warning and the
//!   `receiver_moving` warning of the summary, analyze and filter come from it.
//! * [`EpochQuality`]: per epoch, the fix quality, satellites used, DOPs, mean C/N0 of the
//!   satellites used and the receiver's own σ (GST), read from GGA, GSA, GSV and GST.
//! * [`QualityStats`]: their distributions; [`ReceiverAccuracy`]: the GST σ held against the
//!   observed errors, with an interval on the effective number of independent epochs.

use serde::Serialize;

use crate::allan;
use crate::codes::{Warning, WarningCode};
use crate::epochs::Log;
use crate::nmea::Sentence;
use crate::series::{percentile, Series};
use crate::units;

/// GNSS system of a satellite: the NMEA 4.10 system IDs (1 GPS, 2 GLONASS, 3 Galileo, 4 BeiDou,
/// 5 QZSS, 6 NavIC), 0 when unknown.
pub type SystemId = u8;

/// The system a talker speaks for; 0 for `GN` (combined) and unknown talkers.
pub fn system_of_talker(talker: &str) -> SystemId {
    match talker {
        "GP" => 1,
        "GL" => 2,
        "GA" => 3,
        "GB" | "BD" => 4,
        "GQ" => 5,
        "GI" => 6,
        _ => 0,
    }
}

/// The system of a satellite number when nothing else says it (NMEA 2.x/3.x numbering: 1–32
/// GPS, 33–64 SBAS, reported with GPS, 65–96 GLONASS).
fn system_of_prn(prn: u16) -> SystemId {
    match prn {
        1..=64 => 1,
        65..=96 => 2,
        _ => 0,
    }
}

/// Per-epoch quality as the receiver reported it; `NaN` / `None` where the log does not say.
/// The satellite lists it is computed from are the reader's ([`SatLists`], one for the epoch being
/// read), so a stored epoch holds numbers only.
#[derive(Clone, Debug)]
pub struct EpochQuality {
    /// GGA fix quality (0 invalid, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 estimated, …).
    pub fix_quality: Option<u8>,
    /// Satellites used: GGA's count, else the number of PRNs in the epoch's GSA sentences.
    pub sats_used: Option<u32>,
    pub hdop: f64,
    pub vdop: f64,
    pub pdop: f64,
    /// Mean C/N0 (dB-Hz) of the satellites used (GSA) that GSV lists with a C/N0.
    pub cn0_mean_dbhz: f64,
    /// GST σ of the latitude, longitude and altitude errors: north, east, up, m.
    pub gst_sd_m: [f64; 3],
}

/// The satellites of the epoch being read: those GSA says are used, and GSV's C/N0s. The reader
/// keeps one and [`EpochQuality::settle`] empties it when the epoch ends (keeping its capacity).
#[derive(Clone, Debug, Default)]
pub struct SatLists {
    used: Vec<(SystemId, u16)>,
    seen: Vec<(SystemId, u16, f64)>,
}

impl Default for EpochQuality {
    fn default() -> Self {
        EpochQuality {
            fix_quality: None,
            sats_used: None,
            hdop: f64::NAN,
            vdop: f64::NAN,
            pdop: f64::NAN,
            cn0_mean_dbhz: f64::NAN,
            gst_sd_m: [f64::NAN; 3],
        }
    }
}

fn or_nan(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

impl EpochQuality {
    /// Takes what a sentence (of `talker`) tells about quality. The first GGA, GSA and GST of an
    /// epoch give the figures; every GSA adds its used satellites and every GSV its C/N0s.
    pub fn take(&mut self, lists: &mut SatLists, s: &Sentence, talker: &str) {
        match *s {
            Sentence::Gga { quality, sats_used, hdop, .. } => {
                if self.fix_quality.is_none() {
                    self.fix_quality = Some(quality);
                    self.sats_used = sats_used;
                    self.hdop = or_nan(hdop);
                }
            }
            Sentence::Gsa { pdop, hdop, vdop, used, system, .. } => {
                if self.pdop.is_nan() && self.vdop.is_nan() {
                    (self.pdop, self.vdop) = (or_nan(pdop), or_nan(vdop));
                    if self.hdop.is_nan() {
                        self.hdop = or_nan(hdop);
                    }
                }
                let sys = system.unwrap_or_else(|| system_of_talker(talker));
                for prn in used.into_iter().filter(|p| *p != 0) {
                    let id = (if sys == 0 { system_of_prn(prn) } else { sys }, prn);
                    if !lists.used.contains(&id) {
                        lists.used.push(id);
                    }
                }
            }
            Sentence::Gsv { sats } => {
                let sys = system_of_talker(talker);
                for (prn, cn0) in sats.into_iter().flatten() {
                    if let Some(c) = cn0 {
                        lists.seen.push((if sys == 0 { system_of_prn(prn) } else { sys }, prn, c));
                    }
                }
            }
            Sentence::Gst { sd_lat_m, sd_lon_m, sd_alt_m, .. } => {
                if self.gst_sd_m.iter().all(|v| v.is_nan()) {
                    self.gst_sd_m = [or_nan(sd_lat_m), or_nan(sd_lon_m), or_nan(sd_alt_m)];
                }
            }
            _ => {}
        }
    }

    /// Ends the epoch: the mean C/N0 of the satellites used (a satellite listed for several
    /// signals counts once, with its highest C/N0), the count from GSA when GGA gave none; empties
    /// the lists for the next epoch.
    pub fn settle(&mut self, sats: &mut SatLists) {
        let (mut sum, mut n) = (0.0, 0usize);
        for id in &sats.used {
            let best = sats.seen.iter().filter(|(s, p, _)| (*s, *p) == *id).map(|x| x.2).fold(f64::NAN, f64::max);
            if best.is_finite() {
                sum += best;
                n += 1;
            }
        }
        self.cn0_mean_dbhz = if n > 0 { sum / n as f64 } else { f64::NAN };
        if self.sats_used.is_none() && !sats.used.is_empty() {
            self.sats_used = Some(sats.used.len() as u32);
        }
        sats.used.clear();
        sats.seen.clear();
    }
}

/// What the receiver did.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReceiverState {
    /// Neither moving nor holding its position: the errors about the mean are its errors.
    Static,
    /// The receiver moved: "errors about the mean" are the vehicle's track.
    Moving,
    /// It repeated its position for most epochs (a static-navigation mode).
    Held,
    /// Too few fixed epochs to tell.
    Unknown,
}

/// Where the median speed came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedSource {
    /// The log's speeds (RMC, VTG, PUBX,00) at half the fixed epochs or more.
    Log,
    /// Position differences over [`Thresholds::baseline_s`].
    Positions,
}

/// The thresholds of [`ReceiverState`] (docs/receiver.md).
pub struct Thresholds {
    pub min_fixes: usize,
    pub held_fraction: f64,
    pub moving_speed_mps: f64,
    pub moving_extent_m: f64,
    pub baseline_s: f64,
}

pub const THRESHOLDS: Thresholds =
    Thresholds { min_fixes: 10, held_fraction: 0.5, moving_speed_mps: 0.5, moving_extent_m: 100.0, baseline_s: 10.0 };

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Receiver {
    pub state: ReceiverState,
    /// 95th percentile of the horizontal distance of the fixes from their median position
    /// (component-wise median of north and east), m.
    pub extent_m: Option<f64>,
    pub median_speed_mps: Option<f64>,
    pub speed_source: SpeedSource,
    /// Share of fixed epochs (after the first) whose latitude and longitude equal the previous
    /// fixed epoch's exactly.
    pub held_fraction: Option<f64>,
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    (!v.is_empty()).then(|| percentile(&mut v, 50.0))
}

/// Speeds from position differences: from each fix to the first one at least `baseline_s`
/// later, when that one is at most 1.5 baselines later.
fn position_speeds(s: &Series, baseline_s: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut j = 0;
    for i in 0..s.t_s.len() {
        j = j.max(i + 1);
        while j < s.t_s.len() && s.t_s[j] - s.t_s[i] < baseline_s {
            j += 1;
        }
        if j == s.t_s.len() {
            break;
        }
        let dt = s.t_s[j] - s.t_s[i];
        if dt <= 1.5 * baseline_s {
            out.push((s.north_m[j] - s.north_m[i]).hypot(s.east_m[j] - s.east_m[i]) / dt);
        }
    }
    out
}

/// Decides the receiver's state from the log's fixes and their series.
pub fn receiver(log: &Log, s: &Series) -> Receiver {
    let th = &THRESHOLDS;
    let fixes: Vec<_> = log.epochs.iter().filter_map(|e| e.pos.map(|(p, _)| p)).collect();
    let held_fraction = (fixes.len() > 1).then(|| fixes.windows(2).filter(|w| w[0] == w[1]).count() as f64 / (fixes.len() - 1) as f64);
    let extent_m = median(s.north_m.clone()).zip(median(s.east_m.clone())).map(|(mn, me)| {
        let mut d: Vec<f64> = s.north_m.iter().zip(&s.east_m).map(|(n, e)| (n - mn).hypot(e - me)).collect();
        percentile(&mut d, 95.0)
    });
    let log_speeds: Vec<f64> = s.vel_north_mps.iter().zip(&s.vel_east_mps).map(|(n, e)| n.hypot(*e)).filter(|v| v.is_finite()).collect();
    let (speed_source, speeds) = if !log_speeds.is_empty() && 2 * log_speeds.len() >= s.t_s.len() {
        (SpeedSource::Log, log_speeds)
    } else {
        (SpeedSource::Positions, position_speeds(s, th.baseline_s))
    };
    let median_speed_mps = median(speeds);
    let state = if fixes.len() < th.min_fixes {
        ReceiverState::Unknown
    } else if held_fraction.is_some_and(|h| h >= th.held_fraction) {
        ReceiverState::Held
    } else if median_speed_mps.is_some_and(|v| v >= th.moving_speed_mps) || extent_m.is_some_and(|x| x >= th.moving_extent_m) {
        ReceiverState::Moving
    } else {
        ReceiverState::Static
    };
    Receiver { state, extent_m, median_speed_mps, speed_source, held_fraction }
}

impl Receiver {
    /// The warnings the state calls for: `receiver_moving` or `position_held`.
    pub fn warnings(&self) -> Vec<Warning> {
        match self.state {
            ReceiverState::Moving => vec![Warning::new(WarningCode::ReceiverMoving, format!(
                "the receiver moved (median speed {}, extent {}): the errors about the mean are the vehicle's track, not the receiver's errors",
                self.median_speed_mps.map_or("–".into(), units::speed),
                self.extent_m.map_or("–".into(), units::length)
            ))],
            ReceiverState::Held => vec![Warning::new(WarningCode::PositionHeld, format!(
                "the receiver held its position: {:.0} % of fixed epochs repeat the previous position exactly (a static-navigation or position-pinning mode); the error is piecewise constant, not a Gauss–Markov process, and a fit describes only its steps",
                100.0 * self.held_fraction.unwrap_or(0.0)
            ))],
            ReceiverState::Static | ReceiverState::Unknown => vec![],
        }
    }
}

/// Minimum, median, 95th percentile and maximum of a per-epoch quantity, over the `n` fixed
/// epochs that have it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Distribution {
    pub min: f64,
    pub median: f64,
    pub p95: f64,
    pub max: f64,
    pub n: usize,
}

pub fn distribution(x: impl Iterator<Item = f64>) -> Option<Distribution> {
    let mut v: Vec<f64> = x.filter(|v| v.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    let (min, max) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    Some(Distribution { median: percentile(&mut v, 50.0), p95: percentile(&mut v, 95.0), min, max, n: v.len() })
}

/// Distributions of the per-epoch quality over the fixed epochs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct QualityStats {
    pub satellites_used: Option<Distribution>,
    pub hdop: Option<Distribution>,
    pub vdop: Option<Distribution>,
    pub pdop: Option<Distribution>,
    pub cn0_mean_dbhz: Option<Distribution>,
}

pub fn quality_stats(log: &Log) -> QualityStats {
    let q = || log.epochs.iter().filter(|e| e.is_fixed()).map(|e| &e.quality);
    QualityStats {
        satellites_used: distribution(q().map(|q| q.sats_used.map_or(f64::NAN, f64::from))),
        hdop: distribution(q().map(|q| q.hdop)),
        vdop: distribution(q().map(|q| q.vdop)),
        pdop: distribution(q().map(|q| q.pdop)),
        cn0_mean_dbhz: distribution(q().map(|q| q.cn0_mean_dbhz)),
    }
}

/// The Gaussian probabilities of |error| ≤ 1, 2, 3 σ.
pub const GAUSSIAN: [f64; 3] = [0.682_689_492_137_086, 0.954_499_736_103_642, 0.997_300_203_936_740];

/// The receiver's σ (GST) held against the errors of one axis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AxisAccuracy {
    pub mean_sigma_m: f64,
    pub within_1_sigma: f64,
    pub within_2_sigma: f64,
    pub within_3_sigma: f64,
    /// Epochs with both an error and a σ.
    pub n: usize,
    /// Effective number of independent epochs: n / (1 + 2 Σ ρ_k), the sum of the error's
    /// autocorrelation over the epochs' sequence truncated before the first negative ρ_k.
    pub n_eff: f64,
    /// 95 % Wilson intervals of `within_1/2/3_sigma` on `n_eff` epochs.
    pub interval: [[f64; 2]; 3],
    /// The Gaussian 0.683, 0.954, 0.997 they are held against.
    pub gaussian: [f64; 3],
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReceiverAccuracy {
    pub north: Option<AxisAccuracy>,
    pub east: Option<AxisAccuracy>,
    pub up: Option<AxisAccuracy>,
}

/// 95 % Wilson score interval of a proportion `p` on `n` (effective) trials.
pub fn wilson(p: f64, n: f64) -> [f64; 2] {
    let z = 1.959_963_984_540_054;
    let z2n = z * z / n;
    let centre = (p + z2n / 2.0) / (1.0 + z2n);
    let half = z / (1.0 + z2n) * (p * (1.0 - p) / n + z2n / (4.0 * n)).sqrt();
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

/// n / (1 + 2 Σ ρ_k), ρ_k summed from lag 1 until the first negative one, at least 1.
pub fn effective_n(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let Ok(a) = allan::acf(x, 1.0, &allan::AcfOptions { max_lag_s: Some((x.len() - 1) as f64) }) else { return n };
    let sum: f64 = a.acf.iter().skip(1).take_while(|r| **r >= 0.0).sum();
    (n / (1.0 + 2.0 * sum)).clamp(1.0, n)
}

fn axis_accuracy(err: &[f64], sd: &[f64]) -> Option<AxisAccuracy> {
    let pairs: Vec<(f64, f64)> = err.iter().zip(sd).filter(|(e, s)| e.is_finite() && s.is_finite() && **s > 0.0).map(|(e, s)| (*e, *s)).collect();
    if pairs.len() < 2 {
        return None;
    }
    let n = pairs.len();
    let within = |k: f64| pairs.iter().filter(|(e, s)| e.abs() <= k * s).count() as f64 / n as f64;
    let w = [within(1.0), within(2.0), within(3.0)];
    let errs: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    let n_eff = effective_n(&errs);
    Some(AxisAccuracy {
        mean_sigma_m: pairs.iter().map(|p| p.1).sum::<f64>() / n as f64,
        within_1_sigma: w[0],
        within_2_sigma: w[1],
        within_3_sigma: w[2],
        n,
        n_eff,
        interval: w.map(|p| wilson(p, n_eff)),
        gaussian: GAUSSIAN,
    })
}

/// The GST calibration of the three axes, errors as the summary takes them (about its
/// reference); `None` when no fixed epoch has a GST σ.
pub fn receiver_accuracy(log: &Log, s: &Series) -> Option<ReceiverAccuracy> {
    let sd: Vec<[f64; 3]> = log.epochs.iter().filter(|e| e.is_fixed()).map(|e| e.quality.gst_sd_m).collect();
    if sd.iter().all(|v| v.iter().all(|x| x.is_nan())) {
        return None;
    }
    let col = |i: usize| sd.iter().map(|v| v[i]).collect::<Vec<f64>>();
    Some(ReceiverAccuracy { north: axis_accuracy(&s.north_m, &col(0)), east: axis_accuracy(&s.east_m, &col(1)), up: axis_accuracy(&s.up_m, &col(2)) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_the_textbook() {
        // Wilson (1927) / Newcombe (1998) example: 81 of 263 → 0.2553 … 0.3662.
        let [lo, hi] = wilson(81.0 / 263.0, 263.0);
        assert!((lo - 0.2553).abs() < 5e-4 && (hi - 0.3662).abs() < 5e-4, "{lo} {hi}");
    }

    #[test]
    fn effective_n_of_white_and_ar1() {
        // AR(1) with φ: n_eff ≈ n (1 − φ)/(1 + φ).
        let mut x = 0.0f64;
        let mut state = 12345u64;
        let mut u = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let v: Vec<f64> = (0..20000).map(|_| {
            x = 0.9 * x + u();
            x
        }).collect();
        let ne = effective_n(&v);
        let want = 20000.0 * 0.1 / 1.9;
        assert!((ne / want - 1.0).abs() < 0.3, "{ne} vs {want}");
    }
}
