//! Shear cell (`docs/ft4-procedures.md#shear-cell`): consolidate and
//! pre-shear at σ_pre until τ is steady, relax, write one restart; one
//! yield stage per σ_k from that restart, sheared until the yield rule
//! finds a peak or plateau. Responses: pre-shear stress, yield-locus slope
//! and intercept; Mohr analysis in the details.

use super::series::ToolSeries;
use super::{FinishedRun, Ft4Test, TestDetails, TestReport};
use crate::config::scene::{TestKind, YieldRuleKind};
use crate::deck::{DeckError, Planner, Stage, StageKind, StageSpec, mesh};
use crate::engine::{Failure, SetPointSummary};
use crate::report::run_figures;
use crate::responses::{MissingYieldPoint, PlateauRule, ShearTest, YieldKind, YieldRule, shear_test};
use serde_json::json;

/// Stage name of the pre-shear.
pub const PRE: &str = "shear_pre";
/// The restart every yield stage starts from.
pub const PRE_RESTART: &str = "preshear.restart";

/// The shear-cell test.
pub struct Shear;

/// The yield rule of `p`'s scene: window means over half a deck window
/// (the yield deck's window), the rows `fix print` writes in it.
fn yield_rule(p: &Planner) -> YieldRule {
    let s = &p.scene.shear;
    let peak_window = p.scene.numerics.window_steps / 2;
    let print_every = p.scene.numerics.window_steps / p.rows_per_window();
    YieldRule {
        samples_per_window: peak_window / print_every,
        ramp_windows: s.yield_ramp_windows,
        peak_drop: s.peak_drop,
        plateau: (s.yield_rule == YieldRuleKind::PeakOrPlateau).then_some(PlateauRule { rise: s.plateau_rise, windows: s.plateau_windows }),
        softening_sds: s.softening_sds,
    }
}

fn plan_pre_shear(p: &mut Planner) -> Result<(), DeckError> {
    let (s, n) = (&p.scene.shear, &p.scene.numerics);
    let mut c = p.test_context(PRE)?;
    c.insert("tool", &p.head_tool(true));
    c.insert("vmax", &p.tool_speed_m_s(s.pre_shear_pa));
    let consolidate = p.loading_max_windows(PRE, s.pre_shear_pa);
    c.insert("consolidate_max_windows", &consolidate);
    c.insert("pre_shear_pa", &s.pre_shear_pa);
    c.insert("tip_speed", &s.tip_speed_m_s);
    c.insert("omega", &(s.tip_speed_m_s / p.geometry.head_radius_m));
    c.insert("relax_windows", &s.relax_windows);
    let inner = p.scene.geometry.blade_inner_radius_fraction;
    let min_windows = s.pre_shear_min_windows(p.scene.material.diameter_m, n.window_steps, p.stage_dt_s("shear_pre"), inner);
    let max_windows = crate::config::scene::ShearTest::pre_shear_max_windows(min_windows, n.max_windows);
    c.insert("preshear_min_windows", &min_windows);
    c.insert("preshear_max_windows", &max_windows);
    // Critical state: τ and the head height both steady over the steady windows.
    let steady = json!([
        {"q": "tauw", "scale": "abs(v_tauw)", "tol": n.steady_tolerance},
        {"q": "zw", "scale": p.geometry.vessel_height_m, "tol": s.height_tolerance},
    ]);
    c.insert("preshear_steady", &steady);
    let spec = StageSpec {
        name: PRE.into(),
        kind: StageKind::ShearPre { sigma_pa: s.pre_shear_pa },
        depends_on: Some(p.start()?.stage.clone()),
        restart: Some(PRE_RESTART.into()),
        cost_steps: p.loop_cap_steps() + (max_windows + 1 + s.relax_windows) as u64 * p.window_steps(),
        allowance_steps: p.allowance_steps(&[consolidate]),
        reference_speed_m_s: s.tip_speed_m_s.max(p.tool_speed_m_s(s.pre_shear_pa)),
    };
    p.stage(spec, "shear_pre.tera", &c)
}

