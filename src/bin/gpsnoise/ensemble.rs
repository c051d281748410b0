//! `gpsnoise psd|allan|fit|analyze|filter|plan LOG1 LOG2 ...`: several logs of one receiver pooled
//! (the core's `ensemble`); one log takes the commands' own path.

use std::ffi::OsString;
use std::io::Write;
use std::process::ExitCode;

use gpsnoise::ensemble::{self, Ensemble, Member};
use gpsnoise::series::{Axis, Series, Summary};
use gpsnoise::{allan, plan, psd, LogOptions};
use serde::Serialize;

use super::spectra::{allan_table, fit_text, hms, identification_text, ml_text, plan_log_text, psd_table, sig, write_out};

/// The one file of a command (`Ok`), or the several logs to pool (`Err`); `missing` when none.
/// A truth (`truth`) goes with one log.
pub fn one_file(mut files: Vec<OsString>, csv: bool, truth: bool, missing: &str) -> Result<Result<OsString, Vec<OsString>>, String> {
    match files.len() {
        0 => Err(missing.to_owned()),
        1 => Ok(Ok(files.remove(0))),
        _ if csv => Err("--series takes one file; several logs are pooled as FILE.nmea FILE.nmea ...".into()),
        _ if truth => Err("--truth goes with one log; several logs are pooled about their own references".into()),
        _ => Ok(Err(files)),
    }
}

/// A read log: its name, summary and series.
struct Read {
    file: String,
    summary: Summary,
    series: Series,
}

fn read_logs(files: &[OsString], opts: &LogOptions) -> Result<Vec<Read>, String> {
    files
        .iter()
        .map(|f| {
            let super::truth::Loaded { summary, series, .. } = super::truth::load(f, opts, &Default::default())?;
            super::usable(f, &summary)?;
            let file = f.to_string_lossy().into_owned();
            for w in &summary.warnings {
                eprintln!("gpsnoise: warning ({}): {file}: {}", serde_json::to_value(w.code).map_or(String::new(), |c| c.as_str().unwrap_or("").to_owned()), w.message);
            }
            Ok(Read { file, summary, series })
        })
        .collect()
}

fn members(logs: &[Read]) -> Vec<Member<'_>> {
    logs.iter().map(|l| Member { file: &l.file, summary: &l.summary, series: &l.series }).collect()
}

/// A result with the `ensemble` block beside its own fields.
#[derive(Serialize)]
struct Pooled<'a, T: Serialize> {
    #[serde(flatten)]
    result: T,
    ensemble: &'a Ensemble,
}

fn json<T: Serialize>(result: T, e: &Ensemble) -> Result<(), String> {
    write_out(|out| {
        serde_json::to_writer(&mut *out, &Pooled { result, ensemble: e })?;
        writeln!(out)
    })
}

/// The per-log block of the text tables (lines start with `prefix`).
fn ensemble_text(out: &mut dyn Write, e: &Ensemble, prefix: &str) -> std::io::Result<()> {
    writeln!(out, "{prefix}ensemble of {} logs, interval {} s; homogeneity and means tested at {} %", e.logs, e.dt_s.map_or("–".into(), |d| d.to_string()), e.level * 100.0)?;
    for pl in &e.per_log {
        let s = &pl.summary;
        writeln!(out, "{prefix}log {}: {} fixed epochs, {} s, receiver {}", pl.file, s.fixed_epochs, s.duration_s.map_or("–".into(), |d| format!("{d:.0}")), serde_json::to_value(s.receiver.state).ok().and_then(|v| v.as_str().map(str::to_owned)).unwrap_or_default())?;
        for (axis, n) in &pl.n_segments {
            let h = pl.homogeneity.get(axis).map_or("–".into(), |h| format!("χ² {:.1} on {} bins, p {:.3}{}", h.chi2, h.dof, h.p_value, if h.stands_out { " STANDS OUT" } else { "" }));
            let m = pl.mean.get(axis).map_or(String::new(), |m| {
                format!("; mean {} ± {} m{}", sig(m.offset_m), sig(m.se_m), m.sigma2_bias.map_or(String::new(), |b| format!(", own-mean σ² bias {:+.1} %", 100.0 * b)))
            });
            writeln!(out, "{prefix}  {axis}: {n} segments; {h}{m}")?;
        }
    }
    if !e.n_segments.is_empty() {
        writeln!(out, "{prefix}segments: {}", e.n_segments.iter().map(|(a, n)| format!("{a} {n}")).collect::<Vec<_>>().join(", "))?;
    }
    if let Some(m) = &e.mean_agreement {
        for (axis, a) in &m.axes {
            writeln!(out, "{prefix}means {axis}: χ² {:.1} on {}, p {:.3}: {}", a.chi2, a.dof, a.p_value, if a.agree { "agree" } else { "differ" })?;
        }
    }
    for w in &e.warnings {
        writeln!(out, "{prefix}warning: {}", w.message)?;
    }
    Ok(())
}

