//! A simulated drive: a seeded vehicle path, the rover's log with known errors, and its truth.
//!
//! The path is a chain of manoeuvres drawn from the seed: standing, speed changes (raised-cosine
//! speed profiles, so the acceleration starts and ends at zero), straights and turns at constant
//! speed (raised-cosine yaw-rate bumps, so the lateral acceleration starts and ends at zero),
//! with stops. Every manoeuvre's length is chosen so that the speed stays in 0–25 m/s, the
//! longitudinal acceleration within [`LIMITS`], the lateral acceleration v·ω and the yaw rate
//! within theirs, and the jerk (longitudinal and lateral) bounded: the velocity is continuous,
//! and so is the acceleration. The height follows the distance driven (gentle hills). Speed,
//! heading and distance are closed forms per manoeuvre; North/East are the integral of the
//! velocity by Simpson's rule on a fixed 10 ms grid from the start (and a partial step to any
//! other time), so that every time gets the same position whichever epochs asked before it.
//!
//! The rover log (the options of [`sim::SimOptions`]: rate, error models, velocity noise, seed)
//! is the path plus a constant antenna lever arm in the vehicle frame (along-track, cross-track
//! positive to the right) plus the error processes of [`sim::ErrorSource`], added in the local
//! North/East/Up frame at the path's point; its RMC velocity is the antenna's (the vehicle's
//! plus ω × lever arm) plus the white velocity error. The truth is the exact path at its own
//! rate (10 Hz by default), written with RTK-fixed kinds, from 2 s before the rover's first epoch
//! to 2 s after its last; optionally its clock is late by `truth_time_offset_s` (the truth line
//! stamped T holds the path at T − offset) and an outage leaves out its epochs in a window.
//! Both are GGA+RMC with valid checksums from [`sim::write_fix`].

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Uniform};

use crate::geodesy::LocalFrame;
use crate::sim::{self, Fix, SimOptions, Stamp, GPS_FIX, RTK_FIXED};

/// The bounds every drawn path keeps (the tests check them on the path itself).
pub struct Limits {
    pub max_speed_mps: f64,
    /// Largest acceleration when speeding up, m/s².
    pub max_accel_mps2: f64,
    /// Largest deceleration when braking, m/s².
    pub max_brake_mps2: f64,
    /// Largest lateral (centripetal) acceleration v·ω, m/s².
    pub max_lateral_mps2: f64,
    pub max_yaw_rate_rad_s: f64,
    /// Largest rate of change of the longitudinal and of the lateral acceleration, m/s³.
    pub max_jerk_mps3: f64,
}

pub const LIMITS: Limits = Limits {
    max_speed_mps: 25.0,
    max_accel_mps2: 2.0,
    max_brake_mps2: 3.0,
    max_lateral_mps2: 3.0,
    max_yaw_rate_rad_s: 0.5,
    max_jerk_mps3: 1.5,
};

/// Amplitude (m) and wavelength (m of distance driven) of the hills.
const HILL_M: f64 = 8.0;
const HILL_WAVELENGTH_M: f64 = 2000.0;
/// The integration step of North/East, s (rates that divide 100 Hz land on it).
const STEP_S: f64 = 0.01;
/// Truth written before the rover's first and after its last epoch, s.
const TRUTH_MARGIN_S: f64 = 2.0;

#[derive(Clone, Copy, Debug)]
enum Kind {
    /// Constant speed and heading (also standing).
    Hold { v: f64 },
    /// From speed v0 to v1, heading constant.
    Speed { v0: f64, v1: f64 },
    /// A heading change at constant speed v, the yaw rate a raised-cosine bump peaking at
    /// `omega_peak` (signed: positive turns right).
    Turn { v: f64, omega_peak: f64 },
}

#[derive(Clone, Copy, Debug)]
struct Manoeuvre {
    t0_s: f64,
    duration_s: f64,
    heading0_rad: f64,
    distance0_m: f64,
    kind: Kind,
}

