"""Generation and primitive identification on a Ray cluster.

    python -m slhap.distributed generate --plans main1,main2 --users 1000 --seed S --out DIR \\
        [--scene SCENE] [--address ADDR] [--workers N]
    python -m slhap.distributed identify DIR... [--variant abcde-density] [--address ADDR]
    python -m slhap.distributed bench [--plans main1,main2] [--users 8]

``generate`` shards a dataset by (plan, user) over Ray tasks. Each task runs the Rust
demonstrator through the extension module and returns the recording's bytes; the driver writes
each file under the name ``slhap generate`` gives it, with the same bytes for the same seed
whatever the number of workers. A file is written whole (to a hidden temporary name, then
renamed) once its task has returned, so a worker lost mid-task (Ray retries the task, up to
``--retries`` times) or a stopped driver never leaves a partial or duplicate file.

``identify`` maps primitive identification over the users (seed 001 identifies each user
independently) and gathers Table I, identical to ``slhap identify DIR``.

``bench`` times ``generate`` on one worker, then on every core, in one command, and prints the
speed-up and Ray's overhead per task.

Without ``--address`` a local Ray cluster of ``--workers`` CPUs (default: every core) is
started for the run; with one (``auto``, or ``ray://HOST:10001``) the run joins that cluster.
Plans and scene files travel with the tasks as text, so workers on other machines need only
the ``slhap`` package. Each task uses one core (``RAYON_NUM_THREADS=1``: in the environment of a
local cluster's raylet, in the runtime env of a joined cluster).

``SLHAP_TEST_KILL_ONCE=DIR`` is a test hook: the first task to finish creates ``DIR/killed`` and
kills its worker process before it returns, so that Ray must retry it.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import time
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np

from . import _native

#: The test hook's environment variable (see the module docs).
KILL_ONCE = "SLHAP_TEST_KILL_ONCE"


def _ray():
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise RuntimeError("slhap.distributed needs Ray: pip install 'ray>=2.40' tqdm") from e
    return ray


def _connect(address: str | None, workers: int | None) -> float:
    """Starts (no address) or joins a Ray cluster for this run; returns the seconds it took."""
    ray = _ray()
    env = {"RAYON_NUM_THREADS": "1"}
    if os.environ.get(KILL_ONCE):
        env[KILL_ONCE] = os.environ[KILL_ONCE]
    t = time.perf_counter()
    if address:
        ray.init(address=address, runtime_env={"env_vars": env}, log_to_driver=False)
    else:
        # A local cluster's workers inherit the environment of the raylet that ray.init starts:
        # with the variables set there instead of in a runtime env, the workers Ray starts ahead
        # are the ones the tasks use (overhead per task 0.15 s -> 0.05 s here). The driver's own
        # environment is restored once the cluster runs.
        env.setdefault("RAY_USAGE_STATS_ENABLED", os.environ.get("RAY_USAGE_STATS_ENABLED", "0"))
        saved = {k: os.environ.get(k) for k in env}
        os.environ.update(env)
        try:
            n = workers or os.cpu_count() or 1
            ray.init(address="local", num_cpus=n, include_dashboard=False, log_to_driver=False)
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
    return time.perf_counter() - t


def _maybe_die() -> None:
    """The test hook: kills this worker process once per marker folder."""
    folder = os.environ.get(KILL_ONCE)
    if not folder:
        return
    try:
        fd = os.open(os.path.join(folder, "killed"), os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return
    os.write(fd, str(os.getpid()).encode())
    os.close(fd)
    os._exit(1)


def _generate_task(job: dict[str, Any], seed: int, scene: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
    t = time.perf_counter()
    data, info = _native.generate_job(
        job["source"], job["text"], job["user"], seed, scene["scene"], scene["scene_text"], scene["scene_files"]
    )
    info["task_seconds"] = time.perf_counter() - t
    _maybe_die()
    # As a NumPy array the bytes travel out of band: the driver reads them from the object
    # store's shared memory without a copy.
    return np.frombuffer(data, dtype=np.uint8), info


def _identify_task(user: str, files: list[tuple[str, bytes]], variant: str) -> dict[str, Any]:
    t = time.perf_counter()
    r = json.loads(_native.identify_job(user, files, variant))
    r["task_seconds"] = time.perf_counter() - t
    _maybe_die()
    return r


def _write_whole(path: Path, data: Any) -> None:
    """Writes ``data`` (bytes or a buffer) to ``path`` so that ``path`` is either absent or complete."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.part")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def _gather(refs: dict[Any, Any], on_result: Callable[[Any, Any], None], label: str, quiet: bool) -> None:
    """Waits for every task of ``refs`` (ref -> key) and calls ``on_result(key, value)`` as each
    finishes, with a progress bar."""
    ray = _ray()
    from tqdm import tqdm

    pending = dict(refs)
    with tqdm(total=len(pending), desc=label, unit="file" if label == "generating" else "user", disable=quiet, file=sys.stderr) as bar:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                key = pending.pop(ref)
                on_result(key, ray.get(ref))
                bar.update(1)


