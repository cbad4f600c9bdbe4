#!/usr/bin/env python3
"""Screenshots of a fractrack run.mcap in Rerun's web viewer, taken by headless Chromium.

A documented manual tool (docs/interop.md §6), not run in CI. What it installs and needs:

- `rerun-sdk==0.41.0` (the Rerun Viewer, its MCAP importer and its web viewer, one wheel),
  `websocket-client` (to drive Chromium over its DevTools protocol) and `pillow` (to scale
  the pictures), in a venv of your own:

      python3 -m venv VENV
      VENV/bin/pip install rerun-sdk==0.41.0 websocket-client==1.9.2 pillow==13.0.0

- Chromium (`/usr/bin/chromium`, Debian's package), which renders the viewer's WebGL 2 with
  SwiftShader, its CPU rasteriser (`--use-angle=swiftshader --enable-unsafe-swiftshader`);
- `unshare` (util-linux) and `ip` (iproute2): the whole run — the viewer's gRPC server, its
  web server and Chromium — happens inside a new network namespace that has only a loopback
  interface, so nothing can leave the machine (the web viewer page asks for web fonts, a
  list of examples and usage analytics from the internet; in the namespace these requests
  fail at once, and the viewer works without them).

Run (as root, or where unprivileged user namespaces are allowed):

    fractrack run scenarios/paper/circle-fuzzy-fopidf.toml --out circle --format mcap
    VENV/bin/python tools/rerun_screenshots.py circle/run.mcap --out docs/img

For each picture it serves the file (`rr.log_file_from_path`: the same importer as
`rerun run.mcap`) with a blueprint (the layout, the views and what each view draws; the data
are the file's, nothing is added), opens the web viewer in Chromium, waits `--wait` seconds
of wall time for the viewer to load and draw everything (software rendering is slow), saves
the page as PNG, scales it to `--width` pixels and writes `OUT/<prefix>-<name>.png` (the
pictures of docs/interop.md §6: `--time 3`, the defaults otherwise; about 3 minutes). The
viewer's console messages of level warning and error are printed, so that anything Rerun
says about the file is seen.
"""

from __future__ import annotations

import argparse
import base64
import io
import json
import os
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request
from pathlib import Path

GRPC_PORT = 9876
WEB_PORT = 9090
DEVTOOLS_PORT = 9222
WINDOW = (1600, 1000)
ISOLATED = "FRACTRACK_RERUN_NETNS"


def isolate() -> None:
    """Re-run this script in a new user and network namespace with only `lo`, brought up."""
    if os.environ.get(ISOLATED) == "1":
        return
    env = dict(os.environ, **{ISOLATED: "1"})
    script = 'ip link set lo up && exec "$0" "$@"'
    cmd = ["unshare", "--user", "--map-root-user", "--net", "sh", "-c", script, sys.executable, *sys.argv]
    sys.exit(subprocess.call(cmd, env=env))


