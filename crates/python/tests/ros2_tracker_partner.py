"""The partner of ``test_ros2_node.py``'s tracker tests, run inside the network namespace
that test creates. Two checks, chosen by the first argument:

``follow``: starts ``fractrack node CONFIG`` (a ``[tracker]`` configuration, e.g.
``studies/ros2/rpp-node.toml``) and is its robot through Cyclone DDS, on simulated time as
a ROS 2 system with ``use_sim_time`` is: a Nav2-style path on ``/plan`` (transient local),
``/clock``, and ``/odom`` every tracker period from a unicycle integrated here in closed form
on the node's commands. Then it steps the same tracker in process
(``fractrack.trackers.Tracker``: what the node does around it, the limits at the period) on
the same measured states and checks every ``/cmd_vel`` against it.

``fault``: a CONFIG whose tracker faults on its first step; checks that the node answers the
``/odom`` with a zero command and reports the fault on ``/diagnostics``
(``diagnostic_msgs/msg/DiagnosticArray``, level ERROR, stamped as the command, its time and
words as an in-process run says them), and keeps running.

Both end the node with SIGINT and check exit status 0.

    python ros2_tracker_partner.py follow|fault FRACTRACK_EXE CONFIG KIND LIMITS_JSON

LIMITS_JSON: ``{"tracker": the [limits] keys the node has, "v_max": m/s, "omega_max":
rad/s}``, the bounds every command must keep.

Prints one line per check and exits 0 when all hold."""

import json
import math
import signal
import subprocess
import sys
import time

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from ros2_types import (Clock, DiagnosticArray, Header, Odometry, Path, Point, Pose,
                        PoseStamped, PoseWithCovariance, Quaternion, Twist, TwistStamped,
                        TwistWithCovariance, Vector3, nanoseconds, stamp_ns)

PERIOD_NS = 50_000_000  # the trackers' 20 Hz, as the configurations say
PERIODS = 80            # 4 s of closed loop


