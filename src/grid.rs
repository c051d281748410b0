//! Series on their regular time grid: NaN where an epoch is missing, nothing interpolated,
//! nothing moved. [`on_grid`] places samples on the grid of a given interval;
//! [`column_on_grid`] puts one column of a read log on the grid of that axis' own interval (an
//! axis may be sampled more slowly than the log, as 1 Hz GGA heights in a 10 Hz RMC log are) and
//! refuses a time line stretched by a date or clock jump; [`axis_on_grid`] does the same for an
//! axis of a [`Series`]. The result is the input of the spectra, Allan deviation,
//! autocorrelation, identification and the log filter (the CLI and the page alike).

use serde::Serialize;

use crate::psd::PsdError;
use crate::series::{Axis, Series, Summary};

/// Largest number of grid points [`on_grid`] makes (4·10⁸ samples, 3.2 GB).
pub const MAX_GRID: f64 = 4e8;

/// Places samples taken at times `t_s` on the regular grid t₀ + kΔt, NaN where no sample
/// falls. The grid's phase is the most common phase of the times (so that a few epochs at odd
/// fractions of a second, as some receivers give around their first fix, do not shift it) and
/// it starts at the earliest sample (so a log whose clock stepped back still has one grid). A
/// sample more than Δt/4 from its grid point, or a second one on a point already taken, is
/// left out and counted in the second value (never silently moved).
pub fn on_grid(t_s: &[f64], x: &[f64], dt_s: f64) -> Result<(Vec<f64>, usize), PsdError> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(PsdError::BadInterval(dt_s));
    }
    if t_s.len() != x.len() {
        return Err(PsdError::BadOption(format!("t_s has {} values but x has {}", t_s.len(), x.len())));
    }
    let finite = || t_s.iter().zip(x).filter(|(t, v)| t.is_finite() && v.is_finite()).map(|(t, _)| *t);
    let Some(t_min) = finite().reduce(f64::min) else { return Ok((Vec::new(), 0)) };
    let t_max = finite().fold(t_min, f64::max);
    if (t_max - t_min) / dt_s + 1.0 > MAX_GRID {
        return Err(PsdError::BadOption(format!("times from {t_min} s to {t_max} s at {dt_s} s make more than {MAX_GRID:e} grid points")));
    }
    // The most common phase, from a 20-bin histogram of (t − t_min)/Δt mod 1.
    const BINS: usize = 20;
    let mut hist = [(0usize, 0.0f64); BINS];
    for t in finite() {
        let f = ((t - t_min) / dt_s).rem_euclid(1.0);
        let b = ((f * BINS as f64) as usize).min(BINS - 1);
        hist[b].0 += 1;
        hist[b].1 += f;
    }
    let (count, sum) = hist.iter().copied().max_by_key(|h| h.0).unwrap_or((1, 0.0));
    let t_ref = t_min + sum / count.max(1) as f64 * dt_s;
    let k_of = |t: f64| ((t - t_ref) / dt_s).round();
    let on = |t: f64| (t - t_ref - k_of(t) * dt_s).abs() <= 0.25 * dt_s;
    let k_lo = finite().filter(|&t| on(t)).map(k_of).fold(f64::INFINITY, f64::min);
    let k_hi = finite().filter(|&t| on(t)).map(k_of).fold(f64::NEG_INFINITY, f64::max);
    if k_lo > k_hi {
        return Ok((Vec::new(), finite().count()));
    }
    let mut out = vec![f64::NAN; (k_hi - k_lo) as usize + 1];
    let mut left_out = 0;
    for (&t, &v) in t_s.iter().zip(x) {
        if !t.is_finite() || !v.is_finite() {
            continue;
        }
        let k = k_of(t);
        let i = (k - k_lo) as usize;
        if (t - t_ref - k * dt_s).abs() > 0.25 * dt_s || !out[i].is_nan() {
            left_out += 1;
            continue;
        }
        out[i] = v;
    }
    Ok((out, left_out))
}

/// One axis of a log on its regular grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AxisGrid {
    /// The axis' values at t₀ + kΔt, NaN at missing epochs.
    pub values: Vec<f64>,
    /// The axis' own interval Δt: the log's, or a whole multiple of it when the axis is sampled
    /// more slowly.
    pub dt_s: f64,
    /// Epochs left out: more than a quarter interval from a grid time, or a second one at a
    /// grid time.
    pub off_grid: usize,
}

