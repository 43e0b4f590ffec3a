#!/usr/bin/env bash
# scripts/dev.sh: set up, build and run wisp on Debian 12.
#   bash scripts/dev.sh demo   install what is missing, build, render examples/default.json
#   bash scripts/dev.sh test   install what is missing, build, run the whole test suite
#   bash scripts/dev.sh build  install what is missing and build only
# The build goes to ./build (WISP_BUILD_DIR overrides).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${WISP_BUILD_DIR:-$root/build}

# Debian packages, and why each is needed (README "Dependencies").
packages=(
  build-essential cmake pkg-config   # compiler and build
  libcjson-dev                       # scene files: a maintained JSON library
  libpng-dev                         # PNG images
  libopenexr-dev                     # OpenEXR (HDR) images through its C core, OpenEXRCore
  openexr                            # exrheader: the tests check wisp's EXR headers with it
  libomp-dev                         # OpenMP for clang (gcc brings libgomp)
  clang libclang-rt-14-dev           # sanitizer and libFuzzer tiers
  libopenvdb-dev libboost-dev libopenvdb-tools  # .vdb output (OpenVDB headers need Boost); vdb_print checks it, vdb_render is a bench peer
  povray povray-includes             # cross-checks against real POV-Ray 3.7 renders, spiral.df3
  python3 python3-numpy python3-pytest python3-openvdb  # the ctypes binding and its tests
  blender                            # the add-on's tests in real Blender 3.4
  libstb-dev libnoise-dev            # noise benchmark peers
  linux-perf                         # profiling the noise kernels (perf record -e cpu-clock; VMs may lack hardware counters)
  python3-venv                       # the virtual environment for PyPI's bpy (bpy_venv below)
  libx11-6 libxi6 libxfixes3 libxrender1 libxkbcommon0  # bpy's __init__.so links these (readelf NEEDED)
  libegl1 libgl1 libgl1-mesa-dri     # bpy loads EGL/GL at run time: EEVEE on Mesa's software GL
  slurmctld slurmd slurm-client munge  # the Slurm tier: a private single-node cluster (SLURM.md); wisp farm slurm submits to it
)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

setup() {
  local missing=()
  for p in "${packages[@]}"; do
    # Debian 13 has no libclang-rt-14-dev: its clang's runtimes are in
    # libclang-rt-dev (DEBIAN.md), which stands in for it
    if [ "$p" = libclang-rt-14-dev ] && installed libclang-rt-dev; then continue; fi
    installed "$p" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -qq
    local want=()
    for p in "${missing[@]}"; do
      if [ "$p" = libclang-rt-14-dev ] && ! apt-cache show "$p" >/dev/null 2>&1; then p=libclang-rt-dev; fi
      want+=("$p")
    done
    echo "wisp: installing Debian packages: ${want[*]}" >&2
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${want[@]}" >/dev/null
  fi
}

# Blender as a Python module (PyPI's bpy) for the blender-current test tier:
# the newest bpy with a wheel for a Python on this machine, in a virtual
# environment in the user's cache (WISP_BPY_VENV overrides), so a second run
# does not download ~400 MB again.  bpy wheels are built for one CPython
# minor version each (5.1+: 3.13; 4.1-5.0: 3.11), so the Pythons are tried
# newest first: Debian's (13: 3.13, 12: 3.11), then pyenv's.  If none gets a
# bpy the tier is skipped (CMake registers it only when the venv exists).
bpy_venv() {
  local venv=${WISP_BPY_VENV:-${XDG_CACHE_HOME:-$HOME/.cache}/wisp/bpy-venv}
  export WISP_BPY_PYTHON=$venv/bin/python
  if [ -f "$venv/wisp-bpy-version" ]; then
    echo "wisp: bpy $(cat "$venv/wisp-bpy-version") in $venv" >&2
    return 0
  fi
  if [ -e "$venv" ] && [ ! -f "$venv/wisp-made" ]; then
    # Not made by this script (WISP_BPY_VENV pointing at the user's own):
    # used as it is if its bpy imports, never changed or deleted.
    if "$venv/bin/python" -c 'import bpy; print(bpy.app.version_string)' >&2; then return 0; fi
    echo "wisp: $venv has no working bpy and was not made by wisp: blender-current tier skipped" >&2
    return 0
  fi
  rm -rf "$venv"  # a half-made one of ours (an interrupted install)
  local pyenv_root=${PYENV_ROOT:-$HOME/.pyenv} minor py
  for minor in 3.13 3.12 3.11; do
    for py in /usr/bin/python$minor "$pyenv_root"/versions/$minor.*/bin/python$minor; do
      [ -x "$py" ] || continue
      echo "wisp: installing PyPI's bpy for $py into $venv" >&2
      mkdir -p "$(dirname "$venv")"
      if "$py" -m venv "$venv" && touch "$venv/wisp-made" &&
         "$venv/bin/python" -m pip install -q bpy &&
         "$venv/bin/python" -c 'import bpy; print(bpy.app.version_string)' > "$venv/wisp-bpy-version.tmp"; then
        mv "$venv/wisp-bpy-version.tmp" "$venv/wisp-bpy-version"
        echo "wisp: bpy $(cat "$venv/wisp-bpy-version") for $py in $venv" >&2
        return 0
      fi
      rm -rf "$venv"
    done
  done
  echo "wisp: no bpy installs for any Python here (tried 3.13, 3.12, 3.11): blender-current tier skipped" >&2
}

build() {
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$build" -j "$(nproc)"
}

case "${1:-}" in
  demo)
    setup
    build
    out="$build/default.png"
    "$build/wisp" render examples/default.json -o "$out"
    echo "wisp: rendered examples/default.json to $out"
    ;;
  test)
    # The whole suite: every CTest tier of the normal build, then the native
    # and command-line tiers again under ASan/UBSan and the threaded tests
    # under TSan (scripts/sanitize.sh), then bounded libFuzzer runs
    # (scripts/fuzz.sh).  Every stage runs; the exit status is the first
    # failure's.  WISP_QUICK=1 skips the sanitizer and fuzz stages.
    setup
    bpy_venv
    build
    rc=0
    (cd "$build" && ctest --output-on-failure -j "$(nproc)" "${@:2}") || rc=$?
    if [ "${WISP_QUICK:-0}" != 1 ]; then
      bash scripts/sanitize.sh || { [ $rc -ne 0 ] || rc=1; }
      bash scripts/fuzz.sh || { [ $rc -ne 0 ] || rc=1; }
    fi
    [ $rc -eq 0 ] && echo "wisp: the whole test suite passed" || echo "wisp: test suite FAILED (see above)"
    exit $rc
    ;;
  build)
    setup
    bpy_venv
    build
    ;;
  *)
    echo "usage: bash scripts/dev.sh demo|test|build" >&2
    exit 2
    ;;
esac
