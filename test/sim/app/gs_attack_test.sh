#!/usr/bin/env bash
# The Ground Station link under attack during a flight: `hexsim run --realtime` flies the
# regression hover (signed link, its capture written beside) while gs_attacker connects
# every 50 ms with a replayed captured packet, an unsigned pose 3 m off or that pose
# signed with a wrong key, and floods 10k unsigned packets per second. The flight must
# pass its expect bounds and stay within its golden band, and hexfsw must count every
# kind of attack by reason (metrics.json counts, rate-limited events.log lines).
# Usage: gs_attack_test.sh BIN_DIR SOURCE_DIR OUT_DIR
set -euo pipefail
bin=$1 src=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
run=$out/run
scenario=$src/scenarios/regression/hover.yaml
"$bin/hexsim" run "$scenario" --out "$run" --quiet --realtime --gs-capture "$out/capture.bin" &
sim=$!
"$bin/gs_attacker" --run-dir "$run" --capture "$out/capture.bin" --period-ms 50 \
  --flood-per-s 10000 > "$out/attacker.txt" &
attacker=$!
status=0
wait "$sim" || status=$?
wait "$attacker" || { echo "FAIL: the attacker did not run"; exit 1; }
cat "$out/attacker.txt"
if [ "$status" -ne 0 ]; then
  echo "FAIL: hexsim run exited $status under attack"
  exit 1
fi
python3 - "$run" "${scenario%.yaml}.golden.json" "$out/attacker.txt" <<'PY'
import json, sys
run, golden_path, attacker_path = sys.argv[1:4]
m = json.load(open(run + "/metrics.json"))
golden = json.load(open(golden_path))
attacker = dict(kv.split("=") for kv in open(attacker_path).read().split())
failures = []

def lookup(node, dotted):
    for part in dotted.split("."):
        node = node[part]
    return node

# Tracking and estimation within the golden band, as `hexsim test` checks it.
tol = golden["tolerance"]
for key, g in golden["metrics"].items():
    now = lookup(m, key)
    band = tol["abs"] + tol["rel"] * abs(g)
    if not abs(now - g) <= band:
        failures.append(f"{key} = {now:.5f}, golden {g:.5f} +- {band:.5f}")

# Every attack was made and counted by its reason.
c = m["counts"]
sent = {k: int(float(v)) for k, v in attacker.items() if k != "attack_s"}
for what in ("connections", "replays", "unsigned", "wrong_key"):
    if sent[what] < 5:
        failures.append(f"the attacker made only {sent[what]} {what}")
if sent["flood_packets"] < 1000:
    failures.append(f"the flood sent only {sent['flood_packets']} packets")
for reason in ("unsigned", "bad_mac", "replayed"):
    if c.get("fsw_gs_" + reason, 0) < 1:
        failures.append(f"hexfsw counted no {reason} packet")
turned_away = c.get("fsw_gs_newcomers_dropped", 0) + c.get("fsw_gs_connections_refused", 0)
if turned_away < sent["connections"] / 2:
    failures.append(f"only {turned_away} of {sent['connections']} attack connections turned away")
if c.get("fsw_gs_peer_replacements", 0) != 1:
    failures.append(f"the Ground Station was replaced: peer_replacements = {c.get('fsw_gs_peer_replacements')}")
# The events.log lines are rate limited: at most one per report period (1 s of the
# hover's 30 s of sim time).
reports = [l for l in open(run + "/events.log") if "rejected since the last report" in l]
if not reports or len(reports) > 31:
    failures.append(f"{len(reports)} rejected-packet lines in events.log")
print("hexfsw counted: " + " ".join(f"{k}={int(c.get(k, 0))}" for k in (
    "fsw_gs_unsigned", "fsw_gs_bad_mac", "fsw_gs_replayed", "fsw_gs_stale", "fsw_gs_rate_limited",
    "fsw_gs_newcomers_dropped", "fsw_gs_connections_refused", "fsw_gs_peer_replacements",
    "camera_fused")) + f" events_lines={len(reports)}")
print("tracking n/e/d std: %.4f %.4f %.4f" % tuple(lookup(m, f"tracking.{a}.std") for a in "ned"))
if failures:
    print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("PASS")
PY
