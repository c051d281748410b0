//! GPS Noise Lab: the core.
//!
//! Plain Rust with no WebAssembly dependency; `wasm` (compiled for wasm32 only) is the one
//! module that knows JavaScript, and `src/bin/gpsnoise/main.rs` is the command line over the same
//! functions. See ARCHITECTURE.md for the code map and invariants, and docs/reading-nmea.md for
//! the reading rules.
//!
//! Conventions: SI units, named in identifiers (`north_m`, `beta_per_s`, `rate_hz`); positions
//! on WGS-84 with ellipsoidal heights; local frames North/East/Up; randomness only from explicit
//! seeds.

pub mod allan;
pub mod analyze;
pub mod epochs;
pub mod fit;
pub mod geodesy;
pub mod kalman;
pub mod ml;
pub mod nmea;
pub mod plan;
pub mod psd;
pub mod series;
pub mod sim;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

use serde::Deserialize;

/// Options shared by the CLI and the wasm API for reading a log.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LogOptions {
    /// Reference point; the mean of the fixed positions when absent.
    pub reference: Option<geodesy::Geodetic>,
    /// Accept sentences whose checksum does not match (counted in a note).
    pub ignore_checksums: bool,
}

impl LogOptions {
    pub fn read_options(&self) -> epochs::ReadOptions {
        epochs::ReadOptions {
            checksums: if self.ignore_checksums { nmea::ChecksumPolicy::Ignore } else { nmea::ChecksumPolicy::Verify },
        }
    }
}

/// Reads a whole log and summarises it.
pub fn summarize_bytes(bytes: &[u8], opts: &LogOptions) -> (series::Summary, series::Series) {
    let log = epochs::read(bytes, opts.read_options());
    series::summarize(&log, opts.reference)
}

/// One axis of a read log on its regular time grid (NaN at missing epochs), with the grid's
/// interval and the number of epochs that fell off the grid (more than a quarter interval from
/// a grid time, or a second epoch at one): the input of the spectra, Allan deviation and
/// autocorrelation.
pub fn axis_on_grid(summary: &series::Summary, s: &series::Series, axis: series::Axis) -> Result<(Vec<f64>, f64, usize), String> {
    let log_dt = summary.interval_s.ok_or("the log has no regular sampling interval (fewer than two epochs on its time line)")?;
    let col = s.column(axis);
    // An axis may be sampled more slowly than the log (10 Hz RMC with 1 Hz GGA heights): its
    // own nominal interval is the median step between its samples, in whole log intervals.
    let times: Vec<f64> = s.t_s.iter().zip(col).filter(|(t, v)| t.is_finite() && v.is_finite()).map(|(t, _)| *t).collect();
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).filter(|d| *d > 0.0).collect();
    let dt = if steps.len() >= 2 {
        let mid = steps.len() / 2;
        let m = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
        let k = (m / log_dt).round().max(1.0);
        if k >= 2.0 { k * log_dt } else { log_dt }
    } else {
        log_dt
    };
    if !col.iter().any(|v| v.is_finite()) {
        return Err(format!("the log has no {} {} values", axis.name(), if axis.unit() == "m" { "position" } else { "velocity" }));
    }
    // A date or clock jump can stretch the time line far beyond the epochs on it.
    let span = times.last().copied().unwrap_or(0.0) - times.first().copied().unwrap_or(0.0);
    let points = span.abs() / dt + 1.0;
    if points > 1e6 && points > 20.0 * times.len() as f64 {
        return Err(format!(
            "the {} values span {:.0} s on the time line ({:.0} grid points for {} epochs): a date or clock jump? analyse the sessions separately",
            axis.name(),
            span,
            points,
            times.len()
        ));
    }
    let (g, off) = psd::on_grid(&s.t_s, col, dt).map_err(|e| e.to_string())?;
    Ok((g, dt, off))
}
