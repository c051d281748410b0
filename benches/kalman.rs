//! Native side of the Kalman benchmark (benches/kalman.py drives it):
//!   `cargo bench --bench kalman -- data FILE STEPS` writes STEPS steps of the paper's
//!   simulation (seed 1) to FILE as little-endian f64: all z_pos, then all z_vel;
//!   `cargo bench --bench kalman -- FILE [REPEATS]` prints one JSON line with the median time of
//!   each filter (`kalman::run_columns` keeping p and var_p per step, the columns FilterPy's side
//!   keeps, as the wasm side asks `kalman` for) over the file's steps. The hybrid filter is the one with 4 states and 2
//!   measurements of the goal.

use std::time::Instant;

use gpsnoise::kalman::{self, paper, Column, Columns, Method};

fn read_f64s(path: &str) -> Vec<f64> {
    let bytes = std::fs::read(path).expect("read the data file");
    bytes.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    if args.first().map(String::as_str) == Some("data") {
        let path = args.get(1).expect("usage: kalman data FILE STEPS");
        let steps: usize = args.get(2).and_then(|s| s.parse().ok()).expect("usage: kalman data FILE STEPS");
        let o = paper::PaperSimOptions { steps, methods: vec![], smoother: false, ..Default::default() };
        let (_, z_pos, z_vel) = paper::simulate_truth(&o).expect("simulate");
        let mut out = Vec::with_capacity(16 * steps);
        for x in z_pos.iter().chain(&z_vel) {
            out.extend_from_slice(&x.to_le_bytes());
        }
        std::fs::write(path, out).expect("write the data file");
        return;
    }
    let path = args.first().expect("usage: kalman FILE [REPEATS]");
    let repeats: usize = args.get(1).and_then(|r| r.parse().ok()).unwrap_or(7);
    let z = read_f64s(path);
    let steps = z.len() / 2;
    let (z_pos, z_vel) = z.split_at(steps);
    let setup = paper::PaperSimOptions::default().setup();
    let mut fields = Vec::new();
    let mut last = [0.0; 2];
    for m in [Method::Hybrid, Method::BrysonHenrikson, Method::Augmented, Method::Naive] {
        let mut times = Vec::new();
        for _ in 0..repeats {
            let t = Instant::now();
            let e = kalman::run_columns(m, &setup, z_pos, z_vel, Columns::of(&[Column::P, Column::VarP])).expect("filter");
            times.push(t.elapsed().as_secs_f64());
            if m == Method::Hybrid {
                last = [e.p[steps - 1], e.var_p[steps - 1]];
            }
            std::hint::black_box(e);
        }
        times.sort_by(f64::total_cmp);
        let med = times[times.len() / 2];
        let key = m.name().replace('-', "_");
        fields.push(format!("\"{key}_median_s\": {med}, \"{key}_steps_per_s\": {}", steps as f64 / med));
    }
    println!(
        "{{\"steps\": {steps}, \"repeats\": {repeats}, \"hybrid_last_p\": {}, \"hybrid_last_var_p\": {}, {}}}",
        last[0],
        last[1],
        fields.join(", ")
    );
}
