//! Nelder–Mead, a central-difference Hessian and gradient, and the inverse of a symmetric
//! positive-definite matrix: what the search and the standard errors need.

use nalgebra::DMatrix;

/// The end of a search.
#[derive(Clone, Debug)]
pub(crate) struct Minimum {
    pub x: Vec<f64>,
    pub f: f64,
    pub evaluations: usize,
    pub converged: bool,
}

/// Nelder–Mead (reflection 1, expansion 2, contractions and shrink ½) from `x0` with a simplex
/// of side `step`; NaN counts as +∞ (outside the feasible region). Stops when the values of the
/// simplex differ by at most `F_TOL` and its vertices by at most `X_TOL` in every coordinate,
/// or after `max_evals` evaluations (not converged).
pub(crate) fn nelder_mead(f: &mut dyn FnMut(&[f64]) -> f64, x0: &[f64], step: f64, max_evals: usize) -> Minimum {
    const F_TOL: f64 = 1e-6;
    const X_TOL: f64 = 1e-4;
    let n = x0.len();
    let evaluations = std::cell::Cell::new(0);
    let mut eval = |x: &[f64]| {
        evaluations.set(evaluations.get() + 1);
        let v = f(x);
        if v.is_nan() {
            f64::INFINITY
        } else {
            v
        }
    };
    let f0 = eval(x0);
    let mut s: Vec<(Vec<f64>, f64)> = vec![(x0.to_vec(), f0)];
    for i in 0..n {
        // A vertex outside the feasible region is tried on the other side.
        let mut x = x0.to_vec();
        x[i] += step;
        let mut v = eval(&x);
        if v == f64::INFINITY {
            x[i] = x0[i] - step;
            v = eval(&x);
        }
        s.push((x, v));
    }
    let mut converged = false;
    loop {
        s.sort_by(|a, b| a.1.total_cmp(&b.1));
        let spread_f = s[n].1 - s[0].1;
        let spread_x = s[1..].iter().flat_map(|(x, _)| x.iter().zip(&s[0].0).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
        if spread_f <= F_TOL && spread_x <= X_TOL {
            converged = true;
            break;
        }
        if evaluations.get() >= max_evals {
            break;
        }
        let mut c = vec![0.0; n];
        for (x, _) in &s[..n] {
            for (ci, xi) in c.iter_mut().zip(x) {
                *ci += xi / n as f64;
            }
        }
        let along = |t: f64| -> Vec<f64> { c.iter().zip(&s[n].0).map(|(ci, wi)| ci + t * (ci - wi)).collect() };
        let xr = along(1.0);
        let fr = eval(&xr);
        if fr < s[0].1 {
            let xe = along(2.0);
            let fe = eval(&xe);
            s[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
            continue;
        }
        if fr < s[n - 1].1 {
            s[n] = (xr, fr);
            continue;
        }
        let (xc, fc) = if fr < s[n].1 {
            let xc = along(0.5);
            let v = eval(&xc);
            (xc, v)
        } else {
            let xc = along(-0.5);
            let v = eval(&xc);
            (xc, v)
        };
        if fc < s[n].1.min(fr) {
            s[n] = (xc, fc);
            continue;
        }
        let best = s[0].0.clone();
        for (x, v) in s.iter_mut().skip(1) {
            for (xi, bi) in x.iter_mut().zip(&best) {
                *xi = bi + 0.5 * (*xi - bi);
            }
            *v = eval(x);
        }
    }
    s.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (x, f) = s.swap_remove(0);
    Minimum { x, f, evaluations: evaluations.get(), converged }
}

/// The Hessian of `f` at `x` by central differences of step `h` (row-major).
pub(crate) fn hessian(f: &mut dyn FnMut(&[f64]) -> f64, x: &[f64], h: f64) -> Vec<f64> {
    let p = x.len();
    let f0 = f(x);
    let mut t = x.to_vec();
    let mut at = |t: &mut Vec<f64>, i: usize, di: f64, j: usize, dj: f64| {
        t[i] += di;
        t[j] += dj;
        let v = f(t);
        t[i] = x[i];
        t[j] = x[j];
        v
    };
    let mut hm = vec![0.0; p * p];
    for i in 0..p {
        let (up, dn) = (at(&mut t, i, h, i, 0.0), at(&mut t, i, -h, i, 0.0));
        hm[i * p + i] = (up - 2.0 * f0 + dn) / (h * h);
        for j in 0..i {
            let v = (at(&mut t, i, h, j, h) - at(&mut t, i, h, j, -h) - at(&mut t, i, -h, j, h) + at(&mut t, i, -h, j, -h)) / (4.0 * h * h);
            hm[i * p + j] = v;
            hm[j * p + i] = v;
        }
    }
    hm
}

/// The gradient of `g` at `x` by central differences of step `h`.
pub(crate) fn gradient(g: &dyn Fn(&[f64]) -> f64, x: &[f64], h: f64) -> Vec<f64> {
    let mut t = x.to_vec();
    (0..x.len())
        .map(|i| {
            t[i] = x[i] + h;
            let up = g(&t);
            t[i] = x[i] - h;
            let dn = g(&t);
            t[i] = x[i];
            (up - dn) / (2.0 * h)
        })
        .collect()
}

/// A covariance from an information matrix, with the parameters on which the information is
/// flat held fixed (their rows and columns zero).
#[derive(Clone, Debug)]
pub(crate) struct Covariance {
    /// Row-major p×p.
    pub matrix: Vec<f64>,
    pub pinned: Vec<bool>,
}

/// Information below this (per unit of a log-parameter: a factor e changes ln L by less than
/// 0.005) means the likelihood does not see the parameter.
const FLAT: f64 = 1e-2;

/// The inverse of the information `h` (p×p row-major, in log-parameters) over the parameters
/// it sees (diagonal ≥ [`FLAT`]); None when that block is not positive definite.
pub(crate) fn covariance(h: &[f64], p: usize) -> Option<Covariance> {
    if !h.iter().all(|v| v.is_finite()) {
        return None;
    }
    let pinned: Vec<bool> = (0..p).map(|i| h[i * p + i] < FLAT).collect();
    let keep: Vec<usize> = (0..p).filter(|&i| !pinned[i]).collect();
    let q = keep.len();
    let inv = DMatrix::from_fn(q, q, |r, c| h[keep[r] * p + keep[c]]).cholesky()?.inverse();
    let mut matrix = vec![0.0; p * p];
    for (r, &i) in keep.iter().enumerate() {
        for (c, &j) in keep.iter().enumerate() {
            matrix[i * p + j] = inv[(r, c)];
        }
    }
    Some(Covariance { matrix, pinned })
}

/// √(gᵀCg): the delta-method standard deviation of a quantity of gradient `g` (NaN when C is).
pub(crate) fn delta_sd(g: &[f64], cov: &[f64]) -> f64 {
    let p = g.len();
    let mut v = 0.0;
    for i in 0..p {
        for j in 0..p {
            v += g[i] * cov[i * p + j] * g[j];
        }
    }
    v.sqrt()
}
