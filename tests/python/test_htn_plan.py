"""Issue 23: learned hierarchies that an independent HTN planner solves, and whose plan the
youBot executes.

For three task networks (main1 as the HTN learned from user 1's narration of it holds it; the
tire rotation a simulated teacher taught on the four-hub car; the taught command "add three
nuts to right hub"), `slhap htn plan` exports the HTN in the IPC profile and Aries
(unified-planning's `up-aries` from PyPI) solves it through `python -m slhap.htn_plan`; the
primitive plan must be the HTN's own expansion, found within 60 s. A problem that unhangs a
tire with its nuts still on must have no plan (the profile's guard stands for the learned
precondition). Then the youBot executes Aries's plan of the command, recorded as an episode.

Usage: test_htn_plan.py SLHAP ART MAIN1.mcap
"""

import json
import subprocess
import sys
from pathlib import Path

import slhap
from slhap.htn_plan import solve

slhap_bin, art, main1 = sys.argv[1], Path(sys.argv[2]), sys.argv[3]
python = sys.executable
art.mkdir(parents=True, exist_ok=True)


def run(*args, stdin=None):
    done = subprocess.run([slhap_bin, *args], input=stdin, capture_output=True, text=True)
    assert done.returncode == 0, (args, done.stdout[-2000:], done.stderr[-2000:])
    return done.stdout


def plan(htn, name, *extra):
    out = run("htn", "plan", str(htn), "--out", str(art / name), "--python", python, "--json", "--timeout", "60", *extra)
    r = json.loads(out)
    assert r["status"].startswith("SOLVED"), r["status"]
    assert r["seconds"] < 60, r["seconds"]
    assert r["equals_expansion"], (r["plan"], r["expansion"])
    assert r["plan"] == r["expansion"] and len(r["plan"]) > 0
    print(f"{name}: {r['task']}: {r['planner']} {r['status']} in {r['seconds']:.2f} s, "
          f"{len(r['plan'])} primitives, the HTN's own expansion")
    return r


# main1: the HTN learned from the narration, its demonstrated task instances.
run("htn", "learn", "--from", main1, "--out", str(art / "main1.htn.json"))
m = plan(art / "main1.htn.json", "main1")
assert len(m["plan"]) == 14, len(m["plan"])

# The tire rotation: 4 hubs, 12 nuts, the goal configuration as the problem's goal.
run("htn", "learn", "--rotation", "--seed", "2", "--out", str(art / "rotation.htn.json"))
r = plan(art / "rotation.htn.json", "rotation")
assert len(r["plan"]) == 64, len(r["plan"])
assert "(:goal" in Path(r["problem"]).read_text()

# The taught command, from the teaching dialogue of seed 000's Fig. 1.
teaching = "pick up nut 1 from table\nscrew nut 1 on left hub stud 1\nyes\nadd nut\nyes\nadd three nuts\nsave\nquit\n"
run("teach", "--out", str(art / "taught.htn.json"), stdin=teaching)
c = plan(art / "taught.htn.json", "command", "--task", "add three nuts to right hub")
assert [s["primitive"] for s in c["plan"]] == ["PickUpNut", "Screw"] * 3
assert [s["reference"] for s in c["plan"][1::2]] == [f"right hub stud {i}" for i in (1, 2, 3)]

# Without its first task (clear the front left hub), the rotation would unhang a tire held on
# by three nuts: the studs-free guard must leave Aries no plan.
problem = Path(r["problem"]).read_text()
first = "      (t1 (clear-hub front-left-hub table-o))\n"
assert first in problem, problem[:2000]
blocked = art / "rotation" / "blocked.hddl"
blocked.write_text(problem.replace(first, ""))
b = solve(r["domain"], str(blocked), "aries", 30.0)
assert b["plan"] is None, b
print(f"rotation without clearing the first hub: {b['status']} in {b['seconds']:.2f} s")

# Bad input is refused with the argument named.
bad = subprocess.run([slhap_bin, "htn", "plan", str(art / "taught.htn.json"), "--task", "fly to the moon",
                      "--out", str(art / "bad")], capture_output=True, text=True)
assert bad.returncode != 0 and "--task" in bad.stderr and "add three nuts" in bad.stderr, bad.stderr

# The youBot executes Aries's plan of the command in the default scene, recorded.
report = slhap.validate(command=1, plan=c["plan_file"], record=art / "episode")
(run_,) = report["commands"]
assert "aries" in run_["command"], run_["command"]
verdicts = [(x["call"], x["success"]) for x in run_["results"]]
assert len(verdicts) == 6, verdicts
print(f"youBot, Aries's plan: {run_['command']}: {sum(s for _, s in verdicts)} of 6 primitives, "
      f"{len(run_['seated'])} of {run_['studs']} studs seated")
assert len(run_["seated"]) == run_["studs"] == 3, (run_["seated"], verdicts)
assert (art / "episode" / "plan_seed0.mcap").stat().st_size > 10_000
print("test_htn_plan: all passed")
