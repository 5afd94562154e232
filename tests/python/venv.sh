#!/usr/bin/env bash
# Creates (or refreshes) the Python environment the tests use, at .venv,
# from PyPI: the MCAP layout checks and, later, the Gymnasium package.
# uv (from PyPI, pinned) installs the pinned requirements: about 9 s against pip's 60 s
# here for the same files; pip stays in the venv for the maturin build of env_py.
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
if [ ! -x .venv/bin/uv ]; then
  .venv/bin/python -m pip install --quiet --disable-pip-version-check uv==0.9.5
fi
.venv/bin/uv pip install --quiet --python .venv/bin/python -r tests/python/requirements.txt
