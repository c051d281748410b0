//! The model vocabulary: which Gauss–Markov model ([`ModelKind`]), its parameters ([`Gm1`],
//! [`Gm2`]), the error model of one axis ([`AxisModel`], either plus white noise), and the
//! paper's Table 2 ([`TABLE2`]), written once here for the simulator's defaults, the planner's
//! Fig. 1, the log filter's fallback and the page.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// Which Gauss–Markov model: first order (`gm1`, eq. 11) or second order (`gm2`, eq. 9). The
/// code is the spelling of JSON, the CLI and the page.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(into = "&'static str", try_from = "String")]
pub enum ModelKind {
    Gm1,
    Gm2,
}

impl ModelKind {
    pub fn code(self) -> &'static str {
        match self {
            ModelKind::Gm1 => "gm1",
            ModelKind::Gm2 => "gm2",
        }
    }
}

impl From<ModelKind> for &'static str {
    fn from(m: ModelKind) -> Self {
        m.code()
    }
}

impl TryFrom<String> for ModelKind {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        s.parse()
    }
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.code())
    }
}

impl FromStr for ModelKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "gm1" => Ok(ModelKind::Gm1),
            "gm2" => Ok(ModelKind::Gm2),
            _ => Err(format!("model must be gm1 or gm2, not {s:?}")),
        }
    }
}

/// First-order Gauss-Markov parameters of one axis: S(ω) = 2σ²β/(ω² + β²), time constant 1/β.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gm1 {
    pub sigma_m: f64,
    pub beta_per_s: f64,
}

/// Second-order model of eq. 9: G(s) = (a s + b)/(s² + 2ζω_n s + ω_n²) driven by white noise
/// of unit two-sided PSD, so S(ω) = (a²ω² + b²)/(ω⁴ + 2ω_n²(2ζ² − 1)ω² + ω_n⁴) (eq. 10 with
/// the factor 2 Table 1 drops) and variance b²/(4ζω_n³) + a²/(4ζω_n). ζ > 1 (the paper's
/// fits) is two real poles.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gm2 {
    pub a: f64,
    pub b: f64,
    pub zeta: f64,
    pub omega_n_rad_s: f64,
}

impl Gm2 {
    pub fn variance(&self) -> f64 {
        let (z, w) = (self.zeta, self.omega_n_rad_s);
        self.b * self.b / (4.0 * z * w.powi(3)) + self.a * self.a / (4.0 * z * w)
    }
}

/// The error model of one axis: first- or second-order, plus white noise (`white_m`, default
/// 0). In JSON the fields decide: `{sigma_m, beta_per_s}` or `{a, b, zeta, omega_n_rad_s}`;
/// a field of neither, or a mix, is an error naming it (not silently a default).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum AxisModel {
    Gm1 { sigma_m: f64, beta_per_s: f64, white_m: f64 },
    Gm2 { a: f64, b: f64, zeta: f64, omega_n_rad_s: f64, white_m: f64 },
}

impl<'de> Deserialize<'de> for AxisModel {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let m = std::collections::BTreeMap::<String, f64>::deserialize(d)?;
        const GM1: [&str; 3] = ["sigma_m", "beta_per_s", "white_m"];
        const GM2: [&str; 5] = ["a", "b", "zeta", "omega_n_rad_s", "white_m"];
        let get = |k: &str| m.get(k).copied().ok_or_else(|| D::Error::custom(format!("axis model: missing field `{k}`")));
        let white_m = m.get("white_m").copied().unwrap_or(0.0);
        let first_order = m.contains_key("sigma_m") || m.contains_key("beta_per_s");
        let allowed: &[&str] = if first_order { &GM1 } else { &GM2 };
        if let Some(k) = m.keys().find(|k| !allowed.contains(&k.as_str())) {
            return Err(D::Error::custom(format!(
                "axis model: unknown field `{k}` (a first-order model has sigma_m, beta_per_s, white_m; a second-order one a, b, zeta, omega_n_rad_s, white_m)"
            )));
        }
        Ok(if first_order {
            AxisModel::Gm1 { sigma_m: get("sigma_m")?, beta_per_s: get("beta_per_s")?, white_m }
        } else {
            AxisModel::Gm2 { a: get("a")?, b: get("b")?, zeta: get("zeta")?, omega_n_rad_s: get("omega_n_rad_s")?, white_m }
        })
    }
}

