//! Filtering a real log (issue 5, item 5): per axis of the log (north, east, up), the hybrid
//! filter of the module docs of [`super`] with the axis' own models, forward and smoothed, beside
//! the raw positions and the naive filter.
//!
//! # The model of one axis
//!
//! The log's North/East/Up error series ([`crate::series::Series`], on its regular grid by
//! [`crate::grid::axis_on_grid`]) are measurements of the receiver's true position p (relative to the
//! reference) plus a first-order Gauss-Markov error e: z_pos = p + e, with σ, β from
//! identification ([`crate::analyze::analyze_series`]: `fits[axis].fit.gm1`) or given by hand,
//! discretised exactly at the axis' own grid interval Δt (longer than the log's for heights
//! written more slowly than the positions): Ψ = e^{−βΔt}, V = σ²(1−Ψ²) (the driving noise
//! variance; e's stationary variance is σ²). The velocity, where the log has it (north/east from
//! RMC/VTG, up from PUBX,00), measures v with white noise of variance D = σ_v² (σ_v from the
//! identified velocity noise, `velocity_noise[axis].flatness.sigma`, or by hand). Process model:
//! constant white-noise jerk [p, v, a] with jerk PSD `q` (m²/s⁵).
//!
//! **Default q = 1e-4 m²/s⁵** ([`DEFAULT_Q`]), for a static or slowly moving receiver: the
//! acceleration wanders by √q = 1 cm/s² in a second and about 10 cm/s² in 100 s. A static
//! receiver truly has q = 0, and a smaller q lets the filter average longer (it trusts the
//! stillness more); a receiver that walks or drives needs q of order 0.01–1 m²/s⁵, or the filter
//! lags and its ±σ are too narrow.
//!
//! The identified model is the one `analyze` says the axis uses (`method_used`: the PSD fit
//! when its β is determined, else maximum likelihood's determined model, source `ml`); of a
//! second-order model the filter takes that method's first-order fit (warning `gm2_preferred`).
//! Models that cannot be had fall back to the paper's Table 2 ([`crate::model::TABLE2`], with
//! its velocity noise) with a warning: when identification fails, or neither method gives a
//! determined model ([`crate::analyze::psd_undetermined`], ML's rule), or ML's first-order fit
//! behind a selected second order is not determined.
//!
//! # The filter through a real log
//!
//! Per grid epoch k (NaN = missing), after the time update from k−1 (none at k = 0, where the
//! prior holds: p ~ N(0, P0_pp), v ~ N(0, P0_vv), a ~ N(0, P0_aa), e ~ N(0, σ²)):
//! - position at k and at k−1: the differenced measurement of the hybrid, y = z_pos(k) −
//!   Ψ z_pos(k−1) with the velocity z_vel(k) when there is one (2 rows, H, R, S of the module
//!   docs), or alone (the general partition with n_n = 0: H's and R's first row, S's first
//!   column);
//! - position at k but not at k−1 (k = 0, or the first epoch after a gap): differencing needs
//!   z_pos(k−1), so the filter **restarts** with the ordinary update of k = 0: z(k) = C_a x_a(k)
//!   + [0; d], R0 = diag(0, D) (or the position row alone, R0 = 0). This is exact: the augmented
//!   state carries e through the gap (its prediction decays by Ψ per epoch towards the
//!   stationary variance), and z(k) is a perfect measurement of p + e;
//! - velocity alone (no position): the ordinary update with H = [0, 1, 0, 0], R = D;
//! - nothing: no update (the prediction is the estimate).
//!
//! Each forward posterior is E[x_a(k) | all measurements up to k], so the Rauch–Tung–Striebel
//! backward pass ([`super::smoother::rts`]) smooths the whole log, gaps included. The naive
//! filter (e treated as white with variance σ²) runs on the same epochs for comparison.
//!
//! # Errors against the mean
//!
//! For a static log the true position is (nearly) constant, so the mean of the raw positions
//! stands for it: `rms` holds, over the epochs with a position, the RMS of raw, filtered,
//! smoothed and naive positions minus that mean (meaningful for static logs only).

