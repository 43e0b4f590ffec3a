#!/usr/bin/env bash
# scripts/same_bits.sh: the redesign check.  Renders every example scene and
# every POV-Ray cross-check scene with both integrators, and writes the
# POV-Ray export of each, into a folder; with a second folder, compares the
# two byte for byte (a .pov's first two lines, the export's date and the
# scene's path, aside) and names every file that differs.
#
#   bash scripts/same_bits.sh render DIR [WISP]   # DIR/<scene>.<integrator>.pfm, DIR/<scene>.pov
#   bash scripts/same_bits.sh compare OLD NEW     # exit 1 if any file differs
#
# A refactoring that claims "same bits" renders DIR before and after and
# compares.  PFM keeps every float bit of the linear image; the export's
# .pov and df3 files are compared as written.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
case "${1:-}" in
  render)
    out=$2
    wisp=${3:-$root/build/wisp}
    mkdir -p "$out"
    rc=0
    for scene in "$root"/examples/*.json "$root"/tests/povray/scenes/*.json; do
      name=$(basename "$(dirname "$scene")")_$(basename "$scene" .json)
      for integ in exact pov37; do
        "$wisp" render "$scene" --width 160 --height 90 --integrator "$integ" \
          -o "$out/$name.$integ.pfm" >/dev/null 2>&1 || { echo "render failed: $name $integ"; rc=1; }
      done
      mkdir -p "$out/$name.pov.d"
      "$wisp" export-pov "$scene" --res 24 -o "$out/$name.pov.d/scene.pov" >/dev/null 2>&1 \
        || { echo "export failed: $name"; rc=1; }
    done
    exit $rc
    ;;
  compare)
    old=$2 new=$3
    n=0 bad=0
    while IFS= read -r f; do
      n=$((n + 1))
      # a .pov's first two lines carry the export's date and the scene's
      # path (which differs between checkouts)
      case "$f" in
        *.pov) same=$(cmp -s <(tail -n +3 "$old/$f") <(tail -n +3 "$new/$f") && echo 1) ;;
        *) same=$(cmp -s "$old/$f" "$new/$f" && echo 1) ;;
      esac
      [ -n "$same" ] || { echo "differs: $f"; bad=$((bad + 1)); }
    done < <(cd "$old" && find . -type f | sort)
    echo "same_bits: $((n - bad)) of $n files identical"
    [ $bad -eq 0 ]
    ;;
  *)
    echo "usage: bash scripts/same_bits.sh render DIR [WISP] | compare OLD NEW" >&2
    exit 2
    ;;
esac
