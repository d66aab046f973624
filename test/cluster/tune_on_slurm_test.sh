#!/usr/bin/env bash
# hexsim tune --slurm on a real private Slurm cluster (tools/slurm_cluster): the detuned
# study cut to six trials, its two workers an array job sharing the study's journal.
# Checks that the study has its six complete trials, that both array tasks ran trials,
# and that the validation and the report were written.
# Usage: test/cluster/tune_on_slurm_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
source_dir="$1"
bin_dir="$2"
start_s="$(date +%s.%N)"

tmp="$(mktemp -d /tmp/hexsim_tune.XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
chmod 0755 "$tmp"  # munged runs as the munge user and must pass through it
study="$tmp/study"

set +e
timeout 500 "$source_dir/tools/slurm_cluster" run "$tmp/cluster" -- \
  "$bin_dir/hexsim" tune "$source_dir/scenarios/tuning/lqr_detuned.tune.yaml" --out "$study" \
  --trials 6 --jobs 2 --slurm --max-parallel 2 >"$tmp/tune.out" 2>&1
rc=$?
set -e
cat "$tmp/tune.out"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
[ "$rc" -eq 0 ] || fail "hexsim tune --slurm exited $rc"
if [ -f "$study/trials.csv" ]; then
  complete="$(grep -c ',COMPLETE,' "$study/trials.csv" || true)"
  [ "$complete" -eq 6 ] || fail "$complete complete trials, expected 6"
  # The worker column (the last but one) names both array tasks.
  workers="$(tail -n +2 "$study/trials.csv" | awk -F, '{print $(NF-1)}' | sort -u | tr '\n' ' ')"
  [ "$workers" = "0 1 " ] || fail "trials ran on workers '$workers', expected '0 1 '"
else
  fail "no trials.csv"
fi
for f in best.yaml comparison.json report.html workers/slurm_0.out workers/slurm_1.out; do
  [ -s "$study/$f" ] || fail "no $f"
done
printf 'tune_on_slurm_test: wall time %.1f s\n' "$(echo "$(date +%s.%N) - $start_s" | bc)"
if [ "$failures" -ne 0 ]; then
  for f in "$study"/workers/*.out "$study/driver.log"; do [ -f "$f" ] && { echo "--- $f"; tail -20 "$f"; }; done
  echo "tune_on_slurm_test: FAIL"
  exit 1
fi
echo "tune_on_slurm_test: PASS"
