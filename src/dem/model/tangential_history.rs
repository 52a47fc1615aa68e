//! Tangential spring with history and the Coulomb limit (LIGGGHTS
//! `tangential history`, `tangential_model_history.h`).

use crate::dem::Vec3;

/// Tangential history model.
///
/// Per contact a spring displacement ξ [m] accumulates the relative tangential
/// velocity of the contact point, ξ ← ξ + v_t dt, and is then projected into
/// the current tangent plane, ξ ← ξ - (ξ·e_n) e_n. With the elastic force
/// F_e = -k_t ξ [N]:
/// - if k_t |ξ| > μ |F_n| the contact slides: F_t = F_e · μ|F_n| / (k_t|ξ|) and
///   ξ is reset to -F_t / k_t (no damping is added);
/// - otherwise it sticks: F_t = F_e - γ_t v_t.
///
/// F_n is the normal force as the normal and cohesion models left it (a
/// cohesion model with `tangential_reduce` lowers it). The history is only
/// advanced when `update` is true (LIGGGHTS skips it in the set-up force pass).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TangentialHistory;

/// Inputs of one tangential evaluation.
#[derive(Debug, Clone, Copy)]
pub struct TangentialInput {
    /// Unit normal e_n (from the partner to particle i).
    pub en: Vec3,
    /// Relative tangential velocity of the contact point v_t [m/s].
    pub vt: Vec3,
    /// k_t [N/m] and γ_t [kg/s] from the normal model.
    pub kt: f64,
    pub gamma_t: f64,
    /// Friction coefficient μ [-].
    pub friction: f64,
    /// Normal force entering the Coulomb limit [N].
    pub force_n: f64,
    /// Time step [s].
    pub dt: f64,
}

impl TangentialHistory {
    /// Tangential force on particle i [N]; `shear` is the contact's ξ.
    #[inline(always)]
    pub fn force(&self, input: &TangentialInput, shear: &mut Vec3, update: bool) -> Vec3 {
        let en = input.en;
        if update {
            shear.x += input.vt.x * input.dt;
            shear.y += input.vt.y * input.dt;
            shear.z += input.vt.z * input.dt;
            let rsht = shear.x * en.x + shear.y * en.y + shear.z * en.z;
            shear.x -= rsht * en.x;
            shear.y -= rsht * en.y;
            shear.z -= rsht * en.z;
        }
        let shrmag_sq = shear.x * shear.x + shear.y * shear.y + shear.z * shear.z;
        let kt = input.kt;
        let mut ft = Vec3::new(-(kt * shear.x), -(kt * shear.y), -(kt * shear.z));
        let ft_friction = input.friction * input.force_n.abs();
        // k_t |ξ| > μ|F_n|, compared squared: the root only where it slides.
        // Past this test k_t ≠ 0 and |ξ| > 0, so the ratio is defined.
        if kt * kt * shrmag_sq > ft_friction * ft_friction {
            let ratio = ft_friction / (kt * shrmag_sq.sqrt());
            ft.x *= ratio;
            ft.y *= ratio;
            ft.z *= ratio;
            if update {
                shear.x = -ft.x / kt;
                shear.y = -ft.y / kt;
                shear.z = -ft.z / kt;
            }
        } else {
            ft.x -= input.gamma_t * input.vt.x;
            ft.y -= input.gamma_t * input.vt.y;
            ft.z -= input.gamma_t * input.vt.z;
        }
        ft
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(vt: Vec3, force_n: f64) -> TangentialInput {
        TangentialInput {
            en: Vec3::new(0.0, 0.0, 1.0),
            vt,
            kt: 100.0,
            gamma_t: 0.01,
            friction: 0.5,
            force_n,
            dt: 1e-3,
        }
    }

    #[test]
    fn sticking_spring_plus_damping() {
        // ξ = 0.1 m/s · 1e-3 s = 1e-4 m; F = -100·1e-4 - 0.01·0.1 = -0.011 N < μF_n = 0.5 N.
        let mut xi = Vec3::ZERO;
        let f = TangentialHistory.force(&input(Vec3::new(0.1, 0.0, 0.0), 1.0), &mut xi, true);
        assert!((f.x + 0.011).abs() < 1e-15 && f.y == 0.0 && f.z == 0.0);
        assert!((xi.x - 1e-4).abs() < 1e-18);
    }

    #[test]
    fn sliding_is_capped_at_coulomb_and_resets_the_spring() {
        // ξ = 20 m/s · 1e-3 s = 0.02 m; k_t ξ = 2 N > μ F_n = 0.5 N.
        let mut xi = Vec3::ZERO;
        let f = TangentialHistory.force(&input(Vec3::new(20.0, 0.0, 0.0), -1.0), &mut xi, true);
        assert!((f.x + 0.5).abs() < 1e-15, "{f:?}");
        assert!((xi.x - 0.005).abs() < 1e-15, "{xi:?}");
    }

    #[test]
    fn spring_is_projected_into_the_tangent_plane() {
        let mut xi = Vec3::new(1e-4, 0.0, 1e-4);
        TangentialHistory.force(&input(Vec3::ZERO, 1.0), &mut xi, true);
        assert_eq!(xi.z, 0.0);
        assert_eq!(xi.x, 1e-4);
    }

    #[test]
    fn no_update_leaves_the_history_alone() {
        let mut xi = Vec3::new(1e-4, 0.0, 0.0);
        TangentialHistory.force(&input(Vec3::new(20.0, 0.0, 0.0), 1e-6), &mut xi, false);
        assert_eq!(xi, Vec3::new(1e-4, 0.0, 0.0));
    }
}
