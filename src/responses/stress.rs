//! Stresses from head force and torque, and the inertial number.

use super::ResponseError;

/// Shear band width in particle diameters used for γ̇ **[decision: docs/ft4-procedures.md
/// says ~10 d]**.
pub const DEFAULT_SHEAR_BAND_DIAMETERS: f64 = 10.0;

/// Inertial numbers below this are quasi-static (docs/ft4-procedures.md).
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
/// \[Pa; T in N·m, R in m\].
pub fn shear_stress_from_torque_pa(torque_nm: f64, radius_m: f64) -> Result<f64, ResponseError> {
    shear_stress_from_torque_with(torque_nm, radius_m, UNIFORM_TORQUE_FACTOR)
}

/// τ = k·|T|/R³ for the convention's factor k: uniform τ (k = 3/(2π),
/// [`UNIFORM_TORQUE_FACTOR`]) or τ growing linearly with radius to its rim
/// value, τ(r) = τ_R·r/R: T = ∫₀ᴿ τ_R (r/R)·r·2πr dr = πτ_R R³/2, so the
/// rim stress is k = 2/π ([`LINEAR_TORQUE_FACTOR`], 4/3 of the uniform
/// value) \[Pa; T in N·m, R in m\].
pub fn shear_stress_from_torque_with(torque_nm: f64, radius_m: f64, factor: f64) -> Result<f64, ResponseError> {
    let r = positive("head radius [m]", radius_m)?;
    Ok(factor * finite("torque [N·m]", torque_nm)?.abs() / r.powi(3))
}

/// k of a uniform τ over the head: 3/(2π).
pub const UNIFORM_TORQUE_FACTOR: f64 = 3.0 / (2.0 * std::f64::consts::PI);
/// k of a τ linear in the radius, read at the rim: 2/π.
pub const LINEAR_TORQUE_FACTOR: f64 = 2.0 / std::f64::consts::PI;

/// Normal stress under a head/piston of radius R carrying axial force F:
/// σ = |F|/(πR²) \[Pa; F in N, R in m\].
pub fn normal_stress_from_force_pa(force_n: f64, radius_m: f64) -> Result<f64, ResponseError> {
    let r = positive("head radius [m]", radius_m)?;
    Ok(finite("force [N]", force_n)?.abs() / (std::f64::consts::PI * r * r))
}

/// Shear band width h = k·d \[m\] (k = [`DEFAULT_SHEAR_BAND_DIAMETERS`] by default).
pub fn shear_band_width_m(diameter_m: f64, band_diameters: f64) -> Result<f64, ResponseError> {
    Ok(positive("particle diameter [m]", diameter_m)? * positive("shear band width [diameters]", band_diameters)?)
}

/// Shear rate from the blade tip speed over a shear band:
/// γ̇ = |ω|·R / h \[1/s; ω in rad/s, R and h in m\].
pub fn shear_rate_from_tip_speed(omega_rad_s: f64, radius_m: f64, band_width_m: f64) -> Result<f64, ResponseError> {
    Ok(
        finite("angular velocity [rad/s]", omega_rad_s)?.abs() * positive("head radius [m]", radius_m)?
            / positive("shear band width [m]", band_width_m)?,
    )
}

/// Inertial number I = γ̇ d / √(σ/ρ) [-; γ̇ in 1/s, d in m, σ in Pa, ρ the
/// particle density in kg/m³]. Quasi-static below
/// [`QUASI_STATIC_INERTIAL_NUMBER`].
pub fn inertial_number(
    shear_rate_per_s: f64,
    diameter_m: f64,
    normal_stress_pa: f64,
    density_kg_m3: f64,
) -> Result<f64, ResponseError> {
    let g = finite("shear rate [1/s]", shear_rate_per_s)?.abs();
    let d = positive("particle diameter [m]", diameter_m)?;
    let s = positive("normal stress [Pa]", normal_stress_pa)?;
    let rho = positive("particle density [kg/m³]", density_kg_m3)?;
    Ok(g * d / (s / rho).sqrt())
}

/// Inertial number of a rotating head: γ̇ = |ω|·R/(k·d) over a shear band
/// of k diameters, then I = γ̇ d/√(σ/ρ) = |ω|·R/(k·√(σ/ρ)) \[-\].
pub fn inertial_number_of_rotation(
    omega_rad_s: f64,
    radius_m: f64,
    diameter_m: f64,
    band_diameters: f64,
    normal_stress_pa: f64,
    density_kg_m3: f64,
) -> Result<f64, ResponseError> {
    let band = shear_band_width_m(diameter_m, band_diameters)?;
    let rate = shear_rate_from_tip_speed(omega_rad_s, radius_m, band)?;
    inertial_number(rate, diameter_m, normal_stress_pa, density_kg_m3)
}

/// Inertial number of a piston loading a bed of height H at speed v: the
/// bulk strain rate ε̇ = |v|/H takes the place of γ̇, I = ε̇ d/√(σ/ρ) \[-\].
pub fn inertial_number_of_compression(
    speed_m_s: f64,
    bed_height_m: f64,
    diameter_m: f64,
    normal_stress_pa: f64,
    density_kg_m3: f64,
) -> Result<f64, ResponseError> {
    let rate = finite("piston speed [m/s]", speed_m_s)?.abs() / positive("bed height [m]", bed_height_m)?;
    inertial_number(rate, diameter_m, normal_stress_pa, density_kg_m3)
}

