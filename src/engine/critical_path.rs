//! Planning a run's stage graph on a core budget: which ready stage starts
//! first, and how many MPI ranks each stage gets.
//!
//! The stages of a run form a forest: every stage reads the restart of at
//! most one earlier stage (the fill, then conditioning, then the tests'
//! chains). Each stage's cost is its step cap without the loading allowance
//! of its holds (`Stage::cost_steps`: every stage of a run moves about the
//! same particles), known before anything runs.
//!
//! The plan is a list schedule simulated on those costs:
//! - **priority** of a stage: its cost plus, over the stages that start
//!   from it, either the longest path ([`PriorityRule::LongestPath`]) or
//!   all their work ([`PriorityRule::WorkBelow`], which ranks a stage that
//!   unlocks five yield stages above a longer single one);
//! - whenever cores are free, ready stages start highest priority first
//!   (ties in plan order), one rank each; when fewer stages are ready than
//!   cores are free, the highest-priority one takes the cores that would
//!   idle ([`Widening::IdleCores`]), as a stage on r ranks runs
//!   [`speedup`]`(r)` times faster.
//!
//! Every combination of rule and widening is simulated and the shortest
//! simulated makespan wins (ties: the first of [`CANDIDATES`], fewer ranks
//! first). The ranks go into the decks' processor grids, so they are
//! decided from the plan alone, never from timing: the same command on
//! the same plan gives the same decks and the same responses.

/// One stage as the planner sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Task {
    /// The index of the stage whose restart it reads (an earlier one).
    pub depends_on: Option<usize>,
    /// Its cost at one rank, in any unit shared by all tasks (steps).
    pub cost: f64,
}

/// How a stage's priority counts the stages that start from it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PriorityRule {
    /// Own cost + the longest chain below (the classic critical path).
    LongestPath,
    /// Own cost + all the work below.
    WorkBelow,
}

/// Whether a stage may take cores that would otherwise idle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Widening {
    /// Every stage on one rank.
    None,
    /// The highest-priority ready stage takes the idle cores.
    IdleCores,
}

/// Rule and widening pairs, in order of preference on equal makespans.
pub const CANDIDATES: [(PriorityRule, Widening); 4] = [
    (PriorityRule::LongestPath, Widening::None),
    (PriorityRule::WorkBelow, Widening::None),
    (PriorityRule::LongestPath, Widening::IdleCores),
    (PriorityRule::WorkBelow, Widening::IdleCores),
];

/// The speed-up of one stage on 2 ranks over 1: a fixed 10 000-step
/// compression deck on the standard preset's 12 959-particle bed ran at
/// 4.07 M atom-steps/s on 1 rank and 7.33 M on 2 (processor grid 2 1 1,
/// this project's 2-core machine; README); the LIGGGHTS notes give ~1.8
/// for 1 300–7 900 spheres.
pub const TWO_RANK_SPEEDUP: f64 = 1.76;

/// How much faster a stage runs on `ranks` ranks than on one:
/// r^α with α = log₂(1.76) = 0.82, so that 2 ranks give
/// [`TWO_RANK_SPEEDUP`]. Beyond 2 ranks this is an extrapolation.
pub fn speedup(ranks: usize) -> f64 {
    (ranks.max(1) as f64).powf(TWO_RANK_SPEEDUP.log2())
}

/// A planned schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// MPI ranks per task.
    pub ranks: Vec<usize>,
    /// Priority per task (higher starts first), in cost units.
    pub priority: Vec<f64>,
    /// The simulated makespan on the budget, in cost units.
    pub makespan: f64,
    pub rule: PriorityRule,
    pub widening: Widening,
}

/// Each task's priority under `rule`. Tasks depend only on earlier ones, so
/// one backward pass suffices.
pub fn priorities(tasks: &[Task], rule: PriorityRule) -> Vec<f64> {
    let mut below = vec![0.0_f64; tasks.len()];
    let mut p = vec![0.0_f64; tasks.len()];
    for i in (0..tasks.len()).rev() {
        p[i] = tasks[i].cost + below[i];
        if let Some(d) = tasks[i].depends_on {
            debug_assert!(d < i, "a task depends on an earlier one");
            below[d] = match rule {
                PriorityRule::LongestPath => below[d].max(p[i]),
                PriorityRule::WorkBelow => below[d] + p[i],
            };
        }
    }
    p
}

