//! SVG figures of one run, written beside `responses.json`: the yield locus
//! with its Mohr circles, the τ window means of every yield stage, the
//! compressibility curve and the wall yield locus. Stresses in kPa.

use super::figures::{FigureError, padded, write_svg};
use crate::responses::{CompressTest, MohrCircle, ShearTest, WallFrictionTest, YieldDetection};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

const KPA: f64 = 1e3;

/// Upper half of a Mohr circle as a polyline in kPa.
fn semicircle(c: &MohrCircle) -> Vec<(f64, f64)> {
    (0..=90)
        .map(|i| {
            let a = std::f64::consts::PI * i as f64 / 90.0;
            ((c.center_pa + c.radius_pa * a.cos()) / KPA, c.radius_pa * a.sin() / KPA)
        })
        .collect()
}

/// Axes of one figure in data units, with its title and axis names.
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
fn axes<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    title: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    names: (&str, &str),
) -> Result<Chart<'a, 'b>, String> {
    let mut c = ChartBuilder::on(root)
        .margin(12)
        .caption(title, ("sans-serif", 18))
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(x, y)
        .map_err(|e| e.to_string())?;
    c.configure_mesh().x_desc(names.0).y_desc(names.1).draw().map_err(|e| e.to_string())?;
    Ok(c)
}

/// What a yield-locus figure shows, in kPa: the yield points, the
/// pre-shear point, Mohr circles (as polylines), the fitted locus
/// τ = slope·σ + τ0 drawn to `x_end`, and optionally a target locus
/// (slope, τ0, and the target pre-shear point).
pub struct LocusPicture {
    pub points: Vec<(f64, f64)>,
    pub pre: (f64, f64),
    pub circles: Vec<Vec<(f64, f64)>>,
    pub slope: f64,
    pub tau0: f64,
    pub x_end: f64,
    pub title: String,
    pub target: Option<TargetLocus>,
}

/// A target's yield locus: τ = slope·σ + τ0 [kPa], and its pre-shear point.
pub struct TargetLocus {
    pub slope: f64,
    pub tau0: f64,
    pub pre: Option<(f64, f64)>,
}

/// The Mohr circles of a run, from their centres and radii [Pa].
pub fn circle_lines(circles: &[MohrCircle]) -> Vec<Vec<(f64, f64)>> {
    circles.iter().map(semicircle).collect()
}

/// σ–τ plane: yield points, the fitted locus, the pre-shear point and, when
/// the Mohr analysis succeeded, the consolidation and UYS circles.
pub fn shear_locus(path: &Path, t: &ShearTest) -> Result<(), FigureError> {
    let points = t.locus.points.iter().map(|p| (p.normal_stress_pa / KPA, p.shear_stress_pa / KPA)).collect();
    let (sigma_pre, tau_pre) = t.pre_shear_point_pa();
    let pre = (sigma_pre / KPA, tau_pre / KPA);
    let circles = circle_lines(&t.mohr.iter().flat_map(|m| [m.consolidation_circle, m.uys_circle]).collect::<Vec<_>>());
    let (slope, tau0) = (t.locus.slope(), t.locus.intercept_pa() / KPA);
    let title = match &t.mohr {
        Some(m) => format!(
            "Yield locus: τ = {slope:.3}·σ + {tau0:.3} kPa, ffc = {}",
            m.ffc.map_or("∞".to_string(), |f| format!("{f:.2}"))
        ),
        None => format!("Yield locus: τ = {slope:.3}·σ + {tau0:.3} kPa"),
    };
    let x_end = t.mohr.as_ref().map(|m| m.mps_pa / KPA);
    draw_locus(path, &LocusPicture { points, pre, circles, slope, tau0, x_end: x_end.unwrap_or(0.0), title, target: None })
}

