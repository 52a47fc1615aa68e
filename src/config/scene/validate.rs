//! Scene validation: every value checked, errors name the key and what is
//! accepted. The parameters of [`super::parameters::PARAMETERS`] are
//! checked against their own accepted sets; the rest section by section.

use super::cohesion::CohesionModel;
use super::parameters::PARAMETERS;
use super::procedures::TestKind;
use super::Scene;
use crate::config::ConfigError;

type Checked = Result<(), ConfigError>;

impl Scene {
    /// Check every value; errors name the key and what is accepted.
    pub fn validate(&self) -> Checked {
        self.check_parameters()?;
        self.check_positive()?;
        self.check_size_distribution()?;
        self.check_geometry()?;
        self.check_numerics()?;
        self.check_procedures()?;
        self.check_cohesion()?;
        self.check_rolling()
    }

    /// Rolling resistance runs with the stock models only: the plugin
    /// registers its cohesion models without a rolling model.
    fn check_rolling(&self) -> Checked {
        if self.rolling() && self.cohesion.model.is_plugin() {
            let key = if self.material.rolling_friction > 0.0 { "material.rolling_friction" } else { "wall.rolling_friction" };
            return self.bad(
                key,
                format!(
                    "rolling resistance is available with cohesion `none` and `sjkr2` only; the plugin model `{}` is registered without a rolling model (set {key} = 0)",
                    self.cohesion.model.as_str()
                ),
            );
        }
        Ok(())
    }

    fn bad(&self, key: &str, message: String) -> Checked {
        Err(ConfigError::invalid(&self.source, key, message))
    }

    /// Registry parameters: the value the scene runs with in its accepted
    /// set; a cohesion parameter the model does not use must not be given.
    fn check_parameters(&self) -> Checked {
        let model = self.cohesion.model;
        for p in PARAMETERS {
            if !p.used_by(model) {
                if (p.get)(self).is_some() {
                    return self.bad(
                        p.key,
                        format!("not a parameter of model `{}`; its parameters: [{}]", model.as_str(), model.parameter_names()),
                    );
                }
                continue;
            }
            if let Some(v) = p.value(self).filter(|v| !p.accepts.contains(*v)) {
                return self.bad(p.key, format!("{} must be {}", super::parameters::show(v), p.accepts.describe()));
            }
        }
        Ok(())
    }

