//! `gpsnoise compare LOG1 LOG2 …`: receivers side by side (src/compare.rs).

use std::ffi::OsString;
use std::process::ExitCode;

use gpsnoise::analyze::AnalyzeOptions;
use gpsnoise::compare::{self, Comparison, Member};

use super::batch::{par_map_ordered, read_log};
use super::spectra::{analyze_option, next, sig, unexpected, write_out, Arg};

pub(crate) fn compare(args: Vec<OsString>) -> Result<ExitCode, String> {
    let mut p = lexopt::Parser::from_args(args);
    let mut o = AnalyzeOptions::default();
    let (mut files, mut json) = (Vec::new(), false);
    while let Some(arg) = next(&mut p)? {
        match &arg {
            Arg::Value(v) => files.push(v.clone()),
            Arg::Long(n) if n == "json" => json = true,
            Arg::Long(n) if analyze_option(n, &mut p, &mut o)? => {}
            _ => return Err(unexpected(arg)),
        }
    }
    if files.len() < 2 {
        return Err("compare: give two logs or more (LOG1 LOG2 …)".into());
    }
    let mut members = Vec::with_capacity(files.len());
    let mut failed = Vec::new();
    let lo = o.log_options();
    par_map_ordered(&files, |f| read_log(f, &lo).map(|log| Member::new(f.to_string_lossy().into_owned(), log, &o)), |_, m| match m {
        Ok(m) => members.push(m),
        Err(e) => failed.push(e),
    });
    if let Some(e) = failed.first() {
        return Err(e.clone());
    }
    for m in &members {
        super::warn_receiver(&m.analysis.summary);
    }
    let c = compare::compare(&members);
    write_out(|out| {
        if json {
            serde_json::to_writer(&mut *out, &c)?;
            return writeln!(out);
        }
        write!(out, "{}", text(&c))
    })?;
    for m in &members {
        super::usable(std::ffi::OsStr::new(&m.file), &m.analysis.summary)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

fn pm(v: Option<f64>, se: Option<f64>) -> String {
    match v {
        Some(v) => format!("{} ± {}", sig(v), se.map_or("–".into(), sig)),
        None => "–".into(),
    }
}

fn code<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v).ok().and_then(|v| v.as_str().map(str::to_owned)).unwrap_or_else(|| "–".into())
}

/// The text table: one block of rows per log, then the pairs.
fn text(c: &Comparison) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    // The table names each log by its file name; the paths come first.
    let names: Vec<&str> = c.logs.iter().map(|r| std::path::Path::new(&r.file).file_name().and_then(|n| n.to_str()).unwrap_or(&r.file)).collect();
    let w = names.iter().map(|n| n.chars().count()).max().unwrap_or(0).max(4);
    for (i, r) in c.logs.iter().enumerate() {
        let _ = writeln!(o, "log {}: {}", i + 1, r.file);
    }
    let _ = writeln!(o, "\n{:<3} {:<w$} {:>8} {:>10} {:>8} {:>9} {:>9} {:>9}  {:<8} receiver", "log", "file", "rate Hz", "span s", "fixed", "CEP50 m", "CEP95 m", "V95 m", "state");
    for (i, r) in c.logs.iter().enumerate() {
        let _ = writeln!(
            o,
            "{:<3} {:<w$} {:>8} {:>10} {:>8} {:>9} {:>9} {:>9}  {:<8} {} ({})",
            i + 1,
            names[i],
            opt(r.receiver.rate_hz, 3),
            opt(r.duration_s, 0),
            r.fixed_epochs,
            opt(r.cep50_m, 3),
            opt(r.cep95_m, 3),
            opt(r.vertical95_m, 3),
            code(&r.receiver.state),
            r.receiver.talkers.join(" "),
            r.receiver.sentence_types.join(" ")
        );
    }
    let _ = writeln!(o, "\n{:<3} {:<6} {:<10} {:<6} {:>24} {:>28} {:>24}", "log", "axis", "model", "method", "σ (m)", "β (1/s)", "τ_e (s)");
    for (i, r) in c.logs.iter().enumerate() {
        for (axis, a) in &r.axes {
            let _ = writeln!(
                o,
                "{:<3} {:<6} {:<10} {:<6} {:>24} {:>28} {:>24}",
                i + 1,
                axis,
                a.kind.map_or("–", |k| k.code()),
                a.method.map_or("–", |m| m.code()),
                pm(a.sigma_m, a.sigma_m_se),
                pm(a.beta_per_s, a.beta_per_s_se),
                pm(a.tau_e_s, a.tau_e_s_se)
            );
        }
        for (axis, e) in &r.errors {
            let _ = writeln!(o, "{:<3} {axis:<6} {e}", i + 1);
        }
    }
    if c.pairs.is_empty() {
        let _ = writeln!(o, "\nno two logs share {} epochs or more: no differences", compare::MIN_COMMON_EPOCHS);
    }
    for p in &c.pairs {
        let _ = writeln!(o, "\nlogs {} − {}: {} common epochs every {} s, {} … {}", p.a + 1, p.b + 1, p.common_epochs, sig(p.interval_s), p.start_utc, p.end_utc);
        let _ = writeln!(o, "  {:<6} {:>10} {:>10} {:>10} {:>8}   {:>8} {:>10} {:>20}", "axis", "mean m", "std m", "RMS m", "n", "r", "n_eff", "95 % interval");
        for (axis, d) in &p.differences {
            let (r, n_eff, ci) = match p.correlation.get(axis) {
                Some(k) => (format!("{:.3}", k.r), opt(k.n_eff, 0), match (k.ci_low, k.ci_high) {
                    (Some(l), Some(h)) => format!("[{l:.3}, {h:.3}]"),
                    _ => "–".into(),
                }),
                None => ("–".into(), "–".into(), "–".into()),
            };
            let _ = writeln!(o, "  {axis:<6} {:>10.3} {:>10} {:>10.3} {:>8}   {r:>8} {n_eff:>10} {ci:>20}", d.mean_m, opt(d.std_m, 3), d.rms_m, d.n);
        }
        if let Some(h) = &p.horizontal {
            let _ = writeln!(o, "  horizontal difference: 50 % {:.3} m, 95 % {:.3} m", h.p50_m, h.p95_m);
        }
    }
    o
}
