//! The fill natively (`templates/fill.tera`): the particles of a
//! mass-based size distribution inserted at random without overlap into
//! the insertion cylinder, at rest, settled under gravity with the drag
//! F = −m (g/v_t) v until the window-mean kinetic energy is below the
//! threshold, split at the rim when no conditioning follows, then one
//! window without drag.

use super::params::Fill;
use super::stage::{Settling, StageRun, Stop, WindowMean, settle};
use crate::dem::model::cohesion::Cohesion;
use crate::dem::particles::ParticleInit;
use crate::dem::Vec3;
use rand::{Rng, SeedableRng};

/// Attempts per particle before the insertion gives up on it (LIGGGHTS'
/// `insert/pack` also inserts fewer when the region is too full).
const ATTEMPTS_PER_PARTICLE: usize = 2000;

/// The particles of the fill: `count` spheres split among the mass-based
/// classes by number (fraction ∝ mass fraction / r³, rounded by largest
/// remainder), placed at random wholly inside the cylinder, none
/// overlapping another, the largest first (as LIGGGHTS' distributions
/// insert them: small particles then fill the gaps left). Seeded by the
/// deck's insertion seed; the draw is not LIGGGHTS' (the same
/// distribution, other positions).
pub fn insert(p: &Fill) -> Result<Vec<ParticleInit>, Stop> {
    let weights: Vec<f64> = p.classes.iter().map(|c| c.fraction / c.radius.powi(3)).collect();
    let total: f64 = weights.iter().sum();
    if p.classes.is_empty() || !(total > 0.0) {
        return Err(Stop::Error("the fill has no size classes with a positive mass fraction".into()));
    }
    let region = &p.insert;
    let mut radii = class_counts(&weights, region.count).into_iter().zip(&p.classes).flat_map(|(n, c)| std::iter::repeat_n(c.radius, n)).collect::<Vec<f64>>();
    radii.sort_by(|a, b| b.total_cmp(a));
    let r_max = radii.first().copied().unwrap_or(0.0);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(p.seeds.insert);
    let mut grid = Grid::new(2.0 * r_max, region.radius, region.bottom, region.top);
    let mut out: Vec<ParticleInit> = Vec::with_capacity(region.count);
    'particles: for r in radii {
        let (rc, z0, z1) = (region.radius - r, region.bottom + r, region.top - r);
        if rc <= 0.0 || z1 <= z0 {
            return Err(Stop::Error(format!("the insertion cylinder (radius {} m, {} to {} m) cannot hold a particle of radius {r} m", region.radius, region.bottom, region.top)));
        }
        for _ in 0..ATTEMPTS_PER_PARTICLE {
            // Uniform in the disc of radius rc, and in z.
            let (rho, phi) = (rc * rng.random::<f64>().sqrt(), std::f64::consts::TAU * rng.random::<f64>());
            let x = Vec3::new(rho * phi.cos(), rho * phi.sin(), z0 + (z1 - z0) * rng.random::<f64>());
            if grid.free(&out, x, r) {
                grid.add(out.len(), x);
                out.push(ParticleInit { x, v: Vec3::ZERO, omega: Vec3::ZERO, radius_m: r, density_kg_m3: p.density });
                continue 'particles;
            }
        }
    }
    Ok(out)
}

/// `n` split in proportion to `weights` by largest remainder.
fn class_counts(weights: &[f64], n: usize) -> Vec<usize> {
    let total: f64 = weights.iter().sum();
    let exact: Vec<f64> = weights.iter().map(|w| w / total * n as f64).collect();
    let mut counts: Vec<usize> = exact.iter().map(|x| x.floor() as usize).collect();
    let mut by_remainder: Vec<usize> = (0..weights.len()).collect();
    by_remainder.sort_by(|&a, &b| (exact[b] - exact[b].floor()).total_cmp(&(exact[a] - exact[a].floor())));
    for &k in by_remainder.iter().take(n - counts.iter().sum::<usize>()) {
        counts[k] += 1;
    }
    counts
}

/// A uniform grid of cells of edge ≥ the largest diameter over the
/// insertion cylinder, for the overlap test of a new particle.
struct Grid {
    edge: f64,
    origin: Vec3,
    dims: [usize; 3],
    cells: Vec<Vec<u32>>,
}

impl Grid {
    fn new(edge: f64, radius: f64, bottom: f64, top: f64) -> Grid {
        let origin = Vec3::new(-radius, -radius, bottom);
        let n = |len: f64| ((len / edge).ceil() as usize).max(1);
        let dims = [n(2.0 * radius), n(2.0 * radius), n(top - bottom)];
        Grid { edge, origin, dims, cells: vec![Vec::new(); dims[0] * dims[1] * dims[2]] }
    }

    fn coords(&self, x: Vec3) -> [usize; 3] {
        let c = |v: f64, o: f64, d: usize| (((v - o) / self.edge).floor().max(0.0) as usize).min(d - 1);
        [c(x.x, self.origin.x, self.dims[0]), c(x.y, self.origin.y, self.dims[1]), c(x.z, self.origin.z, self.dims[2])]
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    fn add(&mut self, k: usize, x: Vec3) {
        let i = self.index(self.coords(x));
        self.cells[i].push(k as u32);
    }

    /// No particle of `placed` overlaps a sphere of radius `r` at `x`.
    fn free(&self, placed: &[ParticleInit], x: Vec3, r: f64) -> bool {
        let c = self.coords(x);
        let range = |a: usize| c[a].saturating_sub(1)..=(c[a] + 1).min(self.dims[a] - 1);
        for cz in range(2) {
            for cy in range(1) {
                for cx in range(0) {
                    for &k in &self.cells[self.index([cx, cy, cz])] {
                        let q = &placed[k as usize];
                        let reach = q.radius_m + r;
                        if (q.x - x).norm2() < reach * reach {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }
}

/// The series columns of the fill.
pub const COLUMNS: &str = "atoms mass ke ztop phase";

/// Run the fill in the empty vessel of `run`.
pub fn run<C: Cohesion>(run: &mut StageRun<C>, p: &Fill) -> Result<(), Stop> {
    let particles = insert(p)?;
    for q in &particles {
        run.sys.add_particle(*q).map_err(|e| Stop::Error(e.to_string()))?;
    }
    if particles.len() < p.insert.count {
        run.say(&format!("FT4CAL warning inserted {} of {} particles: the insertion region is full", particles.len(), p.insert.count));
    }
    run.sys.drag_per_s = p.gravity / p.terminal_velocity;
    let mut stepper = Settling { sample_every: p.common.sample_every, ke: WindowMean::default() };
    settle(run, &mut stepper, p.settle.settle_ke, p.settle.max_settle_windows)?;
    if p.split_here {
        run.split(p.settle.split);
    }
    run.sys.drag_per_s = 0.0;
    run.phase = 1.0;
    run.advance(run.common.window, &mut stepper)?;
    let (n, z) = (run.sys.particles.len(), run.z_top());
    run.say(&format!("FT4CAL fill atoms={n} ztop={z:e}"));
    Ok(())
}
