//! Mohr-circle analysis of a yield locus (docs/ft4-procedures.md, "Beyond the study").
//!
//! Notation: yield locus τ = μσ + c with μ = tan φ (φ the angle of
//! linearised internal friction, c = τ0 the cohesion); a Mohr circle has
//! centre p on the σ axis and radius r. A circle is tangent to the locus
//! when the distance from (p, 0) to the line equals r:
//! r = (μp + c)/√(1 + μ²) = p sin φ + c cos φ, touching it at
//! σ_t = p − r sin φ, τ_t = r cos φ.
//!
//! * **UYS** (unconfined yield strength σ_c): the circle through the origin
//!   (r = p) tangent to the locus: p = c cos φ/(1 − sin φ), so
//!   σ_c = 2c cos φ/(1 − sin φ).
//! * **MPS** (major principal stress σ_1 of consolidation): the circle
//!   through the pre-shear point (σ_pre, τ_pre) tangent to the locus
//!   (Schulze's construction). Substituting r into
//!   (σ_pre − p)² + τ_pre² = r² gives
//!   p² cos²φ − 2p(σ_pre + c sin φ cos φ) + σ_pre² + τ_pre² − c² cos²φ = 0.
//!   Of its two roots we take the circle whose tangent point lies on the
//!   measured part of the locus, σ_t ≤ σ_pre (the locus ends at the
//!   pre-shear point); σ_1 = p + r. A pre-shear point above the locus has
//!   no such circle: that is an error, and
//!   [`mohr_analysis_on_locus`] offers the fallback of a circle tangent to
//!   the locus at σ = σ_pre (i.e. treating the pre-shear point as lying on
//!   the locus).
//! * ffc = σ_1/σ_c; effective angle of internal friction φ_e = asin(r/p) of
//!   the consolidation circle (the line through the origin tangent to it).

use super::ResponseError;
use super::locus::YieldLocus;

/// A Mohr circle \[Pa\].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MohrCircle {
    pub center_pa: f64,
    pub radius_pa: f64,
}

impl MohrCircle {
    /// Major principal stress p + r \[Pa\].
    pub fn major_pa(&self) -> f64 {
        self.center_pa + self.radius_pa
    }
    /// Minor principal stress p − r \[Pa\].
    pub fn minor_pa(&self) -> f64 {
        self.center_pa - self.radius_pa
    }
}

/// How the consolidation circle was constructed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum MohrConstruction {
    /// Through the pre-shear point, tangent to the locus (Schulze).
    ThroughPreShearPoint,
    /// Tangent to the locus at σ = σ_pre (pre-shear τ ignored).
    TangentAtPreShearStress,
}

/// The standard shear-cell quantities.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MohrAnalysis {
    /// Major principal stress σ_1 \[Pa\].
    pub mps_pa: f64,
    /// Unconfined yield strength σ_c \[Pa\].
    pub uys_pa: f64,
    /// σ_1/σ_c; `None` when σ_c = 0 (cohesionless).
    pub ffc: Option<f64>,
    /// φ = atan(slope) \[deg\].
    pub internal_friction_angle_deg: f64,
    /// φ_e = asin(r/p) of the consolidation circle \[deg\].
    pub effective_friction_angle_deg: f64,
    /// c = τ0 \[Pa\].
    pub cohesion_pa: f64,
    pub consolidation_circle: MohrCircle,
    pub uys_circle: MohrCircle,
    pub construction: MohrConstruction,
}

impl MohrAnalysis {
    /// [`mohr_analysis`] from a fitted locus.
    pub fn from_locus(locus: &YieldLocus, sigma_pre_pa: f64, tau_pre_pa: f64) -> Result<MohrAnalysis, ResponseError> {
        mohr_analysis(locus.slope(), locus.intercept_pa(), sigma_pre_pa, tau_pre_pa)
    }
}

fn check_locus(slope: f64, intercept_pa: f64) -> Result<(f64, f64), ResponseError> {
    if !(slope.is_finite() && slope >= 0.0) {
        return Err(ResponseError::NoMohrCircle {
            reason: format!("the yield-locus slope must be finite and ≥ 0, got {slope}"),
        });
    }
    if !(intercept_pa.is_finite() && intercept_pa >= 0.0) {
        return Err(ResponseError::NoMohrCircle {
            reason: format!("the yield-locus intercept τ0 must be ≥ 0 Pa (cohesion), got {intercept_pa} Pa"),
        });
    }
    let phi = slope.atan();
    Ok((phi.sin(), phi.cos()))
}

fn uys_circle(sin: f64, cos: f64, c: f64) -> MohrCircle {
    let p = c * cos / (1.0 - sin);
    MohrCircle {
        center_pa: p,
        radius_pa: p,
    }
}

