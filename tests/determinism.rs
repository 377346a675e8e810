//! Determinism (ARCHITECTURE.md, "Determinism"): a trajectory hash per preset, pinned; the same seed twice gives the same
//! hash; different seeds differ. The same pins are checked in the browser build (the wasm tests), so a
//! platform that computes differently fails here or there.

use shoal::mission::{Stepper, World};
use shoal::scenario::{preset, Scenario, PRESETS};

fn hash(s: Scenario) -> (u64, u64) {
    let mut w = World::new(s).unwrap();
    Stepper::new().run_to_end(&mut w);
    (w.hash(), w.tick())
}

#[path = "common/pinned.rs"]
mod pinned;
use pinned::PINNED;

#[test]
fn every_preset_has_a_pinned_hash() {
    assert_eq!(PINNED.len(), PRESETS.len());
    for (name, want) in PINNED {
        let (got, ticks) = hash(preset(name).unwrap());
        assert_eq!(
            got, *want,
            "{name}: hash {got:016x} after {ticks} ticks, pinned {want:016x}"
        );
    }
}

#[test]
fn same_seed_same_run_different_seed_different_run() {
    for (name, _) in PRESETS {
        let s = preset(name).unwrap();
        assert_eq!(hash(s.clone()), hash(s.clone()), "{name}");
        if s.start.positions.is_some() && s.tracker != shoal::Tracker::Pso {
            // Given starts and SOM (which draws no random numbers): the seed has nothing to change.
            continue;
        }
        let mut other = s.clone();
        other.seed = 2;
        assert_ne!(
            hash(s).0,
            hash(other).0,
            "{name}: seeds 1 and 2 gave the same run"
        );
    }
}

#[test]
fn a_scenario_written_and_read_back_runs_the_same() {
    for (name, _) in PRESETS {
        let s = preset(name).unwrap();
        let back = Scenario::from_json(&s.to_json()).unwrap();
        assert_eq!(hash(s), hash(back), "{name}");
    }
}

#[test]
fn stepping_in_pieces_equals_stepping_through() {
    let s = preset("paper").unwrap();
    let mut a = World::new(s.clone()).unwrap();
    let mut st = Stepper::new();
    st.run_to_end(&mut a);
    // A fresh stepper midway (scratch is not state) and a cloned world must not change the run.
    let mut b = World::new(s).unwrap();
    for _ in 0..300 {
        Stepper::new().step(&mut b);
    }
    let mut c = b.clone();
    st.run_to_end(&mut c);
    assert_eq!(a.hash(), c.hash());
}

#[test]
fn a_scenario_file_from_before_the_separation_runs_as_it_ran_then() {
    // The paper preset as files were written before the separation and the route existed: without
    // their keys. It must give the trajectory pinned then (0xb1ebbf4d4d1b29fd), bit for bit.
    let mut v = serde_json::to_value(preset("paper").unwrap()).unwrap();
    let params = v["params"].as_object_mut().unwrap();
    for key in shoal::Params::ADDED {
        params.remove(*key);
    }
    let old = Scenario::from_json(&v.to_string()).unwrap();
    assert_eq!(hash(old).0, 0xb1eb_bf4d_4d1b_29fd);
    // Files written now keep every switch, and their run.
    let now = preset("paper").unwrap();
    assert_eq!(
        hash(Scenario::from_json(&now.to_json()).unwrap()),
        hash(now)
    );
}
