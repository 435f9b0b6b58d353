"""alight: a scenario engine for vision-based autonomous landing of multicopters (docs/python.md).

    env = alight.LandingEnv(["scenarios/library/pad.yaml"], seed=1)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
"""
from ._alight import InputError, Policy, check_scenario, load_scenario, sample_scenario
from .envs import LandingEnv, VectorLandingEnv
from .evaluation import evaluate, load_policy
from .spaces import Box

__all__ = ["Box", "InputError", "LandingEnv", "Policy", "VectorLandingEnv", "check_scenario", "evaluate",
           "load_policy", "load_scenario", "sample_scenario"]

try:  # Gymnasium is optional (not a Debian package): registered when it is there.
    import gymnasium as _gymnasium

    if "alight/Landing-v0" not in _gymnasium.registry:
        _gymnasium.register(id="alight/Landing-v0", entry_point="alight.envs:LandingEnv")
except ImportError:
    pass
