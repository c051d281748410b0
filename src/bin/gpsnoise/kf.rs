//! `gpsnoise kf` and `gpsnoise paper-sim` (issue 5): the Kalman filters of `gpsnoise::kalman`
//! on a CSV of measurements, and the paper's section 4 simulation.

use std::ffi::OsString;
use std::io::{BufWriter, Read, Write};
use std::process::ExitCode;

use gpsnoise::kalman::paper::{self, PaperSimOptions};
use gpsnoise::kalman::{self, AxisModel, Method, Prior, Setup, DEFAULT_EPS};

fn value(p: &mut lexopt::Parser, name: &str) -> Result<String, String> {
    p.value()
        .map_err(|e| format!("{name}: {e}"))?
        .into_string()
        .map_err(|v| format!("{name}: not UTF-8: {v:?}"))
}

fn number(name: &str, v: &str) -> Result<f64, String> {
    v.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("{name}: not a number: {v:?}"))
}

fn triple(name: &str, v: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = v.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("{name} wants three numbers a,b,c, got {v:?}"));
    }
    Ok([number(name, parts[0])?, number(name, parts[1])?, number(name, parts[2])?])
}

/// Reads the `z_pos,z_vel` CSV: one row per step, an optional header `z_pos,z_vel`, blank lines
/// skipped; the error names the line.
pub fn parse_measurements(text: &str) -> Result<(Vec<f64>, Vec<f64>), String> {
    let (mut zp, mut zv) = (Vec::new(), Vec::new());
    let mut seen_row = false;
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if !seen_row && fields == ["z_pos", "z_vel"] {
            seen_row = true;
            continue;
        }
        seen_row = true;
        if fields.len() != 2 {
            return Err(format!("line {line_no}: want two values z_pos,z_vel, got {} ({line:?})", fields.len()));
        }
        let num = |what: &str, s: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("line {line_no}: {what} is not a finite number: {s:?}"))
        };
        zp.push(num("z_pos", fields[0])?);
        zv.push(num("z_vel", fields[1])?);
    }
    Ok((zp, zv))
}

/// Writes the `p,v,a,var_p,var_v,var_a` CSV.
pub fn write_estimates(out: &mut dyn Write, e: &kalman::Estimates) -> std::io::Result<()> {
    writeln!(out, "p,v,a,var_p,var_v,var_a")?;
    for k in 0..e.len() {
        writeln!(out, "{},{},{},{},{},{}", e.p[k], e.v[k], e.a[k], e.var_p[k], e.var_v[k], e.var_a[k])?;
    }
    Ok(())
}

/// The model options shared by `kf` and `paper-sim`; `Ok(true)` when `name` was one of them.
fn model_option(name: &str, p: &mut lexopt::Parser, m: &mut [Option<f64>; 5], prior: &mut Prior, eps: &mut f64) -> Result<bool, String> {
    let names = ["dt", "q", "d", "v", "psi"];
    let flag = format!("--{name}");
    if let Some(i) = names.iter().position(|n| *n == name) {
        m[i] = Some(number(&flag, &value(p, &flag)?)?);
        return Ok(true);
    }
    match name {
        "x0" => prior.x0 = triple(&flag, &value(p, &flag)?)?,
        "p0" => prior.p0 = triple(&flag, &value(p, &flag)?)?,
        "eps" => *eps = number(&flag, &value(p, &flag)?)?,
        _ => return Ok(false),
    }
    Ok(true)
}

/// The long option's name, owned (so that the parser can be borrowed again).
fn long_name(arg: &lexopt::Arg) -> Option<String> {
    match arg {
        lexopt::Arg::Long(n) => Some((*n).to_owned()),
        _ => None,
    }
}

/// `gpsnoise kf --method M --dt S --q Q --d D --v V --psi PSI [--x0 p,v,a] [--p0 pp,vv,aa]
/// [--eps E] [--input FILE.csv]`.
pub fn kf(args: Vec<OsString>) -> Result<ExitCode, String> {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    kf_io(args, &mut stdin.lock(), &mut stdout.lock())
}

