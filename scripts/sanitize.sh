#!/usr/bin/env bash
# scripts/sanitize.sh: the sanitizer tier.
#
#   bash scripts/sanitize.sh          both stages below, then a summary
#   bash scripts/sanitize.sh asan     only the AddressSanitizer/UBSan stage
#   bash scripts/sanitize.sh tsan     only the ThreadSanitizer stage
#
# 1. ASan + UBSan (gcc, build-asan, -DWISP_SANITIZE=ON): the library, the
#    command and every test, then `ctest -L unit` and `ctest -L cli` with leak
#    checking on and any UBSan report fatal (the cli tier's pytest loads
#    libwisp.so through ctypes, so the ASan runtime is preloaded into python3
#    and tests/sanitize/lsan.supp drops the interpreter's own leaks).  gcc, because its sanitizer runtimes are
#    shared libraries that libwisp.so links against, which keeps the library's
#    -Wl,--no-undefined working (clang links its runtime into executables only).
#    float-cast-overflow is added: gcc leaves it out of -fsanitize=undefined,
#    and a NaN or huge float cast to a voxel or pixel index is exactly the bug a
#    renderer fed hostile input has.  abi.install is left out: it builds an
#    uninstrumented consumer against the installed (instrumented) library,
#    which ASan refuses to start ("ASan runtime does not come first").
#    Then the hostile-input tests of tests/reliability (json, df3, cli, every_key) run
#    against the ASan-built command, so every refusal is checked for memory
#    errors too (WISP_SANITIZED tells them not to set an address-space limit).
# 2. TSan (clang + LLVM libomp, build-tsan, -DWISP_TSAN=ON): the native tests
#    whose names match bake|render|thread, i.e. the OpenMP-threaded code.
#    libomp is not built with TSan, so its own synchronisation is invisible to
#    TSan; Archer (libarcher.so, LLVM's OMPT tool shipped in libomp-14-dev)
#    tells TSan about OpenMP barriers, locks and tasks, and
#    ignore_noninstrumented_modules=1 plus tests/sanitize/tsan.supp silence
#    reports whose frames are all inside the runtime.  Only native tests run:
#    they link the static library (a clang TSan shared library cannot link
#    with --no-undefined, and a dynamic TSan runtime crashes at start).
#
# Exit status: 0 when every stage passed, 1 otherwise.  Build folders:
# WISP_ASAN_DIR, WISP_TSAN_DIR override; WISP_JOBS sets the parallelism.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
jobs=${WISP_JOBS:-$(nproc)}
asan_dir=${WISP_ASAN_DIR:-$root/build-asan}
tsan_dir=${WISP_TSAN_DIR:-$root/build-tsan}
what=${1:-all}

summary=()
failed=0
log() { echo "sanitize: $*" >&2; }

# step NAME COMMAND...: runs it, records PASS/FAIL with the time taken.
step() {
  local name=$1
  shift
  local t0=$SECONDS
  log "== $name"
  if "$@"; then
    summary+=("PASS  $name ($((SECONDS - t0)) s)")
    return 0
  fi
  summary+=("FAIL  $name ($((SECONDS - t0)) s)")
  failed=1
  return 1
}

need() {
  command -v "$1" >/dev/null 2>&1 || { log "$1 not found (bash scripts/dev.sh build installs it)"; return 1; }
}

# --- 1. AddressSanitizer + UndefinedBehaviorSanitizer -----------------------
asan_configure() {
  need gcc && need g++ || return 1
  cmake -S "$root" -B "$asan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=gcc -DCMAKE_CXX_COMPILER=g++ \
    -DWISP_SANITIZE=ON -DWISP_BUILD_TESTS=ON \
    "-DCMAKE_C_FLAGS=-fsanitize=float-cast-overflow -fno-sanitize-recover=all" \
    "-DCMAKE_CXX_FLAGS=-fno-sanitize-recover=all" >/dev/null
}
asan_build() { cmake --build "$asan_dir" -j "$jobs"; }
asan_env=(ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
          UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
          LSAN_OPTIONS=suppressions=$root/tests/sanitize/lsan.supp
          WISP_SANITIZED=asan)
