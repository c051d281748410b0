//! `gpsnoise psd`, `gpsnoise allan` and `gpsnoise plan`.

use std::ffi::OsString;
use std::io::Write;
use std::process::ExitCode;

use gpsnoise::series::Axis;
use gpsnoise::{allan, grid, plan, psd};

use super::truth::{self, LogArgs};

use super::{parse_f64, value};

/// Where the series comes from: an NMEA log's axis, or a one-column CSV.
enum Source {
    Log { file: OsString, axis: Axis, opts: LogArgs },
    Csv { file: OsString, dt_s: Option<f64> },
}

/// The series and its interval, plus a description for the output.
struct Input {
    x: Vec<f64>,
    dt_s: f64,
    what: String,
    unit: &'static str,
}

/// Reads a one-column CSV: an optional header line, `#` comments and blank lines skipped;
/// `nan` or an empty field marks a gap. A bad row is an error naming its line.
pub fn read_series_csv(text: &str) -> Result<Vec<f64>, String> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.starts_with('#') || (t.is_empty() && out.is_empty()) {
            continue;
        }
        let field = t.split(',').next().unwrap_or("").trim();
        if field.is_empty() || field.eq_ignore_ascii_case("nan") {
            out.push(f64::NAN);
            continue;
        }
        match field.parse::<f64>() {
            Ok(v) if v.is_finite() => out.push(v),
            _ if out.is_empty() && i == 0 => {} // header
            _ => return Err(format!("line {}: not a number: {field:?}", i + 1)),
        }
    }
    Ok(out)
}

fn load(src: Source) -> Result<Input, String> {
    match src {
        Source::Csv { file, dt_s } => {
            let dt_s = dt_s.ok_or("--series needs --dt SECONDS")?;
            let text = if file == "-" {
                let mut s = String::new();
                std::io::Read::read_to_string(&mut std::io::stdin().lock(), &mut s).map_err(|e| e.to_string())?;
                s
            } else {
                std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.to_string_lossy()))?
            };
            let x = read_series_csv(&text).map_err(|e| format!("{}: {e}", file.to_string_lossy()))?;
            if x.is_empty() {
                return Err(format!("{}: no samples: the input is empty", file.to_string_lossy()));
            }
            Ok(Input { x, dt_s, what: file.to_string_lossy().into_owned(), unit: "x" })
        }
        Source::Log { file, axis, opts } => {
            let truth::Loaded { summary: s, series: ser, .. } = truth::load(&file, &opts.log, &opts.truth)?;
            if opts.truth.file.is_some() {
                super::warn_receiver(&s);
            }
            super::usable(&file, &s)?;
            let grid::AxisGrid { values: x, dt_s, off_grid: off } = grid::axis_on_grid(&s, &ser, axis).map_err(|e| format!("{}: {e}", file.to_string_lossy()))?;
            let against = if opts.truth.file.is_some() { " against the truth" } else { "" };
            let mut what = format!("{} {} error{against}", file.to_string_lossy(), axis.name());
            if off > 0 {
                what.push_str(&format!(" ({off} epochs off the {dt_s} s grid left out)"));
            }
            Ok(Input { x, dt_s, what, unit: axis.unit() })
        }
    }
}

/// An argument owned, so that the parser can be asked for its value.
pub(crate) enum Arg {
    Long(String),
    Value(OsString),
    Other(String),
}

pub(crate) fn next(p: &mut lexopt::Parser) -> Result<Option<Arg>, String> {
    Ok(p.next().map_err(|e| e.to_string())?.map(|a| match a {
        lexopt::Arg::Long(s) => Arg::Long(s.to_owned()),
        lexopt::Arg::Value(v) => Arg::Value(v),
        a => Arg::Other(a.unexpected().to_string()),
    }))
}

pub(crate) fn unexpected(a: Arg) -> String {
    match a {
        Arg::Long(s) => format!("invalid option '--{s}'"),
        Arg::Value(v) => format!("unexpected argument {:?}", v),
        Arg::Other(m) => m,
    }
}

