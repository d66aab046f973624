#!/usr/bin/env bash
# Runs inside tools/slurm_cluster run (DIR/env sourced), after sweep_on_slurm_test.sh
# flew WORK/short_hover.sweep.yaml locally into WORK/local:
#   passing:      --slurm --max-parallel 2 --tasks 8 into a folder with a space in its name
#                 exits 0 with runs.csv and summary.json byte-identical to the local
#                 sweep's, 8 shard marks and --array=0-7%2;
#   refused:      --partition no_such_partition exits 2 with sbatch's reason;
#   failing runs: --fsw a program that exits 1 at once: the tasks finish, every run is
#                 recorded as failed, the sweep exits 1;
#   a lost task:  --tasks 4 with an --fsw wrapper that SIGKILLs array task 2's hexsim (as
#                 an out-of-memory kill would): hexsim names task 2 as not finished, the
#                 runs of shard 2 as missing and exits 3; submitting again without the
#                 wrapper keeps the finished runs, redoes shard 2 and exits 0 with the
#                 local sweep's bytes.
# Usage: sweep_on_slurm_cases.sh BIN_DIR WORK
set -euo pipefail
bin_dir="$1"
work="$2"
sweep="$work/short_hover.sweep.yaml"
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# Runs hexsim sweep SWEEP --slurm ARGS... into WORK/NAME (output in WORK/NAME.out) and
# prints its exit code and wall time.
slurm_sweep() {
  local name="$1" start_s rc
  shift
  start_s="$(date +%s.%N)"
  set +e
  "$bin_dir/hexsim" sweep "$sweep" --out "$work/$name" --slurm --no-html "$@" >"$work/$name.out" 2>&1
  rc=$?
  set -e
  printf '%s %.1f\n' "$rc" "$(echo "$(date +%s.%N) - $start_s" | bc)"
}

# Prints the sweep's output and task logs (after a failed check).
show() {
  echo "---- hexsim sweep output ($1):"
  cat "$work/$1.out"
  for f in "$work/$1"/slurm/task_*.out; do
    [ -f "$f" ] && { echo "---- $f:"; tail -n 5 "$f"; }
  done
}

# The same bytes as the local sweep.
same_as_local() {
  local name="$1" file
  for file in runs.csv summary.json; do
    if cmp "$work/local/$file" "$work/$name/$file"; then
      echo "$name: $file byte-identical to the local sweep's ($(wc -c <"$work/$name/$file") bytes)"
    else
      fail "$name: $file differs from the local sweep's"
    fi
  done
}

# Passing, into a directory whose name has a space.
read -r rc wall_s < <(slurm_sweep "on slurm" --max-parallel 2 --tasks 8)
echo "slurm sweep (8 tasks, at most 2 at once): exit $rc, wall time $wall_s s"
[ "$rc" -eq 0 ] || { fail "the Slurm sweep exited $rc"; show "on slurm"; }
same_as_local "on slurm"
marks="$(cd "$work/on slurm/shards" 2>/dev/null && ls | sort -n | paste -sd' ')"
[ "$marks" = "0-of-8.json 1-of-8.json 2-of-8.json 3-of-8.json 4-of-8.json 5-of-8.json 6-of-8.json 7-of-8.json" ] ||
  fail "slurm: shard marks are '$marks'"
grep -qx '#SBATCH --array=0-7%2' "$work/on slurm/slurm/sweep.sbatch" ||
  fail "slurm: sweep.sbatch has no '#SBATCH --array=0-7%2'"

# A partition the cluster does not have: sbatch refuses the job.
read -r rc wall_s < <(slurm_sweep no_partition --tasks 2 --partition no_such_partition)
echo "no such partition: exit $rc"
[ "$rc" -eq 2 ] || { fail "no such partition: exited $rc, not 2"; show no_partition; }
grep -q '^hexsim sweep: sbatch did not submit .*invalid partition' "$work/no_partition.out" ||
  { fail "no such partition: no 'sbatch did not submit' with sbatch's reason"; show no_partition; }

# Failing runs: hexfsw exits 1 at once.
printf '#!/bin/sh\nexit 1\n' >"$work/fsw_exits_1"
chmod +x "$work/fsw_exits_1"
read -r rc wall_s < <(slurm_sweep fsw_fails --tasks 2 --fsw "$work/fsw_exits_1")
echo "failing runs: exit $rc, wall time $wall_s s"
[ "$rc" -eq 1 ] || { fail "failing runs: exited $rc, not 1"; show fsw_fails; }
passes="$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "pass") col = i; next }
                   { n[$col]++ } END { printf "%d passed, %d failed", n[1], n[0] }' \
  "$work/fsw_fails/runs.csv" 2>/dev/null || true)"
[ "$passes" = "0 passed, 16 failed" ] || fail "failing runs: runs.csv says '$passes', not 0 passed, 16 failed"
grep -q 'short_hover: 16 runs, 0 passed; FAIL' "$work/fsw_fails.out" || fail "failing runs: no '16 runs, 0 passed; FAIL'"

# A lost task: array task 2's hexsim sweep is killed at its first run.
cat >"$work/fsw_kills_task_2" <<WRAPPER
#!/bin/bash
# The parent is hexsim run; its parent, the array task's hexsim sweep.
if [ "\${SLURM_ARRAY_TASK_ID:-}" = 2 ]; then
  kill -KILL "\$(awk '{ print \$4 }' /proc/\$PPID/stat)"
  exit 1
fi
exec "$bin_dir/hexfsw" "\$@"
WRAPPER
chmod +x "$work/fsw_kills_task_2"
read -r rc wall_s < <(slurm_sweep lost_task --tasks 4 --max-parallel 2 --fsw "$work/fsw_kills_task_2")
echo "lost task: exit $rc, wall time $wall_s s"
grep '^hexsim sweep:' "$work/lost_task.out" | sed 's/^/  /'
[ "$rc" -eq 3 ] || { fail "lost task: exited $rc, not 3"; show lost_task; }
grep -q '^hexsim sweep: 1 array tasks did not finish: 2 (' "$work/lost_task.out" ||
  fail "lost task: task 2 not reported as not finished"
grep -q '^hexsim sweep: 4 runs have no result yet (runs 2, 6, 10, 14)' "$work/lost_task.out" ||
  fail "lost task: runs 2, 6, 10, 14 not reported as missing"
[ ! -e "$work/lost_task/runs.csv" ] || fail "lost task: runs.csv written though runs are missing"

read -r rc wall_s < <(slurm_sweep lost_task --tasks 4 --max-parallel 2)
echo "lost task submitted again: exit $rc, wall time $wall_s s"
[ "$rc" -eq 0 ] || { fail "lost task submitted again: exited $rc"; show lost_task; }
kept="$(cat "$work"/lost_task/slurm/task_{0,1,3}.out | grep -c '4 of 4 runs were done already (kept)' || true)"
[ "$kept" -eq 3 ] || fail "lost task submitted again: $kept of tasks 0, 1, 3 kept their 4 runs"
same_as_local lost_task

[ "$failures" -eq 0 ]
