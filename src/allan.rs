//! Allan deviation and autocorrelation of an error series: with the PSD, the three views of a
//! noise model.
//!
//! # Conventions
//! - **Allan deviation** ([`allan`]): the overlapping Allan deviation of the series taken as
//!   *rate* data (allantools' `data_type="freq"`, the convention of IMU and GNSS error
//!   analysis): with ȳ_j(m) the mean of y_j..y_{j+m−1} and τ = mΔt,
//!   σ²_A(τ) = Σ_j (ȳ_{j+m}(m) − ȳ_j(m))² / (2 N_m), over the N_m = n − 2m + 1 start points j
//!   whose 2m samples lie in one run without gaps (runs are pooled). White noise of variance
//!   σ² gives σ_A = σ/√m; a first-order Gauss–Markov process (σ, β) sampled finely gives
//!   σ²_A(τ) = σ²(2βτ − 3 + 4e^{−βτ} − e^{−2βτ})/(βτ)², rising as σ√(2βτ/3) for τ ≪ 1/β and
//!   falling as σ√(2/(βτ)) for τ ≫ 1/β (see [`gm1_adev`]).
//! - τ values: m = 1, 2, 4, … (octaves) while N_m ≥ 2 (allantools' "octave" rule, see tests);
//!   or every decade subdivided, or all m.
//! - **Confidence**: χ² with the equivalent degrees of freedom for white rate noise (NIST
//!   SP 1065 / Howe, Allan & Barnes 1981: edf = (3(N−1)/(2m) − 2(N−2)/N)·4m²/(4m² + 5), N the
//!   number of samples), the usual first choice; it is optimistic for strongly correlated noise
//!   at long τ, and the result says which rule it used.
//! - **Autocorrelation** ([`acf`]): the biased estimate r_k = c_k/c_0 with
//!   c_k = Σ (x_i − x̄)(x_{i+k} − x̄)/n over the pairs that are both present (gaps contribute
//!   nothing), computed with one zero-padded real FFT. `band95` = 1.96/√n is the white-noise
//!   band.

use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF};

use crate::psd::{runs, PsdError};

/// Which τ values [`allan`] evaluates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Taus {
    #[default]
    Octave,
    /// 1, 2, 5 per decade.
    Decade,
    All,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AllanOptions {
    pub taus: Taus,
    /// Two-sided confidence level of `ci_low`/`ci_high` (default 0.683, "1σ").
    pub confidence: f64,
}

impl Default for AllanOptions {
    fn default() -> Self {
        AllanOptions { taus: Taus::Octave, confidence: 0.683 }
    }
}

/// Overlapping Allan deviation, columnar.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Allan {
    pub convention: &'static str,
    pub dt_s: f64,
    pub confidence: f64,
    pub tau_s: Vec<f64>,
    pub adev: Vec<f64>,
    pub ci_low: Vec<f64>,
    pub ci_high: Vec<f64>,
    /// Number of squared differences averaged at each τ.
    pub n: Vec<usize>,
    /// Equivalent degrees of freedom used for the interval.
    pub edf: Vec<f64>,
    pub edf_rule: &'static str,
}

const ALLAN_CONVENTION: &str = "overlapping Allan deviation of the series as rate data (allantools data_type=freq): sigma_A(tau) of averages over tau = m*dt, units of the series";

fn m_values(n: usize, t: Taus) -> Vec<usize> {
    let ok = |m: usize| n >= 2 * m + 1;
    let mut out = Vec::new();
    match t {
        Taus::Octave => {
            let mut m = 1;
            while ok(m) {
                out.push(m);
                m *= 2;
            }
        }
        Taus::Decade => {
            let mut d = 1;
            'outer: loop {
                for f in [1, 2, 5] {
                    if !ok(f * d) {
                        break 'outer;
                    }
                    out.push(f * d);
                }
                d *= 10;
            }
        }
        Taus::All => out.extend((1..).take_while(|&m| ok(m))),
    }
    out
}

/// Overlapping Allan deviation of `y` (sampled every `dt_s`, NaN = gap).
pub fn allan(y: &[f64], dt_s: f64, o: &AllanOptions) -> Result<Allan, PsdError> {
    allan_records(&[y], dt_s, o)
}