/// Parses the options common to psd/allan: FILE... (several logs are pooled), --axis, --series, --dt, reading options.
fn source_arg(arg: &Arg, p: &mut lexopt::Parser, files: &mut Vec<OsString>, csv: &mut bool, axis: &mut Axis, dt: &mut Option<f64>, opts: &mut LogArgs) -> Result<bool, String> {
    match arg {
        Arg::Long(s) if s == "axis" => {
            let v = value(p)?;
            *axis = Axis::parse(&v).ok_or_else(|| format!("--axis wants north|east|up|vel-north|vel-east|vel-up, got {v:?}"))?;
        }
        Arg::Long(s) if s == "series" => {
            *csv = true;
            files.push(p.value().map_err(|e| e.to_string())?);
        }
        Arg::Long(s) if s == "dt" => *dt = Some(parse_f64("--dt", &value(p)?)?),
        Arg::Long(s) if opts.truth.take(s, p)? => {}
        Arg::Long(s) if s == "ignore-checksums" => opts.log.ignore_checksums = true,
        Arg::Long(s) if s == "include-estimated" => opts.log.include_estimated = true,
        Arg::Long(s) if s == "from" => opts.log.from = Some(super::time_bound("--from", &value(p)?)?),
        Arg::Long(s) if s == "to" => opts.log.to = Some(super::time_bound("--to", &value(p)?)?),
        Arg::Long(s) if s == "reference" => opts.log.reference = Some(super::parse_reference(&value(p)?)?),
        Arg::Value(v) => files.push(v.clone()),
        _ => return Ok(false),
    }
    Ok(true)
}

pub(crate) fn write_out(f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    match f(&mut out).and_then(|_| out.flush()) {
        // A reader that stops early (`| head`) is not an error.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r.map_err(|e| format!("writing the output: {e}")),
    }
}

/// The PSD options shared by psd, fit and analyze; false when `name` is not one.
fn psd_option(name: &str, p: &mut lexopt::Parser, o: &mut psd::PsdOptions) -> Result<bool, String> {
    match name {
            "nperseg" => o.nperseg = Some(value(p)?.parse().map_err(|_| "--nperseg wants a whole number of samples")?),
            "segments" => o.n_segments = Some(value(p)?.parse().map_err(|_| "--segments wants a whole number")?),
            "overlap" => o.overlap = parse_f64("--overlap", &value(p)?)?,
            "window" => {
                o.window = match value(p)?.as_str() {
                    "hann" => psd::Window::Hann,
                    "rect" | "rectangular" | "boxcar" => psd::Window::Rect,
                    v => return Err(format!("--window wants hann or rect, got {v:?}")),
                }
            }
            "detrend" => {
                o.detrend = match value(p)?.as_str() {
                    "mean" | "constant" => psd::Detrend::Mean,
                    "linear" => psd::Detrend::Linear,
                    "none" => psd::Detrend::None,
                    v => return Err(format!("--detrend wants mean, linear or none, got {v:?}")),
                }
            }
            "confidence" => o.confidence = parse_f64("--confidence", &value(p)?)?,
            "bridge-gaps" => o.bridge_gaps_s = Some(parse_f64("--bridge-gaps", &value(p)?)?),
            _ => return Ok(false),
    }
    Ok(true)
}

pub fn psd(args: Vec<OsString>) -> Result<ExitCode, String> {
    let mut p = lexopt::Parser::from_args(args);
    let (mut files, mut csv, mut axis, mut dt, mut lopts) = (Vec::new(), false, Axis::North, None, LogArgs::default());
    let mut o = psd::PsdOptions::default();
    let (mut json, mut csv_out) = (false, false);
    while let Some(arg) = next(&mut p)? {
        if source_arg(&arg, &mut p, &mut files, &mut csv, &mut axis, &mut dt, &mut lopts)? {
            continue;
        }
        let Arg::Long(name) = &arg else { return Err(unexpected(arg)) };
        match name.as_str() {
            n if psd_option(n, &mut p, &mut o)? => {}
            "json" => json = true,
            "csv" => csv_out = true,
            _ => return Err(unexpected(arg)),
        }
    }
    let file = match super::ensemble::one_file(files, csv, lopts.truth.file.is_some(), "psd: FILE.nmea or --series FILE.csv missing")? {
        Ok(file) => file,
        Err(files) => return super::ensemble::psd(&files, axis, &lopts.log, &o, json),
    };
    let src = if csv { Source::Csv { file, dt_s: dt } } else { Source::Log { file, axis, opts: lopts } };
    let input = load(src)?;
    let r = psd::welch(&input.x, input.dt_s, &o).map_err(|e| format!("{}: {e}", input.what))?;
    write_out(|out| {
        if json {
            serde_json::to_writer(&mut *out, &r)?;
            writeln!(out)
        } else {
            if !csv_out {
                writeln!(out, "# PSD of {} ({}), dt {} s", input.what, input.unit, r.dt_s)?;
                writeln!(out, "# psd: S(omega) two-sided per rad/s ({}^2*s); psd_one_sided_per_hz: P(f) ({}^2/Hz), scipy's", input.unit, input.unit)?;
                writeln!(
                    out,
                    "# {} window, nperseg {}, noverlap {}, detrend {}, {} segments from {} of {} runs, {} of {} samples used, dof {:.2}, eps_r {:.4}, {:.0} % band",
                    r.window.name(),
                    r.nperseg,
                    r.noverlap,
                    r.detrend.name(),
                    r.n_segments,
                    r.n_runs_used,
                    r.n_runs,
                    r.n_samples_used,
                    r.n_samples,
                    r.dof,
                    r.eps_r,
                    r.confidence * 100.0
                )?;
                writeln!(out, "# nperseg limited by {}", serde_json::to_value(r.nperseg_limited_by)?.as_str().unwrap_or_default())?;
                if let Some(b) = &r.bridged {
                    writeln!(out, "# bridged up to {} s: {} gaps, {} samples ({} in segments), {} short gaps refused by the 1 % rule", b.limit_s, b.gaps, b.samples, b.samples_in_segments, b.gaps_refused)?;
                    if let Some(n) = &b.note {
                        writeln!(out, "# note: {}", n.message)?;
                    }
                }
                writeln!(out, "# variance {:.6e}, integral of the PSD {:.6e}", r.variance, r.integral)?;
            }
            psd_table(out, &r)
        }
    })?;
    Ok(ExitCode::SUCCESS)
}

