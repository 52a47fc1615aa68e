//! Decks: LIGGGHTS input files rendered from `templates/` (tera), STL meshes
//! generated here, and the geometry scaled to the requested particle count.
//! The stages a scene has come from the FT4 tests ([`crate::ft4::plan`]),
//! each rendered through the [`Planner`].
//!
//! [`write_plan`] writes, under an output directory:
//! `manifest.json`, `meshes/*.stl` and one folder per stage with its
//! `in.deck`. Stages (docs/ft4-procedures.md) and what they read:
//!
//! | stage | reads | writes |
//! |---|---|---|
//! | `fill` | — | `fill.restart`, `series.txt` (atoms, ke, ztop) |
//! | `shear_pre` | `../fill/fill.restart` | `preshear.restart`, `series.txt` |
//! | `shear_yield_<k>` | `../shear_pre/preshear.restart` | `series.txt` |
//! | `compress` | `../fill/fill.restart` | `series.txt` (with piston z) |
//! | `wallfric` | `../fill/fill.restart` | `series.txt` |
//!
//! Every `series.txt` is a `fix print` file titled
//! `# step time target_pa fz tz [z] omega phase`: set point [Pa], tool force F_z
//! [N] and torque T_z [N·m], tool height [m] (stages that create the tool), head angular velocity [rad/s] and the phase
//! flag (0 holds, 1 yield rotation, 2 relaxation after pre-shear). Log lines
//! `FT4CAL capped <loop>` mark loops that hit their window cap.

pub mod contact;
pub mod geometry;
pub mod limits;
pub mod mesh;
pub mod render;
pub mod timestep;

pub use geometry::ScaledGeometry;
pub use render::{FIGURES_FILE, FigureScales, Manifest, MeshFile, Plan, Planner, SERIES_FILE, Stage, StageKind, StageRanks, StageSpec, StartPoint, prime_seed, tool_torque_factor, write_plan};
pub use timestep::TimeStep;

/// Why decks could not be generated for a scene.
#[derive(Debug, thiserror::Error)]
pub enum DeckError {
    /// The time step would exceed the allowed fraction of the Rayleigh time.
    #[error("time step {dt_s:.3e} s is {fraction:.3} of the Rayleigh time {rayleigh_s:.3e} s, above numerics.max_dt_fraction = {max_fraction}; lower numerics.dt_fraction")]
    TimeStepTooLarge { dt_s: f64, rayleigh_s: f64, fraction: f64, max_fraction: f64 },
    /// A stage's time step is above the stable limit measured for its kind.
    #[error("{0}")]
    AboveStableLimit(Box<AboveStableLimit>),
    /// The scene cannot be turned into decks.
    #[error("scene: {0}")]
    Scene(String),
    /// A template failed to render (a bug in a template or its context).
    #[error("template `{template}`: {message}")]
    Template { template: String, message: String },
    /// Writing a deck or mesh failed.
    #[error("{}: {source}", path.display())]
    Io {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// A stage whose time step is above the stable limit measured for its kind
/// ([`limits`]), and where that limit comes from.
#[derive(Debug)]
pub struct AboveStableLimit {
    pub stage: String,
    pub fraction: f64,
    /// The limit carried to this stage ([`limits::StageLimit`]).
    pub limit: limits::StageLimit,
    pub origin: &'static str,
}

impl std::fmt::Display for AboveStableLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (l, m) = (&self.limit, &self.limit.measured);
        let (gm, gs) = l.governing;
        let beyond = m.blew_up_at.map_or("(the largest fraction tried: above it nothing is known)".into(), |b| format!("and blew up at {b}"));
        write!(
            f,
            "stage `{}`: time step {:.3} of the Rayleigh time is above its stable limit {:.3} (measured by ft4cal stability: {} ran at {} {} with E = {:.3e} Pa, σ = {:.0} Pa and particles striking at {:.3} m/s, where {} set the stiffest contact; carried to this stage's E = {:.3e} Pa, σ = {:.0} Pa, {:.3} m/s, where {} set it, by that contact's ω·t_R, docs/numerics.md#time-step-limits; {}); lower numerics.dt_fraction or numerics.stage_dt_fraction.{}, or set numerics.check_dt_limits = false to run it anyway",
            self.stage,
            self.fraction,
            l.stable_fraction,
            m.kind,
            m.stable_fraction,
            beyond,
            m.load.young_pa,
            m.load.stress_pa,
            m.load.impact_speed_m_s,
            gm.as_str(),
            l.load.young_pa,
            l.load.stress_pa,
            l.load.impact_speed_m_s,
            gs.as_str(),
            self.origin,
            m.kind
        )
    }
}
