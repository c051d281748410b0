//! WGS-84 geodetic ↔ ECEF ↔ local North/East/Up.
//!
//! Exact transformations (no flat-earth approximation). Angles in degrees at the interface,
//! metres everywhere. Heights are ellipsoidal (above WGS-84), not above the geoid.

/// WGS-84 semi-major axis, m.
pub const A_M: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const F: f64 = 1.0 / 298.257_223_563;
/// First eccentricity squared.
pub const E2: f64 = F * (2.0 - F);
/// Semi-minor axis, m.
pub const B_M: f64 = A_M * (1.0 - F);

/// A geodetic position on WGS-84.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Geodetic {
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub height_m: f64,
}

impl Geodetic {
    /// Refuses a position off the globe: latitude beyond ±90°, longitude beyond ±360°, or a
    /// coordinate that is not a number.
    pub fn validate(&self) -> Result<(), String> {
        let ok = self.lat_deg.abs() <= 90.0 && self.lon_deg.abs() <= 360.0 && self.height_m.is_finite();
        if !ok {
            return Err(format!("reference out of range (latitude within ±90°, longitude within ±360°): {}, {}, {}", self.lat_deg, self.lon_deg, self.height_m));
        }
        Ok(())
    }
}

/// Earth-centred, earth-fixed coordinates, m.
pub type Ecef = [f64; 3];

pub fn to_ecef(g: Geodetic) -> Ecef {
    let (lat, lon) = (g.lat_deg.to_radians(), g.lon_deg.to_radians());
    let (sl, cl) = lat.sin_cos();
    let (so, co) = lon.sin_cos();
    let n = A_M / (1.0 - E2 * sl * sl).sqrt();
    [(n + g.height_m) * cl * co, (n + g.height_m) * cl * so, (n * (1.0 - E2) + g.height_m) * sl]
}

/// ECEF to geodetic by fixed-point iteration on latitude (converges to machine precision in a
/// few steps for any point above a few km below the surface; poles handled).
pub fn from_ecef(x: Ecef) -> Geodetic {
    let p = x[0].hypot(x[1]);
    let lon = x[1].atan2(x[0]);
    if p < 1e-9 {
        let lat = if x[2] >= 0.0 { 90.0 } else { -90.0 };
        return Geodetic { lat_deg: lat, lon_deg: 0.0, height_m: x[2].abs() - B_M };
    }
    // Bowring's start, then iterate lat = atan(z / (p (1 - e² N/(N+h)))).
    let mut lat = (x[2] / (p * (1.0 - E2))).atan();
    let mut h = 0.0;
    for _ in 0..8 {
        let s = lat.sin();
        let n = A_M / (1.0 - E2 * s * s).sqrt();
        h = if lat.cos().abs() > 1e-3 { p / lat.cos() - n } else { x[2] / s - n * (1.0 - E2) };
        let next = (x[2] / (p * (1.0 - E2 * n / (n + h)))).atan();
        let done = (next - lat).abs() < 1e-15;
        lat = next;
        if done {
            break;
        }
    }
    let s = lat.sin();
    let n = A_M / (1.0 - E2 * s * s).sqrt();
    h = if lat.cos().abs() > 1e-3 { p / lat.cos() - n } else { h };
    Geodetic { lat_deg: lat.to_degrees(), lon_deg: lon.to_degrees(), height_m: h }
}

/// The local North/East/Up frame at a reference point.
#[derive(Clone, Copy, Debug)]
pub struct LocalFrame {
    pub origin: Geodetic,
    origin_ecef: Ecef,
    /// Rows: unit north, east, up in ECEF.
    rot: [[f64; 3]; 3],
}

impl LocalFrame {
    pub fn new(origin: Geodetic) -> Self {
        let (sl, cl) = origin.lat_deg.to_radians().sin_cos();
        let (so, co) = origin.lon_deg.to_radians().sin_cos();
        let rot = [[-sl * co, -sl * so, cl], [-so, co, 0.0], [cl * co, cl * so, sl]];
        LocalFrame { origin, origin_ecef: to_ecef(origin), rot }
    }

    /// North, east, up (m) of an ECEF point.
    pub fn neu_of_ecef(&self, x: Ecef) -> [f64; 3] {
        self.neu_of_delta([x[0] - self.origin_ecef[0], x[1] - self.origin_ecef[1], x[2] - self.origin_ecef[2]])
    }

