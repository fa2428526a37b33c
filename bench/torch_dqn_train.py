#!/usr/bin/env python3
"""The training loop of `orthorl train --preset cartpole-dqn` in PyTorch, on one CPU thread.

The same loop as rl/dqn.cpp with the preset's values: 10 CartPole-v1 envs (NumPy, Gymnasium's
Euler dynamics, same-step autoreset, the final observation stored on truncation), replay buffer
10,000, epsilon 1.0 -> 0.05 over 250k env steps, learning from 10,000 env steps, one update of
batch 128 per vector step (MSE TD loss, Adam lr 2.5e-4, gamma 0.99), hard target update every 500
env steps, 100 greedy evaluations of 128 envs for one full episode each; network MLP
4 -> 128 -> 128 (ReLU after both, LeCun-normal weights), a fixed orthonormal B (128 x k), head
k -> 2. Prints the wall and CPU seconds and the final evaluation return; with --orthorl-seconds,
also the ratio torch / orthorl. Optional; never part of the tests.

  OMP_NUM_THREADS=1 env -u OPENBLAS_CORETYPE /usr/bin/python3 bench/torch_dqn_train.py --k 2
(Debian's python3-torch with libopenblas0-pthread, as bench/torch_dqn_step.py explains.)
"""
import argparse
import math
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402
import torch  # noqa: E402

OBS, HIDDEN, ACTIONS = 4, 128, 2


class CartPoles:
    """N CartPole-v1 copies stepped together; ended copies reset in the same step."""

    GRAVITY, CART, POLE, HALF_LENGTH, FORCE, TAU = 9.8, 1.0, 0.1, 0.5, 10.0, 0.02
    X_LIMIT, THETA_LIMIT, MAX_STEPS = 2.4, 12 * 2 * math.pi / 360, 500

    def __init__(self, n, rng):
        self.n, self.rng = n, rng
        self.state = rng.uniform(-0.05, 0.05, (n, 4))
        self.t = np.zeros(n, dtype=np.int64)

    def step(self, actions):
        """Returns (next obs after autoreset, final obs, reward, terminated, truncated)."""
        x, x_dot, theta, theta_dot = self.state.T
        force = np.where(actions == 1, self.FORCE, -self.FORCE)
        total = self.CART + self.POLE
        pml = self.POLE * self.HALF_LENGTH
        cos, sin = np.cos(theta), np.sin(theta)
        temp = (force + pml * theta_dot**2 * sin) / total
        theta_acc = (self.GRAVITY * sin - cos * temp) / (
            self.HALF_LENGTH * (4.0 / 3.0 - self.POLE * cos**2 / total))
        x_acc = temp - pml * theta_acc * cos / total
        self.state = np.stack([x + self.TAU * x_dot, x_dot + self.TAU * x_acc,
                               theta + self.TAU * theta_dot, theta_dot + self.TAU * theta_acc], 1)
        self.t += 1
        terminated = (np.abs(self.state[:, 0]) > self.X_LIMIT) | (
            np.abs(self.state[:, 2]) > self.THETA_LIMIT)
        truncated = self.t >= self.MAX_STEPS
        final = self.state.copy()
        done = terminated | truncated
        if done.any():
            self.state[done] = self.rng.uniform(-0.05, 0.05, (int(done.sum()), 4))
            self.t[done] = 0
        return self.state.astype(np.float32), final.astype(np.float32), terminated, truncated


class QNetwork(torch.nn.Module):
    def __init__(self, k):
        super().__init__()
        self.l1, self.l2 = torch.nn.Linear(OBS, HIDDEN), torch.nn.Linear(HIDDEN, HIDDEN)
        self.head = torch.nn.Linear(k, ACTIONS)
        for layer in (self.l1, self.l2, self.head):  # LeCun normal weights, zero biases
            torch.nn.init.normal_(layer.weight, 0.0, 1.0 / math.sqrt(layer.in_features))
            torch.nn.init.zeros_(layer.bias)
        q, r = torch.linalg.qr(torch.randn(HIDDEN, k))
        self.register_buffer("basis", q * torch.sign(torch.diagonal(r)))  # fixed: no grad

    def forward(self, obs):
        z = torch.relu(self.l2(torch.relu(self.l1(obs))))
        return self.head(z @ self.basis)


