#!/usr/bin/env bash
# The ROS 2 nodes' speed (benches/README.md, "ROS 2 nodes"), inside a network namespace with
# only the loopback (nothing leaves the machine):
#
#   bash benches/ros2_nodes.sh [REPEATS]          # default 5; needs `unshare -rn` (root)
#   bash benches/ros2_nodes.sh REPEATS SCENARIO NODE_CONFIG   # another scenario and node, e.g.
#     studies/ros2/rpp-circle.toml studies/ros2/rpp-node.toml (a tracker in the node)
#
# For each repeat, in one run: `fractrack run` of a 5 s closed-loop scenario (5 001 control
# periods) in process, then the same scenario as `fractrack sim-node --lockstep` with
# `fractrack node` (two processes), the wall time of each; and the node's own latency, /odom
# taken → /cmd_vel written, which it reports on exit. Prints each repeat and the medians and
# ranges. The binary is target/release/fractrack (or $FRACTRACK).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${FRACTRACK:-${CARGO_TARGET_DIR:-$here/target}/release/fractrack}"
repeats="${1:-5}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat > "$work/sc.toml" <<'TOML'
[trajectory]
kind = "circle"
[controller]
kind = "fuzzy-fopidf"
[limits]
profile = "pioneer-3dx"
[simulation]
dt = 0.001
duration = 5.0
TOML
cat > "$work/node.toml" <<'TOML'
control_period = 0.001
[controller]
kind = "fuzzy-fopidf"
[limits]
profile = "pioneer-3dx"
TOML
sc="$work/sc.toml"; node="$work/node.toml"
if [ $# -ge 3 ]; then sc="$(realpath "$2")"; node="$(realpath "$3")"; fi
unshare -rn sh -c 'ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec "$0" "$@"' \
  bash -c '
exe=$1; work=$2; repeats=$3; sc=$4; node=$5
now() { date +%s.%N; }
for i in $(seq 1 "$repeats"); do
  rm -rf "$work/a" "$work/b"
  t0=$(now); "$exe" run "$sc" --out "$work/a" --no-figures > /dev/null; t1=$(now)
  "$exe" node "$node" 2> "$work/node.err" & np=$!
  t2=$(now); "$exe" sim-node "$sc" --out "$work/b" --lockstep --no-figures > /dev/null 2>&1; t3=$(now)
  kill -INT $np; wait $np
  diff -r "$work/a" "$work/b" > /dev/null && same=identical || same=DIFFERENT
  lat=$(grep -o "median [0-9.]* µs (10–90 %: [0-9.–]* µs)" "$work/node.err" || echo "n/a")
  echo "repeat $i: in-process $(awk "BEGIN{print $t1-$t0}") s, lockstep $(awk "BEGIN{print $t3-$t2}") s ($same); node latency $lat"
done' bash "$exe" "$work" "$repeats" "$sc" "$node" | tee "$work/out.txt"
python3 - "$work/out.txt" <<'PY'
import re, statistics, sys
rows = [l for l in open(sys.argv[1]) if l.startswith("repeat")]
a = [float(re.search(r"in-process ([0-9.]+)", l).group(1)) for l in rows]
b = [float(re.search(r"lockstep ([0-9.]+)", l).group(1)) for l in rows]
lat = [float(m.group(1)) for l in rows if (m := re.search(r"median ([0-9.]+) µs", l))]
r = [y / x for x, y in zip(a, b)]
print(f"in-process: median {statistics.median(a):.3f} s (range {min(a):.3f}–{max(a):.3f})")
print(f"lockstep:   median {statistics.median(b):.3f} s (range {min(b):.3f}–{max(b):.3f})")
print(f"ratio lockstep / in-process: median {statistics.median(r):.1f} (range {min(r):.1f}–{max(r):.1f})")
if lat:
    print(f"node latency median of medians {statistics.median(lat):.1f} µs (range {min(lat):.1f}–{max(lat):.1f})")
PY
