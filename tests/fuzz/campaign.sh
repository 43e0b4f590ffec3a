#!/usr/bin/env bash
# campaign.sh TARGET EXECS: a long, resumable libFuzzer campaign of one
# target, on one core, until EXECS executions in all; then the corpus is
# minimised into tests/fuzz/corpus/TARGET and the figures are recorded.
#
#   bash tests/fuzz/campaign.sh scene 10000000
#   WISP_CAMPAIGN_SANITIZE=ubsan        UBSan only, in build-fuzz-ubsan (made
#                                       here when missing): several times the
#                                       executions a second of ASan + UBSan;
#                                       every corpus file it keeps is replayed
#                                       under ASan + UBSan by fuzz.replay.TARGET
#   WISP_FUZZ_DIR=build-fuzz (default; build-fuzz-ubsan with ubsan)
#                                       the fuzz build (made here when missing)
#   WISP_CAMPAIGN_CHUNK=500000          executions per segment
#
# What survives a fresh build folder or another machine is checked in:
# tests/fuzz/campaign/TARGET.tsv (one line per segment, below) and the
# corpus tests/fuzz/corpus/TARGET, into which each segment merges the inputs
# it found that add coverage (-merge=1).  The count resumes from the larger
# of the build's own "done" and the TSV's last total, and the fuzzing from
# the checked-in corpus plus whatever of the build's corpus is left.
# Working state lives in $WISP_FUZZ_DIR/tests/fuzz/campaign/TARGET/:
# corpus/ (grows, kept between segments), artifacts/, done (executions so
# far) and one libFuzzer log per segment.  Stopping the script (or the
# machine) loses at most the running segment.  Each segment appends a line
# to tests/fuzz/campaign/TARGET.tsv:
#   date  segment_execs  total_execs  exec_per_s  cov  ft  corpus_files  crashes  build
# (build: asan+ubsan or ubsan).
# A crash, leak, timeout or out-of-memory ends the campaign (exit 1) with the
# input copied into tests/fuzz/regressions/TARGET/: fix the bug, check that
# fuzz.replay.TARGET passes, and run the script again to go on.  At EXECS the
# corpus is merged with the checked-in seeds into tests/fuzz/corpus/TARGET
# (the fewest files that keep every covered edge, below), and the final
# line of TARGET.tsv gives the corpus kept and its coverage.
set -uo pipefail
target=${1:?usage: campaign.sh TARGET EXECS}
want=${2:?usage: campaign.sh TARGET EXECS}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
case ${WISP_CAMPAIGN_SANITIZE:-asan} in
  asan) build=asan+ubsan sanitize=address,undefined dir=${WISP_FUZZ_DIR:-$root/build-fuzz} ;;
  ubsan) build=ubsan sanitize=undefined dir=${WISP_FUZZ_DIR:-$root/build-fuzz-ubsan} ;;
  *) echo "campaign.sh: WISP_CAMPAIGN_SANITIZE is \"$WISP_CAMPAIGN_SANITIZE\"; use asan (default) or ubsan" >&2; exit 2 ;;
esac
chunk=${WISP_CAMPAIGN_CHUNK:-500000}
bin=$dir/tests/fuzz/fuzz_$target
state=$dir/tests/fuzz/campaign/$target
record=$here/campaign/$target.tsv
case $target in
  scene) max_len=4096 ;;
  params) max_len=1024 ;;
  *) max_len=16384 ;;
esac
if [ ! -x "$bin" ]; then
  # the fuzz build, configured as scripts/fuzz.sh does (with the chosen
  # sanitizers), and only this target built
  command -v clang >/dev/null || { echo "campaign.sh: clang not found (bash scripts/dev.sh build installs it)" >&2; exit 1; }
  echo "campaign.sh: building fuzz_$target in $dir ($build)"
  cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DWISP_FUZZ=ON -DWISP_BUILD_TESTS=ON -DWISP_WITH_OPENVDB=ON \
    -DWISP_FUZZ_SANITIZE="$sanitize" >/dev/null &&
    cmake --build "$dir" -j "$(nproc)" --target "fuzz_$target" >/dev/null ||
    { echo "campaign.sh: building fuzz_$target in $dir failed" >&2; exit 1; }
