"""Loads exported datasets with LeRobot itself and iterates every frame.

    python env_py/bench/check_lerobot.py DATASET_DIR... [--video-backend pyav]

For each folder written by ``slhap export lerobot`` (or ``python -m slhap.lerobot``),
``lerobot``'s ``LeRobotDataset(repo_id, root=DIR)`` loads it; every frame is read through
``dataset[i]`` and must have each feature of ``info.json`` with its shape, a task string that
is one of the dataset's tasks, and a subtask string; a ``torch.utils.data.DataLoader`` then
batches the dataset once. A video feature (``--video``) arrives as LeRobot gives it, a float
image (channels, height, width) in [0, 1], decoded by ``--video-backend`` (default ``pyav``:
``torchcodec`` needs FFmpeg's shared libraries on the machine). Run it in a venv made from PyPI (``pip install lerobot``: it pulls
torch, so it is not part of the test command); it does not need the ``slhap`` package.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import torch
from lerobot.datasets.lerobot_dataset import CODEBASE_VERSION, LeRobotDataset


def check(root: Path, video_backend: str = "pyav") -> dict:
    info = json.loads((root / "meta/info.json").read_text())
    assert info["codebase_version"] == CODEBASE_VERSION, (info["codebase_version"], CODEBASE_VERSION)
    t = time.perf_counter()
    ds = LeRobotDataset(f"slhap/{root.name}", root=root, video_backend=video_backend)
    tasks = set(ds.meta.tasks.index)
    subtasks = set(ds.meta.subtasks.index) if ds.meta.subtasks is not None else set()
    assert len(ds) == info["total_frames"], (len(ds), info["total_frames"])
    assert ds.num_episodes == info["total_episodes"]
    seen_tasks, seen_subtasks = set(), set()
    for i in range(len(ds)):
        item = ds[i]
        for key, ft in info["features"].items():
            value = item[key]
            shape = tuple(value.shape) if value.ndim else (1,)
            if ft["dtype"] == "video":
                h, w, c = ft["shape"]
                assert shape == (c, h, w), (i, key, shape, ft["shape"])
                assert 0.0 <= float(value.min()) and float(value.max()) <= 1.0, (i, key)
            else:
                assert shape == tuple(ft["shape"]), (i, key, shape, ft["shape"])
        assert item["task"] in tasks, (i, item["task"])
        assert item["subtask"] in subtasks, (i, item["subtask"])
        assert int(item["index"]) == i
        seen_tasks.add(item["task"])
        seen_subtasks.add(item["subtask"])
    loader = torch.utils.data.DataLoader(ds, batch_size=256, shuffle=False)
    batches = sum(1 for _ in loader)
    first = ds[0]
    return {
        "root": str(root),
        "episodes": ds.num_episodes,
        "frames": len(ds),
        "fps": ds.fps,
        "features": {k: list(v["shape"]) for k, v in info["features"].items()},
        "tasks": sorted(seen_tasks),
        "subtasks": len(seen_subtasks),
        "batches": batches,
        "first_frame": {k: (v.tolist() if hasattr(v, "tolist") and getattr(v, "ndim", 0) <= 1 and v.numel() <= 8 else str(getattr(v, "shape", v)))
                        for k, v in first.items()},
        "seconds": round(time.perf_counter() - t, 1),
    }


if __name__ == "__main__":
    args = sys.argv[1:]
    backend = "pyav"
    if "--video-backend" in args:
        k = args.index("--video-backend")
        if k + 1 >= len(args):
            sys.exit("--video-backend: expected pyav or torchcodec")
        backend = args[k + 1]
        del args[k:k + 2]
    if not args:
        sys.exit(__doc__)
    for d in args:
        print(json.dumps(check(Path(d), backend), indent=2))
    print("every frame of every dataset loaded by LeRobotDataset with its features' shapes and task strings")
