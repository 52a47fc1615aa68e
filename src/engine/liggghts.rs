//! The LIGGGHTS runner: decks → processes → checked outputs → responses.
//!
//! Layout of `out_dir` after [`run_scene`]: `manifest.json`, `meshes/`, one
//! folder per stage (`in.deck`, `screen.txt`, `log.lammps`, `series.txt`,
//! restart files) and `responses.json`.

use super::extract::{self, ToolSeries};
use super::output::{Details, Failure, Provenance, RunOutput, RunStatus, SetPointSummary, StageReport};
use super::process::{self, Launch, Running, find_program};
use super::{EngineError, RunOptions};
use crate::config::scene::{Scene, TestKind};
use crate::deck::{self, Manifest, Stage, StageKind};
use crate::parse::{LiggghtsLog, PrintFile, locate_command, markers, parse_log, parse_log_file, parse_print_file};
use crate::responses::{
    MissingYieldPoint, ResponseKey, SetPointCheck, inertial_number_of_rotation, DEFAULT_SHEAR_BAND_DIAMETERS,
    QUASI_STATIC_INERTIAL_NUMBER,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The plugin driver next to the ft4cal sources (`liggghts/build-plugins.sh` builds it).
const DRIVER_IN_SOURCE_TREE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/liggghts/build/liggghts-ft4");

/// Where the plugin driver is looked for when nothing names it:
/// `$FT4CAL_DRIVER`, the source tree's `liggghts/build/liggghts-ft4`,
/// `liggghts-ft4` on PATH.
fn driver_candidates() -> Vec<PathBuf> {
    let mut c: Vec<PathBuf> = std::env::var_os("FT4CAL_DRIVER").map(PathBuf::from).into_iter().collect();
    c.push(PathBuf::from(DRIVER_IN_SOURCE_TREE));
    c.push(PathBuf::from("liggghts-ft4"));
    c
}

/// The first plugin driver found among [`driver_candidates`].
pub fn find_driver() -> Option<PathBuf> {
    driver_candidates().iter().find_map(|c| find_program(c))
}

/// The executable that runs the decks: stock `liggghts`, or the plugin
/// driver when the cohesion model is a plugin model. Search order for the
/// driver: `[engine] driver` of the scene (if given, nothing else is
/// tried), else `$FT4CAL_DRIVER`, the source tree's
/// `liggghts/build/liggghts-ft4`, `liggghts-ft4` on PATH.
pub fn executable(scene: &Scene, needs_plugin: bool) -> Result<PathBuf, EngineError> {
    if !needs_plugin {
        let p = scene.resolve(&scene.engine.liggghts);
        return find_program(&p).ok_or_else(|| EngineError::MissingProgram {
            what: "LIGGGHTS".into(),
            path: p,
            hint: "install it with liggghts/install.sh or set [engine] liggghts in the scene".into(),
        });
    }
    // An explicit driver in the scene is the only candidate: no silent fallback.
    let candidates: Vec<PathBuf> = match &scene.engine.driver {
        Some(d) => vec![scene.resolve(d)],
        None => driver_candidates(),
    };
    for c in &candidates {
        if let Some(p) = find_program(c) {
            return Ok(p);
        }
    }
    Err(EngineError::MissingProgram {
        what: format!("plugin driver for cohesion model `{}`", scene.cohesion.model.as_str()),
        path: candidates[0].clone(),
        hint: format!(
            "tried {}; build it with liggghts/build-plugins.sh or set [engine] driver in the scene",
            candidates.iter().map(|c| c.display().to_string()).collect::<Vec<_>>().join(", ")
        ),
    })
}

/// What a finished stage left behind.
struct Done {
    report: StageReport,
    failure: Option<Failure>,
    log: Option<LiggghtsLog>,
    print: Option<PrintFile>,
    capped: Vec<String>,
}

/// Check a finished stage: exit status, ERROR lines (with the deck line),
/// lost atoms, NaN, time-out, missing outputs.
fn check_stage(stage: &Stage, dir: &Path, outcome: &process::Outcome, rel: &str) -> Done {
    // Lossy: LIGGGHTS 3.8 prints an ERROR message a second time from freed
    // memory, so the screen may hold bytes that are not UTF-8.
    let screen_text = crate::parse::read_text(&outcome.screen).unwrap_or_default();
    let screen = parse_log(&screen_text).ok();
    let log = parse_log_file(&outcome.log).ok();
    let deck_text = std::fs::read_to_string(dir.join(&stage.deck)).unwrap_or_default();
    let print = parse_print_file(&dir.join("series.txt")).ok();
    let capped: Vec<String> = markers(&screen_text, "FT4CAL")
        .iter()
        .filter(|m| m.words.first().is_some_and(|w| w == "capped"))
        .map(|m| format!("{}: loop `{}` reached its window cap before its criterion", stage.name, m.words[1..].join(" ")))
        .collect();
    let fail = |kind: &str, message: String, deck_line: Option<String>| Failure {
        stage: stage.name.clone(),
        kind: kind.into(),
        message,
        deck_line,
        log: format!("{rel}/{}", process::SCREEN),
    };
    let best = screen.as_ref().or(log.as_ref());
    let deck_line_of = |l: &LiggghtsLog| -> Option<String> {
        let e = l.errors.first()?;
        let cmd = e.preceding_line.as_deref()?;
        Some(match locate_command(&deck_text, cmd) {
            Some(n) => format!("{}:{n}: {cmd}", stage.deck),
            None => cmd.to_string(),
        })
    };
    let mut failure = None;
    if outcome.timed_out {
        failure = Some(fail("timeout", format!("killed after {:.0} s (stage time-out)", outcome.wall_s), None));
    } else if let Some(l) = [screen.as_ref(), log.as_ref()].into_iter().flatten().find(|l| !l.errors.is_empty()) {
        let e = &l.errors[0];
        let deck_line = log.as_ref().and_then(deck_line_of).or_else(|| deck_line_of(l));
        let kind = if l.lost_atoms.iter().any(|x| x.fatal) || e.message.contains("Lost atoms") { "lost_atoms" } else { "error" };
        failure = Some(fail(kind, format!("LIGGGHTS: {}", e.message), deck_line));
    } else if best.is_some_and(|l| l.interrupted) {
        failure = Some(fail("interrupted", "LIGGGHTS caught SIGINT/SIGTERM from outside ft4cal and stopped".into(), None));
    } else if let Some(l) = best.filter(|l| !l.lost_atoms.is_empty() || l.runs.iter().any(|r| !r.atom_drops().is_empty())) {
        failure = Some(fail("lost_atoms", l.problems().join("; "), None));
    } else if let Some(l) = best.filter(|l| !l.non_finite().is_empty()) {
        failure = Some(fail("nan", l.problems().join("; "), None));
    } else if !outcome.status.is_some_and(|s| s.success()) {
        let tail: Vec<&str> = screen_text.lines().filter(|l| !l.trim().is_empty()).collect();
        let tail = tail[tail.len().saturating_sub(3)..].join(" | ");
        let code = outcome.status.and_then(|s| s.code()).map_or("a signal".to_string(), |c| format!("code {c}"));
        failure = Some(fail("crash", format!("LIGGGHTS exited with {code} and no ERROR line; screen ends: {tail}"), None));
    } else if print.as_ref().is_some_and(|p| !p.non_finite().is_empty()) {
        let n = &print.as_ref().unwrap().non_finite()[0];
        failure = Some(fail("nan", format!("series.txt line {}: {} in column `{}`", n.line, n.value, n.column), None));
    } else if print.is_none() {
        failure = Some(fail("no_output", "series.txt missing or unreadable".into(), None));
    } else {
        if let Some(r) = restart_file(&stage.kind).filter(|r| !dir.join(r).is_file()) {
            failure = Some(fail("no_output", format!("{r} was not written"), None));
        }
    }
    let thr = best.and_then(|l| l.throughput());
    let steps: u64 = best.map(|l| l.runs.iter().filter_map(|r| r.steps_run()).sum()).unwrap_or(0);
    let report = StageReport {
        name: stage.name.clone(),
        status: if failure.is_some() { "failed".into() } else { "ok".into() },
        wall_time_s: outcome.wall_s,
        steps,
        atoms: best.and_then(|l| l.atom_count()).unwrap_or(0),
        atom_steps_per_s: thr.map(|t| t.atom_steps_per_s()).unwrap_or(0.0),
        dir: rel.to_string(),
        reused: false,
    };
    Done { report, failure, log: best.cloned(), print, capped }
}

/// The restart file a stage writes for the stages that start from it.
fn restart_file(kind: &StageKind) -> Option<&'static str> {
    match kind {
        StageKind::Fill => Some("fill.restart"),
        StageKind::ShearPre { .. } => Some("preshear.restart"),
        _ => None,
    }
}

