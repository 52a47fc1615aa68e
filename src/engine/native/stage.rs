//! What every native stage shares: the system in the vessel, whole windows
//! of steps with the series and figures rows the decks print, window means,
//! the split at the rim, and the state a stage hands on (its "restart").

use super::params::Common;
use crate::config::scene::SplitRule;
use crate::deck::{FIGURES_FILE, SERIES_FILE};
use crate::dem::System;
use crate::dem::contact::ContactHistory;
use crate::dem::model::cohesion::Cohesion;
use crate::dem::particles::ParticleInit;
use crate::dem::Vec3;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// Why a stage stopped before its end.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// Its wall-clock limit passed.
    Timeout,
    /// A position or velocity became NaN or infinite.
    NonFinite(String),
    /// Particles left the domain.
    Lost(u64, String),
    /// Anything else (an input the stage cannot use, a file).
    Error(String),
}

/// What a stage does around its steps: a tool's speed before each step,
/// samples after it, and its series row.
pub trait Stepper<C: Cohesion> {
    /// Before each step, from the last force pass.
    fn before(&mut self, _sys: &mut System<C>) {}
    /// After each step (`step` is the step number now).
    fn after(&mut self, _sys: &System<C>, _step: u64) {}
    /// The series row (after the step and time columns).
    fn row(&self, sys: &System<C>, phase: f64) -> Vec<f64>;
}

/// A mean over the samples of one window.
#[derive(Debug, Clone, Copy, Default)]
pub struct WindowMean {
    sum: f64,
    n: u64,
}

impl WindowMean {
    pub fn add(&mut self, x: f64) {
        self.sum += x;
        self.n += 1;
    }

    /// The mean so far, and start the next window.
    pub fn take(&mut self) -> f64 {
        let m = if self.n > 0 { self.sum / self.n as f64 } else { f64::NAN };
        *self = WindowMean::default();
        m
    }
}

/// A stage in progress: the system, its clocks and its output rows.
pub struct StageRun<C: Cohesion> {
    pub sys: System<C>,
    pub common: Common,
    /// Simulated time [s] (carried over from the stage started from).
    pub time_s: f64,
    /// The series' `phase` column.
    pub phase: f64,
    /// Index of the tool among the walls, if one is in (its deepest overlap
    /// goes to `mesh_max`).
    pub tool: Option<usize>,
    series: String,
    figures: String,
    /// Lines of the stage log (`log.native`): `FT4CAL …` markers as the decks print them.
    pub log: String,
    /// Steps run and the wall time of the loops [s].
    pub steps_run: u64,
    /// Particles summed over the steps run: the atom-steps of the stage,
    /// whose particle count changes (insertion, the split).
    pub atom_steps: u64,
    pub loop_wall_s: f64,
    deadline: Instant,
    /// The domain's half width and height [m]: a particle beyond is lost.
    bounds: (f64, f64),
    /// Where the VTK files go every window (`None`: not written).
    pub vtk_dir: Option<std::path::PathBuf>,
}

impl<C: Cohesion> StageRun<C> {
    /// A stage on `sys` whose series has the columns `columns` (after step
    /// and time), ending by `deadline`.
    pub fn new(sys: System<C>, common: Common, time_s: f64, columns: &str, deadline: Instant) -> StageRun<C> {
        let bounds = (4.0 * common.vessel_radius, 8.0 * common.vessel_height);
        StageRun {
            sys,
            common,
            time_s,
            phase: 0.0,
            tool: None,
            series: format!("# step time {columns}\n"),
            figures: "# step atoms ke pair_max pair_mean bottom_max cylinder_max mesh_max speed_max\n".into(),
            log: String::new(),
            steps_run: 0,
            atom_steps: 0,
            loop_wall_s: 0.0,
            deadline,
            bounds,
            vtk_dir: None,
        }
    }

    /// Print a marker line to the stage log.
    pub fn say(&mut self, line: &str) {
        self.log.push_str(line);
        self.log.push('\n');
    }

