#!/usr/bin/env python3
"""The DQN update that orthorl train runs (rl::DqnAgent::update) in PyTorch, on one CPU thread.

Same shapes and the same operations: MLP 4 -> 128 -> 128 (ReLU after both), a fixed
orthonormal projection 128 -> k (none: the identity), head k -> 2, batch 128; the target network
forward on s' under no_grad, y = r + gamma (1 - terminated) max_a' Q_target(s', a'),
gather of Q(s, a), MSE loss (the preset's), Adam step. Prints microseconds per step
(median of repeated timings after a warm-up), in thread CPU time as Google Benchmark measures
its CPU column, and in wall time. Optional; never part of the tests.

Debian's python3-torch uses whatever libblas.so.3 is selected; install libopenblas0-pthread
first and run it with the system interpreter (the script sets one OpenMP and OpenBLAS thread):
  OMP_NUM_THREADS=1 /usr/bin/python3 bench/torch_dqn_step.py
OPENBLAS_CORETYPE, when set, overrides OpenBLAS's own choice of kernels: Haswell means AVX2;
unset (env -u OPENBLAS_CORETYPE), OpenBLAS 0.3.21 picks AVX-512 kernels on a Zen 5. With --orthorl FILE, the JSON that bench_dqn_step wrote with
--benchmark_out=FILE --benchmark_repetitions=5 --benchmark_report_aggregates_only=true, it also
prints torch / orthorl per variant.
"""
import argparse
import copy
import sys

# torch_common sets one OpenMP and OpenBLAS thread: it is imported before torch.
from torch_common import CORETYPE_ASKED, benchmark_medians, blas_library, median_seconds, seconds
import torch  # noqa: E402

BATCH, OBS, HIDDEN, ACTIONS = 128, 4, 128, 2
GAMMA = 0.99
VARIANTS = [("fixed", 1), ("fixed", 2), ("fixed", 4), ("fixed", 8), ("none", HIDDEN)]


class QNetwork(torch.nn.Module):
    """Encoder, fixed bottleneck B (a buffer: no gradient, no optimizer state), linear head."""

    def __init__(self, mode, k):
        super().__init__()
        self.encoder = torch.nn.Sequential(
            torch.nn.Linear(OBS, HIDDEN), torch.nn.ReLU(),
            torch.nn.Linear(HIDDEN, HIDDEN), torch.nn.ReLU())
        self.mode = mode
        if mode == "fixed":
            q, r = torch.linalg.qr(torch.randn(HIDDEN, k))
            self.register_buffer("basis", q * torch.sign(torch.diagonal(r)))
        self.head = torch.nn.Linear(k if mode == "fixed" else HIDDEN, ACTIONS)

    def forward(self, obs):
        z = self.encoder(obs)
        h = z @ self.basis if self.mode == "fixed" else z
        return self.head(h)


def make_step(mode, k):
    """Returns a closure running one update on a fixed random minibatch."""
    torch.manual_seed(1)
    online = QNetwork(mode, k)
    target = copy.deepcopy(online)
    for p in target.parameters():
        p.requires_grad_(False)
    adam = torch.optim.Adam(online.parameters(), lr=2.5e-4)
    obs = torch.rand(BATCH, OBS) * 2 - 1
    next_obs = torch.rand(BATCH, OBS) * 2 - 1
    actions = torch.randint(0, ACTIONS, (BATCH, 1))
    rewards = torch.ones(BATCH, 1)
    terminated = (torch.rand(BATCH, 1) < 0.05).float()

    def step():
        with torch.no_grad():
            best_next = target(next_obs).max(dim=1, keepdim=True).values
            y = rewards + GAMMA * (1 - terminated) * best_next
        q_taken = online(obs).gather(1, actions)
        loss = torch.nn.functional.mse_loss(q_taken, y)
        adam.zero_grad(set_to_none=False)
        loss.backward()
        adam.step()
        return loss.item()

    return step


def orthorl_medians(path):
    """{variant name: median CPU us} from bench_dqn_step's JSON."""
    return {name.removeprefix("BM_DqnStep_"): seconds(b, "cpu_time") * 1e6
            for name, b in benchmark_medians(path).items() if name.startswith("BM_DqnStep_")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--warmup", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--steps", type=int, default=300, help="steps per timed repeat")
    parser.add_argument("--orthorl", help="bench_dqn_step JSON output, for the ratio")
    args = parser.parse_args()

    torch.set_num_threads(1)
    ours = orthorl_medians(args.orthorl) if args.orthorl else {}
    print(f"torch {torch.__version__}, {torch.get_num_threads()} thread, BLAS {blas_library(torch)}, "
          f"OPENBLAS_CORETYPE {CORETYPE_ASKED}")
    print(f"median of {args.repeats} x {args.steps} steps after {args.warmup} warm-up steps")
    header = f"{'variant':<12} {'cpu us':>9} {'wall us':>9}"
    if ours:
        header += f" {'orthorl us':>11} {'torch/orthorl':>14}"
    print(header)
    for mode, k in VARIANTS:
        name = f"{mode}/k:{k}"
        cpu, wall = (t * 1e6 for t in median_seconds(make_step(mode, k), args.warmup,
                                                     args.repeats, args.steps))
        line = f"{name:<12} {cpu:9.1f} {wall:9.1f}"
        if name in ours:
            line += f" {ours[name]:11.1f} {cpu / ours[name]:13.2f}x"
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
