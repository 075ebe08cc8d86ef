#!/usr/bin/env bash
# Every test of the project, as CI runs it (`.ci/run` runs exactly this): formatting, lints, the
# documentation (no warnings, no broken links), and the Rust tests, doctests included.
set -euo pipefail
cd "$(dirname "$0")"
# The linters are rustup components; a toolchain from rustup may lack them (a no-op when present).
if command -v rustup >/dev/null; then
    rustup component add rustfmt clippy 2>/dev/null || true
fi
cargo fmt --all --check
cargo fmt --manifest-path fuzz/Cargo.toml --check
cargo clippy --workspace --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
# The fuzz targets are their own workspace (cargo fuzz builds them on nightly): checked here on the
# stable toolchain so that they cannot fall behind the library.
cargo check --manifest-path fuzz/Cargo.toml --quiet
cargo test --workspace
