#!/usr/bin/env python3
"""Issue 19's check of the planning problem for Python and the OMPL bench, with plain asserts.

    python tests/python/test_table1_ompl.py DATA_DIR SLHAP_BINARY

Runs env_py/bench/table1_ompl.py at 2 trials and 1 s on DATA_DIR's recordings and asserts:
every OMPL solution it returns passes the fine re-check; ``is_valid`` agrees with the fine
re-check's own query on 1,000 random poses per primitive, a share of them in collision. Then
an OMPL RRT-Connect solution of a free-space query (which it always solves) is re-checked, so
the solution's poses are read back as OMPL returns them; and bad input raises ValueError.
"""

import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "env_py" / "bench"))

import table1_ompl  # noqa: E402
import slhap._native as native  # noqa: E402


def main():
    data, slhap = Path(sys.argv[1]), sys.argv[2]
    out = Path(tempfile.mkdtemp()) / "table1.json"
    run = subprocess.run(
        [sys.executable, str(ROOT / "env_py/bench/table1_ompl.py"), "--data", str(data), "--trials", "2", "--time-limit", "1",
         "--slhap", slhap, "--json", str(out)],
        capture_output=True, text=True)
    print(run.stdout)
    assert run.returncode == 0, run.stderr[-2000:]
    j = json.loads(out.read_text())
    assert len(j["slhap"]) == 4 * 7, [c["variant"] for c in j["slhap"]]
    ompl = [c for c in j["ompl"] if not c.get("missing")]
    assert {c["variant"] for c in ompl} == {"OMPL RRTConnect", "OMPL KPIECE1", "OMPL PRM", "OMPL BITstar"}, ompl
    for s in j["solutions"]:
        assert s["accepted"] and s["depth_mm"] <= table1_ompl.MAX_DEPTH_MM, s
    for prim, (bad, collided) in j["agreement"].items():
        assert bad == 0, f"{prim}: is_valid disagrees on {bad} poses"
        assert 100 <= collided <= 900, f"{prim}: {collided} of 1000 in collision; the check should see both"

    # A free-space query OMPL solves at once: from trial 0's free end to 5 cm beyond it.
    problem = native.PassageProblem([str(data)], "Screw")
    q = problem.query(0)
    start = q["start"]
    goal = list(start)
    goal[2] += 0.05
    assert problem.is_valid(start) and problem.is_valid(goal)
    _, og, _ = table1_ompl.ompl_modules()
    space, si, _ = table1_ompl.space_information(problem, q, project_motions=False)
    si.setup()
    ss = og.SimpleSetup(si)
    a, z = space.allocState(), space.allocState()
    table1_ompl._set(a, start)
    table1_ompl._set(z, goal)
    ss.setStartAndGoalStates(a, z)
    ss.setPlanner(og.RRTConnect(si))
    ss.solve(2.0)
    assert ss.haveExactSolutionPath()
    path = ss.getSolutionPath()
    poses = [table1_ompl._pose(path.getState(i)) for i in range(path.getStateCount())]
    assert max(abs(u - v) for u, v in zip(poses[0], start)) < 1e-9 and max(abs(u - v) for u, v in zip(poses[-1], goal)) < 1e-9
    assert problem.recheck_depth(poses) <= table1_ompl.MAX_DEPTH_MM * 1e-3

    # A path that drives the nut through its stud is refused by the check, with the reason.
    through = [q["start"], q["goal"]]
    reason = problem.check_solution(0, through)
    print("straight through:", reason)
    assert reason is not None and "fine re-check" in reason, reason
    for bad, call in [("pose", lambda: problem.is_valid([0.0] * 6)), ("primitive", lambda: native.PassageProblem([str(data)], "Dance")),
                      ("perturb", lambda: native.PassageProblem([str(data)], "Screw", perturb="sideways"))]:
        try:
            call()
        except ValueError as e:
            assert bad in str(e), e
        else:
            raise AssertionError(f"{bad}: no ValueError")
    print("table1_ompl: all passed")
    sys.stdout.flush()
    import os

    os._exit(0)


if __name__ == "__main__":
    main()
