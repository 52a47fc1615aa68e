//! Tools natively: a mesh read from the plan's STL, put in the vessel, and
//! the normal-stress controller and hold loop of `common/tool.tera` and
//! `common/macros.tera` (`hold`), term by term.

use super::params::{Common, Scale, Steadiness, Tool, WindowQuantity};
use super::stage::{StageRun, Stepper, Stop, WindowMean};
use crate::dem::contact::ContactLaw;
use crate::dem::contact::sphere_triangle::Triangle;
use crate::dem::mesh::Mesh;
use crate::dem::model::cohesion::Cohesion;
use crate::dem::walls::{AxialMotion, Wall, WallShape};
use crate::dem::{System, Vec3};

/// The triangles of an ASCII STL as ft4cal writes it (`deck::mesh::to_stl`):
/// every `vertex x y z` line, three per facet. The same 9-digit text
/// LIGGGHTS reads.
pub fn triangles(stl: &str) -> Result<Vec<Triangle>, String> {
    let mut corners: Vec<Vec3> = Vec::new();
    for (n, line) in stl.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some("vertex") {
            continue;
        }
        let xyz: Vec<f64> = words.map(str::parse::<f64>).collect::<Result<_, _>>().map_err(|e| format!("STL line {}: {e}", n + 1))?;
        let [x, y, z] = xyz[..] else { return Err(format!("STL line {}: a vertex needs 3 coordinates", n + 1)) };
        corners.push(Vec3::new(x, y, z));
    }
    if corners.is_empty() || !corners.len().is_multiple_of(3) {
        return Err(format!("STL with {} vertices: not whole triangles", corners.len()));
    }
    corners.chunks(3).map(|c| Triangle::new(c[0], c[1], c[2]).map_err(|e| e.to_string())).collect()
}

/// Add the mesh `stl`, turned by `angle` [rad] about the vessel axis and
/// raised by `dz` [m] (the decks' `move 0 0 dz`), to `sys` with `law`;
/// returns its wall index.
pub fn add_mesh<C: Cohesion>(sys: &mut System<C>, stl: &str, dz: f64, angle: f64, law: ContactLaw<C>) -> Result<usize, Stop> {
    let mut mesh = Mesh::new(triangles(stl).map_err(Stop::Error)?).map_err(|e| Stop::Error(e.to_string()))?;
    mesh.move_axially(dz, angle);
    sys.walls.push(Wall::new(WallShape::Mesh(mesh), law));
    Ok(sys.walls.len() - 1)
}

/// Put the tool `tool` (mesh `stl`) its gap above the highest particle
/// centre, as the decks do (`move 0 0 z0`), under the controller.
pub fn place<C: Cohesion>(run: &mut StageRun<C>, tool: &Tool, stl: &str, law: ContactLaw<C>) -> Result<Controller, Stop> {
    let z0 = run.z_top() + tool.gap;
    let wall = add_mesh(&mut run.sys, stl, z0, 0.0, law)?;
    run.tool = Some(wall);
    Ok(Controller::new(&run.common, wall, tool, z0, 0.0))
}

/// How a tool turns about the vessel axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spin {
    /// Not at all.
    Still,
    /// At ω [rad/s].
    At(f64),
    /// From 0 to ω linearly over `steps` steps from step `from`, then at ω
    /// (the yield decks' spin-up).
    Ramp { omega: f64, from: u64, steps: u64 },
    /// Turned back under a torque controller, ω = −clamp(ω_pre·T_z/T_ref, ±ω_pre)
    /// (the pre-shear's relaxation).
    Relax { omega: f64, tz_ref: f64 },
}

/// The normal-stress controller of `common/tool.tera` (a PI on the
/// instantaneous force): e = (σ_t − σ)/σ_s with σ_s = max(σ_t, σ_scale),
/// e_c = e·[|σ_t − σ| < 0.2 σ_t] integrated from the hold's start,
/// v_z = −clamp(g·(e + Σe_c·dt/T_i) + v_a·[σ < σ_t/2], ±v_a); and the
/// tool's spin. Window means of F_z, T_z and the height are sampled every
/// `sample_every` steps.
#[derive(Debug, Clone)]
pub struct Controller {
    /// The tool's wall index, and its area [m²].
    pub wall: usize,
    pub area_m2: f64,
    pub radius_m: f64,
    pub torque_factor: f64,
    /// Whether the series has the height column.
    pub track_z: bool,
    gain_m_s: f64,
    stress_scale_pa: f64,
    integral_s: f64,
    dt_s: f64,
    /// The set point [Pa] and the approach speed [m/s].
    pub target_pa: f64,
    pub vmax_m_s: f64,
    /// Σ e_c since the hold began.
    integral: f64,
    /// The tool's place: height above its mesh file's [m] and turn [rad].
    pub z_m: f64,
    pub angle_rad: f64,
    pub spin: Spin,
    /// The spin of the current step [rad/s].
    pub omega_rad_s: f64,
    pub sample_every: u64,
    /// The mean T_z of the last window taken [N m].
    pub last_tz_n_m: f64,
    fz: WindowMean,
    tz: WindowMean,
    zw: WindowMean,
}