/// The PSD's rows, as CSV with its header.
pub(crate) fn psd_table(out: &mut dyn Write, r: &psd::Psd) -> std::io::Result<()> {
    writeln!(out, "omega_rad_s,freq_hz,psd,psd_one_sided_per_hz,ci_low,ci_high")?;
    for k in 0..r.psd.len() {
        writeln!(out, "{},{},{},{},{},{}", r.omega_rad_s[k], r.freq_hz[k], r.psd[k], r.psd_one_sided_per_hz[k], r.ci_low[k], r.ci_high[k])?;
    }
    Ok(())
}

pub fn allan(args: Vec<OsString>) -> Result<ExitCode, String> {
    let mut p = lexopt::Parser::from_args(args);
    let (mut files, mut csv, mut axis, mut dt, mut lopts) = (Vec::new(), false, Axis::North, None, LogArgs::default());
    let mut o = allan::AllanOptions::default();
    let (mut json, mut with_acf, mut max_lag) = (false, false, None);
    while let Some(arg) = next(&mut p)? {
        if source_arg(&arg, &mut p, &mut files, &mut csv, &mut axis, &mut dt, &mut lopts)? {
            continue;
        }
        let Arg::Long(name) = &arg else { return Err(unexpected(arg)) };
        match name.as_str() {
            "taus" => {
                o.taus = match value(&mut p)?.as_str() {
                    "octave" => allan::Taus::Octave,
                    "decade" => allan::Taus::Decade,
                    "all" => allan::Taus::All,
                    v => return Err(format!("--taus wants octave, decade or all, got {v:?}")),
                }
            }
            "confidence" => o.confidence = parse_f64("--confidence", &value(&mut p)?)?,
            "acf" => with_acf = true,
            "max-lag" => max_lag = Some(parse_f64("--max-lag", &value(&mut p)?)?),
            "json" => json = true,
            "csv" => {}
            _ => return Err(unexpected(arg)),
        }
    }
    let file = match super::ensemble::one_file(files, csv, lopts.truth.file.is_some(), "allan: FILE.nmea or --series FILE.csv missing")? {
        Ok(file) => file,
        Err(files) => return super::ensemble::allan(&files, axis, &lopts.log, &o, with_acf.then_some(max_lag), json),
    };
    let src = if csv { Source::Csv { file, dt_s: dt } } else { Source::Log { file, axis, opts: lopts } };
    let input = load(src)?;
    let a = allan::allan(&input.x, input.dt_s, &o).map_err(|e| format!("{}: {e}", input.what))?;
    let c = if with_acf { Some(allan::acf(&input.x, input.dt_s, &allan::AcfOptions { max_lag_s: max_lag }).map_err(|e| format!("{}: {e}", input.what))?) } else { None };
    write_out(|out| {
        if json {
            match &c {
                Some(c) => serde_json::to_writer(&mut *out, &serde_json::json!({"allan": a, "acf": c}))?,
                None => serde_json::to_writer(&mut *out, &a)?,
            }
            writeln!(out)
        } else {
            writeln!(out, "# overlapping Allan deviation of {} ({}) as rate data, dt {} s, {:.1} % interval ({})", input.what, input.unit, a.dt_s, a.confidence * 100.0, a.edf_rule)?;
            allan_table(out, &a, c.as_ref(), "")
        }
    })?;
    Ok(ExitCode::SUCCESS)
}