/// The vehicle's motion at one time (the reference point the truth describes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    pub speed_mps: f64,
    /// Rate of change of the speed (longitudinal acceleration), m/s².
    pub accel_mps2: f64,
    /// Clockwise from North.
    pub heading_rad: f64,
    pub yaw_rate_rad_s: f64,
    pub distance_m: f64,
    /// Height above the start (in the start's local frame).
    pub up_m: f64,
}

impl Motion {
    pub fn vel_ne_mps(&self) -> [f64; 2] {
        let (s, c) = self.heading_rad.sin_cos();
        [self.speed_mps * c, self.speed_mps * s]
    }
    /// North/East of a point `along_m` ahead and `cross_m` to the right of the reference point.
    pub fn body_to_ne(&self, along_m: f64, cross_m: f64) -> [f64; 2] {
        let (s, c) = self.heading_rad.sin_cos();
        [along_m * c - cross_m * s, along_m * s + cross_m * c]
    }
}

/// A drawn vehicle path, defined for every time from 0 (standing before).
pub struct Path {
    manoeuvres: Vec<Manoeuvre>,
}

impl Path {
    /// A path of at least `duration_s` from `seed` (its own stream of the generator, apart from
    /// the error processes').
    pub fn new(seed: u64, duration_s: f64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(1);
        let u = |rng: &mut ChaCha8Rng, lo: f64, hi: f64| Uniform::new_inclusive(lo, hi).expect("bounds in order").sample(rng);
        let mut b = Builder { manoeuvres: Vec::new(), t_s: 0.0, v: 0.0, heading: u(&mut rng, 0.0, std::f64::consts::TAU), distance: 0.0 };
        b.hold(u(&mut rng, 5.0, 15.0));
        while b.t_s < duration_s + TRUTH_MARGIN_S + 1.0 {
            b.speed_to(u(&mut rng, 10.0, LIMITS.max_speed_mps));
            b.hold(u(&mut rng, 10.0, 60.0));
            if u(&mut rng, 0.0, 1.0) < 0.25 {
                b.speed_to(0.0);
                b.hold(u(&mut rng, 5.0, 30.0));
            } else {
                b.speed_to(u(&mut rng, 5.0, 10.0));
                let sign = if u(&mut rng, 0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
                b.turn(sign * u(&mut rng, 30.0, 120.0).to_radians());
            }
        }
        Path { manoeuvres: b.manoeuvres }
    }

    /// The motion at `t_s` (seconds from the start; standing before it, the last manoeuvre
    /// continued after the end).
    pub fn motion_at(&self, t_s: f64) -> Motion {
        let i = self.manoeuvres.partition_point(|m| m.t0_s <= t_s).saturating_sub(1);
        let m = self.manoeuvres[i];
        let tau = (t_s - m.t0_s).max(0.0);
        let (speed, accel, dpsi, omega, dist) = match m.kind {
            Kind::Hold { v } => (v, 0.0, 0.0, 0.0, v * tau),
            Kind::Speed { v0, v1 } => {
                let x = (tau / m.duration_s).min(1.0);
                let pi = std::f64::consts::PI;
                let dv = v1 - v0;
                let d = if tau <= m.duration_s { v0 * tau + dv * (tau / 2.0 - m.duration_s * (pi * x).sin() / (2.0 * pi)) } else { (v0 + v1) / 2.0 * m.duration_s + v1 * (tau - m.duration_s) };
                (v0 + dv * (1.0 - (pi * x).cos()) / 2.0, dv * pi / (2.0 * m.duration_s) * (pi * x).sin(), 0.0, 0.0, d)
            }
            Kind::Turn { v, omega_peak } => {
                let tp = std::f64::consts::TAU;
                let t = tau.min(m.duration_s);
                let dpsi = omega_peak * (t / 2.0 - m.duration_s * (tp * t / m.duration_s).sin() / (2.0 * tp));
                let omega = if tau <= m.duration_s { omega_peak * (1.0 - (tp * t / m.duration_s).cos()) / 2.0 } else { 0.0 };
                (v, 0.0, dpsi, omega, v * tau)
            }
        };
        let distance_m = m.distance0_m + dist;
        Motion {
            speed_mps: speed,
            accel_mps2: accel,
            heading_rad: m.heading0_rad + dpsi,
            yaw_rate_rad_s: omega,
            distance_m,
            up_m: HILL_M * (std::f64::consts::TAU * distance_m / HILL_WAVELENGTH_M).sin(),
        }
    }

    /// A walker that integrates North/East forward in time.
    pub fn walker(&self) -> Walker<'_> {
        Walker { path: self, k: 0, ne_m: [0.0; 2] }
    }
}

