//! The Kalman filter's innovations over a gap-riddled record: the restricted log-likelihood
//! (mean by de Jong's augmented filter) and the expected −ln L of a model under another one
//! (the Fisher information's source). Fixed-size nalgebra, no allocation per step.

use crate::model::ModelKind;
use nalgebra::{SMatrix, SVector};

use super::model::{FromTheta, StateSpace};
use crate::fit::Kind;

/// A record on its grid, centred (the restricted likelihood is invariant under y → y − c; the
/// centre only keeps S_yy − S_1y²/S_11 free of cancellation), trimmed to its first and last
/// sample, with its run pattern.
pub(crate) struct Record {
    /// NaN where missing.
    pub y: Vec<f64>,
    pub centre: f64,
    /// (observed, length) runs, starting and ending observed.
    pub runs: Vec<(bool, usize)>,
    pub n_used: usize,
}

impl Record {
    fn new(x: &[f64]) -> Record {
        let first = x.iter().position(|v| v.is_finite());
        let last = x.iter().rposition(|v| v.is_finite());
        let x = match (first, last) {
            (Some(a), Some(b)) => &x[a..=b],
            _ => &[][..],
        };
        let n_used = x.iter().filter(|v| v.is_finite()).count();
        let centre = x.iter().filter(|v| v.is_finite()).sum::<f64>() / n_used.max(1) as f64;
        let y: Vec<f64> = x.iter().map(|v| if v.is_finite() { v - centre } else { f64::NAN }).collect();
        let mut runs: Vec<(bool, usize)> = Vec::new();
        for v in &y {
            let o = !v.is_nan();
            match runs.last_mut() {
                Some((p, n)) if *p == o => *n += 1,
                _ => runs.push((o, 1)),
            }
        }
        Record { y, centre, runs, n_used }
    }
}

/// Independent records of one interval (an ensemble of logs; usually one), each with its own
/// mean: the filter restarts at each, and the likelihood is the sum of theirs.
pub(crate) struct Data {
    /// The records with a sample (a record without one is left out).
    pub records: Vec<Record>,
    pub n_used: usize,
    pub dt: f64,
}

impl Data {
    pub fn new(x: &[f64], dt: f64) -> Data {
        Data::of_records(&[x], dt)
    }
    pub fn of_records(xs: &[&[f64]], dt: f64) -> Data {
        let records: Vec<Record> = xs.iter().map(|x| Record::new(x)).filter(|r| r.n_used > 0).collect();
        Data { n_used: records.iter().map(|r| r.n_used).sum(), records, dt }
    }
    /// The first record's centre (the mean reported is the first record's).
    pub fn centre(&self) -> f64 {
        self.records.first().map_or(f64::NAN, |r| r.centre)
    }
    /// Runs of missing samples and their samples.
    pub fn gaps(&self) -> (usize, usize) {
        let missing = self.records.iter().flat_map(|r| &r.runs).filter(|r| !r.0);
        (missing.clone().count(), missing.map(|r| r.1).sum())
    }
    /// From the first to the last sample of the longest record, s.
    pub fn span_s(&self) -> f64 {
        self.records.iter().map(|r| r.y.len()).max().unwrap_or(0) as f64 * self.dt
    }
}

/// The recursion has reached its floating-point fixed point: no entry moved by more than a
/// few units of rounding of the largest.
fn settled<const R: usize, const C: usize>(new: &SMatrix<f64, R, C>, old: &SMatrix<f64, R, C>) -> bool {
    (new - old).amax() <= 8.0 * f64::EPSILON * new.amax()
}

/// The data-free side of the filter: the predicted covariance P, and at an observed sample the
/// innovation variance F = cᵀPc + r, the gain k = Pc/F and g = Φk of the next prediction
/// x⁻(k+1) = Φx⁻(k) + g e(k). Once P stops moving within a run of
/// observed samples the gain is kept until the next missing sample (`steady`): rounding is then
/// all that changes, and the remaining samples of the run need two state updates each.
#[derive(Clone, Copy)]
struct Gain<const M: usize> {
    p: SMatrix<f64, M, M>,
    steady: bool,
    k: SVector<f64, M>,
    f: f64,
    ln_f: f64,
    g: SVector<f64, M>,
}

