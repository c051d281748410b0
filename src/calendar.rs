//! Calendar arithmetic, proleptic Gregorian, in UTC without leap seconds (as NMEA writes it):
//! days since 1970-01-01 from a civil date and back, month lengths, and ISO 8601 text of a time
//! on a log's time line. Used by the sentence parser (RMC and ZDA dates), the time line, the
//! summary and the simulator.

/// Days since 1970-01-01.
pub type Days = i32;

/// Milliseconds in a day.
pub const DAY_MS: i64 = 86_400_000;

/// Days from a civil date (Howard Hinnant's algorithm); the date is not checked (see
/// [`days_in_month`]).
pub fn days_from_civil(y: i32, m: u32, d: u32) -> Days {
    let y = if m <= 2 { y - 1 } else { y };
    let era = (if y >= 0 { y } else { y - 399 }) / 400;
    let yoe = (y - era * 400) as u32;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe as i32 - 719_468
}

/// Civil date (year, month, day) from days since 1970-01-01.
pub fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = (if z >= 0 { z } else { z - 146_096 }) / 146_097;
    let doe = (z - era * 146_097) as u64;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe as i64 + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = (if mp < 10 { mp + 3 } else { mp - 9 }) as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}

/// The number of days of month `m` (1–12) of year `y`; None for a month that does not exist.
pub fn days_in_month(y: i32, m: u32) -> Option<u32> {
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    Some(match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => return None,
    })
}

/// Formats milliseconds on a log's time line as ISO 8601 UTC: the date and time when the log
/// has a date, else the time of day only. Digits are written directly (the `utc` column formats
/// every epoch, and `format!` per field was a tenth of reading a log in wasm).
pub fn format_utc(ms_total: i64, date_known: bool) -> String {
    let days = ms_total.div_euclid(DAY_MS);
    let ms = ms_total.rem_euclid(DAY_MS) as u32;
    let mut out = String::with_capacity(24);
    if date_known {
        let (y, mo, d) = civil_from_days(days);
        match u32::try_from(y) {
            Ok(y) if y <= 9999 => digits(&mut out, y, 4),
            _ => out += &format!("{y:04}"),
        }
        out.push('-');
        digits(&mut out, mo, 2);
        out.push('-');
        digits(&mut out, d, 2);
        out.push('T');
    }
    for (v, width, after) in [(ms / 3_600_000, 2, ':'), (ms / 60_000 % 60, 2, ':'), (ms / 1000 % 60, 2, '.'), (ms % 1000, 3, 'Z')] {
        digits(&mut out, v, width);
        out.push(after);
    }
    out
}

/// Appends `v` (below 10^`width`) in `width` decimal digits, zero-padded.
fn digits(out: &mut String, v: u32, width: u32) {
    for p in (0..width).rev() {
        out.push(char::from(b'0' + (v / 10u32.pow(p) % 10) as u8));
    }
}

/// `YYYY-MM-DD[THH:MM:SS]` (UTC, optional trailing `Z`; the seconds may have a fraction) to
/// (year, seconds since 1970). The date must exist and the time of day be in range (hours under
/// 24, minutes under 60, 0 ≤ seconds < 60: no leap second, nothing rolls over into the next day);
/// the error says what is wanted.
pub fn parse_utc(v: &str) -> Result<(i32, f64), &'static str> {
    let s = v.trim_end_matches('Z');
    let (date, time) = s.split_once('T').unwrap_or((s, "00:00:00"));
    civil_seconds(date.split('-'), time)
}

