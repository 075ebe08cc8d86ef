#!/usr/bin/env bash
# Every test of the project, as CI runs it (`.ci/run` runs exactly this): formatting, lints, the
# documentation (no warnings, no broken links), the Rust tests, doctests included, and the Python
# package's tests, doctests and benchmarks (each benchmark run once), in a virtual environment of
# its own (target/venv) with its packages from PyPI.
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
# Python: the package installed with the README's command, then tested against the command line.
PYTHON=${PYTHON:-python3}
VENV=target/venv
if [ ! -x "$VENV/bin/python" ]; then
    "$PYTHON" -m venv "$VENV" || { echo "test.sh: cannot create a virtual environment with $PYTHON (python3 -m venv)" >&2; exit 1; }
fi
"$VENV/bin/python" -m pip install -q --disable-pip-version-check -r crates/python/requirements-test.txt
"$VENV/bin/python" -m pip install -q --disable-pip-version-check ./crates/python
cargo build -q -p jaggies-cli
(
    cd crates/python
    export JAGGIES_CLI="$PWD/../../target/debug/jaggies" MPLBACKEND=Agg
    ../../target/venv/bin/python -m pytest -q -p no:cacheprovider tests benchmarks --benchmark-disable
    ../../target/venv/bin/python -m pytest -q -p no:cacheprovider --doctest-modules --pyargs jaggies
)
# The explorer in a real browser: Debian's chromium and chromedriver (installed when missing), driven
# over WebDriver by Selenium from the same virtual environment; screenshots in
# target/explorer-screenshots/.
if ! command -v "${CHROMIUM:-chromium}" >/dev/null || ! command -v "${CHROMEDRIVER:-chromedriver}" >/dev/null; then
    SUDO=""
    if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    echo "test.sh: installing chromium and chromium-driver from Debian's packages for the browser test" >&2
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium chromium-driver >/dev/null
fi
"$VENV/bin/python" -m pip install -q --disable-pip-version-check -r crates/explorer/browser/requirements.txt
JAGGIES_CLI="$PWD/target/debug/jaggies" CHROMIUM="$(command -v "${CHROMIUM:-chromium}")" \
    CHROMEDRIVER="$(command -v "${CHROMEDRIVER:-chromedriver}")" \
    "$VENV/bin/python" -m pytest -q -p no:cacheprovider -s crates/explorer/browser
