#!/usr/bin/env python3
"""Convert a palpate trace (docs/trace.md) into a rerun recording (.rrd).

    python3 tools/trace_to_rrd.py TRACE.json OUT.rrd [--strategy NAME]...
    rerun OUT.rrd

The recording holds, on one timeline `replay_secs` running through every
iteration of the chosen strategy runs (all by default) one after the other,
and a sequence timeline `iteration`:

- the robot, its links' primitive shapes from the URDF (rerun's own URDF
  loader), posed by the executed joint configurations;
- the table (a box), the camera's cloud (`world/cloud`);
- the object, named after its mesh's file (`mug` for `mug.obj`), at its true
  pose (`world/<object>_true`, scoring only) and at `p1`
  (`world/<object>_p1`, per iteration);
- the particles before and after each update (`world/belief/*`, points
  whose opacity is the weight the touch gave them, before, and their own
  weight, after), the hypotheses;
- the palm and fingertip paths, planned and executed, and the contacts as
  arrows along their normals (`world/contacts`).

Needs the `rerun-sdk` Python package (`pip install rerun-sdk`); reads only
the trace and the URDF and mesh it names (`robot_urdf`, `object_mesh`: a
relative path is read from the trace file's directory, never from the
working directory). Exit code 2 on a bad trace or a file it names that is
not there.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

FORMAT = "palpate-trace"
FORMAT_VERSION = 1
# Pause between iterations on the replay timeline (s).
GAP_SECS = 0.5
# Length of a contact's normal arrow (m).
ARROW_M = 0.03


def fail(message: str) -> None:
    print(f"trace_to_rrd: {message}", file=sys.stderr)
    sys.exit(2)


def load(path: Path) -> dict:
    try:
        trace = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read a trace: {e}")
    if not isinstance(trace, dict) or trace.get("format") != FORMAT:
        fail(f'{path}: not a trace: `format` is not "{FORMAT}"')
    if trace.get("format_version") != FORMAT_VERSION:
        fail(f"{path}: `format_version` is {trace.get('format_version')!r}; this script reads {FORMAT_VERSION}")
    return trace


def resolve(trace_path: Path, trace: dict, field: str) -> Path:
    """The file the trace's `field` names: as written when absolute, else
    relative to the trace file's directory."""
    value = trace.get(field)
    if not isinstance(value, str) or not value:
        fail(f"{trace_path}: field `{field}`: not a path: {value!r}")
    path = Path(value)
    if not path.is_absolute():
        path = trace_path.parent / path
    if not path.is_file():
        fail(f"{trace_path}: field `{field}`: no file {path} (a relative path is read from the trace file's directory)")
    return path


def object_name(mesh: Path) -> str:
    """The entity name of the object: its mesh's file name without the
    extension, reduced to letters, digits and underscores."""
    name = re.sub(r"[^A-Za-z0-9_]+", "_", mesh.stem).strip("_")
    return name or "object"


def centre(pose: dict, centroid: list[float]):
    """The object's centroid in the world for a pose {t, q=[x,y,z,w]}."""
    import numpy as np

    x, y, z, w = pose["q"]
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    return r @ np.asarray(centroid) + np.asarray(pose["t"])


def transform(rr, pose: dict):
    return rr.Transform3D(translation=pose["t"], quaternion=rr.Quaternion(xyzw=pose["q"]))


def weight_colours(weights: list[float], rgb: tuple[int, int, int]):
    """Opacity by weight scaled to the weights' own range, as `palpate plot`
    draws them: the lightest at 8%, the heaviest opaque, all at 50% when the
    weights are equal (a resampled belief)."""
    lo, hi = min(weights, default=0.0), max(weights, default=0.0)
    span = hi - lo
    if not span > 1e-9 * abs(hi):
        return [(*rgb, 128) for _ in weights]
    return [(*rgb, int(255 * (0.08 + 0.92 * (w - lo) / span))) for w in weights]


class Robot:
    """The URDF's joints, driven by the trace's actuated configurations."""

    def __init__(self, rr, rec, urdf: Path, joint_names: list[str]):
        self.rr, self.rec = rr, rec
        self.tree = rr.urdf.UrdfTree.from_file_path(urdf)
        self.tree.log_to_recording(rec)
        index = {name: i for i, name in enumerate(joint_names)}
        self.moving = []
        for joint in self.tree.joints():
            if joint.joint_type == "fixed":
                continue
            mimic = joint.mimic
            if mimic is not None and mimic.joint in index:
                self.moving.append((joint, index[mimic.joint], mimic.multiplier, mimic.offset))
            elif joint.name in index:
                self.moving.append((joint, index[joint.name], 1.0, 0.0))

    def pose(self, q: list[float]) -> None:
        for joint, i, multiplier, offset in self.moving:
            value = multiplier * q[i] + offset
            self.rec.log(f"robot_joints/{joint.name}", joint.compute_transform(value, clamp=False))


