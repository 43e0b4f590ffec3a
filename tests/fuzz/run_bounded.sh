#!/usr/bin/env bash
# run_bounded.sh BINARY TARGET SECONDS WORKDIR FUZZDIR [SEEDDIR...]: one bounded libFuzzer
# run (the ctest test fuzz.run.TARGET).  New inputs go to WORKDIR/corpus (kept
# between runs, so repeated runs go deeper); the seed corpus and the saved
# regressions are read only.  A crash, leak, timeout or broken invariant
# fails the test and leaves the input in WORKDIR/artifacts/: copy it to
# FUZZDIR/regressions/TARGET/ so that fuzz.replay.TARGET replays it forever.
# libFuzzer's output goes to WORKDIR/last.log; the test prints one summary
# line of it (executions, exec/s, cov, ft), and its tail on a failure.
set -uo pipefail
bin=$1 target=$2 seconds=$3 work=$4 fuzzdir=$5
shift 5
extra=("$@") # more read-only seed folders (examples/, tests/data/bad/)
mkdir -p "$work/corpus" "$work/artifacts"
dict=()
[ -f "$fuzzdir/$target.dict" ] && dict=("-dict=$fuzzdir/$target.dict")
# Longest input: a few times the largest seed (scene files are 1-3 kB, API
# programs under 200 bytes); longer inputs only slow every execution down.
case $target in
  scene) max_len=4096 ;;
  params) max_len=1024 ;;
  *) max_len=16384 ;;
esac
# quarantine_size_mb=16, malloc_context_size=8: a freed block waits in a
# 16 MiB quarantine (ample for one input's allocations, so a use after free
# within an execution is still caught) instead of 256 MiB of fresh pages,
# and allocation stacks keep 8 frames; 12 % less CPU an execution of
# fuzz_params (page faults and stack unwinding), coverage unchanged.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=1:quarantine_size_mb=16:malloc_context_size=8
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$fuzzdir/lsan.supp # a leak inside OpenVDB (lsan.supp)
# -timeout: one input taking 10 s is a hang; -rss_limit_mb above the library's
# own ceiling (WISP_MAX_ALLOC=256 MiB, set by the targets) so that wisp's
# clear "too big" refusal, not the fuzzer, handles huge sizes.
"$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
  -print_final_stats=1 -artifact_prefix="$work/artifacts/" "${dict[@]}" \
  "$work/corpus" "$fuzzdir/corpus/$target" "$fuzzdir/regressions/$target" "${extra[@]}" \
  2> "$work/last.log"
rc=$?
# One summary line from libFuzzer's final stats and last status line (read
# by scripts/fuzz.sh): executions, executions per second, coverage.
stat() { sed -n "s/^stat::$1: *//p" "$work/last.log" | tail -1; }
last=$(grep -E '^#[0-9]+.*cov: ' "$work/last.log" | tail -1)
echo "fuzz.run.$target: executions $(stat number_of_executed_units) exec/s $(stat average_exec_per_sec)" \
  "cov $(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last") ft $(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$last")" \
  "peak_rss_mb $(stat peak_rss_mb)"
if [ $rc -ne 0 ]; then
  tail -n 80 "$work/last.log" >&2
  echo "fuzz.run.$target: libFuzzer found a problem (exit $rc; whole log $work/last.log); inputs:" >&2
  ls -l "$work/artifacts" >&2
  echo "keep each as a regression: cp $work/artifacts/<file> $fuzzdir/regressions/$target/" >&2
  exit 1
fi
echo "fuzz.run.$target: $seconds s without a crash; corpus now $(ls "$work/corpus" | wc -l) inputs"