struct Builder {
    manoeuvres: Vec<Manoeuvre>,
    t_s: f64,
    v: f64,
    heading: f64,
    distance: f64,
}

impl Builder {
    fn push(&mut self, duration_s: f64, kind: Kind, end_v: f64, dpsi: f64, dist: f64) {
        self.manoeuvres.push(Manoeuvre { t0_s: self.t_s, duration_s, heading0_rad: self.heading, distance0_m: self.distance, kind });
        self.t_s += duration_s;
        self.v = end_v;
        self.heading += dpsi;
        self.distance += dist;
    }
    fn hold(&mut self, duration_s: f64) {
        self.push(duration_s, Kind::Hold { v: self.v }, self.v, 0.0, self.v * duration_s);
    }
    /// A raised-cosine speed change: peak acceleration π|Δv|/(2T), peak jerk π²|Δv|/(2T²).
    fn speed_to(&mut self, v1: f64) {
        let dv = v1 - self.v;
        if dv == 0.0 {
            return;
        }
        let a_max = if dv > 0.0 { LIMITS.max_accel_mps2 } else { LIMITS.max_brake_mps2 };
        let pi = std::f64::consts::PI;
        let t = (pi * dv.abs() / (2.0 * a_max)).max(pi * (dv.abs() / (2.0 * LIMITS.max_jerk_mps3)).sqrt());
        let v0 = self.v;
        self.push(t, Kind::Speed { v0, v1 }, v1, 0.0, (v0 + v1) / 2.0 * t);
    }
    /// A raised-cosine yaw-rate bump at speed v: ω(τ) = ω_p (1 − cos 2πτ/T)/2, Δψ = ω_p T/2;
    /// lateral acceleration v·ω_p at most, lateral jerk v·ω_p·π/T = π v ω_p²/(2|Δψ|) at most.
    fn turn(&mut self, dpsi: f64) {
        let v = self.v;
        let omega = (LIMITS.max_lateral_mps2 / v)
            .min(LIMITS.max_yaw_rate_rad_s)
            .min((2.0 * dpsi.abs() * LIMITS.max_jerk_mps3 / (std::f64::consts::PI * v)).sqrt());
        let t = 2.0 * dpsi.abs() / omega;
        self.push(t, Kind::Turn { v, omega_peak: omega * dpsi.signum() }, v, dpsi, v * t);
    }
}

/// Integrates North/East of a [`Path`] on the fixed grid, for times that never go back.
pub struct Walker<'a> {
    path: &'a Path,
    /// Grid points passed; `ne_m` is the position at `k · STEP_S`.
    k: u64,
    ne_m: [f64; 2],
}

impl Walker<'_> {
    fn simpson(&self, t0: f64, t1: f64) -> [f64; 2] {
        let [a, m, b] = [t0, (t0 + t1) / 2.0, t1].map(|t| self.path.motion_at(t).vel_ne_mps());
        let h = (t1 - t0) / 6.0;
        [h * (a[0] + 4.0 * m[0] + b[0]), h * (a[1] + 4.0 * m[1] + b[1])]
    }
    /// North/East/Up (m, in the start's local frame) and the motion at `t_s` (never earlier than
    /// the previous call's).
    pub fn at(&mut self, t_s: f64) -> ([f64; 3], Motion) {
        let t_s = t_s.max(0.0);
        while ((self.k + 1) as f64) * STEP_S <= t_s {
            let d = self.simpson(self.k as f64 * STEP_S, (self.k + 1) as f64 * STEP_S);
            self.ne_m = [self.ne_m[0] + d[0], self.ne_m[1] + d[1]];
            self.k += 1;
        }
        let t_k = self.k as f64 * STEP_S;
        let d = if t_s > t_k { self.simpson(t_k, t_s) } else { [0.0; 2] };
        let m = self.path.motion_at(t_s);
        ([self.ne_m[0] + d[0], self.ne_m[1] + d[1], m.up_m], m)
    }
}