def yaw_of(q):
    """The heading of a quaternion, as the node computes it (its `plan::yaw_of`)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def unwrap_near(yaw, previous):
    """`yaw` moved by whole turns to be nearest to `previous`, as the node unwraps the
    headings of successive /odom messages (its `plan::unwrap_near`; `libm::round` rounds half
    away from zero)."""
    d = yaw - previous
    r = d / math.tau
    return previous + (d - math.tau * math.copysign(math.floor(abs(r) + 0.5), r))


def quaternion(phi):
    return Quaternion(x=0.0, y=0.0, z=math.sin(phi / 2), w=math.cos(phi / 2))


def s_path():
    """A gentle S, 3 m along x, a pose every 0.05 m of x, headings along the tangent."""
    xs = [0.05 * i for i in range(61)]
    ys = [0.4 * math.sin(x * math.pi / 3) for x in xs]
    phis = [math.atan(0.4 * math.pi / 3 * math.cos(x * math.pi / 3)) for x in xs]
    return xs, ys, phis


class Robot:
    """Cyclone DDS's side: /plan, /clock and /odom out; /cmd_vel and /diagnostics in."""

    def __init__(self):
        self.dp = DomainParticipant(0)
        reliable = Policy.Reliability.Reliable(duration(milliseconds=100))
        latched = Qos(reliable, Policy.Durability.TransientLocal, Policy.History.KeepLast(1))
        default = Qos(reliable, Policy.Durability.Volatile, Policy.History.KeepLast(10))
        self.plan_w = DataWriter(self.dp, Topic(self.dp, "rt/plan", Path, qos=latched),
                                 qos=latched)
        self.clock_w = DataWriter(self.dp, Topic(self.dp, "rt/clock", Clock, qos=default),
                                  qos=default)
        self.odom_w = DataWriter(self.dp, Topic(self.dp, "rt/odom", Odometry, qos=default),
                                 qos=default)
        self.cmd_r = DataReader(self.dp, Topic(self.dp, "rt/cmd_vel", TwistStamped, qos=default),
                                qos=default)
        self.diag_r = DataReader(self.dp, Topic(self.dp, "rt/diagnostics", DiagnosticArray,
                                                qos=default), qos=default)
        self.odom = Odometry(
            header=Header(stamp=stamp_ns(0), frame_id="odom"), child_frame_id="base_link",
            pose=PoseWithCovariance(pose=Pose(position=Point(x=0.0, y=0.0, z=0.0),
                                              orientation=quaternion(0.0)),
                                    covariance=[0.0] * 36),
            twist=TwistWithCovariance(twist=Twist(linear=Vector3(x=0.0, y=0.0, z=0.0),
                                                  angular=Vector3(x=0.0, y=0.0, z=0.0)),
                                      covariance=[0.0] * 36))
        self.diagnostics = []

    def plan(self, xs, ys, phis):
        poses = [PoseStamped(header=Header(stamp=stamp_ns(0), frame_id="odom"),
                             pose=Pose(position=Point(x=x, y=y, z=0.0),
                                       orientation=quaternion(phi)))
                 for x, y, phi in zip(xs, ys, phis)]
        msg = Path(header=Header(stamp=stamp_ns(0), frame_id="odom"), poses=poses)
        self.plan_w.write(msg)
        return [yaw_of(p.pose.orientation) for p in poses]

    def warm_up(self, seconds):
        """/clock only (no /odom yet: the node steps nothing) while discovery completes and
        the latched plan arrives."""
        end = time.time() + seconds
        while time.time() < end:
            self.clock_w.write(Clock(clock=stamp_ns(0)))
            time.sleep(0.05)
        self.cmd_r.take(1000)

    def period(self, ns, x, y, phi, v, w, wait=10.0):
        """Publishes /clock and /odom stamped `ns`; the /cmd_vel stamped so (sent again every
        50 ms until it comes, as fractrack's robot does), or None after `wait` s."""
        q = quaternion(phi)
        self.odom.header.stamp = stamp_ns(ns)
        self.odom.pose.pose.position = Point(x=x, y=y, z=0.0)
        self.odom.pose.pose.orientation = q
        self.odom.twist.twist.linear = Vector3(x=v, y=0.0, z=0.0)
        self.odom.twist.twist.angular = Vector3(x=0.0, y=0.0, z=w)
        end = time.time() + wait
        while time.time() < end:
            self.clock_w.write(Clock(clock=stamp_ns(ns)))
            self.odom_w.write(self.odom)
            stop = time.time() + 0.05
            while time.time() < stop:
                time.sleep(0.002)
                self.diagnostics += [d for d in self.diag_r.take(100)
                                     if isinstance(d, DiagnosticArray)]
                for c in self.cmd_r.take(100):
                    if isinstance(c, TwistStamped) and nanoseconds(c.header.stamp) == ns:
                        return c.twist.linear.x, c.twist.angular.z, yaw_of(q)
        return None


def unicycle(x, y, phi, v, w, dt):
    """The unicycle's exact motion over `dt` at constant (v, ω)."""
    if abs(w) < 1e-12:
        return x + v * dt * math.cos(phi), y + v * dt * math.sin(phi), phi
    p1 = phi + w * dt
    return x + v / w * (math.sin(p1) - math.sin(phi)), y - v / w * (math.cos(p1) - math.cos(phi)), p1


