//! The per-epoch export (`gpsnoise series`, the wasm `LogReader`'s `epochs`, the page's CSV and
//! JSON downloads): one row per fixed epoch, the columns a user takes into their own tools.
//! Columnar, in the order of [`COLUMNS`]; numbers are `NaN` where the epoch lacks them (an empty
//! CSV cell, `null` in JSON).

use std::fmt::Write as _;

use serde::ser::{Serialize, SerializeMap, Serializer};

use crate::calendar;
use crate::epochs::{HeightKind, Log};
use crate::series::Series;

/// One column: text (the UTC time, the height's kind) or numbers.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    Text(Vec<String>),
    Number(Vec<f64>),
}

/// The columns, in order: time, position, errors about the summary's reference, velocities, and
/// the receiver's own quality figures (module `quality`).
pub const COLUMNS: [&str; 21] = [
    "utc",
    "t_s",
    "lat_deg",
    "lon_deg",
    "height_m",
    "height_kind",
    "north_m",
    "east_m",
    "up_m",
    "vel_north_mps",
    "vel_east_mps",
    "vel_up_mps",
    "fix_quality",
    "satellites_used",
    "hdop",
    "vdop",
    "pdop",
    "cn0_mean_dbhz",
    "gst_sigma_north_m",
    "gst_sigma_east_m",
    "gst_sigma_up_m",
];

#[derive(Clone, Debug, PartialEq)]
pub struct EpochTable {
    pub columns: Vec<(&'static str, Column)>,
}

/// The table of a log's fixed epochs; `s` is the log's series (`series::summarize`).
pub fn epoch_table(log: &Log, s: &Series) -> EpochTable {
    // One pass over the epochs fills every column of their own (a pass per column read the
    // epochs from memory fourteen times: a tenth of reading a log in wasm).
    let rows = s.t_s.len();
    let (mut utc, mut height_kind) = (Vec::with_capacity(rows), Vec::with_capacity(rows));
    let mut own: [Vec<f64>; 12] = std::array::from_fn(|_| Vec::with_capacity(rows));
    let opt = |v: Option<u32>| v.map_or(f64::NAN, f64::from);
    for e in log.epochs.iter().filter(|e| e.is_fixed()) {
        let p = e.pos.expect("a fixed epoch").0;
        let q = &e.quality;
        let row = [p.lat_deg, p.lon_deg, e.height_m, opt(q.fix_quality.map(u32::from)), opt(q.sats_used), q.hdop, q.vdop, q.pdop, q.cn0_mean_dbhz, q.gst_sd_m[0], q.gst_sd_m[1], q.gst_sd_m[2]];
        for (c, v) in own.iter_mut().zip(row) {
            c.push(v);
        }
        utc.push(calendar::format_utc(e.t_ms, log.date_known));
        // The kind of the height the up axis uses (docs/reading-nmea.md: one kind per log).
        height_kind.push(match (e.height_m.is_nan(), e.height_kind) {
            (false, Some(HeightKind::Ellipsoidal)) => "ellipsoidal".into(),
            (false, Some(HeightKind::AboveMsl)) => "above_msl".into(),
            _ => String::new(),
        });
    }
    let [lat, lon, height, fix_quality, sats, hdop, vdop, pdop, cn0, gst_n, gst_e, gst_u] = own.map(Column::Number);
    let series = |v: &[f64]| Column::Number(v.to_vec());
    let columns = vec![
        ("utc", Column::Text(utc)),
        ("t_s", series(&s.t_s)),
        ("lat_deg", lat),
        ("lon_deg", lon),
        ("height_m", height),
        ("height_kind", Column::Text(height_kind)),
        ("north_m", series(&s.north_m)),
        ("east_m", series(&s.east_m)),
        ("up_m", series(&s.up_m)),
        ("vel_north_mps", series(&s.vel_north_mps)),
        ("vel_east_mps", series(&s.vel_east_mps)),
        ("vel_up_mps", series(&s.vel_up_mps)),
        ("fix_quality", fix_quality),
        ("satellites_used", sats),
        ("hdop", hdop),
        ("vdop", vdop),
        ("pdop", pdop),
        ("cn0_mean_dbhz", cn0),
        ("gst_sigma_north_m", gst_n),
        ("gst_sigma_east_m", gst_e),
        ("gst_sigma_up_m", gst_u),
    ];
    debug_assert!(columns.iter().map(|c| c.0).eq(COLUMNS));
    EpochTable { columns }
}

impl EpochTable {
    pub fn rows(&self) -> usize {
        match self.columns.first() {
            Some((_, Column::Text(v))) => v.len(),
            Some((_, Column::Number(v))) => v.len(),
            None => 0,
        }
    }

    /// CSV with a header row (the columns' names); numbers in Rust's shortest round-trip form, empty when missing.
    pub fn to_csv(&self) -> String {
        let mut o = String::with_capacity(self.rows() * 200);
        o += &self.columns.iter().map(|c| c.0).collect::<Vec<_>>().join(",");
        o.push('\n');
        for r in 0..self.rows() {
            for (i, (_, c)) in self.columns.iter().enumerate() {
                if i > 0 {
                    o.push(',');
                }
                match c {
                    Column::Text(v) => o += &v[r],
                    Column::Number(v) if v[r].is_nan() => {}
                    Column::Number(v) => {
                        let _ = write!(o, "{}", v[r]);
                    }
                }
            }
            o.push('\n');
        }
        o
    }
}

/// JSON: `{column: [values…]}` in column order (`null` where missing).
impl Serialize for EpochTable {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.columns.len()))?;
        for (name, c) in &self.columns {
            match c {
                Column::Text(v) => m.serialize_entry(name, v)?,
                Column::Number(v) => m.serialize_entry(name, &v.iter().map(|x| (!x.is_nan()).then_some(*x)).collect::<Vec<_>>())?,
            }
        }
        m.end()
    }
}
