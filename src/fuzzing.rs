//! The properties the fuzz targets assert (issue 14; docs/fuzzing.md), one function per target,
//! each taking arbitrary bytes. `fuzz/fuzz_targets/*.rs` call them under libFuzzer, and
//! `tests/fuzz_replay.rs` calls them on every file of the corpora (`fuzz/corpus/<target>/`) as
//! an ordinary test. Each returns normally or panics:
//! a panic anywhere below is a finding, and so is a broken assertion here.
//!
//! Inputs are bounded here (series of at most [`MAX_SAMPLES`], filtered records of at most
//! [`MAX_STEPS`], simulations of at most [`MAX_SIM_EPOCHS`]) so that one input stays fast; the
//! bounds limit what is tried, not what the functions accept.

use crate::{allan, analyze, epochs, kalman, ml, plan, psd, series, sim, truth, LogOptions};

/// Longest series the `series` target builds.
pub const MAX_SAMPLES: usize = 2048;
/// Longest record the `kalman` target filters.
pub const MAX_STEPS: usize = 4096;
/// Largest simulated log (epochs) or Monte Carlo work (runs × samples) the `options` target runs.
pub const MAX_SIM_EPOCHS: f64 = 20_000.0;

/// A small deterministic generator (SplitMix64) seeded by the input itself, so that a corpus
/// file always replays the same way (and tests/cli_args.rs's cases by their seed).
pub struct Mix(u64);

impl Mix {
    pub fn of(data: &[u8]) -> Mix {
        // FNV-1a of the input.
        Mix(data.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)))
    }
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// Target `read`: log bytes → summary, and the streaming property: the same bytes fed to the
/// reader in chunks cut at places chosen from the input (from one byte to a few kB, so that
/// lines, CRLF pairs and overlong lines straddle chunks) give exactly the summary and the
/// series of the whole buffer.
pub fn read(data: &[u8]) {
    let mut mix = Mix::of(data);
    let flags = mix.next();
    let opts = LogOptions { ignore_checksums: flags & 1 != 0, include_estimated: flags & 2 != 0, ..LogOptions::default() };
    let (whole, whole_series) = crate::summarize_bytes(data, &opts);
    let mut reader = epochs::Reader::new(opts.read_options());
    for chunk in chunks(data, &mut mix) {
        reader.feed(chunk);
    }
    let (chunked, chunked_series) = series::summarize(&reader.finish(), opts.reference);
    let json = |s: &series::Summary| serde_json::to_string(s).expect("a summary serialises");
    assert_eq!(json(&whole), json(&chunked), "the chunked read differs from the whole");
    assert!(same_series(&whole_series, &chunked_series), "the chunked series differ from the whole");
    assert_eq!(whole.bytes, data.len() as u64);
}

fn same_series(a: &series::Series, b: &series::Series) -> bool {
    let cols = |s: &series::Series| [s.t_s.clone(), s.north_m.clone(), s.east_m.clone(), s.up_m.clone(), s.vel_north_mps.clone(), s.vel_east_mps.clone(), s.vel_up_mps.clone(), s.speed_mps.clone()];
    cols(a).iter().zip(cols(b).iter()).all(|(x, y)| x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()))
}

/// Target `truth`: the first two bytes (little-endian) say how many of the rest are a truth file
/// (NMEA, RTKLIB .pos or CSV, told from the content), the others are a log. The truth read whole
/// and fed to the `TruthReader` in chunks cut where the input's hash says are the same truth;
/// aligning the log to it accounts for every fixed epoch of the log (matched + unmatched, one
/// error row, one bound and one truth σ per matched epoch, each bound ≥ 0 or NaN, never a
/// non-finite error at a matched epoch), and the summary serialises.
pub fn truth(data: &[u8]) {
    let Some((head, rest)) = data.split_first_chunk::<2>() else { return };
    let (truth_bytes, log_bytes) = rest.split_at((u16::from_le_bytes(*head) as usize).min(rest.len()));
    let mut mix = Mix::of(data);
    let flags = mix.next();
    let opts = truth::TruthOptions { ignore_checksums: flags & 1 != 0, keep_offsets: flags & 2 != 0, ..Default::default() };
    let whole = truth::read(truth_bytes, opts);
    let mut reader = truth::TruthReader::new(opts);
    for chunk in chunks(truth_bytes, &mut mix) {
        reader.feed(chunk);
    }
    let chunked = reader.finish();
    assert_eq!(format!("{whole:?}"), format!("{chunked:?}"), "the chunked truth differs from the whole");
    assert_eq!(whole.bytes, truth_bytes.len() as u64);
    assert!(whole.epochs.windows(2).all(|w| w[0].t_ms < w[1].t_ms), "truth epochs out of time order");

    let checksums = if flags & 4 != 0 { crate::nmea::ChecksumPolicy::Ignore } else { crate::nmea::ChecksumPolicy::Verify };
    let log = epochs::read(log_bytes, epochs::ReadOptions { checksums, ..Default::default() });
    let fixed = log.epochs.iter().filter(|e| e.is_fixed()).count() as u64;
    let (summary, errors, aligned) = truth::summarize(&log, &whole, "truth", &opts);
    let t = summary.truth.as_ref().expect("a summary against a truth has its truth block");
    assert_eq!(t.matched + t.unmatched, fixed, "matched + unmatched is not the log's fixed epochs");
    let rows = t.matched as usize;
    assert_eq!((errors.t_s.len(), aligned.bound_m.len(), aligned.truth_sd_neu_m.len()), (rows, rows, rows));
    assert!(aligned.bound_m.iter().all(|b| b.is_nan() || *b >= 0.0), "a negative interpolation bound");
    assert!(errors.north_m.iter().chain(&errors.east_m).all(|x| x.is_finite()), "a non-finite horizontal error at a matched epoch");
    serde_json::to_string(&summary).expect("a summary against a truth serialises");
}