def blueprints(rr, rrb) -> dict:
    """The pictures: name → blueprint (None: Rerun's own layout, what `rerun run.mcap` shows).

    `3d` is for a run of the full robot (docs/interop.md §1.2), `tracker` for a tracker run on
    the lagged unicycle (§1.6).
    """

    def spatial(contents: list[str], eye: rrb.archetypes.EyeControls3D) -> rrb.Spatial3DView:
        # Rerun converts /tf to Transform3D and /reference to InstancePoses3D, which have no
        # geometry of their own: the view draws the transform's axes and a point at the pose.
        overrides = {"/tf": rr.TransformAxes3D(axis_length=0.3, show_frame=True)}
        if "/reference/**" in contents:
            overrides["/reference"] = rr.Points3D(
                positions=[[0.0, 0.0, 0.0]], radii=0.03, labels=["/reference"], show_labels=True
            )
        return rrb.Spatial3DView(
            origin="/",
            contents=contents,
            name="3D: " + ", ".join(c.removesuffix("/**") for c in contents),
            overrides=overrides,
            eye_controls=eye,
            # the view's fixed frame, as RViz's: without it the view's root is the entity tree's
            # and the named frames of /tf hang in it unconnected (the axes drawn at /tf itself)
            spatial_information=rrb.archetypes.SpatialInformation(target_frame="odom"),
            line_grid=rrb.LineGrid3D(visible=True, spacing=0.5),
        )

    paused = rrb.TimePanel(timeline="message_log_time", play_state="paused")
    return {
        "default": None,
        "3d": rrb.Blueprint(
            rrb.Horizontal(
                spatial(
                    ["/tf/**", "/reference/**"],
                    rrb.EyeControls3D(position=[0.0, -0.9, 3.4], look_target=[0.0, -0.1, 0.0], eye_up=[0.0, 1.0, 0.0]),
                ),
                rrb.Vertical(
                    rrb.DataframeView(origin="/odom", name="/odom (nav_msgs/msg/Odometry, by reflection)"),
                    rrb.TimeSeriesView(origin="/joint_states/effort", name="/joint_states effort (N·m)"),
                    rrb.TimeSeriesView(origin="/fractrack/signals", name="/fractrack/signals"),
                ),
                column_shares=[1, 1],
            ),
            paused,
            collapse_panels=True,
        ),
        "tracker": rrb.Blueprint(
            rrb.Horizontal(
                spatial(
                    ["/tf/**"],
                    rrb.EyeControls3D(position=[4.9, -2.5, 9.0], look_target=[4.9, 1.5, 0.0], eye_up=[0.0, 1.0, 0.0]),
                ),
                rrb.Vertical(
                    rrb.DataframeView(origin="/plan", name="/plan (nav_msgs/msg/Path, by reflection)"),
                    rrb.DataframeView(origin="/cmd_vel", name="/cmd_vel (geometry_msgs/msg/TwistStamped, by reflection)"),
                    rrb.TimeSeriesView(origin="/fractrack/signals", name="/fractrack/signals (t, yaw, cte)"),
                ),
                column_shares=[1, 1],
            ),
            paused,
            collapse_panels=True,
        ),
    }


class Chromium:
    """Headless Chromium driven over the DevTools protocol (one page)."""

    def __init__(self, profile: Path) -> None:
        import websocket

        flags = [
            "--headless=new",
            "--no-sandbox",  # root in the namespace
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            f"--remote-debugging-port={DEVTOOLS_PORT}",
            "--remote-debugging-address=127.0.0.1",
            f"--window-size={WINDOW[0]},{WINDOW[1]}",
            f"--user-data-dir={profile}",
            "--no-first-run",
            "about:blank",
        ]
        self.process = subprocess.Popen(["/usr/bin/chromium", *flags], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        page = None
        for _ in range(150):
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{DEVTOOLS_PORT}/json") as r:
                    page = next(t for t in json.load(r) if t["type"] == "page")
                break
            except (OSError, StopIteration):
                time.sleep(0.2)
        if page is None:
            self.process.kill()
            raise SystemExit("Chromium's DevTools endpoint did not come up")
        self.ws = websocket.create_connection(page["webSocketDebuggerUrl"], suppress_origin=True)
        self.next_id = 0
        self.events: list[dict] = []
        for domain in ("Runtime", "Log", "Page"):
            self.call(f"{domain}.enable")
        self.call("Emulation.setDeviceMetricsOverride", width=WINDOW[0], height=WINDOW[1], deviceScaleFactor=1, mobile=False)

    def call(self, method: str, **params) -> dict:
        self.next_id += 1
        self.ws.settimeout(120)
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv())
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise SystemExit(f"DevTools {method}: {message['error']}")
                return message.get("result", {})
            self.events.append(message)

    def idle(self, seconds: float) -> None:
        """Wait, collecting the page's events."""
        import websocket

        end = time.monotonic() + seconds
        self.ws.settimeout(0.5)
        while time.monotonic() < end:
            try:
                self.events.append(json.loads(self.ws.recv()))
            except websocket.WebSocketTimeoutException:
                pass

    def screenshot(self) -> bytes:
        return base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])

    def warnings(self) -> list[str]:
        """The page's console and log messages of level warning or error, each once."""
        seen: list[str] = []
        for event in self.events:
            params = event.get("params", {})
            if event.get("method") == "Runtime.consoleAPICalled" and params.get("type") in ("warning", "error"):
                text = " ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", []))
            elif event.get("method") == "Log.entryAdded" and params["entry"]["level"] in ("warning", "error"):
                text = f"{params['entry']['text']} {params['entry'].get('url', '')}"
            else:
                continue
            text = text.strip().splitlines()[0][:300] if text.strip() else ""
            if text and text not in seen:
                seen.append(text)
        return seen

    def close(self) -> None:
        self.ws.close()
        self.process.terminate()
        self.process.wait(timeout=30)