fn finish(slope: f64, c: f64, circle: MohrCircle, uys: MohrCircle, construction: MohrConstruction) -> MohrAnalysis {
    let uys_pa = uys.major_pa();
    let mps_pa = circle.major_pa();
    MohrAnalysis {
        mps_pa,
        uys_pa,
        ffc: (uys_pa > 0.0).then(|| mps_pa / uys_pa),
        internal_friction_angle_deg: slope.atan().to_degrees(),
        effective_friction_angle_deg: (circle.radius_pa / circle.center_pa)
            .clamp(-1.0, 1.0)
            .asin()
            .to_degrees(),
        cohesion_pa: c,
        consolidation_circle: circle,
        uys_circle: uys,
        construction,
    }
}

/// Mohr analysis with the consolidation circle through the pre-shear point
/// (σ_pre, τ_pre) \[Pa\] tangent to the locus τ = slope·σ + τ0 \[Pa\]; see the
/// module doc for the construction.
pub fn mohr_analysis(
    slope: f64,
    intercept_pa: f64,
    sigma_pre_pa: f64,
    tau_pre_pa: f64,
) -> Result<MohrAnalysis, ResponseError> {
    let (sin, cos) = check_locus(slope, intercept_pa)?;
    let c = intercept_pa;
    if !(sigma_pre_pa.is_finite() && sigma_pre_pa > 0.0 && tau_pre_pa.is_finite() && tau_pre_pa >= 0.0) {
        return Err(ResponseError::NoMohrCircle {
            reason: format!("the pre-shear point must have σ > 0 and τ ≥ 0, got ({sigma_pre_pa}, {tau_pre_pa}) Pa"),
        });
    }
    let a = cos * cos;
    let b = sigma_pre_pa + c * sin * cos;
    let k = sigma_pre_pa.powi(2) + tau_pre_pa.powi(2) - c * c * cos * cos;
    let mut disc = b * b - a * k;
    if disc < 0.0 && disc > -1e-12 * b * b {
        disc = 0.0; // pre-shear point on the locus up to rounding
    }
    if disc < 0.0 {
        let on_locus = slope * sigma_pre_pa + c;
        return Err(ResponseError::NoMohrCircle {
            reason: format!(
                "the pre-shear point ({sigma_pre_pa:.4e}, {tau_pre_pa:.4e}) Pa lies above the yield locus (τ there is {on_locus:.4e} Pa), so no circle through it is tangent to the locus; use the tangent-at-σ_pre construction instead"
            ),
        });
    }
    let roots = [(b + disc.sqrt()) / a, (b - disc.sqrt()) / a];
    let tol = 1e-9 * sigma_pre_pa;
    let chosen = roots
        .iter()
        .map(|&p| MohrCircle {
            center_pa: p,
            radius_pa: p * sin + c * cos,
        })
        .filter(|m| m.radius_pa > 0.0 && m.center_pa - m.radius_pa * sin <= sigma_pre_pa + tol)
        .fold(None::<MohrCircle>, |acc, m| match acc {
            Some(a) if a.center_pa >= m.center_pa => Some(a),
            _ => Some(m),
        });
    let Some(circle) = chosen else {
        return Err(ResponseError::NoMohrCircle {
            reason: "no circle through the pre-shear point touches the locus at σ ≤ σ_pre".to_string(),
        });
    };
    Ok(finish(
        slope,
        c,
        circle,
        uys_circle(sin, cos, c),
        MohrConstruction::ThroughPreShearPoint,
    ))
}

