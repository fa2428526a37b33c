#!/usr/bin/env python3
"""Plots of a value manifold: python3 tools/plot_manifold.py DIR.

Reads DIR/manifold.csv and DIR/manifold.json (written by `orthorl manifold --run RUN`, layout in
rl/experiments/manifold.hpp) and writes into DIR, as the paper's value-manifold figures:
  k = 2: manifold.png     h0 against h1, three panels: coloured by the value estimate, by the
                          action taken, and one episode (the longest) coloured by time
  k = 3: manifold_3d.png  two 3-D views of (h0, h1, h2), coloured by the value estimate
Other k: nothing to draw (exit status 2, naming k). Needs matplotlib (Debian:
python3-matplotlib), found as tools/plotting.py says; exit status 3 without it.
"""
import argparse
import json
import os
import sys

from plotting import np, plt

DPI = 100


def load(directory):
    with open(os.path.join(directory, "manifold.json")) as f:
        meta = json.load(f)
    data = np.genfromtxt(os.path.join(directory, "manifold.csv"), delimiter=",", names=True)
    return meta, np.atleast_1d(data)


def title(meta):
    return "%s, %s %s (%d env steps)" % (meta["env"], meta["algorithm"], meta["variant"],
                                         meta["env_steps"])


def save(fig, path):
    """Draw into a temporary file, then rename: never a torn PNG."""
    tmp = path + ".tmp.%d.png" % os.getpid()
    fig.savefig(tmp, dpi=DPI)
    plt.close(fig)
    os.replace(tmp, path)
    return path


def plot_2d(meta, d, path):
    fig, axes = plt.subplots(1, 3, figsize=(15.0, 4.4))
    h0, h1 = d["h0"], d["h1"]
    s = axes[0].scatter(h0, h1, c=d["value"], cmap="viridis", s=6)
    fig.colorbar(s, ax=axes[0], label="value estimate")
    axes[0].set_title("by value")
    actions = sorted(set(int(a) for a in d["action"]))
    cmap = plt.get_cmap("tab10")
    for i, a in enumerate(actions):
        m = d["action"] == a
        axes[1].scatter(h0[m], h1[m], s=6, color=cmap(i % 10), label="action %d" % a)
    axes[1].legend(fontsize=7, markerscale=2)
    axes[1].set_title("by action")
    # The longest episode, its steps joined in order.
    episodes, lengths = np.unique(d["episode"], return_counts=True)
    e = episodes[np.argmax(lengths)]
    m = d["episode"] == e
    axes[2].plot(h0[m], h1[m], color="grey", linewidth=0.5, alpha=0.6)
    s = axes[2].scatter(h0[m], h1[m], c=d["t"][m], cmap="plasma", s=8)
    fig.colorbar(s, ax=axes[2], label="step t")
    axes[2].set_title("episode %d by time" % e)
    for ax in axes:
        ax.set_xlabel("h0")
        ax.set_ylabel("h1")
        ax.grid(alpha=0.3)
    fig.suptitle(title(meta))
    fig.tight_layout()
    return save(fig, path)


def plot_3d(meta, d, path):
    fig = plt.figure(figsize=(11.0, 4.8))
    for i, (elev, azim) in enumerate([(25, -60), (15, 30)]):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        s = ax.scatter(d["h0"], d["h1"], d["h2"], c=d["value"], cmap="viridis", s=4)
        ax.view_init(elev=elev, azim=azim)
        ax.set_xlabel("h0")
        ax.set_ylabel("h1")
        ax.set_zlabel("h2")
        ax.set_title("view %d (elev %d, azim %d)" % (i + 1, elev, azim))
    fig.colorbar(s, ax=fig.axes, label="value estimate", shrink=0.7)
    fig.suptitle(title(meta))
    return save(fig, path)


def main(argv):
    parser = argparse.ArgumentParser(
        prog="plot_manifold.py", description=__doc__.split("\n")[0],
        epilog="Writes manifold.png (k = 2) or manifold_3d.png (k = 3) into DIR.")
    parser.add_argument("dir", metavar="DIR",
                        help="a directory holding manifold.csv and manifold.json (from "
                             "`orthorl manifold`)")
    directory = parser.parse_args(argv[1:]).dir
    for name in ("manifold.csv", "manifold.json"):
        if not os.path.exists(os.path.join(directory, name)):
            sys.stderr.write("plot_manifold.py: %s is missing: run `orthorl manifold --run RUN "
                             "--out %s` first\n" % (os.path.join(directory, name), directory))
            return 2
    meta, d = load(directory)
    k = meta["k"]
    if k == 2:
        path = plot_2d(meta, d, os.path.join(directory, "manifold.png"))
    elif k == 3:
        path = plot_3d(meta, d, os.path.join(directory, "manifold_3d.png"))
    else:
        sys.stderr.write("plot_manifold.py: h has width k = %d; the plots are drawn for k = 2 "
                         "and k = 3 (manifold.csv holds every coordinate)\n" % k)
        return 2
    print("wrote %s (%d KB)" % (path, (os.path.getsize(path) + 1023) // 1024))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
