#!/usr/bin/python3
"""`alight bench python`: alight.VectorLandingEnv's steps/s against the same stepping in C++ alone.

The same scenario, seed and (zero) actions on both sides, so both fly the same episodes; each figure is
the best of --repeats, interleaved. The Python side's cost is its time over the C++ time, less one.
"""
import argparse
import json
import os
import sys
import time

import numpy as np

import alight
from alight import _alight

# gym-pybullet-drones' published rate, for comparison (its README: about 5,000 drone-steps/s at 1 kHz
# physics on one laptop core, PyBullet): physics steps per second.
GYM_PYBULLET_DRONES = 5000.0


def python_seconds(n, task, threads, steps, seed):
    env = alight.VectorLandingEnv(n, task, seed=seed, threads=threads)
    env.reset(seed=seed)
    actions = np.zeros((n, 2), np.float32)
    start = time.perf_counter()
    for _ in range(steps):
        env.step(actions)
    return time.perf_counter() - start


def pilot_period(task):
    """[s] between pilot steps: the time one step advances the episode."""
    env = alight.LandingEnv(task)
    _, info = env.reset(seed=0)
    t0 = info["t"]
    _, _, _, _, info = env.step([0.0, 0.0])
    return info["t"] - t0


def main():
    root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--task", default=os.path.join(root, "scenarios", "library", "paper_fixed_target.yaml"))
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--steps", type=int, default=2000, help="vector steps per measurement")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--json", action="store_true")
    args = p.parse_args()

    period = pilot_period(args.task)
    rows = []
    for n in (1, 8):
        cpp, py = [], []
        for _ in range(args.repeats):
            cpp.append(_alight._step_without_python(n, [args.task], args.threads, args.steps, 1))
            py.append(python_seconds(n, args.task, args.threads, args.steps, 1))
        c, q = min(cpp), min(py)
        env_steps = n * args.steps
        rows.append({"num_envs": n, "threads": min(args.threads, n), "vector_steps": args.steps,
                     "cpp_env_steps_per_s": env_steps / c, "python_env_steps_per_s": env_steps / q,
                     "python_overhead": q / c - 1.0,
                     "python_physics_steps_per_s": env_steps * round(period / 0.001) / q})
    if args.json:
        print(json.dumps({"benchmark": "python", "pilot_period_s": period, "rows": rows,
                          "gym_pybullet_drones_physics_steps_per_s": GYM_PYBULLET_DRONES}, indent=2))
        return 0
    print(f"bench python: VectorLandingEnv against the C++ stepping alone ({os.path.basename(args.task)}, "
          f"pilot period {1000 * period:.0f} ms, best of {args.repeats} x {args.steps} steps)")
    print(f"{'envs':>4} {'threads':>7} {'C++ env steps/s':>16} {'Python env steps/s':>19} {'Python cost':>12} "
          f"{'physics steps/s':>16}")
    for r in rows:
        print(f"{r['num_envs']:>4} {r['threads']:>7} {r['cpp_env_steps_per_s']:>16.0f} "
              f"{r['python_env_steps_per_s']:>19.0f} {100 * r['python_overhead']:>11.1f}% "
              f"{r['python_physics_steps_per_s']:>16.0f}")
    print(f"target: at 8 environments the Python side costs at most 10 % over the C++ stepping: "
          f"{'met' if rows[-1]['python_overhead'] <= 0.10 else 'NOT met'}")
    print(f"for comparison: gym-pybullet-drones publishes about {GYM_PYBULLET_DRONES:.0f} physics steps/s at 1 kHz")
    return 0


if __name__ == "__main__":
    sys.exit(main())
