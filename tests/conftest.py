"""Shared fixtures: the smoke workflow, run once per test session and inspected by many tests."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile")]
SMOKE = ROOT / "config" / "smoke.yaml"


def snakemake(workdir: Path, *args: str, check: bool = True, **kwargs) -> subprocess.CompletedProcess:
    """Run the workflow with ``workdir`` as its working directory."""
    return subprocess.run(
        [*SNAKEMAKE, "--directory", str(workdir), *args],
        capture_output=True,
        text=True,
        check=check,
        **kwargs,
    )


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory) -> Path:
    """The smoke workflow on 2 cores, then its report; returns its results/ folder."""
    workdir = tmp_path_factory.mktemp("smoke")
    result = snakemake(workdir, "--configfile", str(SMOKE), "--cores", "2", check=False)
    assert result.returncode == 0, result.stderr[-4000:]
    report = snakemake(workdir, "--configfile", str(SMOKE), "--report", "results/report.html", check=False)
    assert report.returncode == 0, report.stderr[-4000:]
    return workdir / "results"
