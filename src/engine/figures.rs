//! The numerical figures of a stage (`docs/ft4-procedures.md#numerical-figures`):
//! how deep particles overlapped, how fast they moved against the speed the
//! stage imposes, the kinetic energy it ended with, and the particles it
//! lost. Read from the samples every deck writes into
//! [`crate::deck::FIGURES_FILE`] (every `window/10` steps).

use crate::deck::FigureScales;
use crate::parse::Table;
use serde::{Deserialize, Serialize};

/// LIGGGHTS' `compute reduce max` over an empty set (no contact) reads −1e20.
const EMPTY_BELOW: f64 = -1e19;

/// A stage's numerical figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageFigures {
    /// Samples they are taken from.
    pub samples: usize,
    /// Deepest overlap of any contact (particle–particle, –vessel,
    /// –tool) over the samples, relative to the smallest diameter d_min [-].
    pub max_overlap_d: f64,
    /// Deepest particle–particle overlap / d_min [-].
    pub max_pair_overlap_d: f64,
    /// Deepest overlap with the vessel's bottom or cylinder / d_min [-].
    pub max_vessel_overlap_d: f64,
    /// Deepest overlap with the stage's mesh tool / d_min (`None`: no tool) [-].
    pub max_tool_overlap_d: Option<f64>,
    /// Mean overlap of touching particle pairs, averaged over the samples
    /// that had any / d_min [-].
    pub mean_overlap_d: f64,
    /// Particles lost from the domain (a stage that loses one fails).
    pub lost_particles: u64,
    /// Largest particle speed over the samples [m/s].
    pub max_speed_m_s: f64,
    /// The speed the stage imposes [m/s] ([`FigureScales::reference_speed_m_s`]).
    pub reference_speed_m_s: f64,
    /// `max_speed_m_s / reference_speed_m_s` [-].
    pub max_speed_ratio: f64,
    /// Kinetic energy of the particles at the last sample [J].
    pub final_kinetic_energy_j: f64,
}

/// Why a figures table could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FiguresError {
    #[error("no samples")]
    Empty,
    #[error("{0}")]
    Column(String),
}

/// The largest value of a column, ignoring empty-set samples; 0 when
/// every sample was empty (nothing touched).
fn max_of(v: &[f64]) -> f64 {
    v.iter().copied().filter(|x| *x > EMPTY_BELOW).fold(0.0, f64::max)
}

impl StageFigures {
    /// The figures of a `figures.txt` table, measured against `scales`,
    /// with `lost_particles` from the engine's log.
    pub fn from_table(t: &Table, scales: &FigureScales, lost_particles: u64) -> Result<StageFigures, FiguresError> {
        if t.is_empty() {
            return Err(FiguresError::Empty);
        }
        let col = |n: &str| t.column(n).map_err(|e| FiguresError::Column(e.to_string()));
        let d = scales.d_min_m;
        let pair = max_of(col("pair_max")?) / d;
        let vessel = max_of(col("bottom_max")?).max(max_of(col("cylinder_max")?)) / d;
        let mesh = col("mesh_max")?;
        let tool = mesh.iter().any(|x| *x > EMPTY_BELOW).then(|| max_of(mesh) / d);
        let means: Vec<f64> = col("pair_mean")?.iter().copied().filter(|x| *x > 0.0).collect();
        let mean = if means.is_empty() { 0.0 } else { crate::responses::stats::mean(&means) / d };
        let speed = max_of(col("speed_max")?);
        let ke = *col("ke")?.last().expect("a non-empty table has a last row");
        Ok(StageFigures {
            samples: t.len(),
            max_overlap_d: pair.max(vessel).max(tool.unwrap_or(0.0)),
            max_pair_overlap_d: pair,
            max_vessel_overlap_d: vessel,
            max_tool_overlap_d: tool,
            mean_overlap_d: mean,
            lost_particles,
            max_speed_m_s: speed,
            reference_speed_m_s: scales.reference_speed_m_s,
            max_speed_ratio: if scales.reference_speed_m_s > 0.0 { speed / scales.reference_speed_m_s } else { f64::NAN },
            final_kinetic_energy_j: ke,
        })
    }

