//! `gpsnoise`: the command line over the GPS Noise Lab core.
//!
//! Exit status: 0 on success; 2 with one line on stderr for bad usage, an unreadable file, or a
//! log with nothing usable in it (the summary is still printed, so that its diagnostics say why).

use std::io::{Read, Write};
use std::process::ExitCode;

use gpsnoise::geodesy::Geodetic;
use gpsnoise::series::{self, Summary};
use gpsnoise::model::AxisModel;
use gpsnoise::{calendar, epochs, sim, LogOptions};

mod drive;
mod batch;
mod compare;
mod ensemble;
mod kf;
mod spectra;
mod truth;

const USAGE: &str = "\
gpsnoise — GPS receiver error analysis (GPS Noise Lab)

USAGE:
  gpsnoise summary FILE [--reference LAT,LON,H] [--ignore-checksums] [--include-estimated] [--json]
  gpsnoise summary FILE… --jsonl [same options]
      Read an NMEA 0183 log (FILE, or - for stdin) and print what was kept, what was dropped
      and why, and the North/East/Up error statistics about the reference (default: the mean
      of the fixed positions; LAT,LON in degrees, H ellipsoidal height in metres).
      Every command that reads a log takes --ignore-checksums, --include-estimated (take
      dead-reckoning positions, GGA quality 6 / mode E, as fixes) and --from / --to T (a time
      window: T seconds from the first fixed epoch, or ISO 8601 UTC YYYY-MM-DDTHH:MM:SS[.f]Z).
      --jsonl reads many files in parallel on all cores and prints one line per file in input
      order, {\"file\": …, \"summary\": …} or {\"file\": …, \"error\": …}; exit 1 when a file could not be read.
      Every command that reads a log also takes --truth FILE: the errors are then against a
      ground truth (NMEA GGA/RMC, an RTKLIB .pos or a CSV t_utc,lat_deg,lon_deg,height_m; told
      apart by content), matched by UTC time, interpolated within two truth intervals, in the
      truth's local North/East/Up, with a constant lever arm (along/cross-track) and time offset
      estimated and removed (--keep-offsets keeps them); --truth-ignore-checksums accepts truth
      sentences with wrong checksums. series then leaves out unmatched epochs and adds
      truth_bound_m, the interpolation's error bound.
  gpsnoise simulate [--hours H] [--rate HZ] [--gga-rate HZ] [--seed S] [--start YYYY-MM-DDTHH:MM:SS]
                   [--north|--east|--up SIGMA_M,BETA_PER_S[,WHITE_M] | gm2:A,B,ZETA,OMEGA_N[,WHITE_M]]
                   [--gst SCALE] [--shared SEED:MODEL] > FILE.nmea
      Write a synthetic static log (GGA+RMC) with first-order Gauss-Markov position errors and
      white velocity errors, by default the paper's Table 2 (24 h, 1 Hz, seed 1). --gga-rate
      writes the GGA sentences (the heights) at a lower rate that divides --rate (e.g. --rate 10
      --gga-rate 1), as many receivers do; RMC stays at every epoch. --north, --east and --up
      give an axis another first-order model: sigma (m), beta (1/s) and optionally a white-noise
      standard deviation (m); gm2: a second-order one (eq. 9: a, b, zeta, omega_n in rad/s).
      --gst SCALE adds a GST per epoch whose σ is SCALE times each axis' true standard
      deviation (1: an honest receiver). --shared SEED:MODEL (MODEL as for --north) adds to
      every axis an error component drawn from its own SEED: logs simulated with the same
      --shared (and --start, --rate) share it, as receivers side by side share slow errors.
      --out FILE writes the log there instead of stdout.
  gpsnoise simulate --drive [--truth-out FILE] [--errors-out FILE] [--out FILE] [--truth-rate HZ]
                   [--truth-time-offset S] [--truth-outage START_S,DURATION_S] [--lever-arm ALONG_M,CROSS_M]
                   [the options of simulate; --hours defaults to 1]
      A simulated drive (a seeded vehicle path: 0–25 m/s, bounded accelerations, turn rates and
      jerk, stops): the rover's log with the error models of simulate added in the local frame,
      and with --truth-out the exact path at --truth-rate (10 Hz), from 2 s before the log to 2 s
      after, RTK-fixed; --truth-time-offset S: the truth's clock is late by S seconds;
      --truth-outage: no truth from START_S (seconds from the log's first epoch) for DURATION_S;
      --lever-arm: the rover's antenna is ALONG_M ahead and CROSS_M to the right of the truth's
      point. --errors-out: the injected errors per rover epoch as CSV (t_s, north_m, east_m,
      up_m, vel_north_mps, vel_east_mps, and the lever arm's lever_north_m, lever_east_m).
  gpsnoise series FILE [--csv|--json] [--reference LAT,LON,H] [--ignore-checksums]
      One row per fixed epoch (CSV by default; --json: columnar): UTC time, seconds from the
      start, latitude, longitude, height and its kind, north/east/up errors about the summary's
      reference, velocities, GGA fix quality, satellites used, HDOP/VDOP/PDOP, mean C/N0 of the
      satellites used, and the receiver's own σ (GST) per axis; empty where the log lacks it.
  gpsnoise psd FILE.nmea [--axis north|east|up|vel-north|vel-east|vel-up] [PSD options] [--json|--csv]
  gpsnoise psd --series FILE.csv --dt SECONDS [PSD options] [--json|--csv]
      Welch/Bartlett power spectral density of one error series (a log's axis on its time grid,
      or a one-column CSV; NaN or an empty row is a gap). psd is S(ω), two-sided, per rad/s
      (units²·s); psd_one_sided_per_hz is P(f) = 2·S(2πf), scipy.signal.welch's density.
      PSD options: --nperseg N | --segments N_D, --overlap F (0.5), --window hann|rect (hann),
      --detrend mean|linear|none (mean), --confidence C (0.95), --bridge-gaps S (fill gaps of at
      most S s of missing time by linear interpolation, within 1 % of a segment; reported).
  gpsnoise allan FILE.nmea [--axis …] | --series FILE.csv --dt SECONDS [--taus octave|decade|all]
                 [--acf [--max-lag SECONDS]] [--json]
      Overlapping Allan deviation (the series as rate data) with χ² intervals; --acf adds the
      autocorrelation.
  gpsnoise psd|allan|fit|analyze|filter LOG1 LOG2 ... [the command's options]
      Several logs of one receiver pooled (issue 13): one spectrum over the segments of every
      log (never straddling two), Allan runs and autocorrelation pairs within each log, ML
      summing the logs' likelihoods (each its own mean), one fit; filter filters each log with
      the ensemble's models. JSON gains `ensemble` (per log its summary, segments, a homogeneity
      χ² at 1 %, its mean; whether the means agree; warnings), the text a per-log block. Logs
      at different sampling intervals are refused (exit 2, each log's rate named).
  gpsnoise plan --model gm1 --beta B | --time-constant T --eps-b E --eps-r R [--at largest|zero|peak] [--json]
  gpsnoise plan --model gm2 --zeta Z --omega-n W [--a A --b B] --eps-b E --eps-r R [--at largest|zero|peak] [--json]
      The paper's PSD planner (eq. 4–6): W_rad_s, segment_s, n_segments, record_s.
  gpsnoise plan --model gm1 --beta B --beta-accuracy F [--dt S] [--monte-carlo RUNS [--seed S]] [--json]
      Record length for a relative standard deviation F of the fitted β (Cramér–Rao bound),
      optionally checked by Monte Carlo.
  gpsnoise plan FILE.nmea [--axis north|east|up] [--beta B] [--eps-b E] [--eps-r R] [--beta-accuracy F]
               [--at largest|zero|peak] [--json]
      The planners from a recorded log: its runs between gaps, its fitted β (or B), the
      segments n_d and ε_r it gives, sd(β̂)/β at the bound, and how much more (gap-free) record
      ε_r (default 0.2) and F (default 0.1) need. SR is taken where |SR| is larger (largest, the
      default and conservative), at ω = 0 or at its peak. Several logs of one receiver
      (FILE.nmea FILE.nmea …, one interval) give them together: β from their pooled fit, the
      segments of every log (per_record), the samples of all, and the ensemble block.
  gpsnoise plan --figure [--eps-r R] [--at largest|zero|peak]
      The curves of the paper's Fig. 1 (a)–(d) as JSON.
  gpsnoise fit --series FILE.csv --dt SECONDS | FILE.nmea --axis A [--model gm1|gm2|auto]
               [--white yes|no|auto] [--dt-model S] [--omega-max W] [--method psd|ml|both]
               [PSD options] [--json]
      First- and second-order Gauss–Markov fits to the series' PSD (sampled spectra, log bins,
      Levenberg–Marquardt) with standard errors, model choice and warnings, and beside them
      exact maximum likelihood on the same grid (gaps kept) with the method used. --method
      (default both, so that the disagreement warning can be made): psd skips ML; ml prints
      ML's table alone (the PSD fit is still made: its models start the ML search, and JSON
      holds both).
  gpsnoise analyze FILE.nmea [--seed S] [--reference LAT,LON,H] [PSD and fit options] [--no-ml] [--json]
      Summary, spectra and fits of every position axis (Table 1/2 forms, Bode diagram, a seeded
      simulation of the model against the data), ML beside the PSD fit with the method used
      (--no-ml skips ML, for speed), and the velocity noise's flatness.
  gpsnoise kf --method hybrid|bryson-henrikson|augmented|naive --dt S --q Q --d D --v V --psi PSI
              [--x0 p,v,a] [--p0 pp,vv,aa] [--eps E] [--input FILE.csv]
      Filter one axis: reads z_pos,z_vel per step (CSV, header optional; stdin without --input)
      and writes p,v,a,var_p,var_v,var_a per step. The paper's section 4 model: q jerk PSD
      (m²/s⁵), D velocity noise variance, V Gauss-Markov driving noise variance, PSI = e^(−βΔt);
      defaults x0 = 0, p0 = 1,0.01,0.0001, eps = 1e-9 m² (augmented filter only).
  gpsnoise paper-sim [--seed S] [--steps N] [--method M[,M…]] [--no-smoother] [--band-runs R]
                     [--csv|--json] [--dt --q --d --v --psi --x0 --p0 --eps as for kf]
      The paper's section 4 simulation (seed 1, 20 000 steps, its parameters by default) with
      each filter and the RTS smoother: RMS errors, NEES, NIS, gains (table, per-step CSV, JSON).
      The band of a mean NEES over the run comes from R (default 100) Monte Carlo runs of the
      exact filter (seeds S+1…; successive NEES values are correlated); --band-runs 0: none.
  gpsnoise filter FILE.nmea [--json|--csv] [--q Q] [--p0 pp,vv,aa] [--model-north|east|up MODEL]
                  [--vel-sigma-north|east|up S] [--no-smoother] [--no-naive] [--seed S]
                  [--reference LAT,LON,H] [--ignore-checksums] [--bridge-gaps S]
      Filter every axis of a log: position with its Gauss-Markov error, first or second order,
      with its white floor (identified, or by hand: MODEL as for simulate's --north; the paper's
      Table 2 with a warning when identification fails), velocity with
      white noise where the log has it (RMC/VTG, PUBX,00), the hybrid filter, the RTS smoother
      and the naive filter, with ±σ; gaps are predicted through and the filter restarts after
      them. Q: jerk PSD, default 1e-4 m²/s⁵ (static or slowly moving receiver). The table gives
      RMS about the mean of the raw positions (the errors of a static receiver).
      With --truth FILE the vehicle is filtered: the log's positions (lever arm and time offset
      removed unless --keep-offsets) and velocities in North/East/Up at the truth's first
      matched epoch, models identified on the errors against the truth, q per axis from the
      truth's motion unless --q; RMS, *_truth_error_m columns and NEES against the truth.
  gpsnoise compare LOG1 LOG2 … [--reference LAT,LON,H] [--seed S] [PSD and fit options] [--no-ml] [--json]
      Logs of different receivers side by side, not pooled: per log the receiver (talkers,
      sentences, rate, state), span, fixed epochs, fix kinds, CEP50/95, vertical 95 % and per axis
      σ, β and τ_e ± se of the model its own analysis uses (as analyze). Logs with 10 or more
      common UTC epochs also get, in the frame of the first log's mean (or --reference), the
      statistics of their difference per axis and the correlation of their errors with a 95 %
      interval on the effective number of independent pairs (from the fitted τ_e).
  gpsnoise --version | --help
";

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("gpsnoise: {msg}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let Some(cmd) = args.next() else {
        eprint!("{USAGE}");
        return ExitCode::from(2);
    };
    let rest: Vec<_> = args.collect();
    let r = match cmd.to_str() {
        Some("summary") => summary(rest),
        Some("simulate") => simulate(rest),
        Some("series") => series_cmd(rest),
        Some("psd") => spectra::psd(rest),
        Some("allan") => spectra::allan(rest),
        Some("plan") => spectra::plan(rest),
        Some("fit") => spectra::fit(rest),
        Some("analyze") => spectra::analyze(rest),
        Some("kf") => kf::kf(rest),
        Some("paper-sim") => kf::paper_sim(rest),
        Some("filter") => kf::filter(rest),
        Some("compare") => compare::compare(rest),
        Some("--help" | "-h" | "help") => {
            print!("{USAGE}");
            Ok(ExitCode::SUCCESS)
        }
        Some("--version" | "-V") => {
            println!("gpsnoise {}", env!("CARGO_PKG_VERSION"));
            Ok(ExitCode::SUCCESS)
        }
        _ => Err(format!("unknown command {:?}; try gpsnoise --help", cmd)),
    };
    r.unwrap_or_else(fail)
}

