#!/usr/bin/env python3
"""A short table of the projection benchmark: D, k, projection us, Linear us, ratio.

Runs bench_projection (or reads the JSON it wrote with --benchmark_format=json) and prints,
from the median CPU times of one run, the projection's cost as a fraction of the Linear D->D
beside it, and whether D=256, k=4 is under the 5% target.

  tools/projection_summary.py --binary build/release/bench/bench_projection
  tools/projection_summary.py --json projection.json
  tools/projection_summary.py --binary ... --quick     (one repetition, shorter runs: a demo)
"""
import argparse
import json
import re
import subprocess
import sys

CLAIM_D, CLAIM_K, CLAIM_RATIO = 256, 4, 0.05
UNIT_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
PROJECTION = re.compile(r"^BM_OrthoProjection_fixed/D:(\d+)/k:(\d+)$")
LINEAR = re.compile(r"^BM_Linear_trainable/D:(\d+)$")


def run_benchmark(binary, quick):
    """Runs the benchmark binary and returns its JSON output."""
    cmd = [binary, "--benchmark_format=json"]
    if quick:
        cmd += ["--benchmark_min_time=0.05"]
    else:
        cmd += ["--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true",
                "--benchmark_enable_random_interleaving=true"]
    done = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True)
    return json.loads(done.stdout)


def medians(data):
    """Median CPU microseconds per benchmark name (the single run when there are no repetitions)."""
    out = {}
    for b in data["benchmarks"]:
        aggregate = b.get("aggregate_name")
        if aggregate not in (None, "median"):
            continue
        if aggregate is None and b.get("repetitions", 1) > 1:
            continue
        out[b.get("run_name", b["name"])] = b["cpu_time"] * UNIT_US[b["time_unit"]]
    return out


def table(times):
    """Rows (D, k, projection us, Linear us, ratio) for every projection with its Linear."""
    linear = {int(m.group(1)): us for name, us in times.items() if (m := LINEAR.match(name))}
    rows = []
    for name, us in times.items():
        m = PROJECTION.match(name)
        if m and int(m.group(1)) in linear:
            d, k = int(m.group(1)), int(m.group(2))
            rows.append((d, k, us, linear[d], us / linear[d]))
    return sorted(rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--binary", help="path of bench_projection, to run it")
    source.add_argument("--json", help="bench_projection --benchmark_format=json output to read")
    parser.add_argument("--quick", action="store_true", help="with --binary: one short repetition")
    args = parser.parse_args()

    if args.binary:
        data = run_benchmark(args.binary, args.quick)
    else:
        with open(args.json) as f:
            data = json.load(f)
    rows = table(medians(data))
    if not rows:
        print("projection_summary: no projection/Linear pairs in the benchmark output", file=sys.stderr)
        return 2

    print(f"{'D':>5} {'k':>3} {'proj us':>10} {'Linear us':>10} {'ratio':>8}")
    for d, k, p, lin, ratio in rows:
        print(f"{d:5d} {k:3d} {p:10.2f} {lin:10.2f} {100 * ratio:7.2f}%")
    claim = [r for r in rows if r[0] == CLAIM_D and r[1] == CLAIM_K]
    if claim:
        ratio = claim[0][4]
        verdict = "under" if ratio < CLAIM_RATIO else "NOT under"
        print(f"D={CLAIM_D}, k={CLAIM_K}: the projection costs {100 * ratio:.2f}% of the Linear "
              f"{CLAIM_D}->{CLAIM_D} beside it, {verdict} the {100 * CLAIM_RATIO:.0f}% target")
    return 0


if __name__ == "__main__":
    sys.exit(main())
