#!/usr/bin/env bash
# Runs inside tools/slurm_cluster run (DIR/env sourced): submits two 6-task arrays with
# at most 2 tasks at once through sbatch --wait and checks what they leave in WORK.
#   all pass:    every task writes its SLURM_ARRAY_TASK_ID with start and end times;
#                sbatch --wait exits 0, the 6 ids are there, at most 2 ran at once.
#   task 3 fails: sbatch --wait exits nonzero; task 3 started, left no done file and
#                scontrol reports it FAILED with exit code 1; the others are done.
# Also copies the cluster's pid files into WORK/pids for the caller's after-stop check.
# Usage: array_test.sh WORK
set -euo pipefail
work="$1"
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

mkdir -p "$work/pids"
cp "$HEXSIM_SLURM_DIR"/run/*.pid "$work/pids/"

# The job script: START and END times (s since the epoch) around a 1 s sleep; the task
# whose id is in FAIL_TASK (if any) exits 1 before it writes its done file.
cat >"$work/task.sh" <<'TASK'
#!/usr/bin/env bash
set -euo pipefail
out="$1/task_$SLURM_ARRAY_TASK_ID"
echo "$SLURM_ARRAY_TASK_ID $(date +%s.%N)" >"$out.start"
sleep 1
if [ "${FAIL_TASK:-}" = "$SLURM_ARRAY_TASK_ID" ]; then exit 1; fi
echo "$SLURM_ARRAY_TASK_ID $(cut -d' ' -f2 "$out.start") $(date +%s.%N)" >"$out.done"
TASK
chmod +x "$work/task.sh"

# Submits the array into WORK/NAME and prints sbatch --wait's exit code.
submit() {
  local name="$1" rc
  mkdir -p "$work/$name"
  set +e
  sbatch --wait --parsable --array=0-5%2 --chdir="$work/$name" \
    --output="$work/$name/slurm-%A_%a.out" "$work/task.sh" "$work/$name" >"$work/$name/job_id"
  rc=$?
  set -e
  echo "$rc"
}

# The most tasks of WORK/NAME that ran at once, from their start and end times.
max_parallel() {
  cat "$1"/task_*.done | awk '
    { start[NR] = $2; end[NR] = $3 }
    END {
      most = 0
      for (i = 1; i <= NR; i++) {
        n = 0
        for (j = 1; j <= NR; j++) if (start[j] <= start[i] && start[i] < end[j]) n++
        if (n > most) most = n
      }
      print most
    }'
}

# All six tasks pass.
start_s="$(date +%s.%N)"
rc="$(submit pass)"
[ "$rc" -eq 0 ] || fail "sbatch --wait exited $rc for the passing array"
ids="$(cat "$work"/pass/task_*.done 2>/dev/null | cut -d' ' -f1 | sort -n | paste -sd' ')"
[ "$ids" = "0 1 2 3 4 5" ] || fail "passing array: done ids are '$ids', not 0..5"
most="$(max_parallel "$work/pass")"
[ "$most" -eq 2 ] || fail "passing array: $most tasks ran at once, not 2 (%2)"
printf 'passing array: ids %s, at most %s at once, %.1f s\n' "$ids" "$most" \
  "$(echo "$(date +%s.%N) - $start_s" | bc)"

# Task 3 exits 1.
start_s="$(date +%s.%N)"
export FAIL_TASK=3
rc="$(submit fail3)"
unset FAIL_TASK
[ "$rc" -ne 0 ] || fail "sbatch --wait exited 0 though task 3 failed"
ids="$(cat "$work"/fail3/task_*.done 2>/dev/null | cut -d' ' -f1 | sort -n | paste -sd' ')"
[ "$ids" = "0 1 2 4 5" ] || fail "failing array: done ids are '$ids', not 0 1 2 4 5"
[ -f "$work/fail3/task_3.start" ] || fail "failing array: task 3 never started"
most="$(max_parallel "$work/fail3")"
[ "$most" -le 2 ] || fail "failing array: $most tasks ran at once, more than 2 (%2)"
job_id="$(cat "$work/fail3/job_id")"
record="$(scontrol -o show job "${job_id}_3")"
state="$(grep -o 'JobState=[A-Z_]*' <<<"$record") $(grep -o ' ExitCode=[0-9:]*' <<<"$record" | tr -d ' ')"
[ "$state" = "JobState=FAILED ExitCode=1:0" ] ||
  fail "failing array: scontrol says '$state' for task 3, not JobState=FAILED ExitCode=1:0"
printf 'failing array: sbatch --wait exit %s, done ids %s, task 3: %s, %.1f s\n' "$rc" "$ids" \
  "$state" "$(echo "$(date +%s.%N) - $start_s" | bc)"

[ "$failures" -eq 0 ]
