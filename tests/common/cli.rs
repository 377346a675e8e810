//! Running the `shoal` command from a test (`tests/cli.rs`, `tests/outputs.rs`,
//! `tests/shards.rs`): its output, and its output under a memory limit.
#![allow(dead_code)]

use std::process::{Command, Output};

/// `shoal ARGS`, run to its end.
pub fn shoal(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(args)
        .output()
        .unwrap()
}

/// What it printed.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// What it said.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `shoal ARGS` (one string, split by the shell) under an address-space limit of `kib` KiB.
pub fn limited(args: &str, kib: u64) -> Output {
    Command::new("bash")
        .arg("-c")
        .arg(format!("ulimit -v {kib}; exec \"$0\" {args}"))
        .arg(env!("CARGO_BIN_EXE_shoal"))
        .output()
        .unwrap()
}
