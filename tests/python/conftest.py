"""Shared fixtures of the Python suites (tests/CMakeLists.txt runs them with the build tree's
package on PYTHONPATH, RFEKIT_BINARY = the built CLI and RFEKIT_SOURCE_DIR = the sources)."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("RFEKIT_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
ONSHORE = SOURCE_DIR / "examples" / "onshore.toml"


def rfekit_binary() -> str:
    binary = os.environ.get("RFEKIT_BINARY")
    if not binary:
        pytest.fail("RFEKIT_BINARY is not set (run these tests through ctest)")
    return binary


def run_cli(*args, check=True):
    """The built `rfekit` with `args`; returns the CompletedProcess (text)."""
    r = subprocess.run([rfekit_binary(), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        pytest.fail(f"rfekit {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}")
    return r


def cli_error(*args):
    """The error message (stderr, without the 'rfekit: ' prefix and the trailing newline) of a
    CLI call that must fail, and its exit code."""
    r = run_cli(*args, check=False)
    assert r.returncode != 0, f"rfekit {' '.join(map(str, args))} succeeded"
    return r.stderr.strip(), r.returncode


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)