/// The Allan deviation's rows and, with one, the autocorrelation's (`acf_note` after "biased").
pub(crate) fn allan_table(out: &mut dyn Write, a: &allan::Allan, c: Option<&allan::Acf>, acf_note: &str) -> std::io::Result<()> {
    writeln!(out, "tau_s,adev,ci_low,ci_high,n,edf")?;
    for k in 0..a.tau_s.len() {
        writeln!(out, "{},{},{},{},{},{}", a.tau_s[k], a.adev[k], a.ci_low[k], a.ci_high[k], a.n[k], a.edf[k])?;
    }
    if let Some(c) = c {
        writeln!(out, "# autocorrelation (biased{acf_note}), n {}, white-noise 95 % band ±{:.4}", c.n, c.band95)?;
        writeln!(out, "lag_s,acf")?;
        for k in 0..c.lag_s.len() {
            writeln!(out, "{},{}", c.lag_s[k], c.acf[k])?;
        }
    }
    Ok(())
}

pub fn hms(s: f64) -> String {
    if !s.is_finite() {
        return "–".into();
    }
    if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else if s < 3.0 * 86400.0 {
        format!("{:.2} h", s / 3600.0)
    } else {
        format!("{:.2} days", s / 86400.0)
    }
}

pub fn plan(args: Vec<OsString>) -> Result<ExitCode, String> {
    use lexopt::prelude::*;
    let mut p = lexopt::Parser::from_args(args);
    let mut o = plan::PlanOptions::default();
    let (mut json, mut figure, mut mc_runs, mut seed, mut sigma) = (false, false, None, 1u64, 1.0);
    let (mut files, mut axis, mut opts) = (Vec::<OsString>::new(), Axis::North, LogArgs::default());
    let num = |p: &mut lexopt::Parser, name: &str| -> Result<Option<f64>, String> { Ok(Some(parse_f64(name, &value(p)?)?)) };
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        match arg {
            Long("model") => o.model = value(&mut p)?.parse()?,
            Long("beta") => o.beta_per_s = num(&mut p, "--beta")?,
            Long("time-constant") => o.time_constant_s = num(&mut p, "--time-constant")?,
            Long("zeta") => o.zeta = num(&mut p, "--zeta")?,
            Long("omega-n") => o.omega_n_rad_s = num(&mut p, "--omega-n")?,
            Long("a") => o.a = num(&mut p, "--a")?,
            Long("b") => o.b = num(&mut p, "--b")?,
            Long("eps-b") => o.eps_b = num(&mut p, "--eps-b")?,
            Long("eps-r") => o.eps_r = num(&mut p, "--eps-r")?,
            Long("at") => {
                o.at = match value(&mut p)?.as_str() {
                    "zero" => plan::At::Zero,
                    "peak" => plan::At::Peak,
                    "largest" => plan::At::Largest,
                    v => return Err(format!("--at wants zero, peak or largest, got {v:?}")),
                }
            }
            Long("beta-accuracy") => o.beta_accuracy = num(&mut p, "--beta-accuracy")?,
            Long("dt") => o.dt_s = num(&mut p, "--dt")?,
            Long("monte-carlo") => mc_runs = Some(value(&mut p)?.parse::<usize>().map_err(|_| "--monte-carlo wants a number of runs")?),
            Long("seed") => seed = value(&mut p)?.parse().map_err(|_| "--seed wants a non-negative integer")?,
            Long("sigma") => sigma = parse_f64("--sigma", &value(&mut p)?)?,
            Long("figure") => figure = true,
            Long("json") => json = true,
            Long("axis") => {
                let v = value(&mut p)?;
                axis = Axis::parse(&v).filter(|a| a.unit() == "m").ok_or_else(|| format!("--axis wants north|east|up, got {v:?}"))?;
            }
            Long(n) if truth::FLAGS.contains(&n) => {
                let n = n.to_owned();
                opts.truth.take(&n, &mut p)?;
            }
            Long("ignore-checksums") => opts.log.ignore_checksums = true,
            Value(v) => files.push(v),
            _ => return Err(arg.unexpected().to_string()),
        }
    }
    if !files.is_empty() {
        let lo = log_plan_options(&o);
        return match super::ensemble::one_file(files, false, opts.truth.file.is_some(), "")? {
            Ok(file) => {
                let input = load(Source::Log { file, axis, opts })?;
                let r = plan::log_plan(&input.x, input.dt_s, &lo).map_err(|e| format!("{}: {e}", input.what))?;
                write_out(|out| {
                    if json {
                        serde_json::to_writer_pretty(&mut *out, &r)?;
                        return writeln!(out);
                    }
                    plan_log_text(out, &input.what, &r)
                })?;
                Ok(ExitCode::SUCCESS)
            }
            Err(files) => super::ensemble::plan(&files, axis, &opts.log, &lo, json),
        };
    }
    if figure {
        let f = plan::figure(&plan::FigureOptions { eps_r: o.eps_r.unwrap_or(0.2), at: o.at, ..Default::default() });
        write_out(|out| {
            serde_json::to_writer(&mut *out, &f)?;
            writeln!(out)
        })?;
        return Ok(ExitCode::SUCCESS);
    }
    let r = plan::plan(&o)?;
    let mc = match (&r, mc_runs) {
        (plan::Plan::Beta(b), Some(runs)) => Some(plan::monte_carlo_beta(&plan::MonteCarloOptions {
            beta_per_s: b.beta_per_s,
            sigma_m: sigma,
            dt_s: b.dt_s,
            record_s: b.record_s,
            runs,
            seed,
        })?),
        (_, Some(_)) => return Err("--monte-carlo checks the β planner: give --beta-accuracy".into()),
        _ => None,
    };
    write_out(|out| {
        if json {
            let mut v = serde_json::to_value(&r)?;
            if let (Some(m), Some(obj)) = (&mc, v.as_object_mut()) {
                obj.insert("monte_carlo".into(), serde_json::to_value(m)?);
            }
            serde_json::to_writer_pretty(&mut *out, &v)?;
            return writeln!(out);
        }
        match &r {
            plan::Plan::Psd(p) => {
                writeln!(out, "model            {} (SR taken at {})", p.model, at_text(p))?;
                writeln!(out, "SR               {:.6e} s² at ω = {:.6e} rad/s", p.sr_s2, p.omega_at_rad_s)?;
                writeln!(out, "W                {:.6e} rad/s for ε_b = {}", p.w_rad_s, p.eps_b)?;
                writeln!(out, "segment          {:.1} s ({})", p.segment_s, hms(p.segment_s))?;
                writeln!(out, "segments n_d     {} for ε_r = {}", p.n_segments, p.eps_r)?;
                writeln!(out, "record T_r       {:.1} s ({})", p.record_s, hms(p.record_s))?;
            }
            plan::Plan::Beta(b) => {
                writeln!(out, "β                {} /s (time constant {:.1} s), Δt {} s", b.beta_per_s, 1.0 / b.beta_per_s, b.dt_s)?;
                writeln!(out, "wanted sd(β̂)/β   {}", b.beta_accuracy)?;
                writeln!(out, "record           {:.1} s ({}), {:.0} samples, {:.0} time constants (Cramér–Rao bound)", b.record_s, hms(b.record_s), b.n_samples, b.record_time_constants)?;
                if let Some(m) = &mc {
                    writeln!(
                        out,
                        "Monte Carlo      sd(β̂)/β = {:.4} (95 % {:.4}…{:.4}) over {} runs ({} failed), mean β̂ {:.6} /s; bound {:.4}",
                        m.rel_sd, m.rel_sd_ci_low, m.rel_sd_ci_high, m.runs, m.failed, m.beta_mean_per_s, m.bound_rel_sd
                    )?;
                }
            }
        }
        Ok(())
    })?;
    Ok(ExitCode::SUCCESS)
}

