"""The Gymnasium environments over alight's C++ core (docs/python.md)."""
import os

import numpy as np

from . import _alight
from .spaces import Box

try:
    import gymnasium as _gym

    _EnvBase = _gym.Env
except ImportError:
    _gym = None
    _EnvBase = object


def _paths(scenarios):
    if isinstance(scenarios, (str, os.PathLike)):
        scenarios = [scenarios]
    return [os.fspath(s) for s in scenarios]


class LandingEnv(_EnvBase):
    """One landing episode at a time (Gymnasium's Env API).

    Episode e (counted from the last reset with a seed) is episode e of scenario file e mod count under
    that seed; reset(options={"episode": k, "scenario": j}) picks one exactly. With a scenario file's own
    seed, episode k is the k-th held-out episode of `alight eval`.
    """

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, scenarios, uav=0, observation="scenario", camera="oracle", seed=0, base_pilot="none",
                 residual_scale=1.0, processing_latency=0.01, render_mode="rgb_array"):
        self._core = _alight._Env(_paths(scenarios), uav=uav, observation=observation, camera=camera, seed=seed,
                                  base_pilot=base_pilot, residual_scale=residual_scale,
                                  processing_latency=processing_latency)
        self.render_mode = render_mode
        n = self._core.observation_size
        # Every observation vector is normalised and clipped to [-1, 1] (docs/training.md).
        self.observation_space = Box(-1.0, 1.0, (n,), np.float32)
        self.action_space = Box(-1.0, 1.0, (2,), np.float32)
        self.observation_kind = self._core.observation_kind
        self._started = False

    def reset(self, *, seed=None, options=None):
        if _gym is not None:
            super().reset(seed=seed)
        options = options or {}
        unknown = set(options) - {"episode", "scenario"}
        if unknown:
            raise ValueError(f"reset options ({', '.join(sorted(unknown))}) must be among: episode, scenario")
        obs, info = self._core.reset(seed=seed, episode=options.get("episode"), scenario=options.get("scenario"))
        self._started = True
        return obs, info

    def step(self, action):
        if not self._started:
            raise RuntimeError("step() before reset()")
        return self._core.step(action)

    def demo_action(self):
        """The PID baseline's action for the current observation (call at every step of an episode, or never)."""
        return self._core.demo_action()

    def render(self):
        """What the down-looking camera sees now: an H x W x 3 uint8 RGB image (the EGL renderer)."""
        return self._core.render()

    def close(self):
        self._core = None


class VectorLandingEnv:
    """`num_envs` environments stepped on C++ threads with the GIL released (Gymnasium's vector API).

    Environment i flies episodes i, i + n, i + 2n, ... under the seed, so results do not depend on
    `threads`. Autoreset: the step that ends an episode returns the next episode's first observation;
    the last one is info["final_observation"][i] (mask info["_final_observation"]), with
    info["final_info"][i]. info["true_state"] is the true UAV-minus-pad position and velocity (n x 6).
    """

    metadata = {"autoreset_mode": "same-step"}

    def __init__(self, num_envs, scenarios, uav=0, observation="scenario", camera="oracle", seed=0,
                 base_pilot="none", residual_scale=1.0, processing_latency=0.01, threads=2):
        self._core = _alight._VectorEnv(num_envs, _paths(scenarios), uav=uav, observation=observation,
                                        camera=camera, seed=seed, base_pilot=base_pilot,
                                        residual_scale=residual_scale, processing_latency=processing_latency,
                                        threads=threads)
        self.num_envs = num_envs
        d = self._core.observation_size
        self.single_observation_space = Box(-1.0, 1.0, (d,), np.float32)
        self.single_action_space = Box(-1.0, 1.0, (2,), np.float32)
        self.observation_space = Box(-1.0, 1.0, (num_envs, d), np.float32)
        self.action_space = Box(-1.0, 1.0, (num_envs, 2), np.float32)

    def reset(self, *, seed=None, options=None):
        if options:
            raise ValueError("VectorLandingEnv.reset takes no options")
        obs = self._core.reset(seed=seed)
        infos = [self._core.info(i) for i in range(self.num_envs)]
        state = np.stack([np.concatenate([f["true_relative_position"], f["true_relative_velocity"]]) for f in infos])
        return obs, {"true_state": state}

    def step(self, actions):
        obs, rewards, terminated, truncated, state = self._core.step(actions)
        info = {"true_state": state}
        ended = terminated | truncated
        if ended.any():
            final_obs = np.empty(self.num_envs, dtype=object)
            final_info = np.empty(self.num_envs, dtype=object)
            for i in np.flatnonzero(ended):
                final_obs[i] = self._core.final_observation(int(i))
                final_info[i] = self._core.final_info(int(i))
            info["final_observation"], info["_final_observation"] = final_obs, ended
            info["final_info"], info["_final_info"] = final_info, ended.copy()
        return obs, rewards, terminated, truncated, info

    def close(self):
        self._core = None