/// Draw a [`LocusPicture`]; `x_end` ≤ 0 draws the locus to the largest σ shown.
pub fn draw_locus(path: &Path, p: &LocusPicture) -> Result<(), FigureError> {
    let (slope, tau0) = (p.slope, p.tau0);
    // The loci are drawn from σ = 0 to the MPS (or the largest σ shown);
    // their ends are inside the ranges, since plotters clamps points outside
    // the chart to its border, which would bend the line.
    let target_pre = p.target.as_ref().and_then(|t| t.pre);
    let all = || p.points.iter().chain(std::iter::once(&p.pre)).chain(p.circles.iter().flatten()).chain(target_pre.iter());
    let x_end = if p.x_end > 0.0 { p.x_end } else { all().map(|q| q.0).fold(0.0, f64::max) };
    let line = [(0.0, tau0), (x_end, tau0 + slope * x_end)];
    let target_line: Vec<(f64, f64)> = p.target.as_ref().map_or_else(Vec::new, |t| vec![(0.0, t.tau0), (x_end, t.tau0 + t.slope * x_end)]);
    let xmax = all().chain(&line).chain(&target_line).map(|q| q.0).fold(0.0, f64::max) * 1.08;
    let ymax = all().chain(&line).chain(&target_line).map(|q| q.1).fold(0.0, f64::max) * 1.1;
    write_svg(path, (720, 480), |root| {
        let names = ("normal stress σ [kPa]", "shear stress τ [kPa]");
        let mut c = axes(&root, &p.title, 0f64..xmax.max(1e-9), 0f64..ymax.max(1e-9), names)?;
        c.draw_series(LineSeries::new(line, BLUE.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label("locus (least squares)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLUE));
        if let Some(t) = &p.target {
            let green = RGBColor(0, 140, 60);
            c.draw_series(DashedLineSeries::new(target_line.clone(), 8, 5, green.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(format!("target: τ = {:.3}·σ + {:.3} kPa", t.slope, t.tau0))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], green.stroke_width(2)));
            if let Some(q) = t.pre {
                c.draw_series(std::iter::once(TriangleMarker::new(q, 7, green.filled())))
                    .map_err(|e| e.to_string())?
                    .label("target pre-shear")
                    .legend(move |(x, y)| TriangleMarker::new((x + 8, y), 6, green.filled()));
            }
        }
        for circle in &p.circles {
            c.draw_series(LineSeries::new(circle.clone(), BLACK.mix(0.5))).map_err(|e| e.to_string())?;
        }
        c.draw_series(p.points.iter().map(|&q| Circle::new(q, 4, BLUE.filled())))
            .map_err(|e| e.to_string())?
            .label("yield points")
            .legend(|(x, y)| Circle::new((x + 8, y), 4, BLUE.filled()));
        c.draw_series(std::iter::once(Circle::new(p.pre, 5, RED.filled())))
            .map_err(|e| e.to_string())?
            .label("pre-shear (steady)")
            .legend(|(x, y)| Circle::new((x + 8, y), 5, RED.filled()));
        c.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE).border_style(BLACK).draw().map_err(|e| e.to_string())?;
        Ok(())
    })
}

/// Window means of τ against window number for every yield stage, the
/// yield window ringed: where a reader checks peak against plateau.
pub fn yield_windows(path: &Path, t: &ShearTest) -> Result<(), FigureError> {
    let n = t.yield_stages.iter().map(|y| y.detection.window_means_pa.len()).max().unwrap_or(0);
    let taus = t.yield_stages.iter().flat_map(|y| y.detection.window_means_pa.iter().map(|v| v / KPA));
    let (lo, hi) = taus.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if n == 0 || !lo.is_finite() {
        return Err(FigureError { path: path.to_path_buf(), message: "no yield windows".into() });
    }
    write_svg(path, (720, 480), |root| {
        let title = "Yield stages: window means of τ (yield window ringed)";
        let mut c = axes(&root, title, 0f64..(n as f64 + 1.0), padded(lo.min(0.0), hi), ("window", "τ [kPa]"))?;
        for (k, y) in t.yield_stages.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let line: Vec<(f64, f64)> =
                y.detection.window_means_pa.iter().enumerate().map(|(i, v)| ((i + 1) as f64, v / KPA)).collect();
            c.draw_series(LineSeries::new(line, colour.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(format!("σ = {:.2} kPa ({})", y.point.normal_stress_pa / KPA, kind_label(&y.detection)))
                .legend(move |(x, yy)| PathElement::new(vec![(x, yy), (x + 16, yy)], colour));
            let peak = (y.detection.window as f64, y.detection.shear_stress_pa / KPA);
            c.draw_series(std::iter::once(Circle::new(peak, 6, colour.stroke_width(2)))).map_err(|e| e.to_string())?;
        }
        c.configure_series_labels().position(SeriesLabelPosition::LowerRight).background_style(WHITE).border_style(BLACK).draw().map_err(|e| e.to_string())?;
        Ok(())
    })
}

/// How a yield point was found, for a legend: "peak", "plateau", or
/// "plateau, −7 %" when τ fell significantly after its maximum.
fn kind_label(d: &YieldDetection) -> String {
    let kind = format!("{:?}", d.kind).to_lowercase();
    if d.softened { format!("{kind}, −{:.0} %", 100.0 * d.post_peak_drop) } else { kind }
}

/// A line with dots through (x, y) points: one curve of a run.
fn curve(path: &Path, title: &str, x_desc: &str, y_desc: &str, pts: &[(f64, f64)], fit: Option<(f64, f64)>) -> Result<(), FigureError> {
    let xmax = pts.iter().map(|p| p.0).fold(0.0, f64::max) * 1.08;
    // The fitted line's ends are inside the ranges (plotters clamps, and
    // would bend it, otherwise).
    let line: Vec<(f64, f64)> = fit.map_or_else(Vec::new, |(slope, b)| vec![(0.0, b), (xmax, b + slope * xmax)]);
    let ymax = pts.iter().chain(&line).map(|p| p.1).fold(0.0, f64::max);
    let ymin = pts.iter().chain(&line).map(|p| p.1).fold(0.0, f64::min);
    write_svg(path, (640, 440), |root| {
        let mut c = axes(&root, title, 0f64..xmax.max(1e-9), ymin..(ymax * 1.1).max(1e-9), (x_desc, y_desc))?;
        let drawn = if line.is_empty() { pts.to_vec() } else { line.clone() };
        c.draw_series(LineSeries::new(drawn, BLUE.stroke_width(2))).map_err(|e| e.to_string())?;
        c.draw_series(pts.iter().map(|&p| Circle::new(p, 4, BLUE.filled()))).map_err(|e| e.to_string())?;
        Ok(())
    })
}

/// Compressibility [%] against the normal stress of each step.
pub fn compressibility(path: &Path, t: &CompressTest) -> Result<(), FigureError> {
    let pts: Vec<(f64, f64)> = t.curve.points.iter().map(|p| (p.normal_stress_pa / KPA, p.percent)).collect();
    let title = format!("Compressibility: {:.2} % at the top stress", t.top_percent);
    curve(path, &title, "normal stress σ [kPa]", "compressibility [%]", &pts, None)
}

/// Wall yield locus: steady τ against σ of each step with the fitted line.
pub fn wall_locus(path: &Path, t: &WallFrictionTest) -> Result<(), FigureError> {
    let pts: Vec<(f64, f64)> = t.stages.iter().map(|s| (s.normal_stress_pa / KPA, s.steady.mean / KPA)).collect();
    let title = format!("Wall friction: φw = {:.2}°", t.wall.angle_deg);
    let fit = Some((t.wall.fit.slope, t.wall.fit.intercept / KPA));
    curve(path, &title, "normal stress σ [kPa]", "wall shear stress τ [kPa]", &pts, fit)
}

/// Fidelity benchmark: largest |relative error| of the responses [%]
/// against the cost relative to the reference, one labelled dot per
/// variant `(label, is_seed, cost_ratio, max_abs_relative_error)`. Seed
/// variants (grey) and a line at their largest error mark the scatter of
/// an equally good run.
pub fn fidelity(path: &Path, points: &[(String, bool, f64, f64)]) -> Result<(), FigureError> {
    if points.is_empty() {
        return Err(FigureError { path: path.to_path_buf(), message: "no variant to plot".into() });
    }
    let xmax = points.iter().map(|p| p.2).fold(1.0, f64::max) * 1.15;
    let ymax = points.iter().map(|p| 100.0 * p.3).fold(0.0, f64::max).max(1e-6) * 1.2;
    let floor = points.iter().filter(|p| p.1).map(|p| 100.0 * p.3).reduce(f64::max);
    write_svg(path, (720, 480), |root| {
        let title = "Fidelity: largest response error against cost";
        let mut c = axes(&root, title, 0f64..xmax, 0f64..ymax, ("cost / reference (core-seconds)", "max |relative error| [%]"))?;
        if let Some(f) = floor {
            c.draw_series(LineSeries::new(vec![(0.0, f), (xmax, f)], BLACK.mix(0.4)))
                .map_err(|e| e.to_string())?
                .label("seed scatter (largest)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK.mix(0.4)));
        }
        for (label, seed, x, y) in points {
            let colour = if *seed { BLACK.mix(0.5) } else { BLUE.mix(1.0) };
            let p = (*x, 100.0 * y);
            c.draw_series(std::iter::once(Circle::new(p, 5, colour.filled()))).map_err(|e| e.to_string())?;
            c.draw_series(std::iter::once(Text::new(label.clone(), (p.0 + 0.01 * xmax, p.1 + 0.02 * ymax), ("sans-serif", 12))))
                .map_err(|e| e.to_string())?;
        }
        if floor.is_some() {
            c.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE).border_style(BLACK).draw().map_err(|e| e.to_string())?;
        }
        Ok(())
    })
}

/// One fraction of a time-step sweep, as [`stability`] draws it.
pub struct StabilityPoint {
    /// dt / t_R.
    pub fraction: f64,
    /// Largest |relative response error| [-].
    pub max_error: Option<f64>,
    /// Deepest overlap / d_min [-].
    pub max_overlap_d: Option<f64>,
    pub unstable: bool,
}

/// Time-step sweep of one stage type: the largest |response error| and
/// the deepest overlap [%] against dt/t_R; an unstable fraction is a red
/// cross at the top, the noise band (relative) a grey line.
pub fn stability(path: &Path, stage: &str, rows: &[StabilityPoint], band: Option<f64>) -> Result<(), FigureError> {
    if rows.is_empty() {
        return Err(FigureError { path: path.to_path_buf(), message: "no fraction to plot".into() });
    }
    let pct = |v: Option<f64>| v.map(|x| 100.0 * x);
    let xmax = rows.iter().map(|r| r.fraction).fold(0.0, f64::max) * 1.1;
    let ymax = rows.iter().flat_map(|r| [pct(r.max_error), pct(r.max_overlap_d)]).flatten().chain(band.map(|b| 100.0 * b)).fold(1e-6, f64::max) * 1.2;
    write_svg(path, (720, 480), |root| {
        let title = format!("Time-step sweep of {stage}");
        let mut c = axes(&root, &title, 0f64..xmax, 0f64..ymax, ("dt / Rayleigh time", "[%]"))?;
        let line = |sel: fn(&StabilityPoint) -> Option<f64>| -> Vec<(f64, f64)> { rows.iter().filter_map(|r| Some((r.fraction, 100.0 * sel(r)?))).collect() };
        for (pts, colour, label) in [(line(|r| r.max_error), BLUE.mix(1.0), "largest |response error|"), (line(|r| r.max_overlap_d), GREEN.mix(1.0), "deepest overlap / d_min")] {
            c.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour));
            c.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled()))).map_err(|e| e.to_string())?;
        }
        if let Some(b) = band {
            c.draw_series(LineSeries::new(vec![(0.0, 100.0 * b), (xmax, 100.0 * b)], BLACK.mix(0.4)))
                .map_err(|e| e.to_string())?
                .label("noise band (smallest)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK.mix(0.4)));
        }
        let crosses: Vec<(f64, f64)> = rows.iter().filter(|r| r.unstable).map(|r| (r.fraction, 0.95 * ymax)).collect();
        c.draw_series(crosses.into_iter().map(|p| Cross::new(p, 6, RED.stroke_width(2)))).map_err(|e| e.to_string())?;
        c.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE).border_style(BLACK).draw().map_err(|e| e.to_string())?;
        Ok(())
    })
}