fi
# (a fuzz build configured before WISP_FUZZ_SANITIZE existed is ASan + UBSan)
have=$(sed -n 's/^WISP_FUZZ_SANITIZE:STRING=//p' "$dir/CMakeCache.txt" 2>/dev/null)
if [ "${have:-address,undefined}" != "$sanitize" ]; then
  echo "campaign.sh: $dir is not a $build fuzz build (WISP_FUZZ_SANITIZE in its CMakeCache.txt)" >&2
  exit 1
fi
mkdir -p "$state/corpus" "$state/artifacts" "$here/campaign" "$here/regressions/$target" "$here/corpus/$target"
header='date\tsegment_execs\ttotal_execs\texec_per_s\tcov\tft\tcorpus_files\tcrashes\tbuild'
if [ ! -f "$record" ]; then
  printf "$header\n" > "$record"
elif ! head -n 1 "$record" | grep -q 'build$'; then
  sed -i "1s/.*/$header/" "$record" # the older 8-column header: lines before it have no build
fi
# Executions so far: the build's own count, or the checked-in record's last
# total when that is larger (a fresh build folder, another machine).
done_execs=$(cat "$state/done" 2>/dev/null || echo 0)
recorded=$(tail -n +2 "$record" | tail -n 1 | cut -f3)
case $done_execs in '' | *[!0-9]*) done_execs=0 ;; esac
case $recorded in '' | *[!0-9]*) recorded=0 ;; esac
if [ "$recorded" -gt "$done_execs" ]; then
  echo "campaign.sh: $target: resuming from $recorded executions ($record)"
  done_execs=$recorded
fi
crashes=$(tail -n 1 "$record" | cut -f8)
case $crashes in '' | *[!0-9]*) crashes=0 ;; esac
dict=()
[ -f "$here/$target.dict" ] && dict=("-dict=$here/$target.dict")
seeds=("$here/corpus/$target" "$here/regressions/$target")
[ -d "$here/seeds/$target" ] && seeds+=("$here/seeds/$target") # fuzz_make_seeds' files
[ "$target" = weather ] && seeds+=("$here/seeds/png")          # every PNG layout
if [ "$target" = scene ]; then
  for d in examples tests/povray/scenes; do [ -d "$root/$d" ] && seeds+=("$root/$d"); done
fi
# quarantine_size_mb=16, malloc_context_size=8: a freed block waits in a
# 16 MiB quarantine (ample for one input's allocations, so a use after free
# within an execution is still caught) instead of 256 MiB of fresh pages,
# and allocation stacks keep 8 frames; 12 % less CPU an execution of
# fuzz_params (page faults and stack unwinding), coverage unchanged.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=1:quarantine_size_mb=16:malloc_context_size=8
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$here/lsan.supp # a leak inside OpenVDB (lsan.supp)

stat_of() { sed -n "s/^stat::$1: *//p" "$2" | tail -1; }

