#!/bin/sh
# alight sweep (docs/scaling.md): a grid of eval runs split in two shares (--rank/--ranks, as a Slurm
# array runs it), each point's report equal to the same command run by hand, done points skipped on a
# rerun, the summary complete, and a bad sweep file refused in one line naming the file and line.
#   tests/apps/sweep.sh ALIGHT SOURCE_DIR WORK_DIR
set -eu
alight=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
pad="$src/scenarios/library/paper_fixed_target.yaml"
cat >"$work/grid.yaml" <<YAML
command: eval
args: [pid, $pad, --episodes, "3", --threads, "1", --quiet]
grid:
  --seed: [1, 2]
  --first-episode: [0, 5]
out: $work/out
YAML
"$alight" sweep "$work/grid.yaml" --rank 0 --ranks 2 >"$work/log0"
grep -q "2 of 4 points done, 0 failed, 2 pending" "$work/log0" || fail "share 0: $(cat "$work/log0")"
"$alight" sweep "$work/grid.yaml" --rank 1 --ranks 2 >"$work/log1"
grep -q "4 of 4 points done" "$work/log1" || fail "share 1: $(cat "$work/log1")"
# Point 3 is seed 2, first episode 5 (the last axis varies fastest).
"$alight" eval pid "$pad" --episodes 3 --threads 1 --quiet --seed 2 --first-episode 5 --report "$work/by_hand.json" >/dev/null
cmp "$work/out/point_003/report.json" "$work/by_hand.json" || fail "point 3's report differs from the same eval by hand"
"$alight" sweep "$work/grid.yaml" >"$work/log2"
[ "$(grep -c "done before" "$work/log2")" -eq 4 ] || fail "a rerun ran done points again: $(cat "$work/log2")"
grep -q '"state": "done"' "$work/out/sweep.json" || fail "no summary"
echo "ok: sweep shares, per-point reports, skip on rerun, summary"

printf 'command: eval\nargs: [pid]\ngrid:\n  --seed: 3\nout: x\n' >"$work/bad.yaml"
if "$alight" sweep "$work/bad.yaml" 2>"$work/err"; then fail "a bad sweep file ran"; fi
grep -q "bad.yaml:4: grid.--seed (3) must be a non-empty list of values" "$work/err" || fail "message: $(cat "$work/err")"
[ "$(wc -l <"$work/err")" -eq 1 ] || fail "the message is not one line"
echo "ok: a bad sweep file is refused in one line"