    /// Settings outside the parameter table that must be positive.
    fn check_positive(&self) -> Checked {
        let (g, n, s, w) = (&self.geometry, &self.numerics, &self.shear, &self.wallfric);
        let positive = [
            ("geometry.vessel_diameter_m", g.vessel_diameter_m),
            ("geometry.vessel_height_m", g.vessel_height_m),
            ("geometry.head_diameter_m", g.head_diameter_m),
            ("geometry.blade_height_m", g.blade_height_m),
            ("numerics.max_dt_fraction", n.max_dt_fraction),
            ("numerics.skin_fraction", n.skin_fraction),
            ("numerics.steady_tolerance", n.steady_tolerance),
            ("numerics.setpoint_tolerance", n.setpoint_tolerance),
            ("numerics.stage_timeout_s", n.stage_timeout_s),
            ("numerics.terminal_velocity_m_s", n.terminal_velocity_m_s),
            ("numerics.controller_gain_m_s", n.controller_gain_m_s),
            ("numerics.approach_speed_m_s", n.approach_speed_m_s),
            ("numerics.controller_stress_scale_pa", n.controller_stress_scale_pa),
            ("numerics.controller_integral_windows", n.controller_integral_windows),
            ("numerics.overlap_warning_d", n.overlap_warning_d),
            ("shear.peak_drop", s.peak_drop),
            ("shear.softening_sds", s.softening_sds),
            ("shear.height_tolerance", s.height_tolerance),
            ("compress.creep_tolerance", self.compress.creep_tolerance),
            ("compress.contact_fraction", self.compress.contact_fraction),
            ("wallfric.consolidation_pa", w.consolidation_pa),
            ("wallfric.tip_speed_m_s", w.tip_speed_m_s),
        ];
        for (k, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return self.bad(k, format!("{v} must be a positive number"));
            }
        }
        Ok(())
    }

    fn check_size_distribution(&self) -> Checked {
        let m = &self.material;
        if m.size_ratios.is_empty() || m.size_ratios.len() != m.mass_fractions.len() {
            let counts = format!("{} ratios, {} fractions", m.size_ratios.len(), m.mass_fractions.len());
            return self.bad("material.size_ratios", format!("needs one mass fraction per size class ({counts})"));
        }
        if m.size_ratios.iter().any(|r| !(r.is_finite() && *r > 0.0)) {
            return self.bad("material.size_ratios", "every ratio must be positive".into());
        }
        if m.mass_fractions.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
            return self.bad("material.mass_fractions", "every fraction must be positive".into());
        }
        let sum: f64 = m.mass_fractions.iter().sum();
        if (sum - 1.0).abs() > 1e-6 {
            return self.bad("material.mass_fractions", format!("must sum to 1 (sum is {sum})"));
        }
        Ok(())
    }

    fn check_geometry(&self) -> Checked {
        let g = &self.geometry;
        if g.head_diameter_m > g.vessel_diameter_m {
            return self.bad("geometry.head_diameter_m", "must not exceed the vessel diameter".into());
        }
        if g.blades < 2 {
            return self.bad("geometry.blades", "at least 2 blades".into());
        }
        let f = g.blade_inner_radius_fraction;
        if !(f > 0.0 && f < 0.9) {
            return self.bad("geometry.blade_inner_radius_fraction", format!("{f} must be in (0, 0.9): blades must not meet at the axis"));
        }
        Ok(())
    }

    fn check_numerics(&self) -> Checked {
        let n = &self.numerics;
        if n.dt_fraction > n.max_dt_fraction {
            return self.bad(
                "numerics.dt_fraction",
                format!("{} exceeds numerics.max_dt_fraction = {} (its default is the smallest accurate limit ft4cal stability measured, docs/numerics.md#time-step-limits)", n.dt_fraction, n.max_dt_fraction),
            );
        }
        for (kind, &f) in &n.stage_dt_fraction {
            let key = format!("numerics.stage_dt_fraction.{kind}");
            if !super::numerics::STAGE_KINDS.contains(&kind.as_str()) {
                return self.bad(&key, format!("unknown stage kind `{kind}`; accepted: {}", super::numerics::STAGE_KINDS.join(", ")));
            }
            if !(f.is_finite() && f > 0.0) {
                return self.bad(&key, format!("{f} must be a positive number"));
            }
            if f > n.max_dt_fraction {
                return self.bad(&key, format!("{f} exceeds numerics.max_dt_fraction = {}", n.max_dt_fraction));
            }
        }
        if !(n.overfill > 1.0 && n.overfill < 3.0) {
            return self.bad("numerics.overfill", format!("{} must be in (1, 3)", n.overfill));
        }
        if !(n.packing_fraction > 0.3 && n.packing_fraction < 0.74) {
            return self.bad("numerics.packing_fraction", format!("{} must be in (0.3, 0.74)", n.packing_fraction));
        }
        if n.window_steps < 200 || !n.window_steps.is_multiple_of(200) {
            return self.bad("numerics.window_steps", format!("{} must be a multiple of 200 (≥ 200)", n.window_steps));
        }
        if n.max_windows < 3 || n.max_settle_windows < 1 {
            return self.bad("numerics.max_windows", "max_windows ≥ 3 and max_settle_windows ≥ 1".into());
        }
        if !(0.0..=1.0).contains(&n.loading_travel_fraction) {
            return self.bad("numerics.loading_travel_fraction", format!("{} must be in [0, 1] (a fraction of the vessel height)", n.loading_travel_fraction));
        }
        if n.steady_windows < 3 || n.steady_windows > n.max_windows {
            return self.bad("numerics.steady_windows", format!("{} must be in [3, max_windows = {}]", n.steady_windows, n.max_windows));
        }
        let c = &self.compress;
        if c.creep_windows < 2 || c.creep_windows > n.max_windows {
            return self.bad("compress.creep_windows", format!("{} must be in [2, max_windows = {}]", c.creep_windows, n.max_windows));
        }
        if let Err(e) = n.ranks.check() {
            return self.bad("numerics.ranks", e);
        }
        Ok(())
    }

    fn check_procedures(&self) -> Checked {
        if self.tests.is_empty() {
            return self.bad("tests", format!("at least one of: {}", TestKind::names()));
        }
        self.check_shear()?;
        self.check_conditioning()?;
        if self.tests.contains(&TestKind::Compress) {
            let c = &self.compress.steps_pa;
            if c.is_empty() || c.iter().any(|v| !(*v > 0.0)) || c.windows(2).any(|w| w[1] <= w[0]) {
                return self.bad("compress.steps_pa", "positive stresses in increasing order".into());
            }
        }
        if self.tests.contains(&TestKind::Wallfric) {
            let w = &self.wallfric;
            if w.steps_pa.len() < 2
                || w.steps_pa.iter().any(|v| !(*v > 0.0 && *v <= w.consolidation_pa))
                || w.steps_pa.windows(2).any(|p| p[1] >= p[0])
            {
                return self.bad("wallfric.steps_pa", "at least two positive stresses, decreasing, not above consolidation_pa".into());
            }
        }
        Ok(())
    }

    fn check_shear(&self) -> Checked {
        let (s, n) = (&self.shear, &self.numerics);
        if self.tests.contains(&TestKind::Shear) {
            if s.yield_pa.len() < 2 {
                return self.bad("shear.yield_pa", "at least two yield normal stresses (a locus needs two points)".into());
            }
            if s.yield_pa.iter().any(|v| !(*v > 0.0 && *v < s.pre_shear_pa)) {
                return self.bad("shear.yield_pa", format!("every σ_k must be in (0, pre_shear_pa = {})", s.pre_shear_pa));
            }
            if !(s.pre_shear_min_travel_d >= 0.0 && s.pre_shear_min_travel_d.is_finite()) {
                return self.bad("shear.pre_shear_min_travel_d", format!("{} must be ≥ 0 (particle diameters)", s.pre_shear_min_travel_d));
            }
            if !(s.pre_shear_read_travel_d >= 0.0 && s.pre_shear_read_travel_d <= s.pre_shear_min_travel_d) {
                return self.bad(
                    "shear.pre_shear_read_travel_d",
                    format!(
                        "{} must be in [0, pre_shear_min_travel_d = {}] particle diameters: the reading covers travel the pre-shear is sure to have made (0: read over the steady windows)",
                        s.pre_shear_read_travel_d, s.pre_shear_min_travel_d
                    ),
                );
            }
            if let Some(m) = s.min_yield_points.filter(|m| !(2..=s.yield_pa.len()).contains(m)) {
                return self.bad("shear.min_yield_points", format!("{m} must be in [2, {}] (the number of yield_pa)", s.yield_pa.len()));
            }
        }
        if !(s.peak_drop > 0.0 && s.peak_drop < 0.5) {
            return self.bad("shear.peak_drop", format!("{} must be in (0, 0.5)", s.peak_drop));
        }
        if !(s.plateau_rise >= 0.0 && s.plateau_rise < 0.5) {
            return self.bad("shear.plateau_rise", format!("{} must be in [0, 0.5)", s.plateau_rise));
        }
        if s.plateau_windows < 2 || s.plateau_windows + s.yield_ramp_windows >= 2 * n.max_windows {
            return self.bad(
                "shear.plateau_windows",
                format!(
                    "{} must be ≥ 2 and leave room in the yield deck's {} windows after the {} ramp windows",
                    s.plateau_windows,
                    2 * n.max_windows,
                    s.yield_ramp_windows
                ),
            );
        }
        Ok(())
    }

    fn check_conditioning(&self) -> Checked {
        let c = &self.conditioning;
        let fractions = [
            ("conditioning.blade_diameter_fraction", c.blade_diameter_fraction, 0.5, 0.99),
            ("conditioning.blade_height_fraction", c.blade_height_fraction, 0.02, 0.5),
            ("conditioning.hub_fraction", c.hub_fraction, 0.02, 0.5),
            ("conditioning.bottom_clearance_fraction", c.bottom_clearance_fraction, 0.0, 0.5),
            ("conditioning.helix_angle_deg", c.helix_angle_deg, 0.5, 45.0),
            ("conditioning.blade_tip_angle_deg", c.blade_tip_angle_deg, 10.0, 80.0),
        ];
        for (k, v, lo, hi) in fractions {
            if !(v >= lo && v <= hi) {
                return self.bad(k, format!("{v} must be in [{lo}, {hi}]"));
            }
        }
        Ok(())
    }

    /// Every required cohesion parameter present; the relations between them.
    fn check_cohesion(&self) -> Checked {
        let values = self.cohesion_values().map_err(|m| ConfigError::invalid(&self.source, "cohesion", m))?;
        let value = |name: &str| values.iter().find(|(p, _)| p.name == name).map(|(_, v)| *v);
        let model = self.cohesion.model;
        if !self.cohesion.during_fill && !matches!(model, CohesionModel::None | CohesionModel::Sjkr2 | CohesionModel::Sjkr3) {
            return self.bad(
                "cohesion.during_fill",
                format!("false is accepted for sjkr2 and sjkr3 only: `{}` keeps contact history that a cohesionless fill cannot restart into", model.as_str()),
            );
        }
        if self.cohesion.tangential_reduce && model == CohesionModel::None {
            return self.bad("cohesion.tangential_reduce", "needs a cohesion model (model = \"none\" has no cohesion force)".into());
        }
        match model {
            CohesionModel::Hvdw => {
                if let (Some(dmax), Some(dmin)) = (value("maximum_distance_m"), value("minimum_distance_m"))
                    && dmin >= dmax
                {
                    return self.bad("cohesion.minimum_distance_m", format!("D_min = {dmin} must be below D_max = {dmax}"));
                }
            }
            CohesionModel::Hsf => {
                if let (Some(bi), Some(bm)) = (value("bond_number"), value("max_bond_number"))
                    && bm < bi
                {
                    return self.bad("cohesion.max_bond_number", format!("Bo_max = {bm} must not be below Bo_i = {bi}"));
                }
            }
            _ => {}
        }
        Ok(())
    }
}
