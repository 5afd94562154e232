"""Table 1 of seed 000 with OMPL beside slhap's own planners, from one run.

For each passage primitive (Unhang, Hang, Unscrew, Screw) the problem is built from one
user's recordings exactly as ``slhap plan-bench`` builds it (``slhap._native.PassageProblem``:
the TSR chain learned from the identified demonstration, the planning space and the seeded
query of each trial). OMPL's planners (the ``ompl`` package from PyPI) plan on it with the
project's own state check (``is_valid``) and edge check (``motion_valid``, conservative
advancement), the same time limit, and every solution they return is re-checked every 0.2 mm
and 0.5° (``check_solution``) like slhap's: a success is a solution that passes. Then
``slhap plan-bench`` runs on the same recordings, trials and limit, and both tables print.

    python env_py/bench/table1_ompl.py --data DIR [--trials 50] [--time-limit 10] [--json OUT]

``DIR`` holds one user's recordings (``slhap generate --plan main1,main2,nut,tire --users 1
--seed 1 --out DIR``); without ``--data`` a dataset is generated into a temporary folder.
BiTRRT is not in OMPL 2.0.1's PyPI wheel and is reported as missing.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PRIMITIVES = ["Unhang", "Hang", "Unscrew", "Screw"]
PLANNERS = ["RRTConnect", "BiTRRT", "KPIECE1", "PRM", "BITstar"]
#: The success rule of Table 1, shared with slhap: at most 0.1 mm deep in the fine re-check.
MAX_DEPTH_MM = 0.1


def quantile(values, q):
    """The q-quantile by rank (as slhap's table: nearest rank of (n-1)q)."""
    if not values:
        return 0.0
    v = sorted(values)
    return v[round((len(v) - 1) * q)]


def ompl_modules():
    """OMPL's base, geometric and util modules, its log quieted."""
    from ompl import base as ob, geometric as og, util as ou

    ou.setLogLevel(ou.LOG_NONE)
    return ob, og, ou


def _set(state, pose):
    x, y, z, qx, qy, qz, qw = pose
    state.setXYZ(x, y, z)
    r = state.rotation()
    r.x, r.y, r.z, r.w = qx, qy, qz, qw


def _pose(state):
    r = state.rotation()
    return [state.getX(), state.getY(), state.getZ(), r.x, r.y, r.z, r.w]


def space_information(problem, q, project_motions):
    """OMPL's SE(3) space within query ``q``'s bounds and its space information, states checked
    by ``problem.is_valid``; with ``project_motions``, edges by ``problem.motion_valid`` (else
    OMPL's own discrete checks). Returns the space, the information and the validator, which the
    caller keeps alive while it plans. Call ``setup()`` on the information before planning."""
    ob, _, _ = ompl_modules()
    space = ob.SE3StateSpace()
    bounds = ob.RealVectorBounds(3)
    for i in range(3):
        bounds.setLow(i, q["low"][i])
        bounds.setHigh(i, q["high"][i])
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: problem.is_valid(_pose(s)))
    if project_motions:

        class ProjectMotionValidator(ob.MotionValidator):
            """slhap's own edge check (conservative advancement), the one its planners use."""

            def checkMotion(self, a, b, *rest):
                return problem.motion_valid(_pose(a), _pose(b))

        validator = ProjectMotionValidator(si)
        si.setMotionValidator(validator)
    else:
        validator = None
    return space, si, validator


