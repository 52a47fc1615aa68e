//! Verification of the ft4cal cohesion-model plugins (cohesion_models_cpp/)
//! inside Debian's LIGGGHTS, through the driver `liggghts/build/liggghts-ft4`.
//!
//! Each case drives one contact (a particle pair, a particle on a primitive
//! wall, a particle on a mesh wall) by prescribed motion: the moving
//! particle follows `fix move linear` / `fix move wiggle` and there is no
//! integrator, so positions and velocities are exactly prescribed while
//! LIGGGHTS computes the contact forces (liggghts/verify/contact.in). The
//! path: load → unload (restart point) → separation → reload → unload, then
//! a sine wiggle that separates and reloads inside one run (no neighbour
//! rebuild in between). Before the unload, a `run 0` shows the set-up force
//! pass a deeper overlap that must not enter the history. Positions,
//! velocities and forces are dumped every step.
//!
//! The test recomputes the normal force of every recorded step from the
//! recorded positions and velocities with the Hertz + damping law and the cohesion
//! formulas of `docs/contact-law.md`, with its own history bookkeeping (maxima
//! since the contact closed, this step included, forgotten when it opens),
//! and requires agreement to 1e-9. It also requires that three faulty
//! history rules (no memory, never reset, set-up pass updates) miss the
//! recorded forces clearly, that a restart in mid-unload and a 2-rank run
//! reproduce the forces, and that the reload follows the loading curve.
//!
//! Tolerance: 1e-9 of the force scale |k_n δn| + |γ_n v_n| + |F_coh| of the
//! step (the net force crosses zero during unloading, so a relative error of
//! the net force is meaningless there). Both sides evaluate the same closed
//! formulas in double precision; the dump prints 17 significant digits; the
//! only differences are rounding order, ~1e-15 of the scale.
//!
//! The tests need the driver: `liggghts/install.sh` (CI) or
//! `liggghts/build-plugins.sh` builds it. A missing driver is a failure.

use crate::helpers::{driver, repo};
use ft4cal::engine::process::{self, Launch};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Wall-clock limit of one LIGGGHTS run of these tests (each takes seconds).
const LIGGGHTS_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(600);

/// Relative tolerance on every recorded force (see module docs).
const TOLERANCE: f64 = 1e-9;
/// A wrong history treatment must miss the recorded forces by more than
/// this (relative to the force scale) somewhere, or the test could not fail.
const DISCRIMINATION: f64 = 1e-4;


/// Materials and prescribed motion of the verification decks (SI units).
/// Particle 1 is type 1; particle 2 and the wall are type 2.
#[derive(Clone, Copy)]
struct Setup {
    r1: f64,
    r2: f64,
    rho1: f64,
    rho2: f64,
    young1: f64,
    young2: f64,
    poisson: f64,
    restitution: f64,
    speed: f64,
    dt: f64,
    gap: f64,
    /// Extra overlap [m] seen only by the set-up pass after the load.
    probe: f64,
}

const SETUP: Setup = Setup {
    r1: 1.0e-4,
    r2: 0.8e-4,
    rho1: 1540.0,
    rho2: 2000.0,
    young1: 2.0e7,
    young2: 3.0e7,
    poisson: 0.3,
    restitution: 0.5,
    speed: 0.01,
    dt: 1.0e-7,
    gap: 1.0e-7,
    probe: 2.0e-7,
};

/// Step counts of the motion segments: load 700 (100 to touch, then 600 nm
/// of overlap), unload 300 + 400 (restart point after the 300), reload 500,
/// unload 300 (to a smaller maximum than the first loading), then two
/// periods of a sine wiggle (amplitude WIGGLE_AMPLITUDE around 100 nm
/// overlap) that separate and reload the contact inside one run.
const SEGMENTS: [(&str, u32); 6] = [
    ("nload", 700),
    ("nunload1", 300),
    ("nunload2", 400),
    ("nreload", 500),
    ("nunload3", 300),
    ("nwiggle", 1200),
];
/// Wiggle amplitude [m] and period [steps].
const WIGGLE_AMPLITUDE: f64 = 3.0e-7;
const WIGGLE_PERIOD_STEPS: f64 = 600.0;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Case {
    /// Particle 2 pressed onto particle 1.
    Pair,
    /// Particle 1 pressed onto the primitive plane x = 0.
    Wall,
    /// Particle 1 pressed onto the mesh plane x = 0 (plane_x0.stl).
    Mesh,
}

impl Case {
    fn name(self) -> &'static str {
        match self {
            Case::Pair => "pair",
            Case::Wall => "wall",
            Case::Mesh => "mesh",
        }
    }
}

/// The four plugin models with their (1,2) type-pair parameters.
#[derive(Clone, Copy, Debug)]
enum Model {
    /// LIGGGHTS built-in: F = cohE·A
    Sjkr2 { coh_e: f64 },
    /// F = cohE·A + Bo·W
    Sjkr3 { coh_e: f64, bo: f64 },
    /// F = cohE·(k·A + (1-k)·A_max) + Bo·W
    SjkrHys { coh_e: f64, bo: f64, k_hys: f64 },
    /// F = Bo·W·(D_max/D)², D = (D_max - D_min)·exp(-k·F_h,max) + D_min;
    /// `distances` = Some((D_max, D_min)) sets the scalars, None keeps the
    /// shipped defaults.
    Hvdw {
        bo: f64,
        k: f64,
        distances: Option<(f64, f64)>,
    },
    /// F = (Bo_max - Bo_i)·W·(1 - exp(-F_h,max/W)) + Bo_i·W, W with gravity g
    Hsf { bo_i: f64, bo_max: f64, g: f64 },
}

