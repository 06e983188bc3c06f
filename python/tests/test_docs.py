"""Every public function, class, method and property of graspq has a docstring (help() shows it),
docs/python.md names only what exists, and the type stub passes mypy on the examples."""
import inspect
import os
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

import graspq
from conftest import SOURCE_DIR


def public_members():
    for name in graspq.__all__:
        if name.startswith("__"):
            continue
        value = getattr(graspq, name)
        yield name, value
        if inspect.isclass(value) and not issubclass(value, BaseException):
            if issubclass(value, __import__("enum").Enum):
                continue
            for member, attribute in vars(value).items():
                if member.startswith("_"):
                    continue
                yield f"{name}.{member}", attribute


def test_every_public_name_has_a_docstring():
    missing = []
    for name, value in public_members():
        doc = getattr(value, "__doc__", None)
        if isinstance(value, (property,)) or type(value).__name__ in ("property", "instancemethod"):
            doc = value.__doc__
        if not doc or not doc.strip():
            missing.append(name)
    assert not missing, f"no docstring: {', '.join(missing)}"


def test_python_md_names_existing_functions():
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    for name in sorted(set(re.findall(r"graspq\.([A-Za-z_][A-Za-z0-9_]*)\(", text))):
        assert hasattr(graspq, name) or name in ("plots",), f"docs/python.md names graspq.{name}, which does not exist"


def test_stub_passes_mypy_on_the_examples(tmp_path):
    mypy = shutil.which("mypy")
    try:
        import mypy as _  # noqa: F401
    except ImportError:
        if mypy is None:
            pytest.skip("mypy is not installed (Debian: apt-get install python3-mypy; scripts/setup.sh installs it)")
    files = sorted(str(p) for p in (SOURCE_DIR / "examples").rglob("*.py"))
    files.append(str(pathlib.Path(__file__).with_name("typed_usage.py")))
    env = dict(os.environ, MYPYPATH=str(pathlib.Path(graspq.__file__).parents[1]))
    result = subprocess.run([sys.executable, "-m", "mypy", "--no-incremental", "--cache-dir", str(tmp_path / "cache"),
                             "--ignore-missing-imports", "--follow-imports=silent", *files],
                            capture_output=True, text=True, timeout=300, env=env, cwd=str(tmp_path))
    assert result.returncode == 0, result.stdout + result.stderr