/// SHA-256 of the files of a finished stage that later work reads: its
/// series and its restart; `None` when one cannot be read.
fn output_hashes(stage: &Stage, dir: &Path) -> Option<BTreeMap<String, String>> {
    ["series.txt"]
        .into_iter()
        .chain(restart_file(&stage.kind))
        .map(|f| Some((f.to_string(), crate::util::sha256_hex(&std::fs::read(dir.join(f)).ok()?))))
        .collect()
}

/// What a stage is run with: a finished stage is reused only when all of
/// it is unchanged.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct StageKey {
    deck_sha256: String,
    /// SHA-256 of every mesh of the plan (a deck names its mesh files only).
    meshes_sha256: Vec<String>,
    program: PathBuf,
    ranks: usize,
}

/// `stage.json`: the key of a finished stage that passed its checks, its
/// wall time and the [`output_hashes`] a reuse checks again.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct StageStamp {
    #[serde(flatten)]
    key: StageKey,
    wall_s: f64,
    outputs: BTreeMap<String, String>,
}

/// File name of a stage's [`StageStamp`].
pub const STAGE_STAMP: &str = "stage.json";

/// The earlier run of `stage` in `dir`, if its stamp has `key` and its
/// outputs still hash and check as they did ([`check_stage`]); a stamp over
/// damaged outputs is not trusted: the stage runs again.
fn reuse_stage(stage: &Stage, dir: &Path, key: &StageKey) -> Option<Done> {
    let text = std::fs::read_to_string(dir.join(STAGE_STAMP)).ok()?;
    let old: StageStamp = serde_json::from_str(&text).ok()?;
    if &old.key != key || output_hashes(stage, dir).as_ref() != Some(&old.outputs) {
        return None;
    }
    use std::os::unix::process::ExitStatusExt;
    let outcome = process::Outcome {
        status: Some(std::process::ExitStatus::from_raw(0)),
        timed_out: false,
        wall_s: old.wall_s,
        screen: dir.join(process::SCREEN),
        log: dir.join(process::LOG),
    };
    let mut d = check_stage(stage, dir, &outcome, &stage.name);
    d.report.reused = true;
    d.failure.is_none().then_some(d)
}

