"""What the PyTorch comparison scripts share: one OpenMP and OpenBLAS thread (set on import, so
import this before torch), the timing they quote, the BLAS torch runs on, and the medians of a
Google Benchmark JSON file written with --benchmark_repetitions=N
--benchmark_report_aggregates_only=true."""
import json
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
CORETYPE_ASKED = os.environ.get("OPENBLAS_CORETYPE", "unset")


def median_seconds(step, warmup, repeats, per_repeat):
    """Medians over repeats of the mean time of per_repeat calls of step, after warmup calls:
    (thread CPU seconds, as Google Benchmark's CPU column; wall seconds)."""
    for _ in range(warmup):
        step()
    cpu, wall = [], []
    for _ in range(repeats):
        c0, w0 = time.thread_time(), time.perf_counter()
        for _ in range(per_repeat):
            step()
        cpu.append((time.thread_time() - c0) / per_repeat)
        wall.append((time.perf_counter() - w0) / per_repeat)
    return statistics.median(cpu), statistics.median(wall)


def blas_library(torch):
    """The libblas this process mapped (Debian's alternatives choose it)."""
    torch.ones(64, 64) @ torch.ones(64, 64)
    with open("/proc/self/maps") as f:
        paths = {line.split()[-1] for line in f if "blas" in line.lower() and "/" in line}
    return ", ".join(sorted(paths)) or "none found"


def benchmark_medians(path):
    """{run name: that run's median entry} of a Google Benchmark JSON file (a run without
    repetitions counts as its own median)."""
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        aggregate = b.get("aggregate_name")
        if aggregate not in (None, "median"):
            continue
        if aggregate is None and b.get("repetitions", 1) > 1:
            continue
        out[b.get("run_name", b["name"])] = b
    return out


def seconds(entry, column):
    """An entry's cpu_time or real_time in seconds."""
    return entry[column] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[entry["time_unit"]]
