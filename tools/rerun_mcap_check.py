#!/usr/bin/env python3
"""Read a fractrack `run.mcap` with Rerun's own MCAP decoders and check it against the run's CSV.

A documented manual tool (docs/interop.md §6), not run in CI. Rerun is an independent reader
of the file: its Rust MCAP importer (the `re_mcap` crate inside the `rerun-sdk` wheel) decodes
the CDR messages from the schemas the file carries, with no code of fractrack's. This script
asks it for two things:

- the `ros2_reflection` decoder: every message decoded field by field from its `ros2msg`
  schema (what Rerun's dataframe view and selection panel show). Every value of
  `timeseries.csv` is looked up where docs/interop.md §1.3 (full robot) or §1.6 (a tracker
  run) says it is and compared as the same `f64`, bit for bit; every header stamp and log
  time must be `round(t · 10⁹)` ns; `/tf`'s translation must be `/odom`'s position.
- Rerun's default decoders, what `rerun run.mcap` applies: the semantic conversion of the
  ROS 2 types it knows to Rerun archetypes (what the viewer draws), reflection for the rest.
  `/fractrack/signals` and `/joint_states` become `Scalars` (`f64`), which must equal the
  reflected values bit for bit; `/tf` becomes a `Transform3D` and `/reference` an
  `InstancePoses3D`, both `f32` in Rerun, which must equal the `f64` values rounded to `f32`.

Install (once), then run on the same scenario written both ways:

    python3 -m venv VENV && VENV/bin/pip install rerun-sdk==0.41.0
    fractrack run scenarios/paper/circle-fuzzy-fopidf.toml --out circle-mcap --format mcap
    fractrack run scenarios/paper/circle-fuzzy-fopidf.toml --out circle-csv
    VENV/bin/python tools/rerun_mcap_check.py circle-mcap/run.mcap circle-csv/timeseries.csv

It prints one line per checked field and exits 1 if any value differs (0 when all agree).
Nothing is sent anywhere: the file is read in process.
"""

from __future__ import annotations

import argparse
import csv
import math
import struct
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import pyarrow as pa
import rerun.chunk as rrc

# Where each column of the full robot's time series is (docs/interop.md §1.3); the rest are
# in /fractrack/signals by label.
FULL_ROBOT_FIELDS = {
    "x": ("/ground_truth/odom", ("pose", "pose", "position", "x")),
    "y": ("/ground_truth/odom", ("pose", "pose", "position", "y")),
    "v": ("/ground_truth/odom", ("twist", "twist", "linear", "x")),
    "eta_dot": ("/ground_truth/odom", ("twist", "twist", "linear", "y")),
    "omega": ("/ground_truth/odom", ("twist", "twist", "angular", "z")),
    "x_d": ("/reference", ("pose", "position", "x")),
    "y_d": ("/reference", ("pose", "position", "y")),
    "v_ref": ("/cmd_vel", ("twist", "linear", "x")),
    "omega_ref": ("/cmd_vel", ("twist", "angular", "z")),
    "tau_l": ("/joint_states", ("effort", 0)),
    "tau_r": ("/joint_states", ("effort", 1)),
    "theta_dot_l": ("/joint_states", ("velocity", 0)),
    "theta_dot_r": ("/joint_states", ("velocity", 1)),
}
# A tracker run on the lagged unicycle (docs/interop.md §1.6).
TRACKER_FIELDS = {
    "x": ("/odom", ("pose", "pose", "position", "x")),
    "y": ("/odom", ("pose", "pose", "position", "y")),
    "v": ("/odom", ("twist", "twist", "linear", "x")),
    "w": ("/odom", ("twist", "twist", "angular", "z")),
    "cmd_v": ("/cmd_vel", ("twist", "linear", "x")),
    "cmd_w": ("/cmd_vel", ("twist", "angular", "z")),
}
SIGNALS = "/fractrack/signals"


def bits(value: float) -> bytes:
    return struct.pack("<d", value)


def same_f64(a: float, b: float) -> bool:
    return bits(a) == bits(b) or (math.isnan(a) and math.isnan(b))


def same_f32(f32_value: float, f64_value: float) -> bool:
    return bits(f32_value) == bits(float(np.float32(f64_value)))


def read(path: Path, decoder: str | None) -> dict[str, dict[str, list]]:
    """Entity → column → values (one per message, in log-time order), plus `log_time` (ns).

    `decoder` None: Rerun's default set, what `rerun run.mcap` applies (the semantic ROS 2
    conversions, reflection for the other types, metadata, attachments).
    """
    table: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    reader = rrc.McapReader(path, decoders=None if decoder is None else [decoder])
    for chunk in reader.stream():
        batch = chunk.to_record_batch()
        names = batch.schema.names
        if "message_log_time" not in names:
            continue  # the channel's and schema's static description
        entity = chunk.entity_path
        times = batch.column("message_log_time").cast(pa.int64()).to_pylist()
        table[entity]["log_time"].extend(times)
        for name in names:
            if name.startswith(("rerun.", "message_", "ros2_")):
                continue
            # each row holds a list of one instance (a message) or of several (scalars)
            rows = batch.column(name).to_pylist()
            table[entity][name].extend(rows)
    for columns in table.values():
        order = sorted(range(len(columns["log_time"])), key=columns["log_time"].__getitem__)
        for name in list(columns):
            columns[name] = [columns[name][i] for i in order]
    return table


