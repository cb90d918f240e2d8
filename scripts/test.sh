#!/usr/bin/env bash
# Every test: the Rust workspace, then the Python package (built from
# crates/samara-py into a virtual environment made here on first use,
# target/python-venv, and tested with pytest: API, Dask, notebook).
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace --release

venv=target/python-venv
if [ ! -x "$venv/bin/python" ]; then
  if ! python3 -c "import venv, ensurepip" >/dev/null 2>&1; then
    echo "error: python3 has no venv module; install it (Debian/Ubuntu: apt-get install python3-venv) and run again" >&2
    exit 1
  fi
  echo "scripts/test.sh: making the Python environment $venv (first run only)"
  python3 -m venv "$venv"
fi
export PATH="$PWD/$venv/bin:$PATH"
echo "scripts/test.sh: installing the Python test requirements (a few minutes on a first run)"
python -m pip install -q --disable-pip-version-check -r crates/samara-py/requirements-test.txt
# The README's install command, without a download of the build tool each time.
echo "scripts/test.sh: building the Python package (crates/samara-py)"
python -m pip install -q --disable-pip-version-check --no-build-isolation --force-reinstall --no-deps ./crates/samara-py
echo "scripts/test.sh: the Python tests"
SAMARA_BIN="$PWD/target/release/samara" python -m pytest -q crates/samara-py/tests
