"""Converts a slhap MCAP recording to a Rerun recording (``.rrd``) with its geometry.

Rerun reads MCAP's ``/tf`` (``foxglove.FrameTransforms``) and ``/narration/log`` by itself but
leaves ``/scene`` (``foxglove.SceneUpdate``) a raw column, so a recording shows no shapes. This
converter logs every frame of ``/tf`` as a ``Transform3D`` of the entity ``world/<frame>`` on
the ``sim_time`` timeline, every shape of ``/scene`` in its frame as a 3-D archetype (cubes as
``Boxes3D``, cylinders as ``Cylinders3D``, spheres as ``Ellipsoids3D``, triangle lists as
``Mesh3D``, static), and the narration as ``TextLog``::

    python -m slhap.rerun FILE.mcap [--out FILE.rrd]

Needs ``mcap``, ``mcap-protobuf-support`` and ``rerun-sdk`` (``pip install mcap
mcap-protobuf-support rerun-sdk``). Open the result with ``rerun FILE.rrd``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

WORLD = "world"


def _path(frame: str, parents: dict[str, str]) -> str:
    """The entity path of ``frame``: its chain of parents from ``world``, spaces as ``_``."""
    chain = []
    seen = set()
    while frame and frame != WORLD and frame not in seen:
        seen.add(frame)
        chain.append(frame.replace(" ", "_").replace("/", "_"))
        frame = parents.get(frame, WORLD)
    return "/".join([WORLD] + chain[::-1])


def _rgba(c) -> list[int]:
    return [round(255 * max(0.0, min(1.0, v))) for v in (c.r, c.g, c.b, c.a)]


def _quat(o) -> list[float]:
    return [o.x, o.y, o.z, o.w] if (o.x, o.y, o.z, o.w) != (0, 0, 0, 0) else [0.0, 0.0, 0.0, 1.0]


def _placed(pose, color) -> dict:
    """A primitive's pose and colour as an archetype's arguments."""
    p, o = pose.position, pose.orientation
    return {"centers": [[p.x, p.y, p.z]], "quaternions": [_quat(o)], "colors": [_rgba(color)], "fill_mode": "solid"}


def _log_entity(rr, base: str, e) -> int:
    """Logs one ``SceneEntity``'s shapes under ``base``; how many."""
    half = lambda s: {"half_sizes": [[s.x / 2, s.y / 2, s.z / 2]]}  # noqa: E731
    shapes = [
        ("cube", e.cubes, rr.Boxes3D, lambda c: half(c.size)),
        ("cylinder", e.cylinders, rr.Cylinders3D,
         lambda c: {"lengths": [c.size.z], "radii": [max(c.size.x, c.size.y) / 2 * max(c.bottom_scale, c.top_scale, 1e-9)]}),
        ("sphere", e.spheres, rr.Ellipsoids3D, lambda c: half(c.size)),
    ]
    n = 0
    for name, prims, archetype, size in shapes:
        for i, c in enumerate(prims):
            rr.log(f"{base}/{name}_{i}", archetype(**size(c), **_placed(c.pose, c.color)), static=True)
            n += 1
    for i, t in enumerate(e.triangles):
        path = f"{base}/mesh_{i}"
        p = t.pose
        rr.log(path, rr.Transform3D(translation=[p.position.x, p.position.y, p.position.z],
                                    quaternion=rr.Quaternion(xyzw=_quat(p.orientation))), static=True)
        points = [[q.x, q.y, q.z] for q in t.points]
        indices = list(t.indices) if len(t.indices) else list(range(len(points)))
        rr.log(path, rr.Mesh3D(vertex_positions=points,
                               triangle_indices=[indices[k:k + 3] for k in range(0, len(indices) - 2, 3)],
                               albedo_factor=_rgba(t.color)), static=True)
        n += 1
    return n


def convert(mcap_path: str | Path, rrd_path: str | Path) -> dict[str, int]:
    """Writes ``rrd_path`` from the recording ``mcap_path``; counts of what it logged
    (``transforms``, ``shapes``, ``texts``). Raises ``ValueError`` for a file that is not a
    slhap recording with ``/tf``."""
    import rerun as rr
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    mcap_path, rrd_path = Path(mcap_path), Path(rrd_path)
    rec = rr.RecordingStream(application_id="slhap", recording_id=mcap_path.stem)
    counts = {"transforms": 0, "shapes": 0, "texts": 0}
    parents: dict[str, str] = {}
    with rec, open(mcap_path, "rb") as f:
        rec.save(rrd_path)
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        try:
            summary = reader.get_summary()
        except Exception as e:
            raise ValueError(f"{mcap_path}: not an MCAP file ({e})") from e
        topics = {c.topic for c in summary.channels.values()} if summary else set()
        if "/tf" not in topics:
            raise ValueError(f"{mcap_path}: no /tf topic (expected a slhap recording)")
        rr.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        scenes = []
        for _, channel, message, decoded in reader.iter_decoded_messages(topics=["/tf", "/scene", "/narration/log"]):
            rr.set_time("sim_time", duration=message.log_time * 1e-9)
            if channel.topic == "/tf":
                for t in decoded.transforms:
                    parents[t.child_frame_id] = t.parent_frame_id
                    rr.log(_path(t.child_frame_id, parents), rr.Transform3D(
                        translation=[t.translation.x, t.translation.y, t.translation.z],
                        quaternion=rr.Quaternion(xyzw=_quat(t.rotation))))
                    counts["transforms"] += 1
            elif channel.topic == "/scene":
                scenes.append(decoded)
            elif channel.topic == "/narration/log":
                rr.log("narration", rr.TextLog(decoded.message, level=rr.TextLogLevel.INFO))
                counts["texts"] += 1
        if "/narration/log" not in topics:
            # Older recordings: the JSON utterances only.
            for _, _, message in reader.iter_messages(topics=["/narration"]):
                rr.set_time("sim_time", duration=message.log_time * 1e-9)
                rr.log("narration", rr.TextLog(json.loads(message.data)["utterance"], level=rr.TextLogLevel.INFO))
                counts["texts"] += 1
        # The shapes go under their frames once the frame tree is known.
        for scene in scenes:
            for e in scene.entities:
                counts["shapes"] += _log_entity(rr, _path(e.frame_id or WORLD, parents), e)
    return counts


def main(argv: list[str] | None = None) -> int:
    """The command line: see the module's documentation."""
    ap = argparse.ArgumentParser(prog="python -m slhap.rerun", description=__doc__.split("\n\n")[0])
    ap.add_argument("mcap", type=Path, help="a slhap recording (demonstration or episode)")
    ap.add_argument("--out", type=Path, help="the .rrd file (default: next to the recording)")
    a = ap.parse_args(argv)
    if not a.mcap.is_file():
        print(f"{a.mcap}: no such file", file=sys.stderr)
        return 2
    out = a.out or a.mcap.with_suffix(".rrd")
    try:
        counts = convert(a.mcap, out)
    except ImportError as e:
        print(f"{e}: needs `pip install mcap mcap-protobuf-support rerun-sdk`", file=sys.stderr)
        return 1
    except ValueError as e:
        print(e, file=sys.stderr)
        return 1
    print(f"wrote {out}: {counts['transforms']} transforms, {counts['shapes']} shapes, {counts['texts']} narration lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
