//! `plan.svg`: seed scatter against bed size, one log-log panel per
//! response: the measured SD at each size, the fitted a·N^(−1/2), and for a
//! response with a `--cv` target the SD one run may have, c·|ȳ|.

use super::figures::{FigureError, write_svg};
use crate::plan::Plan;
use plotters::prelude::*;
use std::path::Path;

/// Draw `plan`'s scatter panels into `path`.
pub fn scatter_against_size(path: &Path, plan: &Plan) -> Result<(), FigureError> {
    let keys: Vec<_> = plan.responses.keys().copied().collect();
    if keys.is_empty() {
        return Err(FigureError { path: path.to_path_buf(), message: "no response measured at every size".into() });
    }
    let cols = keys.len().min(3);
    let rows = keys.len().div_ceil(cols);
    let (nmin, nmax) = (plan.sizes[0] as f64, *plan.sizes.last().expect("two sizes") as f64);
    let planned = plan.options.iter().map(|o| o.particles as f64);
    let (x0, x1) = (planned.clone().fold(nmin, f64::min) / 1.5, planned.fold(nmax, f64::max) * 1.5);
    write_svg(path, (340 * cols as u32, 300 * rows as u32 + 40), |root| {
        let title = format!("Seed scatter against bed size ({}, {} seeds per size)", plan.scene, plan.seeds.len());
        let root = root.titled(&title, ("sans-serif", 16)).map_err(|e| e.to_string())?;
        for (key, area) in keys.iter().zip(root.split_evenly((rows, cols))) {
            let r = &plan.responses[key];
            let law = |n: f64| r.law.coefficient / n.sqrt();
            let target = plan.targets.iter().find(|t| t.key == *key).map(|t| t.cv * r.sizes.last().map_or(0.0, |s| s.mean.abs()));
            let ys = r.sizes.iter().map(|s| s.sd).chain([law(x0), law(x1)]).chain(target).filter(|y| *y > 0.0);
            let (y0, y1) = ys.fold((f64::INFINITY, 0.0f64), |(a, b), y| (a.min(y), b.max(y)));
            if !y0.is_finite() {
                continue;
            }
            let verdict = r.law.p.map_or("law untested".into(), |p| format!("p = {p:.2}"));
            let mut c = ChartBuilder::on(&area)
                .margin(8)
                .caption(format!("{} [{}], {verdict}", key.as_str(), r.unit), ("sans-serif", 12))
                .x_label_area_size(30)
                .y_label_area_size(56)
                .build_cartesian_2d((x0..x1).log_scale(), (y0 / 1.5..y1 * 1.5).log_scale())
                .map_err(|e| e.to_string())?;
            c.configure_mesh().x_labels(4).y_labels(4).x_desc("particles").y_desc("SD of one run").draw().map_err(|e| e.to_string())?;
            let line: Vec<(f64, f64)> = (0..=40).map(|i| x0 * (x1 / x0).powf(i as f64 / 40.0)).map(|n| (n, law(n))).collect();
            c.draw_series(LineSeries::new(line, RED.stroke_width(2))).map_err(|e| e.to_string())?;
            if let Some(t) = target.filter(|t| *t > 0.0) {
                c.draw_series(DashedLineSeries::new(vec![(x0, t), (x1, t)], 6, 4, BLACK.mix(0.5).into())).map_err(|e| e.to_string())?;
            }
            c.draw_series(r.sizes.iter().filter(|s| s.sd > 0.0).map(|s| Circle::new((s.particles as f64, s.sd), 5, BLUE.filled()))).map_err(|e| e.to_string())?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use crate::plan::{CvTarget, PlanRequest, PlanRun, make_plan};
    use crate::engine::RunStatus;
    use crate::responses::ResponseKey;

    /// One panel per measured response, a dot per size and the target line.
    #[test]
    fn one_panel_per_response_with_its_sizes() {
        let run = |n: usize, seed: u64, tau: f64, slope: f64| PlanRun {
            particles: n,
            seed,
            status: RunStatus::Ok,
            bed_particles: n as u64,
            core_seconds: n as f64,
            atom_steps: 1e3 * n as f64,
            responses: [(ResponseKey::PreShearStress, tau), (ResponseKey::YieldSlope, slope)].into(),
            failures: Vec::new(),
        };
        let runs = vec![run(1000, 1, 1.8, 0.5), run(1000, 2, 2.2, 0.55), run(2000, 1, 1.9, 0.52), run(2000, 2, 2.1, 0.5)];
        let req = PlanRequest { sizes: vec![1000, 2000], seeds: 2, targets: vec![CvTarget { key: ResponseKey::PreShearStress, cv: 0.05 }], max_seeds: 2 };
        let plan = make_plan("smoke", "liggghts", &req, runs).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("plan.svg");
        super::scatter_against_size(&path, &plan).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.contains("pre_shear_stress [kPa]") && svg.contains("yield_slope [-]"), "one panel each");
        assert!(svg.matches("<circle").count() >= 4, "a dot per size and response");
    }
}
