//! Decks: LIGGGHTS input files rendered from `templates/` (tera), STL meshes
//! generated here, and the geometry scaled to the requested particle count.

/// Why decks could not be generated for a scene.
#[derive(Debug, thiserror::Error)]
pub enum DeckError {
    /// The time step would exceed the allowed fraction of the Rayleigh time.
    #[error("time step {dt_s:.3e} s is {fraction:.3} of the Rayleigh time {rayleigh_s:.3e} s, above numerics.max_dt_fraction = {max_fraction}; lower numerics.dt_fraction")]
    TimeStepTooLarge { dt_s: f64, rayleigh_s: f64, fraction: f64, max_fraction: f64 },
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
