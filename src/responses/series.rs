//! The engine-independent record of one test stage.

use super::ResponseError;

/// Canonical column names of a [`StageSeries`] (SI units, in the name).
pub mod columns {
    /// Simulated time \[s\].
    pub const TIME_S: &str = "time_s";
    /// Normal stress on the head/piston/disc, σ = |F_z|/(πR²) \[Pa\].
    pub const NORMAL_STRESS_PA: &str = "normal_stress_pa";
    /// Shear stress from the head torque, τ = 3|T_z|/(2πR³) \[Pa\].
    pub const SHEAR_STRESS_PA: &str = "shear_stress_pa";
    /// Height of the head/piston/disc underside above the vessel floor \[m\].
    pub const HEAD_Z_M: &str = "head_z_m";
    /// Translational kinetic energy of all particles \[J\].
    pub const KINETIC_ENERGY_J: &str = "kinetic_energy_j";
    /// Head angular velocity about z \[rad/s\].
    pub const HEAD_OMEGA_RAD_S: &str = "head_omega_rad_s";
    /// Number of particles.
    pub const ATOMS: &str = "atoms";
    /// Time step number.
    pub const STEP: &str = "step";
}

/// One stage (e.g. `preshear`, `yield_1`, `compress`, `wallfric_3`) as a
/// set of equally long named columns, one row per sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StageSeries {
    /// Stage name, used in messages.
    pub stage: String,
    names: Vec<String>,
    values: Vec<Vec<f64>>,
}

impl StageSeries {
    /// Build from `(name, values)` pairs; all columns must have the same
    /// length and names must be unique.
    pub fn new(stage: impl Into<String>, columns: Vec<(String, Vec<f64>)>) -> Result<StageSeries, ResponseError> {
        let stage = stage.into();
        let mut s = StageSeries {
            stage: stage.clone(),
            ..Default::default()
        };
        for (name, v) in columns {
            if let Some(first) = s.values.first()
                && first.len() != v.len()
            {
                return Err(ResponseError::LengthMismatch {
                    what: format!("stage `{stage}` column `{name}` vs `{}`", s.names[0]),
                    left: v.len(),
                    right: first.len(),
                });
            }
            if s.names.contains(&name) {
                return Err(ResponseError::InvalidParameter {
                    what: format!("stage `{stage}`"),
                    message: format!("column `{name}` given twice"),
                });
            }
            s.names.push(name);
            s.values.push(v);
        }
        Ok(s)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.values.first().map_or(0, Vec::len)
    }

    /// No samples?
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Column names in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// A column by name; the error lists the available ones.
    pub fn column(&self, name: &str) -> Result<&[f64], ResponseError> {
        match self.names.iter().position(|n| n == name) {
            Some(i) => Ok(&self.values[i]),
            None => Err(ResponseError::MissingColumn {
                stage: self.stage.clone(),
                name: name.to_string(),
                available: if self.names.is_empty() {
                    "(none)".to_string()
                } else {
                    self.names.join(", ")
                },
            }),
        }
    }

    /// The samples with `from_s ≤ time_s ≤ to_s`, all columns (e.g. to drop
    /// a settling transient).
    pub fn time_window(&self, from_s: f64, to_s: f64) -> Result<StageSeries, ResponseError> {
        let t = self.column(columns::TIME_S)?;
        let keep: Vec<bool> = t.iter().map(|&x| x >= from_s && x <= to_s).collect();
        Ok(StageSeries {
            stage: self.stage.clone(),
            names: self.names.clone(),
            values: self
                .values
                .iter()
                .map(|col| col.iter().zip(&keep).filter(|(_, k)| **k).map(|(v, _)| *v).collect())
                .collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_checked_and_listed() {
        let s = StageSeries::new(
            "preshear",
            vec![
                ("time_s".into(), vec![0.0, 1.0, 2.0]),
                ("shear_stress_pa".into(), vec![1.0, 2.0, 3.0]),
            ],
        )
        .unwrap();
        assert_eq!(s.len(), 3);
        let e = s.column("normal_stress_pa").unwrap_err().to_string();
        assert!(e.contains("time_s, shear_stress_pa"), "{e}");
        assert_eq!(
            s.time_window(0.5, 2.0).unwrap().column("shear_stress_pa").unwrap(),
            &[2.0, 3.0]
        );
        assert!(StageSeries::new("x", vec![("a".into(), vec![1.0]), ("b".into(), vec![])]).is_err());
    }
}