def evaluate(net, seed, envs=128):
    """Mean return of one greedy episode on each of `envs` fresh CartPoles."""
    cp = CartPoles(envs, np.random.default_rng(seed))
    returns, running = np.zeros(envs), np.ones(envs, dtype=bool)
    obs = cp.state.astype(np.float32)
    while running.any():
        with torch.no_grad():
            actions = net(torch.from_numpy(obs)).argmax(1).numpy()
        obs, _, terminated, truncated = cp.step(actions)
        returns += running
        running &= ~(terminated | truncated)
    return float(returns.mean())


def train(k, seed, total=500_000, num_envs=10, buffer_size=10_000, batch=128, starts=10_000,
          target_every=500, eps_steps=250_000, lr=2.5e-4, gamma=0.99, evals=100):
    rng = np.random.default_rng(seed)
    torch.manual_seed(seed)
    online = QNetwork(k)
    target = QNetwork(k)
    target.load_state_dict(online.state_dict())
    adam = torch.optim.Adam(online.parameters(), lr=lr)
    buf_obs = np.zeros((buffer_size, OBS), np.float32)
    buf_next = np.zeros((buffer_size, OBS), np.float32)
    buf_act = np.zeros(buffer_size, np.int64)
    buf_alive = np.zeros(buffer_size, np.float32)  # 1 - terminated
    size = pos = 0
    envs = CartPoles(num_envs, rng)
    obs = envs.state.astype(np.float32)
    steps, last_eval, eval_every = 0, 0.0, total // evals
    while steps < total:
        eps = max(0.05, 1.0 - steps / eps_steps * 0.95)
        with torch.no_grad():
            greedy = online(torch.from_numpy(obs)).argmax(1).numpy()
        actions = np.where(rng.uniform(size=num_envs) < eps,
                           rng.integers(0, ACTIONS, num_envs), greedy)
        next_obs, final, terminated, _ = envs.step(actions)
        idx = (pos + np.arange(num_envs)) % buffer_size
        buf_obs[idx], buf_next[idx], buf_act[idx] = obs, final, actions
        buf_alive[idx] = 1.0 - terminated
        pos, size = (pos + num_envs) % buffer_size, min(size + num_envs, buffer_size)
        obs = next_obs
        prev, steps = steps, steps + num_envs
        if steps >= starts:
            b = rng.integers(0, size, batch)
            with torch.no_grad():
                best = target(torch.from_numpy(buf_next[b])).max(1).values
                y = 1.0 + gamma * torch.from_numpy(buf_alive[b]) * best  # CartPole's reward is 1
            q = online(torch.from_numpy(buf_obs[b])).gather(
                1, torch.from_numpy(buf_act[b]).unsqueeze(1)).squeeze(1)
            loss = torch.nn.functional.mse_loss(q, y)
            adam.zero_grad(set_to_none=False)
            loss.backward()
            adam.step()
        if steps // target_every > prev // target_every:
            target.load_state_dict(online.state_dict())
        if steps // eval_every > prev // eval_every:
            last_eval = evaluate(online, 10_000 + steps // eval_every)
    return last_eval


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--k", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=500_000)
    parser.add_argument("--orthorl-seconds", type=float,
                        help="wall seconds of the same run in orthorl, for the ratio")
    args = parser.parse_args()
    torch.set_num_threads(1)
    w0, c0 = time.perf_counter(), time.process_time()
    final = train(args.k, args.seed, total=args.steps)
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    print(f"torch {torch.__version__}, {torch.get_num_threads()} thread: CartPole-v1 DQN k={args.k} "
          f"seed {args.seed}, {args.steps} env steps in {wall:.1f} s wall, {cpu:.1f} s CPU; "
          f"final eval return {final:.2f}")
    if args.orthorl_seconds:
        print(f"torch / orthorl wall time: {wall / args.orthorl_seconds:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
