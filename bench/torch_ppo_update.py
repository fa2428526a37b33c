#!/usr/bin/env python3
"""The PPO minibatch update that orthorl train runs (rl::PpoAgent::update) in PyTorch, one thread.

The same variants as bench_ppo_update at one thread, with the same shapes and operations:
- minatar: Breakout-MinAtar's 10x10x4 observation permuted to CHW, Conv 4 -> 16 3x3 ReLU,
  flatten, Linear 1024 -> 256 ReLU (z), a fixed orthonormal B 256 x k (none: the identity), an
  actor Linear k -> 3 and a critic Linear k -> 1; a categorical policy. 1024 rows.
- mujoco: HalfCheetah-v4's 17 observations, Linear 17 -> 256 tanh, Linear 256 -> 256 tanh (z),
  B, an actor k -> 128 -> 128 -> 6 and a critic k -> 128 -> 128 -> 1 (tanh between), a Gaussian
  policy with a state-independent log-std. 40 rows (the preset's) and 1280 (the paper's).
One update: forward, log-probabilities of the taken actions, the clipped surrogate, the clipped
value loss, the entropy bonus, backward, global-norm clipping at 0.5, Adam (eps 1e-5). The
observations and actions are drawn at random: the cost does not depend on their values.
Prints milliseconds per update (median of repeated timings after a warm-up), in thread CPU time
as Google Benchmark measures its CPU column, and wall time. Optional; never part of the tests.

Debian's python3-torch uses whatever libblas.so.3 is selected; install libopenblas0-pthread
first and run it with the system interpreter (the script sets one OpenMP and OpenBLAS thread):
  OMP_NUM_THREADS=1 env -u OPENBLAS_CORETYPE /usr/bin/python3 bench/torch_ppo_update.py
With --orthorl FILE, the JSON that bench_ppo_update wrote with --benchmark_out=FILE
--benchmark_repetitions=5 --benchmark_report_aggregates_only=true, it also prints orthorl's CPU
time, torch / orthorl, and both against the FLOP floor at that run's measured peak (the FLOPs
and the peak read from the same file).
"""
import argparse
import math
import sys
import time

# torch_common sets one OpenMP and OpenBLAS thread: it is imported before torch.
from torch_common import CORETYPE_ASKED, benchmark_medians, blas_library, median_seconds, seconds
import torch  # noqa: E402

WIDTH = 256  # D
# (task, rows, k, mode), as bench_ppo_update's one-thread variants.
VARIANTS = [("minatar", 1024, 3, "fixed"), ("minatar", 1024, WIDTH, "none"),
            ("mujoco", 40, 14, "fixed"), ("mujoco", 40, WIDTH, "none"),
            ("mujoco", 1280, 14, "fixed"), ("mujoco", 1280, WIDTH, "none")]
# The presets' loss coefficients (minatar-ppo, halfcheetah-ppo).
COEFFS = {"minatar": dict(clip=0.2, ent=0.01, vf=0.5, lr=5e-3),
          "mujoco": dict(clip=0.3, ent=1e-3, vf=0.5, lr=3e-4)}
MAX_GRAD_NORM = 0.5


def mlp(sizes, act):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(torch.nn.Linear(sizes[i], sizes[i + 1]))
        if i < len(sizes) - 2:
            layers.append(act())
    return torch.nn.Sequential(*layers)


class ActorCritic(torch.nn.Module):
    """Encoder to z, fixed bottleneck B (a buffer: no gradient, no optimizer state), two heads."""

    def __init__(self, task, k, mode):
        super().__init__()
        self.task, self.mode = task, mode
        if task == "minatar":
            self.encoder = torch.nn.Sequential(
                torch.nn.Conv2d(4, 16, 3), torch.nn.ReLU(), torch.nn.Flatten(),
                torch.nn.Linear(16 * 8 * 8, WIDTH), torch.nn.ReLU())
        else:
            self.encoder = torch.nn.Sequential(
                torch.nn.Linear(17, WIDTH), torch.nn.Tanh(),
                torch.nn.Linear(WIDTH, WIDTH), torch.nn.Tanh())
        h = k if mode == "fixed" else WIDTH
        if mode == "fixed":
            q, r = torch.linalg.qr(torch.randn(WIDTH, k))
            self.register_buffer("basis", q * torch.sign(torch.diagonal(r)))
        if task == "minatar":
            self.actor, self.critic = torch.nn.Linear(h, 3), torch.nn.Linear(h, 1)
        else:
            self.actor = mlp([h, 128, 128, 6], torch.nn.Tanh)
            self.critic = mlp([h, 128, 128, 1], torch.nn.Tanh)
            self.log_std = torch.nn.Parameter(torch.zeros(1, 6))

    def forward(self, obs):
        if self.task == "minatar":
            obs = obs.view(-1, 10, 10, 4).permute(0, 3, 1, 2)
        z = self.encoder(obs)
        h = z @ self.basis if self.mode == "fixed" else z
        return self.actor(h), self.critic(h)

    def log_prob_entropy(self, out, action):
        if self.task == "minatar":
            logp_all = torch.log_softmax(out, dim=1)
            entropy = -(logp_all.exp() * logp_all).sum(dim=1).mean()
            return logp_all.gather(1, action), entropy
        log_std = self.log_std
        var = torch.exp(2 * log_std)
        logp = (-(action - out) ** 2 / (2 * var) - log_std
                - 0.5 * math.log(2 * math.pi)).sum(dim=1, keepdim=True)
        entropy = (log_std + 0.5 * (1 + math.log(2 * math.pi))).sum()
        return logp, entropy


