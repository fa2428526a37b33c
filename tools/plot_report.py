#!/usr/bin/env python3
"""Plots of a sweep's report: python3 tools/plot_report.py SWEEP_DIR.

Reads SWEEP_DIR/report.json (written by `orthorl report`, layout in rl/report.hpp) and writes
into SWEEP_DIR, one panel per env (per env and setting for a sweep with --grid, unless
--overlay; a non-QR B, `--init svd` or `polar`, in its baseline's panel):
  learning_curves.png   IQM eval return over env steps, 95% CI bands, one line per variant
  final_iqm_vs_k.png    final IQM against k per projection, with the baseline's IQM and band,
                        the recovery bar (the threshold a fixed k's IQM must reach) and each
                        fixed k marked as recovering or not, so that k_min can be read off
  effective_rank.png    IQM effective rank k_eff of h over env steps (the normalised rank times
                        the bottleneck width, log scale), 95% CI bands: fixed-k variants sit
                        near their own k instead of all at 1
  feature_norms.png     IQM mean ||h|| (the heads' input; z for the baseline) of the
                        evaluation's features over env steps, log scale, 95% CI bands: a fixed
                        Gaussian B lets it grow where an orthonormal one does not (only when
                        the runs record it)
Needs matplotlib (Debian: python3-matplotlib): when the python3 on PATH lacks it, the script
re-runs itself under Debian's /usr/bin/python3 (tools/plotting.py). Exit status 3 when no
matplotlib is found, 2 for a directory without report.json.
"""
import argparse
import json
import os
import sys

from plotting import np, plt

DPI = 100
PANEL = (5.0, 3.6)  # inches per env panel


def values(xs):
    """JSON numbers with null as NaN."""
    return np.array([np.nan if x is None else x for x in xs], dtype=float)


INITS = ["qr", "svd", "polar"]


def split_init(setting):
    """(the setting without its init, the init): a non-QR B's setting ends in
    "projection_init=<init>" (`orthorl sweep --init`), drawn in the panel of its baseline."""
    head, sep, init = setting.rpartition("projection_init=")
    if not sep or (head and not head.endswith("+")):
        return setting, "qr"
    return head[:-1], init


def init_of(c):
    return split_init(c.get("setting", ""))[1]


def setting_of(c):
    return split_init(c.get("setting", ""))[0]


def label(c, overlay=False):
    if c["projection"] == "none":
        text = "none (baseline)"
    else:
        base = c["variant"].split("+")[0]
        text = base if init_of(c) == "qr" else "%s %s" % (base, init_of(c))
    return text + (" " + setting_of(c) if overlay and setting_of(c) else "")


def cells(report, overlay=False):
    """The panels: (env, setting) in table order, setting "" without a --grid; with overlay,
    (env, None): every setting of the env in one panel."""
    out = []
    for r in report["table"]:
        cell = (r["env"], None if overlay else setting_of(r))
        if cell not in out:
            out.append(cell)
    return out


def in_cell(items, cell):
    return [c for c in items
            if c["env"] == cell[0] and cell[1] in (None, setting_of(c))]


def title(cell):
    return cell[0] + (" [%s]" % cell[1] if cell[1] else "")


def styles(curves, overlay=False):
    """The baseline black (with overlay, only that of no setting); the other curves along a
    colour map by setting (in table order), then k, then init; trainable dashed, gaussian
    dotted."""
    settings = list(dict.fromkeys(setting_of(c) for c in curves))

    def black(c):
        return c["projection"] == "none" and not (overlay and setting_of(c))

    def order(c):
        return (settings.index(setting_of(c)), c["k"] or 0, INITS.index(init_of(c)))

    ks = sorted({order(c) for c in curves if not black(c)})
    cmap = plt.get_cmap("viridis")
    out = {}
    for c in curves:
        if black(c):
            out[c["variant"]] = dict(color="black", linestyle="-", linewidth=2.0)
            continue
        shade = ks.index(order(c)) / max(1, len(ks) - 1)
        line = {"fixed": "-", "trainable": "--", "gaussian": ":"}.get(c["projection"], "-.")
        out[c["variant"]] = dict(color=cmap(0.9 * shade), linestyle=line, linewidth=1.5)
    return out


def panels(n):
    fig, axes = plt.subplots(1, n, figsize=(PANEL[0] * n, PANEL[1]), squeeze=False)
    return fig, axes[0]


def plot_curves(report, key, ylabel, path, ylim=None, scale=None, log=False, overlay=False):
    """One panel per cell; scale(c) multiplies a curve's values (and sets a log2 axis); log
    sets a log10 axis."""
    grid = cells(report, overlay)
    fig, axes = panels(len(grid))
    for ax, cell in zip(axes, grid):
        curves = in_cell(report["curves"], cell)
        style = styles(curves, overlay)
        for c in curves:
            x = values(c["env_steps"])
            y = c[key]
            mid, lo, hi = values(y["iqm"]), values(y["ci_low"]), values(y["ci_high"])
            if scale:
                mid, lo, hi = mid * scale(c), lo * scale(c), hi * scale(c)
            s = style[c["variant"]]
            ax.plot(x, mid, label="%s (n=%d)" % (label(c, overlay), c["n_seeds"]), **s)
            ax.fill_between(x, lo, hi, color=s["color"], alpha=0.15, linewidth=0)
        ax.set_title(title(cell))
        ax.set_xlabel("env steps")
        ax.set_ylabel(ylabel)
        if ylim:
            ax.set_ylim(*ylim)
        if scale:
            ax.set_yscale("log", base=2)
        if log:
            ax.set_yscale("log")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def plot_effective_rank(report, path, overlay=False):
    """k_eff = normalised rank x width when report.json has every width; else the normalised."""
    if all(c.get("bottleneck_width") for c in report["curves"]):
        plot_curves(report, "normalized_effective_rank", "IQM effective rank k_eff of h", path,
                    scale=lambda c: c["bottleneck_width"], overlay=overlay)
    else:
        plot_curves(report, "normalized_effective_rank", "IQM normalised effective rank", path,
                    ylim=(0, 1.05), overlay=overlay)


