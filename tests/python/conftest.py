"""Shared fixtures of the Python tests (run by ctest from the source tree, with
PYTHONPATH=<build>/python and DECANT_BUILD_DIR=<build>)."""
import os
import subprocess

import pytest

import decant

BUILD_DIR = os.environ.get("DECANT_BUILD_DIR", "build")
SCENE = "scenes/pour_water.json"


def decant_command(*args, check=False):
    """Runs the decant command line; returns (exit code, stdout, stderr)."""
    result = subprocess.run([os.path.join(BUILD_DIR, "bin", "decant"), *map(str, args)], capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"decant {' '.join(map(str, args))} exited {result.returncode}:\n{result.stderr}")
    return result.returncode, result.stdout, result.stderr


@pytest.fixture
def sim():
    return decant.Simulation(SCENE, threads=2)


@pytest.fixture(scope="session")
def settled_bytes():
    """A snapshot of the pour scene after 100 steps (water at rest), shared by tests."""
    s = decant.Simulation(SCENE, threads=2)
    s.step(100)
    return s.state_bytes()
