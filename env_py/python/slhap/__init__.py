"""slhap: Gymnasium environments of the slhap tire-rotation mockup and KUKA youBot.

``import slhap`` registers ``slhap/YoubotReach-v0``, ``slhap/Primitive-v0`` and
``slhap/TireRotation-v0`` (each with a native ``vector_entry_point``)::

    import gymnasium as gym
    import slhap

    env = gym.make("slhap/YoubotReach-v0")
    envs = gym.make_vec("slhap/YoubotReach-v0", num_envs=8, vectorization_mode="vector_entry_point")

``slhap.wrappers.RecordMcap(env, path)`` records episodes as MCAP files;
``slhap.read_mcap(file)`` reads one back as numpy arrays; ``slhap.validate(...)`` runs the
closed loop (skills learned from demonstrations, executed by the youBot) and returns its report;
``slhap.rerun`` converts a recording for Rerun with its geometry, ``slhap.evaluate`` measures
policies' success, ``slhap.htn_plan`` solves an HDDL export with Aries;
``slhap.PassageProblem`` is a passage primitive's planning problem of Table 1 for outside
planners (``env_py/bench/table1_ompl.py`` runs OMPL on it); ``slhap.distributed`` generates
datasets and identifies primitives on a Ray cluster, ``slhap.lerobot`` exports recordings as
LeRobot datasets.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np

from . import _native, wrappers
from ._native import PassageProblem
from .envs import PrimitiveEnv, TireRotationEnv, YoubotReachEnv
from .vector import PrimitiveVectorEnv, SlhapVectorEnv, TireRotationVectorEnv, YoubotReachVectorEnv

__version__ = _native.__version__
__all__ = [
    "YoubotReachEnv",
    "PrimitiveEnv",
    "TireRotationEnv",
    "SlhapVectorEnv",
    "YoubotReachVectorEnv",
    "PrimitiveVectorEnv",
    "TireRotationVectorEnv",
    "read_mcap",
    "validate",
    "PassageProblem",
    "wrappers",
    "ENV_IDS",
]

#: The registered ids, with their step limits.
ENV_IDS = {"slhap/YoubotReach-v0": 200, "slhap/Primitive-v0": 400, "slhap/TireRotation-v0": 6000}


def _register():
    registry = gymnasium.envs.registration.registry
    entries = [
        ("slhap/YoubotReach-v0", "slhap.envs:YoubotReachEnv", "slhap.vector:YoubotReachVectorEnv", {}),
        ("slhap/Primitive-v0", "slhap.envs:PrimitiveEnv", "slhap.vector:PrimitiveVectorEnv", {"primitive": "Screw"}),
        ("slhap/TireRotation-v0", "slhap.envs:TireRotationEnv", "slhap.vector:TireRotationVectorEnv", {}),
    ]
    for env_id, entry, vector_entry, kwargs in entries:
        if env_id in registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point=entry,
            vector_entry_point=vector_entry,
            max_episode_steps=ENV_IDS[env_id],
            kwargs=kwargs,
        )


_register()


def validate(
    recordings: list[str | Path] | None = None,
    *,
    scene: str | None = None,
    user: str | None = None,
    perturb: int = 0,
    seed: int = 0,
    command: int = 0,
    main1: int = 0,
    record: str | Path | None = None,
    source: str = "identified",
    perception: float = 1.0,
    plan: str | Path | None = None,
) -> dict[str, Any]:
    """The closed loop, as ``slhap validate --json`` runs it: the passage skills learned from one
    user's recordings (files or folders; default: user 1 of a fresh default dataset), then the
    youBot executes the nut and wheel episodes in ``scene`` (a file, ``builtin:<name>`` or the
    default mockup) and ``perturb`` seeded perturbations of it, the taught command ``command``
    times (or the plan file ``plan`` instead, as ``slhap htn plan`` writes an HTN planner's plan)
    and main1 ``main1`` times (recorded as episode MCAP files in ``record``). The robot
    decides from perceived poses: ``perception`` times the demonstrations' motion-capture noise
    and marker drift (0: exact poses).

    Returns the report: ``summary`` (per primitive: scheduled, attempted, skipped after an
    earlier failure, successes, their 95 % Wilson interval, failure classes, goal errors), ``runs`` (every verdict per scene), ``commands``, ``main1``, ``learned``. Bad input
    raises ``ValueError`` naming the argument; a panic in Rust raises ``RuntimeError``.

    >>> report = slhap.validate(perturb=1, seed=3)               # doctest: +SKIP
    >>> assert all(s["successes"] == s["scheduled"] for s in report["summary"])  # doctest: +SKIP
    """
    paths = [str(p) for p in (recordings or [])]
    text = _native.validate_json(
        paths,
        scene,
        user,
        int(perturb),
        int(seed),
        int(command),
        int(main1),
        None if record is None else str(record),
        source,
        float(perception),
        None if plan is None else str(plan),
    )
    return json.loads(text)


def read_mcap(path: str | Path) -> dict[str, Any]:
    """Reads one episode file written by ``RecordMcap`` into numpy arrays.

    Returns a dict: ``observation`` (T+1 rows: an array, or a dict of arrays for a Dict
    observation space, in the dtypes recorded), ``action`` (T, A) float64 as given,
    ``reward`` (T,) float64, ``terminated``/``truncated`` (T,) bool, ``time`` (T+1,) s,
    ``frame_names`` and ``poses`` (T+1, frames, 7: x, y, z, qx, qy, qz, qw, world frame),
    ``joint_names`` and ``joint_positions``/``joint_velocities``/``joint_efforts``
    (T+1, joints), ``metadata`` (env id, seeds, env arguments, scene, generator),
    ``status`` (``complete``, or ``partial: reason``).
    """
    raw = _native.read_episode(str(path))
    extra = raw["metadata"]["extra"]
    info = json.loads(extra.get("env_kwargs", "{}") or "{}")
    dtypes = info.get("observation_dtypes", {}) if isinstance(info, dict) else {}
    nf = len(raw["frame_names"])
    obs = {k: np.asarray(v, dtype=dtypes.get(k, "float64")) for k, v in raw["observation"].items()}
    out = {
        "observation": obs["observation"] if info.get("observation_space") == "box" and set(obs) == {"observation"} else obs,
        "action": np.asarray(raw["action"], dtype=np.float64).reshape(len(raw["action"]), -1),
        "reward": np.asarray(raw["reward"], dtype=np.float64),
        "terminated": np.asarray(raw["terminated"], dtype=bool),
        "truncated": np.asarray(raw["truncated"], dtype=bool),
        "time": np.asarray(raw["time"], dtype=np.float64),
        "frame_names": list(raw["frame_names"]),
        "poses": np.asarray(raw["poses"], dtype=np.float64).reshape(len(raw["time"]), nf, 7),
        "joint_names": list(raw["joint_names"]),
        "joint_positions": np.asarray(raw["joint_positions"], dtype=np.float64),
        "joint_velocities": np.asarray(raw["joint_velocities"], dtype=np.float64),
        "joint_efforts": np.asarray(raw["joint_efforts"], dtype=np.float64),
        "metadata": dict(raw["metadata"], env_kwargs=info.get("env_kwargs", info), extra=dict(extra)),
        "status": raw["status"],
    }
    return out
