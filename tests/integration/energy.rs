//! Energy and restitution of single frictionless collisions in real
//! LIGGGHTS, measured from its per-step dump exactly as the native engine's
//! frames are measured (`ft4cal::dem::crosscheck::collision`): pair,
//! primitive plane and one-triangle mesh.
//!
//! - Elastic (e = 1): velocity Verlet (`fix nve/sphere`) keeps the largest
//!   energy error inside a contact at O(dt²). Asserted: order 2 ± 0.2 over
//!   25 … 200 steps per contact; a first-order integrator fails it.
//! - Damped (e = 0.1, 0.5, 0.9 at 1 000 steps per contact): the restitution
//!   returned within 0.5 % of the one asked for (the discretisation error is
//!   first order in dt: −0.85 % at e = 0.1 and 200 steps, 10× less at 2 000).
//! - The deepest overlap of the elastic collision at 200 steps per contact
//!   is the energy balance's δ_max within 2e-4.
//! - Both engines agree on every figure to 1e-6 relative (they agree on
//!   forces to 1e-9; the figures are differences of nearly equal energies).

use crate::helpers::require_program;
use ft4cal::dem::crosscheck::collision::{self, Collider, CollisionCase, CollisionFigures};
use ft4cal::dem::crosscheck::{native, run_liggghts};
use std::path::Path;

fn both(case: &CollisionCase, work: &Path) -> (CollisionFigures, CollisionFigures) {
    let s = case.scenario();
    let frames = run_liggghts(&s, Path::new("liggghts"), work).unwrap();
    let l = collision::measure(case, &frames).unwrap();
    let n = collision::measure(case, &native::run(&s).unwrap().frames).unwrap();
    (l, n)
}

fn agree(what: &str, l: f64, n: f64) {
    assert!((l - n).abs() <= 1e-6 * l.abs().max(n.abs()), "{what}: LIGGGHTS {l:e} vs native {n:e}");
}

#[test]
fn elastic_collisions_conserve_energy_to_second_order_in_liggghts_and_native() {
    require_program("liggghts");
    let work = tempfile::tempdir().unwrap();
    for collider in Collider::ALL {
        let mut pts = Vec::new();
        for c in collision::convergence_cases(collider) {
            let (l, n) = both(&c, work.path());
            eprintln!(
                "{} {} steps/contact (dt = {:.3} t_R): LIGGGHTS max energy error {:.3e} (after {:+.2e}), native {:.3e}",
                collider.as_str(),
                c.steps_per_contact,
                c.dt_fraction_of_rayleigh(),
                l.max_energy_error,
                l.energy_change,
                n.max_energy_error
            );
            agree(&format!("{} n={} energy error", collider.as_str(), c.steps_per_contact), l.max_energy_error, n.max_energy_error);
            assert_eq!(l.contact_steps, n.contact_steps);
            if c.steps_per_contact == 200.0 {
                // The deepest overlap against the energy balance (the time-step
                // limits' impact term): bound 2e-4, see the native unit test
                // `physics_elastic_collision_reaches_the_hertz_impact_overlap`.
                let rel = l.max_overlap_m / c.impact_overlap_m() - 1.0;
                eprintln!("{}: LIGGGHTS deepest overlap {:.6e} m against {:.6e} ({rel:+.2e})", collider.as_str(), l.max_overlap_m, c.impact_overlap_m());
                assert!(rel.abs() < 2e-4, "{}: deepest overlap {rel:+e} off", collider.as_str());
            }
            pts.push((c.dt_s(), l.max_energy_error));
        }
        let p = collision::convergence_order(&pts).unwrap();
        eprintln!("{}: LIGGGHTS convergence order {p:.3}", collider.as_str());
        assert!((p - 2.0).abs() < 0.2, "{}: order {p} ({pts:?})", collider.as_str());
    }
}

#[test]
fn damped_collisions_return_the_restitution_asked_for_in_liggghts_and_native() {
    require_program("liggghts");
    let work = tempfile::tempdir().unwrap();
    for collider in Collider::ALL {
        for c in collision::restitution_cases(collider) {
            let (l, n) = both(&c, work.path());
            let err = l.restitution / c.restitution - 1.0;
            eprintln!("{} e = {}: LIGGGHTS {:.5} ({:+.3} %), native {:.5}", collider.as_str(), c.restitution, l.restitution, 100.0 * err, n.restitution);
            assert!(err.abs() < 5e-3, "{} e = {}: LIGGGHTS returned {}", collider.as_str(), c.restitution, l.restitution);
            agree(&format!("{} e = {}", collider.as_str(), c.restitution), l.restitution, n.restitution);
        }
    }
}
