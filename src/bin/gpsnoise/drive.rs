//! `gpsnoise simulate --drive`: a simulated drive's rover log, truth and injected errors.

use std::ffi::OsString;
use std::io::Write;
use std::process::ExitCode;

use gpsnoise::drive::{self, DriveOptions, Outage};
use gpsnoise::sim::SimOptions;

use crate::{parse_f64, value};

/// The flags `simulate` takes besides the static log's (`--out` serves both).
#[derive(Default)]
pub struct Flags {
    drive: bool,
    out: Option<OsString>,
    truth_out: Option<OsString>,
    errors_out: Option<OsString>,
    truth_rate_hz: Option<f64>,
    truth_time_offset_s: Option<f64>,
    truth_outage: Option<Outage>,
    lever_arm_m: Option<(f64, f64)>,
}

const NAMES: [&str; 8] = ["drive", "out", "truth-out", "errors-out", "truth-rate", "truth-time-offset", "truth-outage", "lever-arm"];

/// A pair of numbers `A,B` after `flag`.
fn pair(flag: &str, v: &str, want: &str) -> Result<(f64, f64), String> {
    match v.split(',').collect::<Vec<_>>()[..] {
        [a, b] => Ok((parse_f64(flag, a)?, parse_f64(flag, b)?)),
        _ => Err(format!("{flag} wants {want}, got {v:?}")),
    }
}

impl Flags {
    pub fn is_flag(name: &str) -> bool {
        NAMES.contains(&name)
    }
    /// Reads flag `name` (one of [`NAMES`]) and its value.
    pub fn set(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<(), String> {
        match name {
            "drive" => self.drive = true,
            "out" => self.out = Some(p.value().map_err(|e| e.to_string())?),
            "truth-out" => self.truth_out = Some(p.value().map_err(|e| e.to_string())?),
            "errors-out" => self.errors_out = Some(p.value().map_err(|e| e.to_string())?),
            "truth-rate" => self.truth_rate_hz = Some(parse_f64("--truth-rate", &value(p)?)?),
            "truth-time-offset" => self.truth_time_offset_s = Some(parse_f64("--truth-time-offset", &value(p)?)?),
            "truth-outage" => {
                let (start_s, duration_s) = pair("--truth-outage", &value(p)?, "START_S,DURATION_S")?;
                self.truth_outage = Some(Outage { start_s, duration_s });
            }
            "lever-arm" => self.lever_arm_m = Some(pair("--lever-arm", &value(p)?, "ALONG_M,CROSS_M")?),
            _ => unreachable!("not a drive flag: {name}"),
        }
        Ok(())
    }
    pub fn drive(&self) -> bool {
        self.drive
    }
    /// Refuses the drive's flags without `--drive`.
    pub fn static_only(&self) -> Result<(), String> {
        let given = self.truth_out.is_some()
            || self.errors_out.is_some()
            || self.truth_rate_hz.is_some()
            || self.truth_time_offset_s.is_some()
            || self.truth_outage.is_some()
            || self.lever_arm_m.is_some();
        if given {
            return Err("--truth-out, --errors-out, --truth-rate, --truth-time-offset, --truth-outage and --lever-arm need --drive".into());
        }
        Ok(())
    }
    /// Writes `bytes` to `--out`, or to stdout.
    pub fn write_log(&self, bytes: &[u8]) -> Result<(), String> {
        match &self.out {
            Some(f) => write_file(f, bytes),
            None => {
                let mut out = std::io::stdout().lock();
                out.write_all(bytes).and_then(|_| out.flush()).map_err(|e| format!("writing the log: {e}"))
            }
        }
    }
}

fn write_file(path: &OsString, bytes: &[u8]) -> Result<(), String> {
    std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.to_string_lossy()))
}

/// `--hours` of a drive when not given (a static log's default is 24).
const DRIVE_HOURS: f64 = 1.0;

/// Simulates a drive with the rover options `rover` (its hours the drive default unless given).
pub fn run(mut rover: SimOptions, hours_given: bool, f: Flags) -> Result<ExitCode, String> {
    if !hours_given {
        rover.hours = DRIVE_HOURS;
    }
    let d = DriveOptions::default();
    let (along, cross) = f.lever_arm_m.unwrap_or((d.lever_arm_along_m, d.lever_arm_cross_m));
    let o = DriveOptions {
        rover,
        truth_rate_hz: f.truth_rate_hz.unwrap_or(d.truth_rate_hz),
        truth_time_offset_s: f.truth_time_offset_s.unwrap_or(d.truth_time_offset_s),
        truth_outage: f.truth_outage,
        lever_arm_along_m: along,
        lever_arm_cross_m: cross,
    };
    drive::validate(&o)?;
    let sim = drive::simulate(&o);
    if let Some(t) = &f.truth_out {
        write_file(t, &sim.truth)?;
    }
    if let Some(e) = &f.errors_out {
        write_file(e, sim.injected.to_csv().as_bytes())?;
    }
    f.write_log(&sim.log)?;
    Ok(ExitCode::SUCCESS)
}
