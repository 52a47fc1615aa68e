//! A team of threads for the time step's parallel regions: the thread
//! that steps the system and `threads − 1` helpers, which wait for work by
//! spinning, then parking.
//!
//! Why not rayon's `join` alone: a rayon worker that finds no work for
//! about 32 rounds of `sched_yield` (tens of µs) goes to sleep, and waking
//! it takes longer than a small bed's pair pass (measured on the smoke
//! scene's pre-shear at 2 threads: 43 `sched_yield` and 1.35 futex calls
//! per step, and the second thread took the second pair block in only 28 %
//! of the steps, so 2 threads ran 1.06× as fast as 1). A helper here spins
//! for [`SPIN`] after its last task before it parks, which covers the gaps
//! between the regions of one step and between steps; past the first
//! [`BUSY`] µs it yields its core between looks, so that more threads
//! than cores (two stages side by side) still make progress.
//!
//! [`Team::run`] hands out tasks 0, 1, … in order, each once, to whichever
//! member asks first; it returns when all are done. What a task computes
//! must not depend on which thread runs it (the pair blocks' sums do not).

use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long a helper waits for new work before it parks.
const SPIN: Duration = Duration::from_micros(300);

/// How long a waiting thread spins before it yields its core between
/// looks (to a thread of the same team, when there are more threads than
/// cores).
const BUSY: Duration = Duration::from_micros(5);

/// Most tasks of one [`Team::run`] (16 bits of the claim word); a run of
/// more runs them in order on the calling thread.
pub const MAX_TASKS: usize = 0xffff;

/// The work of one [`Team::run`], task index → work, lifetime erased
/// while the run lasts.
type Job = &'static (dyn Fn(usize) + Sync);

struct Shared {
    /// The run's number (bits 32–63), its number of tasks (16–31) and the
    /// next task to hand out (0–15), published together: a member claims a
    /// task by a compare-and-swap of the whole word, so a claim never
    /// crosses from one run into the next, nor reads one run's count with
    /// another's number.
    claim: AtomicU64,
    /// Tasks of the current run finished (or panicked).
    done: AtomicUsize,
    job: Mutex<Option<Job>>,
    /// The first panic of a helper's task in the current run.
    panic: Mutex<Option<Box<dyn Any + Send>>>,
    /// Helpers parked on `wake`.
    parked: AtomicUsize,
    park: Mutex<()>,
    wake: Condvar,
    stop: AtomicBool,
}

impl Shared {
    /// Claim the next task of run `run`, if any is left.
    fn claim(&self, run: u64) -> Option<usize> {
        let mut word = self.claim.load(Ordering::Acquire);
        loop {
            let (next, tasks) = (word & 0xffff, (word >> 16) & 0xffff);
            if word >> 32 != run || next >= tasks {
                return None;
            }
            match self.claim.compare_exchange_weak(word, word + 1, Ordering::AcqRel, Ordering::Acquire) {
                Ok(_) => return Some(next as usize),
                Err(now) => word = now,
            }
        }
    }

    /// Run the tasks of run `run` that are left; the helpers' panics are
    /// kept for [`Team::run`] to raise.
    fn work(&self, run: u64) {
        while let Some(k) = self.claim(run) {
            // The job stays valid until `done` counts this task.
            let job = self.job.lock().unwrap_or_else(|e| e.into_inner()).expect("a claimed task has a job");
            if let Err(p) = catch_unwind(AssertUnwindSafe(|| job(k))) {
                keep_first(&mut self.panic.lock().unwrap_or_else(|e| e.into_inner()), p);
            }
            self.done.fetch_add(1, Ordering::Release);
        }
    }

    /// A helper's life: wait for a run after `seen`, do its tasks, again.
    fn helper(&self) {
        let mut seen = 0u64;
        loop {
            let Some(run) = self.wait_after(seen) else { return };
            self.work(run);
            seen = run;
        }
    }

