"""Share of a workflow run spent starting jobs: interpreters and imports.

Each Snakemake job is a new Python process that unpickles Snakemake's job
object and imports what its script needs before doing any work. This script
times exactly that start-up, per kind of job, in fresh interpreters (the
fastest of ``--repeats``), counts the jobs a config schedules (a dry run),
and compares the total, spread over the cores, with a measured wall time:

    python benchmarks/job_overhead.py --configfile config/quick.yaml --cores 2 --wall 317
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# What Snakemake's preamble imports in every script job.
PREAMBLE = "import pickle, snakemake.logging, snakemake.iocontainers"
#: rule -> the imports its job script needs before it does any work.
IMPORTS: dict[str, str] = {
    "build_map": "import ite.qd.map_build, ite.settings, ite.sim.simulation, ribs",
    "adapt": "import ite.adapt.experiments, ite.qd.maps, ite.settings, ite.sim.simulation",
    "baseline": "import ite.adapt.experiments, ite.qd.maps, ite.settings, ite.sim.simulation",
    "summarize": "import pandas, ite.study.analysis",
    "statistics": "import pandas, ite.study.analysis",
    "robustness": "import pandas, ite.study.robustness, ite.qd.maps",
    "figure": (
        "import numpy, pandas, ite.figures.plots, ite.figures.plots_robustness, ite.qd.maps, ite.sim.robot"
    ),
    "video": "import ite.figures.video, ite.settings, ite.sim.controller, imageio.v2",
}


def startup_seconds(imports: str, repeats: int) -> float:
    code = f"{PREAMBLE}; {imports}"
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT / "workflow" / "scripts")
        times.append(time.perf_counter() - start)
    return min(times)


def job_counts(configfile: str | None) -> dict[str, int]:
    with tempfile.TemporaryDirectory() as empty:
        argv = [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--directory", empty]
        argv += ["--snakefile", str(ROOT / "Snakefile")]
        if configfile:
            argv += ["--configfile", str(Path(configfile).resolve())]
        out = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, check=True).stdout
    table = out.split("Job stats:")[1].split("Reasons:")[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, flags=re.M) if m[1] != "total"}


def kind(rule: str) -> str | None:
    if rule == "all":
        return None
    if rule.startswith("figure"):
        return "figure"
    if rule.startswith("video"):
        return "video"
    if rule.startswith("summarize"):
        return "summarize"
    return rule


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", help="extra config layered on config/config.yaml")
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--wall", type=float, help="measured wall time of the run (s)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    counts = job_counts(args.configfile)
    cost = {name: startup_seconds(imports, args.repeats) for name, imports in IMPORTS.items()}
    total = 0.0
    for rule, count in sorted(counts.items()):
        name = kind(rule)
        if name is None:
            continue
        total += count * cost[name]
        print(f"{rule:22s} {count:4d} jobs x {cost[name]:.2f} s start-up")
    spread = total / args.cores
    print(f"start-up in all: {total:.1f} s of CPU, {spread:.1f} s of wall time on {args.cores} cores")
    if args.wall:
        print(f"share of the measured {args.wall:.0f} s: {100 * spread / args.wall:.1f} %")


if __name__ == "__main__":
    main()
