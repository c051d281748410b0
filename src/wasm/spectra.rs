//! Binding of spectra, Allan deviation and the planner (issue 3): `psd`, `allan`, `plan`.

#[allow(unused_imports)]
use super::{options, set, to_js};