/// Cuts `data` into chunks of one byte to a few kB, where the generator says.
fn chunks<'a>(mut rest: &'a [u8], mix: &'a mut Mix) -> impl Iterator<Item = &'a [u8]> + 'a {
    std::iter::from_fn(move || {
        (!rest.is_empty()).then(|| {
            let r = mix.next();
            let max = [1, 2, 7, 64, 4096][(r % 5) as usize];
            let (chunk, tail) = rest.split_at((1 + (r >> 8) as usize % max).min(rest.len()));
            rest = tail;
            chunk
        })
    })
}

/// Reads bytes as numbers of the kinds that break numerics: NaN (a gap), ±∞, denormals,
/// huge values, runs of one constant, raw bit patterns, and ordinary small values.
struct Numbers<'a> {
    data: &'a [u8],
    last: f64,
}

impl<'a> Numbers<'a> {
    fn new(data: &'a [u8]) -> Self {
        Numbers { data, last: 0.0 }
    }
    fn byte(&mut self) -> Option<u8> {
        let (&b, rest) = self.data.split_first()?;
        self.data = rest;
        Some(b)
    }
    fn next(&mut self) -> Option<f64> {
        let b = self.byte()?;
        let x = match b {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => f64::MIN_POSITIVE / (1u64 << (self.byte().unwrap_or(0) % 53)) as f64,
            4 => 1e300 * if self.byte().unwrap_or(0) & 1 == 0 { 1.0 } else { -1.0 },
            5..=15 => self.last,
            16 => {
                let mut raw = [0u8; 8];
                for r in &mut raw {
                    *r = self.byte().unwrap_or(0);
                }
                f64::from_le_bytes(raw)
            }
            _ => (b as f64 - 136.0) / 16.0,
        };
        self.last = x;
        Some(x)
    }
    /// A positive interval: ordinary ones mostly, sometimes tiny or huge.
    fn interval_s(&mut self) -> f64 {
        match self.byte().unwrap_or(0) {
            0 => 1e-300,
            1 => 1e300,
            2 => f64::MIN_POSITIVE,
            b => [0.05, 0.1, 1.0, 0.2, 1.0 / 3.0, 10.0, 0.5][b as usize % 7],
        }
    }
    fn rest(&mut self, max: usize) -> Vec<f64> {
        std::iter::from_fn(|| self.next()).take(max).collect()
    }
}

/// Target `series`: a series with NaN, ±∞, denormals, huge and constant values through the
/// PSD, the Allan deviation, the autocorrelation, the planner of a log, and the whole
/// identification of an axis (PSD fits and exact ML; the ML on shorter series, as it is the
/// slowest). Each returns a result or an error; what a result holds must serialise.
pub fn series(data: &[u8]) {
    let mut n = Numbers::new(data);
    let dt_s = n.interval_s();
    let knobs = n.byte().unwrap_or(0);
    let x = n.rest(MAX_SAMPLES);
    let po = psd::PsdOptions {
        window: if knobs & 1 == 0 { psd::Window::Hann } else { psd::Window::Rect },
        detrend: [psd::Detrend::Mean, psd::Detrend::Linear, psd::Detrend::None][(knobs >> 1) as usize % 3],
        bridge_gaps_s: (knobs & 8 != 0).then_some(5.0 * dt_s),
        ..psd::PsdOptions::default()
    };
    if let Ok(p) = psd::welch(&x, dt_s, &po) {
        assert!(p.psd.iter().all(|v| !(*v < 0.0)), "a negative PSD");
        serialises(&p);
    }
    if let Ok(a) = allan::allan(&x, dt_s, &allan::AllanOptions { taus: [allan::Taus::Octave, allan::Taus::Decade, allan::Taus::All][(knobs >> 4) as usize % 3], ..Default::default() }) {
        assert!(a.adev.iter().all(|v| !(*v < 0.0)), "a negative Allan deviation");
        serialises(&a);
    }
    if let Ok(a) = allan::acf(&x, dt_s, &allan::AcfOptions::default()) {
        serialises(&a);
    }
    if let Ok(p) = plan::log_plan(&x, dt_s, &plan::LogPlanOptions { psd: po.clone(), ..Default::default() }) {
        serialises(&p);
    }
    let ao = analyze::AnalyzeOptions { psd: po, ml: x.len() <= MAX_SAMPLES / 2, ..Default::default() };
    if let Ok(a) = analyze::analyze_axis(&x, dt_s, 0, &ao, knobs as u64) {
        serialises(&a);
    }
}