pub fn psd(files: &[OsString], axis: Axis, lopts: &LogOptions, o: &psd::PsdOptions, as_json: bool) -> Result<ExitCode, String> {
    let logs = read_logs(files, lopts)?;
    let (r, e) = ensemble::psd_logs(&members(&logs), axis, o)?;
    if as_json {
        json(&r, &e)?;
        return Ok(ExitCode::SUCCESS);
    }
    write_out(|out| {
        writeln!(out, "# PSD of the {} error of {} logs pooled, dt {} s: {} window, nperseg {}, {} segments, dof {:.2}, eps_r {:.4}", axis.name(), e.logs, r.dt_s, r.window.name(), r.nperseg, r.n_segments, r.dof, r.eps_r)?;
        ensemble_text(out, &e, "# ")?;
        psd_table(out, &r)
    })?;
    Ok(ExitCode::SUCCESS)
}

pub fn allan(files: &[OsString], axis: Axis, lopts: &LogOptions, o: &allan::AllanOptions, acf: Option<Option<f64>>, as_json: bool) -> Result<ExitCode, String> {
    let logs = read_logs(files, lopts)?;
    let m = members(&logs);
    ensemble::common_interval(&m)?;
    let grids = ensemble::axis_grids(&m, axis)?;
    let (x, dt) = (ensemble::records(&grids), grids[0].dt_s);
    let a = allan::allan_records(&x, dt, o).map_err(|e| e.to_string())?;
    let c = acf.map(|max_lag_s| allan::acf_records(&x, dt, &allan::AcfOptions { max_lag_s })).transpose().map_err(|e| e.to_string())?;
    let e = ensemble::ensemble(&m, &[], &psd::PsdOptions::default());
    if as_json {
        match &c {
            Some(c) => json(serde_json::json!({"allan": a, "acf": c}), &e)?,
            None => json(&a, &e)?,
        }
        return Ok(ExitCode::SUCCESS);
    }
    write_out(|out| {
        writeln!(out, "# overlapping Allan deviation of the {} error of {} logs pooled, as rate data, dt {} s, {:.1} % interval ({})", axis.name(), e.logs, a.dt_s, a.confidence * 100.0, a.edf_rule)?;
        ensemble_text(out, &e, "# ")?;
        allan_table(out, &a, c.as_ref(), ", pairs within each log")
    })?;
    Ok(ExitCode::SUCCESS)
}

pub fn fit(files: &[OsString], axis: Axis, lopts: &LogOptions, o: &gpsnoise::analyze::FitSeriesOptions, as_json: bool, psd_text: bool) -> Result<ExitCode, String> {
    let logs = read_logs(files, lopts)?;
    let m = members(&logs);
    ensemble::common_interval(&m)?;
    let grids = ensemble::axis_grids(&m, axis)?;
    let r = gpsnoise::analyze::fit_records(&ensemble::records(&grids), grids[0].dt_s, o)?;
    let model = match axis {
        Axis::North | Axis::East | Axis::Up => r.fit.selected_model(),
        _ => None,
    };
    let e = ensemble::ensemble(&m, &[ensemble::PooledAxis { axis, nperseg: r.spectrum.nperseg, model }], &o.psd);
    if as_json {
        json(&r, &e)?;
        return Ok(ExitCode::SUCCESS);
    }
    let what = format!("{} error of {} logs pooled", axis.name(), e.logs);
    write_out(|out| {
        ensemble_text(out, &e, "")?;
        if psd_text {
            fit_text(out, &what, &r.fit)?;
        }
        if o.ml {
            ml_text(out, &what, &r.fit, r.ml.as_ref(), &r.method_used, psd_text)?;
        }
        Ok(())
    })?;
    Ok(ExitCode::SUCCESS)
}