pub(crate) fn parse_f64(what: &str, v: &str) -> Result<f64, String> {
    v.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("{what}: not a number: {v:?}"))
}

pub(crate) fn value(p: &mut lexopt::Parser) -> Result<String, String> {
    p.value().map_err(|e| e.to_string())?.into_string().map_err(|v| format!("not UTF-8: {v:?}"))
}

pub(crate) fn parse_reference(v: &str) -> Result<Geodetic, String> {
    let parts: Vec<&str> = v.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("--reference wants LAT,LON,H, got {v:?}"));
    }
    let g = Geodetic {
        lat_deg: parse_f64("latitude", parts[0])?,
        lon_deg: parse_f64("longitude", parts[1])?,
        height_m: parse_f64("height", parts[2])?,
    };
    g.validate().map_err(|e| format!("--{e}"))?;
    Ok(g)
}

/// `--from` / `--to`: seconds from the first fixed epoch, or ISO 8601 UTC.
pub(crate) fn time_bound(flag: &str, v: &str) -> Result<epochs::TimeBound, String> {
    epochs::TimeBound::parse(v).map_err(|e| format!("{flag} {e}"))
}

pub(crate) fn read_input(path: &std::ffi::OsStr, mut feed: impl FnMut(&[u8])) -> Result<(), String> {
    let mut f: Box<dyn Read> = if path == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        Box::new(std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.to_string_lossy()))?)
    };
    let mut buf = vec![0u8; 1 << 20];
    loop {
        match f.read(&mut buf) {
            Ok(0) => return Ok(()),
            Ok(n) => feed(&buf[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(format!("{}: {e}", path.to_string_lossy())),
        }
    }
}

/// Says on stderr what the receiver did when it matters (moving: the errors are its track;
/// held), as the JSON's `summary.warnings` do.
pub(crate) fn warn_receiver(s: &Summary) {
    for w in &s.warnings {
        eprintln!("gpsnoise: warning ({}): {}", serde_json::to_value(w.code).map_or(String::new(), |c| c.as_str().unwrap_or("").to_owned()), w.message);
    }
}

fn summary(args: Vec<std::ffi::OsString>) -> Result<ExitCode, String> {
    use lexopt::prelude::*;
    let mut p = lexopt::Parser::from_args(args);
    let mut files = Vec::new();
    let (mut json, mut jsonl) = (false, false);
    let mut opts = LogOptions::default();
    let mut t = truth::TruthArgs::default();
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        match arg {
            Long(n) if truth::FLAGS.contains(&n) => {
                let n = n.to_owned();
                t.take(&n, &mut p)?;
            }
            Long("json") => json = true,
            Long("jsonl") => jsonl = true,
            Long("reference") => opts.reference = Some(parse_reference(&value(&mut p)?)?),
            Long("ignore-checksums") => opts.ignore_checksums = true,
            Long("include-estimated") => opts.include_estimated = true,
            Long("from") => opts.from = Some(time_bound("--from", &value(&mut p)?)?),
            Long("to") => opts.to = Some(time_bound("--to", &value(&mut p)?)?),
            Value(v) => files.push(v),
            _ => return Err(arg.unexpected().to_string()),
        }
    }
    if jsonl {
        if t.file.is_some() {
            return Err("summary: --jsonl reads each file on its own; --truth takes one log".into());
        }
        return batch::summary_jsonl(&files, &opts);
    }
    let file = match <[_; 1]>::try_from(files) {
        Ok([f]) => f,
        Err(v) if v.is_empty() => return Err("summary: FILE missing (use - for stdin)".into()),
        Err(_) => return Err("summary: several files need --jsonl (one JSON line per file)".into()),
    };
    let s = truth::load(&file, &opts, &t)?.summary;
    warn_receiver(&s);
    let mut out = std::io::stdout().lock();
    let written = if json {
        serde_json::to_writer_pretty(&mut out, &s).map_err(|e| e.to_string()).and_then(|_| writeln!(out).map_err(|e| e.to_string()))
    } else {
        write!(out, "{}", text(&s)).map_err(|e| e.to_string())
    };
    written?;
    usable(&file, &s)?;
    Ok(ExitCode::SUCCESS)
}

