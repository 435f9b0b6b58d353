"""alight.VectorLandingEnv: n environments on threads, against n single environments."""
import numpy as np
import pytest

import alight
from conftest import PAD, TRUCK


def roll(vec, steps, seed=5):
    rng = np.random.default_rng(1)
    obs, _ = vec.reset(seed=seed)
    out = [obs]
    rewards, ends, finals = [], [], []
    for _ in range(steps):
        actions = rng.uniform(-0.2, 0.2, (vec.num_envs, 2)).astype(np.float32)
        obs, r, term, trunc, info = vec.step(actions)
        out.append(obs)
        rewards.append(r)
        ends.append(term | trunc)
        finals.append(info.get("final_observation"))
    return np.array(out), np.array(rewards), np.array(ends), finals


def test_shapes_dtypes_and_thread_independence():
    a = alight.VectorLandingEnv(3, [PAD, TRUCK], observation="extended", threads=1)
    b = alight.VectorLandingEnv(3, [PAD, TRUCK], observation="extended", threads=3)
    assert a.observation_space.shape == (3, 13) and a.single_action_space.shape == (2,)
    oa, ra, ea, _ = roll(a, 60)
    ob, rb, eb, _ = roll(b, 60)
    assert oa.dtype == np.float32 and ra.dtype == np.float64 and ea.dtype == bool
    assert np.array_equal(oa, ob) and np.array_equal(ra, rb) and np.array_equal(ea, eb)


def test_matches_single_environments_with_autoreset():
    """Environment i flies episodes i, i + n, ... of the seed; an ended episode is reset in the same step."""
    n, seed = 2, 7
    vec = alight.VectorLandingEnv(n, PAD, seed=seed)
    obs, _ = vec.reset(seed=seed)
    singles = [alight.LandingEnv(PAD, seed=seed) for _ in range(n)]
    episode = list(range(n))
    for i, s in enumerate(singles):
        o, _ = s.reset(seed=seed, options={"episode": episode[i]})
        assert np.array_equal(o, obs[i])
    ended_count = 0
    for _ in range(400):
        actions = np.zeros((n, 2), np.float32)
        obs, rewards, terminated, truncated, info = vec.step(actions)
        for i, s in enumerate(singles):
            o, r, te, tr, si = s.step(actions[i])
            assert r == rewards[i] and te == terminated[i] and tr == truncated[i]
            assert np.allclose(info["true_state"][i], np.concatenate(
                [si["true_relative_position"], si["true_relative_velocity"]]), atol=0, rtol=0) or te or tr
            if te or tr:
                ended_count += 1
                assert info["_final_observation"][i]
                assert np.array_equal(info["final_observation"][i], o)
                assert info["final_info"][i]["end"] == si["end"]
                episode[i] += n
                o, _ = s.reset(options={"episode": episode[i]})
            assert np.array_equal(o, obs[i])
    assert ended_count >= 2


def test_bad_actions_raise():
    vec = alight.VectorLandingEnv(2, PAD)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2, 2\)"):
        vec.step(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="environment 1"):
        vec.step(np.array([[0, 0], [np.inf, 0]], np.float32))
    vec.step(np.zeros((2, 2)))
