//! The trajectory hash of every preset at seed 1, shared by the native (tests/determinism.rs) and the
//! browser (tests/web.rs) tests: the same run must give the same bits on both.

/// `(preset, seed 1 trajectory hash)`. A change here is a change of behaviour: say why in the commit.
pub const PINNED: &[(&str, u64)] = &[
    ("paper", 0x39712eb736d76cf8),
    ("triangle", 0x098116c56187b9d9),
    ("som-failure", 0xfd345e4a6f320e0c),
    ("local-minimum", 0xa834464351663393),
    ("slalom", 0xdadca959cd0b682b),
    ("gnron", 0xb3f140c5127df727),
    ("sandbox", 0x5485727fe3d99968),
];
