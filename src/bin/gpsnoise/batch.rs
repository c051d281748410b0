//! Many files at once on all cores: `summary FILE… --jsonl`, and the reading of `compare`.

use std::ffi::OsString;
use std::io::Write;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use gpsnoise::{epochs, series, LogOptions};

/// Maps `f` over `items` on `std::thread::available_parallelism` threads (at most one per
/// item), handing each result to `emit` in input order as soon as it and all before it are done.
pub(crate) fn par_map_ordered<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync, mut emit: impl FnMut(usize, R)) {
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get()).min(items.len()).max(1);
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<(usize, R)>();
    std::thread::scope(|scope| {
        for _ in 0..workers {
            let tx = tx.clone();
            let (next, f) = (&next, &f);
            scope.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(item) = items.get(i) else { break };
                if tx.send((i, f(item))).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        let mut pending = std::collections::BTreeMap::new();
        let mut due = 0;
        for (i, r) in rx {
            pending.insert(i, r);
            while let Some(r) = pending.remove(&due) {
                emit(due, r);
                due += 1;
            }
        }
    });
}

/// Reads one file into a log (the CLI's 1 MiB chunks).
pub(crate) fn read_log(file: &OsString, opts: &LogOptions) -> Result<epochs::Log, String> {
    let mut reader = epochs::Reader::new(opts.read_options());
    super::read_input(file, |c| reader.feed(c))?;
    Ok(reader.finish())
}

/// One line of `summary --jsonl`.
#[derive(serde::Serialize)]
struct Line<'a> {
    file: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    summary: Option<series::Summary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

/// `summary FILE… --jsonl`: one line per file in input order, `{"file", "summary"}` or
/// `{"file", "error"}`; exit 0 when every file was read, 1 otherwise.
pub(crate) fn summary_jsonl(files: &[OsString], opts: &LogOptions) -> Result<ExitCode, String> {
    let mut out = std::io::stdout().lock();
    let mut failed = 0usize;
    let mut written = Ok(());
    par_map_ordered(
        files,
        |file| {
            let (summary, error) = match read_log(file, opts) {
                Ok(log) => (Some(series::summarize(&log, opts.reference).0), None),
                Err(e) => (None, Some(e)),
            };
            let ok = error.is_none();
            (ok, serde_json::to_string(&Line { file: &file.to_string_lossy(), summary, error }))
        },
        |_, (ok, line)| {
            failed += usize::from(!ok);
            if written.is_ok() {
                written = line.map_err(|e| e.to_string()).and_then(|l| writeln!(out, "{l}").map_err(|e| e.to_string()));
            }
        },
    );
    written?;
    Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
