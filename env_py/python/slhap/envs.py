"""The single environments: thin ``gymnasium.Env`` classes around the Rust core
(``slhap._native.Core``), which holds the scene, the youBot, the task and the seeded
random streams. A ``#[pyclass]`` cannot subclass a Python class, hence the wrapper."""

from __future__ import annotations

import json
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _native

__all__ = ["YoubotReachEnv", "PrimitiveEnv", "TireRotationEnv", "ACTION_DIM", "single_spaces"]

ACTION_DIM = _native.ACTION_DIM
ROBOT_OBS = _native.ROBOT_OBS
_INF = np.float32(np.inf)


def single_spaces(kind: str, obs_dim: int) -> tuple[spaces.Space, spaces.Box]:
    """Observation and action space of one environment of ``kind`` (``reach``, ``primitive``, ``tire_rotation``)."""
    action = spaces.Box(-1.0, 1.0, (ACTION_DIM,), np.float32)
    if kind == "reach":
        goal = obs_dim - ROBOT_OBS
        obs = spaces.Dict(
            {
                "observation": spaces.Box(-_INF, _INF, (ROBOT_OBS,), np.float32),
                "achieved_goal": spaces.Box(-_INF, _INF, (goal // 2,), np.float32),
                "desired_goal": spaces.Box(-_INF, _INF, (goal // 2,), np.float32),
            }
        )
    else:
        obs = spaces.Box(-_INF, _INF, (obs_dim,), np.float32)
    return obs, action


def _own(args: dict[str, Any]) -> dict[str, Any]:
    """A constructor's arguments from its ``locals()``."""
    return {k: v for k, v in args.items() if k not in ("self", "__class__")}


def core_args(kind: str, kwargs: dict[str, Any]) -> str:
    """The JSON arguments of the Rust core (``None`` values are left out, so Rust defaults apply)."""
    args = {"kind": kind}
    args.update({k: v for k, v in kwargs.items() if v is not None})
    return json.dumps(args)


class _SlhapEnv(gym.Env):
    """Shared machinery of the slhap environments (see the subclasses for the tables)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}
    _kind = ""

    def __init__(self, render_mode: str | None = None, **kwargs: Any):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        # Kept to pickle (AsyncVectorEnv) and to record: a pickled env is rebuilt from these.
        self._init_kwargs = dict(kwargs, render_mode=render_mode)
        self._core = _native.Core(core_args(self._kind, kwargs))
        self.render_mode = render_mode
        self.metadata = dict(type(self).metadata, render_fps=1.0 / self._core.dt)
        self.observation_space, self.action_space = single_spaces(self._kind, self._core.obs_dim)
        self._seeded = False
        self._closed = False

    @property
    def dt(self) -> float:
        """Seconds of simulated time per step."""
        return self._core.dt

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """The constructor arguments (recorded with episodes)."""
        return dict(self._init_kwargs)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        if "episode_seed" in options:
            obs, info = self._core.reset_episode(int(options["episode_seed"]))
        elif seed is not None:
            obs, info = self._core.reset(int(seed) % 2**64)
        elif not self._seeded:
            # No seed yet: take one from np_random (itself seeded from OS entropy).
            obs, info = self._core.reset(int(self.np_random.integers(2**63)))
        else:
            obs, info = self._core.reset(None)
        self._seeded = True
        return obs, info

    def step(self, action):
        return self._core.step(action)

    def render(self):
        if self.render_mode == "rgb_array":
            return self._core.render()
        return None

    def close(self):
        self._closed = True

    def __getstate__(self):
        return {"init_kwargs": self._init_kwargs}

    def __setstate__(self, state):
        self.__init__(**state["init_kwargs"])


class YoubotReachEnv(_SlhapEnv):
    """``slhap/YoubotReach-v0``: the fingertip to a goal above a stud of the mockup.

    ## Description

    Goal-conditioned in the Gymnasium-Robotics convention. By default the robot moves on
    its **kinematic model** (``physics="kinematic"``): base and joint velocities are
    integrated over the 0.05 s step within the joint and speed limits; there are no
    contacts (the arm passes through the mockup) and no dynamics (about 1 µs per step in
    Rust). ``physics="dynamic"`` runs the same task in the contact-faithful Rapier world
    (dt 1/480 s, 24 physics steps per env step, the motors and contacts of
    ``Primitive-v0``).

    ## Action Space

    ``Box(-1, 1, (9,), float32)``: as in ``Primitive-v0`` (see its table); the combined
    base speed is capped at 0.8 m/s, the fingers reach their target at 0.1 m/s.

    ## Observation Space

    ``Dict`` of ``observation`` ``Box(-inf, inf, (26,), float32)`` (indices 0-25 of
    ``Primitive-v0``'s table: base, arm, fingers, fingertip pose), ``achieved_goal``
    ``Box(-inf, inf, (3,), float32)`` (the fingertip position, m, world) and
    ``desired_goal`` ``Box(-inf, inf, (3,), float32)`` (the goal position, m, world).

    ## Rewards

    ``reward_type="sparse"`` (default): ``-(d >= distance_threshold)``, i.e. 0 at the goal,
    -1 elsewhere; ``"dense"``: ``-d``; d = fingertip-goal distance (m).
    ``compute_reward(achieved_goal, desired_goal, info)`` computes the same for batches.

    ## Starting State

    A stud drawn uniformly among the scene's studs, the goal 3-15 cm above its top
    (±2 cm sideways); the base near its scene pose (±5 cm, ±0.1 rad), the arm folded
    (±0.05 rad).

    ## Episode End

    Never terminated (as in Gymnasium-Robotics; ``info["is_success"]`` says whether d <
    ``distance_threshold``). Truncation after ``max_episode_steps`` = 200 steps (10 s) by
    ``TimeLimit``; when the physics blows up (dynamic mode), with ``info["error"]``.

    ## Arguments

    ``render_mode`` (None or ``"rgb_array"``), ``reward_type`` (``"sparse"``, ``"dense"``),
    ``distance_threshold`` (m, default 0.02), ``physics`` (``"kinematic"``, ``"dynamic"``),
    ``control_dt`` (s, kinematic, default 0.05), ``frame_skip`` (dynamic, default 24),
    ``scene`` (default ``"builtin:tire_mockup"``), ``width``/``height`` (render size,
    default 480; the ball marks the goal). Info keys: ``is_success`` (bool); at reset
    ``episode_seed`` (``reset(options={"episode_seed": s})`` restarts exactly that
    episode); ``error`` (str) when the physics failed.

    >>> import gymnasium as gym, slhap
    >>> env = gym.make("slhap/YoubotReach-v0")
    >>> obs, info = env.reset(seed=0)
    >>> obs["observation"].shape, obs["desired_goal"].shape
    ((26,), (3,))

    ## Version History

    - v0: initial version.
    """

    _kind = "reach"

    def __init__(
        self,
        render_mode: str | None = None,
        reward_type: str = "sparse",
        distance_threshold: float = 0.02,
        physics: str = "kinematic",
        control_dt: float | None = None,
        frame_skip: int | None = None,
        scene: str | None = None,
        width: int | None = None,
        height: int | None = None,
    ):
        super().__init__(**_own(locals()))
        self.reward_type = reward_type
        self.distance_threshold = float(distance_threshold)

    def compute_reward(self, achieved_goal, desired_goal, info):
        """The reward for (batches of) achieved and desired goals, as ``step`` computes it."""
        d = np.linalg.norm(np.asarray(achieved_goal, np.float64) - np.asarray(desired_goal, np.float64), axis=-1)
        if self.reward_type == "sparse":
            return -(d >= self.distance_threshold).astype(np.float32)
        return -d.astype(np.float32)

    def compute_terminated(self, achieved_goal, desired_goal, info):
        """Always False (the task goes on), batched like ``compute_reward``."""
        return np.zeros(np.shape(achieved_goal)[:-1], dtype=bool)

    def compute_truncated(self, achieved_goal, desired_goal, info):
        """Always False (TimeLimit truncates), batched like ``compute_reward``."""
        return np.zeros(np.shape(achieved_goal)[:-1], dtype=bool)


class PrimitiveEnv(_SlhapEnv):
    """``slhap/Primitive-v0``: one SLHAP primitive by the youBot in the tire mockup.

    ## Description

    The youBot (omnidirectional base, 5-DOF arm, two-finger gripper) performs one of the
    eight primitives of the tire-rotation task (``primitive="Screw"`` by default) from the
    state the plan (``main1`` by default) has just before its first step of that primitive.
    Physics: the **contact-faithful** Rapier world (millimetre units, dt 1/480 s, contacts
    240/120 Hz), ``frame_skip`` = 12 physics steps per env step (40 Hz control).

    ## Action Space

    ``Box(-1, 1, (9,), float32)``, scaled to the youBot's limits; values outside [-1, 1]
    are clipped; NaN/inf or a wrong shape raise ``ValueError``.

    | Num | Action                   | Min | Max | Scale                       |
    |-----|--------------------------|-----|-----|-----------------------------|
    | 0   | base forward velocity    | -1  | 1   | × 0.8 m/s (base frame)      |
    | 1   | base left velocity       | -1  | 1   | × 0.8 m/s (base frame)      |
    | 2   | base yaw rate            | -1  | 1   | × 1.5 rad/s                 |
    | 3-7 | arm joint 1-5 velocity   | -1  | 1   | × 1.5708 rad/s (1)          |
    | 8   | gripper                  | -1  | 1   | -1 closed … +1 open (2)     |

    (1) The arm reference is integrated within the joint limits and tracked by the PD
    motors. (2) 0-11.5 mm per finger; an object stays held only while the fingers squeeze
    it: keep the gripper near -1.

    ## Observation Space

    ``Box(-inf, inf, (70,), float32)`` in the tire mockup (``7 × objects`` more or fewer
    in other scenes). "tip" is the fingertip frame; quaternions are x, y, z, w.

    | Num   | Observation                       | Min  | Max    | Unit  | Frame |
    |-------|-----------------------------------|------|--------|-------|-------|
    | 0-1   | base x, y                         | -inf | inf    | m     | world |
    | 2-3   | sin, cos of the base yaw          | -1   | 1      |       | world |
    | 4-5   | base velocity x, y                | -inf | inf    | m/s   | world |
    | 6     | base yaw rate                     | -inf | inf    | rad/s |       |
    | 7-11  | arm joint 1-5 positions           | -inf | inf    | rad   |       |
    | 12-16 | arm joint 1-5 velocities          | -inf | inf    | rad/s |       |
    | 17-18 | finger 1, 2 positions             | 0    | 0.0115 | m     |       |
    | 19-21 | fingertip position                | -inf | inf    | m     | world |
    | 22-25 | fingertip orientation (w ≥ 0)     | -1   | 1      |       | world |
    | 26-28 | nut 1 position                    | -inf | inf    | m     | tip   |
    | 29-32 | nut 1 orientation                 | -1   | 1      |       | tip   |
    | 33-39 | nut 2 position, orientation       |      |        | m     | tip   |
    | 40-46 | nut 3 position, orientation       |      |        | m     | tip   |
    | 47-53 | tire position, orientation        |      |        | m     | tip   |
    | 54-56 | goal position                     | -inf | inf    | m     | tip   |
    | 57-59 | goal minus target object position | -inf | inf    | m     | world |
    | 60-67 | one-hot primitive (3)             | 0    | 1      |       |       |
    | 68    | the fingers hold the target       | 0    | 1      |       |       |
    | 69    | fraction of the task done         | 0    | 1      |       |       |

    (3) In the order PickUpNut, PutDownNut, Screw, Unscrew, PickUpTire, PutDownTire, Hang,
    Unhang. Objects come in scene order; the target is the step's moving object.

    ## Rewards

    ``reward_type="dense"`` (default): ``-(d_reach + d_goal)`` each step, plus 10 on
    success; d_reach = fingertip to the target's grasp point (nut centre, tire knob),
    d_goal = target object origin to its goal position (m). A distance-to-goal reward, not
    the distance to the learned TSR. ``"sparse"``: 1 on success, else 0.

    The goal: 5 cm above its start for PickUp*; 3 cm above the studs' tops for Unscrew and
    Unhang; the stud (on the flange or on the hung wheel) for Screw; the hub for Hang; for
    PutDown* a spot drawn on the free table 10-25 cm from where the object was picked up.

    ## Starting State

    The plan's symbolic state before the step, put into the physics: placed nuts and tire
    (``World::place``); an object the plan has in the hand is grasped by the youBot's
    fingers where it lies on the table and lifted (5 cm for a nut, 3.5 cm for the tire).
    The base starts near its scene pose (±5 cm, ±0.1 rad), the arm folded (±0.05 rad).
    Starts with a grasp are the same for every seed; a put-down's goal spot is drawn per
    seed.

    ## Episode End

    Termination, on success, by the sim's physics predicates (tolerances):

    - PickUp*: held (both fingers touch it, nothing else does), lifted ≥ 3 cm;
    - PutDown*: within 2 cm (nut) or 4 cm (tire) of the goal spot across the table,
      upright within 10°, released and at rest on the table;
    - Screw: ``nut_seated`` (axes within 1.5 mm, on the flange or wheel, at rest);
    - Hang: ``tire_hung``;
    - Unscrew, Unhang: held and ≥ 1 cm above the studs' tops.

    Truncation: after ``max_episode_steps`` = 400 steps (10 s) by ``TimeLimit``; when the
    physics blows up (NaN, a body outside a 20 m box), with ``info["error"]``. A random
    policy succeeds in at most 2 of 100 episodes of any primitive (``slhap.evaluate``).

    ## Arguments

    - ``primitive``: ``"Screw"`` (default), ``"PickUpNut"``, ``"PutDownNut"``,
      ``"Unscrew"``, ``"PickUpTire"``, ``"PutDownTire"``, ``"Hang"``, ``"Unhang"``, or
      abbreviations (``"S"``, ``"PUN"``, …);
    - ``plan``: where the start state comes from (default ``"main1"``);
    - ``reward_type``: ``"dense"`` (default) or ``"sparse"``;
    - ``frame_skip``: physics steps per env step (default 12);
    - ``render_mode``: None or ``"rgb_array"`` (480×480 uint8, the ball marks the goal);
    - ``scene``: a scene file or ``"builtin:<name>"``; ``width``, ``height``: render size.

    Info keys: ``is_success`` (bool), ``holding`` (bool: the fingers hold the target); at
    reset ``episode_seed``; ``error`` (str) when the physics failed.

    >>> import gymnasium as gym, slhap
    >>> env = gym.make("slhap/Primitive-v0", primitive="PutDownNut")
    >>> obs, info = env.reset(seed=0)
    >>> obs.shape
    (70,)
    >>> goal_minus_target = obs[57:60]
    >>> obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    ## Vectorized Environment

    ``gym.make_vec("slhap/Primitive-v0", num_envs=8,
    vectorization_mode="vector_entry_point")`` steps N environments in Rust with rayon
    (``PrimitiveVectorEnv``, autoreset NEXT_STEP); sub-environment i follows the single
    environment reset with seed s + i.

    ## Version History

    - v0 (2026-12-22): a put-down succeeds only in its goal region, drawn away from the
      pick-up (before: anywhere on the table, which a random policy reached in 20 of 20
      episodes).
    - v0: initial version.
    """

    _kind = "primitive"

    def __init__(
        self,
        render_mode: str | None = None,
        primitive: str = "Screw",
        plan: str = "main1",
        reward_type: str = "dense",
        frame_skip: int | None = None,
        scene: str | None = None,
        width: int | None = None,
        height: int | None = None,
    ):
        super().__init__(**_own(locals()))
        self.primitive = primitive


class TireRotationEnv(_SlhapEnv):
    """``slhap/TireRotation-v0``: the whole plan ``main1`` (14 primitives) by the youBot.

    ## Description

    A long-horizon task: main1 = PickUpTire, Hang (left hub), PickUpNut, Screw, Unscrew,
    PutDownNut, Unhang, Hang (right hub), PickUpNut, Screw, Unscrew, PutDownNut, Unhang,
    PutDownTire. The steps must be achieved in order; the observation always describes
    the current one. Physics as in ``Primitive-v0`` (contact-faithful, 40 Hz control).

    ## Action Space

    ``Box(-1, 1, (9,), float32)``, as in ``Primitive-v0`` (see its table).

    ## Observation Space

    ``Box(-inf, inf, (70,), float32)``, indexed as in ``Primitive-v0`` (see its table),
    for the current plan step; index 69 is the fraction of the plan done.

    ## Rewards

    +1 each time the current step's success predicate holds (then the next step begins),
    else 0. The predicates are ``Primitive-v0``'s; a put-down's goal spot is the object's
    spot on the table in the scene file.

    ## Starting State

    The plan's initial state (the wheel and the nuts on the table); the base near its scene
    pose (±5 cm, ±0.1 rad), the arm folded (±0.05 rad).

    ## Episode End

    Termination when every step of the plan is achieved. Truncation after
    ``max_episode_steps`` = 6000 steps (150 s) by ``TimeLimit``; when the physics blows up,
    with ``info["error"]``.

    ## Arguments

    ``plan`` (default ``"main1"``; any plan name or file), ``frame_skip`` (default 12),
    ``render_mode`` (None or ``"rgb_array"``; the ball marks the current step's goal),
    ``scene``, ``width``/``height``. Info keys: ``is_success`` (bool: the whole plan is
    done), ``steps_done`` (int), ``current`` (str: the current step, e.g.
    ``"Screw(nut 1, left hub stud 1)"``); at reset ``episode_seed``; ``error`` (str).

    ## Version History

    - v0 (2026-12-22): a put-down step succeeds only within 2 cm (nut) or 4 cm (tire) of
      its table spot, upright and at rest (before: anywhere on the table).
    - v0: initial version.
    """

    _kind = "tire_rotation"

    def __init__(
        self,
        render_mode: str | None = None,
        plan: str = "main1",
        frame_skip: int | None = None,
        scene: str | None = None,
        width: int | None = None,
        height: int | None = None,
    ):
        super().__init__(**_own(locals()))
