"""Issue 22: LeRobot datasets exported by `slhap export lerobot`, checked with pyarrow and
PyPI's mcap reader (LeRobot itself, which pulls torch, runs in env_py/bench/check_lerobot.py).

Three datasets: human demonstrations, a youBot execution recorded by the Python API's
`slhap.validate`, and Gymnasium `RecordMcap` episodes. Each must have the v3.0 layout; data
columns with the types and shapes info.json declares; per episode as many rows as its MCAP
file has frames (a demonstration: the frame grid of its /tf samples, with exactly the /tf
samples' frames marked seen; an execution: one row per /youbot/joint_states sample; a
Gymnasium episode: one row per /agent/action); timestamps that rise by 1/fps from 0;
contiguous indices matching meta/episodes; stats.json equal to the statistics of the written
data; tasks and subtasks that resolve; the ground-truth labels of a demonstration on its
primitives' spans. With `--video`, the Gymnasium episodes' rendered frames: one AV1 file per
episode that PyAV decodes to one frame per row at the rows' timestamps, each close to the frame
rendered afresh at that time, with LeRobot's video info, episode keys and per-channel stats, and
the same bytes from a second export. A
mixed export, a non-empty folder and a bad `--video-size` are refused with the file or argument
named.

Usage: test_lerobot.py SLHAP ART DEMOS_DIR EXECUTION.mcap EPISODES_DIR
"""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
from mcap.reader import make_reader

slhap_bin, art = sys.argv[1], Path(sys.argv[2])
sources = {"demonstrations": Path(sys.argv[3]), "execution": Path(sys.argv[4]), "gym": Path(sys.argv[5])}
python = sys.executable
art.mkdir(parents=True, exist_ok=True)
for stale in ("demonstrations", "execution", "gym", "mixed", "video", "video_again", "bad_video"):
    shutil.rmtree(art / stale, ignore_errors=True)
PRIMITIVES = ["PickUpNut", "PutDownNut", "Screw", "Unscrew", "PickUpTire", "PutDownTire", "Hang", "Unhang"]


def export(name, src, *extra, ok=True):
    out = art / name
    done = subprocess.run([slhap_bin, "export", "lerobot", str(src), *map(str, extra), "--out", str(out), "--python", python, "--json"],
                          capture_output=True, text=True)
    if not ok:
        return done
    assert done.returncode == 0, (name, done.stdout[-2000:], done.stderr[-2000:])
    return out, json.loads(done.stdout)


def mcap_counts(path):
    with open(path, "rb") as f:
        r = make_reader(f)
        s = r.get_summary()
        by_topic = {c.topic: s.statistics.channel_message_counts.get(cid, 0) for cid, c in s.channels.items()}
        tf_times = [m.log_time / 1e9 for _, _, m in r.iter_messages(topics=["/tf"])]
    with open(path, "rb") as f:
        truth = [json.loads(m.data) for _, _, m in make_reader(f).iter_messages(topics=["/ground_truth/primitives"])]
    return by_topic, np.array(tf_times), truth


def arrow_type_ok(t, ft):
    import pyarrow as pa

    base = {"float32": pa.float32(), "int64": pa.int64(), "bool": pa.bool_()}[ft["dtype"]]
    if ft["shape"] == [1]:
        return t == base
    return pa.types.is_fixed_size_list(t) and t.list_size == ft["shape"][0] and t.value_type == base