/// Window means of one tool window.
#[derive(Debug, Clone, Copy)]
pub struct ToolWindow {
    /// σ = F_z/(πR²) [Pa], τ = k|T_z|/R³ [Pa] and the height [m].
    pub sigma_pa: f64,
    pub tau_pa: f64,
    pub z_m: f64,
}

impl Controller {
    /// The controller of the tool in wall `wall` placed at height `z_m`
    /// and turned by `angle_rad`.
    pub fn new(c: &Common, wall: usize, tool: &Tool, z_m: f64, angle_rad: f64) -> Controller {
        Controller {
            wall,
            area_m2: std::f64::consts::PI * tool.radius * tool.radius,
            radius_m: tool.radius,
            torque_factor: tool.torque_factor,
            track_z: tool.track_z,
            gain_m_s: c.gain,
            stress_scale_pa: c.stress_scale,
            integral_s: c.integral_time,
            dt_s: c.dt,
            target_pa: 0.0,
            vmax_m_s: 0.0,
            integral: 0.0,
            z_m,
            angle_rad,
            spin: Spin::Still,
            omega_rad_s: 0.0,
            sample_every: c.sample_every,
            last_tz_n_m: f64::NAN,
            fz: WindowMean::default(),
            tz: WindowMean::default(),
            zw: WindowMean::default(),
        }
    }

    /// A new set point: the integral starts afresh (the decks' `hold` resets it).
    pub fn set(&mut self, target_pa: f64, vmax_m_s: f64) {
        (self.target_pa, self.vmax_m_s, self.integral) = (target_pa, vmax_m_s, 0.0);
    }

    /// The window means, and start the next window.
    pub fn take(&mut self) -> ToolWindow {
        let (fz, tz, z) = (self.fz.take(), self.tz.take(), self.zw.take());
        self.last_tz_n_m = tz;
        ToolWindow { sigma_pa: fz / self.area_m2, tau_pa: self.torque_factor * tz.abs() / self.radius_m.powi(3), z_m: z }
    }

    /// The spin at step `step` given the torque `tz` [N m] of the last force pass.
    fn omega_at(&self, step: u64, tz: f64) -> f64 {
        match self.spin {
            Spin::Still => 0.0,
            Spin::At(w) => w,
            Spin::Ramp { omega, from, steps } => {
                let done = step.saturating_sub(from);
                if done >= steps { omega } else { omega * (done as f64 / steps as f64) }
            }
            Spin::Relax { omega, tz_ref } => (-omega * tz / tz_ref).clamp(-omega, omega),
        }
    }
}

impl<C: Cohesion> Stepper<C> for Controller {
    fn before(&mut self, sys: &mut System<C>) {
        let load = sys.walls[self.wall].load();
        let sigma = load.force_n.z / self.area_m2;
        let t = self.target_pa;
        let scale = if t > self.stress_scale_pa { t } else { self.stress_scale_pa };
        let e = (t - sigma) / scale;
        self.integral += if (t - sigma).abs() < 0.2 * t { e } else { 0.0 };
        let approach = if sigma < 0.5 * t { self.vmax_m_s } else { 0.0 };
        let v = self.gain_m_s * (e + self.integral * self.dt_s / self.integral_s) + approach;
        let vz = -v.clamp(-self.vmax_m_s, self.vmax_m_s);
        // The step about to run is step + 1 (LAMMPS counts it before the moves).
        self.omega_rad_s = self.omega_at(sys.step + 1, load.torque_n_m.z);
        self.z_m += vz * self.dt_s;
        self.angle_rad += self.omega_rad_s * self.dt_s;
        let _ = sys.walls[self.wall].set_motion(AxialMotion { vz_m_s: vz, omega_rad_s: self.omega_rad_s });
    }

    fn after(&mut self, sys: &System<C>, step: u64) {
        if step.is_multiple_of(self.sample_every) {
            let l = sys.walls[self.wall].load();
            self.fz.add(l.force_n.z);
            self.tz.add(l.torque_n_m.z);
            self.zw.add(self.z_m);
        }
    }

    fn row(&self, sys: &System<C>, phase: f64) -> Vec<f64> {
        let l = sys.walls[self.wall].load();
        let mut row = vec![self.target_pa, l.force_n.z, l.torque_n_m.z];
        if self.track_z {
            row.push(self.z_m);
        }
        row.extend([self.omega_rad_s, phase]);
        row
    }
}

