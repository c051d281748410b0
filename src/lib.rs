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
pub mod calendar;
pub mod codes;
pub mod drive;
// compare (issue 13): receivers side by side.
pub mod compare;
pub mod ensemble;
pub mod epochs;
pub mod export;
pub mod fuzzing;
pub mod fit;
pub mod geodesy;
pub mod grid;
pub mod kalman;
pub mod ml;
pub mod model;
pub mod nmea;
pub mod plan;
pub mod psd;
pub mod quality;
pub mod series;
pub mod sim;
pub mod truth;
pub mod units;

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
    /// Take estimated (dead-reckoning) positions as fixes (counted apart in `fix_kinds`).
    pub include_estimated: bool,
    /// The time window (seconds from the first fixed epoch, or ISO 8601 UTC text).
    pub from: Option<epochs::TimeBound>,
    pub to: Option<epochs::TimeBound>,
}

impl LogOptions {
    /// Refuses a reference off the globe.
    pub fn validate(&self) -> Result<(), String> {
        self.reference.as_ref().map_or(Ok(()), geodesy::Geodetic::validate)
    }

    pub fn read_options(&self) -> epochs::ReadOptions {
        epochs::ReadOptions {
            checksums: if self.ignore_checksums { nmea::ChecksumPolicy::Ignore } else { nmea::ChecksumPolicy::Verify },
            include_estimated: self.include_estimated,
            from: self.from,
            to: self.to,
        }
    }
}

/// Reads a whole log and summarises it.
pub fn summarize_bytes(bytes: &[u8], opts: &LogOptions) -> (series::Summary, series::Series) {
    let log = epochs::read(bytes, opts.read_options());
    series::summarize(&log, opts.reference)
}
