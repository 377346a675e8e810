#!/usr/bin/env bash
# The native checks: formatting, lints (warnings denied), docs, and every native test.
# `cargo xtask test` runs this first, then the wasm tests in Chromium and the page tests.
# Usage: bash scripts/check.sh
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== %s\n' "$*"; }

step "rustfmt and clippy components"
if command -v rustup >/dev/null 2>&1; then
  rustup component add rustfmt clippy >/dev/null 2>&1 || true
fi

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (all targets, warnings denied)"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "cargo doc (warnings denied)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --locked

step "cargo test --release (unit, story, determinism, properties, geometry, CLI, doc tests)"
cargo test --release --locked
