//! Tools natively: a mesh read from the plan's STL, put in the vessel, and
//! the normal-stress controller and hold loop of `common/tool.tera` and
//! `common/macros.tera` (`hold`), term by term.

use super::params::{Common, Steadiness};
use super::stage::{StageRun, Stepper, Stop, WindowMean};
use crate::dem::contact::ContactLaw;
use crate::dem::contact::sphere_triangle::Triangle;
use crate::dem::mesh::Mesh;
use crate::dem::model::cohesion::Cohesion;
use crate::dem::walls::{AxialMotion, Wall, WallShape};
use crate::dem::{System, Vec3};

/// The triangles of an ASCII STL as ft4cal writes it (`deck::mesh::to_stl`):
/// every `vertex x y z` line, three per facet, shifted up by `dz` [m] (the
/// decks' `move 0 0 dz`). The same 9-digit text LIGGGHTS reads.
pub fn triangles(stl: &str, dz: f64) -> Result<Vec<Triangle>, String> {
    let mut corners: Vec<Vec3> = Vec::new();
    for (n, line) in stl.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some("vertex") {
            continue;
        }
        let xyz: Vec<f64> = words.map(str::parse::<f64>).collect::<Result<_, _>>().map_err(|e| format!("STL line {}: {e}", n + 1))?;
        let [x, y, z] = xyz[..] else { return Err(format!("STL line {}: a vertex needs 3 coordinates", n + 1)) };
        corners.push(Vec3::new(x, y, z + dz));
    }
    if corners.is_empty() || !corners.len().is_multiple_of(3) {
        return Err(format!("STL with {} vertices: not whole triangles", corners.len()));
    }
    corners.chunks(3).map(|c| Triangle::new(c[0], c[1], c[2]).map_err(|e| e.to_string())).collect()
}

/// Add the mesh `stl` at height `dz` to `sys` with `law`; returns its wall index.
pub fn add_mesh<C: Cohesion>(sys: &mut System<C>, stl: &str, dz: f64, law: ContactLaw<C>) -> Result<usize, Stop> {
    let mesh = Mesh::new(triangles(stl, dz).map_err(Stop::Error)?).map_err(|e| Stop::Error(e.to_string()))?;
    sys.walls.push(Wall::new(WallShape::Mesh(mesh), law));
    Ok(sys.walls.len() - 1)
}

/// The normal-stress controller of `common/tool.tera` (a PI on the
/// instantaneous force): e = (σ_t − σ)/σ_s with σ_s = max(σ_t, σ_scale),
/// e_c = e·[|σ_t − σ| < 0.2 σ_t] integrated from the hold's start,
/// v_z = −clamp(g·(e + Σe_c·dt/T_i) + v_a·[σ < σ_t/2], ±v_a).
#[derive(Debug, Clone)]
pub struct Controller {
    /// The tool's wall index, and its area [m²].
    pub wall: usize,
    pub area_m2: f64,
    pub radius_m: f64,
    pub torque_factor: f64,
    gain_m_s: f64,
    stress_scale_pa: f64,
    integral_s: f64,
    dt_s: f64,
    /// The set point [Pa] and the approach speed [m/s].
    pub target_pa: f64,
    pub vmax_m_s: f64,
    /// Σ e_c since the hold began.
    integral: f64,
    /// The tool's height above its mesh file's [m], and window means.
    pub z_m: f64,
    pub sample_every: u64,
    fz: WindowMean,
    tz: WindowMean,
    zw: WindowMean,
    pub omega_rad_s: f64,
}

impl Controller {
    /// The controller of the tool in wall `wall` at height `z_m`.
    pub fn new(c: &Common, wall: usize, radius_m: f64, torque_factor: f64, z_m: f64) -> Controller {
        Controller {
            wall,
            area_m2: std::f64::consts::PI * radius_m * radius_m,
            radius_m,
            torque_factor,
            gain_m_s: c.gain,
            stress_scale_pa: c.stress_scale,
            integral_s: c.integral_time,
            dt_s: c.dt,
            target_pa: 0.0,
            vmax_m_s: 0.0,
            integral: 0.0,
            z_m,
            sample_every: c.sample_every,
            fz: WindowMean::default(),
            tz: WindowMean::default(),
            zw: WindowMean::default(),
            omega_rad_s: 0.0,
        }
    }

