"""alight.LandingEnv against the Gymnasium API contract and against the C++ environment."""
import numpy as np
import pytest

import alight
from conftest import BAD, PAD, SHIP, SHORT, TRUCK


def run_demo(env, seed=None, options=None):
    """Flies one episode with the PID baseline's actions; returns observations, rewards and the last step."""
    obs, info = env.reset(seed=seed, options=options)
    observations, rewards = [obs], []
    while True:
        obs, reward, terminated, truncated, info = env.step(env.demo_action())
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            return np.array(observations), np.array(rewards), terminated, truncated, info


def test_spaces_and_dtypes():
    env = alight.LandingEnv(PAD)
    obs, info = env.reset(seed=3)
    assert env.observation_kind == "paper"
    assert env.observation_space.shape == (9,) and env.observation_space.dtype == np.float32
    assert env.action_space.shape == (2,) and env.action_space.dtype == np.float32
    assert obs.dtype == np.float32 and obs.shape == (9,)
    assert env.observation_space.contains(obs)
    a = env.action_space.sample()
    assert a.dtype == np.float32 and env.action_space.contains(a)
    obs, reward, terminated, truncated, info = env.step(a)
    assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
    assert env.observation_space.contains(obs)
    assert info["end"] == "running" and info["true_relative_position"].shape == (3,)
    extended = alight.LandingEnv(TRUCK, observation="estimated", base_pilot="pid")
    obs, _ = extended.reset(seed=1)
    assert obs.shape == (15,) and extended.observation_space.contains(obs)


def test_reset_is_deterministic_by_seed():
    a, b = alight.LandingEnv(TRUCK), alight.LandingEnv(TRUCK)
    oa, ia = a.reset(seed=42)
    ob, ib = b.reset(seed=42)
    assert np.array_equal(oa, ob) and ia["episode"] == 0
    rng = np.random.default_rng(0)
    for _ in range(30):
        act = rng.uniform(-0.3, 0.3, 2).astype(np.float32)
        sa, sb = a.step(act), b.step(act)
        assert np.array_equal(sa[0], sb[0]) and sa[1] == sb[1]
    # The numbering restarts with a seed and goes on without one.
    o0, i0 = a.reset(seed=42)
    assert np.array_equal(o0, oa) and i0["episode"] == 0
    o1, i1 = a.reset()
    assert i1["episode"] == 1 and not np.array_equal(o1, o0)
    o5, i5 = b.reset(options={"episode": 1})
    assert np.array_equal(o5, o1)
    oc, _ = b.reset(seed=43)
    assert not np.array_equal(oc, oa)


def test_terminated_and_truncated():
    obs, rewards, terminated, truncated, info = run_demo(alight.LandingEnv(PAD), seed=1)
    assert terminated and not truncated
    assert info["end"] == "touchdown" and info["touched_down"] and info["success"]
    assert rewards.max() > 0.5
    _, _, terminated, truncated, info = run_demo(alight.LandingEnv(SHORT), seed=1)
    assert truncated and not terminated and info["end"] == "time_limit"


def test_parity_with_the_cpp_environment():
    """The same seed and actions give bit-identical observations and rewards."""
    for path, episode in ((PAD, 0), (TRUCK, 3)):
        obs, rewards, *_ = run_demo(alight.LandingEnv(path, seed=9), options={"episode": episode})
        cpp_obs, cpp_rewards = alight._alight._cpp_rollout([path], 9, episode)
        assert obs.shape == cpp_obs.shape
        assert np.array_equal(obs, cpp_obs) and np.array_equal(rewards, cpp_rewards)


def test_other_uav_and_render():
    env = alight.LandingEnv(SHIP, uav=1)
    obs, info = env.reset(seed=2)
    image = env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert image.std() > 1.0  # not a blank frame
    with pytest.raises(alight.InputError, match=r"uav \(5\) must be below"):
        alight.LandingEnv(SHIP, uav=5).reset(seed=2)


def test_errors_cross_as_exceptions():
    with pytest.raises(alight.InputError, match=r"bad_key\.yaml:\d+: task\.time_limit \(-3\)"):
        alight.LandingEnv(BAD)
    assert issubclass(alight.InputError, ValueError)
    with pytest.raises(alight.InputError, match="nope.yaml"):
        alight.LandingEnv("nope.yaml")
    with pytest.raises(alight.InputError, match="observation"):
        alight.LandingEnv(PAD, observation="pixels")
    with pytest.raises(ValueError, match="camera"):
        alight.LandingEnv(PAD, camera="lidar")
    env = alight.LandingEnv(PAD)
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0, 0])
    env.reset(seed=0)
    with pytest.raises(ValueError, match="2 numbers"):
        env.step([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="finite"):
        env.step([np.nan, 0.0])
    with pytest.raises(ValueError, match="options"):
        env.reset(options={"epsiode": 3})
    env.step([0.0, 0.0])  # still usable after the refused steps
    run_demo(env, seed=0)
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0.0, 0.0])


def test_rendered_camera():
    """camera="rendered": the EGL renderer and the tracker give the fixes (llvmpipe here)."""
    env = alight.LandingEnv(PAD, camera="rendered")
    obs, _ = env.reset(seed=4)
    oracle = alight.LandingEnv(PAD)
    oracle_obs, _ = oracle.reset(seed=4)
    seen = 0
    for _ in range(20):
        obs, reward, terminated, truncated, _ = env.step(env.demo_action())
        seen += reward > 0
        assert np.all(np.isfinite(obs)) and not (terminated or truncated)
    assert seen > 10  # the tracker found the pad
    report = alight.evaluate("pid", PAD, episodes=1, camera="rendered")
    assert report["scenarios"][0]["pilots"][0]["trials"] == 1
