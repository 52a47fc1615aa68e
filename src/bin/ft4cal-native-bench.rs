//! Time the native engine on a bed that LIGGGHTS filled (issue 14's speed
//! target, measured against the same bed in LIGGGHTS by
//! `scripts/bench-native-bed.sh`).
//!
//! Reads the first snapshot of a LIGGGHTS `dump custom` with the columns
//! `id radius x y z vx vy vz omegax omegay omegaz`, builds the scene's
//! vessel with its contact physics for one stage kind (the decks' physics
//! include: the floor, the cylinder, gravity, the stage's time step and
//! skin), sorts the particles in space as LIGGGHTS does, runs `--steps`
//! steps and prints one JSON line: particles, steps,
//! threads, loop seconds, atom-steps per second, neighbour-list builds, listed
//! and touching pairs, and the final kinetic energy.
//!
//! ```text
//! ft4cal-native-bench --scene SCENE --bed bed.dump [--stage-kind compress] [--steps 20000] [--threads N]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use ft4cal::config::scene::Scene;
use ft4cal::dem::Vec3;
use ft4cal::dem::crosscheck::CohesionChoice;
use ft4cal::dem::model::cohesion::{Cohesion, NoCohesion};
use ft4cal::dem::particles::ParticleInit;
use ft4cal::dem::scene::ScenePhysics;

#[derive(Parser)]
#[command(about = "Time the native engine on a LIGGGHTS-filled bed")]
struct Args {
    /// The scene whose physics the bed runs with.
    #[arg(long)]
    scene: PathBuf,
    /// A LIGGGHTS dump of the bed (first snapshot used).
    #[arg(long)]
    bed: PathBuf,
    /// The stage kind whose time step applies (fill, condition, shear_pre, shear_yield, compress, wallfric).
    #[arg(long, default_value = "compress")]
    stage_kind: String,
    #[arg(long, default_value_t = 20_000)]
    steps: u64,
    /// Worker threads (default: RAYON_NUM_THREADS, else the cores).
    #[arg(long)]
    threads: Option<usize>,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(line) => {
            println!("{line}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("ft4cal-native-bench: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Args) -> Result<String, String> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        pool = pool.num_threads(n);
    }
    // The steps run on a worker of the pool: its parallel loops then start
    // on the calling thread instead of handing each one over and waiting.
    let pool = pool.build().map_err(|e| e.to_string())?;
    pool.install(|| bench(&args))
}

fn bench(args: &Args) -> Result<String, String> {
    let text = std::fs::read_to_string(&args.scene).map_err(|e| format!("{}: {e}", args.scene.display()))?;
    let scene = Scene::parse(&args.scene, &text).map_err(|e| e.to_string())?;
    let physics = ScenePhysics::of(&scene, &args.stage_kind)?;
    let bed = read_bed(&args.bed, scene.material.density_kg_m3)?;
    match physics.cohesion {
        CohesionChoice::None => time(&physics, NoCohesion, &bed, args.steps),
        CohesionChoice::Sjkr2(m) => time(&physics, m, &bed, args.steps),
        other => Err(format!("cohesion model `{}` is not in the native scene physics yet", other.name())),
    }
}

/// The particles of the dump's first snapshot.
fn read_bed(path: &std::path::Path, density_kg_m3: f64) -> Result<Vec<ParticleInit>, String> {
    let dump = ft4cal::parse::parse_dump_file(path).map_err(|e| e.to_string())?;
    let snap = dump.snapshots.first().ok_or_else(|| format!("{}: no complete snapshot", path.display()))?;
    let col = |name: &str| snap.atoms.column(name).map_err(|e| format!("{}: {e}", path.display()));
    let (r, x, y, z) = (col("radius")?, col("x")?, col("y")?, col("z")?);
    let (vx, vy, vz) = (col("vx")?, col("vy")?, col("vz")?);
    let (wx, wy, wz) = (col("omegax")?, col("omegay")?, col("omegaz")?);
    Ok((0..r.len())
        .map(|k| ParticleInit {
            x: Vec3::new(x[k], y[k], z[k]),
            v: Vec3::new(vx[k], vy[k], vz[k]),
            omega: Vec3::new(wx[k], wy[k], wz[k]),
            radius_m: r[k],
            density_kg_m3,
        })
        .collect())
}

fn time<C: Cohesion>(physics: &ScenePhysics, cohesion: C, bed: &[ParticleInit], steps: u64) -> Result<String, String> {
    let mut sys = physics.vessel_system(cohesion, bed).map_err(|e| e.to_string())?;
    // As LIGGGHTS sorts its atoms in space (`atom_modify sort`, on by default).
    sys.sort_spatially();
    sys.setup();
    let start = Instant::now();
    for _ in 0..steps {
        sys.step();
    }
    let loop_s = start.elapsed().as_secs_f64();
    let n = bed.len();
    let (listed, touching) = sys.pair_counts();
    Ok(serde_json::json!({
        "engine": "native",
        "particles": n,
        "steps": steps,
        "threads": rayon::current_num_threads(),
        "loop_s": loop_s,
        "atom_steps_per_s": n as f64 * steps as f64 / loop_s,
        "neighbor_builds": sys.neighbor_builds(),
        "pairs_listed": listed,
        "pairs_touching": touching,
        "ke_j": sys.particles.kinetic_energy(),
        "dt_s": physics.dt_s,
    })
    .to_string())
}
