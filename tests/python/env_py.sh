#!/usr/bin/env bash
# Builds the slhap Python package (env_py: PyO3 + maturin, from this checkout) into .venv
# and runs its tests: tests/python/test_env_py.py, then the MCAP layout check over the
# episode files it recorded. Needs only the package registries (crates.io, PyPI).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tests/python/venv.sh
# No build isolation: the pinned maturin from requirements.txt builds it; its pip hook
# calls the `maturin` command, so the venv goes first on PATH. --locked keeps Cargo.lock.
PATH="$PWD/.venv/bin:$PATH" MATURIN_PEP517_ARGS="--locked" \
  .venv/bin/python -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps --force-reinstall ./env_py
art="${CARGO_TARGET_DIR:-target}/test-artifacts/env_py"
rm -rf "$art" && mkdir -p "$art"
.venv/bin/python tests/python/test_env_py.py "$art"
.venv/bin/python tests/python/test_mcap_layout.py "$art"/*/*.mcap
# Issue 19: the passage planning problem through Python, and OMPL (PyPI) planning on it beside
# `slhap plan-bench`, on one freshly generated user's recordings.
slhap="${CARGO_TARGET_DIR:-target}/release/slhap"
"$slhap" generate --plan main1,main2,nut,tire --users 1 --seed 1 --out "$art/user1" > /dev/null
.venv/bin/python tests/python/test_table1_ompl.py "$art/user1" "$slhap"
