"""What the tests of the Python package share: the gyro-sim binary they compare with."""

import importlib
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def gyro_sim() -> Path:
    """The gyro-sim binary (GYRO_SIM, else target/release/gyro-sim of the workspace)."""
    path = Path(os.environ.get("GYRO_SIM", ROOT / "target" / "release" / "gyro-sim"))
    if not path.exists():
        pytest.fail(f"no gyro-sim binary at {path}: build it (cargo build --release -p gyro-sim) or set GYRO_SIM")
    return path


@pytest.fixture(scope="session")
def cli(gyro_sim):
    """Runs gyro-sim with the given arguments; returns the completed process (checked)."""

    def run(*args, cwd=None, check=True):
        p = subprocess.run([str(gyro_sim), *map(str, args)], capture_output=True, text=True, cwd=cwd)
        if check and p.returncode != 0:
            raise AssertionError(f"gyro-sim {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """The JSON object gyro-sim prints with the given arguments (and --json)."""

    def run(*args):
        return json.loads(cli(*args, "--json").stdout)

    return run


def without_run_details(d: dict) -> dict:
    """A result without what differs between two runs of the same thing: the wall time
    and the command line recorded in the provenance."""
    d = json.loads(json.dumps(d))
    d.pop("wall_time_s", None)
    d.get("provenance", {}).pop("command_line", None)
    return d


def spec_file(name: str) -> Path:
    return ROOT / "model-spec" / "specs" / name


def optional(module: str):
    """An optional package the tests use (pandas, xarray, distributed, mypy): skipped where it
    is not installed, but required in CI (CI set), where .ci/run installs it."""
    if os.environ.get("CI"):
        return importlib.import_module(module)
    return pytest.importorskip(module)
