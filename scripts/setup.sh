#!/usr/bin/env bash
# Installs what graspq needs from Debian (only the packages that are missing), then configures and
# builds it. Usage: scripts/setup.sh [--build-dir DIR] [--sanitize]
#   --build-dir DIR  where to build (default: build, or build-asan with --sanitize)
#   --sanitize       AddressSanitizer + UndefinedBehaviorSanitizer test build (RelWithDebInfo)
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=""
sanitize=OFF
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --sanitize) sanitize=ON; shift ;;
    *) echo "setup.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ -z "$build_dir" ]; then
  if [ "$sanitize" = ON ]; then build_dir=build-asan; else build_dir=build; fi
fi

packages=(cmake g++ make pkg-config libeigen3-dev libqhull-dev libassimp-dev libcli11-dev
          nlohmann-json3-dev libsimdjson-dev libtbb-dev libgtest-dev libglpk-dev libcgal-dev
          python3 python3-dev pybind11-dev python3-numpy python3-matplotlib python3-pytest python3-mypy
          python3-venv python3-pip python3-setuptools python3-wheel python3-build
          python3-dask python3-distributed python3-h5py  # graspq.dataset (docs/dataset.md)
          nodejs chromium chromium-driver)  # the viewer: node and npm build its page, chromium tests it
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
command -v npm >/dev/null || missing+=(npm)  # any npm will do (Debian's, or a newer one already installed)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  if [ "$(id -u)" -eq 0 ]; then sudo=(); elif command -v sudo >/dev/null; then sudo=(sudo); else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build_type=Release
[ "$sanitize" = ON ] && build_type=RelWithDebInfo  # optimised: Eigen at -O0 is too slow for the suite
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" -DGRASPQ_SANITIZE="$sanitize" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
# Python: let Debian's python3 import the package python/graspq (its compiled module was just built
# into it; docs/python.md) through a graspq.pth in its site-packages (or the user's).
if ls python/graspq/_graspq*.so >/dev/null 2>&1 && [ "$sanitize" = OFF ]; then
  package_dir="$PWD/python"
  for site in "$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')" \
              "$(/usr/bin/python3 -c 'import site; print(site.getusersitepackages())')"; do
    if mkdir -p "$site" 2>/dev/null && echo "$package_dir" > "$site/graspq.pth" 2>/dev/null; then
      break
    fi
    echo "setup: cannot write $site/graspq.pth (use PYTHONPATH=$package_dir)" >&2
  done
fi
