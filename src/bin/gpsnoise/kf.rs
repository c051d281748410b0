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
        Format::Csv => write_sim_csv(&mut w, &s).map_err(|e| e.to_string()),
        Format::Text => write_sim_text(&mut w, &s).map_err(|e| e.to_string()),
    };
    written.and_then(|_| w.flush().map_err(|e| e.to_string())).map_err(|e| format!("writing the simulation: {e}"))?;
    Ok(ExitCode::SUCCESS)
}

fn write_sim_csv(w: &mut dyn Write, s: &paper::PaperSim) -> std::io::Result<()> {
    let state = ["p", "v", "a", "e"];
    let mut head = vec!["k".to_owned(), "t_s".into(), "p".into(), "v".into(), "a".into(), "e".into(), "z_pos".into(), "z_vel".into()];
    for r in &s.runs {
        let m = r.method.replace('-', "_");
        for c in ["p", "v", "a", "var_p", "var_v", "var_a", "nees"] {
            head.push(format!("{m}_{c}"));
        }
        if r.gain_rows > 0 {
            head.push(format!("{m}_nis"));
            for st in &state[..r.gain_rows] {
                head.push(format!("{m}_k_{st}_pos"));
                head.push(format!("{m}_k_{st}_vel"));
            }
        }
    }
    writeln!(w, "{}", head.join(","))?;
    let t = &s.truth;
    let mut row = String::new();
    for k in 0..s.t_s.len() {
        use std::fmt::Write as _;
        row.clear();
        let _ = write!(row, "{k},{},{},{},{},{},{},{}", s.t_s[k], t.p[k], t.v[k], t.a[k], t.e[k], s.z_pos[k], s.z_vel[k]);
        for r in &s.runs {
            let e = &r.estimates;
            let _ = write!(row, ",{},{},{},{},{},{},{}", e.p[k], e.v[k], e.a[k], e.var_p[k], e.var_v[k], e.var_a[k], r.nees[k]);
            if r.gain_rows > 0 {
                let _ = write!(row, ",{}", r.nis[k]);
                for g in &r.gains[k * 2 * r.gain_rows..(k + 1) * 2 * r.gain_rows] {
                    let _ = write!(row, ",{g}");
                }
            }
        }
        writeln!(w, "{row}")?;
    }
    Ok(())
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
    writeln!(w, "{:<18} {:>10} {:>12} {:>13} {:>10} {:>9} {:>11}", "method", "RMS p (m)", "RMS v (m/s)", "RMS a (m/s²)", "mean NEES", "mean NIS", "max cond Σ")?;
    for r in &s.runs {
        let opt = |x: f64, prec: usize| if x.is_finite() { format!("{x:.prec$}") } else { "–".into() };
        writeln!(
            w,
            "{:<18} {:>10.4} {:>12.5} {:>13.6} {:>10} {:>9} {:>11}",
            r.method,
            r.rms_p_m,
            r.rms_v_mps,
            r.rms_a_mps2,
            opt(r.mean_nees, 2),
            opt(r.mean_nis, 2),
            opt(r.max_cond_innov, 1)
        )?;
    }
    writeln!(
        w,
        "NEES of p, v, a per step: χ²({}), 95 % band {}..{}; NIS: χ²({}), {}..{}",
        s.nees_dof, s.nees_band95[0], s.nees_band95[1], s.nis_dof, s.nis_band95[0], s.nis_band95[1]
    )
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
}