/// Refuses a log with nothing to analyse, every command alike: an empty input, or one without a
/// position fix (saying how many lines and epochs it had, and which sentences were not fixes).
pub(crate) fn usable(file: &std::ffi::OsStr, s: &Summary) -> Result<(), String> {
    if s.lines == 0 {
        return Err(format!("{}: the input is empty", file.to_string_lossy()));
    }
    if let Some(t) = s.truth.as_ref().filter(|_| !series::usable(s)) {
        return Err(format!("{}: nothing usable against the truth {}: none of its {} fixed epochs has truth within two truth intervals", file.to_string_lossy(), t.file, s.fixed_epochs));
    }
    if !series::usable(s) {
        use gpsnoise::codes::Reason;
        let not_fixes: Vec<String> = [Reason::SimulatedFix, Reason::ManualFix, Reason::EstimatedFix, Reason::ModeNotValid]
            .iter()
            .filter_map(|r| s.not_used.get(r.code()).map(|n| format!(" ({n} sentences {})", r.code())))
            .collect();
        return Err(format!(
            "{}: nothing usable: {} lines, {} epochs, no epoch with a position fix{}",
            file.to_string_lossy(),
            s.lines,
            s.epochs,
            not_fixes.concat()
        ));
    }
    Ok(())
}

fn series_cmd(args: Vec<std::ffi::OsString>) -> Result<ExitCode, String> {
    use lexopt::prelude::*;
    let mut p = lexopt::Parser::from_args(args);
    let (mut file, mut json) = (None, false);
    let mut opts = LogOptions::default();
    let mut t = truth::TruthArgs::default();
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        match arg {
            Long(n) if truth::FLAGS.contains(&n) => {
                let n = n.to_owned();
                t.take(&n, &mut p)?;
            }
            Long("json") => json = true,
            Long("csv") => json = false,
            Long("reference") => opts.reference = Some(parse_reference(&value(&mut p)?)?),
            Long("ignore-checksums") => opts.ignore_checksums = true,
            Value(v) if file.is_none() => file = Some(v),
            _ => return Err(arg.unexpected().to_string()),
        }
    }
    let file = file.ok_or("series: FILE missing (use - for stdin)")?;
    let l = truth::load(&file, &opts, &t)?;
    warn_receiver(&l.summary);
    usable(&file, &l.summary)?;
    let mut table = gpsnoise::export::epoch_table(l.rows_log(), &l.series);
    if let Some(a) = &l.aligned {
        table.columns.push(("truth_bound_m", gpsnoise::export::Column::Number(a.bound_m.clone())));
    }
    let mut out = std::io::stdout().lock();
    if json {
        serde_json::to_writer(&mut out, &table).map_err(|e| e.to_string())?;
        writeln!(out).map_err(|e| e.to_string())?;
    } else {
        out.write_all(table.to_csv().as_bytes()).map_err(|e| e.to_string())?;
    }
    Ok(ExitCode::SUCCESS)
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

