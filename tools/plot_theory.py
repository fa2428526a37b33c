#!/usr/bin/env python3
"""Plots of two theory checks from `orthorl theory --json` output.

    orthorl theory --json > theory.json && tools/plot_theory.py theory.json
    orthorl theory --json | tools/plot_theory.py - --out docs/theory   (the committed plots)

Writes
  gaussian_basis.png  check 3: a fixed Gaussian B against a fixed orthonormal B at the same
                      step size (feature norm ||h||, ||A_t||, and the gap |A_t - C_t| to the
                      direct parameterization), and the peak feature-norm growth against the
                      step size, from the check `gaussian_separation`;
  rank_threshold.png  check 6: final loss against the bottleneck width k, with the
                      Eckart-Young tail and the rank r, and the loss curves, from `rank_threshold`.
into --out DIR (default runs/theory, which git ignores; docs/theory holds the committed ones).
Matplotlib only (Agg backend), found as tools/plotting.py finds it.
"""
import argparse
import json
import os
import sys

from plotting import plt

GAUSSIAN, ORTHONORMAL = "tab:red", "tab:blue"


def load_checks(path):
    """The checks of one `orthorl theory --json` document, by name."""
    text = sys.stdin.read() if path == "-" else open(path, encoding="utf-8").read()
    doc = json.loads(text)
    return {c["name"]: c for c in doc["checks"]}


def need(checks, name):
    """The named check, or a one-sentence error naming what the input holds."""
    if name not in checks:
        sys.exit(f"plot_theory.py: the input has no check '{name}' (it has: "
                 f"{', '.join(checks) or 'none'}); run `orthorl theory --json` without --only")
    return checks[name]


def plot_gaussian(check, path):
    """Check 3: norms and the gap to the direct map over training, and a step-size sweep."""
    s, f = check["series"], check["figures"]
    step = s["step"]
    fig, axes = plt.subplots(1, 4, figsize=(14, 3.3))
    panels = [("h_norm", "mean feature norm ||h||"), ("A_norm", "||A_t||_F"),
              ("A_gap", "max |A_t - C_t| (direct map)")]
    for ax, (key, title) in zip(axes, panels):
        ax.plot(step, s[key + "_gaussian"], color=GAUSSIAN, label="Gaussian B")
        ax.plot(step, s[key + "_orthonormal"], color=ORTHONORMAL, label="orthonormal B")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(f"gradient step (step size {f['lr']:g})")
        ax.set_yscale("log")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    sweep = axes[3]
    lr = s["sweep_lr"]
    for name, color in (("gaussian", GAUSSIAN), ("orthonormal", ORTHONORMAL)):
        peak, blew = s["sweep_peak_h_growth_" + name], s["sweep_blew_up_" + name]
        sweep.loglog(lr, peak, "o-", color=color, label=f"{name} B")
        sweep.loglog([x for x, b in zip(lr, blew) if b], [p for p, b in zip(peak, blew) if b],
                     "x", color="black", markersize=9)
    sweep.set_title("peak ||h_t|| / ||h_0||  (x: blew up)", fontsize=10)
    sweep.set_xlabel("step size")
    sweep.grid(alpha=0.3)
    sweep.legend(fontsize=8)
    fig.suptitle(f"fixed B, same step size: cond(B^T B) = {f['cond_BtB']:.1f}, "
                 f"eigenvalues of B^T B in [{f['eig_BtB_min']:.1f}, {f['eig_BtB_max']:.1f}]",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_rank(check, path):
    """Check 6: final loss against k with the Eckart-Young tail, and the loss curves."""
    s, f = check["series"], check["figures"]
    ks, loss, tail = s["k"], s["final_loss"], s["eckart_young_tail"]
    r = f["rank"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.4))
    floor = 1e-32  # log axes: an exact 0 is drawn at this floor
    left.semilogy(ks, [max(v, floor) for v in loss], "o-", color="black", label="trained, final")
    below = [(k, t) for k, t in zip(ks, tail) if t > 0]
    left.semilogy([k for k, _ in below], [t for _, t in below], "x", color="tab:orange",
                  markersize=10, label="Eckart-Young tail")
    left.axvline(r, color="gray", linestyle="--", linewidth=1)
    left.text(r + 0.05, max(loss) ** 0.5 * min(max(v, floor) for v in loss) ** 0.5,
              f"k = r = {int(r)}", fontsize=8, color="gray")
    left.set_xlabel("bottleneck width k")
    left.set_ylabel("loss / mean(y^2)")
    left.set_title("final loss against k", fontsize=10)
    left.legend(fontsize=8)
    left.grid(alpha=0.3)
    step = s["curve_step"]
    cmap = plt.get_cmap("viridis")
    for i, k in enumerate(ks):
        curve = s[f"loss_k{int(k)}"]
        right.semilogy(step, [max(v, floor) for v in curve], color=cmap(i / max(1, len(ks) - 1)),
                       label=f"k = {int(k)}")
    right.set_xlabel("gradient step")
    right.set_title("loss / mean(y^2) during training", fontsize=10)
    right.legend(fontsize=7, ncol=2)
    right.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("input", nargs="?", default="-",
                        help="JSON from `orthorl theory --json`, or - for stdin (default)")
    parser.add_argument("--out", default="runs/theory",
                        help="output directory (default runs/theory; the committed plots are in "
                             "docs/theory)")
    args = parser.parse_args()
    checks = load_checks(args.input)
    os.makedirs(args.out, exist_ok=True)
    plot_gaussian(need(checks, "gaussian_separation"), os.path.join(args.out, "gaussian_basis.png"))
    plot_rank(need(checks, "rank_threshold"), os.path.join(args.out, "rank_threshold.png"))
    print(f"wrote {args.out}/gaussian_basis.png and {args.out}/rank_threshold.png")


if __name__ == "__main__":
    main()