def follow(robot, kind, limits, bounds, check):
    xs, ys, phis = s_path()
    node_phis = robot.plan(xs, ys, phis)
    robot.warm_up(3.0)
    x, y, phi, v, w = 0.0, -0.15, 0.3, 0.0, 0.0
    seen = []
    for k in range(PERIODS):
        ns = k * PERIOD_NS
        got = robot.period(ns, x, y, phi, v, w)
        if got is None:
            check(False, f"a /cmd_vel stamped {ns} ns within 10 s")
            return
        cv, cw, node_phi = got
        seen.append((ns, x, y, node_phi, v, w, cv, cw))
        x, y, phi = unicycle(x, y, phi, cv, cw, PERIOD_NS * 1e-9)
        v, w = cv, cw
    # the node sends zero until both the plan and the /odom are in (its tracker then starts
    # from rest): the commands to compare are those from its first non-zero one on
    first = next((i for i, s in enumerate(seen) if (s[6], s[7]) != (0.0, 0.0)), None)
    check(first is not None and first <= 5,
          f"the node commands from period {first} on (the plan arrived before the /odom)")
    if first is None:
        return
    from fractrack import trackers

    tr = trackers.Tracker(kind, period=PERIOD_NS * 1e-9, limits=limits)
    tr.path(xs, ys, node_phis)
    worst, same = 0.0, 0
    heading = None
    for i, (ns, x, y, yaw, v, w, cv, cw) in enumerate(seen):
        # the node's heading: the first /odom's yaw, then each unwrapped against the last
        heading = yaw if heading is None else unwrap_near(yaw, heading)
        if i < first:
            continue
        u = tr.command(ns * 1e-9, (x, y, heading), (v, w))
        worst = max(worst, abs(u[0] - cv), abs(u[1] - cw))
        same += (u[0], u[1]) == (cv, cw)
    n = len(seen) - first
    moved = math.hypot(x - seen[0][1], y - seen[0][2])
    check(moved > 0.5, f"the robot moved {moved:.2f} m along the path in {PERIODS} periods")
    v_max, omega_max = bounds
    check(all(abs(s[6]) <= v_max and abs(s[7]) <= omega_max for s in seen),
          f"every command within the diff_drive file's |v| <= {v_max} m/s, "
          f"|omega| <= {omega_max} rad/s")
    # the node's numbers are the package's to the last bit but for the quaternion's yaw,
    # which both sides compute with their own atan2 (at most an ulp apart); RPP's command is
    # Lipschitz in the heading, so 1e-12 is a million ulps of margin
    check(worst <= 1e-12, f"{n} commands equal the package's {kind} tracker stepped on the "
          f"same states (worst {worst:.1e}, {same} of {n} bit for bit)")


def fault(robot, check):
    xs, ys, phis = s_path()
    robot.plan(xs, ys, phis)
    robot.warm_up(3.0)
    got = None
    for k in range(5):
        ns = k * PERIOD_NS
        got = robot.period(ns, 0.0, 0.0, 0.0, 0.0, 0.0)
        if got is None or (got[0], got[1]) != (0.0, 0.0):
            break
    check(got is not None and (got[0], got[1]) == (0.0, 0.0), f"zero commands ({got})")
    time.sleep(0.2)
    robot.diagnostics += [d for d in robot.diag_r.take(100) if isinstance(d, DiagnosticArray)]
    reports = [d for d in robot.diagnostics if d.status and d.status[0].level == 2]
    check(len(reports) >= 1, f"{len(reports)} fault reports on /diagnostics")
    if not reports:
        return
    r = reports[-1]
    s = r.status[0]
    values = {kv.key: kv.value for kv in s.values}
    t = nanoseconds(r.header.stamp) * 1e-9
    check(s.name.startswith("fractrack node: ") and s.name.endswith(" tracker"),
          f"the status is the node's ({s.name!r})")
    check(s.message.startswith("the tracker failed at t = ") and float(values.get("t")) == t,
          f"the report says the time of the /odom it answers ({s.message!r}, t = {values.get('t')})")
    check(values.get("fault") in ("solver", "non-finite"), f"and the fault's kind ({values})")


def main():
    mode, exe, config, kind, limits = sys.argv[1:6]
    limits = json.loads(limits)
    node = subprocess.Popen([exe, "node", config], stderr=subprocess.PIPE, text=True)
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if not ok:
            failures.append(what)

    try:
        robot = Robot()
        if mode == "follow":
            follow(robot, kind, limits["tracker"], (limits["v_max"], limits["omega_max"]), check)
        else:
            fault(robot, check)
    finally:
        node.send_signal(signal.SIGINT)
        try:
            _, err = node.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            node.kill()
            _, err = node.communicate()
    check(node.returncode == 0, f"SIGINT ends the node with exit status 0 ({node.returncode})")
    if mode == "fault":
        check("the tracker failed at t = " in err and "/diagnostics" in err,
              "the node says the fault on stderr")
    if failures:
        sys.stderr.write(err)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
