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

mod kf;
mod spectra;

const USAGE: &str = "\
gpsnoise — GPS receiver error analysis (GPS Noise Lab)

USAGE:
  gpsnoise summary FILE [--reference LAT,LON,H] [--ignore-checksums] [--json]
      Read an NMEA 0183 log (FILE, or - for stdin) and print what was kept, what was dropped
      and why, and the North/East/Up error statistics about the reference (default: the mean
      of the fixed positions; LAT,LON in degrees, H ellipsoidal height in metres).
  gpsnoise simulate [--hours H] [--rate HZ] [--gga-rate HZ] [--seed S] [--start YYYY-MM-DDTHH:MM:SS]
                   [--north|--east|--up SIGMA_M,BETA_PER_S[,WHITE_M] | gm2:A,B,ZETA,OMEGA_N[,WHITE_M]]
                   > FILE.nmea
      Write a synthetic static log (GGA+RMC) with first-order Gauss-Markov position errors and
      white velocity errors, by default the paper's Table 2 (24 h, 1 Hz, seed 1). --gga-rate
      writes the GGA sentences (the heights) at a lower rate that divides --rate (e.g. --rate 10
      --gga-rate 1), as many receivers do; RMC stays at every epoch. --north, --east and --up
      give an axis another first-order model: sigma (m), beta (1/s) and optionally a white-noise
      standard deviation (m); gm2: a second-order one (eq. 9: a, b, zeta, omega_n in rad/s).
  gpsnoise psd FILE.nmea [--axis north|east|up|vel-north|vel-east|vel-up] [PSD options] [--json|--csv]
  gpsnoise psd --series FILE.csv --dt SECONDS [PSD options] [--json|--csv]
      Welch/Bartlett power spectral density of one error series (a log's axis on its time grid,
      or a one-column CSV; NaN or an empty row is a gap). psd is S(ω), two-sided, per rad/s
      (units²·s); psd_one_sided_per_hz is P(f) = 2·S(2πf), scipy.signal.welch's density.
      PSD options: --nperseg N | --segments N_D, --overlap F (0.5), --window hann|rect (hann),
      --detrend mean|linear|none (mean), --confidence C (0.95).
  gpsnoise allan FILE.nmea [--axis …] | --series FILE.csv --dt SECONDS [--taus octave|decade|all]
                 [--acf [--max-lag SECONDS]] [--json]
      Overlapping Allan deviation (the series as rate data) with χ² intervals; --acf adds the
      autocorrelation.
  gpsnoise plan --model gm1 --beta B | --time-constant T --eps-b E --eps-r R [--at zero|peak] [--json]
  gpsnoise plan --model gm2 --zeta Z --omega-n W [--a A --b B] --eps-b E --eps-r R [--at zero|peak] [--json]
      The paper's PSD planner (eq. 4–6): W_rad_s, segment_s, n_segments, record_s.
  gpsnoise plan --model gm1 --beta B --beta-accuracy F [--dt S] [--monte-carlo RUNS [--seed S]] [--json]
      Record length for a relative standard deviation F of the fitted β (Cramér–Rao bound),
      optionally checked by Monte Carlo.
  gpsnoise plan --figure [--eps-r R] [--at zero|peak]
      The curves of the paper's Fig. 1 (a)–(d) as JSON.
  gpsnoise fit --series FILE.csv --dt SECONDS | FILE.nmea --axis A [--model gm1|gm2|auto]
               [--white yes|no|auto] [--dt-model S] [--omega-max W] [PSD options] [--json]
      First- and second-order Gauss–Markov fits to the series' PSD (sampled spectra, log bins,
      Levenberg–Marquardt) with standard errors, model choice and warnings.
  gpsnoise analyze FILE.nmea [--seed S] [--reference LAT,LON,H] [PSD and fit options] [--json]
      Summary, spectra and fits of every position axis (Table 1/2 forms, Bode diagram, a seeded
      simulation of the model against the data) and the velocity noise's flatness.
  gpsnoise kf --method hybrid|bryson-henrikson|augmented|naive --dt S --q Q --d D --v V --psi PSI
              [--x0 p,v,a] [--p0 pp,vv,aa] [--eps E] [--input FILE.csv]
      Filter one axis: reads z_pos,z_vel per step (CSV, header optional; stdin without --input)
      and writes p,v,a,var_p,var_v,var_a per step. The paper's section 4 model: q jerk PSD
      (m²/s⁵), D velocity noise variance, V Gauss-Markov driving noise variance, PSI = e^(−βΔt);
      defaults x0 = 0, p0 = 1,0.01,0.0001, eps = 1e-9 m² (augmented filter only).
  gpsnoise paper-sim [--seed S] [--steps N] [--method M[,M…]] [--no-smoother] [--csv|--json]
                     [--dt --q --d --v --psi --x0 --p0 --eps as for kf]
      The paper's section 4 simulation (seed 1, 20 000 steps, its parameters by default) with
      each filter and the RTS smoother: RMS errors, NEES, NIS, gains (table, per-step CSV, JSON).
  gpsnoise filter FILE.nmea [--json|--csv] [--q Q] [--p0 pp,vv,aa] [--model-north|east|up MODEL]
                  [--vel-sigma-north|east|up S] [--no-smoother] [--no-naive] [--seed S]
                  [--reference LAT,LON,H] [--ignore-checksums]
      Filter every axis of a log: position with its Gauss-Markov error, first or second order,
      with its white floor (identified, or by hand: MODEL as for simulate's --north; the paper's
      Table 2 with a warning when identification fails), velocity with
      white noise where the log has it (RMC/VTG, PUBX,00), the hybrid filter, the RTS smoother
      and the naive filter, with ±σ; gaps are predicted through and the filter restarts after
      them. Q: jerk PSD, default 1e-4 m²/s⁵ (static or slowly moving receiver). The table gives
      RMS about the mean of the raw positions (the errors of a static receiver).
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
        Some("psd") => spectra::psd(rest),
        Some("allan") => spectra::allan(rest),
        Some("plan") => spectra::plan(rest),
        Some("fit") => spectra::fit(rest),
        Some("analyze") => spectra::analyze(rest),
        Some("kf") => kf::kf(rest),
        Some("paper-sim") => kf::paper_sim(rest),
        Some("filter") => kf::filter(rest),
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
    if g.lat_deg.abs() > 90.0 || g.lon_deg.abs() > 360.0 {
        return Err(format!("--reference out of range: {v:?}"));
    }
    Ok(g)
}

