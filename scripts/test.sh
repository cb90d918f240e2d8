#!/usr/bin/env bash
# Every test: the Rust workspace, then the Python package (built from
# crates/samara-py into a virtual environment made here on first use,
# target/python-venv, and tested with pytest: API, Dask, notebook).
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace --release

venv=target/python-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
export PATH="$PWD/$venv/bin:$PATH"
python -m pip install -q --disable-pip-version-check -r crates/samara-py/requirements-test.txt
# The README's install command, without a download of the build tool each time.
python -m pip install -q --disable-pip-version-check --no-build-isolation --force-reinstall --no-deps ./crates/samara-py
SAMARA_BIN="$PWD/target/release/samara" python -m pytest -q crates/samara-py/tests
