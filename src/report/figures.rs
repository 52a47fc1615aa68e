//! SVG figures of fits: main effects and half-normal plots of effects.

use crate::doe::fit::ResponseFit;
use plotters::prelude::*;
use statrs::distribution::{ContinuousCDF, Normal};
use std::path::Path;

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("figure {}: {message}", path.display())]
pub struct FigureError {
    pub path: std::path::PathBuf,
    pub message: String,
}

fn err(path: &Path, e: impl std::fmt::Display) -> FigureError {
    FigureError { path: path.to_path_buf(), message: e.to_string() }
}

/// Render into an SVG string, then write it atomically.
pub(crate) fn write_svg(path: &Path, size: (u32, u32), draw: impl FnOnce(DrawingArea<SVGBackend, plotters::coord::Shift>) -> Result<(), String>) -> Result<(), FigureError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(path, e))?;
        draw(root.clone()).map_err(|e| err(path, e))?;
        root.present().map_err(|e| err(path, e))?;
    }
    crate::util::write_atomic(path, svg.as_bytes()).map_err(|e| err(path, e))
}

pub(crate) fn padded(lo: f64, hi: f64) -> std::ops::Range<f64> {
    let span = (hi - lo).abs().max(1e-12 * hi.abs().max(1.0));
    (lo - 0.1 * span)..(hi + 0.1 * span)
}

/// One panel per factor: mean response at coded −1, 0 (centre runs) and +1,
/// all panels on a common y axis so effect sizes compare at a glance.
pub fn main_effects(path: &Path, fit: &ResponseFit, unit: &str) -> Result<(), FigureError> {
    let n = fit.main_effects.len().max(1);
    let ys: Vec<f64> = fit.main_effects.iter().flat_map(|m| [Some(m.low), m.center, Some(m.high)]).flatten().collect();
    let (lo, hi) = ys.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
    if !lo.is_finite() {
        return Err(err(path, "no main-effect data"));
    }
    let yr = padded(lo, hi);
    write_svg(path, (220 * n as u32 + 60, 300), |root| {
        let root = root.titled(&format!("Main effects: {} [{unit}]", fit.name), ("sans-serif", 18)).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((1, n));
        for (m, area) in fit.main_effects.iter().zip(panels) {
            let mut c = ChartBuilder::on(&area)
                .margin(8)
                .caption(&m.factor, ("sans-serif", 14))
                .x_label_area_size(36)
                .y_label_area_size(48)
                .build_cartesian_2d(-1.3f64..1.3f64, yr.clone())
                .map_err(|e| e.to_string())?;
            c.configure_mesh().x_labels(3).y_labels(5).x_desc("coded").draw().map_err(|e| e.to_string())?;
            let pts: Vec<(f64, f64)> = [Some((-1.0, m.low)), m.center.map(|c| (0.0, c)), Some((1.0, m.high))].into_iter().flatten().collect();
            c.draw_series(LineSeries::new(pts.clone(), BLUE.stroke_width(2))).map_err(|e| e.to_string())?;
            c.draw_series(pts.iter().map(|&p| Circle::new(p, 4, BLUE.filled()))).map_err(|e| e.to_string())?;
            let grand = fit.intercept;
            c.draw_series(LineSeries::new(vec![(-1.3, grand), (1.3, grand)], BLACK.mix(0.3))).map_err(|e| e.to_string())?;
        }
        Ok(())
    })
}

/// Half-normal plot: |effect| sorted against half-normal quantiles
/// Φ⁻¹(0.5 + 0.5·(i − 0.5)/m). Inactive effects fall on a line through the
/// origin; active ones stand off it. Lenth's margin of error is drawn when known.
pub fn half_normal(path: &Path, fit: &ResponseFit) -> Result<(), FigureError> {
    let mut eff: Vec<(String, f64)> = fit.effects.iter().map(|e| (e.term.clone(), e.effect.abs())).collect();
    if eff.is_empty() {
        return Err(err(path, "no effects to plot"));
    }
    eff.sort_by(|a, b| a.1.total_cmp(&b.1));
    let m = eff.len() as f64;
    let normal = Normal::new(0.0, 1.0).map_err(|e| err(path, e))?;
    let pts: Vec<(f64, f64, String)> = eff.iter().enumerate().map(|(i, (t, e))| (normal.inverse_cdf(0.5 + 0.5 * (i as f64 + 0.5) / m), *e, t.clone())).collect();
    let ymax = pts.iter().map(|p| p.1).fold(0.0, f64::max).max(fit.lenth.as_ref().map_or(0.0, |l| l.margin_of_error)) * 1.15 + 1e-300;
    let xmax = pts.last().map_or(1.0, |p| p.0) * 1.1;
    write_svg(path, (640, 440), |root| {
        let mut c = ChartBuilder::on(&root)
            .margin(12)
            .caption(format!("Half-normal plot of effects: {}", fit.name), ("sans-serif", 18))
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..xmax, 0f64..ymax)
            .map_err(|e| e.to_string())?;
        c.configure_mesh().x_desc("half-normal quantile").y_desc("|effect|").draw().map_err(|e| e.to_string())?;
        c.draw_series(pts.iter().map(|p| Circle::new((p.0, p.1), 4, BLUE.filled()))).map_err(|e| e.to_string())?;
        // Name the three largest effects (the ones a reader looks for).
        let top = pts.len().saturating_sub(3);
        let dx = -0.02 * xmax;
        c.draw_series(pts[top..].iter().map(|p| Text::new(p.2.clone(), (p.0 + dx, p.1 + 0.03 * ymax), ("sans-serif", 12).into_font().style(FontStyle::Normal)))).map_err(|e| e.to_string())?;
        if let Some(l) = &fit.lenth {
            c.draw_series(LineSeries::new(vec![(0.0, l.margin_of_error), (xmax, l.margin_of_error)], RED.stroke_width(1)))
                .map_err(|e| e.to_string())?
                .label(format!("Lenth ME (alpha = {})", l.alpha))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED));
            if l.simultaneous_margin_of_error < ymax {
                let orange = RGBColor(230, 120, 0);
                c.draw_series(LineSeries::new(vec![(0.0, l.simultaneous_margin_of_error), (xmax, l.simultaneous_margin_of_error)], orange.stroke_width(1)))
                    .map_err(|e| e.to_string())?
                    .label("Lenth SME")
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], orange));
            }
            c.configure_series_labels().background_style(WHITE).border_style(BLACK).draw().map_err(|e| e.to_string())?;
        }
        Ok(())
    })
}

