//! Maximum-likelihood benchmark: `cargo bench --bench ml [-- REPEATS [HOURS [DIR]]]` prints one JSON line with
//! the median wall time of `ml::fit_ml` (all four models, standard errors and Cramér–Rao bounds
//! included) on two 24 h records at 1 Hz with gaps (tests/ml_common): Table 2's north error
//! (GM1, σ 4.053 m, β 0.0023 /s) plus a 0.3 m white floor with 200 gaps of 2–6 s and 4 of
//! 60–300 s, and the held-back case (GM2 σ 30 m, poles 0.0013 and 0.14 rad/s, zero
//! 1 rad/s, 0.5 m white) with 192 gaps of 2–6 s. The goal: under 2 s each.
//! `-- REPEATS HOURS DIR`: records of HOURS (default 24) hours, each also written to
//! DIR/ml_NAME.f64 (raw little-endian f64, NaN = gap) for the wasm side, benches/ml.mjs.

#[path = "../tests/ml_common/mod.rs"]
mod ml_common;

use std::time::Instant;

use gpsnoise::ml::{self, MlOptions};
use gpsnoise::model::AxisModel;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let repeats: usize = args.first().and_then(|r| r.parse().ok()).unwrap_or(3);
    let hours: f64 = args.get(1).and_then(|h| h.parse().ok()).unwrap_or(24.0);
    let dir = args.get(2);
    let cases = [
        ("gm1_white", AxisModel::Gm1 { sigma_m: 4.053, beta_per_s: 0.0023, white_m: 0.3 }, 200, 4),
        ("gm2_white", ml_common::gm2_model(0.0013, 0.14, 1.0, 30.0, 0.5), 192, 0),
    ];
    let mut fields = Vec::new();
    for (name, m, short, long) in cases {
        let scale = hours / 24.0;
        let x = ml_common::gappy(m, hours, (short as f64 * scale).ceil() as usize, (long as f64 * scale).ceil() as usize, 1);
        if let Some(d) = dir {
            let bytes: Vec<u8> = x.iter().flat_map(|v| v.to_le_bytes()).collect();
            std::fs::write(format!("{d}/ml_{name}.f64"), bytes).expect("write the record");
        }
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..repeats {
            let t = Instant::now();
            let f = ml::fit_ml(&x, 1.0, &MlOptions::default());
            times.push(t.elapsed().as_secs_f64());
            last = Some(f);
        }
        times.sort_by(f64::total_cmp);
        let f = last.expect("at least one repeat");
        let evaluations: usize = f.models.iter().map(|m| m.evaluations).sum();
        fields.push(format!(
            "\"{name}\": {{\"median_s\": {}, \"n_used\": {}, \"n_gaps\": {}, \"evaluations\": {evaluations}, \"selected\": {}}}",
            times[times.len() / 2],
            f.n_used,
            f.n_gaps,
            serde_json::to_string(&f.selected).unwrap()
        ));
    }
    println!("{{\"repeats\": {repeats}, \"hours\": {hours}, {}}}", fields.join(", "));
}
