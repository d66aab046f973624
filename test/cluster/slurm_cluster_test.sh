#!/usr/bin/env bash
# Starts a private Slurm cluster with tools/slurm_cluster run, runs array_test.sh on it,
# then checks that none of the daemons the cluster started still runs. Everything lives
# in one temporary folder under /tmp (short, for the daemons' Unix socket paths), removed
# at the end. Prints the wall time.
# Usage: test/cluster/slurm_cluster_test.sh SOURCE_DIR
set -euo pipefail
source_dir="$1"
start_s="$(date +%s.%N)"

tmp="$(mktemp -d /tmp/hexsim_slurm.XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
chmod 0755 "$tmp"  # munged runs as the munge user and must pass through it
mkdir "$tmp/work"

# timeout ends a hung run before ctest's TIMEOUT does, so that the cluster is stopped.
set +e
timeout 240 "$source_dir/tools/slurm_cluster" run "$tmp/cluster" -- \
  "$source_dir/test/cluster/array_test.sh" "$tmp/work"
rc=$?
set -e

# The daemons array_test.sh saw running (copied from the cluster's pid files) are gone,
# and so is every job step of this cluster.
left=0
for pidfile in "$tmp"/work/pids/*.pid; do
  pid="$(cat "$pidfile")"
  if [ -r "/proc/$pid/cmdline" ] && tr '\0' ' ' <"/proc/$pid/cmdline" | grep -qF "$tmp/cluster/"; then
    echo "FAIL: $(basename "$pidfile" .pid) (pid $pid) still runs after stop"
    left=1
  fi
done
[ "$(find "$tmp/work/pids" -name '*.pid' | wc -l)" -eq 3 ] ||
  { echo "FAIL: expected pid files of munged, slurmctld and slurmd"; left=1; }
for pid in $(pgrep -x slurmstepd || true); do
  if tr '\0' '\n' 2>/dev/null <"/proc/$pid/environ" | grep -qxF "SLURM_CONF=$tmp/cluster/slurm.conf"; then
    echo "FAIL: slurmstepd (pid $pid) of the cluster still runs after stop"
    left=1
  fi
done

printf 'slurm_cluster_test: wall time %.1f s\n' "$(echo "$(date +%s.%N) - $start_s" | bc)"
if [ "$rc" -ne 0 ] || [ "$left" -ne 0 ]; then
  echo "slurm_cluster_test: FAIL (array_test.sh exit $rc)"
  exit 1
fi
echo "slurm_cluster_test: PASS"