fn kf_io(args: Vec<OsString>, stdin: &mut dyn Read, out: &mut dyn Write) -> Result<ExitCode, String> {
    let mut p = lexopt::Parser::from_args(args);
    let mut method = None;
    let mut input: Option<OsString> = None;
    let mut m = [None; 5];
    let mut prior = Prior::default();
    let mut eps = DEFAULT_EPS;
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        let Some(name) = long_name(&arg) else { return Err(arg.unexpected().to_string()) };
        if model_option(&name, &mut p, &mut m, &mut prior, &mut eps)? {
            continue;
        }
        match name.as_str() {
            "method" => method = Some(Method::parse(&value(&mut p, "--method")?)?),
            "input" => input = Some(p.value().map_err(|e| e.to_string())?),
            _ => return Err(format!("invalid option '--{name}'")),
        }
    }
    let method = method.ok_or("kf: --method missing (hybrid, bryson-henrikson, augmented or naive)")?;
    let names = ["--dt", "--q", "--d", "--v", "--psi"];
    let mut vals = [0.0; 5];
    for i in 0..5 {
        vals[i] = m[i].ok_or_else(|| format!("kf: {} missing (the model needs --dt --q --d --v --psi)", names[i]))?;
    }
    let setup = Setup { model: AxisModel { dt_s: vals[0], q: vals[1], d: vals[2], v: vals[3], psi: vals[4] }, prior, eps };
    setup.validate()?;
    let mut text = String::new();
    let (read, name) = match &input {
        Some(path) if path != "-" => {
            let name = path.to_string_lossy().into_owned();
            (std::fs::File::open(path).and_then(|mut f| f.read_to_string(&mut text)), name)
        }
        _ => (stdin.read_to_string(&mut text), "stdin".to_owned()),
    };
    read.map_err(|e| format!("{name}: {e}"))?;
    let (zp, zv) = parse_measurements(&text).map_err(|e| format!("{name}: {e}"))?;
    if zp.is_empty() {
        return Err(format!("{name}: no measurements: the input is empty"));
    }
    let e = kalman::run(method, &setup, &zp, &zv)?;
    let mut w = BufWriter::new(out);
    write_estimates(&mut w, &e).and_then(|_| w.flush()).map_err(|e| format!("writing the estimates: {e}"))?;
    Ok(ExitCode::SUCCESS)
}

/// `gpsnoise paper-sim [--seed S] [--steps N] [--method M[,M…]] [--csv|--json]` plus the model
/// options of `kf` to change the paper's parameters.
pub fn paper_sim(args: Vec<OsString>) -> Result<ExitCode, String> {
    let stdout = std::io::stdout();
    paper_sim_io(args, &mut stdout.lock())
}

#[derive(PartialEq)]
enum Format {
    Text,
    Csv,
    Json,
}