/// HVDW distances as shipped (docs/contact-law.md#cohesion-models defaults; the deck does not set them).
const HVDW_D_MAX: f64 = 10e-9;
const HVDW_D_MIN: f64 = 4e-9;
const GRAVITY: f64 = 9.81;

impl Model {
    fn keyword(self) -> &'static str {
        match self {
            Model::Sjkr2 { .. } => "sjkr2",
            Model::Sjkr3 { .. } => "sjkr3",
            Model::SjkrHys { .. } => "sjkr_hys",
            Model::Hvdw { .. } => "hvdw",
            Model::Hsf { .. } => "hsf",
        }
    }

    /// The `-var` values the model blocks liggghts/verify/model_*.in read.
    fn vars(self) -> Vec<(&'static str, f64)> {
        match self {
            Model::Sjkr2 { coh_e } => vec![("cohE", coh_e)],
            Model::Sjkr3 { coh_e, bo } => vec![("cohE", coh_e), ("bo", bo)],
            Model::SjkrHys { coh_e, bo, k_hys } => {
                vec![("cohE", coh_e), ("bo", bo), ("khys", k_hys)]
            }
            Model::Hvdw { bo, k, distances } => {
                let mut v = vec![("bo", bo), ("dfc", k)];
                if let Some((d_max, d_min)) = distances {
                    v.extend([("dmax", d_max), ("dmin", d_min)]);
                }
                v
            }
            Model::Hsf { bo_i, bo_max, g } => vec![("bo", bo_i), ("bomax", bo_max), ("g", g)],
        }
    }

    /// Word-valued `-var` switches of the model blocks.
    fn switches(self) -> Vec<(&'static str, &'static str)> {
        match self {
            Model::Hvdw { distances, .. } => {
                vec![(
                    "hvdwdist",
                    if distances.is_some() {
                        "set"
                    } else {
                        "default"
                    },
                )]
            }
            _ => Vec::new(),
        }
    }

    fn has_history(self) -> bool {
        !matches!(self, Model::Sjkr2 { .. } | Model::Sjkr3 { .. })
    }

    fn gravity(self) -> f64 {
        match self {
            Model::Hsf { g, .. } => g,
            _ => GRAVITY,
        }
    }

    /// Attractive force magnitude [N] from the contact area `area` [m²],
    /// its maximum `area_max`, the maximum elastic force `fh_max` [N] and
    /// the reference weight `w` [N].
    fn attraction(self, area: f64, area_max: f64, fh_max: f64, w: f64) -> f64 {
        match self {
            Model::Sjkr2 { coh_e } => coh_e * area,
            Model::Sjkr3 { coh_e, bo } => coh_e * area + bo * w,
            Model::SjkrHys { coh_e, bo, k_hys } => {
                coh_e * (k_hys * area + (1.0 - k_hys) * area_max) + bo * w
            }
            Model::Hvdw { bo, k, distances } => {
                let (d_max, d_min) = distances.unwrap_or((HVDW_D_MAX, HVDW_D_MIN));
                let d = (d_max - d_min) * (-k * fh_max).exp() + d_min;
                bo * w * (d_max / d).powi(2)
            }
            Model::Hsf { bo_i, bo_max, g: _ } => {
                (bo_max - bo_i) * w * (1.0 - (-fh_max / w).exp()) + bo_i * w
            }
        }
    }
}

/// The parameter sets under test: chosen so that every term matters (the
/// cohesion is of the order of the elastic force: sjkr3's Bo·W = 1.5e-4 N
/// against F_el = 5.5e-5 N at the 600 nm pair overlap, and the history terms
/// change the force by percent on unloading). HSF uses g = 1e4 m/s² so that
/// F_h,max/W is of order one (with 9.81, F_h,max/W ≈ 1.1e3 and F_h reaches
/// W at about 1 % of the overlap).
const MODELS: [Model; 4] = [
    Model::Sjkr3 {
        coh_e: 1e5,
        bo: 3000.0,
    },
    Model::SjkrHys {
        coh_e: 2e5,
        bo: 3000.0,
        k_hys: 0.6,
    },
    Model::Hvdw {
        bo: 3000.0,
        k: 2e4,
        distances: None,
    },
    Model::Hsf {
        bo_i: 1.0,
        bo_max: 3.0,
        g: 1e4,
    },
];

/// One atom row of a dump frame.
#[derive(Clone, Copy, Debug)]
struct AtomRow {
    x: [f64; 3],
    v: [f64; 3],
    f: [f64; 3],
}

/// One dump frame: time step and atoms by id.
#[derive(Clone, Debug)]
struct Frame {
    step: u64,
    atoms: BTreeMap<u32, AtomRow>,
}

