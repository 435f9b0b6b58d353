#!/usr/bin/python3
"""PPO (clipped, GAE) on the paper's landing task through alight's Gymnasium API, in PyTorch.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/train_ppo.py --minutes 10 --out ppo.pt

Trains on `alight.VectorLandingEnv` (8 environments on C++ threads), saves the actor (atomically),
then flies it on the held-out episodes of `alight eval` with `alight.evaluate` beside the PID.
Needs Debian's python3-torch. docs/python.md has its measured result.
"""
import argparse
import os
import sys
import time

import numpy as np
import torch
from torch import nn

import alight

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TASK = os.path.join(ROOT, "scenarios", "library", "paper_fixed_target.yaml")


class ActorCritic(nn.Module):
    """A tanh Gaussian actor and a value function, 64-64 each (the paper's size is 64-64 too)."""

    def __init__(self, obs_size, act_size=2, hidden=64):
        super().__init__()
        self.actor = nn.Sequential(nn.Linear(obs_size, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(),
                                   nn.Linear(hidden, act_size), nn.Tanh())
        self.critic = nn.Sequential(nn.Linear(obs_size, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(),
                                    nn.Linear(hidden, 1))
        # Small initial noise: a wide one tilts the UAV until the pad leaves the view within seconds.
        self.log_std = nn.Parameter(torch.full((act_size,), -1.6))

    def dist(self, obs):
        return torch.distributions.Normal(self.actor(obs), self.log_std.exp())

    def value(self, obs):
        return self.critic(obs).squeeze(-1)


def gae(rewards, values, dones, last_value, gamma, lam):
    """Generalised advantage estimates over a (T, n) rollout; dones[t] ends the episode after step t."""
    advantages = np.zeros_like(rewards)
    running = np.zeros(rewards.shape[1])
    for t in reversed(range(len(rewards))):
        next_value = last_value if t == len(rewards) - 1 else values[t + 1]
        nonterminal = 1.0 - dones[t]
        delta = rewards[t] + gamma * next_value * nonterminal - values[t]
        running = delta + gamma * lam * nonterminal * running
        advantages[t] = running
    return advantages


class ReturnScale:
    """Rewards over the running standard deviation of the discounted return (PPO's usual reward scaling)."""

    def __init__(self, n, gamma):
        self.ret, self.gamma = np.zeros(n), gamma
        self.count, self.mean, self.m2 = 1e-4, 0.0, 0.0

    def __call__(self, reward, done):
        self.ret = self.ret * self.gamma + reward
        for x in self.ret:  # Welford's running variance
            self.count += 1
            delta = x - self.mean
            self.mean += delta / self.count
            self.m2 += delta * (x - self.mean)
        self.ret[done] = 0.0
        return reward / (np.sqrt(self.m2 / self.count) + 1e-8)


def train(args):
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    env = alight.VectorLandingEnv(args.envs, TASK, observation="paper", seed=args.seed, threads=args.threads)
    obs_size = env.single_observation_space.shape[0]
    model = ActorCritic(obs_size)
    optimiser = torch.optim.Adam(model.parameters(), lr=args.lr)
    rng = np.random.default_rng(args.seed)
    obs, _ = env.reset(seed=args.seed)
    scale = ReturnScale(args.envs, args.gamma)
    start, iteration, episodes, successes = time.time(), 0, 0, []
    while time.time() - start < 60 * args.minutes:
        # Rollout: T steps of n environments; truncated episodes bootstrap from their final state.
        T, n = args.steps, args.envs
        buf_obs = np.zeros((T, n, obs_size), np.float32)
        buf_act = np.zeros((T, n, 2), np.float32)
        buf_logp, buf_rew, buf_done, buf_val = (np.zeros((T, n)) for _ in range(4))
        for t in range(T):
            with torch.no_grad():
                o = torch.from_numpy(obs)
                d = model.dist(o)
                a = d.sample()
                buf_logp[t] = d.log_prob(a).sum(-1).numpy()
                buf_val[t] = model.value(o).numpy()
            buf_obs[t], buf_act[t] = obs, a.numpy()
            obs, reward, terminated, truncated, info = env.step(np.clip(a.numpy(), -1, 1))
            buf_done[t] = terminated | truncated
            buf_rew[t] = scale(reward, buf_done[t].astype(bool))
            for i in np.flatnonzero(truncated):  # the time limit is not a terminal state
                with torch.no_grad():
                    final = torch.from_numpy(info["final_observation"][i])
                    buf_rew[t, i] += args.gamma * model.value(final).item()
            for i in np.flatnonzero(terminated | truncated):
                episodes += 1
                successes.append(bool(info["final_info"][i].get("success", False)))
        with torch.no_grad():
            last_value = model.value(torch.from_numpy(obs)).numpy()
        adv = gae(buf_rew, buf_val, buf_done, last_value, args.gamma, args.lam)
        ret = adv + buf_val
        # Update: clipped surrogate, value loss, a few epochs of minibatches.
        b_obs = torch.from_numpy(buf_obs.reshape(T * n, -1))
        b_act = torch.from_numpy(buf_act.reshape(T * n, -1))
        b_logp = torch.from_numpy(buf_logp.reshape(-1)).float()
        b_adv = torch.from_numpy(adv.reshape(-1)).float()
        b_ret = torch.from_numpy(ret.reshape(-1)).float()
        b_adv = (b_adv - b_adv.mean()) / (b_adv.std() + 1e-8)
        for _ in range(args.epochs):
            order = rng.permutation(T * n)
            for k in range(0, T * n, args.minibatch):
                idx = torch.from_numpy(order[k:k + args.minibatch])
                d = model.dist(b_obs[idx])
                ratio = (d.log_prob(b_act[idx]).sum(-1) - b_logp[idx]).exp()
                surrogate = torch.min(ratio * b_adv[idx], ratio.clamp(1 - args.clip, 1 + args.clip) * b_adv[idx])
                value_loss = (model.value(b_obs[idx]) - b_ret[idx]).pow(2).mean()
                loss = -surrogate.mean() + 0.5 * value_loss - 0.001 * d.entropy().sum(-1).mean()
                optimiser.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(model.parameters(), 0.5)
                optimiser.step()
        iteration += 1
        recent = successes[-100:]
        if iteration % 10 == 0:
            print(f"ppo: iteration {iteration}, {episodes} episodes, {time.time() - start:.0f} s, success (last 100) "
                  f"{100 * np.mean(recent) if recent else 0:.0f} %", flush=True)
    return model, time.time() - start, episodes


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--minutes", type=float, default=10.0, help="training wall time")
    p.add_argument("--envs", type=int, default=8)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--steps", type=int, default=256, help="rollout length per environment")
    p.add_argument("--epochs", type=int, default=10)
    p.add_argument("--minibatch", type=int, default=512)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--lam", type=float, default=0.95)
    p.add_argument("--clip", type=float, default=0.2)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--eval-episodes", type=int, default=200)
    p.add_argument("--out", default="ppo_landing.pt")
    args = p.parse_args()

    model, wall, episodes = train(args)
    tmp = args.out + ".tmp"
    torch.save(model.state_dict(), tmp)
    os.replace(tmp, args.out)  # atomic: a kill never leaves half a file
    print(f"ppo: {episodes} episodes in {wall:.0f} s, saved {args.out}")

    def ppo(obs):  # the mean action, as evaluation flies a policy
        with torch.no_grad():
            return model.actor(torch.from_numpy(obs)).numpy()

    report = alight.evaluate([("ppo", ppo), "pid"], TASK, episodes=args.eval_episodes, observation="paper")
    for pilot in report["scenarios"][0]["pilots"]:
        r = pilot["success_rate"]
        print(f"eval: {pilot['pilot']:5s} success {100 * r['value']:.1f} % [{100 * r['ci95'][0]:.1f}, {100 * r['ci95'][1]:.1f}], "
              f"touchdown error {pilot['touchdown_error_m']['mean']:.2f} m over {pilot['trials']} held-out episodes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
