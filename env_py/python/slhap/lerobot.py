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
count, q01-q99) over the written data.

``--video`` adds ``observation.images.scene``: each frame rendered from the recording (its
attached scene put in the recorded state: objects, hand, the youBot's joints) by the CPU ray
caster from the Gymnasium envs' camera, ``--video-size`` pixels (default 320x240), encoded
as LeRobot encodes (AV1 by libsvtav1 through PyAV, yuv420p, ``g`` 2, ``crf`` 30), one file per
episode at ``videos/observation.images.scene/chunk-CCC/file-FFF.mp4``. Its stats are per
channel in [0, 1] (shape 3 x 1 x 1 as LeRobot's): min, max, mean and std over every frame,
quantiles over up to 100 frames per episode (the dataset's: the episodes' weighted by frames,
as LeRobot aggregates them).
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
#: The rendered frames' feature, LeRobot's video path, encoder and its options (LeRobot's defaults).
VIDEO_KEY = "observation.images.scene"
VIDEO_PATH = "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4"
VIDEO_CODEC = "libsvtav1"
VIDEO_OPTIONS = {"g": "2", "crf": "30"}
#: Frames rendered per call into the extension (the progress bar's step).
_RENDER_BATCH = 32
#: Frames per episode that the image quantiles are computed over.
_QUANTILE_FRAMES = 100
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
    ``columns`` (feature -> array, one row per frame), ``names`` (feature -> names) and
    ``times`` (each frame's time on the recording's clock, s)."""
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
        frame_times = t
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
        frame_times = times
    else:
        raise ExportError(f"{label}: a {r['kind']} recording: expected a demonstration or an episode")
    n = len(subtasks)
    for k, v in cols.items():
        if len(v) != n:
            raise ExportError(f"{label}: {k} has {len(v)} rows for {n} frames")
    kind = "demonstration" if r["kind"] == "demonstration" else "youbot"
    return {"kind": kind, "fps": fps, "task": task, "subtasks": subtasks, "columns": cols, "names": names,
            "source": label, "source_frames": int(len(r["frame_time"])), "times": np.asarray(frame_times, dtype=np.float64)}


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


def video_size(text: str) -> tuple[int, int]:
    """``WIDTHxHEIGHT`` as (width, height): even numbers from 2 to 4096 (yuv420p)."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ExportError(f"--video-size {text}: expected WIDTHxHEIGHT, such as 320x240") from None
    if not all(2 <= v <= 4096 and v % 2 == 0 for v in (w, h)):
        raise ExportError(f"--video-size {text}: expected even widths and heights from 2 to 4096")
    return w, h


class _ImageStats:
    """Per-channel statistics of uint8 RGB frames as LeRobot's, in [0, 1]: exact min, max, mean
    and std over every frame added, quantiles over the frames at ``sample`` indices."""

    def __init__(self, frames: int):
        self.lo = np.full(3, np.inf)
        self.hi = np.full(3, -np.inf)
        self.sum = np.zeros(3)
        self.sq = np.zeros(3)
        self.sample = set(np.linspace(0, frames - 1, min(frames, _QUANTILE_FRAMES)).round().astype(int).tolist())
        self.kept: list[np.ndarray] = []
        self.frames = 0
        self.pixels = 0

    def add(self, imgs: np.ndarray, first: int) -> None:
        x = imgs.reshape(-1, 3).astype(np.float64) / 255.0
        self.pixels += len(x)
        self.lo = np.minimum(self.lo, x.min(0))
        self.hi = np.maximum(self.hi, x.max(0))
        self.sum += x.sum(0)
        self.sq += (x * x).sum(0)
        self.frames += len(imgs)
        for k, img in enumerate(imgs):
            if first + k in self.sample:
                self.kept.append(img.reshape(-1, 3))

    def result(self) -> dict[str, list]:
        mean = self.sum / self.pixels
        std = np.sqrt(np.maximum(self.sq / self.pixels - mean * mean, 0.0))
        kept = np.concatenate(self.kept).astype(np.float64) / 255.0
        qs = np.quantile(kept, list(QUANTILES.values()), axis=0)
        s = {"min": self.lo, "max": self.hi, "mean": mean, "std": std}
        s.update({k: q for k, q in zip(QUANTILES, qs)})
        out = {k: np.asarray(v).reshape(3, 1, 1).tolist() for k, v in s.items()}
        out["count"] = [self.frames]
        return out


def _merge_image_stats(per_episode: list[dict[str, list]]) -> dict[str, list]:
    """The dataset's image stats from its episodes': min of mins, max of maxes, the pooled mean
    and std, quantiles weighted by frames (LeRobot's aggregation)."""
    n = np.array([e["count"][0] for e in per_episode], dtype=np.float64)
    arr = {k: np.array([e[k] for e in per_episode], dtype=np.float64) for k in per_episode[0] if k != "count"}
    w = (n / n.sum()).reshape(-1, 1, 1, 1)
    mean = (arr["mean"] * w).sum(0)
    var = ((arr["std"] ** 2 + (arr["mean"] - mean) ** 2) * w).sum(0)
    out = {"min": arr["min"].min(0), "max": arr["max"].max(0), "mean": mean, "std": np.sqrt(var)}
    out.update({k: (arr[k] * w).sum(0) for k in QUANTILES})
    res = {k: v.tolist() for k, v in out.items()}
    res["count"] = [int(n.sum())]
    return res


def _write_video(source: str, times: np.ndarray, fps: int, size: tuple[int, int], path: Path, bar) -> dict[str, list]:
    """Renders the recording ``source`` at ``times`` and encodes the frames into ``path``; the
    frames' stats."""
    try:
        import av
    except ImportError as e:
        raise ExportError(f"--video needs PyAV ({e}): pip install av") from None
    # SVT-AV1 prints its configuration at info level; errors only.
    os.environ.setdefault("SVT_LOG", "1")
    renderer = _native.RecordingRenderer(source, size[0], size[1])
    stats = _ImageStats(len(times))
    path.parent.mkdir(parents=True, exist_ok=True)
    with av.open(str(path), "w") as out:
        stream = out.add_stream(VIDEO_CODEC, fps, options=dict(VIDEO_OPTIONS))
        stream.pix_fmt = "yuv420p"
        stream.width, stream.height = size
        for first in range(0, len(times), _RENDER_BATCH):
            imgs = renderer.render(np.ascontiguousarray(times[first:first + _RENDER_BATCH]))
            stats.add(imgs, first)
            for img in imgs:
                for packet in stream.encode(av.VideoFrame.from_ndarray(img, format="rgb24")):
                    out.mux(packet)
            bar.update(len(imgs))
        for packet in stream.encode():
            out.mux(packet)
    return stats.result()


def _video_info(path: Path) -> dict[str, Any]:
    """``info.json``'s video info of the file at ``path``, read back as LeRobot reads it."""
    import av

    with av.open(str(path)) as c:
        v = c.streams.video[0]
        return {"video.height": v.height, "video.width": v.width, "video.codec": v.codec_context.codec.canonical_name,
                "video.pix_fmt": v.pix_fmt, "video.is_depth_map": False, "video.fps": int(v.base_rate),
                "video.channels": 3, "has_audio": False}


def export(sources: Iterable[str | os.PathLike], out: str | os.PathLike, robot_type: str | None = None,
           video: bool = False, size: tuple[int, int] = (320, 240), quiet: bool = True) -> dict[str, Any]:
    """Writes the recordings ``sources`` (files or folders) as a LeRobot dataset at ``out``;
    with ``video``, rendered frames of ``size`` (width, height) as ``observation.images.scene``
    (a progress bar on stderr unless ``quiet``).

    Returns ``{"root", "episodes", "frames", "fps", "tasks", "subtasks", "files", "videos",
    "seconds", "video_seconds"}``.
    Raises :class:`ExportError` naming the file when a source cannot be read or does not match
    the first one's kind, rate or features."""
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    t0 = time.perf_counter()
    if video:
        video_size(f"{size[0]}x{size[1]}")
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
    videos: list[str] = []
    video_seconds = 0.0
    image_stats: dict[str, list] | None = None
    video_info: dict[str, Any] | None = None
    if video:
        from tqdm import tqdm

        tv = time.perf_counter()
        per_episode = []
        with tqdm(total=total, desc="rendering", unit="frame", disable=quiet, file=sys.stderr) as bar:
            for i, (e, row) in enumerate(zip(eps, episode_rows)):
                c, f = divmod(i, CHUNKS_SIZE)
                rel = VIDEO_PATH.format(video_key=VIDEO_KEY, chunk_index=c, file_index=f)
                st = _write_video(e["source"], e["times"], fps, size, root / rel, bar)
                videos.append(rel)
                per_episode.append(st)
                row.update({f"videos/{VIDEO_KEY}/chunk_index": c, f"videos/{VIDEO_KEY}/file_index": f,
                            f"videos/{VIDEO_KEY}/from_timestamp": 0.0, f"videos/{VIDEO_KEY}/to_timestamp": row["length"] / fps})
                for stat, v in st.items():
                    row[f"stats/{VIDEO_KEY}/{stat}"] = v
        image_stats = _merge_image_stats(per_episode)
        video_info = _video_info(root / videos[0])
        video_seconds = time.perf_counter() - tv
    meta = root / "meta"
    (meta / "episodes/chunk-000").mkdir(parents=True, exist_ok=True)
    pq.write_table(pa.Table.from_pylist(episode_rows), meta / "episodes/chunk-000/file-000.parquet")
    pd.DataFrame({"task_index": list(tasks.values())}, index=pd.Index(list(tasks), name="task")).to_parquet(meta / "tasks.parquet")
    pd.DataFrame({"subtask_index": list(subtasks.values())}, index=pd.Index(list(subtasks), name="subtask")).to_parquet(
        meta / "subtasks.parquet"
    )
    stats = {k: _stats(np.concatenate(v)) for k, v in all_cols.items()}
    if image_stats is not None:
        stats[VIDEO_KEY] = image_stats
        features[VIDEO_KEY] = {"dtype": "video", "shape": [size[1], size[0], 3], "names": ["height", "width", "channels"],
                               "info": video_info}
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
        "video_path": VIDEO_PATH if video else None,
        "features": features,
        "primitives": PRIMITIVES,
    }
    (meta / "info.json").write_text(json.dumps(info, indent=4))
    return {"root": str(root), "episodes": len(eps), "frames": total, "fps": fps, "tasks": list(tasks),
            "subtasks": len(subtasks), "files": written, "videos": videos, "seconds": time.perf_counter() - t0,
            "video_seconds": video_seconds,
            "source_frames": [e["source_frames"] for e in eps]}


def main(argv: list[str] | None = None) -> int:
    """The command line (see the module docs)."""
    ap = argparse.ArgumentParser(prog="python -m slhap.lerobot", description=__doc__.split("\n\n")[0])
    ap.add_argument("sources", nargs="+", help="MCAP files or folders of them")
    ap.add_argument("--out", required=True, help="the dataset's folder (new or empty)")
    ap.add_argument("--robot-type", help="info.json's robot_type (default: kuka_youbot, or human_demonstrator)")
    ap.add_argument("--video", action="store_true", help="also render every frame and write the videos (AV1, PyAV)")
    ap.add_argument("--video-size", default="320x240", help="rendered frame size WIDTHxHEIGHT (default 320x240)")
    ap.add_argument("--json", action="store_true", help="print the report as JSON")
    a = ap.parse_args(argv)
    try:
        r = export(a.sources, a.out, a.robot_type, a.video, video_size(a.video_size), quiet=a.json)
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
              f"{len(r['tasks'])} tasks, {r['subtasks']} subtasks, {len(r['files'])} data files, "
              f"{len(r['videos'])} videos, in {r['seconds']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