/// Reads a LIGGGHTS `dump custom` file with columns id x y z vx vy vz fx fy
/// fz through the project's one dump parser (`ft4cal::parse::parse_dump_file`).
fn read_dump(path: &Path) -> Vec<Frame> {
    let dump = ft4cal::parse::parse_dump_file(path).unwrap_or_else(|e| panic!("dump {}: {e}", path.display()));
    assert!(!dump.truncated, "{}: ends inside a frame", path.display());
    dump.snapshots
        .iter()
        .map(|snap| {
            let t = &snap.atoms;
            assert_eq!(t.columns(), ["id", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"], "{}:{}: unexpected columns", path.display(), snap.line);
            let atoms = (0..t.len())
                .map(|i| {
                    let c = t.row(i).expect("row within the table");
                    (c[0] as u32, AtomRow { x: [c[1], c[2], c[3]], v: [c[4], c[5], c[6]], f: [c[7], c[8], c[9]] })
                })
                .collect();
            Frame { step: snap.timestep, atoms }
        })
        .collect()
}

/// How the independent model keeps its per-contact maxima. `Correct` is the
/// rule of `docs/contact-law.md#history-rules`; the three others are the classic faults, used to prove the test can
/// tell them apart.
#[derive(Clone, Copy, PartialEq, Debug)]
enum HistoryRule {
    /// Maxima since the contact closed, this step included.
    Correct,
    /// No memory: maxima are the current values.
    Memoryless,
    /// Maxima never forgotten when the contact opens.
    NeverReset,
    /// Maxima also taken from the set-up pass (the probe overlap after the
    /// load segment).
    SetupPassUpdates,
}

/// The docs/contact-law.md normal force on the moving particle for every frame.
/// Returns (expected force along x, force scale) per frame; (0, 0) when the
/// surfaces do not overlap.
fn expected_forces(
    frames: &[Frame],
    case: Case,
    model: Model,
    rule: HistoryRule,
) -> Vec<(f64, f64)> {
    let s = SETUP;
    let (r_i, r_j) = (s.r1, if case == Case::Pair { s.r2 } else { 0.0 });
    // docs/contact-law.md: R*, m*, E*, β. Wall: R* = r_i, m* = m_i, wall type 2 material.
    let mass = |r: f64, rho: f64| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * rho;
    let (m1, m2) = (mass(s.r1, s.rho1), mass(s.r2, s.rho2));
    let (r_eff, m_eff) = match case {
        Case::Pair => (r_i * r_j / (r_i + r_j), m1 * m2 / (m1 + m2)),
        Case::Wall | Case::Mesh => (r_i, m1),
    };
    let nu2 = 1.0 - s.poisson * s.poisson;
    let e_eff = 1.0 / (nu2 / s.young1 + nu2 / s.young2);
    let ln_e = s.restitution.ln();
    let beta = ln_e / (ln_e * ln_e + std::f64::consts::PI.powi(2)).sqrt();
    // docs/contact-law.md#cohesion-models: reference weight and area.
    let (d_ref, rho_ref) = match case {
        Case::Pair => (4.0 * r_i * r_j / (r_i + r_j), 0.5 * (s.rho1 + s.rho2)),
        Case::Wall | Case::Mesh => (2.0 * r_i, s.rho1),
    };
    let w = rho_ref * model.gravity() * std::f64::consts::PI * d_ref.powi(3) / 6.0;
    let area_radius = match case {
        Case::Pair => 2.0 * r_eff,
        Case::Wall | Case::Mesh => r_i,
    };

    let (mut area_max, mut fh_max) = (0.0_f64, 0.0_f64);
    let mut touching_before = false;
    frames
        .iter()
        .map(|fr| {
            // Normal direction from the fixed body to the moving particle.
            let (gap_vec, v_rel) = match case {
                Case::Pair => {
                    let (a, b) = (fr.atoms[&1], fr.atoms[&2]);
                    (sub(b.x, a.x), sub(b.v, a.v))
                }
                Case::Wall | Case::Mesh => {
                    let a = fr.atoms[&1];
                    ([a.x[0], 0.0, 0.0], a.v)
                }
            };
            let dist = dot(gap_vec, gap_vec).sqrt();
            let overlap = r_i + r_j - dist;
            if overlap <= 0.0 {
                touching_before = false;
                if rule != HistoryRule::NeverReset {
                    area_max = 0.0;
                    fh_max = 0.0;
                }
                return (0.0, 0.0);
            }
            let en = [gap_vec[0] / dist, gap_vec[1] / dist, gap_vec[2] / dist];
            let vn = dot(v_rel, en);
            let sqrt_rd = (r_eff * overlap).sqrt();
            let s_n = 2.0 * e_eff * sqrt_rd;
            let k_n = 4.0 / 3.0 * e_eff * sqrt_rd;
            let gamma_n = -2.0 * (5.0_f64 / 6.0).sqrt() * beta * (s_n * m_eff).sqrt();
            let f_elastic = k_n * overlap;
            let f_damping = -gamma_n * vn;
            let area = 2.0 * std::f64::consts::PI * area_radius * overlap;
            if !touching_before && rule == HistoryRule::Correct {
                area_max = 0.0;
                fh_max = 0.0;
            }
            touching_before = true;
            if rule == HistoryRule::SetupPassUpdates && fr.step == u64::from(SEGMENTS[0].1) {
                let deeper = overlap + s.probe;
                let sqrt_rd = (r_eff * deeper).sqrt();
                area_max = area_max.max(2.0 * std::f64::consts::PI * area_radius * deeper);
                fh_max = fh_max.max(4.0 / 3.0 * e_eff * sqrt_rd * deeper);
            }
            let (a_max, f_max) = match rule {
                HistoryRule::Memoryless => (area, f_elastic),
                _ => {
                    area_max = area_max.max(area);
                    fh_max = fh_max.max(f_elastic);
                    (area_max, fh_max)
                }
            };
            let f_coh = model.attraction(area, a_max, f_max, w);
            let f_n = f_elastic + f_damping - f_coh;
            (f_n * en[0], f_elastic.abs() + f_damping.abs() + f_coh.abs())
        })
        .collect()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Id of the particle the prescribed motion drives.
fn mover(case: Case) -> u32 {
    match case {
        Case::Pair => 2,
        Case::Wall | Case::Mesh => 1,
    }
}

/// Worst deviation |F_lmp - F_exp| / scale over all frames (0 where both
/// are exactly zero; infinite where only one of them is).
fn worst_deviation(frames: &[Frame], expected: &[(f64, f64)], case: Case) -> (f64, u64) {
    let mut worst = (0.0_f64, 0_u64);
    for (fr, &(f_exp, scale)) in frames.iter().zip(expected) {
        let f = fr.atoms[&mover(case)].f;
        let dev = if scale == 0.0 {
            if f == [0.0; 3] { 0.0 } else { f64::INFINITY }
        } else {
            let transverse = f[1].abs().max(f[2].abs());
            ((f[0] - f_exp).abs().max(transverse)) / scale
        };
        if dev > worst.0 || dev.is_nan() {
            worst = (dev, fr.step);
        }
    }
    worst
}

/// Runs the verification decks of one model and case in a scratch folder.
struct Run {
    model: Model,
    case: Case,
    dir: PathBuf,
    /// Debian's stock `liggghts` instead of the driver (stock models only;
    /// it runs them on its generic path).
    stock: bool,
}

impl Run {
    fn command(&self, tag: &str, deck: &str, ranks: u32, part: &str) -> (Launch, PathBuf, PathBuf) {
        let out = self.dir.join(format!("{tag}.dump"));
        let log = self.dir.join(format!("{tag}.log"));
        let program = if self.stock { PathBuf::from("liggghts") } else { driver() };
        let mut args: Vec<String> = Vec::new();
        let verify = repo("liggghts/verify");
        let s = SETUP;
        args.extend(["-in".into(), verify.join(deck).display().to_string(), "-log".into(), log.display().to_string()]);
        let mut var = |k: &str, v: String| {
            args.extend(["-var".to_string(), k.to_string(), v]);
        };
        var("dir", verify.display().to_string());
        var("out", out.display().to_string());
        var("model", self.model.keyword().into());
        var("case", self.case.name().into());
        var("part", part.into());
        var(
            "restart",
            self.dir
                .join(format!("{}.restart", self.model.keyword()))
                .display()
                .to_string(),
        );
        for (k, v) in [
            ("r1", s.r1),
            ("r2", s.r2),
            ("rho1", s.rho1),
            ("rho2", s.rho2),
            ("E1", s.young1),
            ("E2", s.young2),
            ("nu", s.poisson),
            ("e", s.restitution),
            ("v", s.speed),
            ("dt", s.dt),
            ("gap", s.gap),
            ("probe", s.probe),
            ("amp", WIGGLE_AMPLITUDE),
            ("period", WIGGLE_PERIOD_STEPS * s.dt),
        ] {
            var(k, format!("{v:e}"));
        }
        for (k, n) in SEGMENTS {
            var(k, n.to_string());
        }
        for (k, v) in self.model.vars() {
            var(k, format!("{v:e}"));
        }
        for (k, w) in self.model.switches() {
            var(k, w.to_owned());
        }
        let launch = Launch {
            program,
            mpirun: PathBuf::from("mpirun"),
            ranks: ranks as usize,
            dir: self.dir.clone(),
            args,
            timeout: LIGGGHTS_TIMEOUT,
        };
        (launch, out, log)
    }

    /// Runs `deck` on `ranks` MPI ranks and returns the recorded frames.
    fn run(&self, tag: &str, deck: &str, ranks: u32, part: &str) -> Vec<Frame> {
        let (launch, out, log) = self.command(tag, deck, ranks, part);
        let ended = process::run_to_end(&launch).expect("start LIGGGHTS");
        let log_text = std::fs::read_to_string(&log).unwrap_or_default();
        let screen = ft4cal::parse::read_text(&ended.screen).unwrap_or_default();
        assert!(
            ended.status.is_some_and(|s| s.success()) && !log_text.contains("ERROR"),
            "{} {} ({deck}, {ranks} rank(s)) failed: {:?} (timed out: {})\n--- log tail ---\n{}\n--- screen tail ---\n{}",
            self.model.keyword(),
            self.case.name(),
            ended.status,
            ended.timed_out,
            tail(&log_text, 15),
            tail(&screen, 15)
        );
        // An unregistered combination would run LIGGGHTS's generic variant;
        // Debian's own sjkr2 runs only on it.
        let generic = log_text.contains("whitelist") || screen.contains("whitelist");
        assert_eq!(
            generic,
            self.stock,
            "{} {} (stock {}): generic variant used = {generic}:\n{}",
            self.model.keyword(),
            self.case.name(),
            self.stock,
            tail(&log_text, 30)
        );
        read_dump(&out)
    }
}

fn tail(s: &str, n: usize) -> String {
    let lines: Vec<&str> = s.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

/// Full path of one model and case: load/unload/reload against the
/// formulas, discrimination of wrong history rules, reload equal to loading,
/// and a restart in mid-unload continuing the same curve.
fn verify_model_case(model: Model, case: Case) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let run = Run {
        model,
        case,
        dir: tmp.path().to_path_buf(),
        stock: false,
    };
    let full = run.run("full", "contact.in", 1, "all");
    let total: u32 = SEGMENTS.iter().map(|s| s.1).sum();
    assert_eq!(
        full.len() as u32,
        total + 1,
        "one frame per step 0..={total}"
    );

    let expected = expected_forces(&full, case, model, HistoryRule::Correct);
    let (dev, step) = worst_deviation(&full, &expected, case);
    println!(
        "plugin-verify {} {}: worst deviation {dev:.3e} (step {step})",
        model.keyword(),
        case.name()
    );
    assert!(
        dev <= TOLERANCE,
        "{} {}: force deviates by {dev:e} of the force scale at step {step}",
        model.keyword(),
        case.name()
    );
    // The contact must really open and close again in the run.
    let touching: Vec<bool> = expected.iter().map(|e| e.1 > 0.0).collect();
    let closings = touching.windows(2).filter(|w| !w[0] && w[1]).count();
    assert_eq!(
        closings, 4,
        "expected four contact closings (load, reload, two in the wiggle)"
    );

    // The recorded forces must reject the faulty history rules.
    if model.has_history() {
        for rule in [
            HistoryRule::Memoryless,
            HistoryRule::NeverReset,
            HistoryRule::SetupPassUpdates,
        ] {
            let wrong = expected_forces(&full, case, model, rule);
            let (dev, _) = worst_deviation(&full, &wrong, case);
            println!(
                "plugin-verify {} {}: rule {rule:?} misses by {dev:.3e}",
                model.keyword(),
                case.name()
            );
            assert!(
                dev > DISCRIMINATION,
                "{} {}: history rule {rule:?} fits the recorded forces too ({dev:e}); the test cannot see history faults",
                model.keyword(),
                case.name()
            );
        }
    }

    // After separation the reload follows the loading curve: the same
    // overlap gives the same force as during the first loading (damping
    // has the same sign on both), to the tolerance.
    reload_follows_loading(&full, case, model);

    // Restart in mid-unload: the continued run gives the same forces.
    let first = run.run("first", "contact.in", 1, "first");
    let second = run.run("second", "contact_restart.in", 1, "all");
    let restart_step = first.last().expect("frames before restart").step;
    let mut joined = first.clone();
    joined.extend(second.into_iter().filter(|f| f.step > restart_step));
    assert_eq!(
        joined.len(),
        full.len(),
        "restart run covers the same steps"
    );
    let expected_joined = expected_forces(&joined, case, model, HistoryRule::Correct);
    let (dev, step) = worst_deviation(&joined, &expected_joined, case);
    println!(
        "plugin-verify {} {} restart: worst deviation {dev:.3e} (step {step})",
        model.keyword(),
        case.name()
    );
    assert!(
        dev <= TOLERANCE,
        "{} {} after restart: deviation {dev:e} at step {step}",
        model.keyword(),
        case.name()
    );
    let (dev, step) = same_forces(&full, &joined, mover(case));
    assert!(
        dev <= TOLERANCE,
        "{} {}: restart changes the force by {dev:e} at step {step}",
        model.keyword(),
        case.name()
    );

    if case == Case::Pair {
        // 2 MPI ranks: the two particles sit on different ranks (the box is
        // split at x = 0), each sees the other as a ghost.
        let two = run.run("ranks2", "contact.in", 2, "all");
        let expected2 = expected_forces(&two, case, model, HistoryRule::Correct);
        let (dev, step) = worst_deviation(&two, &expected2, case);
        println!(
            "plugin-verify {} pair 2 ranks: worst deviation {dev:.3e} (step {step})",
            model.keyword()
        );
        assert!(
            dev <= TOLERANCE,
            "{} pair on 2 ranks: deviation {dev:e} at step {step}",
            model.keyword()
        );
        for id in [1, 2] {
            let (dev, step) = same_forces(&full, &two, id);
            assert!(
                dev <= TOLERANCE,
                "{} pair: 2 ranks differ from 1 rank on atom {id} by {dev:e} at step {step}",
                model.keyword()
            );
        }
        // Newton's third law on the pair.
        let (dev, step) = action_reaction(&two);
        assert!(
            dev <= TOLERANCE,
            "{} pair on 2 ranks: F1 + F2 = {dev:e} at step {step}",
            model.keyword()
        );
    }
}

/// Largest |F_a - F_b| / max(|F_a|, |F_b|) of atom `id` over matching steps.
fn same_forces(a: &[Frame], b: &[Frame], id: u32) -> (f64, u64) {
    let mut worst = (0.0_f64, 0_u64);
    for (fa, fb) in a.iter().zip(b) {
        assert_eq!(fa.step, fb.step, "frames out of step");
        let (x, y) = (fa.atoms[&id].f[0], fb.atoms[&id].f[0]);
        let scale = x.abs().max(y.abs());
        let dev = if scale == 0.0 {
            0.0
        } else {
            (x - y).abs() / scale
        };
        if dev > worst.0 {
            worst = (dev, fa.step);
        }
    }
    worst
}

fn action_reaction(frames: &[Frame]) -> (f64, u64) {
    let mut worst = (0.0_f64, 0_u64);
    for fr in frames {
        let (a, b) = (fr.atoms[&1].f[0], fr.atoms[&2].f[0]);
        let scale = a.abs().max(b.abs());
        let dev = if scale == 0.0 {
            0.0
        } else {
            (a + b).abs() / scale
        };
        if dev > worst.0 {
            worst = (dev, fr.step);
        }
    }
    worst
}

/// Reload steps (second closing) against the first-loading step with the
/// same overlap. Both segments start from the same separated position at
/// the same speed, so their overlaps coincide (to rounding, checked) and a
/// stale maximum from the first contact would show at the percent level.
fn reload_follows_loading(frames: &[Frame], case: Case, model: Model) {
    let expected = expected_forces(frames, case, model, HistoryRule::Correct);
    let overlap = |fr: &Frame| -> f64 {
        match case {
            Case::Pair => SETUP.r1 + SETUP.r2 - (fr.atoms[&2].x[0] - fr.atoms[&1].x[0]),
            Case::Wall | Case::Mesh => SETUP.r1 - fr.atoms[&1].x[0],
        }
    };
    let touching: Vec<bool> = expected.iter().map(|e| e.1 > 0.0).collect();
    let starts: Vec<usize> = (1..frames.len())
        .filter(|&i| touching[i] && !touching[i - 1])
        .collect();
    let end_of = |s: usize| {
        (s..frames.len())
            .find(|&i| frames[i].atoms[&mover(case)].v[0] > 0.0)
            .unwrap_or(frames.len())
    };
    let load: Vec<usize> = (starts[0]..end_of(starts[0])).collect();
    let (mut worst, mut worst_shift) = (0.0_f64, 0.0_f64);
    let reload = starts[1]..end_of(starts[1]);
    assert!(reload.len() > 100, "reload segment too short: {reload:?}");
    for i in reload {
        let d = overlap(&frames[i]);
        let k = *load
            .iter()
            .min_by(|&&a, &&b| {
                (overlap(&frames[a]) - d)
                    .abs()
                    .total_cmp(&(overlap(&frames[b]) - d).abs())
            })
            .expect("loading steps");
        worst_shift = worst_shift.max((overlap(&frames[k]) - d).abs() / d);
        let (f, f_load) = (
            frames[i].atoms[&mover(case)].f[0],
            frames[k].atoms[&mover(case)].f[0],
        );
        worst = worst.max((f - f_load).abs() / expected[i].1);
    }
    println!(
        "plugin-verify {} {}: reload vs loading curve {worst:.3e} (overlap shift {worst_shift:.1e})",
        model.keyword(),
        case.name()
    );
    assert!(
        worst_shift < 1e-9,
        "reload overlaps are not on the loading grid ({worst_shift:e})"
    );
    assert!(
        worst < 1e-6,
        "{} {}: reload departs from the loading curve by {worst:e}",
        model.keyword(),
        case.name()
    );
}

/// The plugin's optimised hertz/history/sjkr2 variant against Debian's own
/// (generic-path) sjkr2 on the same decks, and both against F = cohE·A.
#[test]
fn plugin_sjkr2_optimised_variant_matches_stock() {
    let model = Model::Sjkr2 { coh_e: 2e5 };
    for case in [Case::Pair, Case::Wall, Case::Mesh] {
        let tmp = tempfile::tempdir().expect("temp dir");
        let mut run = Run {
            model,
            case,
            dir: tmp.path().to_path_buf(),
            stock: true,
        };
        let stock = run.run("stock", "contact.in", 1, "all");
        run.stock = false;
        let plugin = run.run("plugin", "contact.in", 1, "all");
        for (name, frames) in [("stock", &stock), ("plugin", &plugin)] {
            let expected = expected_forces(frames, case, model, HistoryRule::Correct);
            let (dev, step) = worst_deviation(frames, &expected, case);
            println!(
                "plugin-verify sjkr2 {} {name}: worst deviation {dev:.3e} (step {step})",
                case.name()
            );
            assert!(
                dev <= TOLERANCE,
                "sjkr2 {} {name}: deviation {dev:e} at step {step}",
                case.name()
            );
        }
        let (dev, step) = same_forces(&stock, &plugin, mover(case));
        println!(
            "plugin-verify sjkr2 {}: plugin vs stock {dev:.3e}",
            case.name()
        );
        assert!(
            dev <= TOLERANCE,
            "sjkr2 {}: plugin variant differs from stock by {dev:e} at step {step}",
            case.name()
        );
    }
}

#[test]
fn plugin_sjkr3_pair_wall_mesh() {
    verify_model_case(MODELS[0], Case::Pair);
    verify_model_case(MODELS[0], Case::Wall);
    verify_model_case(MODELS[0], Case::Mesh);
}

#[test]
fn plugin_sjkr_hys_pair_wall_mesh() {
    verify_model_case(MODELS[1], Case::Pair);
    verify_model_case(MODELS[1], Case::Wall);
    verify_model_case(MODELS[1], Case::Mesh);
}

#[test]
fn plugin_hvdw_pair_wall_mesh() {
    verify_model_case(MODELS[2], Case::Pair);
    verify_model_case(MODELS[2], Case::Wall);
    verify_model_case(MODELS[2], Case::Mesh);
    // The scalars maximumDistance / minimumDistance, when a deck sets them.
    let Model::Hvdw { bo, k, .. } = MODELS[2] else {
        unreachable!()
    };
    let custom = Model::Hvdw {
        bo,
        k,
        distances: Some((12e-9, 3e-9)),
    };
    verify_model_case(custom, Case::Pair);
}

#[test]
fn plugin_hsf_pair_wall_mesh() {
    verify_model_case(MODELS[3], Case::Pair);
    verify_model_case(MODELS[3], Case::Wall);
    verify_model_case(MODELS[3], Case::Mesh);
}

// ---------------------------------------------------------------------------
// Bulk path: liggghts/verify/bulk.in (fill, settle, trim, piston) with each
// cohesion model and rolling friction off and cdt.

/// Small bulk scene: ~800 inserted particles of nominal radius 100 µm in a
/// 1 mm-radius, 1.5 mm-high vessel; a few seconds per run.
const BULK_VARS: [(&str, &str); 13] = [
    ("R", "1e-3"),
    ("H", "1.5e-3"),
    ("Hins", "5e-3"),
    ("vins", "0.5"),
    ("r", "1e-4"),
    ("E", "2e7"),
    ("nins", "800"),
    ("dt", "7e-7"),
    ("nfill", "10000"),
    ("nsettle", "3000"),
    ("ncomp", "4000"),
    ("vp", "0.05"),
    ("rolling", "off"),
];

/// Runs the bulk deck with `model` and `rolling` on `program` (the driver,
/// the reference build or stock `liggghts`); checks that the vessel was
/// overfilled and trimmed, that no particle is lost while the piston
/// compresses the bed, and that the piston force builds up. Returns the
/// final state (`${out}.state`: positions, velocities, forces and angular
/// velocities in 17 digits).
fn bulk_run_with(program: &Path, model: &str, rolling: &str) -> String {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (out, log) = (tmp.path().join("piston.txt"), tmp.path().join("log.lammps"));
    let verify = repo("liggghts/verify");
    let mut args: Vec<String> = ["-in".into(), verify.join("bulk.in").display().to_string(), "-log".into(), log.display().to_string()].to_vec();
    for (k, v) in [("dir", verify.display().to_string()), ("out", out.display().to_string()), ("model", model.to_string())] {
        args.extend(["-var".to_string(), k.to_string(), v]);
    }
    for (k, v) in BULK_VARS {
        args.extend(["-var".to_string(), k.to_string(), (if k == "rolling" { rolling } else { v }).to_string()]);
    }
    let launch = Launch { program: program.to_path_buf(), mpirun: PathBuf::from("mpirun"), ranks: 1, dir: tmp.path().to_path_buf(), args, timeout: LIGGGHTS_TIMEOUT };
    let ended = process::run_to_end(&launch).expect("start liggghts");
    let text = std::fs::read_to_string(&log).unwrap_or_default();
    assert!(
        ended.status.is_some_and(|s| s.success()) && !text.contains("ERROR"),
        "bulk {model}/{rolling} failed: {:?} (timed out: {})\n{}",
        ended.status,
        ended.timed_out,
        tail(&text, 15)
    );
    let stock = program == Path::new("liggghts");
    assert_eq!(
        text.contains("whitelist"),
        stock,
        "bulk {model}/{rolling} on {}: generic (unoptimised) variant used or not",
        program.display()
    );
    // The driver's pairs run on the fused kernel (so the bitwise
    // comparisons below test it), the reference build's and stock's never.
    let fused = text.contains("ft4cal: pair contacts on the fused kernel");
    assert_eq!(
        fused,
        program == driver(),
        "bulk {model}/{rolling} on {}: fused pair kernel used = {fused}\n{}",
        program.display(),
        text.lines().filter(|l| l.starts_with("ft4cal:")).collect::<Vec<_>>().join("\n")
    );
    assert!(
        !text.contains("fused kernel not used"),
        "bulk {model}/{rolling}: the fused kernel fell back to LIGGGHTS's loop:\n{}",
        tail(&text, 20)
    );
    let field = |key: &str| -> Vec<u64> {
        let line = text
            .lines()
            .find(|l| l.starts_with(key))
            .unwrap_or_else(|| panic!("bulk {model}/{rolling}: no '{key}' line in the log"));
        line[key.len()..]
            .split_whitespace()
            .map(|w| w.parse().expect("count"))
            .collect()
    };
    let filled = field("ft4-bulk filled")[0];
    let done = field("ft4-bulk done");
    let inserted: u64 = BULK_VARS
        .iter()
        .find(|kv| kv.0 == "nins")
        .map(|kv| kv.1.parse().unwrap())
        .unwrap();
    assert!(
        filled < inserted && filled > inserted / 4,
        "bulk {model}/{rolling}: {filled} of {inserted} particles kept by the trim"
    );
    assert_eq!(
        done,
        vec![filled, filled],
        "bulk {model}/{rolling}: particles lost during compression"
    );

    let rows: Vec<(f64, f64)> = std::fs::read_to_string(&out)
        .expect("piston record")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("piston"))
        .map(|l| {
            let c: Vec<f64> = l
                .split_whitespace()
                .map(|w| w.parse().expect("number"))
                .collect();
            (c[0], c[1])
        })
        .collect();
    assert!(
        rows.len() > 10,
        "bulk {model}/{rolling}: piston record too short"
    );
    let area = std::f64::consts::PI * 1e-3_f64.powi(2);
    let stress_end = rows.last().unwrap().1 / area;
    let touch = rows
        .iter()
        .position(|r| r.1 > 0.0)
        .expect("piston never touched the bed");
    let half = rows.len() - (rows.len() - touch) / 2;
    let mean = |s: &[(f64, f64)]| s.iter().map(|r| r.1).sum::<f64>() / s.len() as f64;
    assert!(
        mean(&rows[half..]) > mean(&rows[touch..half]) && stress_end > 0.0,
        "bulk {model}/{rolling}: piston force does not build up"
    );
    let travel_300 = rows
        .iter()
        .find(|r| r.1 / area >= 300.0)
        .map(|r| (rows[touch].0 - r.0) / 1.5e-3 * 100.0);
    println!(
        "plugin-bulk {model}/{rolling}: {filled} particles, final piston stress {stress_end:.0} Pa, travel to 300 Pa {} % of H",
        travel_300.map_or("n/a".to_owned(), |t| format!("{t:.2}"))
    );
    let state = std::fs::read_to_string(tmp.path().join("piston.txt.state")).expect("final state");
    assert!(state.lines().count() as u64 > filled, "bulk {model}/{rolling}: final state too short");
    state
}

/// `bulk_run_with` on the plugin driver.
fn bulk_run(model: &str, rolling: &str) -> String {
    bulk_run_with(&driver(), model, rolling)
}

/// The plugin built with `FT4_KERNELS=reference` (each contact's
/// sub-models called as LIGGGHTS composes them: neither flattened into one
/// body nor run by the fused pair kernel): the reference the optimised
/// kernels must match bit for bit. Built once per test
/// process into the target's temporary directory (make skips it when it is
/// up to date).
fn reference_driver() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plugin-reference");
            let out = std::process::Command::new("bash")
                .arg(repo("liggghts/build-plugins.sh"))
                .env("FT4_PLUGIN_BUILD", &dir)
                .env("FT4_KERNELS", "reference")
                .output()
                .expect("run liggghts/build-plugins.sh");
            assert!(
                out.status.success(),
                "reference plugin build failed:\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
            dir.join("liggghts-ft4")
        })
        .clone()
}