fn paper_sim_io(args: Vec<OsString>, out: &mut dyn Write) -> Result<ExitCode, String> {
    let mut p = lexopt::Parser::from_args(args);
    let mut o = PaperSimOptions::default();
    let mut m: [Option<f64>; 5] = [None; 5];
    let mut prior = Prior { x0: o.x0, p0: o.p0 };
    let mut eps = o.eps;
    let mut methods: Vec<Method> = Vec::new();
    let mut format = Format::Text;
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        let Some(name) = long_name(&arg) else { return Err(arg.unexpected().to_string()) };
        if model_option(&name, &mut p, &mut m, &mut prior, &mut eps)? {
            continue;
        }
        match name.as_str() {
            "seed" => o.seed = value(&mut p, "--seed")?.trim().parse().map_err(|_| "--seed wants a non-negative integer")?,
            "steps" => o.steps = value(&mut p, "--steps")?.trim().parse().map_err(|_| "--steps wants a positive integer")?,
            "method" => {
                for m in value(&mut p, "--method")?.split(',') {
                    methods.push(Method::parse(m.trim())?);
                }
            }
            "no-smoother" => o.smoother = false,
            "band-runs" => o.band_runs = value(&mut p, "--band-runs")?.trim().parse().map_err(|_| "--band-runs wants a non-negative integer")?,
            "csv" => format = Format::Csv,
            "json" => format = Format::Json,
            _ => return Err(format!("invalid option '--{name}'")),
        }
    }
    if !methods.is_empty() {
        o.methods = methods;
    }
    for (slot, v) in [&mut o.dt_s, &mut o.q, &mut o.d, &mut o.v, &mut o.psi].into_iter().zip(m) {
        if let Some(v) = v {
            *slot = v;
        }
    }
    (o.x0, o.p0, o.eps) = (prior.x0, prior.p0, eps);
    let s = paper::paper_sim(&o)?;
    let mut w = BufWriter::new(out);
    let written = match format {
        Format::Json => serde_json::to_writer(&mut w, &s).map_err(|e| e.to_string()).and_then(|_| writeln!(w).map_err(|e| e.to_string())),
        Format::Csv => s.write_csv(&mut w).map_err(|e| e.to_string()),
        Format::Text => write_sim_text(&mut w, &s).map_err(|e| e.to_string()),
    };
    written.and_then(|_| w.flush().map_err(|e| e.to_string())).map_err(|e| format!("writing the simulation: {e}"))?;
    Ok(ExitCode::SUCCESS)
}

fn write_sim_text(w: &mut dyn Write, s: &paper::PaperSim) -> std::io::Result<()> {
    let o = &s.options;
    writeln!(
        w,
        "paper simulation: seed {}, {} steps ({} s at Δt = {} s), q = {:e}, D = {:e}, V = {:e}, Ψ = {}",
        o.seed,
        o.steps,
        o.steps as f64 * o.dt_s,
        o.dt_s,
        o.q,
        o.d,
        o.v,
        o.psi
    )?;
    writeln!(w, "{:<18} {:>10} {:>12} {:>13} {:>10} {:>9} {:>9} {:>11}", "method", "RMS p (m)", "RMS v (m/s)", "RMS a (m/s²)", "mean NEES", "in band", "mean NIS", "max cond Σ")?;
    for r in &s.runs {
        let opt = |x: f64, prec: usize| if x.is_finite() { format!("{x:.prec$}") } else { "–".into() };
        writeln!(
            w,
            "{:<18} {:>10.4} {:>12.5} {:>13.6} {:>10} {:>9} {:>9} {:>11}",
            r.method,
            r.rms_p_m,
            r.rms_v_mps,
            r.rms_a_mps2,
            opt(r.mean_nees, 2),
            match r.mean_nees_inside {
                Some(true) => "yes",
                Some(false) => "NO",
                None => "–",
            },
            opt(r.mean_nis, 2),
            opt(r.max_cond_innov, 1)
        )?;
    }
    writeln!(
        w,
        "NEES of p, v, a per step: χ²({}), 95 % band {}..{}; NIS: χ²({}), {}..{}",
        s.nees_dof, s.nees_band95[0], s.nees_band95[1], s.nis_dof, s.nis_band95[0], s.nis_band95[1]
    )?;
    if let Some(b) = s.mean_nees_band95 {
        writeln!(w, "mean NEES over {} steps: 95 % band {:.3}..{:.3} (the exact filter's mean NEES over {} Monte Carlo runs: successive NEES values are correlated)", s.options.steps, b[0], b[1], s.mean_nees_band_runs)?;
    }
    writeln!(w, "mean NIS over {} steps: 95 % band {:.4}..{:.4} (χ²(2N)/N)", s.options.steps, s.mean_nis_band95[0], s.mean_nis_band95[1])
}

/// `gpsnoise filter FILE.nmea [--json|--csv] [options]`: every axis of a log filtered
/// (`gpsnoise::kalman::log`): models from identification or by hand, hybrid filter, RTS
/// smoother and the naive filter.
pub fn filter(args: Vec<OsString>) -> Result<ExitCode, String> {
    let stdout = std::io::stdout();
    filter_io(args, &mut stdout.lock())
}

