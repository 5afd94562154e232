"""Solves an HDDL domain and problem with an HTN planner of unified-planning (Aries by
default) and prints the primitive plan: the bridge ``slhap htn plan`` runs.

Usage::

    python -m slhap.htn_plan DOMAIN PROBLEM [--planner aries] [--timeout 60] [--json]

Needs ``unified-planning`` and an HTN planner engine for it (``pip install unified-planning
up-aries``). Prints one action per line (``pick-up-nut nut-1 table-o``), or with ``--json``
one object: ``status``, ``planner``, ``seconds`` (the planner's wall time) and ``plan``, a list
of ``[action, arg, ...]``. Exits with status 1 and a message on stderr when the files do not
parse or no plan is found within the time limit.
"""

from __future__ import annotations

import argparse
import json
import sys
import time


def solve(domain: str, problem: str, planner: str = "aries", timeout: float = 60.0) -> dict:
    """Parses ``domain`` and ``problem`` (HDDL files) and solves them with ``planner``.

    Returns ``{"status", "planner", "seconds", "plan"}``; ``plan`` is ``None`` unless solved.
    Raises ``ImportError`` when unified-planning or the planner is missing.
    """
    from unified_planning.engines import PlanGenerationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner, get_environment

    get_environment().credits_stream = None
    parsed = PDDLReader().parse_problem(domain, problem)
    t0 = time.monotonic()
    with OneshotPlanner(name=planner) as engine:
        result = engine.solve(parsed, timeout=timeout)
    seconds = time.monotonic() - t0
    solved = result.status in (
        PlanGenerationResultStatus.SOLVED_SATISFICING,
        PlanGenerationResultStatus.SOLVED_OPTIMALLY,
    )
    plan = None
    if solved and result.plan is not None:
        actions = result.plan.action_plan.actions
        plan = [[a.action.name] + [str(p) for p in a.actual_parameters] for a in actions]
    return {"status": result.status.name, "planner": planner, "seconds": seconds, "plan": plan}


def main(argv: list[str] | None = None) -> int:
    """The command line: see the module's documentation."""
    ap = argparse.ArgumentParser(prog="python -m slhap.htn_plan", description=__doc__.split("\n\n")[0])
    ap.add_argument("domain", help="HDDL domain file")
    ap.add_argument("problem", help="HDDL problem file")
    ap.add_argument("--planner", default="aries", help="unified-planning engine name (default: aries)")
    ap.add_argument("--timeout", type=float, default=60.0, help="time limit in seconds (default: 60)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    if not a.timeout > 0:
        print(f"--timeout {a.timeout}: expected a positive number of seconds", file=sys.stderr)
        return 2
    try:
        out = solve(a.domain, a.problem, a.planner, a.timeout)
    except ImportError as e:
        print(f"{e}: the HTN planner needs `pip install unified-planning up-aries`", file=sys.stderr)
        return 1
    except Exception as e:  # the reader's and the engine's errors, with the file named
        print(f"{a.domain}, {a.problem}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    if a.json:
        print(json.dumps(out))
    elif out["plan"] is not None:
        for step in out["plan"]:
            print(" ".join(step))
    if out["plan"] is None:
        print(f"{a.planner} found no plan: {out['status']} after {out['seconds']:.1f} s", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