fn text(s: &Summary) -> String {
    let mut o = String::new();
    use std::fmt::Write as _;
    let _ = writeln!(o, "lines            {} ({} bytes), used {}", s.lines, s.bytes, s.used);
    let sentences: Vec<String> = s.sentences.iter().map(|(k, v)| format!("{k} {v}")).collect();
    let _ = writeln!(o, "sentences        {}", sentences.join(", "));
    for d in &s.diagnostics {
        let kind = match d.kind {
            series::DiagnosticKind::Rejected => "rejected",
            series::DiagnosticKind::NotUsed => "not used",
            series::DiagnosticKind::Note => "note",
        };
        let _ = writeln!(o, "{kind:<9}{:>7}  {}: {}", d.count, d.reason, d.message);
        for e in d.examples.iter().take(2) {
            let _ = writeln!(o, "                   line {}: {}", e.line, e.text);
        }
    }
    let _ = writeln!(o, "epochs           {} ({} with a fix)", s.epochs, s.fixed_epochs);
    let kinds: Vec<String> = s.fix_kinds.iter().map(|(k, n)| format!("{} {n}", serde_json::to_value(k).unwrap_or_default().as_str().unwrap_or(""))).collect();
    let _ = writeln!(o, "fix kinds        {}", if kinds.is_empty() { "–".into() } else { kinds.join(", ") });
    let _ = writeln!(
        o,
        "time             {} … {} ({} s), {} Hz, {} gaps, {} backwards",
        s.start_utc.as_deref().unwrap_or("–"),
        s.end_utc.as_deref().unwrap_or("–"),
        opt(s.duration_s, 1),
        opt(s.rate_hz, 3),
        s.gaps.count,
        s.time_backwards
    );
    if let Some(w) = &s.window {
        let _ = writeln!(
            o,
            "window           {} … {}: cut {} epochs before, {} after ({} fixed)",
            w.from_utc.as_deref().unwrap_or("start"),
            w.to_utc.as_deref().unwrap_or("end"),
            w.epochs_before,
            w.epochs_after,
            w.fixed_epochs_cut
        );
    }
    if let Some(r) = &s.reference {
        let kind = match r.kind {
            series::ReferenceKind::Mean => "mean of the fixed positions",
            series::ReferenceKind::MeanHorizontal => "mean of the fixed positions (no heights: h = 0)",
            series::ReferenceKind::User => "given",
            series::ReferenceKind::Truth => "mean of the truth at the matched epochs: the errors are against the truth",
        };
        let height = match r.height_kind {
            Some(gpsnoise::epochs::HeightKind::AboveMsl) => " above MSL",
            Some(gpsnoise::epochs::HeightKind::Ellipsoidal) => " ellipsoidal",
            None => "",
        };
        let _ = writeln!(o, "reference        {:.9}°, {:.9}°, {:.3} m{height} ({kind})", r.lat_deg, r.lon_deg, r.height_m);
    }
    if let Some(t) = &s.truth {
        truth::text(&mut o, t);
    }
    if let Some(p) = &s.position {
        let _ = writeln!(o, "position error   mean (m)   std (m)    RMS (m)");
        for (name, a) in [("north", Some(p.north)), ("east", Some(p.east)), ("up", p.up)] {
            if let Some(a) = a {
                let _ = writeln!(o, "  {name:<14} {:>9.3} {:>9} {:>9.3}", a.mean_m, opt(a.std_m, 3), a.rms_m);
            }
        }
        let _ = writeln!(
            o,
            "horizontal       CEP50 {:.3} m, CEP95 {:.3} m, 2DRMS {:.3} m; vertical 95 % {} m",
            p.cep50_m,
            p.cep95_m,
            p.drms2_m,
            opt(p.vertical95_m, 3)
        );
    }
    let v = &s.velocity;
    if v.north.is_some() || v.up.is_some() {
        let _ = writeln!(o, "velocity         mean (m/s) std (m/s)");
        for (name, a) in [("north", v.north), ("east", v.east), ("up", v.up)] {
            if let Some(a) = a {
                let _ = writeln!(o, "  {name:<14} {:>9.4} {:>9}", a.mean_mps, opt(a.std_mps, 4));
            }
        }
    }
    o
}