use std::collections::BTreeMap;

use nalgebra::{Matrix1, Matrix2, Matrix4, SMatrix, Vector1, Vector2};
use serde::{Deserialize, Serialize};

use super::step::Gauss;
use super::{smoother, AxisModel};
use crate::analyze::{self, AnalyzeOptions};
use crate::codes::{Method, Warning, WarningCode as W};
use crate::fit::FitOptions;
use crate::grid::{self, AxisGrid};
use crate::model::{AxisModel as ErrorModel, Gm1, ModelKind, TABLE2};
use crate::psd::PsdOptions;
use crate::series::{Axis, Series, Summary};

/// Default jerk PSD of the log filter (m²/s⁵): see the module docs.
pub const DEFAULT_Q: f64 = 1e-4;
/// Default prior variances of p, v, a (m², m²/s², m²/s⁴): position unknown to 100 m, velocity
/// to 1 m/s, acceleration to 0.1 m/s².
pub const DEFAULT_P0: [f64; 3] = [1e4, 1.0, 1e-2];
/// Largest grid a log filter takes per axis (20 numbers per epoch kept for the smoother).
pub const MAX_EPOCHS: usize = 20_000_000;

/// One value per axis, each optional.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields, bound(deserialize = "T: Deserialize<'de>"))]
pub struct PerAxis<T> {
    pub north: Option<T>,
    pub east: Option<T>,
    pub up: Option<T>,
}

impl<T> Default for PerAxis<T> {
    fn default() -> Self {
        PerAxis { north: None, east: None, up: None }
    }
}

impl<T: Copy> PerAxis<T> {
    pub fn get(&self, i: usize) -> Option<T> {
        [self.north, self.east, self.up][i]
    }
}

/// Options of [`filter_log`] (JSON / wasm object fields). Defaults: models from
/// identification, q = [`DEFAULT_Q`], P0 = [`DEFAULT_P0`], the smoother and the naive filter on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilterLogOptions {
    pub reference: Option<crate::geodesy::Geodetic>,
    pub ignore_checksums: bool,
    pub include_estimated: bool,
    pub from: Option<crate::epochs::TimeBound>,
    pub to: Option<crate::epochs::TimeBound>,
    /// Position error models by hand; an axis without one is identified.
    pub models: PerAxis<Gm1>,
    /// Velocity noise standard deviations by hand (m/s); an axis without one is identified.
    pub vel_sigma_mps: PerAxis<f64>,
    /// Jerk PSD (m²/s⁵).
    pub q: f64,
    /// Prior variances of p, v, a.
    pub p0: [f64; 3],
    /// Options of the identification (as for `analyze`).
    pub psd: PsdOptions,
    pub fit: FitOptions,
    pub seed: u64,
    pub smoother: bool,
    pub naive: bool,
}

impl Default for FilterLogOptions {
    fn default() -> Self {
        FilterLogOptions {
            reference: None,
            ignore_checksums: false,
            include_estimated: false,
            from: None,
            to: None,
            models: PerAxis::default(),
            vel_sigma_mps: PerAxis::default(),
            q: DEFAULT_Q,
            p0: DEFAULT_P0,
            psd: PsdOptions::default(),
            fit: FitOptions::default(),
            seed: 0,
            smoother: true,
            naive: true,
        }
    }
}

impl FilterLogOptions {
    pub fn validate(&self) -> Result<(), String> {
        if !(self.q.is_finite() && self.q > 0.0) {
            return Err(format!("q must be a positive number, got {}", self.q));
        }
        if self.p0.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
            return Err(format!("p0 must be three positive variances, got {:?}", self.p0));
        }
        for (i, name) in ["north", "east", "up"].into_iter().enumerate() {
            if let Some(m) = self.models.get(i) {
                if !(m.sigma_m.is_finite() && m.sigma_m > 0.0 && m.beta_per_s.is_finite() && m.beta_per_s > 0.0) {
                    return Err(format!("models.{name}: sigma_m and beta_per_s must be positive numbers"));
                }
            }
            if let Some(s) = self.vel_sigma_mps.get(i) {
                if !(s.is_finite() && s > 0.0) {
                    return Err(format!("vel_sigma_mps.{name} must be a positive number, got {s}"));
                }
            }
        }
        Ok(())
    }
}