    /// Wait, spinning then parked, for a run numbered other than `seen`;
    /// `None` when the team stops.
    fn wait_after(&self, seen: u64) -> Option<u64> {
        let current = || self.claim.load(Ordering::Acquire) >> 32;
        let mut wait = Backoff::new();
        while current() == seen && !self.stop.load(Ordering::Acquire) {
            if wait.pause(SPIN) {
                let mut guard = self.park.lock().unwrap_or_else(|e| e.into_inner());
                self.parked.fetch_add(1, Ordering::SeqCst);
                while self.claim.load(Ordering::SeqCst) >> 32 == seen && !self.stop.load(Ordering::SeqCst) {
                    guard = self.wake.wait(guard).unwrap_or_else(|e| e.into_inner());
                }
                self.parked.fetch_sub(1, Ordering::SeqCst);
            }
        }
        (!self.stop.load(Ordering::Acquire)).then(current)
    }
}

/// Keep the first panic's payload; a later one is forgotten, not
/// dropped (a payload's drop may panic in turn).
fn keep_first(slot: &mut Option<Box<dyn Any + Send>>, p: Box<dyn Any + Send>) {
    if slot.is_none() {
        *slot = Some(p);
    } else {
        std::mem::forget(p);
    }
}

/// A wait on an atomic: spinning for [`BUSY`], then yielding the core
/// between looks.
struct Backoff {
    start: Instant,
    looks: u32,
}

impl Backoff {
    fn new() -> Backoff {
        Backoff { start: Instant::now(), looks: 0 }
    }

    /// Pause before the next look; true once the wait has lasted `limit`
    /// (the clock is read every 64 looks).
    fn pause(&mut self, limit: Duration) -> bool {
        self.looks = self.looks.wrapping_add(1);
        if !self.looks.is_multiple_of(64) {
            std::hint::spin_loop();
            return false;
        }
        let waited = self.start.elapsed();
        if waited > BUSY {
            std::thread::yield_now();
        }
        waited > limit
    }
}

/// The team: the calling thread and its helpers, started at the first
/// run with more than one task.
pub struct Team {
    /// The threads asked for, and those the team has (fewer when a
    /// helper could not be started).
    requested: usize,
    threads: usize,
    shared: Arc<Shared>,
    helpers: Vec<JoinHandle<()>>,
    run: u64,
}

impl Team {
    /// A team of `threads` threads in all (the caller and `threads − 1`
    /// helpers; 0 counts as 1).
    pub fn new(threads: usize) -> Team {
        let shared = Shared {
            claim: AtomicU64::new(0),
            done: AtomicUsize::new(0),
            job: Mutex::new(None),
            panic: Mutex::new(None),
            parked: AtomicUsize::new(0),
            park: Mutex::new(()),
            wake: Condvar::new(),
            stop: AtomicBool::new(false),
        };
        Team { requested: threads.max(1), threads: threads.max(1), shared: Arc::new(shared), helpers: Vec::new(), run: 0 }
    }

    /// Threads in the team, the caller included.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// The threads the team was made for.
    pub fn requested(&self) -> usize {
        self.requested
    }

    /// Run `work(k)` for every k in 0..`tasks`, each once, on the team's
    /// threads; returns when all are done. A panic of a task is raised
    /// here, after every task has ended.
    pub fn run(&mut self, tasks: usize, work: &(dyn Fn(usize) + Sync)) {
        let parallel = tasks > 1 && tasks <= MAX_TASKS;
        if parallel {
            // May leave the team fewer threads (a helper not started).
            self.start_helpers();
        }
        if self.threads == 1 || !parallel {
            (0..tasks).for_each(work);
            return;
        }
        let shared = &*self.shared;
        // SAFETY: the job is only called for tasks claimed in this run, and
        // this function returns (or unwinds) only after `done` has counted
        // every one of them, each after its call ended; it clears the job
        // before it returns. So no call outlives `work`.
        let job: Job = unsafe { std::mem::transmute::<&(dyn Fn(usize) + Sync), Job>(work) };
        *shared.job.lock().unwrap_or_else(|e| e.into_inner()) = Some(job);
        shared.done.store(0, Ordering::Relaxed);
        // The run's number fills 32 bits of the claim word (0 is no run's).
        self.run = if self.run == u64::from(u32::MAX) { 1 } else { self.run + 1 };
        shared.claim.store(self.run << 32 | (tasks as u64) << 16, Ordering::SeqCst);
        if shared.parked.load(Ordering::SeqCst) > 0 {
            let _guard = shared.park.lock().unwrap_or_else(|e| e.into_inner());
            shared.wake.notify_all();
        }
        // The caller claims tasks until none is left, past a panic of its
        // own, so the run ends even without a helper.
        let mut own = None;
        while let Some(k) = shared.claim(self.run) {
            if let Err(p) = catch_unwind(AssertUnwindSafe(|| work(k))) {
                keep_first(&mut own, p);
            }
            shared.done.fetch_add(1, Ordering::Release);
        }
        // Tasks still running on helpers end here.
        let mut wait = Backoff::new();
        while shared.done.load(Ordering::Acquire) < tasks {
            wait.pause(Duration::MAX);
        }
        *shared.job.lock().unwrap_or_else(|e| e.into_inner()) = None;
        // The caller's own panic first, else a helper's.
        if let Some(h) = shared.panic.lock().unwrap_or_else(|e| e.into_inner()).take() {
            keep_first(&mut own, h);
        }
        if let Some(p) = own {
            resume_unwind(p);
        }
    }