pub(crate) fn read_input(path: &std::ffi::OsStr, reader: &mut epochs::Reader) -> Result<(), String> {
    let mut f: Box<dyn Read> = if path == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        Box::new(std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.to_string_lossy()))?)
    };
    let mut buf = vec![0u8; 1 << 20];
    loop {
        match f.read(&mut buf) {
            Ok(0) => return Ok(()),
            Ok(n) => reader.feed(&buf[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(format!("{}: {e}", path.to_string_lossy())),
        }
    }
}

fn summary(args: Vec<std::ffi::OsString>) -> Result<ExitCode, String> {
    use lexopt::prelude::*;
    let mut p = lexopt::Parser::from_args(args);
    let mut file = None;
    let mut json = false;
    let mut opts = LogOptions::default();
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        match arg {
            Long("json") => json = true,
            Long("reference") => opts.reference = Some(parse_reference(&value(&mut p)?)?),
            Long("ignore-checksums") => opts.ignore_checksums = true,
            Value(v) if file.is_none() => file = Some(v),
            _ => return Err(arg.unexpected().to_string()),
        }
    }
    let file = file.ok_or("summary: FILE missing (use - for stdin)")?;
    let mut reader = epochs::Reader::new(opts.read_options());
    read_input(&file, &mut reader)?;
    let log = reader.finish();
    let (s, _) = series::summarize(&log, opts.reference);
    let mut out = std::io::stdout().lock();
    let written = if json {
        serde_json::to_writer_pretty(&mut out, &s).map_err(|e| e.to_string()).and_then(|_| writeln!(out).map_err(|e| e.to_string()))
    } else {
        write!(out, "{}", text(&s)).map_err(|e| e.to_string())
    };
    written?;
    if !series::usable(&s) {
        return Err(format!(
            "{}: nothing usable: {} lines, {} epochs, no epoch with a position fix",
            file.to_string_lossy(),
            s.lines,
            s.epochs
        ));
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
    if let Some(r) = &s.reference {
        let kind = match r.kind {
            series::ReferenceKind::Mean => "mean of the fixed positions",
            series::ReferenceKind::MeanHorizontal => "mean of the fixed positions (no heights: h = 0)",
            series::ReferenceKind::User => "given",
        };
        let _ = writeln!(o, "reference        {:.9}°, {:.9}°, {:.3} m ({kind})", r.lat_deg, r.lon_deg, r.height_m);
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
    let bad = || format!("--start wants YYYY-MM-DDTHH:MM:SS, got {v:?}");
    let s = v.trim_end_matches('Z');
    let (date, time) = s.split_once('T').unwrap_or((s, "00:00:00"));
    let d: Vec<u32> = date.split('-').map(|x| x.parse().map_err(|_| bad())).collect::<Result<_, _>>()?;
    let t: Vec<&str> = time.split(':').collect();
    let [y, mo, day] = d[..] else { return Err(bad()) };
    let [h, mi, sec] = t[..] else { return Err(bad()) };
    let (h, mi): (u32, u32) = (h.parse().map_err(|_| bad())?, mi.parse().map_err(|_| bad())?);
    let sec: f64 = sec.parse().map_err(|_| bad())?;
    if !START_YEARS.contains(&y) {
        return Err(format!(
            "--start wants a year from {} to {} (RMC writes two digits, read back as {0}–{1}), got {v:?}",
            START_YEARS.start(),
            START_YEARS.end()
        ));
    }
    let y = y as i32; // in START_YEARS: fits
    if !calendar::days_in_month(y, mo).is_some_and(|n| (1..=n).contains(&day)) {
        return Err(format!("--start wants a date that exists (month 1–12, day within the month), got {v:?}"));
    }
    if !(h < 24 && mi < 60 && (0.0..60.0).contains(&sec)) {
        return Err(format!("--start wants a time of day with hours 0–23, minutes 0–59 and seconds 0 to under 60, got {v:?}"));
    }
    let days = calendar::days_from_civil(y, mo, day) as f64;
    Ok(days * 86400.0 + f64::from(h) * 3600.0 + f64::from(mi) * 60.0 + sec)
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

fn simulate(args: Vec<std::ffi::OsString>) -> Result<ExitCode, String> {
    use lexopt::prelude::*;
    let mut p = lexopt::Parser::from_args(args);
    let mut o = sim::SimOptions::default();
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        match arg {
            Long("hours") => o.hours = parse_f64("--hours", &value(&mut p)?)?,
            Long("rate") => o.rate_hz = parse_f64("--rate", &value(&mut p)?)?,
            Long("gga-rate") => o.gga_rate_hz = Some(parse_f64("--gga-rate", &value(&mut p)?)?),
            Long("seed") => o.seed = value(&mut p)?.parse().map_err(|_| "--seed wants a non-negative integer")?,
            Long("start") => o.start_unix_s = parse_start(&value(&mut p)?)?,
            Long("north") => o.north = parse_axis_model("--north", &value(&mut p)?)?,
            Long("east") => o.east = parse_axis_model("--east", &value(&mut p)?)?,
            Long("up") => o.up = parse_axis_model("--up", &value(&mut p)?)?,
            _ => return Err(arg.unexpected().to_string()),
        }
    }
    sim::validate(&o)?;
    let (bytes, _) = sim::simulate(&o);
    let mut out = std::io::stdout().lock();
    out.write_all(&bytes).and_then(|_| out.flush()).map_err(|e| format!("writing the log: {e}"))?;
    Ok(ExitCode::SUCCESS)
}