impl<const M: usize> Gain<M> {
    /// The stationary start: P = I.
    fn new() -> Self {
        Gain { p: SMatrix::identity(), steady: false, k: SVector::zeros(), f: f64::NAN, ln_f: f64::NAN, g: SVector::zeros() }
    }
    fn observe(&mut self, m: &StateSpace<M>) {
        if self.steady {
            return;
        }
        let pc = self.p * m.c;
        let f = m.c.dot(&pc) + m.r;
        let k = pc * (1.0 / f);
        let t = m.phi * (self.p - pc * k.transpose());
        let pn = t * m.phi.transpose() + m.q;
        let pn = (pn + pn.transpose()) * 0.5;
        self.steady = settled(&pn, &self.p);
        self.p = pn;
        self.k = k;
        self.f = f;
        self.ln_f = f.ln();
        self.g = m.phi * k;
    }
    /// A missing sample: prediction only.
    fn skip(&mut self, m: &StateSpace<M>) {
        self.steady = false;
        self.p = m.phi * self.p * m.phi.transpose() + m.q;
    }
}

/// The innovation sums of one pass of the augmented filter over every record: the data channel
/// y and the mean's regressor channel 1 share the gain; e_y, e_1 their innovations. Each record
/// has its own mean, so its S_11, S_1y, S_yy enter through ln S_11 and the quadratic
/// Q = S_yy − S_1y²/S_11, summed over the records: with R records,
/// −ln L_R = ½[(n − R) ln 2π + Σ ln F + Σ ln S_11 + Σ Q].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Sums {
    pub n: usize,
    pub records: usize,
    /// Σ ln F
    pub sum_ln_f: f64,
    /// The first record's Σ e_1²/F, Σ e_1 e_y/F, Σ e_y²/F (its mean and the mean's error).
    pub s11: f64,
    pub s1y: f64,
    pub syy: f64,
    /// Σ over the records of ln S_11 and of Q.
    sum_ln_s11: f64,
    sum_quadratic: f64,
}

const LN_2PI: f64 = 1.837_877_066_409_345_5;

impl Sums {
    /// The GLS mean (of the first record, centred).
    pub fn mean(&self) -> f64 {
        self.s1y / self.s11
    }
    /// Adds one record's pass (its `s11`, `s1y`, `syy`, `sum_ln_f`).
    fn add_record(&mut self, r: &Sums) {
        if self.records == 0 {
            (self.s11, self.s1y, self.syy) = (r.s11, r.s1y, r.syy);
        }
        self.records += 1;
        self.sum_ln_f += r.sum_ln_f;
        self.sum_ln_s11 += r.s11.ln();
        self.sum_quadratic += r.syy - r.s1y * r.s1y / r.s11;
    }
    /// −ln L_R (the struct's docs); NaN if undefined.
    pub fn neg_log_lik(&self) -> f64 {
        0.5 * ((self.n as f64 - self.records as f64) * LN_2PI + self.sum_ln_f + self.sum_ln_s11 + self.sum_quadratic)
    }
    /// With every variance of the model multiplied by s² and s² at its maximum
    /// ŝ² = Σ Q/(n − R): (ŝ², −ln L_R(ŝ²)).
    pub fn profiled(&self) -> (f64, f64) {
        let m = self.n as f64 - self.records as f64;
        let s2 = self.sum_quadratic / m;
        (s2, 0.5 * (m * (LN_2PI + s2.ln() + 1.0) + self.sum_ln_f + self.sum_ln_s11))
    }
}

