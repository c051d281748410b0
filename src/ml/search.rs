//! The search over ψ (θ with the scale profiled out): the feasible region, the starts and the
//! multi-start Nelder–Mead of each model.

use crate::model::ModelKind;
use super::filter::{sums_of, Data};
use super::model::{poles, psi_of, theta_of, theta_of_model};
use super::optim::{nelder_mead, Minimum};
use crate::fit::Kind;
use crate::model::AxisModel;

/// The region searched, in logs: rates (β, both poles) from a thousandth of the inverse span
/// (a time constant of a thousand records: random walk) to ten times Nyquist (white); ζ from
/// 0.02 to 10⁴; the GM2 zero b/a from 10⁻² of the lowest to 10² of the highest rate; w/σ from
/// 10⁻⁶ to 10³.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Region {
    rate: (f64, f64),
    zeta: (f64, f64),
    zero: (f64, f64),
    lambda: (f64, f64),
}

impl Region {
    pub fn new(span_s: f64, dt: f64) -> Region {
        let rate = ((1e-3 / span_s).ln(), (10.0 * std::f64::consts::PI / dt).ln());
        Region { rate, zeta: (0.02f64.ln(), 1e4f64.ln()), zero: (rate.0 - 100f64.ln(), rate.1 + 100f64.ln()), lambda: (1e-6f64.ln(), 1e3f64.ln()) }
    }

    /// Whether every bound is a finite number: an interval so short that 10π/Δt overflows
    /// (below about 2e-308 s), or a record so long that its span does, has no search region
    /// (the GM1 grid over an infinite range of rates would never end).
    pub fn is_finite(&self) -> bool {
        [self.rate, self.zeta, self.zero, self.lambda].iter().all(|(lo, hi)| lo.is_finite() && hi.is_finite())
    }

    /// The bounded quantities of ψ: (value, range, name).
    fn limits(&self, kind: Kind, psi: &[f64]) -> Vec<(f64, (f64, f64), &'static str)> {
        let mut v = if kind.model() == ModelKind::Gm2 {
            let (ln_wn, ln_zeta) = (psi[0], psi[1]);
            let (slow, fast) = match poles(ln_zeta.exp(), ln_wn.exp()) {
                Some([p1, p2]) => (p1.ln(), p2.ln()),
                None => (ln_wn, ln_wn),
            };
            vec![(slow, self.rate, "slow pole"), (fast, self.rate, "fast pole"), (ln_zeta, self.zeta, "zeta"), (-psi[2], self.zero, "zero b/a")]
        } else {
            vec![(psi[0], self.rate, "beta_per_s")]
        };
        if kind.white() {
            v.push((psi[psi.len() - 1], self.lambda, "white_m/sigma_m"));
        }
        v
    }

    pub fn inside(&self, kind: Kind, psi: &[f64]) -> bool {
        self.limits(kind, psi).iter().all(|(x, (lo, hi), _)| *x >= *lo && *x <= *hi)
    }

    /// The names of the quantities within 10⁻³ (in logs) of a limit.
    pub fn at_limits(&self, kind: Kind, psi: &[f64]) -> Vec<&'static str> {
        self.limits(kind, psi).into_iter().filter(|(x, (lo, hi), _)| x - lo < 1e-3 || hi - x < 1e-3).map(|l| l.2).collect()
    }
}

/// −ln L_R with σ² profiled out (∞ outside the region or where undefined), and ŝ².
pub(crate) fn profile(kind: Kind, psi: &[f64], d: &Data, region: &Region) -> (f64, f64) {
    if !region.inside(kind, psi) {
        return (f64::INFINITY, f64::NAN);
    }
    let (s2, v) = sums_of(kind, &theta_of(kind, psi, 0.0), d).profiled();
    if v.is_finite() && s2 > 0.0 {
        (v, s2)
    } else {
        (f64::INFINITY, s2)
    }
}

/// A model's search result.
#[derive(Clone, Debug)]
pub(crate) struct Found {
    pub kind: Kind,
    pub psi: Vec<f64>,
    pub evaluations: usize,
    pub converged: bool,
}

/// Evaluates every start and runs Nelder–Mead from the best `keep`; the best end wins.
fn minimise(kind: Kind, starts: Vec<Vec<f64>>, keep: usize, d: &Data, region: &Region) -> Option<Found> {
    let mut obj = |psi: &[f64]| profile(kind, psi, d, region).0;
    let mut evaluations = starts.len();
    let mut scored: Vec<(f64, Vec<f64>)> = starts.into_iter().map(|s| (obj(&s), s)).filter(|(v, _)| v.is_finite()).collect();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<Minimum> = None;
    for (_, s) in scored.into_iter().take(keep) {
        let m = nelder_mead(&mut obj, &s, 0.5, 1500);
        evaluations += m.evaluations;
        if best.as_ref().is_none_or(|b| m.f < b.f) {
            best = Some(m);
        }
    }
    let first = best?;
    Some(Found { kind, psi: first.x, evaluations, converged: first.converged })
}

