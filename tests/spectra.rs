//! Spectra, Allan deviation, autocorrelation, the planner and the simulator's models, natively:
//! against scipy.signal.welch and allantools vectors, Parseval, Monte Carlo bounds of analytic
//! spectra, and hand-derived planner values (the checks live in spectra_checks, shared with the
//! wasm tests).

mod spectra_checks;
use spectra_checks as c;

#[test]
fn welch_matches_scipy() {
    c::welch_matches_scipy();
}

#[test]
fn bridged_welch_matches_scipy() {
    c::bridged_welch_matches_scipy();
}

#[test]
fn overlap_fraction_rounds_like_scipy() {
    c::overlap_fraction_rounds_like_scipy();
}

#[test]
fn allan_matches_allantools() {
    c::allan_matches_allantools();
}

#[test]
fn acf_matches_numpy() {
    c::acf_matches_numpy();
}

#[test]
fn psd_integrates_to_the_variance() {
    c::psd_integrates_to_the_variance();
}

#[test]
fn confidence_bands_hold_on_simulated_gm1() {
    c::confidence_bands_hold_on_simulated_gm1(20);
}

#[test]
fn gaps_split_runs() {
    c::gaps_split_runs();
}

#[test]
fn log_bins_bias_is_accounted_for() {
    c::log_bins_bias_is_accounted_for(2000);
}

#[test]
fn allan_matches_analytic_curves() {
    c::allan_matches_analytic_curves();
}

#[test]
fn planner_matches_hand_derivations() {
    c::planner_matches_hand_derivations();
}

#[test]
fn planner_takes_the_larger_sr() {
    c::planner_takes_the_larger_sr();
}

#[test]
fn planner_from_a_record_counts_its_segments() {
    c::planner_from_a_record_counts_its_segments();
}

#[test]
fn beta_planner_agrees_with_monte_carlo() {
    c::beta_planner_agrees_with_monte_carlo(400);
}

#[test]
fn gm2_simulator_matches_eq_10() {
    c::gm2_simulator_matches_eq_10();
}