/// Target `kalman`: the one-axis filters on arbitrary parameters, prior and measurements
/// (NaN, ±∞ and huge values among them): a result of one estimate per step or an error.
pub fn kalman(data: &[u8]) {
    let mut n = Numbers::new(data);
    let method = kalman::Method::ALL[n.byte().unwrap_or(0) as usize % kalman::Method::ALL.len()];
    let mut num = || n.next().unwrap_or(1.0);
    let model = kalman::AxisModel { dt_s: num(), q: num(), d: num(), v: num(), psi: num() };
    let prior = kalman::Prior { x0: [num(), num(), num()], p0: [num(), num(), num()] };
    let setup = kalman::Setup { model, prior, eps: num() };
    let z = n.rest(2 * MAX_STEPS);
    let (z_pos, z_vel): (Vec<f64>, Vec<f64>) = z.chunks_exact(2).map(|c| (c[0], c[1])).unzip();
    if let Ok(e) = kalman::run(method, &setup, &z_pos, &z_vel) {
        assert_eq!(e.p.len(), z_pos.len());
    }
}

/// Target `options`: the options JSON of every wasm function, read from arbitrary bytes as the
/// binding reads them (serde_json of `JSON.stringify`) and checked as it checks them
/// (`validate`), then the function run on a small simulated log or series. The first byte says
/// which function; the rest is the JSON.
pub fn options(data: &[u8]) {
    let Some((&which, json)) = data.split_first() else { return };
    fn read<T: serde::de::DeserializeOwned>(json: &[u8]) -> Option<T> {
        serde_json::from_slice(json).ok()
    }
    let log = small_log();
    let x = small_series();
    match which % 14 {
        0 => drop(read::<LogOptions>(json).filter(|o| o.validate().is_ok()).map(|o| crate::summarize_bytes(log, &o))),
        1 => drop(read::<psd::PsdOptions>(json).map(|o| psd::welch(x, 1.0, &o))),
        2 => drop(read::<allan::AllanOptions>(json).map(|o| allan::allan(x, 1.0, &o))),
        3 => drop(read::<allan::AcfOptions>(json).map(|o| allan::acf(x, 1.0, &o))),
        4 => drop(read::<analyze::FitSeriesOptions>(json).map(|o| analyze::fit_series(x, 1.0, &o))),
        5 => drop(read::<analyze::AnalyzeOptions>(json).filter(|o| o.validate().is_ok()).map(|o| analyze::analyze(log, &o))),
        6 => drop(read::<ml::MlOptions>(json).filter(|o| o.validate().is_ok()).map(|o| ml::fit_ml(x, 1.0, &o))),
        7 => drop(read::<kalman::log::FilterLogOptions>(json).filter(|o| o.validate().is_ok()).map(|o| kalman::log::filter_log(log, &o))),
        8 => {
            if let Some(o) = read::<sim::SimOptions>(json) {
                if sim::validate(&o).is_ok() && o.hours * 3600.0 * o.rate_hz <= MAX_SIM_EPOCHS {
                    let (bytes, _) = sim::simulate(&o);
                    assert!(!bytes.is_empty());
                }
            }
        }
        9 => drop(read::<plan::PlanOptions>(json).map(|o| plan::plan(&o))),
        10 => drop(read::<plan::LogPlanOptions>(json).map(|o| plan::log_plan(x, 1.0, &o))),
        11 => {
            if let Some(o) = read::<plan::MonteCarloOptions>(json) {
                if o.runs as f64 * (o.record_s / o.dt_s) <= MAX_SIM_EPOCHS {
                    drop(plan::monte_carlo_beta(&o));
                }
            }
        }
        12 => drop(read::<plan::FigureOptions>(json).map(|o| plan::figure(&o))),
        _ => {
            if let Some(o) = read::<kalman::paper::PaperSimOptions>(json) {
                if o.steps as f64 * (1.0 + o.band_runs as f64) <= MAX_SIM_EPOCHS {
                    drop(kalman::paper::paper_sim(&o));
                }
            }
        }
    }
}

/// Ten minutes of the simulator's default log at 1 Hz (the same bytes every time).
fn small_log() -> &'static [u8] {
    static LOG: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    LOG.get_or_init(|| sim::simulate(&sim::SimOptions { hours: 600.0 / 3600.0, ..Default::default() }).0)
}

/// 1000 samples of the paper's north model at 1 Hz, with a gap.
fn small_series() -> &'static [f64] {
    static X: std::sync::OnceLock<Vec<f64>> = std::sync::OnceLock::new();
    X.get_or_init(|| {
        let mut x = sim::series(crate::model::TABLE2.north.into(), 1.0, 1000, 1);
        x[400..420].fill(f64::NAN);
        x
    })
}


fn serialises<T: serde::Serialize>(v: &T) {
    serde_json::to_string(v).expect("a result serialises");
}
