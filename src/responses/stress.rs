//! Stresses from head force and torque, and the inertial number.

use super::ResponseError;

/// Shear band width in particle diameters used for γ̇ **[decision: spec §5
/// says ~10 d]**.
pub const DEFAULT_SHEAR_BAND_DIAMETERS: f64 = 10.0;

/// Inertial numbers below this are quasi-static (spec §5).
pub const QUASI_STATIC_INERTIAL_NUMBER: f64 = 1e-3;

fn positive(what: &str, v: f64) -> Result<f64, ResponseError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ResponseError::InvalidParameter {
            what: what.to_string(),
            message: format!("must be finite and > 0, got {v}"),
        })
    }
}

fn finite(what: &str, v: f64) -> Result<f64, ResponseError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ResponseError::InvalidParameter {
            what: what.to_string(),
            message: format!("must be finite, got {v}"),
        })
    }
}

/// Mean shear stress on a disc/head of radius R carrying torque T, for a
/// uniform τ: T = ∫₀ᴿ τ·r·2πr dr = 2πτR³/3, so τ = 3|T|/(2πR³)
/// [Pa; T in N·m, R in m].
pub fn shear_stress_from_torque_pa(torque_nm: f64, radius_m: f64) -> Result<f64, ResponseError> {
    let r = positive("head radius [m]", radius_m)?;
    Ok(3.0 * finite("torque [N·m]", torque_nm)?.abs() / (2.0 * std::f64::consts::PI * r.powi(3)))
}

/// Normal stress under a head/piston of radius R carrying axial force F:
/// σ = |F|/(πR²) [Pa; F in N, R in m].
pub fn normal_stress_from_force_pa(force_n: f64, radius_m: f64) -> Result<f64, ResponseError> {
    let r = positive("head radius [m]", radius_m)?;
    Ok(finite("force [N]", force_n)?.abs() / (std::f64::consts::PI * r * r))
}

/// Shear band width h = k·d [m] (k = [`DEFAULT_SHEAR_BAND_DIAMETERS`] by default).
pub fn shear_band_width_m(diameter_m: f64, band_diameters: f64) -> Result<f64, ResponseError> {
    Ok(positive("particle diameter [m]", diameter_m)? * positive("shear band width [diameters]", band_diameters)?)
}

/// Shear rate from the blade tip speed over a shear band:
/// γ̇ = |ω|·R / h [1/s; ω in rad/s, R and h in m].
pub fn shear_rate_from_tip_speed(omega_rad_s: f64, radius_m: f64, band_width_m: f64) -> Result<f64, ResponseError> {
    Ok(finite("angular velocity [rad/s]", omega_rad_s)?.abs() * positive("head radius [m]", radius_m)?
        / positive("shear band width [m]", band_width_m)?)
}

/// Inertial number I = γ̇ d / √(σ/ρ) [-; γ̇ in 1/s, d in m, σ in Pa, ρ the
/// particle density in kg/m³]. Quasi-static below
/// [`QUASI_STATIC_INERTIAL_NUMBER`].
pub fn inertial_number(shear_rate_per_s: f64, diameter_m: f64, normal_stress_pa: f64, density_kg_m3: f64) -> Result<f64, ResponseError> {
    let g = finite("shear rate [1/s]", shear_rate_per_s)?.abs();
    let d = positive("particle diameter [m]", diameter_m)?;
    let s = positive("normal stress [Pa]", normal_stress_pa)?;
    let rho = positive("particle density [kg/m³]", density_kg_m3)?;
    Ok(g * d / (s / rho).sqrt())
}

/// Apply [`shear_stress_from_torque_pa`] to a torque series.
pub fn shear_stress_series_pa(torque_nm: &[f64], radius_m: f64) -> Result<Vec<f64>, ResponseError> {
    torque_nm.iter().map(|&t| shear_stress_from_torque_pa(t, radius_m)).collect()
}

/// Apply [`normal_stress_from_force_pa`] to a force series.
pub fn normal_stress_series_pa(force_n: &[f64], radius_m: f64) -> Result<Vec<f64>, ResponseError> {
    force_n.iter().map(|&f| normal_stress_from_force_pa(f, radius_m)).collect()
}
