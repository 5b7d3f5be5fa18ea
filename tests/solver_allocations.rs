//! The native solver allocates all its memory before it iterates: from the second
//! iteration on, not one heap allocation, on every built-in task, restoration included
//! when its solver is built ahead (`preallocate_restoration`); without it, only a first
//! entry into the restoration phase allocates.
//!
//! A counting global allocator sees every allocation of this test binary; the binary has
//! this one test, so that no other test thread allocates while a solve is watched.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use hopper::app::pipeline::default_native_options;
use hopper::ocp::{HopperNlp, tasks};
use hopper::solver::SolveStatus;
use hopper::solver::ipm::kkt::{BalancedLdl, KktSolver, LuSolve, SparseLdl};
use hopper::solver::ipm::{IpmOptions, IpmSolver, IterationRecord, MuStrategy};

/// `System` with a counter of allocation calls (reallocations included).
struct Counting {
    calls: AtomicUsize,
}

// SAFETY: every call is forwarded unchanged to `System`; the counter never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        self.calls.fetch_add(1, Relaxed);
        // SAFETY: the caller's contract is passed on to `System`.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        self.calls.fetch_add(1, Relaxed);
        // SAFETY: as `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` through this wrapper with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        self.calls.fetch_add(1, Relaxed);
        // SAFETY: as `dealloc` and `alloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting {
    calls: AtomicUsize::new(0),
};

/// Allocation calls seen at every iteration record of one solve of `name`, the solve's
/// status and whether it entered the restoration phase.
fn watched<K: KktSolver>(
    name: &str,
    preallocate_restoration: bool,
    mu_strategy: MuStrategy,
) -> (Vec<usize>, SolveStatus, bool) {
    let task = tasks::builtin(name).expect("a built-in task");
    let nlp = HopperNlp::new(task).expect("a valid task");
    let options = IpmOptions {
        preallocate_restoration,
        preallocate_fallback: preallocate_restoration,
        mu_strategy,
        ..default_native_options()
    };
    let mut solver: IpmSolver<K> = IpmSolver::new(&nlp, options).expect("a valid problem");
    let mut marks: Vec<usize> = Vec::with_capacity(100_000);
    let mut restored = false;
    let mut log = |record: &IterationRecord| {
        // `marks` has its capacity: this push does not allocate.
        marks.push(ALLOCATOR.calls.load(Relaxed));
        restored |= record.restoration;
    };
    let result = solver
        .solve(&nlp, None, Some(&mut log))
        .expect("the problem the solver was built for");
    (marks, result.status, restored)
}

/// Allocations from the end of the second iteration to the end of the solve.
fn grown(marks: &[usize]) -> usize {
    // Record 0 is the initial point, record 1 the end of the first iteration.
    marks[marks.len() - 1] - marks[2]
}

#[test]
fn no_heap_allocation_from_the_second_iteration_on() {
    let mut restored_somewhere = false;
    // `SparseLdl` with the monotone rule solves every task but the physical forward hop,
    // which it ends `infeasible` (the `LuSolve` loop below covers that one).
    let physical = [
        "vertical-hop-physical",
        "back-flip-physical",
        "front-flip-physical",
    ];
    for name in tasks::BUILTIN_TASKS.iter().chain(&physical) {
        let (marks, status, restored) = watched::<SparseLdl>(name, true, MuStrategy::Monotone);
        assert_eq!(status, SolveStatus::Converged, "{name}");
        assert!(marks.len() > 3, "{name}: {} records", marks.len());
        assert_eq!(
            grown(&marks),
            0,
            "{name}: allocations after the second iteration (restoration entered: {restored})"
        );
        restored_somewhere |= restored;
    }
    // By default the restoration solver is built on demand; a solve that never needs it
    // allocates nothing after its second iteration either.
    for name in tasks::BUILTIN_TASKS {
        let (marks, _, restored) = watched::<SparseLdl>(name, false, MuStrategy::Monotone);
        assert!(!restored, "{name}");
        assert_eq!(grown(&marks), 0, "{name}, restoration solver on demand");
    }
    // The adaptive barrier update's second solve and quality-function search use the
    // workspace too.
    let (marks, status, _) = watched::<SparseLdl>("back-flip-physical", true, MuStrategy::Adaptive);
    assert_eq!(status, SolveStatus::Converged);
    assert_eq!(grown(&marks), 0, "back-flip-physical, adaptive μ");
    // `BalancedLdl` (the default under implicit Euler) factors its balanced copy into memory
    // allocated with it.
    for name in tasks::BUILTIN_TASKS {
        let (marks, status, _) = watched::<BalancedLdl>(name, true, MuStrategy::Adaptive);
        assert_eq!(status, SolveStatus::Converged, "{name}");
        assert_eq!(grown(&marks), 0, "{name}, BalancedLdl");
    }
    // `LuSolve` (the default under Hermite–Simpson) sizes its LU's numeric storage when it
    // is built, restoration included (the vertical hop and the front flip enter it).
    for name in tasks::PHYSICAL_TASKS {
        let (marks, status, restored) = watched::<LuSolve>(name, true, MuStrategy::Adaptive);
        assert_eq!(status, SolveStatus::Converged, "{name}");
        assert_eq!(
            grown(&marks),
            0,
            "{name}, LuSolve (restoration entered: {restored})"
        );
        restored_somewhere |= restored;
    }
    // The check covers the restoration phase: some task enters it.
    assert!(restored_somewhere);
}
