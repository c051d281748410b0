//! Numbers in the core's messages (warnings, notes, reasons why a model is not used): a length
//! in the unit its size calls for, a rate per second, a time span, with significant digits
//! chosen by size, by the rules of the page's `www/ui/format.js` (`formatFixed`,
//! `formatSignificant`, `formatLength`, `formatSpeed`, `formatSci`, `formatSpan`), so that a
//! message and the page's tables read alike. Messages only: JSON numbers are never formatted.
//!
//! The page groups thousands in the reader's locale; a message does not ("4512 s").
//! Negative numbers take the minus sign U+2212, as on the page.

/// `x` with `decimals` decimals, fewer for large magnitudes (at most 1 from 10³, none from
/// 10⁵: `formatFixed`); never "−0.0".
pub fn fixed(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    let a = x.abs();
    let d = if a >= 1e5 { 0 } else if a >= 1e3 { decimals.min(1) } else { decimals };
    let s = format!("{x:.d$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_owned(),
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

/// `x` with `digits` significant digits (at most 9 decimals, none from 10⁵ on:
/// `formatSignificant`); trailing zeros kept ("4.80").
pub fn significant(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    let a = x.abs();
    let d = if a == 0.0 { 0 } else { (digits as i32 - 1 - a.log10().floor() as i32).clamp(0, 9) as usize };
    fixed(x, d)
}

/// A length in metres with 3 significant digits in the unit its size calls for
/// (`formatLength`): km from 10 km, m from 1 m, cm from 1 cm, mm below: "12.3 km", "4.31 m",
/// "48.3 cm", "4.80 mm", "0.480 mm".
pub fn length(m: f64) -> String {
    if !m.is_finite() {
        return "—".into();
    }
    let a = m.abs();
    let (k, unit) = if a >= 1e4 { (1e-3, "km") } else if !(a > 0.0) || a >= 1.0 { (1.0, "m") } else if a >= 0.01 { (100.0, "cm") } else { (1000.0, "mm") };
    format!("{} {unit}", significant(m * k, 3))
}

/// A speed in m/s the same way (`formatSpeed`): m/s from 1 m/s, cm/s from 1 cm/s, mm/s below
/// (no km/s).
pub fn speed(mps: f64) -> String {
    if !mps.is_finite() {
        return "—".into();
    }
    let a = mps.abs();
    let (k, unit) = if !(a > 0.0) || a >= 1.0 { (1.0, "m/s") } else if a >= 0.01 { (100.0, "cm/s") } else { (1000.0, "mm/s") };
    format!("{} {unit}", significant(mps * k, 3))
}

/// `x` with `digits` significant digits, plainly between 10⁻³ and 10⁶ (trailing zeros
/// dropped: "0.0123", "4512", "45") and as "1.23 × 10⁻⁴" otherwise (`formatSci`).
pub fn sci(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        let e = a.log10().floor() as i32;
        let s = fixed(x, (digits as i32 - 1 - e).clamp(0, 9) as usize);
        return if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_owned() } else { s };
    }
    let s = format!("{:.*e}", digits.saturating_sub(1), x);
    let (mantissa, exp) = s.split_once('e').expect("an exponent");
    let sup: String = exp
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'][d.to_digit(10).expect("a digit") as usize],
        })
        .collect();
    format!("{} × 10{sup}", mantissa.replace('-', "\u{2212}"))
}

/// A rate (β in /s, a frequency in rad/s, ...) with 3 significant digits and its unit:
/// "0.01 /s", "3.9 × 10⁻⁸ /s" written "3.90 × 10⁻⁸ /s".
pub fn rate(x: f64, unit: &str) -> String {
    format!("{} {unit}", sci(x, 3))
}

/// A span of time in the unit that reads best (`formatSpan`): s below 2 min, min below 2 h,
/// h below 2 days, days beyond: "45 s", "12.3 min", "54.8 h", "3.21 days".
pub fn time(s: f64) -> String {
    if !s.is_finite() {
        return "—".into();
    }
    let a = s.abs();
    if a < 120.0 {
        format!("{} s", sci(s, 3))
    } else if a < 7200.0 {
        format!("{} min", sci(s / 60.0, 3))
    } else if a < 172_800.0 {
        format!("{} h", sci(s / 3600.0, 3))
    } else {
        format!("{} days", sci(s / 86400.0, 3))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Every expected string below is worked out by hand from the rules above (and checked
    // against what www/ui/format.js prints for the same value, thousands grouping aside).

    #[test]
    fn lengths_take_the_unit_their_size_calls_for() {
        assert_eq!(length(4.3149), "4.31 m");
        assert_eq!(length(707.2), "707 m");
        assert_eq!(length(9999.0), "9999 m"); // from 10³ one decimal at most, 4 digits before the point
        assert_eq!(length(12_345.0), "12.3 km");
        assert_eq!(length(0.483), "48.3 cm");
        assert_eq!(length(0.0048), "4.80 mm");
        assert_eq!(length(0.00048), "0.480 mm");
        assert_eq!(length(0.0), "0 m");
        assert_eq!(length(-2.5), "\u{2212}2.50 m");
        assert_eq!(length(f64::NAN), "—");
    }

    #[test]
    fn speeds_rates_and_plain_numbers() {
        assert_eq!(speed(0.0216), "2.16 cm/s");
        assert_eq!(speed(0.00004), "0.0400 mm/s");
        assert_eq!(speed(1.5), "1.50 m/s");
        assert_eq!(rate(0.01, "/s"), "0.01 /s");
        assert_eq!(rate(3.9e-8, "/s"), "3.90 × 10⁻⁸ /s");
        assert_eq!(rate(0.0503, "rad/s"), "0.0503 rad/s");
        assert_eq!(rate(3.14159, "rad/s"), "3.14 rad/s");
        assert_eq!(rate(2.5e7, "m²"), "2.50 × 10⁷ m²");
        assert_eq!(sci(4512.4, 3), "4512");
        assert_eq!(sci(-0.000123456, 3), "\u{2212}1.23 × 10⁻⁴");
        assert_eq!(sci(0.0, 3), "0");
        assert_eq!(significant(-0.0004, 1), "\u{2212}0.0004");
        assert_eq!(fixed(-0.0004, 2), "0.00");
        assert_eq!(fixed(123_456.7, 3), "123457");
    }

    #[test]
    fn times_in_s_min_h_days() {
        assert_eq!(time(45.0), "45 s");
        assert_eq!(time(0.25), "0.25 s");
        assert_eq!(time(119.0), "119 s");
        assert_eq!(time(738.0), "12.3 min");
        assert_eq!(time(86400.0), "24 h");
        assert_eq!(time(197_280.0), "2.28 days");
        assert_eq!(time(1.0e9), "11574 days");
    }
}
