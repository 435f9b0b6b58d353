"""Evaluation through alight's evaluator: the held-out episodes and the report of `alight eval`."""
import json
import os

from . import _alight


def load_policy(path):
    """A policy file as a callable: its actor on an observation vector (env built with the policy's
    `observation` and `base_pilot`). evaluate() flies it whole, terminal guidance included."""
    return _alight.Policy(os.fspath(path))


def _pilot(entry):
    """(name, spec or callable) from a pilot name, a policy file, a Policy, a callable or a (name, pilot) pair."""
    name = ""
    if isinstance(entry, tuple):
        name, entry = entry
    if isinstance(entry, _alight.Policy):
        return name, "policy:" + entry.path
    if isinstance(entry, (str, os.PathLike)):
        return name, os.fspath(entry)
    if callable(entry):
        return name or getattr(entry, "__name__", "python"), entry
    raise TypeError(f"pilot ({entry!r}) must be a pilot name, a policy file, an alight.Policy or a callable")


def evaluate(pilots, scenarios, episodes=200, *, seed=None, first_episode=0, threads=1, camera="oracle",
             observation="scenario", processing_latency=0.01):
    """Flies each pilot on the same held-out episodes of each scenario file (docs/eval.md).

    pilots: one or a list of: a pilot name ("pid", "cheater", "hold", ...), a policy file, an
    alight.Policy, a callable obs -> action (it sees the `observation` vector; below the blind height
    the terminal guidance flies, as for every learned pilot), or a (name, pilot) pair.
    Returns the report `alight eval --report` writes, as a dict.
    """
    if isinstance(pilots, (str, os.PathLike, tuple, _alight.Policy)) or callable(pilots):
        pilots = [pilots]
    if isinstance(scenarios, (str, os.PathLike)):
        scenarios = [scenarios]
    report = _alight._evaluate([_pilot(p) for p in pilots], [os.fspath(s) for s in scenarios], episodes, seed,
                               first_episode, threads, camera, observation, processing_latency)
    return json.loads(report)