/// The uncertainty draws of an inversion: one scatter panel per pair of
/// parameters (physical units), every draw's optimum in blue, the nominal
/// optimum as a red cross, with the pair's correlation in the caption.
pub fn uncertainty_pairs(path: &Path, u: &crate::doe::uncertainty::Uncertainty, optimum: &[(String, f64)]) -> Result<(), FigureError> {
    let k = optimum.len();
    if k < 2 || u.samples.is_empty() {
        return Err(err(path, "needs two parameters and at least one draw"));
    }
    let pairs: Vec<(usize, usize)> = (0..k).flat_map(|i| (i + 1..k).map(move |j| (i, j))).collect();
    let cols = pairs.len().min(3);
    let rows = pairs.len().div_ceil(cols);
    let range = |i: usize| {
        let (lo, hi) = u.samples.iter().map(|x| x[i]).chain([optimum[i].1]).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        padded(lo, hi)
    };
    // Wide enough for the title over a single panel.
    write_svg(path, ((400 * cols as u32).max(520), 340 * rows as u32 + 40), |root| {
        let root = root.titled(&format!("Parameter draws ({}; {:.0} % intervals)", u.draws, 100.0 * u.level), ("sans-serif", 16)).map_err(|e| e.to_string())?;
        for (&(i, j), area) in pairs.iter().zip(root.split_evenly((rows, cols))) {
            let r = u.correlation.get(&optimum[i].0).and_then(|m| m.get(&optimum[j].0)).copied().flatten();
            let caption = format!("{} vs {} (r = {})", optimum[j].0, optimum[i].0, r.map_or("n/a".into(), |r| format!("{r:.2}")));
            let mut c = ChartBuilder::on(&area)
                .margin(8)
                .caption(caption, ("sans-serif", 12))
                .x_label_area_size(30)
                .y_label_area_size(56)
                .build_cartesian_2d(range(i), range(j))
                .map_err(|e| e.to_string())?;
            c.configure_mesh().x_labels(4).y_labels(4).x_desc(optimum[i].0.as_str()).y_desc(optimum[j].0.as_str()).draw().map_err(|e| e.to_string())?;
            c.draw_series(u.samples.iter().map(|x| Circle::new((x[i], x[j]), 2, BLUE.mix(0.35).filled()))).map_err(|e| e.to_string())?;
            c.draw_series(std::iter::once(Cross::new((optimum[i].1, optimum[j].1), 6, RED.stroke_width(2)))).map_err(|e| e.to_string())?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doe::uncertainty::Uncertainty;

    /// Three parameters give three panels, each captioned with its pair's
    /// correlation, every draw a point and the optimum a cross.
    #[test]
    fn uncertainty_pairs_draw_every_pair() {
        let names = ["a", "b", "c"];
        let samples: Vec<Vec<f64>> = (0..50).map(|i| vec![i as f64, 2.0 * i as f64, (i % 7) as f64]).collect();
        let corr = |x: &str, y: &str| if x == y || (x != "c" && y != "c") { Some(1.0) } else { None };
        let u = Uncertainty {
            method: "test".into(),
            draws: 50,
            level: 0.9,
            parameters: Default::default(),
            correlation: names.iter().map(|x| (x.to_string(), names.iter().map(|y| (y.to_string(), corr(x, y))).collect())).collect(),
            on_bounds: 0.0,
            cautions: Vec::new(),
            samples,
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("u.svg");
        let optimum: Vec<(String, f64)> = names.iter().map(|n| (n.to_string(), 3.0)).collect();
        uncertainty_pairs(&path, &u, &optimum).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.contains("b vs a (r = 1.00)") && svg.contains("c vs a (r = n/a)") && svg.contains("c vs b"), "captions");
        assert!(svg.matches("<circle").count() >= 150, "50 draws in each of 3 panels");
        assert!(uncertainty_pairs(&path, &u, &optimum[..1]).is_err());
    }
}