/// One observed sample through the gain `gs`: the innovations' sums and the next predictions.
#[inline(always)]
fn update<const M: usize>(gs: &Gain<M>, m: &StateSpace<M>, v: f64, xy: &mut SVector<f64, M>, x1: &mut SVector<f64, M>, s: &mut Sums) {
    let (ey, e1) = (v - m.c.dot(xy), 1.0 - m.c.dot(x1));
    let w = 1.0 / gs.f;
    s.sum_ln_f += gs.ln_f;
    s.s11 += e1 * e1 * w;
    s.s1y += e1 * ey * w;
    s.syy += ey * ey * w;
    *xy = m.phi * *xy + gs.g * ey;
    *x1 = m.phi * *x1 + gs.g * e1;
}

/// The augmented filter over every record, restarted at each.
fn sums<const M: usize>(m: &StateSpace<M>, d: &Data) -> Sums {
    let mut s = Sums { n: d.n_used, ..Sums::default() };
    for r in &d.records {
        s.add_record(&record_sums(m, r));
    }
    s
}

/// The augmented filter over one record. The gain depends on the pattern only: after a gap of
/// length l that follows a settled gain, the gains until they settle again are the same for
/// every such gap, so they are computed once per gap length (`after`) and reused.
fn record_sums<const M: usize>(m: &StateSpace<M>, d: &Record) -> Sums {
    let mut s = Sums { n: d.n_used, ..Sums::default() };
    let (mut xy, mut x1) = (SVector::<f64, M>::zeros(), SVector::<f64, M>::zeros());
    let mut g = Gain::<M>::new();
    let mut base_gain: Option<Gain<M>> = None;
    let mut after: Vec<(usize, Vec<Gain<M>>)> = Vec::new();
    let mut gap = None;
    let mut at = 0;
    for &(observed, len) in &d.runs {
        let run = &d.y[at..at + len];
        at += len;
        if !observed {
            for _ in 0..len {
                xy = m.phi * xy;
                x1 = m.phi * x1;
            }
            gap = g.steady.then_some(len);
            if gap.is_none() {
                for _ in 0..len {
                    g.skip(m);
                }
            }
            continue;
        }
        let mut i = 0;
        if let Some(l) = gap.take() {
            let base = *base_gain.get_or_insert(g);
            let k = after.iter().position(|e| e.0 == l).unwrap_or_else(|| {
                after.push((l, Vec::new()));
                after.len() - 1
            });
            let gains = &mut after[k].1;
            while i < len {
                if i == gains.len() {
                    let mut next = gains.last().copied().unwrap_or_else(|| {
                        let mut h = base;
                        for _ in 0..l {
                            h.skip(m);
                        }
                        h
                    });
                    next.observe(m);
                    gains.push(next);
                }
                g = gains[i];
                update(&g, m, run[i], &mut xy, &mut x1, &mut s);
                i += 1;
                if g.steady {
                    break;
                }
            }
        } else {
            while i < len && !g.steady {
                g.observe(m);
                update(&g, m, run[i], &mut xy, &mut x1, &mut s);
                i += 1;
            }
        }
        // The settled gain: the same F for the rest of the run. Once the regressor's prediction
        // has settled too, its innovation e₁ is constant.
        let (phi, gg, c) = (m.phi, g.g, m.c);
        let (mut s11, mut s1y, mut syy) = (0.0, 0.0, 0.0);
        let mut rest = &run[i..];
        while let Some((&v, tail)) = rest.split_first() {
            let (ey, e1) = (v - c.dot(&xy), 1.0 - c.dot(&x1));
            s11 += e1 * e1;
            s1y += e1 * ey;
            syy += ey * ey;
            xy = phi * xy + gg * ey;
            let x1n = phi * x1 + gg * e1;
            let still = settled(&x1n, &x1);
            x1 = x1n;
            rest = tail;
            if still {
                break;
            }
        }
        let e1 = 1.0 - c.dot(&x1);
        let mut sy = 0.0;
        for &v in rest {
            let ey = v - c.dot(&xy);
            sy += ey;
            syy += ey * ey;
            xy = phi * xy + gg * ey;
        }
        s11 += rest.len() as f64 * e1 * e1;
        s1y += e1 * sy;
        let w = 1.0 / g.f;
        s.sum_ln_f += (len - i) as f64 * g.ln_f;
        s.s11 += s11 * w;
        s.s1y += s1y * w;
        s.syy += syy * w;
    }
    s
}

