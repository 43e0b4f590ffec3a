#!/usr/bin/env bash
# scripts/fuzz.sh: bounded libFuzzer runs of every fuzz target, each
# printing its executions, executions per second and coverage.
#
#   bash scripts/fuzz.sh               build-fuzz with clang, then each target
#                                      for WISP_FUZZ_SECONDS (default 25) s
#   WISP_FUZZ_SECONDS=3600 bash scripts/fuzz.sh   a long run (docs/reliability.md)
#   bash tests/fuzz/campaign.sh TARGET EXECS      a recorded campaign (ditto)
#
# The targets, their seed corpora and saved regressions live in tests/fuzz/.
# Each run is the ctest test fuzz.run.<target> (label fuzz); the first
# WISP_JOBS (default: the core count) run side by side.  A crash leaves its
# input in build-fuzz/tests/fuzz/work/<target>/artifacts/ and fails the
# script; copy it into tests/fuzz/regressions/<target>/ so it is replayed by
# fuzz.replay.<target> in every build from then on.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
dir=${WISP_FUZZ_DIR:-$root/build-fuzz}
# 25 s a target: five targets two at a time take about what three took at 45.
seconds=${WISP_FUZZ_SECONDS:-25}
jobs=${WISP_JOBS:-$(nproc)}
t0=$SECONDS

command -v clang >/dev/null || { echo "fuzz.sh: clang not found (bash scripts/dev.sh build installs it)" >&2; exit 1; }
# OpenVDB on, so that fuzz_vdb is configured (without OpenVDB installed it
# is left out).
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DWISP_FUZZ=ON -DWISP_BUILD_TESTS=ON -DWISP_WITH_OPENVDB=ON \
  -DWISP_FUZZ_SECONDS="$seconds" >/dev/null || { echo "fuzz.sh: configure failed" >&2; exit 1; }
mapfile -t targets < <(ctest --test-dir "$dir" -N -L fuzz | sed -n 's/^ *Test *#[0-9]*: fuzz\.run\.\([a-z0-9_]*\)$/fuzz_\1/p')
[ ${#targets[@]} -gt 0 ] || { echo "fuzz.sh: no fuzz.run.* test configured" >&2; exit 1; }
cmake --build "$dir" -j "$jobs" --target "${targets[@]}" ||
  { echo "fuzz.sh: build failed" >&2; exit 1; }
ctest --test-dir "$dir" -L fuzz --output-on-failure -j "$jobs"
rc=$?
echo
echo "fuzz.sh summary ($((SECONDS - t0)) s, $seconds s per target, ${jobs} at a time; load $(cut -d' ' -f1 /proc/loadavg)):"
# (-o: OpenVDB's logger can leave a colour reset at the start of the line)
grep -hoE 'fuzz\.run\.[a-z0-9_]+: executions .*' "$dir"/Testing/Temporary/LastTest.log 2>/dev/null |
  sed 's/^/  /' || true
if [ $rc -ne 0 ]; then
  echo "fuzz.sh: FAILED: see build-fuzz/tests/fuzz/work/<target>/artifacts/ and copy each input into tests/fuzz/regressions/<target>/"
  exit 1
fi
echo "fuzz.sh: every target ran $seconds s without a crash"