/// The bulk deck's final state on the plugin driver equals the reference
/// build's exactly: thousands of steps of fill, settling and compression
/// (pair, primitive and mesh walls, contacts opening and closing) amplify
/// any difference of one unit in the last place into the positions.
fn same_state_as_reference(model: &str, rolling: &str, optimised: &str) {
    let reference = bulk_run_with(&reference_driver(), model, rolling);
    let first = optimised.lines().zip(reference.lines()).position(|(a, b)| a != b);
    assert!(
        first.is_none() && optimised.lines().count() == reference.lines().count(),
        "bulk {model}/{rolling}: the optimised kernel's final state differs from the reference build's (first at line {first:?})"
    );
    println!("plugin-bitwise {model}/{rolling}: final state equal to the reference build's, bit for bit");
}

#[test]
fn plugin_bulk_sjkr2_optimised() {
    let off = bulk_run("sjkr2", "off");
    let cdt = bulk_run("sjkr2", "cdt");
    same_state_as_reference("sjkr2", "cdt", &cdt);
    // Debian's own sjkr2 (its generic path) is the reference here.
    let stock = bulk_run_with(Path::new("liggghts"), "sjkr2", "off");
    assert!(off == stock, "bulk sjkr2/off: the plugin's final state differs from stock LIGGGHTS's");
    println!("plugin-bitwise sjkr2/off: final state equal to stock LIGGGHTS's, bit for bit");
}

#[test]
fn plugin_bulk_sjkr3() {
    bulk_run("sjkr3", "off");
    let cdt = bulk_run("sjkr3", "cdt");
    same_state_as_reference("sjkr3", "cdt", &cdt);
}

#[test]
fn plugin_bulk_sjkr_hys() {
    let off = bulk_run("sjkr_hys", "off");
    bulk_run("sjkr_hys", "cdt");
    same_state_as_reference("sjkr_hys", "off", &off);
}

#[test]
fn plugin_bulk_hvdw() {
    bulk_run("hvdw", "off");
    let cdt = bulk_run("hvdw", "cdt");
    same_state_as_reference("hvdw", "cdt", &cdt);
}

#[test]
fn plugin_bulk_hsf() {
    let off = bulk_run("hsf", "off");
    bulk_run("hsf", "cdt");
    same_state_as_reference("hsf", "off", &off);
}