/// The years `--start` accepts: RMC writes a two-digit year, which the reader (`nmea`) takes as
/// 1980–2079, so a start outside these would be written as a different year (or, past 2^31, a
/// garbled date) and read back wrongly.
const START_YEARS: std::ops::RangeInclusive<u32> = 1980..=2079;

/// `YYYY-MM-DD[THH:MM:SS]` (UTC, optional trailing Z; the seconds may have a fraction) to seconds
/// since 1970. The year is in [`START_YEARS`] and the time of day in range (hours under 24,
/// minutes under 60, 0 ≤ seconds < 60: no leap second, nothing rolls over into the next day).
fn parse_start(v: &str) -> Result<f64, String> {
    let (y, unix_s) = calendar::parse_utc(v).map_err(|want| format!("--start wants {want}, got {v:?}"))?;
    if !u32::try_from(y).is_ok_and(|y| START_YEARS.contains(&y)) {
        return Err(format!(
            "--start wants a year from {} to {} (RMC writes two digits, read back as {0}–{1}), got {v:?}",
            START_YEARS.start(),
            START_YEARS.end()
        ));
    }
    Ok(unix_s)
}

/// What [`parse_axis_model`] reads.
const AXIS_MODEL_SPELLING: &str = "SIGMA_M,BETA_PER_S[,WHITE_M] or gm2:A,B,ZETA,OMEGA_N_RAD_S[,WHITE_M]";

