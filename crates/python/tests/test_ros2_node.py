"""``fractrack node`` talks to Cyclone DDS (through its Python binding) as to any ROS 2 node:
the ROS 2 topic and type names, CDR, QoS (transient local for /plan). Run inside a network
namespace with only the loopback (``unshare -rn``), so nothing is sent off this machine.

The Lyapunov law against its closed form (``ros2_partner.py``); a tracker configuration
(``studies/ros2/rpp-node.toml``) in closed loop with a robot on simulated time against the
package's own tracker, and a tracker's fault reported on ``/diagnostics``
(``ros2_tracker_partner.py``)."""

import json
import os
import pathlib
import re
import subprocess
import sys

import pytest

NETNS = ("ip link set lo up && ip link set lo multicast on && "
         "ip route add 224.0.0.0/4 dev lo && exec \"$0\" \"$@\"")


def fractrack_exe(root):
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
    for kind in ("release", "debug"):
        exe = target / kind / "fractrack"
        if exe.exists():
            return exe
    return None


def netns_ok():
    try:
        return subprocess.run(["unshare", "-rn", "sh", "-c", NETNS, "true"],
                              capture_output=True, timeout=30).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


def partner_env(root):
    """The fractrack binary and the environment of a partner, or a skip saying why."""
    pytest.importorskip("cyclonedds")
    exe = fractrack_exe(root)
    if exe is None:
        pytest.skip("no fractrack binary built")
    if not netns_ok():
        pytest.skip("`unshare -rn` is not permitted here: the node test needs a network "
                    "namespace of its own (nothing may be sent to a multicast group on a real "
                    "interface)")
    here = pathlib.Path(__file__).parent
    env = dict(os.environ)
    # Cyclone DDS on the loopback, unicast discovery of the localhost peers (docs/interop.md)
    env["CYCLONEDDS_URI"] = (
        "<CycloneDDS><Domain Id=\"any\"><General><Interfaces>"
        "<NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
        "<AllowMulticast>false</AllowMulticast></General>"
        "<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers>"
        "<Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>")
    env["PYTHONPATH"] = str(here) + os.pathsep + env.get("PYTHONPATH", "")
    return exe, here, env


def in_netns(env, *argv):
    r = subprocess.run(["unshare", "-rn", "sh", "-c", NETNS, sys.executable, *map(str, argv)],
                       capture_output=True, text=True, timeout=180, env=env)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr


def test_node_answers_cyclone_dds(tmp_path, root):
    exe, here, env = partner_env(root)
    in_netns(env, here / "ros2_partner.py", exe, tmp_path)


def diff_drive_bounds(path):
    """`linear.x.max_velocity` and `angular.z.max_velocity` of a diff_drive_controller file
    nested as studies/ros2/pioneer-3dx.diff_drive.yaml is."""
    text = path.read_text()
    found = re.findall(r"max_velocity:\s*([0-9.eE+-]+)", text)
    assert len(found) == 2, found
    return float(found[0]), float(found[1])


def test_a_tracker_config_follows_a_plan_from_cyclone_dds(root):
    """`fractrack node studies/ros2/rpp-node.toml` (RPP, Pioneer 3-DX limits from its
    diff_drive file) drives a unicycle integrated on Cyclone DDS's side on simulated time;
    every command equals `fractrack.trackers.Tracker` stepped on the same states."""
    pytest.importorskip("fractrack")
    exe, here, env = partner_env(root)
    config = root / "studies" / "ros2" / "rpp-node.toml"
    assert 'kind = "rpp"' in config.read_text()
    v_max, omega_max = diff_drive_bounds(root / "studies" / "ros2" / "pioneer-3dx.diff_drive.yaml")
    # the diff_drive file holds the profile's figures (a Rust test checks it bit for bit)
    limits = {"tracker": {"profile": "pioneer-3dx"}, "v_max": v_max, "omega_max": omega_max}
    in_netns(env, here / "ros2_tracker_partner.py", "follow", exe, config, "rpp",
             json.dumps(limits))


def test_a_tracker_fault_is_reported_on_diagnostics(tmp_path, root):
    """MPPI whose goal critic's cost overflows on its first step: the node answers with zero
    and a DiagnosticArray on /diagnostics that Cyclone DDS reads."""
    exe, here, env = partner_env(root)
    config = tmp_path / "fault-node.toml"
    config.write_text("[tracker]\nkind = \"mppi\"\nperiod = 0.05\nbatch_size = 32\n"
                      "time_steps = 10\n[tracker.GoalCritic]\ncost_weight = 1e200\n"
                      "cost_power = 2\nthreshold_to_consider = 1e6\n")
    in_netns(env, here / "ros2_tracker_partner.py", "fault", exe, config, "mppi",
             json.dumps({"tracker": {}, "v_max": 0.0, "omega_max": 0.0}))