fn plan_yield(p: &mut Planner, k: usize, sigma_pa: f64, rule: &YieldRule) -> Result<(), DeckError> {
    let (s, n) = (&p.scene.shear, &p.scene.numerics);
    let name = format!("shear_yield_{k}");
    let peak_window = n.window_steps / 2;
    let max_peak = 2 * n.max_windows;
    let mut c = p.context(&name);
    c.insert("tool", &p.head_tool(false));
    c.insert("vmax", &p.tool_speed_m_s(sigma_pa));
    c.insert("yield_pa", &sigma_pa);
    c.insert("omega", &(s.yield_tip_speed_m_s(sigma_pa) / p.geometry.head_radius_m));
    c.insert("peak_window", &peak_window);
    c.insert("ramp_steps", &(s.yield_ramp_windows * peak_window));
    c.insert("rule", rule);
    c.insert("max_peak_windows", &max_peak);
    let spec = StageSpec {
        name,
        kind: StageKind::ShearYield { sigma_pa },
        depends_on: Some(PRE.into()),
        restart: None,
        cost_steps: p.loop_cap_steps() + max_peak as u64 * peak_window as u64,
        allowance_steps: 0,
        reference_speed_m_s: s.yield_tip_speed_m_s(sigma_pa).max(p.tool_speed_m_s(sigma_pa)),
    };
    p.stage(spec, "shear_yield.tera", &c)
}

fn sigma_of(s: &Stage) -> f64 {
    match s.kind {
        StageKind::ShearYield { sigma_pa } => sigma_pa,
        _ => f64::NAN,
    }
}

impl Ft4Test for Shear {
    fn kind(&self) -> TestKind {
        TestKind::Shear
    }

    fn plan(&self, p: &mut Planner) -> Result<(), DeckError> {
        let rule = yield_rule(p);
        p.yield_rule = Some(rule);
        plan_pre_shear(p)?;
        for (k, sigma) in p.scene.shear.yield_pa.clone().into_iter().enumerate() {
            plan_yield(p, k + 1, sigma, &rule)?;
        }
        let g = &p.geometry;
        let (r, h, inner, blades) = (g.head_radius_m, g.blade_height_m, g.blade_inner_radius_m, p.scene.geometry.blades);
        p.mesh("head.stl", "head", || mesh::shear_head(r, h, blades, inner));
        Ok(())
    }

    /// Pre-shear rows while rotating (relaxation, phase 2, excluded); yield
    /// rows while rotating, from the first sample after the rotation starts
    /// (which the yield deck aligns with its windows).
    fn evaluate(&self, run: &FinishedRun) -> Option<Result<TestReport, Failure>> {
        let pre_stage = run.manifest.stage(PRE)?;
        let pre = run.series(pre_stage)?;
        let yields = run.stages(|k| matches!(k, StageKind::ShearYield { .. }));
        let (found, gone): (Vec<_>, Vec<_>) = yields.iter().map(|s| (*s, run.series(s))).partition(|(_, t)| t.is_some());
        if found.len() < run.scene.shear.required_yield_points() {
            return None;
        }
        let unavailable: Vec<MissingYieldPoint> = gone
            .iter()
            .map(|(s, _)| MissingYieldPoint {
                stage: s.name.clone(),
                target_pa: sigma_of(s),
                reason: if run.skipped(&s.name) { "skipped".into() } else { "the stage failed (see failures)".into() },
            })
            .collect();
        let extract = || {
            let pre_s = pre.select(Some("preshear"), |_, w, phase| w > 0.0 && phase != 2.0)?;
            let ys = found
                .iter()
                .filter_map(|(s, t)| t.as_ref().map(|t| (*s, t)))
                .map(|(s, t)| Ok((t.select(None, |_, w, _| w > 0.0)?, sigma_of(s))))
                .collect::<Result<Vec<_>, crate::responses::ResponseError>>()?;
            shear_test(&pre_s, run.scene.shear.pre_shear_pa, &ys, unavailable, &run.options_for(PRE))
        };
        let with_unload = |mut t: ShearTest| {
            for y in &mut t.yield_stages {
                let series = found.iter().find(|(s, _)| s.name == y.stage).and_then(|(_, t)| t.as_ref());
                y.unload_min_normal_stress_pa = series.and_then(unload_min_normal_stress_pa);
            }
            t
        };
        Some(extract().map(|t| report(run, with_unload(t), pre.radius_m)).map_err(|e| Failure::extraction("shear", e.to_string())))
    }
}