impl AxisModel {
    pub fn gm1(sigma_m: f64, beta_per_s: f64) -> Self {
        AxisModel::Gm1 { sigma_m, beta_per_s, white_m: 0.0 }
    }
    pub fn kind(&self) -> ModelKind {
        match self {
            AxisModel::Gm1 { .. } => ModelKind::Gm1,
            AxisModel::Gm2 { .. } => ModelKind::Gm2,
        }
    }
    pub fn white_m(&self) -> f64 {
        match *self {
            AxisModel::Gm1 { white_m, .. } | AxisModel::Gm2 { white_m, .. } => white_m,
        }
    }
    /// Stationary standard deviation of the whole error (correlated part plus white), m.
    pub fn sd_m(&self) -> f64 {
        let correlated = match *self {
            AxisModel::Gm1 { sigma_m, .. } => sigma_m * sigma_m,
            AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, .. } => Gm2 { a, b, zeta, omega_n_rad_s }.variance(),
        };
        (correlated + self.white_m().powi(2)).sqrt()
    }
    /// Checks the parameters; the message says which is wrong.
    pub fn validate(&self) -> Result<(), String> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let w = self.white_m();
        if !(w.is_finite() && w >= 0.0) {
            return Err(format!("white_m must be ≥ 0, not {w}"));
        }
        match *self {
            AxisModel::Gm1 { sigma_m, beta_per_s, .. } => {
                if !(sigma_m.is_finite() && sigma_m >= 0.0 && pos(beta_per_s)) {
                    return Err("sigma_m must be ≥ 0 and beta_per_s > 0".into());
                }
            }
            AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, .. } => {
                if !(a.is_finite() && b.is_finite() && pos(zeta) && pos(omega_n_rad_s)) {
                    return Err("gm2 needs finite a, b and positive zeta, omega_n_rad_s".into());
                }
            }
        }
        Ok(())
    }
}


/// The paper's Table 2: the first-order model of each axis' position error (Kim & Suk 2012),
/// with the velocity noise the project pairs with it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Table2 {
    pub north: Gm1,
    pub east: Gm1,
    pub up: Gm1,
    /// White velocity noise, m/s. Not in the paper's Table 2 (which gives none): the
    /// simulator's default and the log filter's fallback.
    pub vel_sigma_mps: f64,
}

impl Table2 {
    /// North, east, up.
    pub fn axes(&self) -> [Gm1; 3] {
        [self.north, self.east, self.up]
    }
}

pub const TABLE2: Table2 = Table2 {
    north: Gm1 { sigma_m: 4.053, beta_per_s: 0.0023 },
    east: Gm1 { sigma_m: 3.023, beta_per_s: 0.0020 },
    up: Gm1 { sigma_m: 10.93, beta_per_s: 0.0016 },
    vel_sigma_mps: 0.03,
};

impl From<Gm1> for AxisModel {
    fn from(m: Gm1) -> Self {
        AxisModel::gm1(m.sigma_m, m.beta_per_s)
    }
}

/// What a simulation reads of one axis' fit: the selected order and each order's model. Made
/// from a [`crate::fit::SeriesFit`], or read from the object `analyze --json` prints under
/// `fits[axis]` (its other fields are ignored), so that a caller holding only that object (the
/// page) selects through the same [`FitModels::selected_model`].
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
pub struct FitModels {
    pub selected: Option<ModelKind>,
    #[serde(default, deserialize_with = "first_order")]
    pub gm1: Option<AxisModel>,
    #[serde(default, deserialize_with = "second_order")]
    pub gm2: Option<AxisModel>,
}

impl FitModels {
    /// The model of the selected fit, for simulation.
    pub fn selected_model(&self) -> Option<AxisModel> {
        match self.selected? {
            ModelKind::Gm1 => self.gm1,
            ModelKind::Gm2 => self.gm2,
        }
    }
}

/// The parameters of a printed `gm1` fit (its standard errors, forms and statistics ignored).
fn first_order<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<AxisModel>, D::Error> {
    #[derive(Deserialize)]
    struct P {
        sigma_m: f64,
        beta_per_s: f64,
        #[serde(default)]
        white_m: f64,
    }
    let p: Option<P> = Option::deserialize(d)?;
    Ok(p.map(|P { sigma_m, beta_per_s, white_m }| AxisModel::Gm1 { sigma_m, beta_per_s, white_m }))
}