def ompl_trial(problem, trial, planner, time_limit, seed, range_=None):
    """One OMPL trial: (success, seconds, status, states in the planner's graph, why a returned
    solution is no success or None, its fine re-check depth in m or None without a solution)."""
    ob, og, ou = ompl_modules()
    ou.RNG.setSeed(seed)
    q = problem.query(trial)
    space, si, _validator = space_information(problem, q, project_motions=True)
    si.setup()
    ss = og.SimpleSetup(si)
    start, goal = space.allocState(), space.allocState()
    _set(start, q["start"])
    _set(goal, q["goal"])
    ss.setStartAndGoalStates(start, goal)
    p = getattr(og, planner)(si)
    if range_ is not None and hasattr(p, "setRange"):
        p.setRange(range_)
    ss.setPlanner(p)
    t = time.perf_counter()
    status = ss.solve(time_limit)
    seconds = time.perf_counter() - t
    data = ob.PlannerData(si)
    ss.getPlannerData(data)
    states = data.numVertices()
    if not ss.haveExactSolutionPath():
        return False, seconds, str(status), states, None, None
    path = ss.getSolutionPath()
    poses = [_pose(path.getState(i)) for i in range(path.getStateCount())]
    reason = problem.check_solution(trial, poses)
    depth = problem.recheck_depth(poses)
    return reason is None and seconds <= time_limit, seconds, "Exact solution", states, reason, depth


def ompl_rows(problems, planners, trials, time_limit, range_=None, progress=True):
    """OMPL's cells: per primitive and planner, successes, times and states."""
    ob, og, _ = ompl_modules()
    cells, solutions = [], []
    for prim, problem in problems.items():
        for planner in planners:
            if not hasattr(og, planner):
                cells.append({"primitive": prim, "variant": f"OMPL {planner}", "missing": True})
                continue
            rs = []
            for t in range(trials):
                ok, sec, status, states, reason, depth = ompl_trial(problem, t, planner, time_limit, 1000 + t, range_)
                rs.append((ok, sec, states))
                if depth is not None:
                    solutions.append({"primitive": prim, "planner": planner, "trial": t, "accepted": reason is None,
                                      "reason": reason, "depth_mm": depth * 1e3})
                if progress:
                    print(f"\r{prim} {planner}: {t + 1}/{trials}", end="", file=sys.stderr, flush=True)
            times = [r[1] for r in rs]
            cells.append({
                "primitive": prim,
                "variant": f"OMPL {planner}",
                "successes": sum(r[0] for r in rs),
                "trials": trials,
                "median_seconds": quantile(times, 0.5),
                "p90_seconds": quantile(times, 0.9),
                "median_states": quantile([r[2] for r in rs], 0.5),
                "range": "ompl default" if range_ is None else range_,
            })
    if progress:
        print(file=sys.stderr)
    return cells, solutions


def agreement(problem, n, seed=0):
    """Disagreements of ``is_valid`` with the fine re-check's own query on n random poses:
    half uniform in trial 0's planning space, half within 5 mm and 5° of its start, goal and
    waypoints, where the object touches the scene."""
    q = problem.query(0)
    rng = random.Random(seed)
    anchors = [q["start"], q["goal"], *q["waypoints"]]
    bad = collided = 0
    for i in range(n):
        if i % 2 == 0:
            xyz = [rng.uniform(q["low"][k], q["high"][k]) for k in range(3)]
            u = [rng.gauss(0, 1) for _ in range(4)]
        else:
            a = rng.choice(anchors)
            xyz = [a[k] + rng.uniform(-0.005, 0.005) for k in range(3)]
            u = [a[3 + k] + rng.uniform(-0.04, 0.04) for k in range(4)]
        norm = math.sqrt(sum(c * c for c in u))
        pose = xyz + [c / norm for c in u]
        valid = problem.is_valid(pose)
        collided += not valid
        deep = problem.recheck_depth([pose, pose]) > 0.0
        bad += valid == deep
    return bad, collided


def slhap_rows(slhap, data, trials, time_limit):
    """``slhap plan-bench`` on the same recordings, trials and limit (all seven rows)."""
    out = subprocess.run([slhap, "plan-bench", str(data), "--trials", str(trials), "--time-limit", str(time_limit), "--json"],
                         check=True, capture_output=True, text=True)
    return json.loads(out.stdout)["cells"]


