#!/usr/bin/env python3
"""Tests of the slhap Gymnasium environments (env_py), with plain asserts.

    python tests/python/test_env_py.py [OUT_DIR]

Covers: Gymnasium's check_env on every env; determinism (same seed and actions, identical
observations over 200 steps); native vector and single envs agreeing step for step,
autoresets included; make_vec with vector_entry_point; RecordMcap output read back equal to
the trajectory; Gymnasium's wrappers (RecordEpisodeStatistics, NormalizeObservation,
FlattenObservation, TimeLimit) and Sync/AsyncVectorEnv over every env; pickling; bad actions
and arguments raising ValueError; a Rust panic coming back as RuntimeError; a physics
blow-up truncating with info["error"]. Episode files are left in OUT_DIR (default: a
temporary folder) for the MCAP layout check. Prints "N passed, N failed"; exit 1 on failure.
"""

import json
import pickle
import sys
import tempfile
import time
import traceback
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env
from gymnasium.wrappers import FlattenObservation, NormalizeObservation, RecordEpisodeStatistics, TimeLimit

import slhap
from slhap.wrappers import RecordMcap

IDS = ["slhap/YoubotReach-v0", "slhap/Primitive-v0", "slhap/TireRotation-v0"]
PRIMITIVES = ["PickUpNut", "PutDownNut", "Screw", "Unscrew", "PickUpTire", "PutDownTire", "Hang", "Unhang"]
OUT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="slhap-env-py-"))


def actions(n, seed, hold=False):
    """A fixed sequence of actions; `hold` keeps the gripper closed (held objects stay held)."""
    a = np.random.default_rng(seed).uniform(-1, 1, size=(n, 9)).astype(np.float32)
    if hold:
        a[:, 8] = -1.0
    return a