/// The ready tasks of `started`/`finished`, highest priority first (ties in
/// task order).
pub fn ready_by_priority(tasks: &[Task], priority: &[f64], started: &[bool], finished: &[bool]) -> Vec<usize> {
    let mut ready: Vec<usize> = (0..tasks.len()).filter(|&i| !started[i] && tasks[i].depends_on.is_none_or(|d| finished[d])).collect();
    ready.sort_by(|&a, &b| priority[b].total_cmp(&priority[a]).then(a.cmp(&b)));
    ready
}

/// Simulate the list schedule of `tasks` on `cores` under `rule` and
/// `widening` (see the module documentation).
pub fn simulate(tasks: &[Task], cores: usize, rule: PriorityRule, widening: Widening) -> Schedule {
    let cores = cores.max(1);
    let n = tasks.len();
    let priority = priorities(tasks, rule);
    let mut ranks = vec![1; n];
    let (mut started, mut finished) = (vec![false; n], vec![false; n]);
    let mut running: Vec<(f64, usize)> = Vec::new(); // (finish time, task)
    let (mut t, mut free) = (0.0_f64, cores);
    while finished.iter().any(|f| !f) {
        let ready = ready_by_priority(tasks, &priority, &started, &finished);
        for (k, &i) in ready.iter().enumerate() {
            if free == 0 {
                break;
            }
            let waiting = ready.len() - k; // this one and those after it
            let r = match widening {
                Widening::IdleCores if free > waiting => free - waiting + 1,
                _ => 1,
            };
            ranks[i] = r;
            free -= r;
            started[i] = true;
            running.push((t + tasks[i].cost / speedup(r), i));
        }
        // Advance to the next finish (every task is ready or running here,
        // or waits on a running one).
        let Some(next) = running.iter().enumerate().min_by(|a, b| a.1.0.total_cmp(&b.1.0).then(a.1.1.cmp(&b.1.1))).map(|(k, _)| k) else {
            break;
        };
        let (end, i) = running.swap_remove(next);
        t = end;
        finished[i] = true;
        free += ranks[i];
        // Everything that ends at the same time frees its cores before
        // the next decision, so a widening sees all of them.
        while let Some(k) = running.iter().position(|r| r.0 <= t) {
            let (_, j) = running.swap_remove(k);
            finished[j] = true;
            free += ranks[j];
        }
    }
    Schedule { ranks, priority, makespan: t, rule, widening }
}

/// The plan of `tasks` on `cores`: the candidate with the shortest
/// simulated makespan ([`CANDIDATES`] order on ties within 1e-9).
pub fn plan(tasks: &[Task], cores: usize) -> Schedule {
    best_of(CANDIDATES.iter().map(|&(r, w)| simulate(tasks, cores, r, w)))
}

/// Every task on `ranks` ranks, ordered by the better priority rule on a
/// budget of `cores` (`cores / ranks` stages at a time, at least one).
pub fn fixed(tasks: &[Task], cores: usize, ranks: usize) -> Schedule {
    let ranks = ranks.max(1);
    let slots = (cores / ranks).max(1);
    let mut s = best_of(CANDIDATES.iter().filter(|c| c.1 == Widening::None).map(|&(r, w)| simulate(tasks, slots, r, w)));
    // Every stage runs speedup(ranks) faster: the same order, a shorter makespan.
    s.makespan /= speedup(ranks);
    s.ranks = vec![ranks; tasks.len()];
    s
}