    /// An ECEF difference (a displacement or a velocity) rotated into North, East, Up.
    pub fn neu_of_delta(&self, d: [f64; 3]) -> [f64; 3] {
        let r = &self.rot;
        [
            r[0][0] * d[0] + r[0][1] * d[1] + r[0][2] * d[2],
            r[1][0] * d[0] + r[1][1] * d[1] + r[1][2] * d[2],
            r[2][0] * d[0] + r[2][1] * d[1] + r[2][2] * d[2],
        ]
    }

    pub fn neu(&self, g: Geodetic) -> [f64; 3] {
        self.neu_of_ecef(to_ecef(g))
    }

    /// A North, East, Up difference rotated into ECEF (the inverse of [`Self::neu_of_delta`]).
    pub fn delta_of_neu(&self, neu: [f64; 3]) -> [f64; 3] {
        let r = &self.rot;
        [0, 1, 2].map(|i| r[0][i] * neu[0] + r[1][i] * neu[1] + r[2][i] * neu[2])
    }

    /// The ECEF point at north, east, up (m) from the origin.
    pub fn ecef_at(&self, neu: [f64; 3]) -> Ecef {
        let d = self.delta_of_neu(neu);
        [0, 1, 2].map(|i| self.origin_ecef[i] + d[i])
    }

    /// The geodetic point at north, east, up (m) from the origin.
    pub fn geodetic_at(&self, neu: [f64; 3]) -> Geodetic {
        from_ecef(self.ecef_at(neu))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Independent values: pyproj 3.7 (PROJ), EPSG:4979 -> EPSG:4978, printed with repr().
    // python3 -c "from pyproj import Transformer; t=Transformer.from_crs(4979,4978,always_xy=True); print(t.transform(lon,lat,h))"
    const CASES: [(f64, f64, f64, [f64; 3]); 4] = [
        (0.0, 0.0, 0.0, [6378137.0, 0.0, 0.0]),
        (45.877591500, 170.500124833, 100.0, [-4387164.425567097, 734149.7152539268, 4555857.551551651]),
        (35.2340, 129.0790, 50.0, [-3287827.3540544403, 4048701.6753421347, 3659130.9647651883]),
        (-89.9, -45.0, -30.0, [7897.915921561809, -7897.915921561807, -6356712.567155006]),
    ];

    #[test]
    fn geodetic_to_ecef_matches_proj() {
        for (lat, lon, h, want) in CASES {
            let got = to_ecef(Geodetic { lat_deg: lat, lon_deg: lon, height_m: h });
            for i in 0..3 {
                assert!((got[i] - want[i]).abs() < 1e-6, "{lat} {lon}: {got:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn ecef_round_trip_to_submillimetre() {
        for (lat, lon, h, want) in CASES {
            let g = from_ecef(want);
            assert!((g.lat_deg - lat).abs() < 1e-11, "{g:?}");
            assert!((g.lon_deg - lon).abs() < 1e-11 || lat.abs() > 89.99, "{g:?}");
            assert!((g.height_m - h).abs() < 1e-6, "{g:?}");
        }
        let pole = from_ecef([0.0, 0.0, B_M + 12.0]);
        assert!((pole.lat_deg - 90.0).abs() < 1e-12 && (pole.height_m - 12.0).abs() < 1e-9);
    }

    #[test]
    fn local_frame_axes_and_inverse() {
        let o = Geodetic { lat_deg: 35.234, lon_deg: 129.079, height_m: 50.0 };
        let f = LocalFrame::new(o);
        // Moving 1e-5 degree north: north ≈ M·dφ where M is the meridian radius of curvature.
        let s = o.lat_deg.to_radians().sin();
        let m = A_M * (1.0 - E2) / (1.0 - E2 * s * s).powf(1.5);
        let neu = f.neu(Geodetic { lat_deg: o.lat_deg + 1e-5, ..o });
        assert!((neu[0] - (m + 50.0) * 1e-5_f64.to_radians()).abs() < 1e-6, "{neu:?}");
        assert!(neu[1].abs() < 1e-9);
        // Straight up is up.
        let up = f.neu(Geodetic { height_m: 150.0, ..o });
        assert!((up[2] - 100.0).abs() < 1e-9 && up[0].abs() < 1e-9 && up[1].abs() < 1e-9);
        // Inverse.
        for neu in [[3.0, -4.0, 10.0], [1000.0, 2000.0, -30.0]] {
            let back = f.neu(f.geodetic_at(neu));
            for i in 0..3 {
                assert!((back[i] - neu[i]).abs() < 1e-7);
            }
        }
    }
}
