"""Builds graspq's extension module through CMake for pip and `python3 -m build` (pyproject.toml
holds the metadata). The module is the CMake target graspq_python (python/CMakeLists.txt), written
straight into the folder setuptools packs; the checkout's python/graspq is left alone.

Environment:
  GRASPQ_CMAKE_ARGS   extra arguments for the CMake configure step (split like a shell would), e.g.
                      "-DGRASPQ_USE_INSTALLED_LIBRARY=ON -DCMAKE_PREFIX_PATH=/opt/graspq" to link an
                      installed libgraspq (the CMake package) instead of compiling the library again.
  GRASPQ_BUILD_JOBS   parallel compile jobs (default: the number of CPUs).
"""
import os
import pathlib
import re
import shlex
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def project_version() -> str:
    """The version in CMakeLists.txt's project(graspq VERSION x.y.z): the project's one version."""
    match = re.search(r"^project\(graspq VERSION ([0-9]+\.[0-9]+\.[0-9]+)", (ROOT / "CMakeLists.txt").read_text(),
                      re.MULTILINE)
    if match is None:
        sys.exit("setup.py: no 'project(graspq VERSION x.y.z' in CMakeLists.txt")
    return match.group(1)


class CMakeExtension(Extension):
    def __init__(self, name: str):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext: Extension) -> None:
        output_dir = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve().parent
        build_dir = pathlib.Path(self.build_temp).resolve() / "cmake"
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(build_dir),
            "-DCMAKE_BUILD_TYPE=Release",
            f"-DPython_EXECUTABLE={sys.executable}",
            "-DGRASPQ_BUILD_PYTHON=ON", "-DGRASPQ_BUILD_TESTS=OFF", "-DGRASPQ_BUILD_APPS=OFF",
            "-DGRASPQ_INSTALL=OFF",
            f"-DGRASPQ_PYTHON_OUTPUT_DIR={output_dir}",
            *shlex.split(os.environ.get("GRASPQ_CMAKE_ARGS", "")),
        ]
        jobs = os.environ.get("GRASPQ_BUILD_JOBS") or str(os.cpu_count() or 1)
        subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "graspq_python", "-j", jobs], check=True)


setup(
    version=project_version(),
    ext_modules=[CMakeExtension("graspq._graspq")],
    cmdclass={"build_ext": CMakeBuild},
    # setuptools' own build folder, apart from CMake's build/ (git ignores both).
    options={"build": {"build_base": "build-pip"}},
)