fn fit_option(name: &str, p: &mut lexopt::Parser, o: &mut gpsnoise::fit::FitOptions) -> Result<bool, String> {
    match name {
        "model" => {
            let v = value(p)?;
            o.model = v.parse().map_err(|_| format!("--model wants gm1, gm2 or auto, got {v:?}"))?;
        }
        "white" => {
            o.white = match value(p)?.as_str() {
                "yes" => Some(true),
                "no" => Some(false),
                "auto" => None,
                v => return Err(format!("--white wants yes, no or auto, got {v:?}")),
            }
        }
        "dt-model" => o.dt_model_s = Some(parse_f64("--dt-model", &value(p)?)?),
        "omega-max" => o.bins.omega_max_rad_s = Some(parse_f64("--omega-max", &value(p)?)?),
        _ => return Ok(false),
    }
    Ok(true)
}

fn se(v: f64, s: f64) -> String {
    format!("{} ± {}", sig(v), sig(s))
}

pub(crate) fn sig(v: f64) -> String {
    if !v.is_finite() {
        "–".into()
    } else if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
        format!("{v:.4e}")
    } else {
        format!("{v:.5}")
    }
}

pub(crate) fn fit_text(out: &mut dyn Write, name: &str, f: &gpsnoise::fit::SeriesFit) -> std::io::Result<()> {
    writeln!(out, "{name}: selected {}", f.selected.map_or("none", |m| m.code()))?;
    if let Some(g) = &f.gm1 {
        writeln!(
            out,
            "  gm1  σ = {} m, β = {} /s (T = {:.0} s){}",
            se(g.sigma_m, g.sigma_m_se),
            se(g.beta_per_s, g.beta_per_s_se),
            g.time_constant_s,
            if g.with_white { format!(", white {} m", se(g.white_m, g.white_m_se)) } else { String::new() }
        )?;
        writeln!(out, "       S(ω) = {}/(ω² + {}), G(s) = {}/(s + {})", sig(g.psd_numerator), sig(g.psd_beta_sq), sig(g.tf_gain), sig(g.beta_per_s))?;
        writeln!(out, "       Δt = {} s: Ψ = {:.8}, gain {} m (eq. 12 would give {})", g.discrete.dt_s, g.discrete.psi, sig(g.discrete.gain_m), sig(g.discrete.paper_eq12_gain))?;
        writeln!(out, "       χ² {:.1} on {} bins, AICc {:.1}", g.stats.chi2, g.stats.n_bins, g.stats.aicc)?;
    }
    if let Some(g) = &f.gm2 {
        writeln!(
            out,
            "  gm2  a = {}, b = {}, ζ = {}, ω_n = {} rad/s{}",
            se(g.a, g.a_se),
            se(g.b, g.b_se),
            se(g.zeta, g.zeta_se),
            se(g.omega_n_rad_s, g.omega_n_rad_s_se),
            if g.with_white { format!(", white {} m", se(g.white_m, g.white_m_se)) } else { String::new() }
        )?;
        let c = g.tf_coefficients;
        writeln!(out, "       G(s) = ({} s + {})/(s² + {} s + {}), σ = {} m", sig(c[0]), sig(c[1]), sig(c[2]), sig(c[3]), sig(g.sigma_m))?;
        writeln!(out, "       χ² {:.1} on {} bins, AICc {:.1}", g.stats.chi2, g.stats.n_bins, g.stats.aicc)?;
    }
    if let Some(b) = f.beta_rel_sd_bound {
        writeln!(out, "  this record ({:.0} s) bounds sd(β̂)/β below by {:.1} % (Cramér–Rao)", f.record_s, 100.0 * b)?;
    }
    for w in &f.warnings {
        writeln!(out, "  warning: {}", w.message)?;
    }
    Ok(())
}

