"""Recordings as a LeRobot dataset (format v3.0, the ``lerobot`` package's ``CODEBASE_VERSION``).

    python -m slhap.lerobot SRC... --out DIR [--repo-id NAME] [--json]
    slhap export lerobot SRC... --out DIR          # the same, from the command line

``SRC`` are MCAP files or folders of them, all of one kind:

- **robot executions** (``slhap validate --record``) and **Gymnasium episodes**
  (``slhap.wrappers.RecordMcap``): ``observation.state`` is the youBot's base pose and joint
  positions (``/youbot/joint_states``), ``observation.environment_state`` the scene objects'
  poses (``/tf``), ``action`` the env's action where the episode has one and otherwise the next
  frame's joint positions (an execution records no commands: the positions reached one frame
  later stand for them), ``next.reward`` and ``next.done`` where present; a Gymnasium episode
  also keeps its observation as ``observation.gym.<key>``;
- **human demonstrations** (``slhap generate``): ``observation.state`` is the hand's pose,
  ``observation.environment_state`` the objects', ``action`` the next frame's hand pose,
  ``observation.visible`` which markers the tracker saw, and the ground truth as per-frame
  labels ``ground_truth.primitive`` (index into ``info.json``'s ``primitives``, -1 between
  primitives) and ``ground_truth.occurrence`` (the span's index in the recording, -1).

Poses are x, y, z (m) and the quaternion qx, qy, qz, qw. Frames are on the recording's own
rate (``fps``, the median sample interval): a sample the tracker dropped is a frame that holds
the last seen pose with ``observation.visible`` 0, as an occluded marker is. Each episode's
task is its narrated task (an execution's first "starting task ..." utterance, else the
plan's steps as the narration phrases them); ``subtask_index`` (``meta/subtasks.parquet``) is
the narration in force at the frame: the innermost task an execution announced last, or the
demonstrator's last utterance. Parquet is written with pyarrow (tables with pandas);
``meta/stats.json`` and each episode's ``stats/...`` are LeRobot's (min, max, mean, std,
count, q01-q99) over the written data. No videos (``--video`` is not supported yet).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from . import _native

#: The format version written (LeRobot's ``CODEBASE_VERSION``).
CODEBASE_VERSION = "v3.0"
#: LeRobot's defaults: files per chunk folder, and the size a data file grows to.
CHUNKS_SIZE = 1000
DATA_FILE_SIZE_MB = 100
#: The ground-truth label's classes, in ``ground_truth.primitive``'s order.
PRIMITIVES = ["PickUpNut", "PutDownNut", "Screw", "Unscrew", "PickUpTire", "PutDownTire", "Hang", "Unhang"]
QUANTILES = {"q01": 0.01, "q10": 0.10, "q50": 0.50, "q90": 0.90, "q99": 0.99}
_AXES = ["x", "y", "z", "qx", "qy", "qz", "qw"]
_STARTING = "starting task "


class ExportError(ValueError):
    """A source cannot be exported; the message names the file and what was expected."""


def _files(sources: Iterable[str | os.PathLike]) -> list[Path]:
    files: list[Path] = []
    for s in sources:
        p = Path(s)
        if p.is_dir():
            files.extend(sorted(q for q in p.iterdir() if q.suffix == ".mcap"))
        elif p.is_file():
            files.append(p)
        else:
            raise ExportError(f"{p}: no such file or folder")
    if not files:
        raise ExportError("no .mcap files among the sources")
    return files


def _fps(times: np.ndarray, label: str) -> int:
    if len(times) < 2:
        raise ExportError(f"{label}: {len(times)} samples: expected at least 2 to tell the rate")
    dt = float(np.median(np.diff(times)))
    if not dt > 0:
        raise ExportError(f"{label}: the samples' times do not increase")
    return max(1, int(round(1.0 / dt)))


def _grid(times: np.ndarray, fps: int) -> tuple[np.ndarray, np.ndarray]:
    """The frame grid t0 + k / fps over ``times`` and, per frame, the sample it holds (the last
    at or before it) and whether a sample falls on it."""
    n = int(round((times[-1] - times[0]) * fps)) + 1
    grid = times[0] + np.arange(n) / fps
    src = np.searchsorted(times, grid + 0.5 / fps, side="right") - 1
    src = np.clip(src, 0, len(times) - 1)
    on = np.abs(times[src] - grid) < 0.5 / fps
    return src, on


def _held(poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Poses (frames × markers × 7) with NaN gaps filled by the last seen pose (before the first
    sight: the first), and the visibility mask (frames × markers)."""
    seen = ~np.isnan(poses).any(axis=2)
    out = poses.copy()
    frames = np.arange(len(poses))
    for m in range(poses.shape[1]):
        if not seen[:, m].any():
            out[:, m] = 0.0
            continue
        idx = np.where(seen[:, m], frames, -1)
        np.maximum.accumulate(idx, out=idx)
        first = int(np.argmax(seen[:, m]))
        idx[idx < 0] = first
        out[:, m] = poses[idx, m]
    return out, seen


