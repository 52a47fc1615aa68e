//! The fill every test starts from (`docs/ft4-procedures.md#fill`): more
//! particles than the vessel holds inserted in a column above it, settled
//! under gravity with a per-particle drag F = −m (g/v_t) v, drag removed;
//! without conditioning the excess is split off at the rim here and
//! `fill.restart` is where the tests start, else the conditioning
//! ([`super::condition`]) works on the whole fill.

use crate::config::scene::GRAVITY_M_S2;
use crate::deck::{DeckError, Planner, StageKind, StageSpec, StartPoint, prime_seed};
use serde_json::json;

/// Stage name of the fill.
pub const FILL: &str = "fill";
/// The restart the fill writes.
pub const FILL_RESTART: &str = "fill.restart";

/// Add the fill stage.
pub fn plan(p: &mut Planner) -> Result<(), DeckError> {
    let (scene, g) = (p.scene, &p.geometry);
    let (m, n) = (&scene.material, &scene.numerics);
    let mut c = p.context(FILL);
    c.insert("box", &json!({"half": g.box_half_width_m, "bottom": g.box_bottom_m, "top": g.box_top_m}));
    let classes: Vec<_> = m
        .size_ratios
        .iter()
        .zip(&m.mass_fractions)
        .enumerate()
        .map(|(i, (r, f))| json!({"seed": prime_seed(scene.seed, 10 + i as u64), "radius": r * m.diameter_m / 2.0, "fraction": f}))
        .collect();
    c.insert("classes", &classes);
    c.insert("density", &m.density_kg_m3);
    c.insert("seeds", &json!({"distribution": prime_seed(scene.seed, 1), "insert": prime_seed(scene.seed, 2)}));
    c.insert("insert", &json!({"radius": g.insert_radius_m, "bottom": g.insert_bottom_m, "top": g.insert_top_m, "count": g.insert_count}));
    c.insert("terminal_velocity", &n.terminal_velocity_m_s);
    c.insert("settle_ke", &settle_ke_j(p));
    let split_here = scene.conditioning.cycles == 0;
    c.insert("split_here", &split_here);
    c.insert("split", &scene.conditioning.split);
    c.insert("settle_ke_fraction", &n.settle_ke_fraction);
    c.insert("max_settle_windows", &n.max_settle_windows);
    if !scene.cohesion.during_fill {
        p.without_cohesion(&mut c)?;
    }
    let spec = StageSpec {
        name: FILL.into(),
        kind: StageKind::Fill,
        depends_on: None,
        restart: Some(FILL_RESTART.into()),
        cost_steps: (n.max_settle_windows as u64 + 1) * p.window_steps(),
        allowance_steps: 0,
        reference_speed_m_s: n.terminal_velocity_m_s,
    };
    p.stage(spec, "fill.tera", &c)?;
    p.start = Some(StartPoint { stage: FILL.into(), restart: FILL_RESTART.into() });
    Ok(())
}

/// Settled below this kinetic energy [J]: `numerics.settle_ke_fraction` ·
/// N m̄ g d (the energy of lifting every inserted particle by that
/// fraction of a diameter).
pub fn settle_ke_j(p: &Planner) -> f64 {
    let (m, n) = (&p.scene.material, &p.scene.numerics);
    n.settle_ke_fraction * p.geometry.insert_count as f64 * m.mean_particle_mass_kg() * GRAVITY_M_S2 * m.diameter_m
}