/// `SIGMA_M,BETA_PER_S[,WHITE_M]` (a first-order error model of one axis) or
/// `gm2:A,B,ZETA,OMEGA_N_RAD_S[,WHITE_M]` (a second-order one), plus white noise.
fn parse_axis_model(flag: &str, v: &str) -> Result<AxisModel, String> {
    let bad = || format!("{flag} wants {AXIS_MODEL_SPELLING}, got {v:?}");
    let (gm2, list) = match v.strip_prefix("gm2:") {
        Some(rest) => (true, rest),
        None => (false, v),
    };
    let x: Vec<f64> = list.split(',').map(|x| x.trim().parse::<f64>().map_err(|_| bad())).collect::<Result<_, _>>()?;
    let m = match (gm2, &x[..]) {
        (false, &[sigma_m, beta_per_s]) => AxisModel::Gm1 { sigma_m, beta_per_s, white_m: 0.0 },
        (false, &[sigma_m, beta_per_s, white_m]) => AxisModel::Gm1 { sigma_m, beta_per_s, white_m },
        (true, &[a, b, zeta, omega_n_rad_s]) => AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, white_m: 0.0 },
        (true, &[a, b, zeta, omega_n_rad_s, white_m]) => AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, white_m },
        _ => return Err(bad()),
    };
    m.validate().map_err(|e| format!("{flag}: {e}"))?;
    Ok(m)
}