/// Where a model (or a velocity noise) the filter uses comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(into = "&'static str")]
pub enum ModelSource {
    /// From the log's identification, the PSD fit.
    Identified,
    /// From the log's identification, maximum likelihood (where the PSD fit's β is not
    /// determined: `analyze::MethodUsed`).
    Ml,
    /// From the options.
    Given,
    /// The paper's fallback, [`TABLE2`].
    Table2,
}

impl ModelSource {
    pub fn code(self) -> &'static str {
        match self {
            ModelSource::Identified => "identified",
            ModelSource::Ml => "ml",
            ModelSource::Given => "given",
            ModelSource::Table2 => "table2",
        }
    }
}

impl From<ModelSource> for &'static str {
    fn from(s: ModelSource) -> Self {
        s.code()
    }
}

impl std::fmt::Display for ModelSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.code())
    }
}

/// The model an axis was filtered with.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UsedModel {
    pub sigma_m: f64,
    pub beta_per_s: f64,
    pub dt_s: f64,
    /// Ψ = e^{−βΔt}.
    pub psi: f64,
    /// V = σ²(1−Ψ²), m².
    pub v_m2: f64,
    pub source: ModelSource,
    /// Velocity noise σ_v (m/s) and D = σ_v² (m²/s²); null when the axis has no velocity.
    pub vel_sigma_mps: Option<f64>,
    pub d_m2_s2: Option<f64>,
    /// Null when the axis has no velocity.
    pub vel_source: Option<ModelSource>,
    pub q_m2_s5: f64,
}

/// RMS of each estimate minus the mean of the raw positions (m), over the epochs with one.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct AgainstMean {
    pub mean_m: f64,
    pub raw_m: f64,
    pub filtered_m: f64,
    pub smoothed_m: Option<f64>,
    pub naive_m: Option<f64>,
}

/// One axis filtered. The per-epoch columns (grid epochs, NaN where a value is missing) are
/// `t_s` … `naive_sd_m`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct AxisFilterLog {
    pub model: Option<UsedModel>,
    pub epochs: usize,
    pub position_epochs: usize,
    pub velocity_epochs: usize,
    /// Ordinary updates after the first (restarts after a gap in the positions).
    pub restarts: usize,
    pub rms: AgainstMean,
    pub warnings: Vec<Warning>,
    pub t_s: Vec<f64>,
    pub raw_m: Vec<f64>,
    pub raw_velocity_mps: Vec<f64>,
    pub filtered_m: Vec<f64>,
    pub filtered_sd_m: Vec<f64>,
    pub velocity_mps: Vec<f64>,
    pub velocity_sd_mps: Vec<f64>,
    pub smoothed_m: Vec<f64>,
    pub smoothed_sd_m: Vec<f64>,
    pub smoothed_velocity_mps: Vec<f64>,
    pub smoothed_velocity_sd_mps: Vec<f64>,
    pub naive_m: Vec<f64>,
    pub naive_sd_m: Vec<f64>,
}

/// What [`filter_log`] gives: the log's summary, per axis present the filtered axis, and
/// per axis that could not be filtered the reason.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FilterLog {
    pub summary: Summary,
    pub dt_s: Option<f64>,
    pub options: FilterLogOptions,
    pub axes: BTreeMap<&'static str, AxisFilterLog>,
    pub errors: BTreeMap<&'static str, String>,
}

const AXES: [Axis; 3] = [Axis::North, Axis::East, Axis::Up];
const VEL: [Axis; 3] = [Axis::VelNorth, Axis::VelEast, Axis::VelUp];

