#!/usr/bin/env bash
# Builds the slhap Python package (env_py: PyO3 + maturin, from this checkout) into .venv
# and runs its tests: tests/python/test_env_py.py, then the MCAP layout check over the
# episode files it recorded, then OMPL on the passage problems (issue 19). Needs only the
# package registries (crates.io, PyPI).
#
#   bash tests/python/env_py.sh [all|install|envs|ompl]     (default: all, in that order)
#
# tests/run installs first, then runs `envs` beside `ompl` and the other Python tests.
set -euo pipefail
cd "$(dirname "$0")/../.."
step="${1:-all}"
case "$step" in all|install|envs|ompl) ;; *) echo "env_py.sh: unknown step \`$step\`: expected all, install, envs or ompl" >&2; exit 2;; esac
art="${CARGO_TARGET_DIR:-target}/test-artifacts/env_py"
if [ "$step" = all ] || [ "$step" = install ]; then
  bash tests/python/venv.sh
  # No build isolation: the pinned maturin from requirements.txt builds it; its pip hook
  # calls the `maturin` command, so the venv goes first on PATH. --locked keeps Cargo.lock.
  PATH="$PWD/.venv/bin:$PATH" MATURIN_PEP517_ARGS="--locked" \
    .venv/bin/python -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps --force-reinstall ./env_py
  rm -rf "$art" && mkdir -p "$art"
fi
if [ "$step" = all ] || [ "$step" = envs ]; then
  .venv/bin/python tests/python/test_env_py.py "$art"
  .venv/bin/python tests/python/test_mcap_layout.py "$art"/*/*.mcap
fi
if [ "$step" = all ] || [ "$step" = ompl ]; then
  # Issue 19: the passage planning problem through Python, and OMPL (PyPI) planning on it
  # beside `slhap plan-bench`, on one freshly generated user's recordings.
  slhap="${CARGO_TARGET_DIR:-target}/release/slhap"
  ompl="${CARGO_TARGET_DIR:-target}/test-artifacts/ompl"
  rm -rf "$ompl" && mkdir -p "$ompl"
  "$slhap" generate --plan main1,main2,nut,tire --users 1 --seed 1 --out "$ompl/user1" > /dev/null
  .venv/bin/python tests/python/test_table1_ompl.py "$ompl/user1" "$slhap"
fi