    /// Run `n` steps with `stepper`, printing rows as the decks do.
    pub fn advance(&mut self, n: u64, stepper: &mut impl Stepper<C>) -> Result<(), Stop> {
        let started = Instant::now();
        let (print_every, figures_every, window) = (self.common.print_every, self.common.figures_every, self.common.window);
        for _ in 0..n {
            stepper.before(&mut self.sys);
            self.sys.step();
            self.time_s += self.sys.integrator.dt;
            self.steps_run += 1;
            self.atom_steps += self.sys.particles.len() as u64;
            let step = self.sys.step;
            stepper.after(&self.sys, step);
            if step.is_multiple_of(print_every) {
                let row = stepper.row(&self.sys, self.phase);
                let _ = write!(self.series, "{step} {:e}", self.time_s);
                for x in row {
                    let _ = write!(self.series, " {x:e}");
                }
                self.series.push('\n');
            }
            if step.is_multiple_of(figures_every) {
                self.figures_row(step)?;
            }
            if let Some(dir) = self.vtk_dir.as_deref().filter(|_| step.is_multiple_of(window)) {
                super::vtk::write(&self.sys, dir).map_err(|e| Stop::Error(format!("{}: {e}", dir.display())))?;
            }
            if step.is_multiple_of(window) && Instant::now() > self.deadline {
                self.loop_wall_s += started.elapsed().as_secs_f64();
                return Err(Stop::Timeout);
            }
        }
        self.loop_wall_s += started.elapsed().as_secs_f64();
        Ok(())
    }

    /// One row of the numerical figures; checks the state is finite and in the domain.
    fn figures_row(&mut self, step: u64) -> Result<(), Stop> {
        let p = &self.sys.particles;
        let r_cyl = self.common.vessel_radius;
        let (mut bottom, mut cylinder) = (f64::MIN, f64::MIN);
        let mut lost = 0u64;
        for k in 0..p.len() {
            let (x, r) = (p.x[k], p.radius[k]);
            if ![x.x, x.y, x.z, p.v[k].x, p.v[k].y, p.v[k].z].iter().all(|c| c.is_finite()) {
                return Err(Stop::NonFinite(format!("particle {k} has a non-finite position or velocity at step {step}")));
            }
            if x.x.abs() > self.bounds.0 || x.y.abs() > self.bounds.0 || x.z < -self.bounds.0 || x.z > self.bounds.1 {
                lost += 1;
            }
            bottom = bottom.max(r - x.z);
            cylinder = cylinder.max(r + x.x.hypot(x.y) - r_cyl);
        }
        if lost > 0 {
            return Err(Stop::Lost(lost, format!("{lost} particle(s) left the domain by step {step}")));
        }
        let empty = -1e20;
        let (pmax, pmean) = self.sys.pair_overlaps_m().unwrap_or((empty, 0.0));
        let mesh = self.tool.and_then(|t| self.sys.walls[t].max_overlap_m()).unwrap_or(empty);
        let _ = writeln!(
            self.figures,
            "{step} {} {:e} {pmax:e} {pmean:e} {:e} {:e} {mesh:e} {:e}",
            p.len(),
            p.kinetic_energy(),
            if p.is_empty() { empty } else { bottom },
            if p.is_empty() { empty } else { cylinder },
            p.max_speed()
        );
        Ok(())
    }

    /// The FT4 split: remove the particles above the rim (`Top`: reaching
    /// above it, centre + radius > H; `Centre`: centres above it).
    pub fn split(&mut self, rule: SplitRule) -> usize {
        let h = self.common.vessel_height;
        let p = &self.sys.particles;
        let keep: Vec<bool> = (0..p.len())
            .map(|k| match rule {
                SplitRule::Top => p.x[k].z + p.radius[k] <= h,
                SplitRule::Centre => p.x[k].z <= h,
            })
            .collect();
        self.sys.remove_particles(&keep)
    }

    /// The highest particle centre [m] (LIGGGHTS `bound(all,zmax)`).
    pub fn z_top(&self) -> f64 {
        self.sys.particles.highest_centre_m()
    }

    /// Write series, figures and log into `dir`.
    pub fn write_outputs(&self, dir: &Path) -> std::io::Result<()> {
        crate::util::write_atomic(&dir.join(SERIES_FILE), self.series.as_bytes())?;
        crate::util::write_atomic(&dir.join(FIGURES_FILE), self.figures.as_bytes())?;
        crate::util::write_atomic(&dir.join(super::LOG), self.log.as_bytes())
    }
}

