"""Fixtures of the graspq Python tests. CTest runs them with PYTHONPATH at the package python/graspq
(its compiled module is built into it) and GRASPQ_CLI and GRASPQ_SOURCE_DIR set
(python/CMakeLists.txt); by hand: PYTHONPATH=python GRASPQ_CLI=build/apps/graspq/graspq
/usr/bin/python3 -m pytest python/tests. The meshes, bad inputs and reference values are the
checkout's data/ (data/README.md).
"""
import json
import os
import pathlib
import subprocess

import pytest

import graspq

SOURCE_DIR = pathlib.Path(os.environ.get("GRASPQ_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA_DIR = SOURCE_DIR / "data"
ELLIPSOID = SOURCE_DIR / "examples" / "ellipsoid.off"
ELLIPSOID_GRASPS = SOURCE_DIR / "examples" / "ellipsoid.grasps.jsonl"


def _cli_path():
    path = os.environ.get("GRASPQ_CLI")
    if path:
        return pathlib.Path(path)
    for build in ("build", "build-python"):
        candidate = SOURCE_DIR / build / "apps" / "graspq" / "graspq"
        if candidate.exists():
            return candidate
    return None


@pytest.fixture(scope="session")
def cli():
    """A function running the graspq executable: cli(*args) -> CompletedProcess (text)."""
    path = _cli_path()
    if path is None or not path.exists():
        pytest.skip(f"graspq executable not found (GRASPQ_CLI={os.environ.get('GRASPQ_CLI')!r}): "
                    "skipping the comparisons with the command line")

    def run(*args, check=True):
        result = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True, timeout=120)
        if check and result.returncode not in (0, 2):
            raise AssertionError(f"graspq {' '.join(map(str, args))} failed ({result.returncode}): {result.stderr}")
        return result

    return run


@pytest.fixture(scope="session")
def cli_eval(cli):
    """cli_eval(mesh, grasps, *flags) -> list of the JSON records `graspq eval` prints."""
    def run(mesh, grasps, *flags):
        result = cli("eval", "--mesh", mesh, "--grasps", grasps, *flags)
        return [json.loads(line) for line in result.stdout.splitlines() if line.strip()]

    return run


@pytest.fixture(scope="session")
def data_dir():
    """data/ of the checkout: meshes/, bad-inputs/ and reference/."""
    return DATA_DIR


@pytest.fixture(scope="session")
def ellipsoid():
    return graspq.GraspedObject(ELLIPSOID)


@pytest.fixture(scope="session")
def ellipsoid_grasps():
    return graspq.read_grasps(ELLIPSOID_GRASPS)


def without_time(records):
    """Records without time_us, the one field that differs from run to run."""
    return [{k: v for k, v in r.items() if k != "time_us"} for r in records]


def cli_error(cli, *args):
    """The message of `graspq ... ` failing with exit code 1, without its 'graspq: error: ' prefix."""
    result = cli(*args, check=False)
    assert result.returncode == 1, result
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith("graspq: error: ")
    return line[len("graspq: error: "):]
