//! Bounded memory and no allocation in steady-state stepping (ARCHITECTURE.md; the issue's "a run of a
//! million ticks must not grow without bound").
#![allow(unsafe_code)] // a counting GlobalAlloc wrapper around System: the only unsafe in the project

use shoal::metrics::HISTORY_CAPACITY;
use shoal::mission::{Phase, Stepper, World, MAX_EVENTS};
use shoal::scenario::{bench_scenario, preset};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // Per thread: the test harness runs tests in parallel, and only this thread's steps count.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steady_state_steps_allocate_nothing() {
    for (name, trail, guide) in [
        ("paper", false, false),
        ("paper", true, false),
        ("paper", true, true),
        ("som-failure", false, false),
    ] {
        let mut s = preset(name).unwrap();
        s.params.trail = trail;
        if guide {
            // The engine's full guidance (routes watched for, followers watched, waiting).
            s.params = shoal::Params {
                trail,
                ..shoal::Params::default()
            };
        }
        let mut w = World::new(s).unwrap();
        let mut st = Stepper::new();
        // Into the line phase (paper) or the endless SOM forming, then count over 200 ticks
        // in which no phase changes.
        while w.tick() < 300 {
            st.step(&mut w);
        }
        let phase = w.phase();
        assert!(
            matches!(phase, Phase::Line | Phase::Forming),
            "{name}: {phase:?}"
        );
        let events = w.events().len();
        let before = allocations();
        for _ in 0..200 {
            st.step(&mut w);
        }
        let after = allocations();
        assert_eq!(
            w.events().len(),
            events,
            "{name}: a phase changed inside the window"
        );
        assert_eq!(
            after - before,
            0,
            "{name} (trail {trail}): {} allocations in 200 steps",
            after - before
        );
    }
}

#[test]
fn a_million_ticks_stay_bounded() {
    let mut w = World::new(bench_scenario(4, 2).unwrap()).unwrap();
    let mut st = Stepper::new();
    while w.tick() < 1_000_000 && !w.is_done() {
        st.step(&mut w);
    }
    // The far goal is reached just before the millionth tick.
    assert!(w.tick() > 990_000, "{}", w.tick());
    let h = &w.history();
    assert!(h.samples.len() <= HISTORY_CAPACITY);
    assert!(h.samples.len() >= HISTORY_CAPACITY / 2);
    assert!(h.errors.iter().all(|e| e.len() == h.samples.len()));
    assert!(h.paths.iter().all(|p| p.len() == h.samples.len()));
    assert!(h.samples.capacity() <= HISTORY_CAPACITY);
    assert!(w.events().len() <= MAX_EVENTS);
    // The whole run is still covered, evenly.
    assert!(h.samples.last().unwrap().tick > 990_000);
}