fn filter_io(args: Vec<OsString>, out: &mut dyn Write) -> Result<ExitCode, String> {
    use gpsnoise::kalman::log::{self, FilterLogOptions};
    let mut p = lexopt::Parser::from_args(args);
    let mut o = FilterLogOptions::default();
    let mut files: Vec<OsString> = Vec::new();
    let mut format = Format::Text;
    let mut t = crate::truth::TruthArgs::default();
    let mut q_given = false;
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        let name = match &arg {
            lexopt::Arg::Value(v) => {
                files.push(v.clone());
                continue;
            }
            lexopt::Arg::Long(n) => (*n).to_owned(),
            _ => return Err(arg.unexpected().to_string()),
        };
        let flag = format!("--{name}");
        let axis = |suffix: &str| ["north", "east", "up"].iter().position(|a| *a == suffix);
        match name.as_str() {
            n if t.take(n, &mut p)? => {}
            "json" => format = Format::Json,
            "csv" => format = Format::Csv,
            "q" => {
                o.q = number(&flag, &value(&mut p, &flag)?)?;
                q_given = true;
            }
            "p0" => o.p0 = triple(&flag, &value(&mut p, &flag)?)?,
            "seed" => o.seed = value(&mut p, &flag)?.trim().parse().map_err(|_| "--seed wants a non-negative integer")?,
            "reference" => o.reference = Some(crate::parse_reference(&value(&mut p, &flag)?)?),
            "ignore-checksums" => o.ignore_checksums = true,
            "include-estimated" => o.include_estimated = true,
            "from" => o.from = Some(crate::time_bound("--from", &value(&mut p, &flag)?)?),
            "to" => o.to = Some(crate::time_bound("--to", &value(&mut p, &flag)?)?),
            "no-smoother" => o.smoother = false,
            "no-naive" => o.naive = false,
            "bridge-gaps" => o.psd.bridge_gaps_s = Some(number(&flag, &value(&mut p, &flag)?)?),
            n if n.strip_prefix("model-").and_then(axis).is_some() => {
                let m = Some(crate::parse_axis_model(&flag, &value(&mut p, &flag)?)?);
                match axis(&n[6..]).unwrap() {
                    0 => o.models.north = m,
                    1 => o.models.east = m,
                    _ => o.models.up = m,
                }
            }
            n if n.strip_prefix("vel-sigma-").and_then(axis).is_some() => {
                let v = Some(number(&flag, &value(&mut p, &flag)?)?);
                match axis(&n[10..]).unwrap() {
                    0 => o.vel_sigma_mps.north = v,
                    1 => o.vel_sigma_mps.east = v,
                    _ => o.vel_sigma_mps.up = v,
                }
            }
            _ => return Err(format!("invalid option '--{name}'")),
        }
    }
    let file = match crate::ensemble::one_file(files, false, t.file.is_some(), "filter: FILE missing (use - for stdin)")? {
        Ok(file) => file,
        Err(_) if matches!(format, Format::Csv) => return Err("filter --csv writes one log: give one FILE".into()),
        Err(files) => {
            o.validate()?;
            return crate::ensemble::filter(&files, &o, matches!(format, Format::Json), &mut BufWriter::new(out), write_filter_text);
        }
    };
    // Against a truth the vehicle is filtered, with q from the truth's motion unless given.
    o.q_from_truth = t.file.is_some() && !q_given;
    o.validate()?;
    let fname = file.to_string_lossy().into_owned();
    let l = crate::truth::load(&file, &o.log_options(), &t)?;
    let f = match &l.aligned {
        Some(a) => gpsnoise::kalman::vehicle::filter_truth(l.summary, &l.series, a, &o),
        None => log::filter_series(l.summary, &l.series, &o),
    };
    crate::warn_receiver(&f.summary);
    crate::usable(&file, &f.summary)?;
    let mut w = BufWriter::new(out);
    let written = match format {
        Format::Json => serde_json::to_writer(&mut w, &f).map_err(|e| e.to_string()).and_then(|_| writeln!(w).map_err(|e| e.to_string())),
        Format::Csv => f.write_csv(&mut w).map_err(|e| e.to_string()),
        Format::Text => write_filter_text(&mut w, &f).map_err(|e| e.to_string()),
    };
    written.and_then(|_| w.flush().map_err(|e| e.to_string())).map_err(|e| format!("writing the filtered log: {e}"))?;
    if f.axes.is_empty() {
        let why: Vec<String> = f.errors.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        return Err(format!("{fname}: nothing filtered ({})", why.join("; ")));
    }
    Ok(ExitCode::SUCCESS)
}


