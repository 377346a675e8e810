//! The trajectory hash of every preset at seed 1, shared by the native (tests/determinism.rs) and the
//! browser (tests/web.rs) tests: the same run must give the same bits on both.

/// `(preset, seed 1 trajectory hash)`. A change here is a change of behaviour: say why in the commit.
pub const PINNED: &[(&str, u64)] = &[
    ("paper", 0xf8747c219c873253),
    ("triangle", 0x70a3fdac9ceeb318),
    ("som-failure", 0xfd345e4a6f320e0c),
    ("local-minimum", 0x3b6954eec72b8497),
    ("slalom", 0x683500d7d605c153),
    ("gnron", 0x054d986ae1365a26),
    ("sandbox", 0x741fec913e969043),
    ("ocean-current", 0x296442c2e055045c),
    ("moving-obstacles", 0xd9d8d8cf3b4bfe85),
    ("leader-failure", 0x67ad33b6b064a8db),
];
