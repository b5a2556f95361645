"""Shared by the Python module's tests: the loom executable to compare with, and the
repository's files. ctest sets LOOM_EXE and PYTHONPATH (tests/CMakeLists.txt); by hand:
PYTHONPATH=build/python python3 -m pytest tests/python."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
LOOM_EXE = os.environ.get("LOOM_EXE", str(REPO / "build" / "loom"))


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: minutes long (ctest label slow)")


class CliRun:
    def __init__(self, proc):
        self.code = proc.returncode
        self.err = proc.stderr


@pytest.fixture
def cli():
    """cli(*args) runs the loom executable; returns its exit code and stderr."""

    def run(*args):
        proc = subprocess.run([LOOM_EXE, *map(str, args)], capture_output=True, text=True,
                              timeout=600)
        return CliRun(proc)

    return run


def error_text(run):
    """The message of the CLI's one error line, without `loom: error: `."""
    lines = [l for l in run.err.splitlines() if l.startswith("loom: error: ")]
    assert len(lines) == 1, run.err
    return lines[0][len("loom: error: "):]