def _pose_names(frames: list[str]) -> list[str]:
    return [f"{f}.{a}" for f in frames for a in _AXES]


def _subtask_at(onsets: np.ndarray, texts: list[str], times: np.ndarray, before: str) -> list[str]:
    k = np.searchsorted(onsets, times, side="right") - 1
    return [texts[i] if i >= 0 else before for i in k]


def episode(path: str | os.PathLike) -> dict[str, Any]:
    """One recording as LeRobot frames: ``kind``, ``fps``, ``task``, ``subtasks`` (per frame),
    ``columns`` (feature -> array, one row per frame) and ``names`` (feature -> names)."""
    label = str(path)
    try:
        r = _native.recording_arrays(label)
    except ValueError as e:
        raise ExportError(str(e)) from None
    meta = r["metadata"]
    objects = [name for name, _ in r["object_frames"]]
    frame_names = r["frame_names"]
    index = {n: i for i, n in enumerate(frame_names)}
    obj_idx = [index[n] for n in objects]
    cols: dict[str, np.ndarray] = {}
    names: dict[str, list[str]] = {}
    plan_task = ", then ".join(p[0].lower() + p[1:] for p in meta["phrases"]) or meta["plan"]
    if r["kind"] == "demonstration":
        times = r["frame_time"]
        fps = _fps(times, label)
        src, on = _grid(times, fps)
        poses, seen = _held(r["poses"])
        poses, seen = poses[src], seen[src] & on[:, None]
        hand = [i for i, n in enumerate(frame_names) if n not in objects]
        if not hand:
            raise ExportError(f"{label}: no hand frame among {frame_names}")
        state = poses[:, hand].reshape(len(src), -1)
        cols["observation.state"] = state
        names["observation.state"] = _pose_names([frame_names[i] for i in hand])
        cols["observation.environment_state"] = poses[:, obj_idx].reshape(len(src), -1)
        names["observation.environment_state"] = _pose_names(objects)
        order = hand + obj_idx
        cols["observation.visible"] = seen[:, order].astype(np.float32)
        names["observation.visible"] = [frame_names[i] for i in order]
        cols["action"] = np.vstack([state[1:], state[-1:]])
        names["action"] = [f"next {n}" for n in names["observation.state"]]
        t = times[0] + np.arange(len(src)) / fps
        prim = np.full(len(src), -1, dtype=np.int64)
        occ = np.full(len(src), -1, dtype=np.int64)
        for k, (start, end, primitive, _phrase) in enumerate(r["ground_truth"]):
            inside = (t >= start) & (t < end)
            prim[inside] = PRIMITIVES.index(primitive) if primitive in PRIMITIVES else -1
            occ[inside] = k
        cols["ground_truth.primitive"] = prim
        cols["ground_truth.occurrence"] = occ
        task = plan_task
        said = sorted(r["narration"], key=lambda s: s[0])
        subtasks = _subtask_at(np.array([s[0] for s in said]), [s[2] for s in said], t, task)
        done = np.zeros(len(src), dtype=bool)
        done[-1] = True
        cols["next.done"] = done
    elif r["kind"] == "episode":
        jt, jp = r["joint_time"], r["joint_positions"]
        if len(jt) == 0:
            raise ExportError(f"{label}: an episode without /youbot/joint_states: expected the youBot's joints")
        ft = r["frame_time"]
        env_poses, _ = _held(r["poses"][:, obj_idx])
        if len(r["action"]):
            # A Gymnasium episode: one frame per step, the observation before the action.
            steps = len(r["action"])
            ot = r["observation_time"][:steps]
            fps = _fps(r["observation_time"], label)
            times = ot
            joint_rows = np.clip(np.searchsorted(jt, ot + 1e-9, side="right") - 1, 0, len(jt) - 1)
            cols["action"] = r["action"]
            names["action"] = [f"action {i}" for i in range(r["action"].shape[1])]
            for key, rows in r["observation"].items():
                cols[f"observation.gym.{key}"] = rows[:steps]
                names[f"observation.gym.{key}"] = [f"{key} {i}" for i in range(rows.shape[1])]
            cols["next.reward"] = r["reward"]
            cols["next.done"] = np.asarray(r["terminated"], dtype=bool) | np.asarray(r["truncated"], dtype=bool)
        else:
            fps = _fps(jt, label)
            joint_rows, _ = _grid(jt, fps)
            times = jt[0] + np.arange(len(joint_rows)) / fps
            state = jp[joint_rows]
            cols["action"] = np.vstack([state[1:], state[-1:]])
            names["action"] = [f"next {n}" for n in r["joint_names"]]
            done = np.zeros(len(joint_rows), dtype=bool)
            done[-1] = True
            cols["next.done"] = done
        cols["observation.state"] = jp[joint_rows]
        names["observation.state"] = list(r["joint_names"])
        frame_rows = np.clip(np.searchsorted(ft, times + 1e-9, side="right") - 1, 0, max(len(ft) - 1, 0))
        cols["observation.environment_state"] = env_poses[frame_rows].reshape(len(times), -1)
        names["observation.environment_state"] = _pose_names(objects)
        # By onset, in the recorded order where onsets tie: a task's utterance before its subtasks'.
        said = sorted(((o, text[len(_STARTING):] if text.startswith(_STARTING) else text) for o, _, text in r["narration"]), key=lambda s: s[0])
        task = said[0][1] if said else plan_task
        subtasks = _subtask_at(np.array([s[0] for s in said]), [s[1] for s in said], times, task)
    else:
        raise ExportError(f"{label}: a {r['kind']} recording: expected a demonstration or an episode")
    n = len(subtasks)
    for k, v in cols.items():
        if len(v) != n:
            raise ExportError(f"{label}: {k} has {len(v)} rows for {n} frames")
    kind = "demonstration" if r["kind"] == "demonstration" else "youbot"
    return {"kind": kind, "fps": fps, "task": task, "subtasks": subtasks, "columns": cols, "names": names,
            "source": label, "source_frames": int(len(r["frame_time"]))}