/// A window of the truth's time line (seconds from the rover's first epoch) with no truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outage {
    pub start_s: f64,
    pub duration_s: f64,
}

/// Options of a simulated drive: the rover's as for a static log (hours, rate, seed, models,
/// velocity noise, start place and time; the height rate and GST too), and the truth's.
#[derive(Clone, Debug, PartialEq)]
pub struct DriveOptions {
    pub rover: SimOptions,
    pub truth_rate_hz: f64,
    /// The truth's clock is late by this much: its line stamped T holds the path at T − offset.
    pub truth_time_offset_s: f64,
    pub truth_outage: Option<Outage>,
    /// The rover's antenna from the truth's reference point, in the vehicle frame.
    pub lever_arm_along_m: f64,
    /// Positive to the right of the direction of travel.
    pub lever_arm_cross_m: f64,
}

impl Default for DriveOptions {
    fn default() -> Self {
        DriveOptions {
            rover: SimOptions { hours: 1.0, ..SimOptions::default() },
            truth_rate_hz: 10.0,
            truth_time_offset_s: 0.0,
            truth_outage: None,
            lever_arm_along_m: 0.0,
            lever_arm_cross_m: 0.0,
        }
    }
}

/// Checks a drive's options; the message names the bad option.
pub fn validate(o: &DriveOptions) -> Result<(), String> {
    sim::validate(&o.rover)?;
    if !(o.truth_rate_hz.is_finite() && o.truth_rate_hz > 0.0 && o.truth_rate_hz <= 100.0) {
        return Err(format!("truth_rate_hz must be in (0, 100], not {}", o.truth_rate_hz));
    }
    if (o.rover.hours * 3600.0 + 2.0 * TRUTH_MARGIN_S) * o.truth_rate_hz > sim::MAX_EPOCHS {
        return Err(format!("{} h of truth at {} Hz is more than {:e} epochs", o.rover.hours, o.truth_rate_hz, sim::MAX_EPOCHS));
    }
    if !o.truth_time_offset_s.is_finite() || o.truth_time_offset_s.abs() > 60.0 {
        return Err(format!("truth_time_offset_s must be within ±60 s, not {}", o.truth_time_offset_s));
    }
    if let Some(w) = o.truth_outage {
        if !(w.start_s.is_finite() && w.duration_s.is_finite() && w.duration_s > 0.0) {
            return Err("truth_outage wants a finite start and a positive duration".into());
        }
    }
    if !(o.lever_arm_along_m.is_finite() && o.lever_arm_cross_m.is_finite()) || o.lever_arm_along_m.hypot(o.lever_arm_cross_m) > 10.0 {
        return Err("the lever arm must be finite and within 10 m".into());
    }
    Ok(())
}

/// What the rover's fixes hold besides the path, per rover epoch.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Injected {
    /// Seconds from the rover's first epoch.
    pub t_s: Vec<f64>,
    /// The receiver's errors (the error processes) in the local North/East/Up at the path, and
    /// the white velocity errors (the antenna's velocity beside them is the vehicle's + ω × arm).
    pub errors: sim::Truth,
    /// The lever arm's North/East at the epoch (the rover's fix is path + lever arm + error).
    pub lever_north_m: Vec<f64>,
    pub lever_east_m: Vec<f64>,
}

impl Injected {
    /// One row per rover epoch, full precision (Rust's shortest round-trip form).
    pub fn to_csv(&self) -> String {
        use std::fmt::Write as _;
        let e = &self.errors;
        let mut s = String::from("t_s,north_m,east_m,up_m,vel_north_mps,vel_east_mps,lever_north_m,lever_east_m\n");
        for i in 0..self.t_s.len() {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{}",
                self.t_s[i], e.north_m[i], e.east_m[i], e.up_m[i], e.vel_north_mps[i], e.vel_east_mps[i], self.lever_north_m[i], self.lever_east_m[i]
            );
        }
        s
    }
}

