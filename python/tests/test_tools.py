"""Scenario tools, policy files and alight.evaluate against `alight eval`."""
import json
import os
import subprocess

import numpy as np
import pytest

import alight
from conftest import ALIGHT, BAD, PAD, POLICY


def test_load_scenario():
    spec = alight.load_scenario(PAD)
    assert spec["name"] == "paper_fixed_target" and spec["seed"] == 11
    assert spec["carrier"]["type"] == "pad"  # merged from the file itself
    assert "uniform" in spec["uavs"][0]["position"][0]  # distributions stay in place
    assert "task" in spec  # and what `extends: base.yaml` brought
    with pytest.raises(alight.InputError, match="nope.yaml"):
        alight.load_scenario("nope.yaml")


def test_check_and_sample_scenario(tmp_path):
    r = alight.check_scenario(PAD, draws=4)
    assert r["name"] == "paper_fixed_target" and r["uavs"] == 1 and r["distributions"] > 0
    text = alight.sample_scenario(PAD, seed=3, episode=2)
    assert text == alight.sample_scenario(PAD, seed=3, episode=2)
    assert text != alight.sample_scenario(PAD, seed=3, episode=1)
    concrete = tmp_path / "concrete.yaml"
    concrete.write_text(text)
    assert alight.check_scenario(str(concrete))["distributions"] == 0
    with pytest.raises(alight.InputError, match=r"time_limit \(-3\)"):
        alight.check_scenario(BAD)


def test_policy_callable():
    policy = alight.load_policy(POLICY)
    assert policy.observation == "paper" and policy.base_pilot == "none" and policy.input_size == 9
    env = alight.LandingEnv(PAD, observation=policy.observation)
    obs, _ = env.reset(seed=0)
    action = policy(obs)
    assert action.shape == (2,) and action.dtype == np.float32 and np.all(np.abs(action) <= 1)
    with pytest.raises(ValueError, match=r"shape \(9,\)"):
        policy(np.zeros(4))
    assert not policy.recurrent


@pytest.mark.skipif(not os.path.exists(ALIGHT), reason="the alight binary is not built")
def test_recurrent_policy_keeps_its_state_until_reset(tmp_path):
    # A tiny PPO run with a recurrent actor: its policy file carries the GRU.
    subprocess.run([ALIGHT, "train", PAD, "--out", str(tmp_path), "--episodes", "4", "--envs", "4", "--quiet",
                    "--set", "actor_memory=4", "--set", "validate_episodes=0"], check=True, capture_output=True)
    policy = alight.load_policy(tmp_path / "policy.yaml")
    assert policy.recurrent
    obs = np.linspace(-0.5, 0.5, policy.input_size, dtype=np.float32)
    first = policy(obs)
    assert not np.array_equal(policy(obs), first)  # the same input, a state that moved on
    policy.reset()
    assert np.array_equal(policy(obs), first)


@pytest.mark.skipif(not os.path.exists(ALIGHT), reason="the alight binary is not built")
def test_evaluate_matches_alight_eval(tmp_path):
    """The same held-out episodes and the same report as the command line, to the bit."""
    report = tmp_path / "eval.json"
    subprocess.run([ALIGHT, "eval", "pid", PAD, "--pilot", POLICY, "--episodes", "6", "--threads", "2",
                    "--quiet", "--report", str(report)], check=True, capture_output=True)
    cli = json.loads(report.read_text())
    py = alight.evaluate(["pid", POLICY], PAD, episodes=6, threads=2)
    assert py == cli
    # A Python callable flying the policy's actor lands the same episodes the same way.
    policy = alight.load_policy(POLICY)
    calls = []

    def actor(obs):
        calls.append(1)
        return policy(obs)

    mine = alight.evaluate(("mine", actor), PAD, episodes=6, observation="paper")
    theirs = cli["scenarios"][0]["pilots"][1]
    got = mine["scenarios"][0]["pilots"][0]
    assert got["pilot"] == "mine" and calls
    for key in ("successes", "touchdowns", "touchdown_error_m", "vertical_speed_mean", "return_mean", "ends"):
        assert got[key] == theirs[key]


def test_evaluate_errors():
    with pytest.raises(alight.InputError, match="pilot"):
        alight.evaluate("nobody", PAD, episodes=1)

    def bad(obs):
        return [np.nan, 0]

    with pytest.raises(ValueError, match="finite"):
        alight.evaluate(bad, PAD, episodes=1, observation="paper")

    def raises(obs):
        raise KeyError("from the pilot")

    with pytest.raises(KeyError, match="from the pilot"):
        alight.evaluate(raises, PAD, episodes=1, observation="paper")
