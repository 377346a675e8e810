//! The trajectory hash of every preset at seed 1, shared by the native (tests/determinism.rs) and the
//! browser (tests/web.rs) tests: the same run must give the same bits on both.

/// `(preset, seed 1 trajectory hash)`. A change here is a change of behaviour: say why in the commit.
pub const PINNED: &[(&str, u64)] = &[
    ("paper", 0xb1ebbf4d4d1b29fd),
    ("triangle", 0x805af6a1883ab1c0),
    ("som-failure", 0xfd345e4a6f320e0c),
    ("local-minimum", 0x9e8084929c5ca2ab),
    ("slalom", 0x52a0b1b50a6cadf2),
    ("gnron", 0xa8b3e68320798139),
];