    /// A new set point: the integral starts afresh (the decks' `hold` resets it).
    pub fn set(&mut self, target_pa: f64, vmax_m_s: f64) {
        (self.target_pa, self.vmax_m_s, self.integral) = (target_pa, vmax_m_s, 0.0);
    }

    /// The window means of σ [Pa], τ [Pa] and the tool height [m], and start the next window.
    pub fn take(&mut self) -> (f64, f64, f64) {
        let (fz, tz, z) = (self.fz.take(), self.tz.take(), self.zw.take());
        (fz / self.area_m2, self.torque_factor * tz.abs() / self.radius_m.powi(3), z)
    }
}

impl<C: Cohesion> Stepper<C> for Controller {
    fn before(&mut self, sys: &mut System<C>) {
        let sigma = sys.walls[self.wall].load().force_n.z / self.area_m2;
        let t = self.target_pa;
        let scale = if t > self.stress_scale_pa { t } else { self.stress_scale_pa };
        let e = (t - sigma) / scale;
        self.integral += if (t - sigma).abs() < 0.2 * t { e } else { 0.0 };
        let approach = if sigma < 0.5 * t { self.vmax_m_s } else { 0.0 };
        let v = self.gain_m_s * (e + self.integral * self.dt_s / self.integral_s) + approach;
        let vz = -v.clamp(-self.vmax_m_s, self.vmax_m_s);
        self.z_m += vz * self.dt_s;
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
        vec![self.target_pa, l.force_n.z, l.torque_n_m.z, self.z_m, self.omega_rad_s, phase]
    }
}

/// The least-squares drift over the span of `m` (oldest first):
/// D = (n−1)·Σ x_i m_i / Σ x_i², x_i = i − (n−1)/2 (`macros.tera`, `hold`).
pub fn drift(m: &[f64]) -> f64 {
    let n = m.len() as f64;
    let half = (n - 1.0) / 2.0;
    let sx2 = n * (n * n - 1.0) / 12.0;
    (n - 1.0) * m.iter().enumerate().map(|(i, v)| (i as f64 - half) * v).sum::<f64>() / sx2
}

/// Hold the set point already given to `ctl` (`hold` of `macros.tera`):
/// whole windows until the window-mean σ is within the tolerance of it in
/// the last `qn` windows and the tool height's drift over them is below
/// each `steady` tolerance × scale; at most `max_windows` (then
/// `FT4CAL capped <label>`).
pub fn hold<C: Cohesion>(run: &mut StageRun<C>, ctl: &mut Controller, label: &str, steady: &[Steadiness], qn: usize) -> Result<(), Stop> {
    let (tol, max_windows, window) = (run.common.setpoint_tolerance, run.common.max_windows, run.common.window);
    let mut errors: Vec<f64> = Vec::new();
    let mut heights: Vec<f64> = Vec::new();
    let qn = if steady.is_empty() { 1 } else { qn.max(2) };
    for n in 1..=max_windows {
        run.advance(window, ctl)?;
        let (sigma, tau, z) = ctl.take();
        run.say(&format!("FT4CAL window {label} {n} sigma={sigma:e} tau={tau:e}"));
        errors.push((sigma - ctl.target_pa).abs() / ctl.target_pa);
        heights.push(z);
        let last = errors.len().saturating_sub(qn);
        let (errs, zs) = (&errors[last..], &heights[last..]);
        let steady_now = steady.iter().all(|s| zs.len() == qn && drift(zs).abs() < s.tol * s.scale);
        if errs.len() == qn && errs.iter().all(|e| *e < tol) && steady_now {
            return Ok(());
        }
    }
    run.say(&format!("FT4CAL capped {label}"));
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
        let stl = crate::deck::mesh::to_stl("disc", &crate::deck::mesh::disc(0.01, 0.0, 1, false));
        let t = triangles(&stl, 0.005).unwrap();
        assert_eq!(t.len(), 6);
        assert!(t.iter().flat_map(|t| t.corners).all(|c| (c.z - 0.005).abs() < 1e-12));
        assert!(triangles("solid x\n  vertex 1 2\n", 0.0).unwrap_err().contains("3 coordinates"));
    }
}