/// The fastest |dz/dt| over consecutive samples of a height series [m/s]
/// (0 for fewer than two samples).
pub fn max_speed_m_s(time_s: &[f64], z_m: &[f64]) -> f64 {
    time_s
        .windows(2)
        .zip(z_m.windows(2))
        .filter(|(t, _)| t[1] > t[0])
        .map(|(t, z)| ((z[1] - z[0]) / (t[1] - t[0])).abs())
        .fold(0.0, f64::max)
}

/// Apply [`shear_stress_from_torque_with`] with factor k to a torque series.
pub fn shear_stress_series_pa(torque_nm: &[f64], radius_m: f64, factor: f64) -> Result<Vec<f64>, ResponseError> {
    torque_nm
        .iter()
        .map(|&t| shear_stress_from_torque_with(t, radius_m, factor))
        .collect()
}

/// Apply [`normal_stress_from_force_pa`] to a force series.
pub fn normal_stress_series_pa(force_n: &[f64], radius_m: f64) -> Result<Vec<f64>, ResponseError> {
    force_n
        .iter()
        .map(|&f| normal_stress_from_force_pa(f, radius_m))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// T = Σ τ(r)·2πr·r dr over 10 000 midpoint rings of a head of radius R
    /// [N·m] (relative quadrature error ~1e-8 for smooth τ).
    fn ring_torque(tau_pa: impl Fn(f64) -> f64, radius_m: f64) -> f64 {
        let n = 10_000;
        let dr = radius_m / n as f64;
        (0..n)
            .map(|i| {
                let ri = (i as f64 + 0.5) * dr;
                tau_pa(ri) * 2.0 * std::f64::consts::PI * ri * ri * dr
            })
            .sum()
    }

    /// τ from torque against an independent midpoint quadrature of the ring
    /// torques dT = τ·2πr·r dr of a uniform τ = 1234 Pa on R = 12 mm
    /// (10 000 rings: relative quadrature error ~1e-8).
    #[test]
    fn torque_formula_matches_ring_quadrature() {
        let (tau, r) = (1234.0, 0.012);
        let torque = ring_torque(|_| tau, r);
        let back = shear_stress_from_torque_pa(-torque, r).unwrap();
        assert!((back - tau).abs() < 1e-6 * tau, "{back}");
    }

    /// Hand values: F = 3000 Pa·π·(0.012 m)² = 1.3571680 N.
    /// ω = 0.1 rad/s, R = 12 mm → tip speed 1.2 mm/s; d = 200 µm, band 10 d =
    /// 2 mm → γ̇ = 0.6 1/s; √(3000/1540) = 1.395726 m/s → I = 0.6·2e-4/1.395726
    /// = 8.5977e-5.
    #[test]
    fn normal_stress_and_inertial_number_hand_values() {
        assert!((normal_stress_from_force_pa(-1.3571680, 0.012).unwrap() - 3000.0).abs() < 1e-3);
        let band = shear_band_width_m(200e-6, DEFAULT_SHEAR_BAND_DIAMETERS).unwrap();
        assert!((band - 2e-3).abs() < 1e-15);
        let rate = shear_rate_from_tip_speed(-0.1, 0.012, band).unwrap();
        assert!((rate - 0.6).abs() < 1e-12);
        let i = inertial_number(rate, 200e-6, 3000.0, 1540.0).unwrap();
        assert!((i - 8.5977e-5).abs() < 1e-9, "{i}");
        assert!(i < QUASI_STATIC_INERTIAL_NUMBER);
        // Same case in one call; d cancels: I = ωR/(k√(σ/ρ)) = 1.2e-3/(10·1.395726).
        let j = inertial_number_of_rotation(0.1, 0.012, 200e-6, 10.0, 3000.0, 1540.0).unwrap();
        assert!((j - 8.5977e-5).abs() < 1e-9 && (j - 1.2e-3 / (10.0 * 1.395726)).abs() < 1e-9);
        assert!(normal_stress_from_force_pa(1.0, 0.0).is_err());
        assert!(inertial_number(1.0, 1e-4, -5.0, 1540.0).is_err());
        assert!(shear_stress_series_pa(&[0.0, f64::NAN], 0.01, UNIFORM_TORQUE_FACTOR).is_err());
    }

    /// The linear convention against a ring quadrature of τ(r) = τ_R·r/R
    /// (τ_R = 1000 Pa at the rim of R = 12 mm, 10 000 rings): the factor
    /// 2/π returns τ_R, and 4/3 of what the uniform factor reads.
    #[test]
    fn linear_convention_returns_the_rim_stress_of_a_linear_profile() {
        let (tau_rim, r) = (1000.0, 0.012);
        let torque = ring_torque(|ri| tau_rim * ri / r, r);
        let linear = shear_stress_series_pa(&[torque], r, LINEAR_TORQUE_FACTOR).unwrap()[0];
        assert!((linear - tau_rim).abs() < 1e-6 * tau_rim, "{linear}");
        let uniform = shear_stress_from_torque_with(torque, r, UNIFORM_TORQUE_FACTOR).unwrap();
        assert!((linear / uniform - 4.0 / 3.0).abs() < 1e-12);
    }
}
