"""Issue 22: generation and identification on a Ray cluster.

A local Ray cluster of two workers (`python -m slhap.distributed`) generates 2 plans x 4 users;
every file must have the bytes `slhap generate` writes for the same seed, and nothing else may
be in the folder. The test hook `SLHAP_TEST_KILL_ONCE` kills one worker after its task has
done its work and before it returns: Ray must retry that task, and the result must still be
identical. Then identification maps over the users on Ray, and its Table I must equal
`slhap identify`'s over the same recordings; generation again on a cluster started by `ray
start --head` and joined with `--address` (the variables in the job's runtime env); and bad
arguments raise errors naming them. (`ray stop` at the end stops every Ray of this user.)

Usage: test_distributed.py SLHAP ART
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import slhap  # noqa: F401  (the extension module must be importable)
from slhap import _native

slhap_bin, art = sys.argv[1], Path(sys.argv[2])
python = sys.executable
art.mkdir(parents=True, exist_ok=True)
cli, ray_out, marker = art / "cli", art / "ray", art / "kill"
marker.mkdir(exist_ok=True)
for d in (cli, ray_out):
    if d.exists():
        for f in d.iterdir():
            f.unlink()


def run(args, env=None):
    done = subprocess.run(args, capture_output=True, text=True, env=env)
    assert done.returncode == 0, (args, done.stdout[-3000:], done.stderr[-3000:])
    return done.stdout


run([slhap_bin, "generate", "--plan", "main1,main2", "--users", "4", "--seed", "5", "--out", str(cli), "--json"])
env = dict(os.environ, SLHAP_TEST_KILL_ONCE=str(marker))
report = json.loads(run([python, "-m", "slhap.distributed", "generate", "--plans", "main1,main2", "--users", "4",
                         "--seed", "5", "--out", str(ray_out), "--workers", "2", "--json"], env=env))
assert report["workers"] == 2, report["workers"]
assert (marker / "killed").exists(), "the test hook killed no worker"
names = sorted(p.name for p in cli.iterdir())
assert len(names) == 8, names
assert sorted(p.name for p in ray_out.iterdir()) == names, sorted(p.name for p in ray_out.iterdir())
for n in names:
    assert (cli / n).read_bytes() == (ray_out / n).read_bytes(), f"{n}: Ray's bytes differ from slhap generate's"
assert [f["file"] for f in report["files"]] == names
print(f"generation: 8 files byte-identical to slhap generate, one worker killed and its task retried; "
      f"{report['wall_seconds']:.1f} s wall (Ray start {report['ray_init_seconds']:.1f} s, "
      f"overhead {report['overhead_per_task']:.2f} s per task)")

ours = json.loads(run([slhap_bin, "identify", str(cli), "--json"]))
theirs = json.loads(run([python, "-m", "slhap.distributed", "identify", str(ray_out), "--workers", "2", "--json"]))
assert theirs["table"] == ours["table"], (theirs["table"], ours["table"])
assert theirs["unreconciled"] == ours["unreconciled"]
assert [u["user"] for u in theirs["users"]] == [u["user"] for u in ours["users"]]
assert ours["table"]["all"]["total"] == 32, ours["table"]["all"]
print(f"identification: Table I on Ray equals slhap identify's ({ours['table']['all']['viable']} / 32 viable)")

# Joining a running cluster (`--address`): a head node started by `ray start`, the variables in
# the job's runtime env; the same bytes again.
import socket

with socket.socket() as sock:
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
ray_bin = str(Path(python).with_name("ray"))
joined = art / "joined"
joined.mkdir(exist_ok=True)
for f in joined.iterdir():
    f.unlink()
run([ray_bin, "start", "--head", "--port", str(port), "--num-cpus", "2", "--include-dashboard", "false",
     "--disable-usage-stats"])
try:
    address = f"127.0.0.1:{port}"
    report = json.loads(run([python, "-m", "slhap.distributed", "generate", "--plans", "main1,main2", "--users", "4",
                             "--seed", "5", "--out", str(joined), "--address", address, "--json"]))
    assert report["workers"] == 2, report["workers"]
    assert sorted(p.name for p in joined.iterdir()) == names
    for n in names:
        assert (cli / n).read_bytes() == (joined / n).read_bytes(), f"{n}: the joined cluster's bytes differ from slhap generate's"
finally:
    subprocess.run([ray_bin, "stop", "--force"], capture_output=True)
print(f"joined cluster ({address}): 8 files byte-identical to slhap generate "
      f"({report['wall_seconds']:.1f} s, overhead {report['overhead_per_task']:.2f} s per task)")

# Bad input: errors name the argument, before any cluster starts.
for args, needle in [((["nosuchplan"], 2, None), "plans"), ((["main1"], 0, None), "users"),
                     ((["main1"], 2, "builtin:nosuch"), "scene")]:
    try:
        _native.generation_jobs(*args)
    except ValueError as e:
        assert needle in str(e), (args, str(e))
    else:
        raise AssertionError(f"generation_jobs{args} raised nothing")
bad = subprocess.run([python, "-m", "slhap.distributed", "generate", "--plans", "main1", "--users", "0", "--out",
                      str(art / "none")], capture_output=True, text=True)
assert bad.returncode == 2 and "--users 0" in bad.stderr, (bad.returncode, bad.stderr[-500:])
print("distributed: all checks passed")