def _dtype(a: np.ndarray) -> str:
    if a.dtype == bool:
        return "bool"
    return "int64" if np.issubdtype(a.dtype, np.integer) else "float32"


def _stats(a: np.ndarray) -> dict[str, list]:
    x = a.reshape(len(a), -1).astype(np.float64)
    s = {"min": x.min(0), "max": x.max(0), "mean": x.mean(0), "std": x.std(0), "count": np.array([len(x)])}
    qs = np.quantile(x, list(QUANTILES.values()), axis=0)
    for k, q in zip(QUANTILES, qs):
        s[k] = q
    return {k: np.asarray(v).tolist() for k, v in s.items()}


def export(sources: Iterable[str | os.PathLike], out: str | os.PathLike, robot_type: str | None = None) -> dict[str, Any]:
    """Writes the recordings ``sources`` (files or folders) as a LeRobot dataset at ``out``.

    Returns ``{"root", "episodes", "frames", "fps", "tasks", "subtasks", "files", "seconds"}``.
    Raises :class:`ExportError` naming the file when a source cannot be read or does not match
    the first one's kind, rate or features."""
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    t0 = time.perf_counter()
    files = _files(sources)
    root = Path(out)
    if root.exists() and any(root.iterdir()):
        raise ExportError(f"--out {root}: the folder is not empty; expected a new or empty folder")
    # The recordings are read in parallel (the Rust reader releases the GIL).
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        read = list(pool.map(episode, files))
    eps = []
    for f, e in zip(files, read):
        if eps:
            first = eps[0]
            for what in ("kind", "fps"):
                if e[what] != first[what]:
                    raise ExportError(f"{f}: {what} {e[what]} where {first['source']} has {first[what]}; one dataset holds one kind at one rate")
            if e["names"] != first["names"] or set(e["columns"]) != set(first["columns"]):
                diff = sorted(set(e["columns"]) ^ set(first["columns"])) or [k for k in e["names"] if e["names"].get(k) != first["names"].get(k)]
                raise ExportError(f"{f}: its features differ from {first['source']}'s ({', '.join(diff)})")
        eps.append(e)
    fps = eps[0]["fps"]
    tasks: dict[str, int] = {}
    subtasks: dict[str, int] = {}
    for e in eps:
        tasks.setdefault(e["task"], len(tasks))
        for s in e["subtasks"]:
            subtasks.setdefault(s, len(subtasks))
    keys = list(eps[0]["columns"])
    features: dict[str, dict[str, Any]] = {}
    for k in keys:
        a = eps[0]["columns"][k]
        width = 1 if a.ndim == 1 else a.shape[1]
        features[k] = {"dtype": _dtype(a), "shape": [width], "names": eps[0]["names"].get(k)}
    features["subtask_index"] = {"dtype": "int64", "shape": [1], "names": None}
    for k in ("timestamp", "frame_index", "episode_index", "index", "task_index"):
        features[k] = {"dtype": "float32" if k == "timestamp" else "int64", "shape": [1], "names": None}

    def arrow(k: str, a: np.ndarray) -> pa.Array:
        ft = features[k]
        if ft["dtype"] == "bool":
            return pa.array(a.astype(bool))
        np_type = np.int64 if ft["dtype"] == "int64" else np.float32
        if a.ndim == 1:
            return pa.array(a.astype(np_type))
        flat = pa.array(np.ascontiguousarray(a, dtype=np_type).reshape(-1))
        return pa.FixedSizeListArray.from_arrays(flat, a.shape[1])

    row_bytes = sum(4 * f["shape"][0] + 4 for f in features.values())
    rows_per_file = max(1, DATA_FILE_SIZE_MB * 1_000_000 // row_bytes)
    chunk, file, in_file, writer, written = 0, 0, 0, None, []
    total = 0
    episode_rows = []
    all_cols: dict[str, list[np.ndarray]] = {k: [] for k in features}
    try:
        for i, e in enumerate(eps):
            n = len(e["subtasks"])
            if writer is not None and in_file + n > rows_per_file:
                writer.close()
                writer, in_file = None, 0
                file += 1
                if file == CHUNKS_SIZE:
                    chunk, file = chunk + 1, 0
            cols = dict(e["columns"])
            cols["timestamp"] = np.arange(n) / fps
            cols["frame_index"] = np.arange(n, dtype=np.int64)
            cols["episode_index"] = np.full(n, i, dtype=np.int64)
            cols["index"] = np.arange(total, total + n, dtype=np.int64)
            cols["task_index"] = np.full(n, tasks[e["task"]], dtype=np.int64)
            cols["subtask_index"] = np.array([subtasks[s] for s in e["subtasks"]], dtype=np.int64)
            table = pa.table({k: arrow(k, cols[k]) for k in features})
            if writer is None:
                path = root / f"data/chunk-{chunk:03d}/file-{file:03d}.parquet"
                path.parent.mkdir(parents=True, exist_ok=True)
                writer = pq.ParquetWriter(path, table.schema, compression="snappy")
                written.append(str(path.relative_to(root)))
            writer.write_table(table)
            row = {"episode_index": i, "tasks": [e["task"]], "length": n, "data/chunk_index": chunk, "data/file_index": file,
                   "dataset_from_index": total, "dataset_to_index": total + n,
                   "meta/episodes/chunk_index": 0, "meta/episodes/file_index": 0, "source": Path(e["source"]).name}
            for k in features:
                for stat, v in _stats(np.asarray(cols[k])).items():
                    row[f"stats/{k}/{stat}"] = v
                all_cols[k].append(np.asarray(cols[k]))
            episode_rows.append(row)
            total += n
            in_file += n
    finally:
        if writer is not None:
            writer.close()
    meta = root / "meta"
    (meta / "episodes/chunk-000").mkdir(parents=True, exist_ok=True)
    pq.write_table(pa.Table.from_pylist(episode_rows), meta / "episodes/chunk-000/file-000.parquet")
    pd.DataFrame({"task_index": list(tasks.values())}, index=pd.Index(list(tasks), name="task")).to_parquet(meta / "tasks.parquet")
    pd.DataFrame({"subtask_index": list(subtasks.values())}, index=pd.Index(list(subtasks), name="subtask")).to_parquet(
        meta / "subtasks.parquet"
    )
    stats = {k: _stats(np.concatenate(v)) for k, v in all_cols.items()}
    (meta / "stats.json").write_text(json.dumps(stats, indent=2))
    info = {
        "codebase_version": CODEBASE_VERSION,
        "robot_type": robot_type or ("human_demonstrator" if eps[0]["kind"] == "demonstration" else "kuka_youbot"),
        "total_episodes": len(eps),
        "total_frames": total,
        "total_tasks": len(tasks),
        "chunks_size": CHUNKS_SIZE,
        "data_files_size_in_mb": DATA_FILE_SIZE_MB,
        "video_files_size_in_mb": 200,
        "fps": fps,
        "splits": {"train": f"0:{len(eps)}"},
        "data_path": "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
        "video_path": None,
        "features": features,
        "primitives": PRIMITIVES,
    }
    (meta / "info.json").write_text(json.dumps(info, indent=4))
    return {"root": str(root), "episodes": len(eps), "frames": total, "fps": fps, "tasks": list(tasks),
            "subtasks": len(subtasks), "files": written, "seconds": time.perf_counter() - t0,
            "source_frames": [e["source_frames"] for e in eps]}


def main(argv: list[str] | None = None) -> int:
    """The command line (see the module docs)."""
    ap = argparse.ArgumentParser(prog="python -m slhap.lerobot", description=__doc__.split("\n\n")[0])
    ap.add_argument("sources", nargs="+", help="MCAP files or folders of them")
    ap.add_argument("--out", required=True, help="the dataset's folder (new or empty)")
    ap.add_argument("--robot-type", help="info.json's robot_type (default: kuka_youbot, or human_demonstrator)")
    ap.add_argument("--video", action="store_true", help="rendered camera frames (not supported yet)")
    ap.add_argument("--json", action="store_true", help="print the report as JSON")
    a = ap.parse_args(argv)
    if a.video:
        print("error: --video: rendered camera frames are not supported yet", file=sys.stderr)
        return 2
    try:
        r = export(a.sources, a.out, a.robot_type)
    except ExportError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except ImportError as e:
        print(f"error: {e} (pip install pyarrow pandas)", file=sys.stderr)
        return 2
    if a.json:
        print(json.dumps(r, indent=2))
    else:
        print(f"wrote {r['root']}: {r['episodes']} episodes, {r['frames']} frames at {r['fps']} fps, "
              f"{len(r['tasks'])} tasks, {r['subtasks']} subtasks, {len(r['files'])} data files, in {r['seconds']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