/// The series columns of a tool stage (`common/tool.tera`).
pub fn columns(track_z: bool) -> &'static str {
    if track_z { "target_pa fz tz z omega phase" } else { "target_pa fz tz omega phase" }
}

/// The least-squares drift over the span of `m` (oldest first, at least
/// two windows): the slope of the line through (i, m_i) times the span
/// n − 1 (`macros.tera`, `hold`).
pub fn drift(m: &[f64]) -> f64 {
    let index: Vec<f64> = (0..m.len()).map(|i| i as f64).collect();
    crate::responses::stats::fit_line("window means", &index, m).map_or(f64::NAN, |f| f.slope * (m.len() - 1) as f64)
}

/// How long a hold may and must run, in windows.
#[derive(Debug, Clone, Copy)]
pub struct HoldLimits {
    /// The cap (then `FT4CAL capped <label>`).
    pub max_windows: u64,
    /// No window before this one ends the hold.
    pub min_windows: u64,
    /// Windows the steadiness tests span.
    pub span: usize,
}

/// Hold the set point already given to `ctl` (`hold` of `macros.tera`):
/// whole windows until the window-mean σ is within the tolerance of it in
/// the last `span` windows and every `steady` quantity's drift over them
/// is below its tolerance × scale.
pub fn hold<C: Cohesion>(run: &mut StageRun<C>, ctl: &mut Controller, label: &str, steady: &[Steadiness], limits: HoldLimits) -> Result<(), Stop> {
    let (tol, window) = (run.common.setpoint_tolerance, run.common.window);
    let span = if steady.is_empty() { 1 } else { limits.span.max(2) };
    let (mut errors, mut taus, mut heights) = (Vec::new(), Vec::new(), Vec::new());
    for n in 1..=limits.max_windows {
        run.advance(window, ctl)?;
        let w = ctl.take();
        run.say(&format!("FT4CAL window {label} {n} sigma={:e} tau={:e}", w.sigma_pa, w.tau_pa));
        errors.push((w.sigma_pa - ctl.target_pa).abs() / ctl.target_pa);
        taus.push(w.tau_pa);
        heights.push(w.z_m);
        let last = errors.len().saturating_sub(span);
        let mut steady_now = errors.len() >= span;
        for s in steady {
            let series = match s.q {
                WindowQuantity::Height => &heights[last..],
                WindowQuantity::Tau => &taus[last..],
            };
            let scale = match s.scale {
                Scale::Value(v) => v,
                Scale::CurrentTau => w.tau_pa.abs(),
            };
            steady_now &= drift(series).abs() < s.tol * scale;
        }
        if steady_now && errors[last..].iter().all(|e| *e < tol) && n >= limits.min_windows {
            return Ok(());
        }
    }
    run.say(&format!("FT4CAL capped {label}"));
    Ok(())
}

/// One window flagged `phase` in the series (`measure` of `macros.tera`).
pub fn measure<C: Cohesion>(run: &mut StageRun<C>, ctl: &mut Controller, label: &str, phase: f64) -> Result<(), Stop> {
    run.phase = phase;
    run.advance(run.common.window, ctl)?;
    let w = ctl.take();
    run.say(&format!("FT4CAL measured {label} sigma={:e} tau={:e}", w.sigma_pa, w.tau_pa));
    run.phase = 0.0;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The drift is the least-squares slope times the span: a line rising
    /// by 1 per window over 3 windows drifts by 2; a constant does not.
    #[test]
    fn drift_is_the_least_squares_rise_over_the_span() {
        assert!((drift(&[1.0, 2.0, 3.0]) - 2.0).abs() < 1e-12);
        assert!((drift(&[5.0, 6.0, 7.0, 8.0, 9.0]) - 4.0).abs() < 1e-12);
        assert_eq!(drift(&[4.0, 4.0, 4.0]), 0.0);
    }

    #[test]
    fn stl_triangles_are_read_and_moved() {
        use crate::dem::material::{Elastic, PairCoefficients};
        let stl = crate::deck::mesh::to_stl("disc", &crate::deck::mesh::disc(0.01, 0.0, 1, false));
        assert_eq!(triangles(&stl).unwrap().len(), 6);
        let m = Elastic::new(25e6, 0.3).unwrap();
        let law = ContactLaw::new(PairCoefficients::new(m, m, 0.5, 0.3).unwrap(), crate::dem::model::cohesion::NoCohesion);
        let mut sys = System::new(law, 1e-7).unwrap();
        let w = add_mesh(&mut sys, &stl, 0.005, 0.0, law).unwrap();
        let WallShape::Mesh(mesh) = &sys.walls[w].shape else { panic!("a mesh wall") };
        assert!(mesh.triangles().iter().flat_map(|t| t.corners).all(|c| (c.z - 0.005).abs() < 1e-12));
        assert!(triangles("solid x\n  vertex 1 2\n").unwrap_err().contains("3 coordinates"));
    }
}
