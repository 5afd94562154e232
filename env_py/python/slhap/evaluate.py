"""Success rates of a policy on slhap's tasks, over many episodes of the native vector env.

``success_rate(env_id, policy, episodes)`` runs ``episodes`` episodes (``num_envs`` side by
side in Rust, each sub-environment seeded from ``seed``) and counts those that end in success.
``policy`` is ``"random"`` (uniform actions from the action space, seeded) or a callable
``policy(observations) -> actions`` on the batched observations.

    python -m slhap.evaluate [--episodes 100] [--max-steps 400] [--seed 0] [--json]

prints the random policy's success on every ``Primitive-v0`` task and on ``TireRotation-v0``:
the baseline a learned policy or an expert must beat (and that a task's success must resist).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any, Callable

import gymnasium as gym
import numpy as np

from . import ENV_IDS

#: The Primitive-v0 tasks, in the one-hot's order.
PRIMITIVES = ["PickUpNut", "PutDownNut", "Screw", "Unscrew", "PickUpTire", "PutDownTire", "Hang", "Unhang"]


def tasks() -> list[tuple[str, dict[str, Any]]]:
    """Every task: each Primitive-v0 primitive, then TireRotation-v0."""
    return [("slhap/Primitive-v0", {"primitive": p}) for p in PRIMITIVES] + [("slhap/TireRotation-v0", {})]


def success_rate(
    env_id: str,
    policy: str | Callable[[np.ndarray], np.ndarray] = "random",
    episodes: int = 100,
    max_steps: int | None = None,
    seed: int = 0,
    num_envs: int = 8,
    **kwargs: Any,
) -> dict[str, Any]:
    """Runs ``episodes`` episodes of ``env_id`` (with ``kwargs``) under ``policy``; each ends on
    termination or after ``max_steps`` steps (default: the env's registered limit).

    Returns ``{"env_id", "kwargs", "episodes", "successes", "rate", "mean_steps", "seconds"}``;
    the episodes counted are the first ``episodes`` to end, in a seeded, deterministic order.
    """
    if episodes < 1:
        raise ValueError(f"episodes={episodes}: expected at least 1")
    limit = int(max_steps or ENV_IDS[env_id])
    envs = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", max_episode_steps=limit, **kwargs)
    rng = np.random.default_rng(seed)
    if policy == "random":
        low, high = envs.single_action_space.low, envs.single_action_space.high
        act = lambda obs: rng.uniform(low, high, size=(num_envs,) + low.shape).astype(np.float32)  # noqa: E731
    elif callable(policy):
        act = policy
    else:
        raise ValueError(f"policy={policy!r}: expected 'random' or a callable")
    t0 = time.monotonic()
    obs, _ = envs.reset(seed=seed)
    steps = np.zeros(num_envs, dtype=np.int64)
    ended = np.zeros(num_envs, dtype=bool)
    done, successes, lengths = 0, 0, []
    while done < episodes:
        obs, _, term, trunc, info = envs.step(act(obs))
        steps += ~ended
        for i in np.flatnonzero(ended):  # this step reset them (autoreset NEXT_STEP)
            steps[i] = 0
        ended = term | trunc
        for i in np.flatnonzero(ended):
            if done < episodes:
                done += 1
                successes += bool(info["is_success"][i] and term[i])
                lengths.append(int(steps[i]))
    envs.close()
    return {
        "env_id": env_id,
        "kwargs": kwargs,
        "episodes": episodes,
        "max_steps": limit,
        "successes": successes,
        "rate": successes / episodes,
        "mean_steps": float(np.mean(lengths)),
        "seconds": time.monotonic() - t0,
    }


def main(argv: list[str] | None = None) -> int:
    """The command line: the random policy on every task."""
    ap = argparse.ArgumentParser(prog="python -m slhap.evaluate", description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--max-steps", type=int, default=None, help="per episode (default: each env's limit)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--num-envs", type=int, default=8)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    rows = []
    for env_id, kwargs in tasks():
        r = success_rate(env_id, "random", a.episodes, a.max_steps, a.seed, a.num_envs, **kwargs)
        rows.append(r)
        if not a.json:
            name = env_id.removeprefix("slhap/") + (f" {kwargs['primitive']}" if kwargs else "")
            print(f"{name:<26} random policy: {r['successes']:>3} of {r['episodes']} ({100 * r['rate']:.0f} %), "
                  f"mean {r['mean_steps']:.0f} of {r['max_steps']} steps, {r['seconds']:.0f} s", flush=True)
    if a.json:
        print(json.dumps(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