def serve(mcap: Path, name: str) -> subprocess.Popen:
    """A child process that serves the file with the picture's blueprint over gRPC and the web viewer."""
    code = f"""
import sys, time, rerun as rr, rerun.blueprint as rrb
sys.path.insert(0, {str(Path(__file__).resolve().parent)!r})
from rerun_screenshots import blueprints
blueprint = blueprints(rr, rrb)[{name!r}]
rr.init("fractrack", spawn=False)
uri = rr.serve_grpc(grpc_port={GRPC_PORT}, default_blueprint=blueprint)
rr.log_file_from_path({str(mcap.resolve())!r})
rr.serve_web_viewer(web_port={WEB_PORT}, open_browser=False, connect_to=uri)
print("serving", flush=True)
time.sleep(3600)
"""
    process = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    line = process.stdout.readline() if process.stdout else ""
    if "serving" not in line:
        process.kill()
        raise SystemExit(f"the Rerun server did not start for {name}")
    return process


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("mcap", type=Path, help="a fractrack run.mcap")
    parser.add_argument("--out", type=Path, default=Path("docs/img"), help="where the PNGs go")
    parser.add_argument("--prefix", default="rerun-circle", help="file name prefix of the PNGs")
    parser.add_argument("--only", nargs="*", default=["default", "3d"],
                        help="pictures to take: default, 3d (a full-robot run), tracker (a tracker run)")
    parser.add_argument("--wait", type=float, default=90.0,
                        help="seconds to let the viewer load and draw (the circle run needs over 45)")
    parser.add_argument("--width", type=int, default=1280, help="width of the written PNG (px)")
    parser.add_argument("--time", type=float, default=None,
                        help="after loading, move the time cursor to this time of the run (s)")
    args = parser.parse_args()
    if not args.mcap.is_file():
        raise SystemExit(f"{args.mcap}: no such file")
    isolate()

    import rerun as rr
    import rerun.blueprint as rrb
    from PIL import Image

    names = args.only
    unknown = set(names) - set(blueprints(rr, rrb))
    if unknown:
        raise SystemExit(f"--only: no picture {sorted(unknown)} (there are {sorted(blueprints(rr, rrb))})")
    args.out.mkdir(parents=True, exist_ok=True)
    viewer_url = f"http://127.0.0.1:{WEB_PORT}/?url=" + urllib.parse.quote(f"rerun+http://127.0.0.1:{GRPC_PORT}/proxy", safe="")
    for name in names:
        server = serve(args.mcap, name)
        with tempfile.TemporaryDirectory(prefix="chromium-") as profile:
            browser = Chromium(Path(profile))
            try:
                browser.call("Page.navigate", url=viewer_url)
                browser.idle(args.wait)
                if args.time is not None and name != "default":
                    set_time(browser, args.time)
                    browser.idle(10)
                png = browser.screenshot()
                warnings = browser.warnings()
            finally:
                browser.close()
                server.terminate()
                server.wait(timeout=30)
        image = Image.open(io.BytesIO(png)).convert("RGB")
        height = round(image.height * args.width / image.width)
        image = image.resize((args.width, height), Image.LANCZOS)
        target = args.out / f"{args.prefix}-{name}.png"
        image.save(target, optimize=True)
        print(f"wrote {target} ({target.stat().st_size // 1024} KiB)")
        for w in warnings:
            print(f"  viewer: {w}")
    return 0


def set_time(browser: Chromium, seconds: float) -> None:
    """Move the time cursor by typing the time into the time panel's time field.

    The field is where Rerun 0.41 puts it on a 1600×1000 page with the time panel shown
    (measured on these pictures); the run's log times are nanoseconds from 0, which the
    viewer shows as a date on 1970-01-01.
    """
    x, y = 449.0, 864.0
    for kind in ("mousePressed", "mouseReleased"):
        browser.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", clickCount=1)
    browser.idle(1)
    for kind in ("rawKeyDown", "keyUp"):
        browser.call("Input.dispatchKeyEvent", type=kind, key="a", code="KeyA", modifiers=2, windowsVirtualKeyCode=65)
    stamp = time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(int(seconds))) + f".{round((seconds % 1) * 1000):03d}Z"
    browser.call("Input.insertText", text=stamp)
    for kind in ("rawKeyDown", "keyUp"):
        browser.call("Input.dispatchKeyEvent", type=kind, key="Enter", code="Enter", windowsVirtualKeyCode=13)


if __name__ == "__main__":
    sys.exit(main())
