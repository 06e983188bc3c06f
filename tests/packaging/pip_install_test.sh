#!/usr/bin/env bash
# The pip test (tests/CMakeLists.txt, CTest "pip_install"): a venv made by Debian's python3 with
# --system-site-packages (Debian's numpy and matplotlib), then `pip install --no-build-isolation
# --no-index` of a copy of the checkout (so that the build writes nothing into the checkout), then
# `import graspq` from another folder: it must come from the venv, print the project's version and
# evaluate a grasp.
# Usage: pip_install_test.sh SOURCE_DIR WORK_DIR VERSION [BUILD_DIR]
#   BUILD_DIR given: the library is not compiled again; the pip build links the libgraspq of
#   BUILD_DIR, installed into WORK_DIR/prefix (GRASPQ_USE_INSTALLED_LIBRARY, setup.py's
#   GRASPQ_CMAKE_ARGS), and only the extension module is compiled. Without it, everything is.
set -euo pipefail
source_dir="$1"; work="$2"; version="$3"; build_dir="${4:-}"
python=/usr/bin/python3
rm -rf "$work"; mkdir -p "$work/checkout" "$work/elsewhere"
# What `pip install .` needs from a checkout (git ls-files would do the same, but this runs on an
# exported tree too).
cp -r "$source_dir"/{CMakeLists.txt,pyproject.toml,setup.py,README.md,cmake,include,src,python,web} "$work/checkout/"
rm -f "$work/checkout"/python/graspq/_graspq*.so
"$python" -m venv --system-site-packages "$work/venv"
if [ -n "$build_dir" ]; then
  cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
  export GRASPQ_CMAKE_ARGS="-DGRASPQ_USE_INSTALLED_LIBRARY=ON -DCMAKE_PREFIX_PATH=$work/prefix"
fi
export GRASPQ_BUILD_JOBS="${GRASPQ_BUILD_JOBS:-2}"
start=$(date +%s)
"$work/venv/bin/pip" install --no-build-isolation --no-index "$work/checkout" > "$work/pip.log" 2>&1 ||
  { tail -40 "$work/pip.log"; exit 1; }
echo "pip install: $(( $(date +%s) - start )) s"
cd "$work/elsewhere"
"$work/venv/bin/python" - "$work/venv" "$version" "$source_dir/examples/ellipsoid.off" <<'PY'
import importlib.metadata, pathlib, sys
import numpy as np
import graspq
venv, version, mesh = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3]
print("graspq", graspq.__version__, "from", graspq.__file__)
assert pathlib.Path(graspq.__file__).resolve().is_relative_to(venv.resolve()), "graspq was not imported from the venv"
assert graspq.__version__ == version, f"graspq.__version__ {graspq.__version__} != the project's {version}"
assert importlib.metadata.version("graspq") == version, importlib.metadata.version("graspq")
p = np.array([[0.06, 0, 0], [-0.03, 0.034641016151, 0], [-0.03, -0.034641016151, 0]])
n = np.array([[1.0, 0, 0], [-0.3592106040535496, 0.9332565252573828, 0], [-0.35921060405355015, -0.9332565252573826, 0]])
q = graspq.GraspedObject(mesh).evaluate(p, n)  # examples/ellipsoid.grasps.jsonl's tripod (README.md)
print(f"tripod: force_closure {q.force_closure} q1 {q.q1:.6f}")
assert q.force_closure and abs(q.q1 - 0.185572) < 1e-6, q.q1
PY
