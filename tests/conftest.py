"""Shared fixtures: the smoke workflow and a small map, each made once per test session."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest
from helpers import quick

from ite.qd.map_build import build_map
from ite.qd.maps import LOG_FILE, MAP_FILE

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile")]
SMOKE = ROOT / "config" / "smoke.yaml"
#: The tables every study writes into its folder, from the maps' experiments.
STUDY_TABLES = ("summary.csv", "baselines.csv", "statistics.csv", "verdict.md")


#: Session fixtures that run a whole workflow: every test using one goes to one worker, so it runs once.
WORKFLOW_FIXTURES = frozenset({"smoke_run", "rendered_smoke_run"})
#: At most this many workers for ``-n auto``: the critical path is the smoke run's group.
MAX_WORKERS = 4


def pytest_xdist_auto_num_workers(config) -> int:
    """Workers for ``-n auto``: PYTEST_XDIST_AUTO_NUM_WORKERS if set, else the CPUs, at most MAX_WORKERS."""
    if os.environ.get("PYTEST_XDIST_AUTO_NUM_WORKERS"):
        return int(os.environ["PYTEST_XDIST_AUTO_NUM_WORKERS"])
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    return max(1, min(MAX_WORKERS, cpus))


def pytest_collection_modifyitems(config, items) -> None:
    """Group tests for ``--dist loadgroup``: the workflow fixtures' users together, the rest by module.

    A module's tests stay together so that its module-scoped fixtures run once.
    """
    for item in items:
        group = "workflow" if WORKFLOW_FIXTURES & set(item.fixturenames) else item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(group))


def job_counts(output: str) -> dict[str, int]:
    """The jobs a Snakemake run (or dry run) plans, by rule, from its "Job stats" table."""
    table = output.split("Job stats:")[1].split("Reasons:")[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, flags=re.M)}


def snakemake(workdir: Path, *args: str, check: bool = True, **kwargs) -> subprocess.CompletedProcess:
    """Run the workflow with ``workdir`` as its working directory."""
    return subprocess.run(
        [*SNAKEMAKE, "--directory", str(workdir), *args],
        capture_output=True,
        text=True,
        check=check,
        **kwargs,
    )


def run_to_the_end(workdir: Path, *configs: Path) -> Path:
    """The workflow on these configs in ``workdir`` on 2 cores, failing with its stderr; returns results/."""
    result = snakemake(workdir, "--configfile", *map(str, configs), "--cores", "2", check=False)
    assert result.returncode == 0, result.stderr[-4000:]
    return workdir / "results"


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory) -> Path:
    """The smoke workflow on 2 cores, then its report; returns its results/ folder."""
    workdir = tmp_path_factory.mktemp("smoke")
    run_to_the_end(workdir, SMOKE)
    report = snakemake(workdir, "--configfile", str(SMOKE), "--report", "results/report.html", check=False)
    assert report.returncode == 0, report.stderr[-4000:]
    return workdir / "results"


@pytest.fixture(scope="session")
def rendered_smoke_run(smoke_run, tmp_path_factory) -> SimpleNamespace:
    """The smoke run again with ``figures.render`` on, then its report.

    A copy of the smoke run's folder, times and Snakemake's records kept, so
    that only what rendering changes runs: Figure 1 with its MuJoCo panel,
    the videos of the two ``figures.paths`` damages (seed 1) and the intact
    tripod. Returns ``work`` (the copy), ``results`` (its results/ folder),
    ``configs`` (the ``--configfile`` arguments) and ``output`` (what the
    workflow printed).
    """
    work = tmp_path_factory.mktemp("rendered") / "work"
    shutil.copytree(smoke_run.parent, work, symlinks=True)
    render = work.parent / "render.yaml"
    render.write_text("figures:\n  render: true\n  video_seed: 1\n")
    configs = ("--configfile", str(SMOKE), str(render))
    result = snakemake(work, *configs, "--cores", "2", check=False)
    assert result.returncode == 0, result.stderr[-4000:]
    report = snakemake(work, *configs, "--report", "results/report.html", check=False)
    assert report.returncode == 0, report.stderr[-4000:]
    return SimpleNamespace(
        work=work, results=work / "results", configs=configs, output=result.stdout + result.stderr
    )


@pytest.fixture(scope="session")
def short_map(tmp_path_factory):
    """A 300-evaluation map of 1 s walks (original fitness, seed 4) and its frame."""
    out = tmp_path_factory.mktemp("maps") / "original"
    frame = build_map("original", 300, 4, out, quick(), threads=1, progress=False)
    return out, frame


@pytest.fixture()
def finished(short_map, tmp_path):
    """A copy of the short map in a fresh directory, the config it was built with, and its bytes."""
    out = tmp_path / "map"
    out.mkdir()
    for name in (MAP_FILE, LOG_FILE):
        (out / name).write_bytes((short_map[0] / name).read_bytes())
    config = tmp_path / "quick.yaml"
    config.write_text("simulation: {duration: 1.0}\nmap_elites: {batch_size: 32, random_init: 40}\n")
    return out, config, (out / MAP_FILE).read_bytes()
