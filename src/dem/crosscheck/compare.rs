//! Step-by-step comparison of two histories.

use super::dump::Frame;
use super::{CrosscheckError, Scenario};

/// Differences between the native run and a reference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Comparison {
    /// max |ΔF| / max |F_ref| over the compared steps and particles.
    pub max_rel_force_diff: f64,
    /// max |ΔT| / max |T_ref| (0 if the reference has no torque).
    pub max_rel_torque_diff: f64,
    /// max |Δv| / max |v_ref|.
    pub max_rel_velocity_diff: f64,
    /// max |Δx| / smallest radius.
    pub max_rel_position_diff: f64,
    /// max |F_ref| [N].
    pub peak_force_n: f64,
}

/// max |a - b| / max |b| over frames `0..=steps`; 0 when the reference is all zero.
fn rel(native: &[Frame], reference: &[Frame], steps: usize, pick: impl Fn(&super::dump::AtomState) -> crate::dem::Vec3) -> (f64, f64) {
    let mut peak: f64 = 0.0;
    let mut diff: f64 = 0.0;
    for (n, r) in native.iter().zip(reference).take(steps + 1) {
        for (a, b) in n.atoms.iter().zip(&r.atoms) {
            peak = peak.max(pick(b).norm());
            diff = diff.max((pick(a) - pick(b)).norm());
        }
    }
    (if peak > 0.0 { diff / peak } else { diff }, peak)
}

/// Compare the first `steps` steps (plus the set-up frame).
pub fn frames(s: &Scenario, native: &[Frame], reference: &[Frame], steps: u64) -> Result<Comparison, CrosscheckError> {
    let steps = steps as usize;
    let n_atoms = native.first().map_or(0, |f| f.atoms.len());
    let r_atoms = reference.first().map_or(0, |f| f.atoms.len());
    let steps_ok = native.len() > steps && reference.len() > steps;
    let steps_agree = native.iter().zip(reference).take(steps + 1).all(|(a, b)| a.step == b.step && a.atoms.len() == b.atoms.len());
    if !steps_ok || !steps_agree || n_atoms != r_atoms {
        return Err(CrosscheckError::Mismatch {
            scenario: s.name.clone(),
            liggghts: reference.len(),
            native: native.len(),
            atoms_l: r_atoms,
            atoms_n: n_atoms,
        });
    }
    let (force, peak_force_n) = rel(native, reference, steps, |a| a.f);
    let (torque, _) = rel(native, reference, steps, |a| a.torque);
    let (velocity, _) = rel(native, reference, steps, |a| a.v);
    let rmin = s.particles.iter().map(|p| p.radius_m).fold(f64::INFINITY, f64::min);
    let mut dx: f64 = 0.0;
    for (n, r) in native.iter().zip(reference).take(steps + 1) {
        for (a, b) in n.atoms.iter().zip(&r.atoms) {
            dx = dx.max((a.x - b.x).norm());
        }
    }
    Ok(Comparison {
        max_rel_force_diff: force,
        max_rel_torque_diff: torque,
        max_rel_velocity_diff: velocity,
        max_rel_position_diff: dx / rmin,
        peak_force_n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::crosscheck::{native, scenarios};

    /// The comparison must see a wrong law: the same scenario with μ = 0.31
    /// instead of 0.3 differs by far more than the tolerance.
    #[test]
    fn a_slightly_different_friction_is_detected() {
        let s = scenarios::all().into_iter().find(|s| s.name == "none_wall_plane_impact").unwrap();
        let mut t = s.clone();
        t.wall.friction = 0.31;
        let a = native::run(&s).unwrap();
        let b = native::run(&t).unwrap();
        let c = frames(&s, &a.frames, &b.frames, 1000).unwrap();
        assert!(c.max_rel_force_diff > 1e-3, "{c:?}");
        let same = frames(&s, &a.frames, &a.frames, 1000).unwrap();
        assert_eq!(same.max_rel_force_diff, 0.0);
    }

    #[test]
    fn runs_of_different_length_are_a_mismatch() {
        let s = scenarios::all().into_iter().find(|s| s.name == "none_impact_pair_1ms").unwrap();
        let a = native::run(&s).unwrap();
        assert!(frames(&s, &a.frames, &a.frames[..10], 1000).is_err());
    }
}

#[cfg(test)]
mod setting_tests {
    use super::*;
    use crate::dem::crosscheck::{native, scenarios};

    /// `none_cluster_settle_springs_kept` checks the kept springs only if
    /// some pair separates and touches again within the compared steps:
    /// the same cluster with the springs reset on separation differs.
    #[test]
    fn the_kept_springs_scenario_depends_on_keeping_them() {
        let s = scenarios::all().into_iter().find(|s| s.name == "none_cluster_settle_springs_kept").unwrap();
        assert_eq!(s.contact_distance_factor, 1.0);
        let mut reset = s.clone();
        reset.contact_distance_factor = 1.01;
        let d = frames(&s, &native::run(&s).unwrap().frames, &native::run(&reset).unwrap().frames, 1000).unwrap().max_rel_force_diff;
        assert!(d > 1e-3, "resetting the separated pairs' springs changes forces by only {d:e}");
    }

    /// The `reduce_limit` scenarios are only a check of `tangential_reduce`
    /// and `limitForce` if those settings change their forces.
    #[test]
    fn reduce_limit_scenarios_depend_on_both_settings() {
        for s in scenarios::all().into_iter().filter(|s| s.name.contains("reduce_limit")) {
            let a = native::run(&s).unwrap();
            let mut no_reduce = s.clone();
            no_reduce.cohesion = s.cohesion.with_tangential_reduce(false);
            let mut no_limit = s.clone();
            no_limit.limit_force = false;
            for (what, t) in [("tangential_reduce", no_reduce), ("limitForce", no_limit)] {
                let b = native::run(&t).unwrap();
                let d = frames(&s, &a.frames, &b.frames, 1000).unwrap().max_rel_force_diff;
                assert!(d > 1e-6, "{}: {what} changes forces by only {d:e}", s.name);
            }
        }
    }
}
