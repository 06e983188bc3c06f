"""What the examples share: where the repository, its meshes (data/meshes), the graspq executable
and the figures are, and a readable error when graspq is not importable."""
import argparse
import os
import pathlib
import shutil
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
MESHES = ROOT / "data" / "meshes"
FIGURES = ROOT / "docs" / "figures"

try:
    import graspq  # noqa: F401
except ImportError as error:  # not set up: say how
    sys.exit(f"{error}\nRun scripts/setup.sh first (it builds graspq and lets /usr/bin/python3 import it), "
             f"or set PYTHONPATH={ROOT / 'python'}")


def default_mesh(name="elephant.off"):
    """A mesh of data/meshes (data/README.md says where each comes from)."""
    path = MESHES / name
    if not path.exists():
        sys.exit(f"{path} not found: the examples use the meshes committed in data/meshes")
    return path


def example_parser(doc):
    """The command line every example starts from: its docstring's first paragraph as the
    description, and --mesh (None: default_mesh())."""
    parser = argparse.ArgumentParser(description=doc.split("\n\n")[0])
    parser.add_argument("--mesh", default=None, help="default: data/meshes/elephant.off")
    return parser


def vertical_axis(mesh):
    """elephant.off and the bunny stand along y; the others along z."""
    return "y" if pathlib.Path(mesh).stem.split("-")[0] in ("elephant", "bunny") else "z"


def graspq_cli():
    """The graspq executable: $GRASPQ_CLI, build/, build-python/, or on PATH."""
    candidates = [os.environ.get("GRASPQ_CLI"), ROOT / "build" / "apps" / "graspq" / "graspq",
                  ROOT / "build-python" / "apps" / "graspq" / "graspq", shutil.which("graspq")]
    for candidate in candidates:
        if candidate and pathlib.Path(candidate).exists():
            return pathlib.Path(candidate)
    sys.exit("the graspq executable was not found (build it with scripts/setup.sh, or set GRASPQ_CLI)")
