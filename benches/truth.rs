//! Native side of the truth benchmark (benches/truth.py drives it):
//! `cargo bench --bench truth -- LOG REPEATS TRUTH…` prints one JSON line. Per truth file (held
//! in memory): the median time of reading it (`truth::TruthReader` in 1 MiB chunks, as the CLI
//! streams a file), of aligning it to LOG's epochs alone (`truth::align`, LOG read beforehand),
//! and of the whole summary against it (`truth::summarize`: the log's summary, the alignment
//! and the statistics of the errors); and the median time of reading LOG.

use std::time::Instant;

use gpsnoise::truth::{self, TruthOptions};

/// Median and minimum of `repeats` runs of `f`, s, and its last result.
fn time<T>(repeats: usize, mut f: impl FnMut() -> T) -> (f64, f64, T) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..repeats {
        let t = Instant::now();
        last = Some(std::hint::black_box(f()));
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], times[0], last.expect("at least one run"))
}

fn read_log(bytes: &[u8]) -> gpsnoise::epochs::Log {
    let mut r = gpsnoise::epochs::Reader::new(Default::default());
    for c in bytes.chunks(1 << 20) {
        r.feed(c);
    }
    r.finish()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let [log_path, repeats, truths @ ..] = &args[..] else { panic!("usage: truth LOG REPEATS TRUTH…") };
    let repeats: usize = repeats.parse().expect("REPEATS: a number");
    let log_bytes = std::fs::read(log_path).expect("read the log");
    let (log_s, _, log) = time(repeats, || read_log(&log_bytes));
    let o = TruthOptions::default();
    let mut rows = Vec::new();
    for path in truths {
        let bytes = std::fs::read(path).expect("read the truth");
        let (read_s, read_min_s, t) = time(repeats, || {
            let mut r = truth::TruthReader::new(o);
            for c in bytes.chunks(1 << 20) {
                r.feed(c);
            }
            r.finish()
        });
        let (align_s, align_min_s, a) = time(repeats, || truth::align(&log, &t, path, &o));
        let (summary_s, summary_min_s, _) = time(repeats, || truth::summarize(&log, &t, path, &o));
        rows.push(serde_json::json!({
            "file": path, "bytes": bytes.len(), "truth_epochs": t.epochs.len(), "matched": a.summary.matched,
            "read_s": read_s, "read_min_s": read_min_s, "align_s": align_s, "align_min_s": align_min_s,
            "summary_s": summary_s, "summary_min_s": summary_min_s,
        }));
    }
    println!("{}", serde_json::json!({ "repeats": repeats, "log_read_s": log_s, "log_fixed_epochs": log.fixed_epochs(), "truths": rows }));
}