/// PSD and ML side by side for one axis: per order the PSD fit and ML's preferred variant (the
/// selected ones marked *), σ, white, τ_e with standard errors; then the method used and why.
pub(crate) fn ml_text(out: &mut dyn Write, name: &str, f: &gpsnoise::fit::SeriesFit, ml: Option<&gpsnoise::analyze::MlAxis>, mu: &gpsnoise::analyze::MethodUsed, psd_rows: bool) -> std::io::Result<()> {
    use gpsnoise::fit::Kind;
    use gpsnoise::model::ModelKind;
    writeln!(out, "{name}: PSD fit and maximum likelihood")?;
    writeln!(out, "  {:<4} {:<10} {:<24} {:<24} {:<24}", "", "kind", "σ (m)", "white (m)", "τ_e (s)")?;
    let row = |out: &mut dyn Write, who: &str, kind: Kind, selected: bool, v: [(f64, f64); 3]| {
        let mark = if selected { "*" } else { " " };
        let white = if kind.white() { se(v[1].0, v[1].1) } else { "–".into() };
        writeln!(out, "  {who:<4} {:<10} {:<24} {white:<24} {:<24}", format!("{}{mark}", kind.code()), se(v[0].0, v[0].1), se(v[2].0, v[2].1))
    };
    let white = |w: bool, k: Kind, kw: Kind| if w { kw } else { k };
    if psd_rows {
        if let Some(g) = &f.gm1 {
            row(out, "PSD", white(g.with_white, Kind::Gm1, Kind::Gm1White), f.selected == Some(ModelKind::Gm1), [(g.sigma_m, g.sigma_m_se), (g.white_m, g.white_m_se), (g.tau_e_s, g.tau_e_s_se)])?;
        }
        if let Some(g) = &f.gm2 {
            row(out, "PSD", white(g.with_white, Kind::Gm2, Kind::Gm2White), f.selected == Some(ModelKind::Gm2), [(g.sigma_m, g.sigma_m_se), (g.white_m, g.white_m_se), (g.tau_e_s, g.tau_e_s_se)])?;
        }
    }
    match ml {
        Some(ml) => {
            for m in [&ml.gm1, &ml.gm2].into_iter().flatten() {
                row(out, "ML", m.kind, ml.selected_kind == Some(m.kind), [(m.sigma_m, m.sigma_m_se), (m.white_m, m.white_m_se), (m.tau_e_s, m.tau_e_s_se)])?;
            }
            for w in ml.warnings.iter().chain(ml.models.iter().filter(|m| [&ml.gm1, &ml.gm2].iter().any(|p| p.as_ref().is_some_and(|p| p.kind == m.kind))).flat_map(|m| &m.warnings)) {
                writeln!(out, "  ML warning: {}", w.message)?;
            }
        }
        None => writeln!(out, "  ML not run")?,
    }
    let method = mu.method.map_or("none", |m| m.code());
    writeln!(out, "  method used: {method}{} ({}: {})", mu.kind.map_or(String::new(), |k| format!(" {}", k.code())), mu.why.code.code(), mu.why.message)
}

