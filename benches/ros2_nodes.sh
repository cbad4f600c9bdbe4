#!/usr/bin/env bash
# The ROS 2 nodes' speed (benches/README.md, "ROS 2 nodes"), inside a network namespace with
# only the loopback (nothing leaves the machine):
#
#   bash benches/ros2_nodes.sh [REPEATS]          # default 5; needs `unshare -rn` (root)
#   bash benches/ros2_nodes.sh REPEATS SCENARIO NODE_CONFIG   # another scenario and node, e.g.
#     studies/ros2/rpp-circle.toml studies/ros2/rpp-node.toml (a tracker in the node)
#   FRACTRACK_BEFORE=/path/to/old/fractrack bash benches/ros2_nodes.sh 5   # and a baseline
#
# For each repeat, in one run: `fractrack run` of a 5 s closed-loop scenario (5 001 control
# periods; or SCENARIO with NODE_CONFIG) in process, then the same scenario as `fractrack sim-node --lockstep` with
# `fractrack node` (two processes), the wall time of each; the node's own latency, /odom
# taken → /cmd_vel written, which it reports on exit; and the floor, a UDP round trip between
# two processes over 127.0.0.1 (tools/udp_rtt.rs, compiled with `rustc -O`, 5 001 round trips
# of 200 bytes). With FRACTRACK_BEFORE, the lockstep pair of that binary runs too, in the
# same repeat. Prints each repeat and the medians and ranges. The binary is
# target/release/fractrack (or $FRACTRACK).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${FRACTRACK:-${CARGO_TARGET_DIR:-$here/target}/release/fractrack}"
before="${FRACTRACK_BEFORE:-}"
repeats="${1:-5}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rustc -O "$here/tools/udp_rtt.rs" -o "$work/udp_rtt"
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
sc="$work/sc.toml"; node="$work/node.toml"; periods=5001
if [ $# -ge 3 ]; then sc="$(realpath "$2")"; node="$(realpath "$3")"; periods=""; fi
unshare -rn sh -c 'ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec "$0" "$@"' \
  bash -c '
exe=$1; work=$2; repeats=$3; before=$4; sc=$5; node=$6
now() { date +%s.%N; }
# lockstep BINARY OUT: the two nodes of BINARY; prints "SECONDS SAME LATENCY"
lockstep() {
  rm -rf "$2"
  "$1" node "$node" 2> "$work/node.err" & np=$!
  t2=$(now); "$1" sim-node "$sc" --out "$2" --lockstep --no-figures > /dev/null 2> "$work/sim.err"; t3=$(now)
  kill -INT $np; wait $np
  diff -r "$work/a" "$2" > /dev/null && same=identical || same=DIFFERENT
  lat=$(grep -o "median [0-9.]* µs (10–90 %: [0-9.–]* µs)" "$work/node.err" || echo "n/a")
  # the sim-node split (binaries that print it): start-up, then the other periods
  split=$(grep -o "first command [0-9.]* s after.*periods in [0-9.]* s" "$work/sim.err" | sed -E "s/first command ([0-9.]*) s after.*periods in ([0-9.]*) s/start-up \1 s, periods \2 s/" || true)
  echo "$(awk "BEGIN{print $t3-$t2}") s ($same); node latency $lat${split:+; $split}"
}
for i in $(seq 1 "$repeats"); do
  rm -rf "$work/a"
  t0=$(now); "$exe" run "$sc" --out "$work/a" --no-figures > /dev/null; t1=$(now)
  line="repeat $i: in-process $(awk "BEGIN{print $t1-$t0}") s, lockstep $(lockstep "$exe" "$work/b")"
  if [ -n "$before" ]; then line="$line; before: lockstep $(lockstep "$before" "$work/c")"; fi
  "$work/udp_rtt" echo 127.0.0.1:47000 & ep=$!
  sleep 0.1
  line="$line; $("$work/udp_rtt" ping 127.0.0.1:47000 5001 200)"
  wait $ep
  echo "$line"
done' bash "$exe" "$work" "$repeats" "$before" "$sc" "$node" | tee "$work/out.txt"
python3 - "$work/out.txt" "$periods" <<'PY'
import re, statistics, sys
rows = [l for l in open(sys.argv[1]) if l.startswith("repeat")]
def col(pattern):
    return [float(m.group(1)) for l in rows if (m := re.search(pattern, l))]
def show(name, xs, unit, fmt=".3f"):
    if xs:
        print(f"{name}: median {statistics.median(xs):{fmt}} {unit} (range {min(xs):{fmt}}–{max(xs):{fmt}})")
a = col(r"in-process ([0-9.]+)")
b = col(r"lockstep ([0-9.]+) s \(")
show("in-process", a, "s")
show("lockstep  ", b, "s")
show("ratio lockstep / in-process", [y / x for x, y in zip(a, b)], "×", ".1f")
periods = int(sys.argv[2]) if sys.argv[2:] and sys.argv[2] else None
if periods:
    show("lockstep per control period", [y / periods * 1e6 for y in b], "µs", ".0f")
show("lockstep start-up (participant → first command)", col(r"lockstep [0-9.]+ s \([a-zA-Z]+\);[^;]*; start-up ([0-9.]+) s"), "s")
show("lockstep periods after the first", col(r"lockstep [0-9.]+ s \([a-zA-Z]+\);[^;]*; start-up [0-9.]+ s, periods ([0-9.]+) s"), "s")
show("node latency median of medians", col(r"lockstep [0-9.]+ s \([a-zA-Z]+\); node latency median ([0-9.]+) µs"), "µs", ".1f")
c = col(r"before: lockstep ([0-9.]+)")
if c:
    show("before: lockstep", c, "s")
    show("before: ratio lockstep / in-process", [y / x for x, y in zip(a, c)], "×", ".1f")
    if periods:
        show("before: lockstep per control period", [y / periods * 1e6 for y in c], "µs", ".0f")
    show("before: node latency median of medians", col(r"before: lockstep [0-9.]+ s \([a-zA-Z]+\); node latency median ([0-9.]+) µs"), "µs", ".1f")
    show("speed-up before / after", [y / x for x, y in zip(b, c)], "×", ".1f")
show("UDP round trip (floor)", col(r"udp rtt: median ([0-9.]+)"), "µs", ".1f")
PY