/// A simulated drive: the rover's NMEA, the truth's NMEA and what was injected.
pub struct Drive {
    pub log: Vec<u8>,
    pub truth: Vec<u8>,
    pub injected: Injected,
}

/// Simulates the drive of `o` (validated).
pub fn simulate(o: &DriveOptions) -> Drive {
    let r = &o.rover;
    let dt = 1.0 / r.rate_hz;
    let n = (r.hours * 3600.0 * r.rate_hz).round().max(0.0) as usize;
    let duration_s = n.saturating_sub(1) as f64 * dt;
    let path = Path::new(r.seed, duration_s + o.truth_time_offset_s.abs());
    let origin = LocalFrame::new(r.truth);
    let gga_every = r.gga_rate_hz.map_or(1, |g| (r.rate_hz / g).round().max(1.0) as usize);
    let gst_sigma_m = r.gst_scale.map(|k| [r.north, r.east, r.up].map(|m| k * m.sd_m()));
    let t0 = Stamp::of_epoch(r.start_unix_s, 0, dt).unix_s();

    let mut rng = ChaCha8Rng::seed_from_u64(r.seed);
    let mut errors = sim::ErrorSource::new(r, dt, &mut rng);
    let mut walker = path.walker();
    let mut log = Vec::with_capacity(n * 150);
    let mut inj = Injected::default();
    for k in 0..n {
        let stamp = Stamp::of_epoch(r.start_unix_s, k, dt);
        let t = stamp.unix_s() - t0;
        let (neu, m) = walker.at(t);
        let e = errors.next(&mut rng);
        let lever = m.body_to_ne(o.lever_arm_along_m, o.lever_arm_cross_m);
        // The antenna's velocity: the vehicle's plus ω × lever arm.
        let turn = m.body_to_ne(-o.lever_arm_cross_m * m.yaw_rate_rad_s, o.lever_arm_along_m * m.yaw_rate_rad_s);
        let v = m.vel_ne_mps();
        let at = LocalFrame::new(origin.geodetic_at(neu));
        let fix = Fix {
            stamp,
            position: at.geodetic_at([lever[0] + e.neu_m[0], lever[1] + e.neu_m[1], e.neu_m[2]]),
            vel_ne_mps: [v[0] + turn[0] + e.vel_ne_mps[0], v[1] + turn[1] + e.vel_ne_mps[1]],
            quality: GPS_FIX,
            gga: k % gga_every == 0,
            gst_sigma_m,
        };
        sim::write_fix(&mut log, &fix);
        inj.t_s.push(t);
        inj.errors.push(&e);
        inj.lever_north_m.push(lever[0]);
        inj.lever_east_m.push(lever[1]);
    }

    let tdt = 1.0 / o.truth_rate_hz;
    let tn = ((duration_s + 2.0 * TRUTH_MARGIN_S) * o.truth_rate_hz).round() as usize + 1;
    let tstart = r.start_unix_s - TRUTH_MARGIN_S;
    let mut walker = path.walker();
    let mut truth = Vec::with_capacity(tn * 130);
    for k in 0..tn {
        let stamp = Stamp::of_epoch(tstart, k, tdt);
        let t = stamp.unix_s() - t0;
        if o.truth_outage.is_some_and(|w| t >= w.start_s && t < w.start_s + w.duration_s) {
            continue;
        }
        let (neu, m) = walker.at(t - o.truth_time_offset_s);
        let fix = Fix { stamp, position: origin.geodetic_at(neu), vel_ne_mps: m.vel_ne_mps(), quality: RTK_FIXED, gga: true, gst_sigma_m: None };
        sim::write_fix(&mut truth, &fix);
    }
    Drive { log, truth, injected: inj }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walker_gives_the_same_position_whichever_times_came_before() {
        let p = Path::new(3, 600.0);
        let mut a = p.walker();
        let mut b = p.walker();
        for t in [0.0, 1.234, 50.0, 99.99] {
            a.at(t);
        }
        assert_eq!(a.at(123.456).0, b.at(123.456).0);
    }
}