/// The sums of the model θ of `kind` on the record.
pub(crate) fn sums_of(kind: Kind, theta: &[f64], d: &Data) -> Sums {
    if kind.model() == ModelKind::Gm2 {
        sums(&StateSpace::<2>::from_theta(theta, kind.white(), d.dt), d)
    } else {
        sums(&StateSpace::<1>::from_theta(theta, kind.white(), d.dt), d)
    }
}

/// E_truth[−ln L(m)] with the mean known: ½ Σ_observed [ln 2πF_k + E(e_k²)/F_k], where e_k is
/// the innovation of the filter of `m` on data drawn from `truth`. The joint second moments
/// C_sx = E[s x⁻ᵀ] (s the true state, E[ssᵀ] = I) and C_xx = E[x⁻x⁻ᵀ] follow the filter:
/// with u = c₀ᵀs + v (E u² = v₀ = c₀ᵀc₀ + r₀), h = C_sxᵀc₀ and L = I − kcᵀ,
/// E e² = v₀ − 2cᵀh + cᵀC_xx c; after the update C_sx ← C_sx Lᵀ + c₀kᵀ,
/// C_xx ← L C_xx Lᵀ + L h kᵀ + k hᵀLᵀ + v₀kkᵀ; the prediction C_sx ← Φ₀C_sxΦᵀ,
/// C_xx ← ΦC_xxΦᵀ. When the gain and both moments have settled within a run, its remaining
/// terms are equal and are added at once.
fn expected_neg_log_lik<const M: usize>(m: &StateSpace<M>, truth: &StateSpace<M>, runs: &[(bool, usize)]) -> f64 {
    let mut g = Gain::<M>::new();
    let (mut csx, mut cxx) = (SMatrix::<f64, M, M>::zeros(), SMatrix::<f64, M, M>::zeros());
    let v0 = truth.c.norm_squared() + truth.r;
    let mut total = 0.0;
    for &(observed, len) in runs {
        if !observed {
            for _ in 0..len {
                g.skip(m);
                csx = truth.phi * csx * m.phi.transpose();
                cxx = m.phi * cxx * m.phi.transpose();
            }
            continue;
        }
        for i in 0..len {
            g.observe(m);
            let h = csx.transpose() * truth.c;
            let ee = v0 - 2.0 * m.c.dot(&h) + m.c.dot(&(cxx * m.c));
            let term = 0.5 * (LN_2PI + g.ln_f + ee / g.f);
            let l = SMatrix::<f64, M, M>::identity() - g.k * m.c.transpose();
            let lh = l * h;
            let su = csx * l.transpose() + truth.c * g.k.transpose();
            let xu = l * cxx * l.transpose() + lh * g.k.transpose() + g.k * lh.transpose() + g.k * g.k.transpose() * v0;
            let (csx_n, cxx_n) = (truth.phi * su * m.phi.transpose(), m.phi * xu * m.phi.transpose());
            let still = g.steady && settled(&csx_n, &csx) && settled(&cxx_n, &cxx);
            csx = csx_n;
            cxx = cxx_n;
            total += term;
            if still {
                total += term * (len - i - 1) as f64;
                break;
            }
        }
    }
    total
}

/// E_θ₀[−ln L(θ)] on the records' patterns (summed: they are independent), for θ and θ₀ of
/// the same `kind`.
pub(crate) fn expected_of(kind: Kind, theta: &[f64], theta0: &[f64], d: &Data) -> f64 {
    if kind.model() == ModelKind::Gm2 {
        let f = |t: &[f64]| StateSpace::<2>::from_theta(t, kind.white(), d.dt);
        d.records.iter().map(|r| expected_neg_log_lik(&f(theta), &f(theta0), &r.runs)).sum()
    } else {
        let f = |t: &[f64]| StateSpace::<1>::from_theta(t, kind.white(), d.dt);
        d.records.iter().map(|r| expected_neg_log_lik(&f(theta), &f(theta0), &r.runs)).sum()
    }
}