def check(name, root, files):
    info = json.loads((root / "meta/info.json").read_text())
    assert info["codebase_version"] == "v3.0"
    fps = info["fps"]
    data_files = sorted((root / "data").glob("chunk-*/file-*.parquet"))
    assert data_files, "no data files"
    data = pq.read_table(data_files)
    videos = {k: ft for k, ft in info["features"].items() if ft["dtype"] == "video"}
    features = {k: ft for k, ft in info["features"].items() if ft["dtype"] != "video"}
    assert set(data.column_names) == set(features), (set(data.column_names) ^ set(features))
    for k, ft in features.items():
        assert arrow_type_ok(data.schema.field(k).type, ft), (name, k, data.schema.field(k).type, ft)
    assert data.num_rows == info["total_frames"]
    eps = pq.read_table(sorted((root / "meta/episodes").glob("chunk-*/file-*.parquet"))).to_pylist()
    assert len(eps) == info["total_episodes"] == len(files)
    tasks = pq.read_table(root / "meta/tasks.parquet").to_pydict()
    subtasks = pq.read_table(root / "meta/subtasks.parquet").to_pydict()
    assert tasks["task_index"] == list(range(len(tasks["task"]))) and info["total_tasks"] == len(tasks["task"])
    col = {k: np.asarray(data.column(k).to_pylist() if features[k]["shape"] != [1] else data.column(k).to_numpy(zero_copy_only=False))
           for k in features}
    assert (col["index"] == np.arange(data.num_rows)).all()
    assert col["task_index"].max() < len(tasks["task"]) and col["subtask_index"].max() < len(subtasks["subtask"])
    assert col["subtask_index"].min() >= 0
    for e, f in zip(eps, sorted(files)):
        a, b = e["dataset_from_index"], e["dataset_to_index"]
        assert e["source"] == f.name and e["length"] == b - a
        assert (col["episode_index"][a:b] == e["episode_index"]).all()
        ts = col["timestamp"][a:b]
        assert ts[0] == 0 and (np.diff(ts) > 0).all(), (name, f.name, "timestamps not rising")
        assert np.allclose(ts, col["frame_index"][a:b] / fps, atol=1e-4)
        assert all(t in tasks["task"] for t in e["tasks"]) and e["tasks"][0]
        counts, tf_times, truth = mcap_counts(f)
        rows = b - a
        if name == "demonstrations":
            grid = int(round((tf_times[-1] - tf_times[0]) * fps)) + 1
            assert rows == grid, (f.name, rows, grid)
            seen = col["observation.visible"][a:b].max(axis=1) > 0
            assert seen.sum() == counts["/tf"], (f.name, seen.sum(), counts["/tf"])
            t = col["timestamp"][a:b] + tf_times[0]
            labels = col["ground_truth.primitive"][a:b]
            for g in truth:
                inside = (t >= g["start"] + 0.02) & (t < g["end"] - 0.02)
                assert (labels[inside] == PRIMITIVES.index(g["primitive"])).all(), (f.name, g["primitive"])
            assert set(np.unique(labels)) - {-1} == {PRIMITIVES.index(g["primitive"]) for g in truth}
        elif name == "execution":
            assert rows == counts["/youbot/joint_states"], (f.name, rows, counts["/youbot/joint_states"])
        else:
            assert rows == counts["/agent/action"], (f.name, rows, counts["/agent/action"])
    stats = json.loads((root / "meta/stats.json").read_text())
    for k in features:
        x = col[k].reshape(data.num_rows, -1).astype(np.float64)
        s = stats[k]
        assert s["count"] == [data.num_rows], (k, s["count"])
        for stat, v in (("min", x.min(0)), ("max", x.max(0)), ("mean", x.mean(0)), ("std", x.std(0)), ("q50", np.quantile(x, 0.5, axis=0))):
            assert np.allclose(s[stat], v, rtol=1e-5, atol=1e-6), (name, k, stat)
    for k, ft in videos.items():
        check_video(root, info, k, ft, eps, col["timestamp"], stats[k])
    print(f"{name}: {len(eps)} episodes, {data.num_rows} rows at {fps} fps, {len(features)} features, {len(videos)} videos, "
          f"{len(tasks['task'])} tasks, {len(subtasks['subtask'])} subtasks: layout, types, rows, timestamps and stats agree")