def has_feature_norms(report):
    """Whether some curve has a finite ||h|| (runs of older builds do not record it)."""
    return any(x is not None for c in report["curves"] for x in c.get("h_norm", {}).get("iqm", []))


def plot_final_vs_k(report, path):
    grid = cells(report)
    fig, axes = panels(len(grid))
    for ax, cell in zip(axes, grid):
        rows = in_cell(report["table"], cell)
        base = [r for r in rows if r["projection"] == "none"]
        if base:
            b = base[0]
            ax.axhline(b["iqm"], color="black", linewidth=1.5, label="none (baseline)")
            ax.axhspan(b["ci_low"], b["ci_high"], color="black", alpha=0.12, linewidth=0)
        ks = sorted({r["k"] for r in rows if r["k"] is not None})
        lines = sorted({(r["projection"], INITS.index(init_of(r))) for r in rows
                        if r["projection"] != "none"})
        for projection, init in lines:
            pr = sorted((r for r in rows
                         if (r["projection"], INITS.index(init_of(r))) == (projection, init)),
                        key=lambda r: r["k"])
            k = np.array([r["k"] for r in pr], dtype=float)
            mid = np.array([r["iqm"] for r in pr])
            err = np.array([[r["iqm"] - r["ci_low"] for r in pr],
                            [r["ci_high"] - r["iqm"] for r in pr]])
            name = projection if init == 0 else "%s %s" % (projection, INITS[init])
            ax.errorbar(k, mid, yerr=err, marker="o", capsize=3, label=name)
        # The recovery bar, and which fixed k clear it (both rules: report.json "recovery_rule").
        rule = report["k_min"].get(cell[0] + ("+" + cell[1] if cell[1] else ""), {})
        if rule.get("threshold") is not None:
            ax.axhline(rule["threshold"], color="tab:green", linestyle="--", linewidth=1,
                       label="recovery bar %.4g" % rule["threshold"])
        hits = [c for c in rule.get("candidates", []) if c["recovers"]]
        misses = [c for c in rule.get("candidates", []) if not c["recovers"]]
        if hits:
            ax.plot([c["k"] for c in hits], [c["iqm"] for c in hits], "o", markersize=11,
                    markerfacecolor="none", markeredgecolor="tab:green", label="recovers")
        if misses:
            ax.plot([c["k"] for c in misses], [c["iqm"] for c in misses], "x", markersize=9,
                    color="tab:red", label="does not recover")
        k_min = rule.get("k_min")
        if k_min is not None:
            ax.axvline(k_min, color="grey", linestyle=":", label="k_min = %d" % k_min)
        if ks:
            ax.set_xscale("log", base=2)
            ax.set_xticks(ks)
            ax.set_xticklabels([str(k) for k in ks])
        ax.set_title(title(cell))
        ax.set_xlabel("bottleneck dimension k")
        ax.set_ylabel("final IQM eval return")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(
        prog="plot_report.py", description=__doc__.split("\n")[0],
        epilog="Writes learning_curves.png, final_iqm_vs_k.png, effective_rank.png and "
               "feature_norms.png into SWEEP_DIR.")
    parser.add_argument("sweep", metavar="SWEEP_DIR",
                        help="a sweep directory holding report.json (from `orthorl report`)")
    parser.add_argument("--overlay", action="store_true",
                        help="draw every --grid setting of an env in one panel of the curve "
                             "plots (learning curves, effective rank, feature norms), each "
                             "curve labelled by its setting")
    args = parser.parse_args(argv[1:])
    sweep, overlay = args.sweep, args.overlay
    report_path = os.path.join(sweep, "report.json")
    if not os.path.exists(report_path):
        sys.stderr.write("plot_report.py: %s is missing: run `orthorl report %s` first\n"
                         % (report_path, sweep))
        return 2
    with open(report_path) as f:
        report = json.load(f)
    written = []
    for name, draw in [
        ("learning_curves.png",
         lambda p: plot_curves(report, "eval_return", "IQM eval return", p, overlay=overlay)),
        ("final_iqm_vs_k.png", lambda p: plot_final_vs_k(report, p)),
        ("effective_rank.png", lambda p: plot_effective_rank(report, p, overlay)),
        ("feature_norms.png",
         lambda p: plot_curves(report, "h_norm", "IQM mean ||h|| (log)", p, log=True,
                               overlay=overlay)),
    ]:
        if name == "feature_norms.png" and not has_feature_norms(report):
            continue
        # Draw into a temporary file, then rename: never a torn PNG.
        path = os.path.join(sweep, name)
        tmp = path + ".tmp.%d.png" % os.getpid()
        draw(tmp)
        os.replace(tmp, path)
        written.append(path)
    for p in written:
        print("wrote %s (%d KB)" % (p, (os.path.getsize(p) + 1023) // 1024))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