/// Overlapping Allan deviation of an ensemble of records of one interval (NaN = gap): the runs
/// between gaps of every record pooled, as the runs of one record are. One record is [`allan`].
pub fn allan_records(records: &[&[f64]], dt_s: f64, o: &AllanOptions) -> Result<Allan, PsdError> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(PsdError::BadInterval(dt_s));
    }
    if !(o.confidence > 0.0 && o.confidence < 1.0) {
        return Err(PsdError::BadOption(format!("confidence must be in (0, 1), not {}", o.confidence)));
    }
    let rs: Vec<&[f64]> = records.iter().flat_map(|y| runs(y).into_iter().map(move |(s, len)| &y[s..s + len])).collect();
    let longest = rs.iter().map(|r| r.len()).max().unwrap_or(0);
    if o.taus == Taus::All && longest > 100_000 {
        return Err(PsdError::BadOption(format!("taus = all costs O(n²) for {longest} samples; use octave or decade")));
    }
    if longest < 3 {
        return Err(PsdError::TooShort { longest_run: longest, nperseg: 3 });
    }
    // Phase (cumulative sums) per run, so that window means are differences.
    let mut cum: Vec<Vec<f64>> = Vec::with_capacity(rs.len());
    for run in &rs {
        let mut c = Vec::with_capacity(run.len() + 1);
        let mut acc = 0.0;
        c.push(0.0);
        for v in *run {
            acc += v;
            c.push(acc);
        }
        cum.push(c);
    }
    let mut out = Allan {
        convention: ALLAN_CONVENTION,
        dt_s,
        confidence: o.confidence,
        tau_s: vec![],
        adev: vec![],
        ci_low: vec![],
        ci_high: vec![],
        n: vec![],
        edf: vec![],
        edf_rule: "white rate noise (Howe, Allan & Barnes 1981)",
    };
    let a = (1.0 - o.confidence) / 2.0;
    for m in m_values(longest, o.taus) {
        let mf = m as f64;
        let (mut ss, mut count) = (0.0, 0usize);
        for c in &cum {
            let len = c.len() - 1;
            if len < 2 * m + 1 {
                continue;
            }
            for j in 0..=len - 2 * m {
                // ȳ_{j+m} − ȳ_j = (C_{j+2m} − 2C_{j+m} + C_j)/m
                let d = (c[j + 2 * m] - 2.0 * c[j + m] + c[j]) / mf;
                ss += d * d;
                count += 1;
            }
        }
        if count == 0 {
            continue;
        }
        let avar = ss / (2.0 * count as f64);
        // Summed over the runs that hold a window of 2m samples; N of the formula is the
        // run's number of phase points (samples + 1).
        let edf = cum
            .iter()
            .filter(|c| c.len() > 2 * m + 1)
            .map(|c| {
                let nf = c.len() as f64;
                ((3.0 * (nf - 1.0) / (2.0 * mf) - 2.0 * (nf - 2.0) / nf) * 4.0 * mf * mf / (4.0 * mf * mf + 5.0)).max(1.0)
            })
            .sum::<f64>();
        let (lo, hi) = match ChiSquared::new(edf) {
            Ok(d) => ((avar * edf / d.inverse_cdf(1.0 - a)).sqrt(), (avar * edf / d.inverse_cdf(a)).sqrt()),
            Err(_) => (f64::NAN, f64::NAN),
        };
        out.tau_s.push(mf * dt_s);
        out.adev.push(avar.sqrt());
        out.ci_low.push(lo);
        out.ci_high.push(hi);
        out.n.push(count);
        out.edf.push(edf);
    }
    Ok(out)
}

/// Allan deviation of a continuous first-order Gauss–Markov process (σ, β) observed as rate
/// data averaged over τ (see the module docs); the sampled process approaches it for Δt ≪ τ.
pub fn gm1_adev(sigma: f64, beta_per_s: f64, tau_s: f64) -> f64 {
    let x = beta_per_s * tau_s;
    if x < 1e-4 {
        return sigma * (2.0 * x / 3.0).sqrt();
    }
    sigma * ((2.0 * x - 3.0 + 4.0 * (-x).exp() - (-2.0 * x).exp()).max(0.0)).sqrt() / x
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AcfOptions {
    /// Largest lag in seconds (default: a tenth of the series, at most 10 000 lags).
    pub max_lag_s: Option<f64>,
}

impl Default for AcfOptions {
    fn default() -> Self {
        AcfOptions { max_lag_s: None }
    }
}

/// Autocorrelation, columnar.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Acf {
    pub convention: &'static str,
    pub dt_s: f64,
    pub lag_s: Vec<f64>,
    pub acf: Vec<f64>,
    /// Present samples.
    pub n: usize,
    /// 1.96/√n: the 95 % band of a white series.
    pub band95: f64,
}

/// Biased autocorrelation of `x` (NaN = gap) for lags 0..=max.
pub fn acf(x: &[f64], dt_s: f64, o: &AcfOptions) -> Result<Acf, PsdError> {
    acf_records(&[x], dt_s, o)
}