/// ψ of a second-order model with poles p₁ ≤ p₂ and zero b/a = z.
fn gm2_psi(p1: f64, p2: f64, z: f64) -> Vec<f64> {
    let wn = (p1 * p2).sqrt();
    vec![wn.ln(), ((p1 + p2) / (2.0 * wn)).ln(), -z.ln()]
}

/// Second-order starts around a first-order rate β: fast poles 10, 100 and 1000 β (below the
/// region's top), the zero at the fast pole (which cancels it: the first-order model itself)
/// or ten times above it.
fn gm2_starts(beta: f64, region: &Region) -> Vec<Vec<f64>> {
    let top = 0.99 * region.rate.1.exp();
    let mut v = Vec::new();
    for r in [10.0, 100.0, 1000.0] {
        let p2 = (r * beta).min(top);
        if p2 > beta {
            for z in [p2, 10.0 * p2] {
                v.push(gm2_psi(beta, p2, z));
            }
        }
    }
    v
}

fn with_lambda(mut psi: Vec<f64>, ln_lambda: f64) -> Vec<f64> {
    psi.push(ln_lambda);
    psi
}

/// ψ of the given starting models that are of `kind`'s order.
fn given(kind: Kind, starts: &[AxisModel]) -> Vec<Vec<f64>> {
    starts
        .iter()
        .filter_map(|m| {
            // A start without a white floor starts a white model at w = σ/100.
            let m = match (*m, kind.white() && m.white_m() <= 0.0) {
                (AxisModel::Gm1 { sigma_m, beta_per_s, .. }, true) => AxisModel::Gm1 { sigma_m, beta_per_s, white_m: sigma_m / 100.0 },
                (AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, .. }, true) => {
                    let sigma = crate::model::Gm2 { a, b, zeta, omega_n_rad_s }.variance().sqrt();
                    AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, white_m: sigma / 100.0 }
                }
                (m, _) => m,
            };
            theta_of_model(kind, &m).ok().map(|t| psi_of(kind, &t).0)
        })
        .collect()
}

/// Which models to fit.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Wanted {
    pub second_order: bool,
    pub without_white: bool,
    pub with_white: bool,
}

/// Searches the models in the order GM1, GM1 + white, GM2, GM2 + white, each starting from
/// the given models and from the ones before it (so that a model is never worse than one it
/// contains); GM1 (and GM1 + white for GM2 + white) are searched when not wanted too, as
/// starting points.
pub(crate) fn search(d: &Data, region: &Region, starts: &[AxisModel], w: Wanted) -> Vec<Found> {
    // GM1: a grid of four rates per decade over the whole region.
    let (lo, hi) = region.rate;
    let grid = (0..).map(|i| lo + i as f64 * std::f64::consts::LN_10 / 4.0).take_while(|v| *v <= hi).map(|v| vec![v]);
    let g1 = minimise(Kind::Gm1, grid.chain(given(Kind::Gm1, starts)).collect(), 1, d, region);
    let beta1 = g1.as_ref().map(|f| f.psi[0]);
    let g1w = if w.with_white {
        let mut s = given(Kind::Gm1White, starts);
        if let Some(b) = beta1 {
            for l in [1e-3f64, 0.1, 0.5] {
                s.push(vec![b, l.ln()]);
            }
            s.push(vec![b + 3f64.ln(), 0.5f64.ln()]);
        }
        minimise(Kind::Gm1White, s, 2, d, region)
    } else {
        None
    };
    let mut g2 = None;
    if w.second_order && w.without_white {
        let mut s = given(Kind::Gm2, starts);
        for b in [beta1, g1w.as_ref().map(|f| f.psi[0])].into_iter().flatten() {
            s.extend(gm2_starts(b.exp(), region));
        }
        g2 = minimise(Kind::Gm2, s, 1, d, region);
    }
    let mut g2w = None;
    if w.second_order && w.with_white {
        let mut s = given(Kind::Gm2White, starts);
        if let Some(f) = &g1w {
            s.extend(gm2_starts(f.psi[0].exp(), region).into_iter().map(|p| with_lambda(p, f.psi[1])));
        }
        if let Some(f) = &g2 {
            let l1 = g1w.as_ref().map_or(0.1f64.ln(), |g| g.psi[1]);
            s.push(with_lambda(f.psi.clone(), l1));
            s.push(with_lambda(f.psi.clone(), 1e-3f64.ln()));
        }
        g2w = minimise(Kind::Gm2White, s, 1, d, region);
    }
    [g1, g1w, g2, g2w].into_iter().flatten().collect()
}