pub fn analyze(files: &[OsString], o: &gpsnoise::analyze::AnalyzeOptions, as_json: bool) -> Result<ExitCode, String> {
    let logs = read_logs(files, &o.log_options())?;
    let a = ensemble::analyze_logs(&members(&logs), o)?;
    write_out(|out| {
        if as_json {
            serde_json::to_writer(&mut *out, &a)?;
            return writeln!(out);
        }
        ensemble_text(out, &a.ensemble, "")?;
        let id = &a.identification;
        identification_text(out, &id.fits, &id.velocity_noise, &id.errors)
    })?;
    Ok(ExitCode::SUCCESS)
}

pub fn filter(files: &[OsString], o: &gpsnoise::kalman::log::FilterLogOptions, as_json: bool, out: &mut dyn Write, text: fn(&mut dyn Write, &gpsnoise::kalman::log::FilterLog) -> std::io::Result<()>) -> Result<ExitCode, String> {
    let lo = o.analyze_options().log_options();
    let logs = read_logs(files, &lo)?;
    let f = ensemble::filter_logs(&members(&logs), o)?;
    let written = if as_json {
        serde_json::to_writer(&mut *out, &f).map_err(std::io::Error::other).and_then(|_| writeln!(out))
    } else {
        ensemble_text(out, &f.ensemble, "").and_then(|_| {
            for (l, fl) in logs.iter().zip(&f.per_log) {
                writeln!(out, "== {} (the ensemble's models)", l.file)?;
                text(out, fl)?;
            }
            Ok(())
        })
    };
    written.and_then(|_| out.flush()).map_err(|e| format!("writing the filtered logs: {e}"))?;
    if let Some((l, fl)) = logs.iter().zip(&f.per_log).find(|(_, fl)| fl.axes.is_empty()) {
        let why: Vec<String> = fl.errors.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        return Err(format!("{}: nothing filtered ({})", l.file, why.join("; ")));
    }
    Ok(ExitCode::SUCCESS)
}

/// `plan LOG1 LOG2 …`: what the logs give the planners together (β from their pooled fit, the
/// segments of every log, the samples of all) and what more they need.
pub fn plan(files: &[OsString], axis: Axis, lopts: &LogOptions, o: &plan::LogPlanOptions, as_json: bool) -> Result<ExitCode, String> {
    let logs = read_logs(files, lopts)?;
    let m = members(&logs);
    ensemble::common_interval(&m)?;
    let grids = ensemble::axis_grids(&m, axis)?;
    let r = plan::log_plan_records(&ensemble::records(&grids), grids[0].dt_s, o)?;
    let e = ensemble::ensemble(&m, &[], &psd::PsdOptions::default());
    if as_json {
        json(&r, &e)?;
        return Ok(ExitCode::SUCCESS);
    }
    write_out(|out| {
        ensemble_text(out, &e, "")?;
        for (l, g) in logs.iter().zip(&r.per_record) {
            writeln!(out, "planner, log {}: {} samples ({}) in {} run(s) between gaps: {} segment(s) of {}", l.file, g.n_present, hms(g.n_present as f64 * r.dt_s), g.n_runs, g.n_segments, hms(r.segment_samples as f64 * r.dt_s))?;
        }
        plan_log_text(out, &format!("{} error of {} logs pooled", axis.name(), e.logs), &r)
    })?;
    Ok(ExitCode::SUCCESS)
}