def convert(trace_path: Path, trace: dict, out: Path, strategies: list[str]) -> int:
    import numpy as np
    import rerun as rr

    rec = rr.RecordingStream("palpate", recording_id=f"palpate-trial-{trace['trial']}-seed-{trace['seed']}")
    rec.save(out)
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log(
        "world/table",
        rr.Boxes3D(centers=[trace["table_centre"]], half_sizes=[trace["table_half_extents"]], colors=[(180, 150, 110)]),
        static=True,
    )
    if trace["cloud"]:
        rec.log("world/cloud", rr.Points3D(trace["cloud"], radii=0.002, colors=[(120, 120, 120)]), static=True)
    mesh = resolve(trace_path, trace, "object_mesh")
    urdf = resolve(trace_path, trace, "robot_urdf")
    name = object_name(mesh)
    if trace.get("scoring") is not None:
        rec.log(f"world/{name}_true", transform(rr, trace["scoring"]["true_pose"]), static=True)
        rec.log(f"world/{name}_true/mesh", rr.Asset3D(path=mesh, albedo_factor=(60, 170, 60, 255)), static=True)
    rec.log(f"world/{name}_p1/mesh", rr.Asset3D(path=mesh, albedo_factor=(40, 110, 220, 140)), static=True)
    robot = Robot(rr, rec, urdf, trace["joint_names"])
    centroid = trace["object_centroid"]
    chains = [link["chain"] for link in trace["links"]]

    clock = 0.0
    step = 0
    runs = [s for s in trace["strategies"] if not strategies or s["strategy"] in strategies]
    for run in runs:
        for k, it in enumerate(run["iterations"]):
            rec.set_time("iteration", sequence=step)
            rec.set_time("replay_secs", duration=clock)
            rec.log("log", rr.TextLog(f"{run['strategy']}: iteration {k + 1}"))
            before = it["particles_before"]
            rec.log(
                "world/belief/particles",
                rr.Points3D(
                    [centre(p, centroid) for p in before["poses"]],
                    radii=0.002,
                    # Shaded by the weight the iteration's touch gave each
                    # particle, when there was an update (docs/trace.md).
                    colors=weight_colours(it.get("touch_weights") or before["weights"], (31, 119, 180)),
                ),
            )
            rec.log("world/belief/hypotheses", rr.Points3D([centre(p, centroid) for p in it["hypotheses"]], radii=0.005, colors=[(0, 0, 0)]))
            rec.log(f"world/{name}_p1", transform(rr, it["hypotheses"][0]))
            rec.log("world/contacts", rr.Clear(recursive=False))
            end = clock
            for name, path in (("planned", it["planned"]), ("executed", it["executed"])):
                if path is None:
                    continue
                for chain, positions in zip(chains, path["link_positions"]):
                    if positions:
                        rec.log(f"world/paths/{name}/{chain}", rr.LineStrips3D([positions], radii=0.001))
            executed = it["executed"]
            if executed is not None and executed["configurations"]:
                start = executed["times_secs"][0]
                for t, q in zip(executed["times_secs"], executed["configurations"]):
                    end = clock + (t - start)
                    rec.set_time("replay_secs", duration=end)
                    robot.pose(q)
            rec.set_time("replay_secs", duration=end)
            if it["contacts"]:
                points = np.array([c["point"] for c in it["contacts"]])
                normals = np.array([c["normal"] for c in it["contacts"]])
                rec.log(
                    "world/contacts",
                    rr.Arrows3D(
                        origins=points - ARROW_M * normals,
                        vectors=ARROW_M * normals,
                        colors=[(214, 39, 40) if c["with_object"] else (140, 86, 75) for c in it["contacts"]],
                        labels=[c["chain"] for c in it["contacts"]],
                    ),
                )
            after = it["particles_after"]
            if after is not None:
                rec.log(
                    "world/belief/particles",
                    rr.Points3D(
                        [centre(p, centroid) for p in after["poses"]],
                        radii=0.002,
                        colors=weight_colours(after["weights"], (255, 127, 14)),
                    ),
                )
            clock = end + GAP_SECS
            step += 1
    rec.flush()
    rec.disconnect()
    return step


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trace", type=Path, help="a trace from `palpate trial N --trace`")
    parser.add_argument("out", type=Path, help="the .rrd file to write")
    parser.add_argument("--strategy", action="append", default=[], help="only this strategy's run (repeatable)")
    args = parser.parse_args()
    trace = load(args.trace)
    names = [s["strategy"] for s in trace["strategies"]]
    for name in args.strategy:
        if name not in names:
            fail(f"--strategy {name}: not in the trace {args.trace} (it has {', '.join(names)})")
    try:
        import rerun  # noqa: F401
    except ImportError:
        fail("the rerun-sdk Python package is needed: pip install rerun-sdk")
    resolve(args.trace, trace, "object_mesh")
    resolve(args.trace, trace, "robot_urdf")
    steps = convert(args.trace, trace, args.out, args.strategy)
    print(f"{args.out}: {steps} iterations of trial {trace['trial']}")


if __name__ == "__main__":
    main()
