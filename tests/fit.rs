//! Model fits, natively: known parameters recovered within honest standard errors across
//! seeds, simulated NMEA logs identified, untrustworthy fits flagged, sampled spectra against
//! analytic sums (the checks live in fit_checks, shared with the wasm tests).

mod fit_checks;
use fit_checks as c;

#[test]
fn sampled_spectra_are_right() {
    c::sampled_spectra_are_right();
}

#[test]
fn gm1_recovered_with_honest_errors() {
    c::gm1_recovered_with_honest_errors(60);
}

#[test]
fn gm2_recovered_with_honest_errors() {
    c::gm2_recovered_with_honest_errors(40);
}

#[test]
fn simulated_logs_are_identified() {
    c::simulated_logs_are_identified();
}

#[test]
fn untrustworthy_fits_are_flagged() {
    c::untrustworthy_fits_are_flagged();
}

#[test]
fn fit_matches_curve_fit() {
    c::fit_matches_curve_fit();
}

#[test]
fn ml_in_analyze_equals_the_stored_native_output() {
    let a = gpsnoise::analyze::analyze(include_bytes!("data/logs/sim_10hz_rmc_1hz_gga.nmea"), &Default::default());
    c::ml_in_analyze_equals_the_native_build(&serde_json::to_value(a).unwrap());
}