ran=0
while [ "$done_execs" -lt "$want" ]; do
  ran=1
  left=$((want - done_execs))
  runs=$((left < chunk ? left : chunk))
  seg=$(date -u +%Y%m%dT%H%M%SZ)
  log=$state/log-$seg.txt
  echo "campaign.sh: $target: $done_execs of $want executions done; segment of $runs ($build, log $log)"
  touch "$state/segment-start"
  "$bin" -runs="$runs" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" -print_final_stats=1 \
    -artifact_prefix="$state/artifacts/" "${dict[@]}" "$state/corpus" "${seeds[@]}" > "$log" 2>&1
  rc=$?
  n=$(stat_of number_of_executed_units "$log")
  rate=$(stat_of average_exec_per_sec "$log")
  last=$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -1)
  cov=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$last")
  files=$(ls "$state/corpus" | wc -l)
  if [ $rc -ne 0 ]; then
    # libFuzzer prints no final stats on a crash: count from its last status line.
    [ -n "$n" ] || n=$(sed -n 's/^#\([0-9]*\).*/\1/p' <<<"$last")
    for a in "$state"/artifacts/*; do
      [ -f "$a" ] || continue
      case $a in *.kept) continue ;; esac # copied by an earlier stop
      case ${a##*/} in slow-unit-*) mv "$a" "$a.kept"; continue ;; esac # slow, not wrong: -timeout decides
      cp "$a" "$here/regressions/$target/" && crashes=$((crashes + 1))
      mv "$a" "$a.kept"
    done
  fi
  done_execs=$((done_execs + ${n:-0}))
  echo "$done_execs" > "$state/done"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$seg" "${n:-0}" "$done_execs" "${rate:-}" "${cov:-}" "${ft:-}" \
    "$files" "$crashes" "$build" >> "$record"
  # The segment's new inputs that add an edge to the checked-in corpus go
  # into it (-merge=1 only adds; -use_counters=0, as the final minimisation:
  # a hit-count variant of an edge keeps no file), so the corpus outlives
  # this build folder without growing by every new feature.
  fresh=$state/fresh
  rm -rf "$fresh"
  mkdir -p "$fresh"
  find "$state/corpus" -maxdepth 1 -type f -newer "$state/segment-start" -exec cp {} "$fresh/" \;
  if [ -n "$(ls "$fresh")" ]; then
    "$bin" -merge=1 -use_counters=0 -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" "${dict[@]}" "$here/corpus/$target" \
      "$fresh" > "$state/merge-segment.txt" 2>&1 ||
      echo "campaign.sh: $target: merging the segment's inputs failed (see $state/merge-segment.txt)" >&2
  fi
  rm -rf "$fresh"
  if [ $rc -ne 0 ]; then
    grep -E 'ERROR: |SUMMARY: |fuzz invariant broken|runtime error' "$log" | head -5 >&2
    echo "campaign.sh: $target: libFuzzer found a problem (exit $rc); the input is in" \
         "tests/fuzz/regressions/$target/: fix it and run again to continue" >&2
    exit 1
  fi
done

# Minimise: a greedy smallest set of files of the campaign corpus and the
# seeds that covers every edge they cover (-set_cover_merge with
# -use_counters=0: hit-count variants of an edge do not keep a file; the
# full feature set kept 3 times as many scene files for no new edge).  The
# figures recorded are those of a run over the kept corpus.
if [ $ran = 0 ] && [ "$(tail -n 1 "$record" | cut -f2)" = kept ]; then
  echo "campaign.sh: $target: $done_execs executions already recorded and minimised ($record)"
  exit 0
fi
merged=$state/merged
rm -rf "$merged"
mkdir -p "$merged"
"$bin" -set_cover_merge=1 -use_counters=0 -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
  "${dict[@]}" "$merged" "$here/corpus/$target" "$state/corpus" > "$state/merge.txt" 2>&1 ||
  { echo "campaign.sh: merge failed (see $state/merge.txt)" >&2; exit 1; }
find "$here/corpus/$target" -maxdepth 1 -type f -delete
cp "$merged"/* "$here/corpus/$target/"
"$bin" -runs=0 -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" "$here/corpus/$target" > "$state/kept.txt" 2>&1
last=$(grep -E 'INITED cov: ' "$state/kept.txt" | tail -1)
kept=$(ls "$here/corpus/$target" | wc -l)
bytes=$(du -sb "$here/corpus/$target" | cut -f1)
printf '%s\tkept\t%s\t\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%Y%m%dT%H%M%SZ)" "$done_execs" \
  "$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last")" "$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$last")" \
  "$kept" "$crashes" "$build" >> "$record"
echo "campaign.sh: $target: $done_execs executions; corpus minimised to $kept files ($bytes bytes) in tests/fuzz/corpus/$target"
