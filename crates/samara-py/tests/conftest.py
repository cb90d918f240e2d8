"""Shared fixtures: the command-line program the Python API must agree with."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `samara` binary of this checkout (built when missing)."""
    exe = pathlib.Path(os.environ.get("SAMARA_BIN", REPO / "target" / "release" / "samara"))
    if not exe.exists():
        subprocess.run(
            ["cargo", "build", "--release", "-p", "samara-cli"], cwd=REPO, check=True
        )
    assert exe.exists(), exe
    return exe


def run_cli(cli, *args, cwd=None):
    """Runs the CLI, failing the test with its stderr if it fails."""
    p = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True, cwd=cwd)
    assert p.returncode == 0, p.stderr
    return p.stdout
