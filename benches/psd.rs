//! Native side of the Welch PSD benchmark (benches/psd.py drives it):
//! `cargo bench --bench psd -- FILE [REPEATS] [OUT_PREFIX]` reads FILE (raw little-endian f64,
//! dt = 0.05 s), times `psd::welch` with Hann, nperseg 65536, overlap 0.5, mean removal (the same
//! work as scipy.signal.welch in the driver; no log bins) after one warm-up run, and prints one JSON line.
//! With OUT_PREFIX it also writes the last result as OUT_PREFIX.omega.f64 and OUT_PREFIX.psd.f64
//! (raw little-endian f64) for the driver's agreement check. The file read is not timed.

use std::time::Instant;

use gpsnoise::psd::{welch, Detrend, PsdOptions, Window};

const DT_S: f64 = 0.05;
const NPERSEG: usize = 65536;

fn write_f64(path: &str, v: &[f64]) {
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    std::fs::write(path, bytes).expect("write the result");
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let path = args.first().expect("usage: psd FILE [REPEATS] [OUT_PREFIX]");
    let repeats: usize = args.get(1).and_then(|r| r.parse().ok()).unwrap_or(7);
    let out = args.get(2);
    let bytes = std::fs::read(path).expect("read the file");
    let x: Vec<f64> = bytes.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    let opts = PsdOptions {
        nperseg: Some(NPERSEG),
        n_segments: None,
        overlap: 0.5,
        window: Window::Hann,
        detrend: Detrend::Mean,
        bins_per_decade: 0, // scipy returns the bins only: no log-binned copy
        ..Default::default()
    };
    let mut last = welch(&x, DT_S, &opts).expect("welch"); // warm-up
    let mut times = Vec::new();
    for _ in 0..repeats {
        let t = Instant::now();
        let r = welch(std::hint::black_box(&x), DT_S, &opts).expect("welch");
        times.push(t.elapsed().as_secs_f64());
        last = std::hint::black_box(r);
    }
    if let Some(prefix) = out {
        write_f64(&format!("{prefix}.omega.f64"), &last.omega_rad_s);
        write_f64(&format!("{prefix}.psd.f64"), &last.psd);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{{\"median_s\": {}, \"min_s\": {}, \"repeats\": {repeats}, \"n\": {}, \"n_segments\": {}, \"bins\": {}}}",
        times[times.len() / 2],
        times[0],
        x.len(),
        last.n_segments,
        last.psd.len()
    );
}