/// `SEED:MODEL` of `simulate --shared` (MODEL as for `--north`).
fn parse_shared(v: &str) -> Result<sim::Shared, String> {
    let (seed, model) = v.split_once(':').ok_or_else(|| format!("--shared wants SEED:{AXIS_MODEL_SPELLING}, got {v:?}"))?;
    let seed = seed.trim().parse().map_err(|_| format!("--shared: the seed must be a non-negative integer, got {seed:?}"))?;
    Ok(sim::Shared { seed, model: parse_axis_model("--shared", model)? })
}

fn simulate(args: Vec<std::ffi::OsString>) -> Result<ExitCode, String> {
    use lexopt::prelude::*;
    let mut p = lexopt::Parser::from_args(args);
    let mut o = sim::SimOptions::default();
    let (mut d, mut hours_given) = (drive::Flags::default(), false);
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        match arg {
            Long(name) if drive::Flags::is_flag(name) => {
                let name = name.to_owned();
                d.set(&name, &mut p)?
            }
            Long("hours") => {
                o.hours = parse_f64("--hours", &value(&mut p)?)?;
                hours_given = true
            }
            Long("rate") => o.rate_hz = parse_f64("--rate", &value(&mut p)?)?,
            Long("gga-rate") => o.gga_rate_hz = Some(parse_f64("--gga-rate", &value(&mut p)?)?),
            Long("seed") => o.seed = value(&mut p)?.parse().map_err(|_| "--seed wants a non-negative integer")?,
            Long("start") => o.start_unix_s = parse_start(&value(&mut p)?)?,
            Long("north") => o.north = parse_axis_model("--north", &value(&mut p)?)?,
            Long("east") => o.east = parse_axis_model("--east", &value(&mut p)?)?,
            Long("up") => o.up = parse_axis_model("--up", &value(&mut p)?)?,
            Long("gst") => o.gst_scale = Some(parse_f64("--gst", &value(&mut p)?)?),
            Long("shared") => o.shared = Some(parse_shared(&value(&mut p)?)?),
            _ => return Err(arg.unexpected().to_string()),
        }
    }
    if d.drive() {
        return drive::run(o, hours_given, d);
    }
    d.static_only()?;
    sim::validate(&o)?;
    let (bytes, _) = sim::simulate(&o);
    d.write_log(&bytes)?;
    Ok(ExitCode::SUCCESS)
}