/// Run every requested stage of `scene` with LIGGGHTS in `out_dir` (one
/// working directory per stage) and write `out_dir/responses.json`
/// atomically. Stages whose inputs are ready run side by side within
/// `opts.jobs` cores (each uses `ranks`). See [`crate::engine`] for the
/// failure semantics: stage failures are in the returned [`RunOutput`],
/// `Err` means nothing could be run.
pub fn run_scene(scene: &Scene, opts: &RunOptions, out_dir: &Path) -> Result<RunOutput, EngineError> {
    let started = Instant::now();
    let ranks = opts.ranks.unwrap_or(scene.numerics.ranks).max(1);
    let plan = deck::plan(scene, opts.tests.as_deref(), ranks)?;
    let program = executable(scene, plan.manifest.needs_plugin)?;
    if ranks > 1 {
        let m = scene.resolve(&scene.engine.mpirun);
        if find_program(&m).is_none() {
            return Err(EngineError::MissingProgram { what: "MPI launcher".into(), path: m, hint: "install OpenMPI or use 1 rank".into() });
        }
    }
    deck::render::write_plan(&plan, out_dir)?;
    let manifest = &plan.manifest;
    let timeout = Duration::from_secs_f64(opts.stage_timeout_s.unwrap_or(scene.numerics.stage_timeout_s));
    let slots = (opts.jobs.max(1) / ranks).max(1);

    let mut done: BTreeMap<String, Done> = BTreeMap::new();
    let mut skipped: Vec<String> = Vec::new();
    let mut reused: Vec<String> = Vec::new();
    let meshes_sha256: Vec<String> = manifest.meshes.iter().map(|m| m.sha256.clone()).collect();
    let key_of = |st: &Stage| StageKey {
        deck_sha256: st.sha256.clone(),
        meshes_sha256: meshes_sha256.clone(),
        program: program.clone(),
        ranks,
    };
    let say = |line: String| {
        if opts.progress {
            eprintln!("[{:>6.0} s] {line}", started.elapsed().as_secs_f64());
        }
    };
    let mut running: Vec<(usize, Running)> = Vec::new();
    let mut pending: Vec<usize> = (0..manifest.stages.len()).collect();
    while !pending.is_empty() || !running.is_empty() {
        // Start what is ready.
        let mut i = 0;
        while i < pending.len() && running.len() < slots {
            let st = &manifest.stages[pending[i]];
            let ready = match &st.depends_on {
                None => Some(true),
                Some(d) if skipped.contains(d) => Some(false),
                Some(d) => done.get(d).map(|x| x.failure.is_none()),
            };
            match ready {
                None => {
                    i += 1; // its dependency is still pending or running
                    continue;
                }
                Some(false) => {
                    skipped.push(st.name.clone());
                    pending.remove(i);
                    continue;
                }
                Some(true) => {}
            }
            let dir = out_dir.join(&st.name);
            let input_reused = st.depends_on.as_ref().is_none_or(|d| reused.contains(d));
            if let Some(d) = (opts.reuse_stages && input_reused).then(|| reuse_stage(st, &dir, &key_of(st))).flatten() {
                say(format!("{}: reused (finished earlier with this deck)", st.name));
                reused.push(st.name.clone());
                done.insert(st.name.clone(), d);
                pending.remove(i);
                continue;
            }
            // A stale stamp must not vouch for outputs this run overwrites.
            match std::fs::remove_file(dir.join(STAGE_STAMP)) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(EngineError::io(&dir, e)),
                _ => {}
            }
            let launch = Launch {
                program: program.clone(),
                mpirun: scene.resolve(&scene.engine.mpirun),
                ranks,
                dir,
                deck: st.deck.clone(),
                timeout,
            };
            let r = process::spawn(&launch).map_err(|e| EngineError::io(&launch.dir, e))?;
            say(format!("{}: started (at most {} steps)", st.name, st.max_steps));
            running.push((pending.remove(i), r));
        }
        // Collect what finished.
        let mut k = 0;
        while k < running.len() {
            let outcome = running[k].1.poll().map_err(|e| EngineError::io(out_dir, e))?;
            if let Some(outcome) = outcome {
                let (idx, _) = running.remove(k);
                let st = &manifest.stages[idx];
                let dir = out_dir.join(&st.name);
                let d = check_stage(st, &dir, &outcome, &st.name);
                match &d.failure {
                    None => {
                        let outputs = output_hashes(st, &dir).unwrap_or_default();
                        let stamp = StageStamp { key: key_of(st), wall_s: outcome.wall_s, outputs };
                        let p = dir.join(STAGE_STAMP);
                        let json = serde_json::to_string_pretty(&stamp).expect("stamp serializes");
                        crate::util::write_atomic(&p, json.as_bytes()).map_err(|e| EngineError::io(&p, e))?;
                        let r = &d.report;
                        say(format!("{}: ok in {:.0} s ({} steps, {:.2} M atom-steps/s)", st.name, r.wall_time_s, r.steps, r.atom_steps_per_s / 1e6));
                    }
                    Some(f) => say(format!("{}: failed ({}) after {:.0} s: {}", st.name, f.kind, outcome.wall_s, f.message)),
                }
                done.insert(st.name.clone(), d);
            } else {
                k += 1;
            }
        }
        std::thread::sleep(Duration::from_millis(100));
    }

    let output = assemble(scene, manifest, &done, &skipped, started.elapsed().as_secs_f64(), &program, ranks, out_dir);
    let json = serde_json::to_string_pretty(&output).expect("responses serialize");
    let p = out_dir.join("responses.json");
    crate::util::write_atomic(&p, json.as_bytes()).map_err(|e| EngineError::io(&p, e))?;
    Ok(output)
}

