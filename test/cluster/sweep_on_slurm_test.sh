#!/usr/bin/env bash
# hexsim sweep --slurm on a real private Slurm cluster (tools/slurm_cluster) against the
# same sweep run locally: a 16-run shortened regression hover with the mass and the
# pack's charge dispersed. Flies it with --jobs 2, then runs sweep_on_slurm_cases.sh
# inside the cluster (the Slurm cases and their checks). Everything lives in one
# temporary folder under /tmp (short, for the daemons' Unix socket paths), removed at the
# end. Prints the wall times.
# Usage: test/cluster/sweep_on_slurm_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
source_dir="$1"
bin_dir="$2"
start_s="$(date +%s.%N)"

tmp="$(mktemp -d /tmp/hexsim_sweep.XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
chmod 0755 "$tmp"  # munged runs as the munge user and must pass through it
work="$tmp/work"
mkdir "$work"

# The regression hover cut to 12 s with its statistics from 8 s: the sample and camera
# counts it expects of 30 s are scaled down with it.
cat >"$work/short_hover.sweep.yaml" <<SWEEP
name: short_hover
scenarios: [$source_dir/scenarios/regression/hover.yaml]
runs: 16
points:
  short: {duration_s: 12, metrics.start_s: 8}
dispersions:
  vehicle.mass_kg: {uniform: {scale: [0.95, 1.05]}}
  battery.initial_soc: {uniform: [0.8, 1.0]}
expect:
  tracking.n.samples: {min: 150}
  counts.camera_fused: {min: 80}
metrics: [tracking.n.std, tracking.e.std, tracking.d.std, estimation.n.std]
run_timeout_s: 60
SWEEP

failures=0
local_start_s="$(date +%s.%N)"
set +e
"$bin_dir/hexsim" sweep "$work/short_hover.sweep.yaml" --out "$work/local" --jobs 2 --no-html \
  >"$work/local.out" 2>&1
rc=$?
set -e
local_wall_s="$(echo "$(date +%s.%N) - $local_start_s" | bc)"
printf 'local sweep (--jobs 2): exit %s, wall time %.1f s\n' "$rc" "$local_wall_s"
if [ "$rc" -ne 0 ]; then
  echo "FAIL: the local sweep exited $rc"
  cat "$work/local.out"
  failures=$((failures + 1))
fi

# timeout ends a hung run before ctest's TIMEOUT does, so that the cluster is stopped.
if [ "$failures" -eq 0 ]; then
  set +e
  timeout 500 "$source_dir/tools/slurm_cluster" run "$tmp/cluster" -- \
    "$source_dir/test/cluster/sweep_on_slurm_cases.sh" "$bin_dir" "$work"
  rc=$?
  set -e
  [ "$rc" -eq 0 ] || { echo "FAIL: sweep_on_slurm_cases.sh exited $rc"; failures=$((failures + 1)); }
fi

printf 'sweep_on_slurm_test: wall time %.1f s\n' "$(echo "$(date +%s.%N) - $start_s" | bc)"
if [ "$failures" -ne 0 ]; then
  echo "sweep_on_slurm_test: FAIL"
  exit 1
fi
echo "sweep_on_slurm_test: PASS"