pub fn fit(args: Vec<OsString>) -> Result<ExitCode, String> {
    let mut p = lexopt::Parser::from_args(args);
    let (mut files, mut csv, mut axis, mut dt, mut lopts) = (Vec::new(), false, Axis::North, None, LogArgs::default());
    let mut po = psd::PsdOptions::default();
    let mut fo = gpsnoise::fit::FitOptions::default();
    let (mut json, mut ml, mut psd_text) = (false, true, true);
    while let Some(arg) = next(&mut p)? {
        if source_arg(&arg, &mut p, &mut files, &mut csv, &mut axis, &mut dt, &mut lopts)? {
            continue;
        }
        let Arg::Long(name) = &arg else { return Err(unexpected(arg)) };
        match name.as_str() {
            n if psd_option(n, &mut p, &mut po)? => {}
            n if fit_option(n, &mut p, &mut fo)? => {}
            "json" => json = true,
            "method" => {
                (ml, psd_text) = match value(&mut p)?.as_str() {
                    "both" => (true, true),
                    "psd" => (false, true),
                    "ml" => (true, false),
                    v => return Err(format!("--method wants psd, ml or both, got {v:?}")),
                }
            }
            _ => return Err(unexpected(arg)),
        }
    }
    let file = match super::ensemble::one_file(files, csv, lopts.truth.file.is_some(), "fit: --series FILE.csv (or FILE.nmea --axis A) missing")? {
        Ok(file) => file,
        Err(files) => return super::ensemble::fit(&files, axis, &lopts.log, &gpsnoise::analyze::FitSeriesOptions { psd: po, fit: fo, ml }, json, psd_text),
    };
    let src = if csv { Source::Csv { file, dt_s: dt } } else { Source::Log { file, axis, opts: lopts } };
    let input = load(src)?;
    let r = gpsnoise::analyze::fit_series(&input.x, input.dt_s, &gpsnoise::analyze::FitSeriesOptions { psd: po, fit: fo, ml }).map_err(|e| format!("{}: {e}", input.what))?;
    write_out(|out| {
        if json {
            serde_json::to_writer(&mut *out, &r)?;
            writeln!(out)
        } else {
            if psd_text {
                fit_text(out, &input.what, &r.fit)?;
            }
            if ml {
                ml_text(out, &input.what, &r.fit, r.ml.as_ref(), &r.method_used, psd_text)?;
            }
            Ok(())
        }
    })?;
    Ok(ExitCode::SUCCESS)
}

/// An option of `analyze` (and `compare`) other than `--json`: reading, `--no-ml`, `--seed`, the
/// PSD's and the fit's; false when `name` is none of them.
pub(crate) fn analyze_option(name: &str, p: &mut lexopt::Parser, o: &mut gpsnoise::analyze::AnalyzeOptions) -> Result<bool, String> {
    match name {
        "ignore-checksums" => o.ignore_checksums = true,
        "include-estimated" => o.include_estimated = true,
        "from" => o.from = Some(super::time_bound("--from", &value(p)?)?),
        "to" => o.to = Some(super::time_bound("--to", &value(p)?)?),
        "no-ml" => o.ml = false,
        "reference" => o.reference = Some(super::parse_reference(&value(p)?)?),
        "seed" => o.seed = value(p)?.parse().map_err(|_| "--seed wants a non-negative integer")?,
        _ => return Ok(psd_option(name, p, &mut o.psd)? || fit_option(name, p, &mut o.fit)?),
    }
    Ok(true)
}

pub fn analyze(args: Vec<OsString>) -> Result<ExitCode, String> {
    let mut p = lexopt::Parser::from_args(args);
    let mut o = gpsnoise::analyze::AnalyzeOptions::default();
    let (mut files, mut json, mut t) = (Vec::new(), false, truth::TruthArgs::default());
    while let Some(arg) = next(&mut p)? {
        match &arg {
            Arg::Value(v) => files.push(v.clone()),
            Arg::Long(n) if t.take(n, &mut p)? => {}
            Arg::Long(n) if n == "json" => json = true,
            Arg::Long(n) if analyze_option(n, &mut p, &mut o)? => {}
            _ => return Err(unexpected(arg)),
        }
    }
    o.validate()?;
    let file = match super::ensemble::one_file(files, false, t.file.is_some(), "analyze: FILE missing (use - for stdin)")? {
        Ok(file) => file,
        Err(files) => return super::ensemble::analyze(&files, &o, json),
    };
    let truth::Loaded { summary: s, series: ser, .. } = truth::load(&file, &o.log_options(), &t)?;
    crate::warn_receiver(&s);
    let a = gpsnoise::analyze::analyze_series(s, &ser, &o);
    write_out(|out| {
        if json {
            serde_json::to_writer(&mut *out, &a)?;
            return writeln!(out);
        }
        writeln!(out, "{}: {} fixed epochs, interval {} s", file.to_string_lossy(), a.summary.fixed_epochs, a.dt_s.map_or("–".into(), |d| d.to_string()))?;
        identification_text(out, &a.fits, &a.velocity_noise, &a.errors)
    })?;
    crate::usable(&file, &a.summary)?;
    Ok(ExitCode::SUCCESS)
}