fn summary(stage: &str, c: &SetPointCheck) -> SetPointSummary {
    SetPointSummary {
        stage: stage.to_string(),
        target_kpa: c.target_pa / 1e3,
        mean_kpa: c.mean_pa / 1e3,
        std_kpa: c.std_pa / 1e3,
        relative_deviation: c.relative_deviation,
        warning: c.warning,
    }
}

/// Turn checked stages into `responses.json`.
fn assemble(
    scene: &Scene,
    manifest: &Manifest,
    done: &BTreeMap<String, Done>,
    skipped: &[String],
    wall_s: f64,
    program: &Path,
    ranks: usize,
    out_dir: &Path,
) -> RunOutput {
    use crate::report::run_figures;
    // Figures (relative path, outcome); a figure that fails is a warning.
    type Drawn = (&'static str, Result<(), crate::report::figures::FigureError>);
    let draw = |name: &'static str, f: &dyn Fn(&Path) -> Result<(), crate::report::figures::FigureError>| -> Drawn {
        (name, f(&out_dir.join(name)))
    };
    let mut figures: Vec<Drawn> = Vec::new();
    let mut failures: Vec<Failure> = Vec::new();
    let mut warnings: Vec<String> = Vec::new();
    let mut stages: Vec<StageReport> = Vec::new();
    for st in &manifest.stages {
        if let Some(d) = done.get(&st.name) {
            stages.push(d.report.clone());
            failures.extend(d.failure.clone());
            warnings.extend(d.capped.iter().cloned());
        } else if skipped.contains(&st.name) {
            stages.push(StageReport {
                name: st.name.clone(),
                status: "skipped".into(),
                wall_time_s: 0.0,
                steps: 0,
                atoms: 0,
                atom_steps_per_s: 0.0,
                dir: st.name.clone(),
                reused: false,
            });
        }
    }
    let ok = |name: &str| done.get(name).filter(|d| d.failure.is_none());
    let tool = |st: &Stage| -> Option<(&PrintFile, f64)> {
        ok(&st.name).and_then(|d| d.print.as_ref()).map(|p| (p, extract::tool_radius(manifest, &st.kind)))
    };
    let opts = extract::options(manifest, scene);
    let mut responses = BTreeMap::new();
    let mut details = Details {
        geometry: serde_json::to_value(&manifest.geometry).ok(),
        timestep: serde_json::to_value(manifest.timestep).ok(),
        ..Details::default()
    };
    let extraction_failure = |stage: &str, e: String| Failure {
        stage: stage.to_string(),
        kind: "extraction".into(),
        message: e,
        deck_line: None,
        log: format!("{stage}/series.txt"),
    };
    let by_kind = |f: &dyn Fn(&StageKind) -> bool| manifest.stages.iter().filter(|s| f(&s.kind)).collect::<Vec<_>>();
    let d_mean = scene.material.diameter_m;
    // I of a stage from the speed it ran at (the ω the deck printed over its
    // measurement window) and its achieved σ.
    let inertial = |omega: Option<f64>, r: f64, sigma: f64| -> Option<f64> {
        inertial_number_of_rotation(omega?, r, d_mean, DEFAULT_SHEAR_BAND_DIAMETERS, sigma, scene.material.density_kg_m3).ok()
    };

    if manifest.tests.contains(&TestKind::Shear) {
        let pre = by_kind(&|k| matches!(k, StageKind::ShearPre { .. }));
        let ys = by_kind(&|k| matches!(k, StageKind::ShearYield { .. }));
        let pre_ok = pre.first().and_then(|s| tool(s).map(|t| (*s, t)));
        let sigma_of = |s: &Stage| match s.kind {
            StageKind::ShearYield { sigma_pa } => sigma_pa,
            _ => unreachable!("selected by kind"),
        };
        let (ys_ok, ys_gone): (Vec<_>, Vec<_>) = ys.iter().map(|s| (*s, tool(s))).partition(|(_, t)| t.is_some());
        let unavailable: Vec<MissingYieldPoint> = ys_gone
            .iter()
            .map(|(s, _)| MissingYieldPoint {
                stage: s.name.clone(),
                target_pa: sigma_of(s),
                reason: if skipped.contains(&s.name) { "skipped".into() } else { "the stage failed (see failures)".into() },
            })
            .collect();
        if let (Some((pst, (pp, pr))), true) = (pre_ok, ys_ok.len() >= scene.shear.required_yield_points()) {
            let pre_t = ToolSeries { name: &pst.name, print: pp, radius_m: pr };
            let yts: Vec<(ToolSeries, f64)> = ys_ok
                .iter()
                .filter_map(|(s, t)| t.map(|(p, r)| (ToolSeries { name: &s.name, print: p, radius_m: r }, sigma_of(s))))
                .collect();
            match extract::shear(&pre_t, &yts, unavailable, scene.shear.pre_shear_pa, &opts) {
                Ok(t) => {
                    for (k, v) in t.responses() {
                        responses.insert(k, v);
                    }
                    details.set_points.push(summary("shear_pre", &t.pre_shear.set_point));
                    for m in &t.missing_yield_points {
                        warnings.push(format!(
                            "{}: no yield point at σ = {:.3} kPa ({}); the locus uses the other {}",
                            m.stage,
                            m.target_pa / 1e3,
                            m.reason,
                            t.yield_stages.len()
                        ));
                    }
                    for y in &t.yield_stages {
                        details.set_points.push(summary(&y.stage, &y.set_point));
                        if let Some(w) = &y.detection.warning {
                            warnings.push(format!("{}: yield point: {w}", y.stage));
                        }
                        if let Some(i) = inertial(y.omega_rad_s, pr, y.point.normal_stress_pa) {
                            details.inertial_numbers.insert(y.stage.clone(), i);
                        }
                    }
                    if let Some(i) = inertial(t.pre_shear.omega_rad_s, pr, t.pre_shear.normal_stress_pa) {
                        details.inertial_numbers.insert("shear_pre".into(), i);
                    }
                    if let Some(note) = &t.mohr_note {
                        warnings.push(format!("shear: Mohr analysis: {note}"));
                    }
                    figures.push(draw("figures/yield-locus.svg", &|p| run_figures::shear_locus(p, &t)));
                    figures.push(draw("figures/yield-windows.svg", &|p| run_figures::yield_windows(p, &t)));
                    details.shear = serde_json::to_value(&t).ok();
                }
                Err(e) => failures.push(extraction_failure("shear", e.to_string())),
            }
        }
    }
    if manifest.tests.contains(&TestKind::Compress) {
        for st in by_kind(&|k| matches!(k, StageKind::Compress { .. })) {
            let StageKind::Compress { steps_pa } = &st.kind else { continue };
            if let Some((p, r)) = tool(st) {
                let ts = ToolSeries { name: &st.name, print: p, radius_m: r };
                match extract::compress(&ts, steps_pa, manifest.geometry.vessel_height_m, &opts) {
                    Ok(c) => {
                        for (k, v) in c.responses() {
                            responses.insert(k, v);
                        }
                        for h in &c.holds {
                            details.set_points.push(summary(&h.stage, &h.set_point));
                        }
                        figures.push(draw("figures/compressibility.svg", &|p| run_figures::compressibility(p, &c)));
                        details.compress = serde_json::to_value(&c).ok();
                    }
                    Err(e) => failures.push(extraction_failure(&st.name, e.to_string())),
                }
            }
        }
    }
    if manifest.tests.contains(&TestKind::Wallfric) {
        for st in by_kind(&|k| matches!(k, StageKind::Wallfric { .. })) {
            let StageKind::Wallfric { steps_pa, .. } = &st.kind else { continue };
            if let Some((p, r)) = tool(st) {
                let ts = ToolSeries { name: &st.name, print: p, radius_m: r };
                match extract::wallfric(&ts, steps_pa, &opts) {
                    Ok(w) => {
                        for (k, v) in w.responses() {
                            responses.insert(k, v);
                        }
                        for h in &w.stages {
                            details.set_points.push(summary(&h.stage, &h.set_point));
                        }
                        // The largest I of the steps (the lowest σ at one speed).
                        if let Some(i) = w.stages.iter().filter_map(|h| inertial(h.omega_rad_s, r, h.normal_stress_pa)).reduce(f64::max) {
                            details.inertial_numbers.insert("wallfric".into(), i);
                        }
                        figures.push(draw("figures/wall-locus.svg", &|p| run_figures::wall_locus(p, &w)));
                        details.wallfric = serde_json::to_value(&w).ok();
                    }
                    Err(e) => failures.push(extraction_failure(&st.name, e.to_string())),
                }
            }
        }
    }
    for (name, r) in figures {
        match r {
            Ok(()) => details.figures.push(name.to_string()),
            Err(e) => warnings.push(e.to_string()),
        }
    }
    for s in &details.set_points {
        if s.warning {
            warnings.push(format!(
                "{}: normal stress {:.3} kPa is {:+.1} % off its set point {:.3} kPa",
                s.stage,
                s.mean_kpa,
                100.0 * s.relative_deviation,
                s.target_kpa
            ));
        }
    }
    for (stage, i) in &details.inertial_numbers {
        if *i > QUASI_STATIC_INERTIAL_NUMBER {
            warnings.push(format!("{stage}: inertial number {i:.2e} above {QUASI_STATIC_INERTIAL_NUMBER:e} (not quasi-static)"));
        }
    }
    // A response that was asked for but is missing is a failure already recorded.
    let complete = failures.is_empty() && skipped.is_empty();
    let fill = done.get("fill");
    let particle_count = fill
        .and_then(|d| d.print.as_ref())
        .and_then(|p| p.column("atoms").ok().and_then(|a| a.last().copied()))
        .unwrap_or(0.0) as u64;
    let version = fill
        .and_then(|d| d.log.as_ref())
        .and_then(|l| l.version.as_ref())
        .map(|v| v.banner.clone())
        .unwrap_or_else(|| "unknown".into());
    let (atom_steps, stage_wall): (f64, f64) = stages
        .iter()
        .filter(|s| s.atom_steps_per_s > 0.0)
        .map(|s| (s.atom_steps_per_s * loop_wall(done.get(&s.name)), loop_wall(done.get(&s.name))))
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    RunOutput {
        status: if complete { RunStatus::Ok } else { RunStatus::Failed },
        responses: responses.into_iter().collect::<BTreeMap<ResponseKey, f64>>(),
        details,
        provenance: Provenance {
            engine: "liggghts".into(),
            version,
            executable: program.display().to_string(),
            deck_hash: manifest.deck_hash.clone(),
            seed: scene.seed,
            wall_time_s: wall_s,
            particle_count,
            atom_steps_per_s: if stage_wall > 0.0 { atom_steps / stage_wall } else { 0.0 },
            ranks,
            scene: scene.source.display().to_string(),
            ft4cal_version: env!("CARGO_PKG_VERSION").into(),
        },
        stages,
        failures,
        warnings,
    }
}

