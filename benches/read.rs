//! Native side of the reading benchmark (benches/read.py drives it):
//! `cargo bench --bench read -- FILE [REPEATS]` prints one JSON line with the median time of
//! reading, epoch assembly, NEU conversion, statistics and the per-epoch columns
//! (`export::epoch_table`) of FILE held in memory: the work of wasm's `LogReader`.

use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let path = args.first().expect("usage: read FILE [REPEATS]");
    let repeats: usize = args.get(1).and_then(|r| r.parse().ok()).unwrap_or(15);
    let bytes = std::fs::read(path).expect("read the file");
    let mut times = Vec::new();
    let mut fixed = 0;
    for _ in 0..repeats {
        let t = Instant::now();
        let mut r = gpsnoise::epochs::Reader::new(Default::default());
        for c in bytes.chunks(1 << 20) {
            r.feed(c);
        }
        let log = r.finish();
        let (s, series) = gpsnoise::series::summarize(&log, None);
        // The per-epoch columns too, as wasm's LogReader.finish returns them.
        let table = gpsnoise::export::epoch_table(&log, &series);
        times.push(t.elapsed().as_secs_f64());
        fixed = s.fixed_epochs;
        std::hint::black_box((series, table));
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{{\"median_s\": {}, \"min_s\": {}, \"repeats\": {repeats}, \"fixed_epochs\": {fixed}, \"bytes\": {}}}",
        times[times.len() / 2],
        times[0],
        bytes.len()
    );
}