def read_static(path: Path) -> dict[str, dict[str, list]]:
    """The file's metadata records and attachments, which Rerun keeps as static rows."""
    table: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    for decoder in ("metadata", "attachments"):
        for chunk in rrc.McapReader(path, decoders=[decoder]).stream():
            batch = chunk.to_record_batch()
            for name in batch.schema.names:
                if not name.startswith("rerun."):
                    table[chunk.entity_path][name].extend(batch.column(name).to_pylist())
    return table


def dig(message: dict, path: tuple) -> float:
    value = message
    for key in path:
        value = value[key]
    return value


def the_message(columns: dict[str, list]) -> list[dict]:
    names = [n for n in columns if n.endswith(":message")]
    if len(names) != 1:
        raise SystemExit(f"expected one reflected message column, found {names}")
    return [row[0] for row in columns[names[0]]]


class Report:
    def __init__(self) -> None:
        self.failures = 0

    def line(self, ok: bool, what: str, detail: str) -> None:
        self.failures += 0 if ok else 1
        print(f"{'ok  ' if ok else 'FAIL'} {what}: {detail}")


def check_values(report: Report, what: str, got: list[float], want: list[float], f32: bool = False) -> None:
    if len(got) != len(want):
        report.line(False, what, f"{len(got)} values, the CSV has {len(want)}")
        return
    same = same_f32 if f32 else same_f64
    bad = [i for i, (g, w) in enumerate(zip(got, want)) if not same(g, w)]
    worst = max((abs(g - w) for g, w in zip(got, want) if not math.isnan(w)), default=0.0)
    kind = "equal to the f64 rounded to f32" if f32 else "bit for bit"
    if bad:
        i = bad[0]
        report.line(False, what, f"{len(bad)} of {len(want)} differ, first at row {i}: {got[i]!r} vs {want[i]!r}")
    else:
        report.line(True, what, f"{len(want)} values {kind} (largest |difference| {worst:.3g})")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("mcap", type=Path, help="the run's run.mcap")
    parser.add_argument("csv", type=Path, help="the same run's timeseries.csv")
    args = parser.parse_args()

    with args.csv.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{args.csv}: no rows")
    csv_col = {name: [float(r[name]) for r in rows] for name in rows[0]}
    stamps = [round(t * 1e9) for t in csv_col["t"]]

    reflected = read(args.mcap, "ros2_reflection")
    semantic = read(args.mcap, None)
    report = Report()
    tracker = "/ground_truth/odom" not in reflected
    fields = TRACKER_FIELDS if tracker else FULL_ROBOT_FIELDS
    print(f"{args.mcap}: {'tracker run' if tracker else 'full robot'}; topics {sorted(reflected)}")

    messages = {topic: the_message(cols) for topic, cols in reflected.items()}
    for topic, cols in sorted(reflected.items()):
        if topic == "/plan":
            continue
        ok_log = cols["log_time"] == stamps
        heads = [m["header"]["stamp"] for m in messages[topic] if "header" in m]
        head_ns = [h["sec"] * 1_000_000_000 + h["nanosec"] for h in heads]
        if topic == "/tf":
            head_ns = [
                t["header"]["stamp"]["sec"] * 1_000_000_000 + t["header"]["stamp"]["nanosec"]
                for m in messages[topic]
                for t in m["transforms"]
            ]
        ok_head = not head_ns or head_ns == stamps
        report.line(ok_log and ok_head, f"{topic} times", f"{len(cols['log_time'])} messages, log time "
                    f"{'=' if ok_log else '≠'} round(t·1e9), "
                    + (f"header stamps {'=' if ok_head else '≠'} it" if head_ns else "no header"))

    labels = [d["label"] for d in messages[SIGNALS][0]["layout"]["dim"]]
    offsets = {m["layout"]["data_offset"] for m in messages[SIGNALS]}
    report.line(offsets == {0} and all([d["label"] for d in m["layout"]["dim"]] == labels for m in messages[SIGNALS]),
                f"{SIGNALS} layout", f"labels {labels}, data_offset {sorted(offsets)}")
    for name in csv_col:
        if name in labels:
            got = [m["data"][labels.index(name)] for m in messages[SIGNALS]]
            check_values(report, f"{name:>12} ← {SIGNALS} [{name}]", got, csv_col[name])
        elif name in fields:
            topic, path = fields[name]
            got = [dig(m, path) for m in messages[topic]]
            check_values(report, f"{name:>12} ← {topic} {'.'.join(map(str, path))}", got, csv_col[name])
        else:
            report.line(False, name, "column found in no channel")

    # the tf is /odom's pose
    odom = messages["/odom"]
    tf = [m["transforms"][0]["transform"] for m in messages["/tf"]]
    for axis in ("x", "y"):
        check_values(report, f"/tf translation.{axis} = /odom position.{axis}",
                     [t["translation"][axis] for t in tf], [o["pose"]["pose"]["position"][axis] for o in odom])

    # what the viewer draws: Rerun's archetypes from its semantic ROS 2 decoder
    sig_scalars = [row for row in semantic[SIGNALS]["Scalars:scalars"]]
    check_values(report, f"viewer {SIGNALS} Scalars = reflected data",
                 [v for row in sig_scalars for v in row], [v for m in messages[SIGNALS] for v in m["data"]])
    if "/joint_states" in reflected:
        for part in ("position", "velocity", "effort"):
            cols = semantic[f"/joint_states/{part}"]
            check_values(report, f"viewer /joint_states/{part} Scalars = reflected {part}",
                         [v for row in cols["Scalars:scalars"] for v in row],
                         [v for m in messages["/joint_states"] for v in m[part]])
            names = {tuple(n) for n in cols["SeriesLines:names"]}
            report.line(names == {("left_wheel_joint", "right_wheel_joint")}, f"viewer /joint_states/{part} names", str(sorted(names)))
    translations = [row[0] for row in semantic["/tf"]["Transform3D:translation"]]
    for k, axis in enumerate(("x", "y")):
        check_values(report, f"viewer /tf Transform3D translation.{axis} (f32)",
                     [t[k] for t in translations], [o["pose"]["pose"]["position"][axis] for o in odom], f32=True)
    frames = {(p[0], c[0]) for p, c in zip(semantic["/tf"]["Transform3D:parent_frame"], semantic["/tf"]["Transform3D:child_frame"])}
    report.line(frames == {("odom", "base_link")}, "viewer /tf frames", str(sorted(frames)))
    if "/reference" in semantic:
        poses = [row[0] for row in semantic["/reference"]["InstancePoses3D:translations"]]
        for k, axis in enumerate(("x", "y")):
            check_values(report, f"viewer /reference InstancePoses3D translation.{axis} (f32)",
                         [p[k] for p in poses], csv_col[f"{axis}_d"], f32=True)
    # the metadata record and the attachment, against the files beside run.mcap
    extras = read_static(args.mcap)
    meta_rows = extras.get("/__mcap_metadata", {}).get("fractrack", [])
    meta = {pair["first"]: pair["second"] for pair in (meta_rows[0][0] if meta_rows else [])}
    for key, path in (("scenario", args.mcap.parent / "scenario.toml"),):
        if path.is_file():
            report.line(meta.get(key) == path.read_text(), f"metadata fractrack.{key} = {path.name}",
                        f"{len(meta.get(key, ''))} characters")
    report.line(sorted(meta) == ["scenario", "seed", "version"], "metadata fractrack keys", str(sorted(meta)))
    attachments = extras.get("/__mcap_attachments", {})
    metrics = args.mcap.parent / "metrics.json"
    if attachments and metrics.is_file():
        data = bytes(attachments["data"][0][0])
        report.line(data == metrics.read_bytes() and attachments["media_type"][0] == ["application/json"],
                    "attachment metrics.json = the run's metrics.json", f"{len(data)} bytes")
    plan = messages["/plan"][0]
    report.line(len(plan["poses"]) >= 2, "/plan (reflection only; the viewer draws no nav_msgs/Path)",
                f"{len(plan['poses'])} poses in frame {plan['header']['frame_id']!r}")
    if not tracker:
        # each pose of the full robot's plan is the reference at its stamp (docs/interop.md §1.2)
        row_of = {ns: i for i, ns in enumerate(stamps)}
        at = [row_of.get(p["header"]["stamp"]["sec"] * 1_000_000_000 + p["header"]["stamp"]["nanosec"]) for p in plan["poses"]]
        report.line(None not in at, "/plan stamps are sample times", f"{len(at)} poses")
        if None not in at:
            for axis in ("x", "y"):
                check_values(report, f"/plan pose.position.{axis} = {axis}_d at its stamp",
                             [p["pose"]["position"][axis] for p in plan["poses"]], [csv_col[f"{axis}_d"][i] for i in at])
    not_drawn = sorted(t for t, cols in semantic.items() if any(n.endswith(":message") for n in cols))
    print(f"kept as reflected messages only (no archetype, nothing drawn): {not_drawn}")
    print(f"{report.failures} failed")
    return 1 if report.failures else 0


if __name__ == "__main__":
    sys.exit(main())