def table(cells):
    """The rows as text: successes/trials and median time per primitive."""
    names = []
    for c in cells:
        if c["variant"] not in names:
            names.append(c["variant"])
    lines = [f"{'planner':<26}" + "".join(f"{p:>18}" for p in PRIMITIVES)]
    for n in names:
        row = f"{n:<26}"
        for p in PRIMITIVES:
            c = next((c for c in cells if c["variant"] == n and c["primitive"] == p), None)
            if c is None:
                row += f"{'':>18}"
            elif c.get("missing"):
                row += f"{'not in wheel':>18}"
            else:
                row += f"{c['successes']}/{c['trials']} {c['median_seconds']:.2f}s".rjust(18)
        lines.append(row)
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", type=Path, help="one user's recordings (default: generated, seed 1)")
    ap.add_argument("--trials", type=int, default=50)
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--planners", default=",".join(PLANNERS))
    ap.add_argument("--primitives", default=",".join(PRIMITIVES))
    ap.add_argument("--range", default="ompl", help="OMPL planners' range: 'ompl' (their default) or a length")
    ap.add_argument("--slhap", default=os.environ.get("SLHAP", "target/release/slhap"), help="the slhap binary")
    ap.add_argument("--agreement", type=int, default=1000, help="random poses for the is_valid agreement check")
    ap.add_argument("--json", type=Path, help="write every cell and solution here")
    ap.add_argument("--no-slhap", action="store_true", help="OMPL's rows only (no plan-bench run)")
    a = ap.parse_args(argv)
    if a.trials < 1 or a.time_limit <= 0:
        ap.error("--trials must be at least 1 and --time-limit more than 0")
    range_ = None if a.range == "ompl" else float(a.range)
    import slhap._native as native

    tmp = None
    data = a.data
    if data is None:
        tmp = tempfile.TemporaryDirectory()
        data = Path(tmp.name)
        subprocess.run([a.slhap, "generate", "--plan", "main1,main2,nut,tire", "--users", "1", "--seed", "1", "--out", str(data)],
                       check=True, capture_output=True)
    prims = [p for p in a.primitives.split(",") if p]
    unknown = [p for p in prims if p not in PRIMITIVES]
    if unknown:
        ap.error(f"--primitives: {unknown} not among {PRIMITIVES}")
    problems = {p: native.PassageProblem([str(data)], p) for p in prims}
    checks = {p: agreement(problems[p], a.agreement) for p in prims} if a.agreement else {}
    t = time.perf_counter()
    ours = [] if a.no_slhap else [c for c in slhap_rows(a.slhap, data, a.trials, a.time_limit) if c["primitive"] in prims]
    ours_s = time.perf_counter() - t
    t = time.perf_counter()
    theirs, solutions = ompl_rows(problems, [p for p in a.planners.split(",") if p], a.trials, a.time_limit, range_)
    theirs_s = time.perf_counter() - t
    print(f"Table 1: {a.trials} trials, {a.time_limit} s limit per trial; slhap's rows step 0.05, OMPL's range "
          f"{'their default' if range_ is None else range_}; a success passes the fine re-check (≤ {MAX_DEPTH_MM} mm)")
    print(table(ours + theirs))
    threads = os.environ.get("RAYON_NUM_THREADS", "every core")
    print(f"slhap plan-bench {ours_s:.0f} s (its trials on {threads} threads), OMPL {theirs_s:.0f} s (one trial at a time)")
    rejected = [s for s in solutions if not s["accepted"]]
    print(f"OMPL solutions returned: {len(solutions)}, rejected by the fine re-check: {len(rejected)}")
    for p, (bad, collided) in checks.items():
        print(f"{p}: is_valid disagrees with the fine re-check's query on {bad} of {a.agreement} poses ({collided} in collision)")
    if a.json:
        a.json.write_text(json.dumps({"trials": a.trials, "time_limit": a.time_limit, "slhap": ours, "ompl": theirs,
                                      "solutions": solutions, "agreement": checks}, indent=1))
    sys.stdout.flush()
    # OMPL's nanobind module reports leaked bindings at interpreter exit; nothing is left to do.
    os._exit(0)


if __name__ == "__main__":
    main()
