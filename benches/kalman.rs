//! Native side of the Kalman benchmark (scripts/bench_kalman.py drives it):
//! `cargo bench --bench kalman -- STEPS [REPEATS]` prints one JSON line with the median time of
//! the hybrid filter (4 states, 2 measurements, `kalman::run`, estimates and variances kept)
//! over STEPS steps of the paper's simulation (seed 1), and the same for the other filters.

use std::time::Instant;

use gpsnoise::kalman::{self, paper, Method};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let steps: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(1_000_000);
    let repeats: usize = args.get(1).and_then(|r| r.parse().ok()).unwrap_or(7);
    let o = paper::PaperSimOptions { steps, methods: vec![], smoother: false, ..Default::default() };
    let (_, z_pos, z_vel) = paper::simulate_truth(&o).expect("simulate");
    let setup = o.setup();
    let mut fields = Vec::new();
    let mut last_p = 0.0;
    for m in [Method::Hybrid, Method::BrysonHenrikson, Method::Augmented, Method::Naive] {
        let mut times = Vec::new();
        for _ in 0..repeats {
            let t = Instant::now();
            let e = kalman::run(m, &setup, &z_pos, &z_vel).expect("filter");
            times.push(t.elapsed().as_secs_f64());
            if m == Method::Hybrid {
                last_p = *e.p.last().unwrap();
            }
            std::hint::black_box(e);
        }
        times.sort_by(f64::total_cmp);
        let med = times[times.len() / 2];
        let key = m.name().replace('-', "_");
        fields.push(format!("\"{key}_median_s\": {med}, \"{key}_steps_per_s\": {}", steps as f64 / med));
    }
    println!("{{\"steps\": {steps}, \"repeats\": {repeats}, \"hybrid_last_p\": {last_p}, {}}}", fields.join(", "));
}