/// Below this fraction of σ_k during the unload the head is taken to have
/// (nearly) lost contact with the bed **\[decision\]**.
pub const UNLOAD_CONTACT_FRACTION: f64 = 0.5;

/// The lowest σ of a yield stage before its head rotates (the unload from
/// σ_pre to σ_k), the first sample left out (the set-up step after a
/// restart reports no mesh force) [Pa].
fn unload_min_normal_stress_pa(s: &ToolSeries) -> Option<f64> {
    let rows = s.select(Some("unload"), |_, w, _| w == 0.0).ok()?;
    let sigma = rows.column(crate::responses::series::columns::NORMAL_STRESS_PA).ok()?;
    sigma.iter().skip(1).copied().reduce(f64::min)
}

/// The report of an extracted shear test run with a head of radius `r` [m].
fn report(run: &FinishedRun, t: ShearTest, r: f64) -> TestReport {
    let mut rep = TestReport::new(t.responses(), TestDetails::Shear(Box::new(t.clone())));
    rep.set_points.push(SetPointSummary::of(PRE, &t.pre_shear.set_point));
    rep.warnings.extend(super::kept_window_warnings([&t.pre_shear]));
    let height = t.pre_shear.height.as_ref();
    rep.warnings.extend(height.and_then(|h| super::kept_window_warning(&format!("{} head height", t.pre_shear.stage), h)));
    for m in &t.missing_yield_points {
        rep.warnings.push(format!(
            "{}: no yield point at σ = {:.3} kPa ({}); the locus uses the other {}",
            m.stage,
            m.target_pa / 1e3,
            m.reason,
            t.yield_stages.len()
        ));
    }
    for y in &t.yield_stages {
        rep.set_points.push(SetPointSummary::of(&y.stage, &y.set_point));
        if let Some(w) = &y.detection.warning {
            rep.warnings.push(format!("{}: yield point: {w}", y.stage));
        }
        if let Some(m) = y.unload_min_normal_stress_pa.filter(|m| *m < UNLOAD_CONTACT_FRACTION * y.set_point.target_pa) {
            rep.warnings.push(format!(
                "{}: σ fell to {:.3} kPa while the head was unloaded to {:.3} kPa: it (nearly) lost contact with the bed",
                y.stage,
                m / 1e3,
                y.set_point.target_pa / 1e3
            ));
        }
        if y.detection.kind == YieldKind::Plateau && !y.detection.softened {
            rep.warnings.push(format!(
                "{}: the yield point at σ = {:.3} kPa is a plateau (τ levelled off without dropping): steady flow, not incipient failure; `shear.yield_rule = \"peak\"` accepts peaks only",
                y.stage,
                y.point.normal_stress_pa / 1e3
            ));
        }
        if let Some(i) = run.inertial_number(y.omega_rad_s, r, y.point.normal_stress_pa) {
            rep.inertial_numbers.push((y.stage.clone(), i));
        }
    }
    if let Some(i) = run.inertial_number(t.pre_shear.omega_rad_s, r, t.pre_shear.normal_stress_pa) {
        rep.inertial_numbers.push((PRE.into(), i));
    }
    if let Some(note) = &t.mohr_note {
        rep.warnings.push(format!("shear: {note}"));
    }
    rep.figures.push(run.figure("figures/yield-locus.svg", |p| run_figures::shear_locus(p, &t)));
    rep.figures.push(run.figure("figures/yield-windows.svg", |p| run_figures::yield_windows(p, &t)));
    rep
}

#[cfg(test)]
mod tests {
    use crate::config::scene::Scene;
    use std::path::Path;

    fn scene(text: &str) -> Scene {
        Scene::parse(Path::new("s.toml"), text).unwrap()
    }