def make_update(task, rows, k, mode):
    """Returns a closure running one update on a fixed random minibatch."""
    torch.manual_seed(1)
    c = COEFFS[task]
    net = ActorCritic(task, k, mode)
    adam = torch.optim.Adam(net.parameters(), lr=c["lr"], eps=1e-5)
    if task == "minatar":
        obs = (torch.rand(rows, 400) < 0.05).float()
        action = torch.randint(0, 3, (rows, 1))
    else:
        obs = torch.randn(rows, 17)
        action = torch.rand(rows, 6) * 2 - 1
    old_logprob = -2.0 + 0.1 * torch.randn(rows, 1)
    advantage, old_value, ret = (torch.randn(rows, 1) for _ in range(3))
    params = list(net.parameters())

    def update():
        logits, values = net(obs)
        logp, entropy = net.log_prob_entropy(logits, action)
        ratio = torch.exp(logp - old_logprob)
        pg = torch.max(-advantage * ratio,
                       -advantage * torch.clamp(ratio, 1 - c["clip"], 1 + c["clip"])).mean()
        clipped = old_value + torch.clamp(values - old_value, -c["clip"], c["clip"])
        v_loss = 0.5 * torch.max((values - ret) ** 2, (clipped - ret) ** 2).mean()
        loss = pg - c["ent"] * entropy + c["vf"] * v_loss
        adam.zero_grad(set_to_none=False)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(params, MAX_GRAD_NORM)
        adam.step()
        return loss.item()

    return update


def orthorl_medians(path):
    """From bench_ppo_update's JSON: ({variant: (CPU ms, GFLOP per update)}, peak GFLOP/s)."""
    out, peak = {}, None
    for name, b in benchmark_medians(path).items():
        if name.startswith("BM_FmaPeak_"):
            peak = b["GFLOP/s"]  # the counter is already in GFLOP/s
        elif name.startswith("BM_PpoUpdate_") and "/threads:1/" in name:
            # The counter is a rate over the real time: GFLOP per update = rate x real time.
            key = name.removeprefix("BM_PpoUpdate_").split("/threads:")[0]
            out[key] = (seconds(b, "cpu_time") * 1e3, b["GFLOP/s"] * seconds(b, "real_time"))
    return out, peak


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--warmup", type=int, default=20)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--updates", type=int, default=0,
                        help="updates per timed repeat (default: about 0.5 s of them)")
    parser.add_argument("--orthorl", help="bench_ppo_update JSON output, for the ratios")
    parser.add_argument("--filter", default="", help="only the variants whose name holds this")
    args = parser.parse_args()

    torch.set_num_threads(1)
    ours, peak = orthorl_medians(args.orthorl) if args.orthorl else ({}, None)
    print(f"torch {torch.__version__}, {torch.get_num_threads()} thread, BLAS {blas_library(torch)}, "
          f"OPENBLAS_CORETYPE {CORETYPE_ASKED}")
    if peak:
        print(f"single-core fp32 peak of the orthorl run: {peak:.1f} GFLOP/s")
    print(f"median of {args.repeats} timed repeats after {args.warmup} warm-up updates")
    header = f"{'variant':<28} {'cpu ms':>8} {'wall ms':>8}"
    if ours:
        header += f" {'orthorl ms':>10} {'torch/orthorl':>13} {'torch x floor':>13} " \
                  f"{'orthorl x floor':>15}"
    print(header)
    for task, rows, k, mode in VARIANTS:
        name = f"{task}_{mode}/rows:{rows}/k:{k}"
        if args.filter not in name:
            continue
        update = make_update(task, rows, k, mode)
        per_repeat = args.updates
        if per_repeat <= 0:  # about half a second per repeat
            t0 = time.perf_counter()
            update()
            per_repeat = max(1, int(0.5 / max(time.perf_counter() - t0, 1e-6)))
        cpu, wall = (t * 1e3 for t in median_seconds(update, args.warmup, args.repeats,
                                                     per_repeat))
        line = f"{name:<28} {cpu:8.3f} {wall:8.3f}"
        if name in ours:
            ours_ms, gflop = ours[name]
            floor_ms = gflop / peak * 1e3 if peak else float("nan")
            line += f" {ours_ms:10.3f} {cpu / ours_ms:12.2f}x {cpu / floor_ms:12.2f}x " \
                    f"{ours_ms / floor_ms:14.2f}x"
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