/// Reads, identifies (where the options give no model) and filters every axis of a log.
pub fn filter_log(bytes: &[u8], o: &FilterLogOptions) -> FilterLog {
    let lo = crate::LogOptions { reference: o.reference, ignore_checksums: o.ignore_checksums, include_estimated: o.include_estimated, from: o.from, to: o.to };
    let (summary, series) = crate::summarize_bytes(bytes, &lo);
    filter_series(summary, &series, o)
}

/// [`filter_log`] on a read log.
pub fn filter_series(summary: Summary, s: &Series, o: &FilterLogOptions) -> FilterLog {
    let mut out = FilterLog { dt_s: summary.interval_s, options: o.clone(), axes: BTreeMap::new(), errors: BTreeMap::new(), summary };
    if let Err(e) = o.validate() {
        out.errors.insert("options", e);
        return out;
    }
    let present: Vec<usize> = (0..3).filter(|&i| s.column(AXES[i]).iter().any(|v| v.is_finite())).collect();
    if present.is_empty() {
        out.errors.insert("log", "the log has no position fix".into());
        return out;
    }
    let Some(dt) = out.summary.interval_s else {
        out.errors.insert("log", "the log has no regular sampling interval (fewer than two epochs on its time line)".into());
        return out;
    };
    // Identification only where the options leave something open.
    let has_vel = |i: usize| s.column(VEL[i]).iter().any(|v| v.is_finite());
    let need = present.iter().any(|&i| o.models.get(i).is_none() || (has_vel(i) && o.vel_sigma_mps.get(i).is_none()));
    let analysis = need.then(|| {
        let ao = AnalyzeOptions { reference: o.reference, ignore_checksums: o.ignore_checksums, include_estimated: o.include_estimated, from: o.from, to: o.to, psd: o.psd.clone(), fit: o.fit.clone(), seed: o.seed, ml: true };
        analyze::analyze_series(out.summary.clone(), s, &ao)
    });
    for &i in &present {
        let name = AXES[i].name();
        let mut warnings = Vec::new();
        // The axis on its own grid (an axis may be sampled more slowly than the log, e.g. 1 Hz
        // heights in a 10 Hz log), the grid analyze identified it on: its interval is the
        // filter's step.
        let on_grid = grid::axis_on_grid(&out.summary, s, AXES[i]);
        let (sigma_m, beta_per_s, source) = match o.models.get(i) {
            Some(m) => (m.sigma_m, m.beta_per_s, ModelSource::Given),
            None => {
                let a = analysis.as_ref().expect("identified");
                let why = match (a.fits.get(name), a.errors.get(name)) {
                    // The axis' model by analyze's one rule (`method_used`); a second order falls
                    // back to that method's first-order fit.
                    (Some(f), _) => match f.model_used() {
                        Some((method, m)) => {
                            let (g1, source) = match method {
                                Method::Psd => (f.fit.gm1.as_ref().map(|g| ErrorModel::Gm1 { sigma_m: g.sigma_m, beta_per_s: g.beta_per_s, white_m: g.white_m }), ModelSource::Identified),
                                Method::Ml => (f.ml.as_ref().and_then(|ml| ml.gm1.as_ref()).map(|g| g.axis_model()), ModelSource::Ml),
                            };
                            let ml_gm1_why = f.ml.as_ref().and_then(|ml| ml.gm1.as_ref()).and_then(analyze::ml_model_undetermined);
                            match g1 {
                                Some(_) if source == ModelSource::Ml && ml_gm1_why.is_some() => Err(format!("ML selected the second order, and {}", ml_gm1_why.unwrap_or_default())),
                                Some(ErrorModel::Gm1 { sigma_m, beta_per_s, white_m }) => {
                                    if m.kind() == ModelKind::Gm2 {
                                        warnings.push(Warning::new(W::Gm2Preferred, "identification prefers the second-order model; the filter uses the first-order fit"));
                                    }
                                    if white_m > 0.0 {
                                        warnings.push(Warning::new(W::WhiteFloorLeftOut, format!(
                                            "the fit has a white-noise floor of {white_m:.3} m, which the filter's model leaves out (it takes p + e as measured exactly)"
                                        )));
                                    }
                                    if method == Method::Psd {
                                        warnings.extend(
                                            f.fit.warnings.iter().filter(|w| w.model == Some(ModelKind::Gm1)).map(|w| Warning { message: format!("identification: {}", w.message), ..w.clone() }),
                                        );
                                    }
                                    Ok((sigma_m, beta_per_s, source))
                                }
                                _ => Err("no first-order fit".into()),
                            }
                        }
                        None => Err(f.method_used.why.message.clone()),
                    },
                    (None, Some(e)) => Err(e.clone()),
                    (None, None) => Err("not identified".into()),
                };
                match why {
                    Ok(v) => v,
                    Err(why) => {
                        let Gm1 { sigma_m: s, beta_per_s: b } = TABLE2.axes()[i];
                        warnings.push(Warning::new(
                            W::Table2Used,
                            format!("identification of the {name} error failed ({why}): the paper's Table 2 model (σ = {s} m, β = {b} /s) is used instead"),
                        ));
                        (s, b, ModelSource::Table2)
                    }
                }
            }
        };
        let vel = if has_vel(i) {
            Some(match o.vel_sigma_mps.get(i) {
                Some(v) => (v, ModelSource::Given),
                None => {
                    let a = analysis.as_ref().expect("identified");
                    let vname = &VEL[i].name()[4..];
                    match a.velocity_noise.get(vname) {
                        Some(vn) if vn.flatness.sigma.is_finite() && vn.flatness.sigma > 1e-4 => {
                            if !vn.flatness.flat {
                                warnings.push(Warning::new(W::VelocityNotWhite, format!(
                                    "the {vname} velocity noise is not white (PSD slope {:.1} ± {:.1} dB/decade); the filter takes it as white",
                                    vn.flatness.slope_db_per_decade, vn.flatness.slope_db_per_decade_se
                                )));
                            }
                            (vn.flatness.sigma, ModelSource::Identified)
                        }
                        other => {
                            let why = match other {
                                Some(vn) => format!("its standard deviation is {:.2e} m/s, too small to be noise (a receiver that reports 0 when still?)", vn.flatness.sigma),
                                None => a.errors.get(VEL[i].name()).cloned().unwrap_or_else(|| "not identified".into()),
                            };
                            let v = TABLE2.vel_sigma_mps;
                            warnings.push(Warning::new(W::VelocityNotIdentified, format!("the {vname} velocity noise could not be identified ({why}): σ_v = {v} m/s (the paper's) is used")));
                            (v, ModelSource::Table2)
                        }
                    }
                }
            })
        } else {
            None
        };
        if vel.is_none() {
            warnings.push(Warning::new(
                W::NoVelocity,
                format!("the log has no {} velocity: {name} is filtered from its positions alone", if i == 2 { "vertical (PUBX,00)" } else { "horizontal (RMC/VTG)" }),
            ));
        }
        // The axis on its own grid, the velocity on the same grid.
        let r = on_grid.and_then(|AxisGrid { values: z, dt_s: dt_axis, off_grid: off }| {
            if off > 0 {
                warnings.push(Warning::new(W::OffGrid, format!("{off} epochs off the regular grid were left out")));
            }
            if dt_axis != dt {
                warnings.push(Warning::new(W::SlowerAxis, format!("{name} is sampled every {dt_axis} s, more slowly than the log ({dt} s): filtered on its own grid")));
            }
            let zv = match vel {
                Some(_) => grid::on_grid(&s.t_s, s.column(VEL[i]), dt_axis).map_err(|e| e.to_string())?.0,
                None => vec![f64::NAN; z.len()],
            };
            let zv = if zv.len() == z.len() { zv } else { vec![f64::NAN; z.len()] };
            let psi = (-beta_per_s * dt_axis).exp();
            let model = UsedModel {
                sigma_m,
                beta_per_s,
                dt_s: dt_axis,
                psi,
                v_m2: sigma_m * sigma_m * (1.0 - psi * psi),
                source,
                vel_sigma_mps: vel.map(|v| v.0),
                d_m2_s2: vel.map(|v| v.0 * v.0),
                vel_source: vel.map(|v| v.1),
                q_m2_s5: o.q,
            };
            filter_axis(&z, &zv, &model, o)
        });
        match r {
            Ok(mut a) => {
                warnings.append(&mut a.warnings);
                // What the receiver did (moving, held), said again for every axis.
                warnings.extend(out.summary.warnings.iter().cloned());
                a.warnings = warnings;
                out.axes.insert(name, a);
            }
            Err(e) => {
                out.errors.insert(name, e);
            }
        }
    }
    out
}

