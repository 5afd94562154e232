"""Writes move demonstrations in the original youBot teleoperation recorder's format.

Reads the `/snapshots` channel of a recording made by `slhap generate-moves` (with the
PyPI `mcap` reader, not slhap's) and writes what the original recorder wrote for it: two
JSON files, the initial and the final states, each a list with one object per
demonstration. Each object carries

- `"state": "initial"` or `"final"`, the string field naming which snapshot it is;
- `arm_joint_1` .. `arm_joint_5`;
- a 7-number pose `<frame>_x, _y, _z, _ox, _oy, _oz, _ow` for every link and object, with
  the objects and platforms named as the original knowledge base names them (cube ->
  object_1, cylinder -> object_2, block -> object_3, platform_a..d -> table_1..4);

and the gaps of a real recording, drawn from `--seed`:

- an object the tracker did not see: every object's pose is left out of a snapshot with
  probability `--object-loss` (QR markers read by the arm's camera, seed 002 sec. 5.1);
- arm joints not published at that moment: all five are `null` with probability
  `--joint-loss`;
- a link whose transform was not published: each link's pose is `null` with probability
  `--link-loss`.

The original recordings are not public (facts F.1), so the default rates (10 % per object,
5 % for the joints, 1 % per link) are this script's assumption, stated here and in the
closing notes. The same demonstrations are also written without gaps (`complete_*.json`),
the baseline the gaps are measured against.

Usage: python original_format.py MOVES.mcap OUT_DIR [--seed S] [--object-loss P] ...
"""

import argparse
import json
import random
import sys
from pathlib import Path

from mcap.reader import make_reader

RENAME = {
    "cube": "object_1",
    "cylinder": "object_2",
    "block": "object_3",
    "platform_a": "table_1",
    "platform_b": "table_2",
    "platform_c": "table_3",
    "platform_d": "table_4",
}
OBJECTS = ("object_1", "object_2", "object_3")
POSE = ("x", "y", "z", "ox", "oy", "oz", "ow")
JOINTS = tuple(f"arm_joint_{j}" for j in range(1, 6))


def read_snapshots(path):
    """The start and end feature maps of every demonstration, in demonstration order."""
    starts, ends = {}, {}
    with open(path, "rb") as f:
        for _, _, message in make_reader(f).iter_messages(topics=["/snapshots"]):
            s = json.loads(message.data)
            (starts if s["phase"] == "start" else ends)[s["demo"]] = s["features"]
    if sorted(starts) != sorted(ends) or not starts:
        sys.exit(f"{path}: expected one start and one end snapshot per demonstration")
    return [(starts[d], ends[d]) for d in sorted(starts)]


def original_snapshot(features, state):
    """One snapshot as the original recorder wrote it: state, joints, then every frame's pose."""
    frames = sorted({k.rsplit("_", 1)[0] for k in features if k.endswith("_ow")})
    out = {"state": state}
    for j in JOINTS:
        out[j] = features[j]
    for frame in frames:
        name = RENAME.get(frame, frame)
        for p in POSE:
            out[f"{name}_{p}"] = features[f"{frame}_{p}"]
    return out


def with_gaps(snapshot, rng, object_loss, joint_loss, link_loss):
    """The snapshot with lost objects left out and unpublished joints and links null."""
    out = dict(snapshot)
    frames = sorted({k.rsplit("_", 1)[0] for k in out if k.endswith("_ow")})
    for frame in frames:
        is_object = frame in OBJECTS
        if is_object and rng.random() < object_loss:
            for p in POSE:
                del out[f"{frame}_{p}"]
        elif not is_object and not frame.startswith("table_") and rng.random() < link_loss:
            for p in POSE:
                out[f"{frame}_{p}"] = None
    if rng.random() < joint_loss:
        for j in JOINTS:
            out[j] = None
    return out


def write(path, snapshots):
    # One demonstration per line, as a list: diffs stay readable.
    lines = ",\n".join(" " + json.dumps(s) for s in snapshots)
    Path(path).write_text("[\n" + lines + "\n]\n")


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("mcap")
    a.add_argument("out_dir")
    a.add_argument("--seed", type=int, default=0)
    a.add_argument("--object-loss", type=float, default=0.10)
    a.add_argument("--joint-loss", type=float, default=0.05)
    a.add_argument("--link-loss", type=float, default=0.01)
    args = a.parse_args()
    for name in ("object_loss", "joint_loss", "link_loss"):
        v = getattr(args, name)
        if not 0.0 <= v <= 1.0:
            sys.exit(f"--{name.replace('_', '-')} {v}: expected a probability from 0 to 1")
    rng = random.Random(args.seed)
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    demos = read_snapshots(args.mcap)
    complete = [(original_snapshot(s, "initial"), original_snapshot(e, "final")) for s, e in demos]
    gaps = [tuple(with_gaps(x, rng, args.object_loss, args.joint_loss, args.link_loss) for x in pair) for pair in complete]
    write(out / "complete_initial.json", [s for s, _ in complete])
    write(out / "complete_final.json", [e for _, e in complete])
    write(out / "initial.json", [s for s, _ in gaps])
    write(out / "final.json", [e for _, e in gaps])
    lost = sum(1 for pair in gaps for s in pair for o in OBJECTS if f"{o}_x" not in s and f"{o}_x" in complete[0][0])
    print(f"wrote {out}: {len(demos)} demonstrations, {lost} object poses left out")


if __name__ == "__main__":
    main()
