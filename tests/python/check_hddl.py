"""Parses slhap's HDDL export with an independent HDDL parser (unified-planning's
PDDLReader) and checks what it read: the learned tasks and their methods, the eight
primitive actions, the scene's objects and the initial task network, in either profile.

Usage: check_hddl.py DOMAIN PROBLEM MIN_TASKS
"""
import sys

from unified_planning.io import PDDLReader
from unified_planning.model.htn import HierarchicalProblem

domain, problem, min_tasks = sys.argv[1], sys.argv[2], int(sys.argv[3])
p = PDDLReader().parse_problem(domain, problem)
assert isinstance(p, HierarchicalProblem), type(p).__name__
names = sorted(a.name for a in p.actions)
assert len(p.actions) == 8, names
assert len(p.tasks) >= min_tasks, [t.name for t in p.tasks]
assert len(p.methods) >= len(p.tasks), (len(p.methods), len(p.tasks))
for m in p.methods:
    # The IPC profile's guard methods (g-…) only check a condition; learned methods do something.
    assert len(m.subtasks) >= 1 or m.name.startswith("g-"), m.name
assert len(p.task_network.subtasks) >= 1
assert len(p.all_objects) > 10, len(p.all_objects)
print(
    f"{domain}: HDDL parsed by unified-planning: {len(p.tasks)} tasks, {len(p.methods)} methods, "
    f"{len(p.actions)} actions, {len(p.all_objects)} objects, {len(p.task_network.subtasks)} initial subtasks, "
    f"{len(p.goals)} goals"
)