/// One column of a read log (`values` at the log's times `t_s`, NaN where the epoch has none)
/// on the regular grid of its own interval, given the log's nominal interval
/// (`Summary::interval_s`); `axis` names the column in messages.
pub fn column_on_grid(log_interval_s: Option<f64>, t_s: &[f64], values: &[f64], axis: Axis) -> Result<AxisGrid, String> {
    if t_s.len() != values.len() {
        return Err(format!("{} times but {} {} values", t_s.len(), values.len(), axis.name()));
    }
    let log_dt = log_interval_s.ok_or("the log has no regular sampling interval (fewer than two epochs on its time line)")?;
    // An axis may be sampled more slowly than the log (10 Hz RMC with 1 Hz GGA heights): its
    // own nominal interval is the median step between its samples, in whole log intervals.
    let times: Vec<f64> = t_s.iter().zip(values).filter(|(t, v)| t.is_finite() && v.is_finite()).map(|(t, _)| *t).collect();
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).filter(|d| *d > 0.0).collect();
    let dt = if steps.len() >= 2 {
        let mid = steps.len() / 2;
        let m = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
        let k = (m / log_dt).round().max(1.0);
        if k >= 2.0 { k * log_dt } else { log_dt }
    } else {
        log_dt
    };
    if !values.iter().any(|v| v.is_finite()) {
        return Err(format!("the log has no {} {} values", axis.name(), if axis.unit() == "m" { "position" } else { "velocity" }));
    }
    // A date or clock jump can stretch the time line far beyond the epochs on it.
    let span = times.last().copied().unwrap_or(0.0) - times.first().copied().unwrap_or(0.0);
    let points = span.abs() / dt + 1.0;
    if points > 1e6 && points > 20.0 * times.len() as f64 {
        return Err(format!(
            "the {} values span {:.0} s on the time line ({:.0} grid points for {} epochs): a date or clock jump? analyse the sessions separately",
            axis.name(),
            span,
            points,
            times.len()
        ));
    }
    let (values, off_grid) = on_grid(t_s, values, dt).map_err(|e| e.to_string())?;
    Ok(AxisGrid { values, dt_s: dt, off_grid })
}

/// One axis of a read log on its regular grid ([`column_on_grid`] of its column).
pub fn axis_on_grid(summary: &Summary, s: &Series, axis: Axis) -> Result<AxisGrid, String> {
    column_on_grid(summary.interval_s, &s.t_s, s.column(axis), axis)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_grid_places_and_counts() {
        let (g, left) = on_grid(&[10.0, 11.0, 13.02, 13.4, 14.0, 14.0], &[1.0, 2.0, 3.0, 9.0, 4.0, 5.0], 1.0).unwrap();
        assert_eq!(left, 2); // 13.4 is off the grid, the second 14.0 a duplicate
        assert_eq!(g.len(), 5);
        assert!(g[2].is_nan());
        assert_eq!((g[0], g[1], g[3], g[4]), (1.0, 2.0, 3.0, 4.0));
        // A clock step back: the grid starts at the earliest time.
        let (g, left) = on_grid(&[5.0, 6.0, 4.0, 7.0], &[1.0, 2.0, 0.5, 3.0], 1.0).unwrap();
        assert_eq!((g, left), (vec![0.5, 1.0, 2.0, 3.0], 0));
        // An early epoch at an odd fraction does not shift the grid: it is left out, counted.
        let (g, left) = on_grid(&[9.348, 10.0, 11.0, 12.0, 13.0], &[9.0, 1.0, 2.0, 3.0, 4.0], 1.0).unwrap();
        assert_eq!((g, left), (vec![1.0, 2.0, 3.0, 4.0], 1));
    }

    #[test]
    fn a_slower_axis_gets_its_own_interval() {
        // 10 Hz times over 10 s; heights only at whole seconds (1 Hz GGA), one at 4.5 s missing.
        let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
        let north: Vec<f64> = (0..=100).map(|k| k as f64).collect();
        let up: Vec<f64> = (0..=100).map(|k| if k % 10 == 0 && k != 40 { k as f64 } else { f64::NAN }).collect();
        let n = column_on_grid(Some(0.1), &t, &north, Axis::North).unwrap();
        assert_eq!((n.dt_s, n.values.len(), n.off_grid), (0.1, 101, 0));
        assert_eq!(n.values, north);
        let u = column_on_grid(Some(0.1), &t, &up, Axis::Up).unwrap();
        assert_eq!((u.dt_s, u.values.len(), u.off_grid), (1.0, 11, 0));
        assert!(u.values[4].is_nan());
        assert_eq!(u.values.iter().filter(|v| v.is_finite()).count(), 10);
        assert_eq!(u.values[10], 100.0);
    }

    #[test]
    fn unusable_columns_are_refused_with_a_reason() {
        let t: Vec<f64> = (0..100).map(|k| k as f64).collect();
        let x = vec![1.0; 100];
        let e = column_on_grid(None, &t, &x, Axis::North).unwrap_err();
        assert!(e.contains("no regular sampling interval"), "{e}");
        let e = column_on_grid(Some(1.0), &t, &[f64::NAN; 100], Axis::VelUp).unwrap_err();
        assert_eq!(e, "the log has no vel-up velocity values");
        let e = column_on_grid(Some(1.0), &t, &x[..99], Axis::East).unwrap_err();
        assert!(e.contains("100 times but 99"), "{e}");
        // A date jump of a year in the middle: 3·10⁷ grid points for 100 epochs.
        let mut jumped = t.clone();
        for v in &mut jumped[50..] {
            *v += 365.0 * 86_400.0;
        }
        let e = column_on_grid(Some(1.0), &jumped, &x, Axis::Up).unwrap_err();
        assert!(e.contains("date or clock jump"), "{e}");
    }
}