/// One stage in a run's schedule figure.
pub struct ScheduledStage {
    pub name: String,
    /// Start and wall time, from the start of the run [s].
    pub started_at_s: f64,
    pub wall_time_s: f64,
    pub ranks: usize,
}

/// The run's schedule: one bar per stage that ran, from its start to its
/// end, darker for more ranks, with the run's cores and their utilisation
/// in the title (`cores` = `None`: cores shared with a sweep's other points).
pub fn schedule(path: &Path, stages: &[ScheduledStage], cores: Option<usize>, utilisation: Option<f64>) -> Result<(), FigureError> {
    if stages.is_empty() {
        return Err(FigureError { path: path.to_path_buf(), message: "no stage ran".into() });
    }
    let end = stages.iter().map(|s| s.started_at_s + s.wall_time_s).fold(0.0, f64::max).max(1.0);
    let rows = stages.len() as f64;
    write_svg(path, (760, 80 + 28 * stages.len() as u32), |root| {
        let busy = utilisation.map_or(String::new(), |u| format!(", cores busy {:.0} %", 100.0 * u));
        let title = match cores {
            Some(n) => format!("Stages on {n} core(s){busy}"),
            None => "Stages on cores shared with the sweep's other points".to_string(),
        };
        let mut c = ChartBuilder::on(&root)
            .margin(12)
            .caption(title, ("sans-serif", 18))
            .x_label_area_size(36)
            .y_label_area_size(110)
            .build_cartesian_2d(0f64..end * 1.02, 0f64..rows)
            .map_err(|e| e.to_string())?;
        let names: Vec<String> = stages.iter().map(|s| s.name.clone()).collect();
        c.configure_mesh()
            .x_desc("wall time since the run started [s]")
            .y_labels(stages.len() + 1)
            .y_label_formatter(&|y| {
                let k = (rows - y - 0.5).round();
                if (rows - y - 0.5 - k).abs() < 0.25 && k >= 0.0 && (k as usize) < names.len() { names[k as usize].clone() } else { String::new() }
            })
            .disable_y_mesh()
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, s) in stages.iter().enumerate() {
            let top = rows - k as f64 - 0.15;
            let shade = if s.ranks > 1 { BLUE.mix(0.9) } else { BLUE.mix(0.45) };
            let bar = Rectangle::new([(s.started_at_s, top - 0.7), (s.started_at_s + s.wall_time_s, top)], shade.filled());
            c.draw_series(std::iter::once(bar)).map_err(|e| e.to_string())?;
            if s.ranks > 1 {
                let label = Text::new(format!("{} ranks", s.ranks), (s.started_at_s + 0.01 * end, top - 0.45), ("sans-serif", 12).into_font().color(&WHITE));
                c.draw_series(std::iter::once(label)).map_err(|e| e.to_string())?;
            }
        }
        Ok(())
    })
}
