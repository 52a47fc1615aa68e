//! The canonical response keys (`docs/cli-and-files.md#response-keys`), with their fixed units.

use serde::{Deserialize, Serialize};

/// One calibration response. The string form is the canonical key used in
/// `responses.json`, `results.csv`, model files and targets files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ResponseKey {
    /// Steady shear stress during pre-shear [kPa].
    PreShearStress,
    /// Slope of the yield locus τ = slope·σ + τ0 [-].
    YieldSlope,
    /// Intercept τ0 of the yield locus [kPa].
    YieldIntercept,
    /// Piston travel / initial bed height at the top stress [%].
    Compressibility,
    /// atan(slope of the wall τ–σ fit) [°].
    WallFrictionAngle,
    /// Conditioned bulk density: mass in the vessel after the split over
    /// the vessel volume [kg/m³].
    BulkDensity,
}

impl ResponseKey {
    /// Every key, in report order.
    pub const ALL: [ResponseKey; 6] = [
        ResponseKey::PreShearStress,
        ResponseKey::YieldSlope,
        ResponseKey::YieldIntercept,
        ResponseKey::Compressibility,
        ResponseKey::WallFrictionAngle,
        ResponseKey::BulkDensity,
    ];

    /// The canonical key, e.g. `pre_shear_stress`.
    pub fn as_str(self) -> &'static str {
        match self {
            ResponseKey::PreShearStress => "pre_shear_stress",
            ResponseKey::YieldSlope => "yield_slope",
            ResponseKey::YieldIntercept => "yield_intercept",
            ResponseKey::Compressibility => "compressibility",
            ResponseKey::WallFrictionAngle => "wall_friction_angle",
            ResponseKey::BulkDensity => "bulk_density",
        }
    }

    /// The fixed reporting unit of the key.
    pub fn unit(self) -> &'static str {
        match self {
            ResponseKey::PreShearStress | ResponseKey::YieldIntercept => "kPa",
            ResponseKey::YieldSlope => "-",
            ResponseKey::Compressibility => "%",
            ResponseKey::WallFrictionAngle => "deg",
            ResponseKey::BulkDensity => "kg/m3",
        }
    }

    /// Is `v` a value an FT4 can measure for this response? Stresses,
    /// slopes and densities are positive, a compressibility lies in
    /// [0, 100) % and a wall friction angle in [0, 90)°; the yield intercept
    /// (a fitted τ0, slightly negative for free-flowing powders) need only be
    /// finite. `Err` says what is accepted.
    pub fn check_measured(self, v: f64) -> Result<(), String> {
        let (ok, accepted) = match self {
            ResponseKey::PreShearStress | ResponseKey::YieldSlope | ResponseKey::BulkDensity => (v > 0.0, "a positive number"),
            ResponseKey::YieldIntercept => (true, "a finite number"),
            ResponseKey::Compressibility => ((0.0..100.0).contains(&v), "in [0, 100) %"),
            ResponseKey::WallFrictionAngle => ((0.0..90.0).contains(&v), "in [0, 90) deg"),
        };
        if v.is_finite() && ok {
            Ok(())
        } else {
            Err(format!("{v} {} must be {accepted}", self.unit()))
        }
    }

    /// Parse a canonical key; `None` for anything else.
    pub fn parse(s: &str) -> Option<ResponseKey> {
        ResponseKey::ALL.into_iter().find(|k| k.as_str() == s)
    }

    /// The accepted keys, comma-separated, for error messages.
    pub fn accepted() -> String {
        ResponseKey::ALL.map(|k| k.as_str()).join(", ")
    }
}

impl std::str::FromStr for ResponseKey {
    type Err = String;

    /// A canonical key, or a message naming the accepted ones.
    fn from_str(s: &str) -> Result<ResponseKey, String> {
        ResponseKey::parse(s.trim()).ok_or_else(|| format!("unknown response `{s}`; accepted: {}", ResponseKey::accepted()))
    }
}

impl std::fmt::Display for ResponseKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_round_trip_through_strings_and_serde() {
        for k in ResponseKey::ALL {
            assert_eq!(ResponseKey::parse(k.as_str()), Some(k));
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.as_str()));
        }
        assert_eq!(ResponseKey::parse("tau0"), None);
    }

    #[test]
    fn measured_values_outside_what_an_ft4_reads_are_refused() {
        assert!(ResponseKey::PreShearStress.check_measured(1.6).is_ok());
        assert!(ResponseKey::PreShearStress.check_measured(-1.6).unwrap_err().contains("-1.6 kPa must be a positive number"));
        assert!(ResponseKey::YieldIntercept.check_measured(-0.01).is_ok());
        assert!(ResponseKey::YieldIntercept.check_measured(f64::NAN).is_err());
        assert!(ResponseKey::Compressibility.check_measured(0.0).is_ok());
        assert!(ResponseKey::Compressibility.check_measured(100.0).is_err());
        assert!(ResponseKey::WallFrictionAngle.check_measured(90.0).is_err());
        assert!(ResponseKey::BulkDensity.check_measured(f64::INFINITY).is_err());
    }
}