/// Biased autocorrelation of an ensemble of records of one interval (NaN = gap), each centred
/// on its own mean: the products of pairs within each record summed over the records (no pair
/// spans two), over all samples present. The default largest lag is the longest record's. One
/// record is [`acf`].
pub fn acf_records(records: &[&[f64]], dt_s: f64, o: &AcfOptions) -> Result<Acf, PsdError> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(PsdError::BadInterval(dt_s));
    }
    let n: usize = records.iter().map(|x| x.iter().filter(|v| v.is_finite()).count()).sum();
    if n < 2 {
        return Err(PsdError::TooShort { longest_run: n, nperseg: 2 });
    }
    let longest = records.iter().map(|x| x.len()).max().unwrap_or(0);
    let max_lag = match o.max_lag_s {
        Some(s) if s.is_finite() && s >= 0.0 => ((s / dt_s).round() as usize).min(longest - 1),
        Some(s) => return Err(PsdError::BadOption(format!("max_lag_s must be ≥ 0, not {s}"))),
        None => (longest / 10).clamp(1, 10_000).min(longest - 1),
    };
    let mut planner = RealFftPlanner::<f64>::new();
    // Σ_i u_i u_{i+k} summed over the records.
    let mut sums: Option<Vec<f64>> = None;
    for x in records {
        let present: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
        if present.is_empty() {
            continue;
        }
        let mean = present.iter().sum::<f64>() / present.len() as f64;
        // For the centred, zero-filled series u, by FFT of length ≥ len + max_lag.
        let len = (x.len() + max_lag + 1).next_power_of_two();
        let fwd = planner.plan_fft_forward(len);
        let inv = planner.plan_fft_inverse(len);
        let mut buf = fwd.make_input_vec();
        for (b, v) in buf.iter_mut().zip(*x) {
            *b = if v.is_finite() { v - mean } else { 0.0 };
        }
        let mut spec = fwd.make_output_vec();
        let _ = fwd.process(&mut buf, &mut spec);
        for c in spec.iter_mut() {
            *c = realfft::num_complex::Complex::new(c.norm_sqr(), 0.0);
        }
        let _ = inv.process(&mut spec, &mut buf);
        // RustFFT does not normalise: the round trip multiplies by len, a power of two, so
        // dividing by it is exact.
        let lagged = buf[..=max_lag].iter().map(|v| v / len as f64);
        match &mut sums {
            None => sums = Some(lagged.collect()),
            Some(acc) => acc.iter_mut().zip(lagged).for_each(|(a, v)| *a += v),
        }
    }
    let sums = sums.unwrap_or_default();
    let c0 = sums[0];
    let acf = sums.iter().map(|v| if c0 > 0.0 { v / c0 } else { f64::NAN }).collect();
    Ok(Acf {
        convention: "biased autocorrelation r_k = c_k/c_0, c_k = sum over present pairs of centred products / n",
        dt_s,
        lag_s: (0..=max_lag).map(|k| k as f64 * dt_s).collect(),
        acf,
        n,
        band95: 1.96 / (n as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn acf_matches_the_direct_sum_with_gaps() {
        let x: Vec<f64> = (0..300).map(|i| if i % 37 == 5 { f64::NAN } else { ((i * 7919) % 101) as f64 * 0.1 + (i as f64 * 0.05).sin() }).collect();
        let a = acf(&x, 0.5, &AcfOptions { max_lag_s: Some(20.0) }).unwrap();
        let p: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
        let m = p.iter().sum::<f64>() / p.len() as f64;
        let c = |k: usize| -> f64 {
            (0..x.len() - k).filter(|&i| x[i].is_finite() && x[i + k].is_finite()).map(|i| (x[i] - m) * (x[i + k] - m)).sum()
        };
        for k in 0..=40 {
            assert!((a.acf[k] - c(k) / c(0)).abs() < 1e-12, "lag {k}");
        }
        assert_eq!(a.lag_s[40], 20.0);
    }

    #[test]
    fn white_noise_allan_is_sigma_over_root_m() {
        // A deterministic ±1 alternation has σ_A(τ=1) = 1 and zero at even m: exact checks
        // of the difference formula.
        let y: Vec<f64> = (0..101).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
        let a = allan(&y, 1.0, &AllanOptions::default()).unwrap();
        assert!((a.adev[0] - 2f64.sqrt()).abs() < 1e-12);
        assert!(a.adev[1].abs() < 1e-12);
        assert_eq!(a.tau_s, vec![1.0, 2.0, 4.0, 8.0, 16.0, 32.0]);
        assert_eq!(a.n[0], 100);
    }
}
