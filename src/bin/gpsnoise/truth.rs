//! `--truth FILE`, `--truth-ignore-checksums` and `--keep-offsets`: the one parse of the truth
//! flags and the one reading of a log with or without a truth, for every command that reads a
//! log.

use std::ffi::{OsStr, OsString};

use gpsnoise::epochs::Log;
use gpsnoise::series::{self, Series, Summary};
use gpsnoise::truth::{self, Aligned, TruthInput, TruthOptions, TruthReader};
use gpsnoise::LogOptions;

use super::{read_input, value};

/// The truth flags of a command.
#[derive(Clone, Debug, Default)]
pub struct TruthArgs {
    pub file: Option<OsString>,
    pub opts: TruthOptions,
}

/// The truth flags.
pub const FLAGS: [&str; 3] = ["truth", "truth-ignore-checksums", "keep-offsets"];

impl TruthArgs {
    /// Takes the flag `--name` if it is a truth flag.
    pub fn take(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, String> {
        match name {
            "truth" => self.file = Some(value(p)?.into()),
            "truth-ignore-checksums" => self.opts.ignore_checksums = true,
            "keep-offsets" => self.opts.keep_offsets = true,
            _ => return Ok(false),
        }
        Ok(true)
    }
}

/// The reading options of a log and the truth flags.
#[derive(Clone, Debug, Default)]
pub struct LogArgs {
    pub log: LogOptions,
    pub truth: TruthArgs,
}

/// A log read, with its summary and series: about the reference, or against the truth.
pub struct Loaded {
    pub log: Log,
    pub summary: Summary,
    pub series: Series,
    pub aligned: Option<Aligned>,
}

impl Loaded {
    /// The log whose fixed epochs are the series' rows (the matched ones against a truth).
    pub fn rows_log(&self) -> &Log {
        self.aligned.as_ref().map_or(&self.log, |a| &a.log)
    }
}

/// Reads `file` (and the truth, when given) and summarises it.
pub fn load(file: &OsStr, opts: &LogOptions, t: &TruthArgs) -> Result<Loaded, String> {
    let log = super::batch::read_log(&file.to_os_string(), opts)?;
    let truth = match &t.file {
        None => None,
        Some(tfile) => {
            let mut tr = TruthReader::new(t.opts);
            read_input(tfile, |c| tr.feed(c))?;
            let name = std::path::Path::new(tfile).file_name().unwrap_or(tfile).to_string_lossy().into_owned();
            Some(TruthInput { truth: tr.finish(), file: name, opts: t.opts })
        }
    };
    let (summary, series, aligned) = truth::summarize_log(&log, opts.reference, truth.as_ref()).map_err(|e| format!("--reference and --truth: {e}"))?;
    Ok(Loaded { log, summary, series, aligned })
}

/// The JSON code of an enum value.
pub fn code(v: impl serde::Serialize) -> String {
    serde_json::to_value(v).ok().and_then(|v| v.as_str().map(str::to_owned)).unwrap_or_default()
}

/// The summary text's lines about the truth.
pub fn text(o: &mut String, t: &truth::TruthSummary) {
    use std::fmt::Write as _;
    let opt = |v: Option<f64>, d: usize| v.map_or("–".into(), |x| format!("{x:.d$}"));
    let _ = writeln!(
        o,
        "truth            {} ({}, {} epochs, {} Hz, {} … {}); matched {}, unmatched {} ({}: {} matched, {} linear, {} cubic)",
        t.file,
        code(t.format),
        t.epochs,
        opt(t.rate_hz, 3),
        t.start_utc.as_deref().unwrap_or("–"),
        t.end_utc.as_deref().unwrap_or("–"),
        t.matched,
        t.unmatched,
        code(t.interpolation),
        t.interpolated.matched,
        t.interpolated.linear,
        t.interpolated.cubic
    );
    for d in &t.diagnostics {
        let kind = match d.kind {
            series::DiagnosticKind::Rejected => "rejected",
            series::DiagnosticKind::NotUsed => "not used",
            series::DiagnosticKind::Note => "note",
        };
        let _ = writeln!(o, "  truth {kind:<9}{:>6}  {}: {}", d.count, d.reason, d.message);
    }
    let b = &t.interpolation_bound_m;
    let _ = writeln!(o, "  interpolation bound median {} m, max {} m; longest truth step {} s", opt(b.median, 4), opt(b.max, 4), opt(t.max_gap_s, 3));
    let f = &t.offsets;
    let _ = writeln!(
        o,
        "  offsets ({}): along-track {} m (sd {}; mean {} m), cross-track {} m (sd {}), time {} s, on {} epochs above {} m/s{}",
        if f.removed { "removed" } else { "kept" },
        opt(f.along_track_m, 3),
        opt(f.along_track_sd_m, 3),
        opt(f.along_track_mean_m, 3),
        opt(f.cross_track_m, 3),
        opt(f.cross_track_sd_m, 3),
        opt(f.time_s, 4),
        f.n,
        f.min_speed_mps,
        if f.rtk_fixed_only { " (RTK-fixed)" } else { "" }
    );
    for (k, e) in &t.fix_kinds {
        let _ = writeln!(o, "  {:<14} {:>5} epochs, CEP50 {:.3} m, CEP95 {:.3} m", code(k), e.n, e.cep50_m, e.cep95_m);
    }
}
