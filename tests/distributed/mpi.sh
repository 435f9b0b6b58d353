#!/bin/sh
# The MPI contract (docs/scaling.md), with 2 ranks on this machine: `mpirun -n 2 alight eval` writes the
# one-process report to the bit; `mpirun -n 2 alight train` makes the one-process run (its policy and
# metrics, wall times aside). A build without MPI must refuse to run under mpirun, in one line.
#   tests/distributed/mpi.sh ALIGHT SOURCE_DIR WORK_DIR WITH_MPI(ON|OFF)
set -eu
alight=$1 src=$2 work=$3 with_mpi=$4
rm -rf "$work" && mkdir -p "$work"
pad="$src/scenarios/library/paper_fixed_target.yaml"
truck="$src/scenarios/library/truck_gusts.yaml"
fail() { echo "FAIL: $*" >&2; exit 1; }

if [ "$with_mpi" != ON ]; then
  # What mpirun's launcher sets: the build has no MPI, so it must say so and do nothing.
  if OMPI_COMM_WORLD_SIZE=2 "$alight" eval pid "$pad" --episodes 1 --report "$work/x.json" 2>"$work/err"; then
    fail "a build without MPI ran under mpirun"
  fi
  grep -q "this build of alight has no MPI" "$work/err" || fail "no clear message: $(cat "$work/err")"
  [ "$(wc -l <"$work/err")" -eq 1 ] || fail "the message is not one line"
  [ ! -e "$work/x.json" ] || fail "a report was written"
  echo "ok: a build without MPI refuses mpirun in one line"
  exit 0
fi

mpirun="mpirun -n 2 --oversubscribe"
[ "$(id -u)" -eq 0 ] && mpirun="$mpirun --allow-run-as-root"

# Evaluation: the same report, bit for bit (two pilots, two scenarios, 2 ranks, 1 thread each).
"$alight" eval pid "$pad" "$truck" --pilot "$src/policies/randomized.yaml" --episodes 7 --threads 2 --quiet \
  --report "$work/one.json" >/dev/null
$mpirun "$alight" eval pid "$pad" "$truck" --pilot "$src/policies/randomized.yaml" --episodes 7 --threads 1 \
  --quiet --report "$work/two.json" >/dev/null
cmp "$work/one.json" "$work/two.json" || fail "mpirun eval's report differs from one process's"
echo "ok: mpirun -n 2 alight eval writes the one-process report"

# Training: the same run on 1 and 2 ranks (environments 0-1 on rank 0, 2 on rank 1), demonstrations,
# random steps, updates, validation and a checkpoint included.
args="$pad $truck --config td3 --observation extended --episodes 12 --set start_steps=60 --set update_after=32
  --set batch=32 --set validate_episodes=2 --set checkpoint_every=6 --set demo_episodes=3 --quiet"
"$alight" train $args --envs 3 --threads 2 --out "$work/t1" >/dev/null
$mpirun "$alight" train $args --envs 3 --threads 1 --out "$work/t2" >/dev/null
for f in policy.yaml last.yaml; do
  grep -v "wall_s" "$work/t1/$f" >"$work/a" && grep -v "wall_s" "$work/t2/$f" >"$work/b"
  cmp "$work/a" "$work/b" || fail "mpirun train's $f differs from one process's"
done
cut -d, -f1-9,11 "$work/t1/metrics.csv" >"$work/a" && cut -d, -f1-9,11 "$work/t2/metrics.csv" >"$work/b"
cmp "$work/a" "$work/b" || fail "mpirun train's metrics differ from one process's"
echo "ok: mpirun -n 2 alight train makes the one-process run"

# PPO, the default (its asymmetric critic's true state travels in every reply): the same run too.
ppo="$pad $truck --observation extended --episodes 8 --envs 4 --set validate_episodes=2 --set checkpoint_every=4 --quiet"
"$alight" train $ppo --threads 2 --out "$work/p1" >/dev/null
$mpirun "$alight" train $ppo --threads 1 --out "$work/p2" >/dev/null
grep -v "wall_s" "$work/p1/last.yaml" >"$work/a" && grep -v "wall_s" "$work/p2/last.yaml" >"$work/b"
cmp "$work/a" "$work/b" || fail "mpirun train (PPO)'s last.yaml differs from one process's"
echo "ok: mpirun -n 2 alight train (PPO) makes the one-process run"

# More ranks than environments: one clear line, every rank ended.
if $mpirun "$alight" train $args --envs 1 --out "$work/t3" >/dev/null 2>"$work/err"; then
  fail "train ran with fewer environments than ranks"
fi
grep -q "must be at least the MPI ranks" "$work/err" || fail "no clear message: $(cat "$work/err")"
echo "ok: too few environments for the ranks is refused"

# A sweep dealt over the 2 ranks: every point done, once, and the summary written by rank 0.
cat >"$work/grid.yaml" <<YAML
command: eval
args: [pid, $pad, --episodes, "2", --threads, "1", --quiet]
grid:
  --seed: [1, 2, 3]
out: $work/sweep
YAML
$mpirun "$alight" sweep "$work/grid.yaml" >"$work/sweep.log"
grep -q "3 of 3 points done" "$work/sweep.log" || fail "mpirun sweep: $(cat "$work/sweep.log")"
[ "$(grep -c '(rank 1) done' "$work/sweep.log")" -eq 1 ] || fail "rank 1 did not run its point"
echo "ok: mpirun -n 2 alight sweep deals the points over the ranks"