/// Fallback construction: the consolidation circle is tangent to the locus
/// at σ_t = σ_pre, τ_t = slope·σ_pre + τ0; its centre is where the normal
/// to the locus at that point meets the σ axis, p = σ_t + slope·τ_t, and
/// r = τ_t·√(1 + slope²).
pub fn mohr_analysis_on_locus(slope: f64, intercept_pa: f64, sigma_pre_pa: f64) -> Result<MohrAnalysis, ResponseError> {
    let (sin, cos) = check_locus(slope, intercept_pa)?;
    if !(sigma_pre_pa.is_finite() && sigma_pre_pa > 0.0) {
        return Err(ResponseError::NoMohrCircle {
            reason: format!("σ_pre must be > 0, got {sigma_pre_pa} Pa"),
        });
    }
    let tau_t = slope * sigma_pre_pa + intercept_pa;
    let circle = MohrCircle {
        center_pa: sigma_pre_pa + slope * tau_t,
        radius_pa: tau_t * (1.0 + slope * slope).sqrt(),
    };
    Ok(finish(
        slope,
        intercept_pa,
        circle,
        uys_circle(sin, cos, intercept_pa),
        MohrConstruction::TangentAtPreShearStress,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand-worked example. φ = 30° (slope tan 30° = 0.577350), c = 1 kPa;
    /// sin φ = 1/2, cos φ = √3/2 = 0.866025.
    /// UYS: σ_c = 2c cos φ/(1 − sin φ) = 2·1000·0.866025/0.5 = 3464.10 Pa.
    /// Consolidation: take the circle centred at p = 10 kPa tangent to the
    /// locus, r = p sin φ + c cos φ = 5000 + 866.03 = 5866.03 Pa, touching at
    /// σ_t = p − r sin φ = 7066.99 Pa, and put the pre-shear point at its
    /// top, (10 000, 5866.03) Pa, right of the tangent point. Then
    /// MPS = p + r = 15 866.03 Pa, ffc = 15 866.03/3464.10 = 4.5802,
    /// φ_e = asin(0.586603) = 35.916°. (The other root of the
    /// quadratic, p = 17.82 kPa, touches the locus at σ = 12.93 kPa, beyond
    /// the pre-shear point, and must not be chosen.)
    #[test]
    fn hand_worked_example() {
        let slope = 30f64.to_radians().tan();
        let r = 5000.0 + 1000.0 * 3f64.sqrt() / 2.0;
        let m = mohr_analysis(slope, 1000.0, 10_000.0, r).unwrap();
        assert!((m.uys_pa - 3464.10).abs() < 0.01, "{m:?}");
        assert!((m.mps_pa - 15_866.03).abs() < 0.01, "{m:?}");
        assert!((m.ffc.unwrap() - 4.5802).abs() < 1e-4);
        assert!((m.effective_friction_angle_deg - 35.916).abs() < 1e-3);
        assert!((m.internal_friction_angle_deg - 30.0).abs() < 1e-9);
        assert_eq!(m.cohesion_pa, 1000.0);
        assert_eq!(m.construction, MohrConstruction::ThroughPreShearPoint);
        assert!((m.consolidation_circle.center_pa - 10_000.0).abs() < 1e-6);
    }

    /// Geometric check independent of the construction formulas: both
    /// circles are tangent to the locus (distance from centre to the line
    /// = radius), the UYS circle passes through the origin and the
    /// consolidation circle through the pre-shear point.
    #[test]
    fn circles_are_tangent_and_pass_through_their_points() {
        for (slope, c, s_pre, below) in [
            (0.608, 140.0, 3000.0, 60.0),
            (0.796, 880.0, 3000.0, 1.0),
            (0.3, 50.0, 9000.0, 400.0),
        ] {
            let t_pre = slope * s_pre + c - below;
            let m = mohr_analysis(slope, c, s_pre, t_pre).unwrap();
            for circle in [m.consolidation_circle, m.uys_circle] {
                let dist = (slope * circle.center_pa + c) / (1.0 + slope * slope).sqrt();
                assert!(
                    (dist - circle.radius_pa).abs() < 1e-9 * circle.radius_pa,
                    "{slope} {c}: {circle:?}"
                );
            }
            assert!(m.uys_circle.minor_pa().abs() < 1e-9 * m.uys_pa);
            let cc = m.consolidation_circle;
            let on = ((s_pre - cc.center_pa).powi(2) + t_pre.powi(2)).sqrt();
            assert!((on - cc.radius_pa).abs() < 1e-9 * cc.radius_pa);
            let tangent_sigma = cc.center_pa - cc.radius_pa * slope.atan().sin();
            assert!(tangent_sigma <= s_pre, "tangent point on the measured locus");
        }
    }

    /// A pre-shear point on the locus: the circle through it tangent to the
    /// locus is tangent there, so both constructions agree.
    #[test]
    fn constructions_agree_for_a_point_on_the_locus() {
        let (slope, c, s) = (0.6, 140.0, 2500.0);
        let a = mohr_analysis(slope, c, s, slope * s + c).unwrap();
        let b = mohr_analysis_on_locus(slope, c, s).unwrap();
        assert!((a.mps_pa - b.mps_pa).abs() < 1e-6 * a.mps_pa, "{a:?} {b:?}");
        assert_eq!(b.construction, MohrConstruction::TangentAtPreShearStress);
    }

    #[test]
    fn point_above_the_locus_negative_cohesion_and_no_cohesion() {
        let e = mohr_analysis(0.6, 140.0, 2500.0, 1800.0).unwrap_err().to_string();
        assert!(e.contains("above the yield locus"), "{e}");
        assert!(mohr_analysis(0.6, -10.0, 2500.0, 1000.0).is_err());
        let m = mohr_analysis(0.6, 0.0, 2500.0, 1400.0).unwrap();
        assert_eq!((m.uys_pa, m.ffc), (0.0, None));
    }
}