def generate(
    plans: Iterable[str],
    users: int,
    seed: int,
    out: str | os.PathLike,
    scene: str | None = None,
    address: str | None = None,
    workers: int | None = None,
    retries: int = 3,
    quiet: bool = False,
) -> dict[str, Any]:
    """Generates ``users`` demonstrations of each plan into ``out`` on Ray (see the module docs).

    Returns ``{"files": [...], "wall_seconds", "ray_init_seconds", "task_seconds", "workers",
    "overhead_per_task"}``; ``files`` in ``slhap generate``'s order, each with ``file``, ``plan``,
    ``user``, ``seconds``, ``primitives``, ``corrections``, ``bytes``.
    """
    if retries < 0:
        raise ValueError(f"retries={retries}: expected 0 or more")
    spec = _native.generation_jobs(list(plans), users, scene)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ray = _ray()
    t0 = time.perf_counter()
    init = _connect(address, workers)
    try:
        cpus = int(ray.cluster_resources().get("CPU", 1))
        task = ray.remote(num_cpus=1, max_retries=retries)(_generate_task)
        scene_spec = {k: spec[k] for k in ("scene", "scene_text", "scene_files")}
        scene_ref = ray.put(scene_spec)
        refs = {task.remote(job, seed, scene_ref): i for i, job in enumerate(spec["jobs"])}
        reports: dict[int, dict[str, Any]] = {}

        def write(i: int, result: tuple[bytes, dict[str, Any]]) -> None:
            data, info = result
            _write_whole(out / spec["jobs"][i]["file"], data)
            reports[i] = info

        t1 = time.perf_counter()
        _gather(refs, write, "generating", quiet)
        run = time.perf_counter() - t1
    finally:
        ray.shutdown()
    files = [reports[i] for i in range(len(spec["jobs"]))]
    busy = sum(f["task_seconds"] for f in files)
    return {
        "files": files,
        "wall_seconds": time.perf_counter() - t0,
        "ray_init_seconds": init,
        "task_seconds": busy,
        "workers": cpus,
        "overhead_per_task": (cpus * run - busy) / len(files),
    }


def identify(
    paths: Iterable[str | os.PathLike],
    variant: str = "abcde-density",
    address: str | None = None,
    workers: int | None = None,
    retries: int = 3,
    quiet: bool = False,
) -> dict[str, Any]:
    """Identifies the primitives of every user's recordings under ``paths`` on Ray and gathers
    Table I. Returns ``{"variant", "table", "text", "users", "unreconciled", "wall_seconds",
    "workers"}``: ``table`` is ``slhap identify --json``'s, ``text`` its printed table."""
    groups = _native.recording_users([str(p) for p in paths])
    ray = _ray()
    t0 = time.perf_counter()
    _connect(address, workers)
    try:
        cpus = int(ray.cluster_resources().get("CPU", 1))
        task = ray.remote(num_cpus=1, max_retries=retries)(_identify_task)
        refs = {}
        for i, (user, labels) in enumerate(groups):
            files = [(label, Path(label).read_bytes()) for label in labels]
            refs[task.remote(user, files, variant)] = i
        results: dict[int, dict[str, Any]] = {}
        _gather(refs, results.__setitem__, "identifying", quiet)
    finally:
        ray.shutdown()
    users = [results[i] for i in range(len(groups))]
    missing = [u["user"] for u in users if u["evaluation"] is None]
    if missing:
        raise RuntimeError(f"identification returned no evaluation for {', '.join(missing)}")
    text, table = _native.identification_table([json.dumps(u["evaluation"]) for u in users])
    return {
        "variant": variant,
        "table": json.loads(table),
        "text": text,
        "users": users,
        "unreconciled": [x for u in users for x in u["unreconciled"]],
        "wall_seconds": time.perf_counter() - t0,
        "workers": cpus,
    }


def _print_generated(report: dict[str, Any], out: Path) -> None:
    print(f"{'file':<28} {'user':>5} {'seconds':>8} {'prims':>6} {'corr':>6} {'bytes':>10}")
    for f in report["files"]:
        print(f"{f['file']:<28} {f['user']:>5} {f['seconds']:>8.1f} {f['primitives']:>6} {f['corrections']:>6} {f['bytes']:>10}")
    files = report["files"]
    seconds = sum(f["seconds"] for f in files)
    print(
        f"{len(files)} files in {out}, {seconds / 60:.1f} min of demonstration, "
        f"{sum(f['bytes'] for f in files) / 1e6:.1f} MB; {report['wall_seconds']:.1f} s wall on {report['workers']} "
        f"Ray workers = {seconds / report['wall_seconds']:.0f}x real time (Ray start {report['ray_init_seconds']:.1f} s, "
        f"overhead {report['overhead_per_task']:.2f} s per task)"
    )