    fn start_helpers(&mut self) {
        while self.helpers.len() + 1 < self.threads {
            let shared = Arc::clone(&self.shared);
            let name = format!("ft4cal team {}", self.helpers.len() + 1);
            match std::thread::Builder::new().name(name).spawn(move || shared.helper()) {
                Ok(h) => self.helpers.push(h),
                // No thread to be had: the team runs with the ones it has.
                Err(_) => {
                    self.threads = self.helpers.len() + 1;
                    return;
                }
            }
        }
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        {
            let _guard = self.shared.park.lock().unwrap_or_else(|e| e.into_inner());
            self.shared.wake.notify_all();
        }
        for h in self.helpers.drain(..) {
            let _ = h.join();
        }
    }
}

impl Clone for Team {
    /// A new team of as many threads (its helpers start at its first run).
    fn clone(&self) -> Team {
        Team::new(self.requested)
    }
}

impl std::fmt::Debug for Team {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Team").field("threads", &self.threads).field("helpers", &self.helpers.len()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_task_runs_once_in_every_run() {
        for threads in [1, 2, 3, 5] {
            let mut team = Team::new(threads);
            for run in 0..5_000usize {
                let tasks = run % 9;
                let hits: Vec<AtomicUsize> = (0..tasks).map(|_| AtomicUsize::new(0)).collect();
                team.run(tasks, &|k| {
                    hits[k].fetch_add(1, Ordering::Relaxed);
                });
                assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1), "{threads} threads, run {run}: {hits:?}");
            }
        }
    }

    #[test]
    fn the_helpers_take_tasks_and_wake_from_parking() {
        let mut team = Team::new(2);
        let caller = std::thread::current().id();
        let mut helped = 0;
        for _ in 0..40 {
            // Long enough for the helper to be parked at the next run.
            std::thread::sleep(SPIN * 3);
            let other = AtomicUsize::new(0);
            team.run(8, &|_| {
                std::thread::sleep(Duration::from_micros(200));
                if std::thread::current().id() != caller {
                    other.fetch_add(1, Ordering::Relaxed);
                }
            });
            helped += other.into_inner();
        }
        assert!(helped > 0, "the helper never took a task");
    }

    #[test]
    fn a_panicking_task_panics_the_run_after_all_tasks_ended() {
        let mut team = Team::new(2);
        let ended = AtomicUsize::new(0);
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            team.run(16, &|k| {
                if k == 3 {
                    panic!("task 3");
                }
                std::thread::sleep(Duration::from_micros(100));
                ended.fetch_add(1, Ordering::Relaxed);
            })
        }));
        assert!(outcome.is_err());
        assert_eq!(ended.load(Ordering::Relaxed), 15);
        // Two panics in one run (whichever threads take them) leave none
        // behind for the next run.
        let twice = catch_unwind(AssertUnwindSafe(|| {
            team.run(16, &|k| {
                std::thread::sleep(Duration::from_micros(100));
                if k < 2 {
                    panic!("task {k}");
                }
            })
        }));
        assert!(twice.is_err());
        // The team still works.
        let hits = AtomicUsize::new(0);
        team.run(4, &|_| {
            hits.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(hits.into_inner(), 4);
    }
}