/// The parameters of a printed `gm2` fit (its standard errors, forms and statistics ignored).
fn second_order<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<AxisModel>, D::Error> {
    #[derive(Deserialize)]
    struct P {
        a: f64,
        b: f64,
        zeta: f64,
        omega_n_rad_s: f64,
        #[serde(default)]
        white_m: f64,
    }
    let p: Option<P> = Option::deserialize(d)?;
    Ok(p.map(|P { a, b, zeta, omega_n_rad_s, white_m }| AxisModel::Gm2 { a, b, zeta, omega_n_rad_s, white_m }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_models_are_read_back_from_a_printed_fit() {
        // A fit as `analyze --json` prints it under fits[axis], abridged: the fields a
        // simulation does not read (null standard errors, forms, bins) are ignored.
        let printed = r#"{"selected": "gm2", "warnings": ["w"], "bins": {"omega_rad_s": [0.1, 0.2]},
            "gm1": {"sigma_m": 2.0, "beta_per_s": 0.01, "beta_per_s_se": null, "white_m": 0.1, "discrete": {"psi": 0.99}},
            "gm2": {"a": 1.0, "b": 0.02, "zeta": 1.5, "omega_n_rad_s": 0.03, "white_m": 0.0, "poles_rad_s": null}}"#;
        let f: FitModels = serde_json::from_str(printed).unwrap();
        assert_eq!(f.selected_model(), Some(AxisModel::Gm2 { a: 1.0, b: 0.02, zeta: 1.5, omega_n_rad_s: 0.03, white_m: 0.0 }));
        let f = FitModels { selected: Some(ModelKind::Gm1), ..f };
        assert_eq!(f.selected_model(), Some(AxisModel::Gm1 { sigma_m: 2.0, beta_per_s: 0.01, white_m: 0.1 }));
        for nothing in [r#"{"selected": null, "gm1": null, "gm2": null}"#, r#"{"selected": "gm2", "gm1": {"sigma_m": 1, "beta_per_s": 1}}"#, "{}"] {
            assert_eq!(serde_json::from_str::<FitModels>(nothing).unwrap().selected_model(), None, "{nothing}");
        }
        assert!(serde_json::from_str::<FitModels>(r#"{"selected": "gm1", "gm1": {"sigma_m": 1}}"#).is_err(), "a model without β");
    }

    #[test]
    fn axis_model_json_refuses_unknown_and_mixed_fields() {
        let ok: AxisModel = serde_json::from_str(r#"{"sigma_m": 1, "beta_per_s": 0.01}"#).unwrap();
        assert_eq!(ok, AxisModel::gm1(1.0, 0.01));
        let g2: AxisModel = serde_json::from_str(r#"{"a": 1, "b": 2, "zeta": 3, "omega_n_rad_s": 0.5, "white_m": 0.1}"#).unwrap();
        assert_eq!(g2, AxisModel::Gm2 { a: 1.0, b: 2.0, zeta: 3.0, omega_n_rad_s: 0.5, white_m: 0.1 });
        for bad in [r#"{"sigma_m": 1, "beta_per_s": 0.01, "whitem": 0.3}"#, r#"{"sigma_m": 1, "beta_per_s": 0.01, "zeta": 2}"#, r#"{"sigma_m": 1}"#] {
            let e = serde_json::from_str::<AxisModel>(bad).unwrap_err().to_string();
            assert!(e.contains("axis model"), "{bad}: {e}");
        }
    }


    #[test]
    fn model_kinds_read_and_write_their_codes() {
        for (k, code) in [(ModelKind::Gm1, "gm1"), (ModelKind::Gm2, "gm2")] {
            assert_eq!(serde_json::to_value(k).unwrap(), code);
            assert_eq!(serde_json::from_value::<ModelKind>(code.into()).unwrap(), k);
            assert_eq!(code.parse::<ModelKind>().unwrap(), k);
            assert_eq!(k.to_string(), code);
        }
        assert!("gm3".parse::<ModelKind>().unwrap_err().contains("gm1 or gm2"));
    }
}