/// One particle of a saved state.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct SavedParticle {
    x: Vec3,
    v: Vec3,
    omega: Vec3,
    radius: f64,
    density: f64,
}

/// One particle pair's contact history; the cohesion model's part as its
/// own value, so a stage with another model starts that part afresh.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct SavedContact {
    i: u32,
    j: u32,
    shear: Vec3,
    cohesion: serde_json::Value,
}

/// One wall contact's history, as [`SavedContact`] with the wall element
/// (0 for a primitive, the triangle for a mesh) in place of a partner.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct SavedWallContact {
    particle: u32,
    element: u32,
    shear: Vec3,
    cohesion: serde_json::Value,
}

/// A history's cohesion part as JSON, so a stage with another model
/// starts that part afresh.
fn cohesion_json<H: Serialize>(cohesion: H) -> serde_json::Value {
    serde_json::to_value(cohesion).unwrap_or(serde_json::Value::Null)
}

/// The history saved as `shear` and `cohesion` ([`cohesion_json`]); a
/// cohesion part of another model reads as a new contact's.
fn history_of<H: serde::de::DeserializeOwned + Default>(shear: Vec3, cohesion: &serde_json::Value) -> ContactHistory<H> {
    ContactHistory { shear, cohesion: serde_json::from_value(cohesion.clone()).unwrap_or_default() }
}

impl SavedWallContact {
    fn all_of<C: Cohesion>(wall: &crate::dem::walls::Wall<C>) -> Vec<SavedWallContact> {
        let saved = |(particle, element, h): (u32, u32, ContactHistory<C::History>)| SavedWallContact { particle, element, shear: h.shear, cohesion: cohesion_json(h.cohesion) };
        wall.contact_histories().into_iter().map(saved).collect()
    }

    /// The histories of `contacts` of particles below `n`, particle k
    /// renumbered to `renumber(k)`.
    fn histories<H: serde::de::DeserializeOwned + Default>(contacts: &[SavedWallContact], n: u32, renumber: impl Fn(u32) -> u32) -> Vec<(u32, u32, ContactHistory<H>)> {
        contacts.iter().filter(|c| c.particle < n).map(|c| (renumber(c.particle), c.element, history_of(c.shear, &c.cohesion))).collect()
    }
}

/// Where a tool a stage hands on stands: raised by `z_m` [m] and turned by
/// `angle_rad` about the vessel axis from its mesh file's place.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ToolPlace {
    pub z_m: f64,
    pub angle_rad: f64,
}

/// What a native stage hands on to the stages that start from it: the
/// particles, their pair contacts with history, the step and the time,
/// the place of a tool that stays (the shear head), and the histories of
/// the contacts with the vessel's walls and with that tool. LIGGGHTS'
/// restart keeps the same: a wall issued again with the same fix id, as
/// the decks issue the vessel walls and the head, takes its contacts'
/// histories back (measured on Debian's 3.8 for a primitive and a mesh
/// wall: the steps after `read_restart` are bit for bit those of the run
/// that went on).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedState {
    /// What wrote it (`ft4cal native`), so a LIGGGHTS restart is not mistaken for one.
    format: String,
    pub step: u64,
    pub time_s: f64,
    particles: Vec<SavedParticle>,
    contacts: Vec<SavedContact>,
    #[serde(default)]
    pub tool: Option<ToolPlace>,
    /// Per primitive wall (the vessel's floor and cylinder, in wall order).
    #[serde(default)]
    vessel_contacts: Vec<Vec<SavedWallContact>>,
    /// The tool that stays, when there is one.
    #[serde(default)]
    tool_contacts: Vec<SavedWallContact>,
}

const STATE_FORMAT: &str = "ft4cal native state 1";

impl SavedState {
    /// The state of `sys` at simulated time `time_s`, with the place of a
    /// tool that stays and its wall index in `sys`.
    pub fn of<C: Cohesion>(sys: &System<C>, time_s: f64, tool: Option<(ToolPlace, usize)>) -> SavedState {
        let p = &sys.particles;
        let particles = (0..p.len()).map(|k| SavedParticle { x: p.x[k], v: p.v[k], omega: p.omega[k], radius: p.radius[k], density: p.density[k] }).collect();
        let contacts = sys
            .pair_histories()
            .into_iter()
            .map(|((i, j), h)| SavedContact { i, j, shear: h.shear, cohesion: cohesion_json(h.cohesion) })
            .collect();
        let vessel_contacts = sys.walls.iter().filter(|w| !w.is_mesh()).map(SavedWallContact::all_of).collect();
        let tool_contacts = tool.and_then(|(_, w)| sys.walls.get(w)).map(SavedWallContact::all_of).unwrap_or_default();
        SavedState { format: STATE_FORMAT.into(), step: sys.step, time_s, particles, contacts, tool: tool.map(|(place, _)| place), vessel_contacts, tool_contacts }
    }