def equal(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(equal(a[k], b[k]) for k in a)
    return np.array_equal(a, b)


def test_check_env_on_every_env():
    for env_id in IDS:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            env = gym.make(env_id, render_mode="rgb_array")
            check_env(env.unwrapped)
            env.close()
        # Only the infinite observation bounds may be warned about.
        other = [str(w.message) for w in caught if "infinite" not in str(w.message) and "inf" not in str(w.message).lower()]
        assert not other, f"{env_id}: check_env warned: {other}"


def test_every_primitive_starts_and_steps():
    for p in PRIMITIVES:
        env = gym.make("slhap/Primitive-v0", primitive=p)
        obs, info = env.reset(seed=3)
        assert obs.shape == env.observation_space.shape and obs.dtype == np.float32, p
        assert obs[-2 - 8 + PRIMITIVES.index(p)] == 1.0, f"{p}: one-hot"
        for a in actions(3, 1, hold=True):
            obs, r, term, trunc, info = env.step(a)
            assert obs in env.observation_space and isinstance(r, float), p
            if term or trunc:
                break
        env.close()


def test_a_random_policy_rarely_succeeds_on_every_task():
    # Issue 21: no task is solved by chance. 100 episodes of uniform random actions per task,
    # each cut at 80 steps (2 s; opening the gripper used to "put down" an object in 11-27
    # steps); `python -m slhap.evaluate` runs the full 400 and 6000 steps.
    from slhap.evaluate import success_rate, tasks

    for env_id, kwargs in tasks():
        r = success_rate(env_id, "random", episodes=100, max_steps=80, seed=0, **kwargs)
        print(f"    {env_id} {kwargs}: random policy {r['successes']} of 100 in {r['seconds']:.0f} s")
        assert r["successes"] <= 5, r
    # A put-down's goal spot lies 10-25 cm across the table from the held object.
    for p in ["PutDownNut", "PutDownTire"]:
        env = gym.make("slhap/Primitive-v0", primitive=p)
        for seed in range(5):
            obs, _ = env.reset(seed=seed)
            across = float(np.linalg.norm(obs[57:59]))
            assert 0.10 - 1e-6 <= across <= 0.25 + 1e-6, (p, seed, across)
        env.close()


def test_help_shows_the_index_tables_in_lines_that_fit():
    import pydoc

    text = pydoc.render_doc(gym.make("slhap/Primitive-v0").unwrapped, renderer=pydoc.plaintext)
    for row in ["| 57-59 | goal minus target object position | -inf | inf    | m     | world |",
                "| 8   | gripper", "## Starting State", "## Episode End", "## Version History", ">>> "]:
        assert row in text, row
    for cls in (slhap.YoubotReachEnv, slhap.PrimitiveEnv, slhap.TireRotationEnv):
        long = [l for l in cls.__doc__.splitlines() if len(l) > 92]
        assert not long, (cls.__name__, long)


def test_starts_with_a_grasp_hold_the_object():
    for p in ["Screw", "Hang", "PutDownNut"]:
        env = gym.make("slhap/Primitive-v0", primitive=p)
        env.reset(seed=0)
        a = np.zeros(9, np.float32)
        a[8] = -1.0
        _, _, _, _, info = env.step(a)
        assert info["holding"], f"{p}: the start state must hold the object"


def test_determinism_over_200_steps():
    for env_id, hold in [(IDS[0], False), (IDS[1], True), (IDS[2], False)]:
        runs = []
        for _ in range(2):
            env = gym.make(env_id, max_episode_steps=1000)
            obs, _ = env.reset(seed=42)
            trace = [obs]
            for a in actions(200, 5, hold):
                obs, r, term, trunc, _ = env.step(a)
                trace.append(obs)
                if term or trunc:
                    obs, _ = env.reset()
                    trace.append(obs)
            runs.append(trace)
            env.close()
        assert len(runs[0]) == len(runs[1]) and all(equal(a, b) for a, b in zip(*runs)), f"{env_id}: not deterministic"
        # A different seed gives a different start.
        env = gym.make(env_id)
        assert not equal(env.reset(seed=43)[0], runs[0][0]) or env_id == IDS[1], f"{env_id}: seed ignored"


def test_vector_and_single_agree_step_for_step():
    for env_id, n, limit, steps, kwargs in [(IDS[0], 4, 25, 60, {}), (IDS[1], 2, 6, 14, {"primitive": "PickUpNut"})]:
        venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", max_episode_steps=limit, **kwargs)
        assert isinstance(venv.unwrapped, slhap.SlhapVectorEnv)
        singles = [gym.make(env_id, max_episode_steps=limit, **kwargs) for _ in range(n)]
        vobs, _ = venv.reset(seed=10)
        sobs = [e.reset(seed=10 + i)[0] for i, e in enumerate(singles)]
        ended = [False] * n
        acts = actions(steps, 2).reshape(steps, 1, 9).repeat(n, axis=1)
        acts += np.arange(n, dtype=np.float32).reshape(1, n, 1) * 0.1
        acts = np.clip(acts, -1, 1)
        for t in range(steps):
            for i in range(n):
                row = {k: v[i] for k, v in vobs.items()} if isinstance(vobs, dict) else vobs[i]
                assert equal(row, sobs[i]), f"{env_id}: env {i} differs at step {t}"
            vobs, vr, vterm, vtrunc, _ = venv.step(acts[t])
            for i, e in enumerate(singles):
                if ended[i]:
                    sobs[i], _ = e.reset()
                    assert vr[i] == 0 and not vterm[i] and not vtrunc[i]
                    ended[i] = False
                    continue
                sobs[i], r, term, trunc, _ = e.step(acts[t][i])
                assert r == vr[i] and term == vterm[i] and trunc == vtrunc[i], f"{env_id}: env {i} step {t}"
                ended[i] = term or trunc
        assert any(ended) or steps > limit
        venv.close()


def test_make_vec_metadata_and_spaces():
    venv = gym.make_vec("slhap/YoubotReach-v0", num_envs=8, vectorization_mode="vector_entry_point")
    assert venv.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    obs, info = venv.reset(seed=0)
    assert obs in venv.observation_space and obs["observation"].shape == (8, 26)
    obs, r, te, tr, info = venv.step(venv.action_space.sample())
    assert r.shape == (8,) and te.dtype == bool and info["is_success"].shape == (8,)
    r2 = venv.unwrapped.compute_reward(obs["achieved_goal"], obs["desired_goal"], {})
    assert np.array_equal(r2.astype(np.float64), r)
    venv.close()


def test_record_mcap_round_trip():
    env = RecordMcap(gym.make("slhap/YoubotReach-v0", max_episode_steps=30), OUT / "reach", name_prefix="reach")
    obs, _ = env.reset(seed=7)
    traj = {"obs": [obs], "act": [], "rew": [], "term": [], "trunc": []}
    for a in actions(30, 9):
        obs, r, te, tr, _ = env.step(a)
        for k, v in zip(["obs", "act", "rew", "term", "trunc"], [obs, a, r, te, tr]):
            traj[k].append(v)
        if te or tr:
            break
    env.close()
    assert len(env.paths) == 1
    ep = slhap.read_mcap(env.paths[0])
    assert ep["status"] == "complete"
    for k in ["observation", "achieved_goal", "desired_goal"]:
        got = ep["observation"][k]
        assert got.dtype == np.float32 and np.array_equal(got, np.stack([o[k] for o in traj["obs"]])), k
    assert np.array_equal(ep["action"], np.stack(traj["act"]).astype(np.float64))
    assert np.array_equal(ep["reward"], np.array(traj["rew"])) and ep["truncated"][-1] and not ep["terminated"].any()
    assert ep["poses"].shape == (31, len(ep["frame_names"]), 7) and ep["time"][1] == 0.05
    # The recorded state is the observed one: arm joints and the fingertip's link.
    arm = np.stack([o["observation"][7:12] for o in traj["obs"]])
    assert np.allclose(ep["joint_positions"][:, :5], arm, atol=1e-6)
    assert ep["metadata"]["extra"]["env_id"] == "slhap/YoubotReach-v0" and ep["metadata"]["seed"] == 7
    check_agent_topics(env.paths[0], 30)
    # Replay by the recorded episode seed: the same start.
    env2 = gym.make("slhap/YoubotReach-v0")
    o, _ = env2.reset(options={"episode_seed": int(ep["metadata"]["extra"]["episode_seed"])})
    assert equal(o, traj["obs"][0])
    # A Primitive episode cut by close() is partial, and Box observations come back as an array.
    env = RecordMcap(gym.make("slhap/Primitive-v0", primitive="PickUpNut"), OUT / "primitive", name_prefix="pun")
    obs, _ = env.reset(seed=1)
    first = obs
    for a in actions(10, 3):
        env.step(a)
    env.close()
    ep = slhap.read_mcap(env.paths[0])
    assert ep["status"].startswith("partial") and ep["observation"].shape == (11, 70)
    assert np.array_equal(ep["observation"][0], first)


def check_agent_topics(path, steps):
    """Every /agent/* message validates against the JSON schema registered in the file."""
    try:
        import jsonschema
        from mcap.reader import make_reader
    except ImportError:  # the layout checker's packages are not installed: skip this part
        return
    counts = {}
    with open(path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages():
            if not channel.topic.startswith("/agent/"):
                continue
            msg = json.loads(message.data)
            jsonschema.validate(msg, json.loads(schema.data))
            assert msg["timestamp"]["sec"] * 10**9 + msg["timestamp"]["nsec"] == message.log_time
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    assert counts == {"/agent/observation": steps + 1, "/agent/action": steps, "/agent/reward": steps}, counts


def test_gymnasium_wrappers_over_every_env():
    for env_id in IDS:
        env = gym.make(env_id)
        if isinstance(env.observation_space, gym.spaces.Dict):
            env = FlattenObservation(env)
        env = RecordEpisodeStatistics(NormalizeObservation(TimeLimit(env, max_episode_steps=4)))
        obs, _ = env.reset(seed=0)
        done = False
        for a in actions(6, 0, hold=True):
            obs, r, te, tr, info = env.step(a)
            assert obs in env.observation_space or obs.dtype == np.float64
            if te or tr:
                done = True
                assert "episode" in info and info["episode"]["l"] <= 4
                break
        assert done, env_id
        env.close()


def test_sync_and_async_vector_envs_and_pickling():
    for env_id in IDS:
        env = gym.make(env_id)
        clone = pickle.loads(pickle.dumps(env))
        assert equal(clone.reset(seed=5)[0], env.reset(seed=5)[0]), env_id
        for mode in ["sync", "async"]:
            venv = gym.make_vec(env_id, num_envs=2, vectorization_mode=mode)
            obs, _ = venv.reset(seed=1)
            for a in actions(3, 4, hold=True):
                obs, r, te, tr, _ = venv.step(np.stack([a, a]))
            assert r.shape == (2,), (env_id, mode)
            venv.close()
        native = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point")
        copy = pickle.loads(pickle.dumps(native.unwrapped))
        assert equal(copy.reset(seed=3)[0], native.reset(seed=3)[0])
        native.close()


def expect(exc, f, words):
    try:
        f()
    except exc as e:
        assert all(w in str(e) for w in words), f"message {e!r} lacks {words}"
        return
    raise AssertionError(f"expected {exc.__name__}")


def test_bad_actions_and_arguments_raise():
    env = gym.make("slhap/YoubotReach-v0").unwrapped
    env.reset(seed=0)
    bad = np.zeros(9, np.float32)
    bad[3] = np.nan
    expect(ValueError, lambda: env.step(bad), ["element 3", "NaN"])
    expect(ValueError, lambda: env.step(np.zeros(8, np.float32)), ["9"])
    expect(ValueError, lambda: env.step(np.zeros((1, 9))), ["shape"])
    expect(ValueError, lambda: env.step(np.full(9, np.inf)), ["inf"])
    env.step([0.0] * 9)  # lists and float64 are converted
    venv = gym.make_vec("slhap/YoubotReach-v0", num_envs=2, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    expect(ValueError, lambda: venv.step(np.zeros((3, 9))), ["shape"])
    expect(ValueError, lambda: venv.step(np.full((2, 9), np.nan)), ["env 0"])
    expect(ValueError, lambda: gym.make("slhap/Primitive-v0", primitive="Dance"), ["Dance", "Screw"])
    expect(ValueError, lambda: gym.make("slhap/YoubotReach-v0", reward_type="shaped"), ["reward_type"])
    expect(ValueError, lambda: slhap.PrimitiveVectorEnv(num_envs=1, physics="kinematic"), ["physics", "kinematic"])
    expect(ValueError, lambda: gym.make("slhap/YoubotReach-v0", distance_threshold=-1.0), ["distance_threshold"])


def test_panics_and_blow_ups_do_not_crash():
    env = gym.make("slhap/Primitive-v0", primitive="Unscrew").unwrapped
    env.reset(seed=0)
    expect(RuntimeError, env._core._panic_for_test, ["panic"])
    expect(RuntimeError, lambda: env.step(np.zeros(9, np.float32)), ["reset"])
    env.reset(seed=0)
    env.step(np.zeros(9, np.float32))
    env._core._blow_up_for_test()
    obs, r, te, tr, info = env.step(np.zeros(9, np.float32))
    assert tr and not te and "physics blew up" in info["error"] and np.isfinite(obs).all()
    expect(RuntimeError, lambda: env.step(np.zeros(9, np.float32)), ["reset"])
    env.reset(seed=1)
    env.close()
    env.close()  # idempotent


def test_render():
    env = gym.make("slhap/YoubotReach-v0", render_mode="rgb_array")
    env.reset(seed=0)
    img = env.render()
    assert img.shape == (480, 480, 3) and img.dtype == np.uint8 and img.std() > 10
    assert env.metadata["render_fps"] == 20


def test_validate_runs_the_closed_loop_and_records_the_command():
    # The taught command "add three nuts to the right hub", executed by the youBot with the
    # skills learned from user 1's identified demonstrations, recorded for the layout check.
    report = slhap.validate(command=1, record=OUT / "validate")
    assert [s["primitive"] for s in report["summary"]] == [
        "PickUpNut", "Screw", "Unscrew", "PutDownNut", "PickUpTire", "Hang", "Unhang", "PutDownTire"]
    assert all(s["successes"] == s["attempted"] == 1 for s in report["summary"]), report["summary"]
    assert all("identified" in l["source"] for l in report["learned"])
    (c,) = report["commands"]
    assert len(c["seated"]) == c["studs"] == 3, c["seated"]
    assert (OUT / "validate" / "add_three_nuts_seed0.mcap").stat().st_size > 10_000
    expect(ValueError, lambda: slhap.validate(perturb=5000), ["perturb=5000"])
    expect(ValueError, lambda: slhap.validate(scene="/nonexistent/scene.toml"), ["/nonexistent/scene.toml"])
    expect(ValueError, lambda: slhap.validate(source="oracle"), ["source"])
    expect(ValueError, lambda: slhap.validate(perception=-1.0), ["perception=-1", "from 0 to 10"])


def main():
    tests = [(n, f) for n, f in globals().items() if n.startswith("test_") and callable(f)]
    failed = 0
    for name, f in tests:
        t = time.time()
        try:
            f()
            print(f"ok   {name} ({time.time() - t:.1f} s)")
        except Exception:
            failed += 1
            print(f"FAIL {name} ({time.time() - t:.1f} s)")
            traceback.print_exc()
    print(f"{len(tests) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