    /// The deck's steady drift `variable tauw_drift equal c0*v_tauw+c1*v_tauw_p1+…` is the
    /// least-squares drift over the span: for window means m (oldest
    /// first) it equals slope·(n−1) of the extraction's own line fit
    /// (`responses::fit_line`), checked on arbitrary values for 3, 4 and 5
    /// windows.
    #[test]
    fn the_decks_steady_drift_is_the_least_squares_drift() {
        for n in [3usize, 4, 5] {
            let p = super::super::plan(&scene(&format!("tests = [\"shear\"]\n[numerics]\nsteady_windows = {n}\n")), None, crate::config::scene::Ranks::Fixed(1), 1).unwrap();
            let pre = &p.decks[p.manifest.stages.iter().position(|s| s.name == "shear_pre").unwrap()];
            let line = pre.lines().find(|l| l.starts_with("variable tauw_drift equal ")).unwrap();
            let expr = line.trim_start_matches("variable tauw_drift equal ").replace('-', "+-");
            // Terms c*v_tauw (current, newest) and c*v_tauw_pj (j windows back).
            let m: Vec<f64> = (0..n).map(|i| 1000.0 + 37.0 * (i as f64) + [5.0, -3.0, 8.0, 0.0, -6.0][i]).collect();
            let mut drift = 0.0;
            for term in expr.split('+').filter(|t| !t.is_empty()) {
                let (c, var) = term.split_once('*').unwrap();
                let back = if var == "v_tauw" { 0 } else { var.trim_start_matches("v_tauw_p").parse::<usize>().unwrap() };
                drift += c.parse::<f64>().unwrap() * m[n - 1 - back];
            }
            let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
            let fit = crate::responses::fit_line("m", &x, &m).unwrap();
            assert!((drift - fit.slope * (n - 1) as f64).abs() < 1e-9, "n = {n}: {line} gives {drift}, fit {fit:?}");
        }
    }

    /// The scene's `[shear]` defaults give the yield rule's documented
    /// default (`YieldRule::default()`): the two tables cannot drift apart.
    #[test]
    fn the_default_scene_stops_on_the_default_yield_rule() {
        let p = super::super::plan(&scene("tests = [\"shear\"]\n"), None, crate::config::scene::Ranks::Fixed(1), 1).unwrap();
        assert_eq!(p.manifest.yield_rule, Some(crate::responses::YieldRule::default()));
    }

    /// With `scale_tip_speed`, every yield stage and wall-friction step has
    /// the inertial number of its reference (pre-shear, first wall step),
    /// computed through the responses' own I = γ̇d/√(σ/ρ); without it the
    /// speed is one value and I at 1 kPa is √3 times that at 3 kPa.
    #[test]
    fn scaled_tip_speeds_keep_the_inertial_number() {
        use crate::responses::{inertial_number, shear_rate_from_tip_speed};
        let leading = |deck: &str, prefix: &str| -> Vec<f64> {
            deck.lines()
                .filter_map(|l| l.strip_prefix(prefix))
                .filter_map(|r| r.split(|c: char| c == '*' || c.is_whitespace()).next()?.parse::<f64>().ok())
                .filter(|w| *w != 0.0) // the tool set-up's `omega = 0`
                .collect()
        };
        for scale in [true, false] {
            let text = format!("[shear]\nscale_tip_speed = {scale}\n[wallfric]\nscale_tip_speed = {scale}\n");
            let p = super::super::plan(&scene(&text), None, crate::config::scene::Ranks::Fixed(1), 1).unwrap();
            let i_of = |omega: f64, r: f64, sigma: f64| {
                inertial_number(shear_rate_from_tip_speed(omega, r, 2e-3).unwrap(), 200e-6, sigma, 1500.0).unwrap()
            };
            let deck = |name: &str| &p.decks[p.manifest.stages.iter().position(|s| s.name == name).unwrap()];
            let r = p.manifest.geometry.head_radius_m;
            let pre = leading(deck("shear_pre"), "variable omega equal ")[0];
            let i_pre = i_of(pre, r, 3000.0);
            let i_low = i_of(leading(deck("shear_yield_5"), "variable omega equal ")[0], r, 1000.0);
            let expect = if scale { 1.0 } else { 3f64.sqrt() };
            assert!((i_low / i_pre - expect).abs() < 1e-12, "scale {scale}: {i_low} / {i_pre}");
            // Wall friction: one `variable omega` before the loop, then one per step.
            let w = leading(deck("wallfric"), "variable omega equal ");
            let rt = p.manifest.geometry.tool_radius_m;
            let i_first = i_of(w[1], rt, 7000.0);
            let i_last = i_of(w[w.len() - 1], rt, 1000.0);
            let expect = if scale { 1.0 } else { 7f64.sqrt() };
            assert!((i_last / i_first - expect).abs() < 1e-12, "scale {scale}: wall {w:?}");
        }
    }
}
