//! Binding of the Kalman filters (issue 5): `kalman`, `paperSim`, `filterLog`.

#[allow(unused_imports)]
use super::{options, set, to_js};