    /// The histories of the contacts with the tool that stays, for its
    /// wall in the stage that starts from this state, whose particle `k`
    /// was this state's particle `order[k]` (see [`System::sort_spatially`]).
    pub fn tool_histories<H: serde::de::DeserializeOwned + Default>(&self, order: &[usize]) -> Vec<(u32, u32, ContactHistory<H>)> {
        let new_of = crate::dem::neighbor::new_indices(order);
        SavedWallContact::histories(&self.tool_contacts, self.particles.len() as u32, |k| new_of[k as usize])
    }

    /// Put the particles, their contacts and their contacts with the
    /// vessel's walls into `sys` (no particles, its vessel walls built),
    /// with its step.
    pub fn load_into<C: Cohesion>(&self, sys: &mut System<C>) -> Result<(), String> {
        for s in &self.particles {
            sys.add_particle(ParticleInit { x: s.x, v: s.v, omega: s.omega, radius_m: s.radius, density_kg_m3: s.density }).map_err(|e| e.to_string())?;
        }
        sys.step = self.step;
        let n = self.particles.len() as u32;
        let pairs = self
            .contacts
            .iter()
            .filter(|c| c.i < c.j && c.j < n)
            .map(|c| ((c.i, c.j), history_of(c.shear, &c.cohesion)))
            .collect();
        sys.restore_pair_histories(pairs);
        for (wall, saved) in sys.walls.iter_mut().filter(|w| !w.is_mesh()).zip(&self.vessel_contacts) {
            wall.restore_contact_histories(SavedWallContact::histories(saved, n, |k| k));
        }
        Ok(())
    }