/// The date's fields (year, month, day) and the time `HH:MM:SS` to (year, seconds since 1970),
/// checked as [`parse_utc`] says; without allocating (an RTKLIB `.pos` truth has a time per line).
pub fn civil_seconds<'a>(mut date: impl Iterator<Item = &'a str>, time: &str) -> Result<(i32, f64), &'static str> {
    const FORM: &str = "YYYY-MM-DDTHH:MM:SS";
    let mut t = time.split(':');
    let (Some(y), Some(mo), Some(day), None) = (date.next(), date.next(), date.next(), date.next()) else { return Err(FORM) };
    let (Some(h), Some(mi), Some(sec), None) = (t.next(), t.next(), t.next(), t.next()) else { return Err(FORM) };
    let [y, mo, day] = [y, mo, day].map(|x| x.parse::<u16>().map_err(|_| FORM));
    let (y, mo, day) = (i32::from(y?), u32::from(mo?), u32::from(day?));
    let (h, mi): (u32, u32) = (h.parse().map_err(|_| FORM)?, mi.parse().map_err(|_| FORM)?);
    let sec: f64 = sec.parse().map_err(|_| FORM)?;
    if !days_in_month(y, mo).is_some_and(|n| (1..=n).contains(&day)) {
        return Err("a date that exists (month 1–12, day within the month)");
    }
    if !(h < 24 && mi < 60 && (0.0..60.0).contains(&sec)) {
        return Err("a time of day with hours 0–23, minutes 0–59 and seconds 0 to under 60");
    }
    let days = days_from_civil(y, mo, day) as f64;
    Ok((y, days * 86400.0 + f64::from(h) * 3600.0 + f64::from(mi) * 60.0 + sec))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates_round_trip() {
        for z in [-719_468i64, -1, 0, 1, 3652, 10_957, 19_000, 2_932_896] {
            let (y, m, d) = civil_from_days(z);
            assert_eq!(days_from_civil(y as i32, m, d) as i64, z);
        }
        assert_eq!(days_from_civil(1970, 1, 1), 0);
        assert_eq!(days_from_civil(2000, 3, 1), 11_017);
    }

    #[test]
    fn month_lengths_and_leap_years() {
        assert_eq!([2023, 2024, 1900, 2000].map(|y| days_in_month(y, 2)), [Some(28), Some(29), Some(28), Some(29)]);
        assert_eq!((1..=12).map(|m| days_in_month(2023, m).unwrap()).sum::<u32>(), 365);
        assert_eq!((days_in_month(2023, 0), days_in_month(2023, 13)), (None, None));
        // The last day of every month of a leap year is the day before the next month's first.
        for m in 1..12 {
            assert_eq!(days_from_civil(2024, m, days_in_month(2024, m).unwrap()) + 1, days_from_civil(2024, m + 1, 1));
        }
    }

    #[test]
    fn utc_formatting() {
        let t = days_from_civil(2017, 5, 25) as i64 * DAY_MS + (6 * 3600 + 22 * 60 + 15) * 1000 + 90;
        assert_eq!(format_utc(t, true), "2017-05-25T06:22:15.090Z");
        assert_eq!(format_utc(86_405_000, false), "00:00:05.000Z");
        // Against std's formatting of the fields, from year -2000 to 12000 (outside 0–9999 too).
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let t = (x % (14_000 * 365 * DAY_MS as u64)) as i64 - 3_970 * 365 * DAY_MS;
            let (y, mo, d) = civil_from_days(t.div_euclid(DAY_MS));
            let ms = t.rem_euclid(DAY_MS);
            let time = format!("{:02}:{:02}:{:02}.{:03}Z", ms / 3_600_000, ms / 60_000 % 60, ms / 1000 % 60, ms % 1000);
            assert_eq!(format_utc(t, true), format!("{y:04}-{mo:02}-{d:02}T{time}"), "{t}");
            assert_eq!(format_utc(t, false), time, "{t}");
        }
    }

    #[test]
    fn utc_parsing() {
        let want = days_from_civil(2017, 5, 25) as f64 * 86400.0 + 6.0 * 3600.0 + 22.0 * 60.0 + 15.5;
        assert_eq!(parse_utc("2017-05-25T06:22:15.5Z"), Ok((2017, want)));
        assert_eq!(parse_utc("2017-05-25"), Ok((2017, days_from_civil(2017, 5, 25) as f64 * 86400.0)));
        assert!(parse_utc("2017-02-29T00:00:00").unwrap_err().contains("date"));
        assert!(parse_utc("2017-05-25T24:00:00").unwrap_err().contains("time of day"));
        assert!(parse_utc("12.5").is_err() && parse_utc("2017-05").is_err());
    }
}