/// Filters one axis on its grid: `z` positions and `zv` velocities (NaN = missing), both of
/// the same length.
pub fn filter_axis(z: &[f64], zv: &[f64], m: &UsedModel, o: &FilterLogOptions) -> Result<AxisFilterLog, String> {
    let n = z.len();
    if zv.len() != n {
        return Err(format!("{} positions but {} velocities", n, zv.len()));
    }
    if n > MAX_EPOCHS {
        return Err(format!("{n} epochs on the grid: more than the {MAX_EPOCHS} the filter takes"));
    }
    let d = m.d_m2_s2.unwrap_or(TABLE2.vel_sigma_mps * TABLE2.vel_sigma_mps);
    let am = AxisModel { dt_s: m.dt_s, q: m.q_m2_s5, d, v: m.v_m2, psi: m.psi };
    am.validate()?;
    let (h, r, s) = am.hybrid_matrices(false);
    let q_a = am.q_a();
    let q3 = am.q_matrix();
    let e_var = m.sigma_m * m.sigma_m;
    let mut g = Gauss::<4> { x: nalgebra::Vector4::zeros(), p: Matrix4::zeros() };
    for i in 0..3 {
        g.p[(i, i)] = o.p0[i];
    }
    g.p[(3, 3)] = e_var;
    let mut naive = Gauss::<3> { x: nalgebra::Vector3::zeros(), p: nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::from(o.p0)) };
    // The measurement matrices of each case.
    let c_a = AxisModel::c_a();
    let r0 = Matrix2::new(0.0, 0.0, 0.0, d);
    let h_pos = SMatrix::<f64, 1, 4>::new(1.0, 0.0, 0.0, 1.0);
    let h_vel = SMatrix::<f64, 1, 4>::new(0.0, 1.0, 0.0, 0.0);
    let h1 = h.fixed_view::<1, 4>(0, 0).into_owned();
    let r1 = Matrix1::new(r[(0, 0)]);
    let s1 = s.fixed_view::<4, 1>(0, 0).into_owned();
    let nh = SMatrix::<f64, 2, 3>::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let nr = Matrix2::new(e_var, 0.0, 0.0, d);
    let nh_pos = SMatrix::<f64, 1, 3>::new(1.0, 0.0, 0.0);
    let nh_vel = SMatrix::<f64, 1, 3>::new(0.0, 1.0, 0.0);

    let mut a = AxisFilterLog { model: Some(m.clone()), epochs: n, ..Default::default() };
    let col = || Vec::with_capacity(n);
    (a.filtered_m, a.filtered_sd_m, a.velocity_mps, a.velocity_sd_mps) = (col(), col(), col(), col());
    let mut fw: Vec<Gauss<4>> = if o.smoother { Vec::with_capacity(n) } else { Vec::new() };
    let mut prev_pos = false;
    let mut started = false;
    let singular = |k: usize| format!("epoch {k}: innovation covariance not positive definite (check the model)");
    for k in 0..n {
        let (zp, zvk) = (z[k], zv[k]);
        let (has_p, has_v) = (zp.is_finite(), zvk.is_finite() && m.d_m2_s2.is_some());
        if k > 0 {
            g.predict_cwnj(am.dt_s, am.psi, &q_a);
            naive.predict_cwnj(am.dt_s, am.psi, &q3);
        }
        let ok = match (has_p, has_v) {
            (true, _) if prev_pos => {
                let y0 = zp - am.psi * z[k - 1];
                if has_v {
                    g.update_correlated(&Vector2::new(y0, zvk), &h, &r, &s).is_some()
                } else {
                    g.update_correlated(&Vector1::new(y0), &h1, &r1, &s1).is_some()
                }
            }
            (true, _) => {
                if started {
                    a.restarts += 1;
                }
                started = true;
                if has_v {
                    g.update(&Vector2::new(zp, zvk), &c_a, &r0).is_some()
                } else {
                    g.update(&Vector1::new(zp), &h_pos, &Matrix1::new(0.0)).is_some()
                }
            }
            (false, true) => g.update(&Vector1::new(zvk), &h_vel, &Matrix1::new(d)).is_some(),
            (false, false) => true,
        };
        if !ok {
            return Err(singular(k));
        }
        if o.naive {
            let ok = match (has_p, has_v) {
                (true, true) => naive.update(&Vector2::new(zp, zvk), &nh, &nr).is_some(),
                (true, false) => naive.update(&Vector1::new(zp), &nh_pos, &Matrix1::new(e_var)).is_some(),
                (false, true) => naive.update(&Vector1::new(zvk), &nh_vel, &Matrix1::new(d)).is_some(),
                (false, false) => true,
            };
            if !ok {
                return Err(format!("naive filter: {}", singular(k)));
            }
            a.naive_m.push(naive.x[0]);
            a.naive_sd_m.push(naive.p[(0, 0)].max(0.0).sqrt());
        }
        prev_pos = has_p;
        a.position_epochs += has_p as usize;
        a.velocity_epochs += has_v as usize;
        a.filtered_m.push(g.x[0]);
        a.filtered_sd_m.push(g.p[(0, 0)].max(0.0).sqrt());
        a.velocity_mps.push(g.x[1]);
        a.velocity_sd_mps.push(g.p[(1, 1)].max(0.0).sqrt());
        if o.smoother {
            fw.push(g);
        }
    }
    if o.smoother {
        let (xs, ps) = smoother::rts(&fw, &am.phi_a(), &q_a)?;
        drop(fw);
        a.smoothed_m = xs.iter().map(|x| x[0]).collect();
        a.smoothed_velocity_mps = xs.iter().map(|x| x[1]).collect();
        a.smoothed_sd_m = ps.iter().map(|p| p[(0, 0)].max(0.0).sqrt()).collect();
        a.smoothed_velocity_sd_mps = ps.iter().map(|p| p[(1, 1)].max(0.0).sqrt()).collect();
    }
    a.t_s = (0..n).map(|k| k as f64 * m.dt_s).collect();
    a.raw_m = z.to_vec();
    a.raw_velocity_mps = zv.to_vec();
    // Errors against the mean of the raw positions, over the epochs with a position.
    let idx: Vec<usize> = (0..n).filter(|&k| z[k].is_finite()).collect();
    let mean = idx.iter().map(|&k| z[k]).sum::<f64>() / idx.len().max(1) as f64;
    let rms = |c: &[f64]| (idx.iter().map(|&k| (c[k] - mean).powi(2)).sum::<f64>() / idx.len().max(1) as f64).sqrt();
    a.rms = AgainstMean {
        mean_m: mean,
        raw_m: rms(z),
        filtered_m: rms(&a.filtered_m),
        smoothed_m: o.smoother.then(|| rms(&a.smoothed_m)),
        naive_m: o.naive.then(|| rms(&a.naive_m)),
    };
    Ok(a)
}