fn write_filter_text(w: &mut dyn Write, f: &gpsnoise::kalman::log::FilterLog) -> std::io::Result<()> {
    let s = &f.summary;
    writeln!(w, "log: {} epochs with a fix, interval {} s, {} gaps", s.fixed_epochs, f.dt_s.map_or("–".into(), |d| d.to_string()), s.gaps.count)?;
    let q = if f.options.q_from_truth { "from the truth's motion per axis (below)".to_owned() } else { format!("{:e} m²/s⁵", f.options.q) };
    writeln!(w, "process model: constant white-noise jerk, q = {q}; prior variances p, v, a = {:?}", f.options.p0)?;
    writeln!(
        w,
        "{:<6} {:>4} {:>8} {:>10} {:>9} {:>10} {:>11} {:>9} {:>9}  {:>8} {:>10} {:>10} {:>9}",
        "axis", "kind", "σ (m)", "β (1/s)", "white (m)", "source", "σ_v (m/s)", "epochs", "restarts", "raw (m)", "filter (m)", "smooth (m)", "naive (m)"
    )?;
    for name in ["north", "east", "up"] {
        let Some(a) = f.axes.get(name) else { continue };
        let Some(m) = &a.model else { continue };
        let opt = |x: Option<f64>, p: usize| x.map_or("–".to_owned(), |v| format!("{v:.p$}"));
        writeln!(
            w,
            "{:<6} {:>4} {:>8.3} {:>10} {:>9.3} {:>10} {:>11} {:>9} {:>9}  {:>8.3} {:>10.3} {:>10} {:>9}",
            name,
            m.error.kind(),
            m.error.sigma_m(),
            // A second order's parameters are in --json.
            opt(match m.error { gpsnoise::kalman::log::ErrorModel::Gm1 { beta_per_s, .. } => Some(beta_per_s), _ => None }, 5),
            m.error.white_m(),
            m.source,
            opt(m.vel_sigma_mps, 4),
            a.position_epochs,
            a.restarts,
            a.rms.raw_m,
            a.rms.filtered_m,
            opt(a.rms.smoothed_m, 3),
            opt(a.rms.naive_m, 3)
        )?;
    }
    if let Some(t) = &f.truth {
        let g = t.frame_origin;
        writeln!(
            w,
            "(raw … naive: RMS against the truth at the {} matched epochs, the vehicle filtered in North/East/Up at the truth's first ({:.7}°, {:.7}°, {:.3} m), offsets {})",
            t.matched,
            g.lat_deg,
            g.lon_deg,
            g.height_m,
            if t.offsets_removed { "removed" } else { "kept" }
        )?;
        for name in ["north", "east", "up"] {
            let Some((a, at)) = f.axes.get(name).and_then(|a| a.truth.as_ref().map(|t| (a, t))) else { continue };
            let n = &at.nees_filtered;
            writeln!(
                w,
                "{name:<6} q = {:.3e} m²/s⁵ ({}); NEES of the filter: mean {:.2} (95 % band {:.2}..{:.2}, n_eff {:.0}), within ±1σ {:.1} %, ±2σ {:.1} % (χ²(1): 68.3 %, 95.4 %)",
                a.model.as_ref().map_or(f64::NAN, |m| m.q_m2_s5),
                crate::truth::code(at.q_source),
                n.mean,
                n.band95[0],
                n.band95[1],
                n.n_eff,
                100.0 * n.within_1sigma,
                100.0 * n.within_2sigma
            )?;
        }
    } else {
        writeln!(w, "(raw … naive: RMS about the mean of the raw positions, the errors of a static receiver)")?;
    }
    for name in ["north", "east", "up"] {
        if let Some(a) = f.axes.get(name) {
            for m in &a.warnings {
                writeln!(w, "warning: {name}: {}", m.message)?;
            }
        }
    }
    for (k, e) in &f.errors {
        writeln!(w, "error: {k}: {e}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<OsString> {
        s.split_whitespace().map(OsString::from).collect()
    }

    const MODEL: &str = "--dt 0.05 --q 1e-6 --d 1e-4 --v 9e-4 --psi 0.999925";

    #[test]
    fn kf_reads_csv_with_or_without_header_and_writes_the_core_estimates() {
        let csv = "z_pos,z_vel\n0.5,0.01\n0.52,0.02\r\n\n0.49,-0.01\n";
        let mut out = Vec::new();
        kf_io(args(&format!("--method hybrid {MODEL}")), &mut csv.as_bytes(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "p,v,a,var_p,var_v,var_a");
        assert_eq!(lines.len(), 4);
        let setup = Setup { model: AxisModel::PAPER, prior: Prior::default(), eps: DEFAULT_EPS };
        let e = kalman::run(Method::Hybrid, &setup, &[0.5, 0.52, 0.49], &[0.01, 0.02, -0.01]).unwrap();
        assert_eq!(lines[3], format!("{},{},{},{},{},{}", e.p[2], e.v[2], e.a[2], e.var_p[2], e.var_v[2], e.var_a[2]));
        // No header: the same.
        let mut out2 = Vec::new();
        kf_io(args(&format!("--method hybrid {MODEL}")), &mut "0.5,0.01\n0.52,0.02\n0.49,-0.01".as_bytes(), &mut out2).unwrap();
        assert_eq!(String::from_utf8(out2).unwrap(), text);
    }

    #[test]
    fn kf_errors_name_the_line_or_option() {
        let run = |a: &str, csv: &str| kf_io(args(a), &mut csv.as_bytes(), &mut Vec::new()).unwrap_err();
        let m = format!("--method naive {MODEL}");
        assert_eq!(run(&m, "z_pos,z_vel\n1,2\n3\n"), "stdin: line 3: want two values z_pos,z_vel, got 1 (\"3\")");
        assert_eq!(run(&m, "1,2\n1,x\n"), "stdin: line 2: z_vel is not a finite number: \"x\"");
        assert_eq!(run(&m, "1,2\nnan,1\n"), "stdin: line 2: z_pos is not a finite number: \"nan\"");
        assert!(run(&m, "z,w\n").starts_with("stdin: line 1: z_pos"));
        assert!(run("--method hybrid --dt 0.05", "").contains("--q missing"));
        assert!(run("--dt 0.05", "").contains("--method missing"));
        assert!(run(&format!("--method kalman {MODEL}"), "").contains("unknown method"));
        assert!(run(&format!("{m} --psi 1.5"), "").contains("psi must be in [0, 1)"));
        assert!(run(&format!("{m} --x0 1,2"), "").contains("--x0 wants three numbers"));
        assert!(run(&format!("{m} --input /nonexistent.csv"), "").starts_with("/nonexistent.csv:"));
    }

    #[test]
    fn paper_sim_formats() {
        let mut out = Vec::new();
        paper_sim_io(args("--seed 3 --steps 50 --method hybrid,naive --csv"), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let head = text.lines().next().unwrap();
        assert!(head.starts_with("k,t_s,p,v,a,e,z_pos,z_vel,hybrid_p,"), "{head}");
        assert!(head.contains("hybrid_k_e_vel") && head.contains("naive_k_a_pos") && !head.contains("naive_k_e") && head.contains("rts_nees"));
        assert_eq!(text.lines().count(), 51);
        let cols = head.split(',').count();
        assert!(text.lines().all(|l| l.split(',').count() == cols));
        let mut out = Vec::new();
        paper_sim_io(args("--steps 20 --json"), &mut out).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        assert_eq!(v["runs"].as_array().unwrap().len(), 6);
        assert_eq!(v["runs"][5]["mean_nis"], serde_json::Value::Null);
        let mut out = Vec::new();
        paper_sim_io(args("--steps 200"), &mut out).unwrap();
        assert!(String::from_utf8(out).unwrap().contains("bryson-henrikson"));
        assert!(paper_sim_io(args("--steps 0"), &mut Vec::new()).unwrap_err().contains("steps"));
    }

    fn err_of(a: &str) -> String {
        filter_io(args(a), &mut Vec::new()).unwrap_err()
    }

    #[test]
    fn filter_formats_and_errors() {
        let o = gpsnoise::sim::SimOptions { hours: 0.25, ..Default::default() };
        let (bytes, _) = gpsnoise::sim::simulate(&o);
        let path = std::env::temp_dir().join(format!("gpsnoise-filter-test-{}.nmea", std::process::id()));
        std::fs::write(&path, &bytes).unwrap();
        let p = path.to_string_lossy().into_owned();
        let hand = "--model-north 4.053,0.0023 --model-east 3.023,0.002 --model-up 10.93,0.0016 --vel-sigma-north 0.03 --vel-sigma-east 0.03";
        let mut out = Vec::new();
        filter_io(args(&format!("{p} --csv {hand}")), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let head = text.lines().next().unwrap();
        assert!(head.starts_with("t_s,north_raw_m,north_raw_velocity_mps,north_filtered_m,north_filtered_sd_m,"), "{head}");
        assert!(head.contains("up_smoothed_sd_m") && head.contains("east_naive_sd_m"));
        assert_eq!(text.lines().count(), 901);
        let cols = head.split(',').count();
        assert!(text.lines().all(|l| l.split(',').count() == cols));
        let mut out = Vec::new();
        filter_io(args(&format!("{p} --json {hand} --q 1e-6")), &mut out).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        assert_eq!(v["axes"]["north"]["model"]["source"], "given");
        assert_eq!(v["axes"]["up"]["model"]["vel_sigma_mps"], serde_json::Value::Null);
        assert_eq!(v["options"]["q"], 1e-6);
        assert_eq!(v["axes"]["east"]["filtered_m"].as_array().unwrap().len(), 900);
        // A second order and a white floor by hand: the filter uses them and says so.
        let mut out = Vec::new();
        filter_io(args(&format!("{p} --json --model-north gm2:0.8,0.015,5.4,0.0128,0.2 --model-east 3,0.002,0.5")), &mut out).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        let (n, e) = (&v["axes"]["north"]["model"], &v["axes"]["east"]["model"]);
        assert_eq!((n["zeta"].as_f64(), n["white_m"].as_f64(), n["phi"].as_array().map(|a| a.len())), (Some(5.4), Some(0.2), Some(4)), "{n}");
        assert_eq!((e["beta_per_s"].as_f64(), e["white_m"].as_f64()), (Some(0.002), Some(0.5)), "{e}");
        assert!(err_of(&format!("{p} --model-north gm2:1,2,3")).contains("gm2:A,B,ZETA"));
        let mut out = Vec::new();
        filter_io(args(&format!("{p} {hand}")), &mut out).unwrap();
        let t = String::from_utf8(out).unwrap();
        assert!(t.contains("north") && t.contains("given") && t.contains("positions alone"), "{t}");
        let err = err_of;
        assert!(err(&format!("{p} --model-north 4")).contains("SIGMA_M,BETA_PER_S"));
        assert!(err(&format!("{p} --q -1")).contains("q must be"));
        assert!(err(&format!("{p} --model-west 1,1")).contains("invalid option"));
        assert!(err("").contains("FILE missing"));
        assert!(err("/nonexistent.nmea").starts_with("/nonexistent.nmea:"));
        std::fs::write(&path, b"garbage\n").unwrap();
        assert!(err(&p).contains("nothing usable"));
        let _ = std::fs::remove_file(&path);
    }
}
