//! The native engine's time-step loop does not allocate (issue 14): a
//! counting global allocator, armed only on the threads of one private
//! rayon pool, counts every allocation and reallocation while a moving bed
//! runs in the smoke vessel, neighbour-list rebuilds included.
//!
//! The test binary's other tests run on other threads and are not counted.
//! The bed, its trajectory and so its buffer sizes are deterministic, so the
//! count is too.

use ft4cal::config::scene::Scene;
use ft4cal::dem::Vec3;
use ft4cal::dem::model::cohesion::{Cohesion, NoCohesion};
use ft4cal::dem::particles::ParticleInit;
use ft4cal::dem::scene::ScenePhysics;
use ft4cal::dem::system::System;
use rand::{Rng, SeedableRng};
use std::alloc::{GlobalAlloc, Layout, System as SystemAlloc};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::helpers::repo;

struct Counting;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
}
static COUNTED: AtomicUsize = AtomicUsize::new(0);

fn count() {
    if ARMED.try_with(|a| a.get()).unwrap_or(false) {
        COUNTED.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: forwards every call to the system allocator unchanged; the
// counting touches only a const-initialised thread-local Cell and an atomic.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { SystemAlloc.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { SystemAlloc.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { SystemAlloc.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { SystemAlloc.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// `n` particles of the scene's nominal diameter on a jittered lattice in
/// the vessel, with random velocities of up to `speed` m/s: a bed that
/// falls, collides and rearranges, so the neighbour list is rebuilt.
fn moving_bed(physics: &ScenePhysics, d: f64, n: usize, speed: f64, density: f64) -> Vec<ParticleInit> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    let (spacing, reach) = (1.05 * d, physics.vessel_radius_m - 0.6 * d);
    let side = (2.0 * reach / spacing).floor() as i64;
    let mut out = Vec::with_capacity(n);
    let mut layer = 0;
    while out.len() < n {
        for a in 0..=side {
            for b in 0..=side {
                let (x, y) = (-reach + a as f64 * spacing, -reach + b as f64 * spacing);
                if x * x + y * y > reach * reach || out.len() == n {
                    continue;
                }
                let mut jitter = || rng.random::<f64>() - 0.5;
                let at = Vec3::new(x + 0.02 * d * jitter(), y + 0.02 * d * jitter(), (0.6 + layer as f64 * 1.05) * d);
                let v = Vec3::new(jitter(), jitter(), jitter()) * (2.0 * speed);
                out.push(ParticleInit { x: at, v, omega: Vec3::ZERO, radius_m: 0.5 * d * (0.9 + 0.2 * rng.random::<f64>()), density_kg_m3: density });
            }
        }
        layer += 1;
    }
    out
}

/// Allocations while `sys` runs `steps` steps on `pool` with every worker armed.
fn allocations_in<C: Cohesion>(pool: &rayon::ThreadPool, sys: &mut System<C>, steps: usize) -> usize {
    pool.install(|| {
        pool.broadcast(|_| ARMED.with(|a| a.set(true)));
        let before = COUNTED.load(Ordering::Relaxed);
        for _ in 0..steps {
            sys.step();
        }
        let after = COUNTED.load(Ordering::Relaxed);
        pool.broadcast(|_| ARMED.with(|a| a.set(false)));
        after - before
    })
}

#[test]
fn the_native_time_step_loop_does_not_allocate() {
    let path = repo("examples/scenes/smoke.toml");
    let scene = Scene::parse(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
    let physics = ScenePhysics::of(&scene, "compress").unwrap();
    let bed = moving_bed(&physics, scene.material.diameter_m, 1500, 0.05, scene.material.density_kg_m3);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut sys = physics.vessel_system(NoCohesion, &bed).unwrap();
        pool.install(|| {
            sys.sort_spatially();
            sys.setup();
        });
        // Warm-up: the buffers grow to the bed's contact count.
        let warm_up = allocations_in(&pool, &mut sys, 3000);
        let builds_before = sys.neighbor_builds();
        let counted = allocations_in(&pool, &mut sys, 3000);
        let builds = sys.neighbor_builds() - builds_before;
        println!("native-alloc {threads} thread(s): {warm_up} allocations in 3000 warm-up steps, {counted} in the next 3000 ({builds} neighbour-list rebuilds)");
        assert!(builds >= 3, "{threads} thread(s): only {builds} neighbour-list rebuilds: the bed does not move enough to test them");
        assert_eq!(counted, 0, "{threads} thread(s): the time-step loop allocated {counted} times in 3000 steps ({builds} rebuilds)");
    }
}