/// The text of `analyze`'s fits per axis, velocity noise and errors.
pub(crate) fn identification_text(
    out: &mut dyn Write,
    fits: &std::collections::BTreeMap<&str, gpsnoise::analyze::AxisAnalysis>,
    velocity_noise: &std::collections::BTreeMap<&str, gpsnoise::analyze::VelocityNoise>,
    errors: &std::collections::BTreeMap<&str, String>,
) -> std::io::Result<()> {
    for (name, ax) in fits {
        fit_text(out, name, &ax.fit)?;
        ml_text(out, name, &ax.fit, ax.ml.as_ref(), &ax.method_used, true)?;
    }
    for (name, v) in velocity_noise {
        writeln!(
            out,
            "velocity {name}: σ = {} m/s, PSD slope {:.2} ± {:.2} dB/decade ({})",
            sig(v.flatness.sigma),
            v.flatness.slope_db_per_decade,
            v.flatness.slope_db_per_decade_se,
            if v.flatness.flat { "flat: band-limited white" } else { "not flat" }
        )?;
    }
    for (name, e) in errors {
        writeln!(out, "{name}: {e}")?;
    }
    Ok(())
}

/// Where the PSD planner took SR, and why.
fn at_text(p: &plan::PsdPlan) -> &'static str {
    match (p.at, p.at_asked) {
        (plan::At::Zero, plan::At::Largest) => "ω = 0, where |SR| is larger: conservative",
        (_, plan::At::Largest) => "its peak, where |SR| is larger: conservative",
        (plan::At::Zero, _) => "ω = 0",
        _ => "its peak",
    }
}

/// The log planner's options from `plan`'s flags.
fn log_plan_options(o: &plan::PlanOptions) -> plan::LogPlanOptions {
    let d = plan::LogPlanOptions::default();
    plan::LogPlanOptions {
        beta_per_s: o.beta_per_s.or(o.time_constant_s.map(|t| 1.0 / t)),
        eps_b: o.eps_b.unwrap_or(d.eps_b),
        eps_r: o.eps_r.unwrap_or(d.eps_r),
        at: o.at,
        beta_accuracy: o.beta_accuracy.unwrap_or(d.beta_accuracy),
        ..d
    }
}

/// The table of `gpsnoise plan FILE…`: what the logs give the planners, what more they need.
pub fn plan_log_text(out: &mut dyn Write, what: &str, r: &plan::LogPlan) -> std::io::Result<()> {
    let src = match r.beta_source {
        plan::BetaSource::Given => "given".to_string(),
        plan::BetaSource::Fitted => format!("fitted, se {:.3e} /s", r.beta_per_s_se.unwrap_or(f64::NAN)),
        plan::BetaSource::FittedUndetermined => "fitted, but this record does not determine it".to_string(),
    };
    writeln!(out, "{what}")?;
    writeln!(out, "record           {} samples in {} runs between gaps ({} present, longest run {})", r.n_present, r.n_runs, hms(r.present_s), hms(r.longest_run_s))?;
    writeln!(out, "β                {:.6e} /s ({src})", r.beta_per_s)?;
    writeln!(out, "segment          {} for ε_b = {} (SR taken at {})", hms(r.psd.segment_s), r.psd.eps_b, at_text(&r.psd))?;
    let gives = if r.per_record.len() == 1 { "this log        " } else { "these logs      " };
    writeln!(out, "{gives} n_d = {} segments, ε_r = {:.3}", r.n_segments_log, r.eps_r_log)?;
    writeln!(out, "for ε_r = {}     n_d = {}: {} more without gaps", r.psd.eps_r, r.psd.n_segments, hms(r.more_gap_free_s))?;
    writeln!(out, "sd(β̂)/β          ≥ {:.3} now (Cramér–Rao, first order, no floor); {} for {}: {} more", r.beta_rel_sd_bound, hms(r.beta.record_s), r.beta.beta_accuracy, hms(r.beta_more_s))
}