    /// The warnings the figures call for: an overlap deeper than
    /// `scales.overlap_warning_d`, a lost particle.
    pub fn warnings(&self, stage: &str, scales: &FigureScales) -> Vec<String> {
        let mut w = Vec::new();
        if self.max_overlap_d > scales.overlap_warning_d {
            w.push(format!(
                "{stage}: deepest overlap {:.3} % of d_min (pair {:.3} %, vessel {:.3} %, tool {}) exceeds numerics.overlap_warning_d = {} %: the contacts' deformation is part of the bed's strain. For comparison, a mean contact at rest under the stage's {:.3} kPa overlaps {:.3} % by Hertz, whatever the time step (force chains and tools carry several times the mean); a stiffer young_pa makes both shallower, and needs a smaller time step",
                100.0 * self.max_overlap_d,
                100.0 * self.max_pair_overlap_d,
                100.0 * self.max_vessel_overlap_d,
                self.max_tool_overlap_d.map_or("none".to_string(), |t| format!("{:.3} %", 100.0 * t)),
                100.0 * scales.overlap_warning_d,
                scales.stress_pa / 1e3,
                100.0 * scales.static_overlap_d,
            ));
        }
        if self.lost_particles > 0 {
            w.push(format!("{stage}: {} particle(s) lost from the domain", self.lost_particles));
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: &[[f64; 9]]) -> Table {
        let cols = "step atoms ke pair_max pair_mean bottom_max cylinder_max mesh_max speed_max";
        let mut t = Table::new("figures", cols.split(' ').map(String::from).collect());
        for (i, r) in rows.iter().enumerate() {
            t.push_row(r, i + 2);
        }
        t
    }

    const SCALES: FigureScales = FigureScales { d_min_m: 1e-4, reference_speed_m_s: 0.01, overlap_warning_d: 0.01, stress_pa: 3e3, static_overlap_d: 0.0043 };

    /// Hand values: deepest pair 2e-7 m = 0.2 % of 1e-4 m, vessel 5e-7 m,
    /// tool 1.2e-6 m = 1.2 % (above the 1 % warning); mean over the two
    /// samples with contacts (3e-8, 5e-8) = 4e-8 m = 0.04 %; speed 0.03 m/s
    /// = 3 × 0.01 m/s; the last kinetic energy.
    #[test]
    fn figures_are_the_extremes_of_the_samples_over_their_scales() {
        let e = -1e20;
        let t = table(&[
            [0.0, 10.0, 1e-9, e, 0.0, e, -2e-5, e, 0.0],
            [100.0, 10.0, 2e-9, 1e-7, 3e-8, 5e-7, -1e-5, 1.2e-6, 0.03],
            [200.0, 10.0, 3e-10, 2e-7, 5e-8, 1e-7, -1e-5, 4e-7, 0.01],
        ]);
        let f = StageFigures::from_table(&t, &SCALES, 0).unwrap();
        approx::assert_relative_eq!(f.max_pair_overlap_d, 2e-3, max_relative = 1e-12);
        approx::assert_relative_eq!(f.max_vessel_overlap_d, 5e-3, max_relative = 1e-12);
        approx::assert_relative_eq!(f.max_tool_overlap_d.unwrap(), 1.2e-2, max_relative = 1e-12);
        approx::assert_relative_eq!(f.max_overlap_d, 1.2e-2, max_relative = 1e-12);
        approx::assert_relative_eq!(f.mean_overlap_d, 4e-4, max_relative = 1e-12);
        approx::assert_relative_eq!(f.max_speed_ratio, 3.0, max_relative = 1e-12);
        assert_eq!((f.samples, f.final_kinetic_energy_j), (3, 3e-10));
        let w = f.warnings("compress", &SCALES);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("1.200 % of d_min") && w[0].contains("numerics.overlap_warning_d = 1 %"), "{}", w[0]);
        assert!(w[0].contains("under the stage's 3.000 kPa overlaps 0.430 % by Hertz"), "{}", w[0]);
    }

    /// A stage without a tool (fill) reads −1e20 in `mesh_max`: no tool
    /// figure; a stage where nothing touched reads 0, not −1e18 %.
    #[test]
    fn empty_sets_read_as_no_contact() {
        let e = -1e20;
        let t = table(&[[0.0, 0.0, 0.0, e, 0.0, e, e, e, e]]);
        let f = StageFigures::from_table(&t, &SCALES, 2).unwrap();
        assert_eq!((f.max_overlap_d, f.max_tool_overlap_d, f.mean_overlap_d, f.max_speed_m_s), (0.0, None, 0.0, 0.0));
        assert_eq!(f.warnings("fill", &SCALES), vec!["fill: 2 particle(s) lost from the domain".to_string()]);
        assert_eq!(StageFigures::from_table(&table(&[]), &SCALES, 0), Err(FiguresError::Empty));
    }
}