/// The first schedule with the shortest makespan (shorter by more than 1e-9 relative to win).
fn best_of(schedules: impl Iterator<Item = Schedule>) -> Schedule {
    schedules.reduce(|a, b| if b.makespan < a.makespan * (1.0 - 1e-9) { b } else { a }).expect("at least one candidate")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The standard preset's shape (issue 17's measured seconds at one
    /// rank): fill 480, then pre-shear 300 with five yield stages of 70,
    /// compress 517 and wall friction 560, all from the fill.
    fn standard() -> Vec<Task> {
        let mut t = vec![Task { depends_on: None, cost: 480.0 }, Task { depends_on: Some(0), cost: 300.0 }];
        t.extend((0..5).map(|_| Task { depends_on: Some(1), cost: 70.0 }));
        t.push(Task { depends_on: Some(0), cost: 517.0 });
        t.push(Task { depends_on: Some(0), cost: 560.0 });
        t
    }

    #[test]
    fn priorities_count_the_longest_chain_or_all_the_work_below() {
        let t = standard();
        let lp = priorities(&t, PriorityRule::LongestPath);
        assert_eq!(lp[1], 370.0);
        assert_eq!(lp[0], 480.0 + 560.0);
        let wb = priorities(&t, PriorityRule::WorkBelow);
        assert_eq!(wb[1], 650.0);
        assert_eq!(wb[0], 480.0 + 650.0 + 517.0 + 560.0);
    }

    /// Hand-worked schedules on 2 cores.
    #[test]
    fn the_simulated_makespan_matches_the_hand_schedule() {
        let t = standard();
        let fill2 = 480.0 / 1.76;
        // Longest path, one rank each: fill 480; wall friction and
        // compress start together; compress ends at 997 and pre-shear runs
        // to 1297 (the other core idles from 1040); five yields on two
        // cores take three rounds of 70.
        let s = simulate(&t, 2, PriorityRule::LongestPath, Widening::None);
        assert!((s.makespan - (480.0 + 517.0 + 300.0 + 210.0)).abs() < 1e-9, "{}", s.makespan);
        // Work below, fill widened: pre-shear and wall friction first;
        // at 300 the yields are ready, but compress (517) ranks above them
        // and runs to 817; wall friction ends at 560 and that core runs
        // four yields (560..840); compress's core takes the fifth (817..887).
        let s = simulate(&t, 2, PriorityRule::WorkBelow, Widening::IdleCores);
        assert_eq!(s.ranks[0], 2, "the fill alone takes both cores");
        assert!(s.ranks[1..].iter().all(|&r| r == 1), "{:?}", s.ranks);
        assert!((s.makespan - (fill2 + 300.0 + 517.0 + 70.0)).abs() < 1e-9, "{}", s.makespan - fill2);
        // The plan takes the best of the four: this one. Longest path with
        // widening runs the fill on 2 ranks, compress then pre-shear on one
        // core (517 + 300), four yields in two rounds (140), and the fifth
        // alone on both cores (70 / 1.76).
        let best = plan(&t, 2);
        assert_eq!((best.rule, best.widening), (PriorityRule::WorkBelow, Widening::IdleCores));
        assert_eq!(best.makespan, s.makespan);
        let lp = simulate(&t, 2, PriorityRule::LongestPath, Widening::IdleCores);
        assert!((lp.makespan - (fill2 + 517.0 + 300.0 + 140.0 + 70.0 / 1.76)).abs() < 1e-9, "{}", lp.makespan - fill2);
        assert_eq!(lp.ranks[2..7].iter().filter(|&&r| r == 2).count(), 1, "{:?}", lp.ranks);
    }

    #[test]
    fn one_core_runs_everything_on_one_rank_in_any_order() {
        let t = standard();
        let s = plan(&t, 1);
        assert!(s.ranks.iter().all(|&r| r == 1));
        let total: f64 = t.iter().map(|t| t.cost).sum();
        assert!((s.makespan - total).abs() < 1e-9);
    }

    #[test]
    fn a_lone_chain_is_widened_to_the_budget() {
        let t = vec![Task { depends_on: None, cost: 100.0 }, Task { depends_on: Some(0), cost: 100.0 }];
        let s = plan(&t, 4);
        assert_eq!(s.ranks, [4, 4]);
        assert!((s.makespan - 200.0 / speedup(4)).abs() < 1e-9);
    }

    #[test]
    fn fixed_ranks_keep_the_count_and_fit_the_budget() {
        let t = standard();
        let s = fixed(&t, 2, 2);
        assert!(s.ranks.iter().all(|&r| r == 2));
        // One 2-rank stage at a time: the whole work at the 2-rank speed.
        let total: f64 = t.iter().map(|t| t.cost).sum();
        assert!((s.makespan - total / 1.76).abs() < 1e-6, "{}", s.makespan);
    }

    /// Two chains that end together: both cores are free at once, and
    /// the one stage left takes both.
    #[test]
    fn stages_ending_together_free_all_their_cores_at_once() {
        let t = vec![
            Task { depends_on: None, cost: 10.0 },
            Task { depends_on: None, cost: 10.0 },
            Task { depends_on: Some(0), cost: 100.0 },
        ];
        let s = simulate(&t, 2, PriorityRule::LongestPath, Widening::IdleCores);
        assert_eq!(s.ranks, [1, 1, 2]);
        assert!((s.makespan - (10.0 + 100.0 / speedup(2))).abs() < 1e-9);
    }
}