    /// Write it to `path` (atomically).
    pub fn write(&self, path: &Path) -> Result<(), String> {
        let text = serde_json::to_vec(self).map_err(|e| e.to_string())?;
        crate::util::write_atomic(path, &text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Read the state a native stage wrote at `path`.
    pub fn read(path: &Path) -> Result<SavedState, String> {
        let text = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let s: SavedState = serde_json::from_slice(&text).map_err(|e| format!("{}: not a native engine's state ({e}); was it written by LIGGGHTS? Run every stage with the same --runner", path.display()))?;
        if s.format != STATE_FORMAT {
            return Err(format!("{}: state format `{}`, this ft4cal reads `{STATE_FORMAT}`", path.display(), s.format));
        }
        Ok(s)
    }
}

/// Settle with the window-mean kinetic energy test of the decks: whole
/// windows until the mean is below `settle_ke` [J], at most `max_windows`
/// (then `FT4CAL capped settle`).
pub fn settle<C: Cohesion, S: Stepper<C> + KineticMean>(run: &mut StageRun<C>, stepper: &mut S, settle_ke: f64, max_windows: u64) -> Result<(), Stop> {
    for n in 1..=max_windows {
        run.advance(run.common.window, stepper)?;
        let ke = stepper.take_ke();
        run.say(&format!("FT4CAL window settle {n} ke={ke:e}"));
        if ke < settle_ke {
            return Ok(());
        }
    }
    run.say("FT4CAL capped settle");
    Ok(())
}

/// A stepper that keeps the window mean of the kinetic energy.
pub trait KineticMean {
    /// The mean since the last call [J].
    fn take_ke(&mut self) -> f64;
}

/// The stepper of the settling stages: kinetic energy sampled every
/// `sample_every` steps; rows `atoms mass ke ztop phase`.
pub struct Settling {
    pub sample_every: u64,
    pub ke: WindowMean,
}

impl KineticMean for Settling {
    fn take_ke(&mut self) -> f64 {
        self.ke.take()
    }
}

impl<C: Cohesion> Stepper<C> for Settling {
    fn after(&mut self, sys: &System<C>, step: u64) {
        if step.is_multiple_of(self.sample_every) {
            self.ke.add(sys.particles.kinetic_energy());
        }
    }

    fn row(&self, sys: &System<C>, phase: f64) -> Vec<f64> {
        let p = &sys.particles;
        vec![p.len() as f64, p.mass.iter().sum(), p.kinetic_energy(), p.highest_centre_m(), phase]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::material::{Elastic, PairCoefficients};
    use crate::dem::model::cohesion::Sjkr2;

    /// The floor's contacts come back with their springs loaded: a sphere
    /// pushed sideways on the floor, below the Coulomb limit, saved after
    /// 500 steps and loaded into a fresh system, has the same wall
    /// histories there (as LIGGGHTS' restart keeps them), not new ones.
    #[test]
    fn a_saved_state_carries_the_vessel_walls_springs() {
        use crate::dem::contact::sphere_plane::Plane;
        use crate::dem::system::AddedForce;
        use crate::dem::walls::{Wall, WallShape};
        let m = Elastic::new(25e6, 0.3).unwrap();
        let law = crate::dem::contact::ContactLaw::new(PairCoefficients::new(m, m, 0.3, 0.3).unwrap(), Sjkr2::new(2e4).unwrap());
        let vessel = || {
            let mut sys = System::new(law, 1e-7).unwrap();
            sys.walls.push(Wall::new(WallShape::Plane(Plane::new(2, 0.0)), law));
            sys
        };
        let mut sys = vessel();
        sys.add_particle(ParticleInit { x: Vec3::new(0.0, 0.0, 1e-4 - 1.4e-7), v: Vec3::ZERO, omega: Vec3::ZERO, radius_m: 1e-4, density_kg_m3: 1540.0 }).unwrap();
        sys.add_force(AddedForce { particle: 0, base_n: Vec3::new(1e-6, 0.0, -1e-5), amplitude_n: Vec3::ZERO, angular_per_step: 0.0 }).unwrap();
        for _ in 0..500 {
            sys.step();
        }
        let before = sys.walls[0].contact_histories();
        assert_eq!(before.len(), 1);
        assert!(before[0].2.shear.norm() > 1e-9, "a loaded spring: {:?}", before[0].2);
        let saved = SavedState::of(&sys, 0.0, None);
        let mut again = vessel();
        saved.load_into(&mut again).unwrap();
        again.setup();
        assert_eq!(again.walls[0].contact_histories(), before);
    }

    /// A saved state reads back to the same particles and contacts, bit
    /// for bit (JSON with round-trip floats), and a LIGGGHTS restart is
    /// refused with what to do.
    #[test]
    fn a_saved_state_reads_back_bit_for_bit() {
        let m = Elastic::new(25e6, 0.3).unwrap();
        let law = crate::dem::contact::ContactLaw::new(PairCoefficients::new(m, m, 0.5, 0.3).unwrap(), Sjkr2::new(2e4).unwrap());
        let mut sys = System::new(law, 1e-7).unwrap();
        for k in 0..3 {
            let x = Vec3::new(1.9e-4 * k as f64, 1e-6 / 3.0, 0.0);
            sys.add_particle(ParticleInit { x, v: Vec3::new(0.01 * k as f64, -0.02, 0.0), omega: Vec3::ZERO, radius_m: 1e-4, density_kg_m3: 1540.0 }).unwrap();
        }
        for _ in 0..50 {
            sys.step();
        }
        let saved = SavedState::of(&sys, 1.0 / 3.0, Some((ToolPlace { z_m: 0.1, angle_rad: -2.0 / 3.0 }, 0)));
        assert_eq!(saved.contacts.len(), 2, "two touching pairs");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.restart");
        saved.write(&path).unwrap();
        let back = SavedState::read(&path).unwrap();
        assert_eq!(serde_json::to_string(&back).unwrap(), serde_json::to_string(&saved).unwrap());
        let mut again = System::new(law, 1e-7).unwrap();
        back.load_into(&mut again).unwrap();
        assert_eq!((again.particles.x.clone(), again.step), (sys.particles.x.clone(), sys.step));
        std::fs::write(&path, b"LammpS RestartT\x00binary").unwrap();
        let e = SavedState::read(&path).unwrap_err();
        assert!(e.contains("same --runner"), "{e}");
    }
}
