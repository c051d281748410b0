//! The track of a log beside its truth, in one local frame (the page's track canvas, issue 12):
//! the log's matched fixes and the truth's path as North/East metres from an origin (the
//! summary's reference against the truth), and each fix's horizontal error against the truth.

use super::{Aligned, Truth};
use crate::geodesy::{Geodetic, LocalFrame};

/// Rows of `north_m`, `east_m`, `horizontal_error_m`: the aligned log's fixed epochs (the rows
/// of its series and of `gpsnoise series --truth`); rows of `truth_*`: the truth's epochs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Track {
    pub north_m: Vec<f64>,
    pub east_m: Vec<f64>,
    /// √(north² + east²) of the error against the truth (after the offsets' removal unless kept).
    pub horizontal_error_m: Vec<f64>,
    pub truth_north_m: Vec<f64>,
    pub truth_east_m: Vec<f64>,
}

/// The track of `a` (an alignment against `truth`) in the local frame at `origin`. A fix
/// without a height is placed at the origin's height (its North/East move by less than a
/// millimetre per 100 m of height within a few km).
pub fn track(a: &Aligned, truth: &Truth, origin: Geodetic) -> Track {
    let frame = LocalFrame::new(origin);
    let mut t = Track::default();
    for e in a.log.epochs.iter().filter(|e| e.is_fixed()) {
        let Some((p, _)) = e.pos else { continue };
        let height_m = if e.height_m.is_finite() { e.height_m } else { origin.height_m };
        let [n, east, _] = frame.neu(Geodetic { lat_deg: p.lat_deg, lon_deg: p.lon_deg, height_m });
        t.north_m.push(n);
        t.east_m.push(east);
    }
    t.horizontal_error_m = a.series.north_m.iter().zip(&a.series.east_m).map(|(n, e)| n.hypot(*e)).collect();
    for e in &truth.epochs {
        let [n, east, _] = frame.neu_of_ecef(e.ecef);
        t.truth_north_m.push(n);
        t.truth_east_m.push(east);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::truth::{align, read, TruthOptions};

    /// A truth and a log written as CSV/NMEA text at points placed by hand on a 100 m square
    /// (degrees worked out from the WGS-84 radii at 45° N), the log 3 m east of the truth.
    #[test]
    fn track_is_in_metres_from_the_origin() {
        // At 45° N: 1° of latitude = 111 131.745 m, 1° of longitude = 78 846.835 m (WGS-84).
        let (dlat, dlon) = (100.0 / 111_131.745, 100.0 / 78_846.835);
        let corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let mut csv = String::from("t_utc,lat_deg,lon_deg,height_m\n");
        let mut nmea = String::new();
        for (i, (n, e)) in corners.iter().enumerate() {
            let (lat, lon) = (45.0 + n * dlat, 7.0 + e * dlon);
            csv += &format!("2020-01-01T00:00:0{i}Z,{lat:.10},{lon:.10},100\n");
            let lon_log = lon + 3.0 / 78_846.835;
            let body = format!("GPGGA,00000{i}.00,{:02}{:011.8},N,{:03}{:011.8},E,4,12,0.8,100.0,M,0.0,M,,", 45, (lat - 45.0) * 60.0, 7, (lon_log - 7.0) * 60.0);
            let ck = body.bytes().fold(0u8, |a, b| a ^ b);
            nmea += &format!("${body}*{ck:02X}\n");
            let rmc = format!("GPRMC,00000{i}.00,A,{:02}{:011.8},N,{:03}{:011.8},E,0.0,0.0,010120,,,R", 45, (lat - 45.0) * 60.0, 7, (lon_log - 7.0) * 60.0);
            let ck = rmc.bytes().fold(0u8, |a, b| a ^ b);
            nmea += &format!("${rmc}*{ck:02X}\n");
        }
        let truth = read(csv.as_bytes(), TruthOptions::default());
        let log = crate::epochs::read(nmea.as_bytes(), Default::default());
        let o = TruthOptions { keep_offsets: true, ..TruthOptions::default() };
        let a = align(&log, &truth, "t.csv", &o);
        let t = track(&a, &truth, Geodetic { lat_deg: 45.0, lon_deg: 7.0, height_m: 100.0 });
        assert_eq!(t.truth_north_m.len(), 4);
        for (i, (n, e)) in corners.iter().enumerate() {
            assert!((t.truth_north_m[i] - 100.0 * n).abs() < 0.02, "truth north {i}: {}", t.truth_north_m[i]);
            assert!((t.truth_east_m[i] - 100.0 * e).abs() < 0.02, "truth east {i}: {}", t.truth_east_m[i]);
        }
        assert_eq!(t.north_m.len(), t.horizontal_error_m.len());
        assert!(!t.north_m.is_empty());
        for (i, h) in t.horizontal_error_m.iter().enumerate() {
            assert!((h - 3.0).abs() < 0.02, "horizontal error {i}: {h}");
        }
    }
}