def check_video(root, info, key, ft, eps, timestamps, stats):
    import av
    from slhap import _native

    h, w, c = ft["shape"]
    assert c == 3 and ft["info"]["video.codec"] == "av1" and ft["info"]["video.fps"] == info["fps"], ft
    assert (ft["info"]["video.height"], ft["info"]["video.width"]) == (h, w), ft
    assert np.array(stats["mean"]).shape == (3, 1, 1) and stats["count"] == [info["total_frames"]], stats
    assert (np.array(stats["min"]) <= np.array(stats["mean"])).all() and (np.array(stats["mean"]) <= np.array(stats["max"])).all()
    for e in eps:
        path = root / info["video_path"].format(video_key=key, chunk_index=e[f"videos/{key}/chunk_index"],
                                                file_index=e[f"videos/{key}/file_index"])
        assert abs(e[f"videos/{key}/to_timestamp"] - e[f"videos/{key}/from_timestamp"] - e["length"] / info["fps"]) < 1e-9
        with av.open(str(path)) as f:
            frames = [(float(fr.time), fr.to_ndarray(format="rgb24")) for fr in f.decode(video=0)]
        a, b = e["dataset_from_index"], e["dataset_to_index"]
        assert len(frames) == b - a, (path, len(frames), b - a)
        assert np.allclose([t for t, _ in frames], timestamps[a:b] + e[f"videos/{key}/from_timestamp"], atol=1e-4), path
        # Frame k shows the state at row k: it is near the same state rendered afresh (AV1 is
        # lossy) and farther from the other end of the episode (the robot moved).
        source = next(p for p in sources["gym"].glob("*.mcap") if p.name == e["source"])
        t0 = _native.recording_arrays(str(source))["observation_time"][0]
        fresh = _native.RecordingRenderer(str(source), w, h).render(np.array([t0 + timestamps[a + 0], t0 + timestamps[b - 1]]))
        near = np.abs(frames[-1][1].astype(float) - fresh[1]).mean()
        far = np.abs(frames[-1][1].astype(float) - fresh[0]).mean()
        assert near < 6 and near < far, (path, near, far)
        print(f"  {path.relative_to(root)}: {len(frames)} frames {w}x{h}, last frame {near:.1f} from its fresh render "
              f"(the first frame's: {far:.1f}) in mean absolute level")


for name, src in sources.items():
    files = [src] if src.is_file() else sorted(src.glob("*.mcap"))
    root, report = export(name, src)
    assert report["episodes"] == len(files), (name, report["episodes"], len(files))
    check(name, root, files)

root, report = export("video", sources["gym"], "--video", "--video-size", "96x72")
assert len(report["videos"]) == report["episodes"], report
check("video", root, sorted(sources["gym"].glob("*.mcap")))
again, _ = export("video_again", sources["gym"], "--video", "--video-size", "96x72")
tree = sorted(p.relative_to(root) for p in root.rglob("*") if p.is_file())
assert tree == sorted(p.relative_to(again) for p in again.rglob("*") if p.is_file()), "a second export wrote other files"
for rel in tree:
    assert (root / rel).read_bytes() == (again / rel).read_bytes(), f"{rel}: a second export wrote other bytes"
print(f"video: a second export gave the same bytes in all {len(tree)} files")
bad_size = export("bad_video", sources["gym"], "--video", "--video-size", "95x72", ok=False)
assert bad_size.returncode == 2 and "--video-size 95x72" in bad_size.stderr, bad_size.stderr[-500:]

bad = export("demonstrations", sources["gym"], ok=False)
assert bad.returncode == 2 and "not empty" in bad.stderr, bad.stderr[-500:]
mixed = export("mixed", sources["gym"], sources["execution"].parent if sources["execution"].is_file() else sources["execution"],
               sources["demonstrations"], ok=False)
assert mixed.returncode == 2 and ".mcap" in mixed.stderr and "kind" in mixed.stderr, mixed.stderr[-500:]
print("lerobot: all checks passed")