/// Σ `Loop time` wall seconds of a stage.
fn loop_wall(d: Option<&Done>) -> f64 {
    d.and_then(|d| d.log.as_ref()).and_then(|l| l.throughput()).map(|t| t.wall_s).unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn capture(name: &str) -> Vec<u8> {
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/liggghts").join(name)).unwrap()
    }

    /// LIGGGHTS 3.8 sometimes prints an ERROR a second time from freed
    /// memory, so the screen capture holds bytes that are not UTF-8. The
    /// stage must still fail as `error` with the message and deck line, as
    /// it does on a clean capture (a CI run once reported it as `crash`).
    #[test]
    fn an_error_on_a_garbled_screen_is_still_an_error_with_its_deck_line() {
        let status = std::process::Command::new("false").status().unwrap();
        let stage = Stage {
            name: "fill".into(),
            kind: StageKind::Fill,
            depends_on: None,
            deck: "in.deck".into(),
            sha256: String::new(),
            max_steps: 0,
        };
        for garble in [&b""[..], &b" r\xfe,W (./src/modify.cpp:850)\n"[..]] {
            let dir = tempfile::tempdir().unwrap();
            let mut screen = capture("error.screen");
            screen.extend_from_slice(garble);
            std::fs::write(dir.path().join(process::SCREEN), &screen).unwrap();
            std::fs::write(dir.path().join(process::LOG), capture("error.log")).unwrap();
            std::fs::write(dir.path().join("in.deck"), capture("error.in")).unwrap();
            let outcome = process::Outcome {
                status: Some(status),
                timed_out: false,
                wall_s: 1.0,
                screen: dir.path().join(process::SCREEN),
                log: dir.path().join(process::LOG),
            };
            let done = check_stage(&stage, dir.path(), &outcome, "fill");
            let f = done.failure.expect("a failed stage");
            assert_eq!(f.kind, "error", "{f:?}");
            assert_eq!(f.message, "LIGGGHTS: Invalid fix style: \"wall/granx\"");
            let n = String::from_utf8(capture("error.in")).unwrap().lines().position(|l| l.starts_with("fix bad")).unwrap() + 1;
            assert_eq!(f.deck_line.as_deref(), Some(format!("in.deck:{n}: fix bad all wall/granx model hertz").as_str()));
        }
    }
}