asan_test() {
  # detect_leaks: LeakSanitizer at exit (the cancellation tests rely on it);
  # abort_on_error: a report kills the test even if it swallows exit codes.
  env "${asan_env[@]}" \
    ctest --test-dir "$asan_dir" -L unit -E '^abi\.install$' --output-on-failure -j "$jobs" \
      --timeout 300 --output-log "$asan_dir/sanitize-unit.log"
}
asan_cli() {
  # The cli tier's pytest loads libwisp.so with ctypes: preload gcc's ASan
  # runtime into python3 (ASan must come first); lsan.supp drops the
  # interpreter's own leaks.
  env "${asan_env[@]}" LD_PRELOAD="$(gcc -print-file-name=libasan.so)" \
    ctest --test-dir "$asan_dir" -L cli --output-on-failure -j "$jobs" \
      --timeout 300 --output-log "$asan_dir/sanitize-cli.log"
}
asan_reliability() {
  env "${asan_env[@]}" \
    ctest --test-dir "$asan_dir" -R '^reliability\.(json|df3|cli|every_key)$' --output-on-failure -j "$jobs" \
      --timeout 600 --output-log "$asan_dir/sanitize-reliability.log"
}

# --- 2. ThreadSanitizer -----------------------------------------------------
archer=""
find_archer() {
  local c
  for c in /usr/lib/llvm-*/lib/libarcher.so; do
    [ -e "$c" ] && archer=$c
  done
  [ -n "$archer" ] || log "libarcher.so not found (libomp-dev): relying on the suppressions file alone"
  return 0
}
tsan_filter='^native\..*(bake|render|thread)'
tsan_configure() {
  need clang && need clang++ || return 1
  cmake -S "$root" -B "$tsan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DWISP_TSAN=ON -DWISP_BUILD_TESTS=ON -DWISP_WITH_OPENVDB=OFF >/dev/null
}
tsan_targets=()
tsan_build() {
  # The targets are the executables of the native tests the filter selects
  # (test native.test_x is built by target test_x).
  mapfile -t tsan_targets < <(ctest --test-dir "$tsan_dir" -N -R "$tsan_filter" |
    sed -n 's/^ *Test *#[0-9]*: native\.\([A-Za-z0-9_]*\)$/\1/p')
  if [ ${#tsan_targets[@]} -eq 0 ]; then
    log "no native test matches $tsan_filter"
    return 1
  fi
  log "TSan targets: ${tsan_targets[*]}"
  cmake --build "$tsan_dir" -j "$jobs" --target "${tsan_targets[@]}"
}
tsan_test() {
  # exitcode=66: a race fails the test even when the program would exit 0.
  TSAN_OPTIONS="halt_on_error=1:exitcode=66:second_deadlock_stack=1:ignore_noninstrumented_modules=1:suppressions=$root/tests/sanitize/tsan.supp" \
  OMP_TOOL_LIBRARIES="$archer" ARCHER_OPTIONS="report_data_leak=0" \
  WISP_SANITIZED=tsan \
    ctest --test-dir "$tsan_dir" -R "$tsan_filter" --output-on-failure -j "$jobs" --timeout 300 \
      --output-log "$tsan_dir/sanitize-tsan.log"
}

case "$what" in all|asan|tsan) ;; *) log "usage: bash scripts/sanitize.sh [all|asan|tsan]"; exit 2 ;; esac

t_start=$SECONDS
if [ "$what" = all ] || [ "$what" = asan ]; then
  if step "asan: configure ($asan_dir)" asan_configure && step "asan: build" asan_build; then
    step "asan: ctest -L unit under ASan+UBSan+LSan" asan_test
    step "asan: ctest -L cli under ASan+UBSan+LSan" asan_cli
    step "asan: hostile inputs (reliability json, df3, cli, every_key) against the ASan build" asan_reliability
  fi
fi
if [ "$what" = all ] || [ "$what" = tsan ]; then
  find_archer
  step "tsan: configure ($tsan_dir)" tsan_configure &&
    step "tsan: build threaded tests" tsan_build &&
    step "tsan: ctest -R '$tsan_filter' under TSan (Archer: ${archer:-none})" tsan_test
fi

echo
echo "sanitize.sh summary ($((SECONDS - t_start)) s):"
for line in "${summary[@]}"; do
  echo "  $line"
done
if [ $failed -ne 0 ]; then
  echo "sanitize.sh: FAILED (logs above; per stage in $asan_dir/sanitize-*.log and $tsan_dir/sanitize-tsan.log)"
  exit 1
fi
echo "sanitize.sh: all sanitizer stages passed"