def _bench(a: argparse.Namespace) -> dict[str, Any]:
    import tempfile

    cores = os.cpu_count() or 1
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in sorted({1, a.workers or cores}):
            r = generate(a.plans, a.users, a.seed, Path(tmp) / f"w{n}", a.scene, None, n, quiet=a.json)
            run = r["wall_seconds"] - r["ray_init_seconds"]
            rows.append({"workers": n, "wall_seconds": r["wall_seconds"], "run_seconds": run,
                         "ray_init_seconds": r["ray_init_seconds"], "task_seconds": r["task_seconds"],
                         "overhead_per_task": r["overhead_per_task"], "files": len(r["files"])})
        base = rows[0]
        for row in rows:
            row["speedup"] = base["wall_seconds"] / row["wall_seconds"]
            row["speedup_run"] = base["run_seconds"] / row["run_seconds"]
        same = len({_digest(Path(tmp) / f"w{row['workers']}") for row in rows}) == 1
    return {"plans": a.plans, "users": a.users, "seed": a.seed, "rows": rows, "identical": same}


def _digest(folder: Path) -> str:
    import hashlib

    h = hashlib.sha256()
    for p in sorted(folder.iterdir()):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()


def main(argv: list[str] | None = None) -> int:
    """The command line (see the module docs)."""
    ap = argparse.ArgumentParser(prog="python -m slhap.distributed", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)

    def cluster(p: argparse.ArgumentParser) -> None:
        p.add_argument("--address", help="Ray cluster to join (default: start a local one)")
        p.add_argument("--workers", type=int, help="CPUs of the local cluster (default: every core)")
        p.add_argument("--retries", type=int, default=3, help="retries of a task whose worker is lost (default 3)")
        p.add_argument("--json", action="store_true", help="print JSON")

    g = sub.add_parser("generate", help="generate a dataset of narrated demonstrations")
    g.add_argument("--plans", required=True, type=lambda s: [p for p in s.split(",") if p], help="plans, comma-separated")
    g.add_argument("--users", type=int, default=9, help="synthetic users (1 to 1000)")
    g.add_argument("--seed", type=int, default=0, help="seed of the whole dataset")
    g.add_argument("--out", required=True, help="output folder")
    g.add_argument("--scene", help="scene file or builtin:NAME (default: the plan's own scene)")
    cluster(g)
    i = sub.add_parser("identify", help="identify primitives of recordings, per user, and print Table I")
    i.add_argument("paths", nargs="+", help="MCAP files or folders of them")
    i.add_argument("--variant", default="abcde-density", help="abc-length, abcd-length, abcd-density or abcde-density")
    cluster(i)
    b = sub.add_parser("bench", help="generation on one worker and on every core, timed in one run")
    b.add_argument("--plans", default=["main1", "main2"], type=lambda s: [p for p in s.split(",") if p])
    b.add_argument("--users", type=int, default=8)
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--scene")
    b.add_argument("--workers", type=int, help="the parallel run's workers (default: every core)")
    b.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    for name in ("workers", "users"):
        v = getattr(a, name, None)
        if v is not None and v < 1:
            ap.error(f"--{name} {v}: expected at least 1")
    try:
        # Ray prints its workers' and raylet's messages to stdout; they go to stderr, so that
        # stdout holds only the report.
        with contextlib.redirect_stdout(sys.stderr):
            if a.command == "generate":
                r = generate(a.plans, a.users, a.seed, a.out, a.scene, a.address, a.workers, a.retries, quiet=a.json)
            elif a.command == "identify":
                r = identify(a.paths, a.variant, a.address, a.workers, a.retries, quiet=a.json)
            else:
                r = _bench(a)
        if a.command == "generate":
            if a.json:
                print(json.dumps(r, indent=2))
            else:
                _print_generated(r, Path(a.out))
        elif a.command == "identify":
            if a.json:
                print(json.dumps({k: v for k, v in r.items() if k != "text"}, indent=2))
            else:
                print(f"Table I: {a.variant} on {len(r['users'])} users")
                print(r["text"], end="")
                print(f"{r['wall_seconds']:.1f} s wall on {r['workers']} Ray workers")
        else:
            if a.json:
                print(json.dumps(r, indent=2))
            else:
                print(f"generation of {len(a.plans)} plans x {a.users} users on Ray (same files: {r['identical']})")
                print(f"{'workers':>7} {'wall s':>8} {'run s':>8} {'start s':>8} {'task s':>8} {'overhead/task s':>16} {'speed-up':>9}")
                for row in r["rows"]:
                    print(f"{row['workers']:>7} {row['wall_seconds']:>8.1f} {row['run_seconds']:>8.1f} {row['ray_init_seconds']:>8.1f} "
                          f"{row['task_seconds']:>8.1f} {row['overhead_per_task']:>16.3f} {row['speedup']:>8.2f}x")
    except (ValueError, RuntimeError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted: the files written so far are complete", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    # Run from the importable module, so that Ray ships its task functions by reference.
    from slhap.distributed import main as _main

    sys.exit(_main())
