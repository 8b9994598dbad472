"""The workflow on a real Slurm through Snakemake's executor: same bytes, real jobs, resume after scancel.

Needs the one-node Slurm of tests/cluster/slurm.sh (`.ci/run` brings it up
and down) and the plugin (`pip install -e '.[slurm]'`):

    tests/cluster/slurm.sh up /tmp/slurm && .venv/bin/pytest -m cluster
    tests/cluster/slurm.sh down /tmp/slurm
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import ROOT, SMOKE, SNAKEMAKE, STUDY_TABLES, snakemake

from ite.qd.checkpoint import CHECKPOINT_FILE, checkpoint_dir
from ite.qd.maps import MAP_FILE

pytestmark = pytest.mark.cluster

PROFILE = ROOT / "tests" / "cluster" / "profile"
SUBMITTED = re.compile(r"Job (\d+) has been submitted with SLURM jobid (\d+) \(log: ([^)]+)\)")
RULE = re.compile(r"^(?:local)?rule (\w+):\n(?:    .*\n)*?    jobid: (\d+)$", re.M)
LOCAL = {"summarize", "summarize_baselines", "statistics", "all"}


def slurm_config(key: str) -> str:
    out = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True, check=True).stdout
    match = re.search(rf"^{key}\s*=\s*(\S+)", out, flags=re.M)
    assert match, f"{key} not in scontrol show config"
    return match[1]


@pytest.fixture(scope="module", autouse=True)
def slurm_is_up():
    if shutil.which("sinfo") is None:
        pytest.fail("no Slurm here: run tests/cluster/slurm.sh up DIR first")
    state = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
    if state.returncode != 0 or ("idle" not in state.stdout and "mix" not in state.stdout):
        pytest.fail(f"the test Slurm is not up ({state.stdout.strip() or state.stderr.strip()})")


def completed_slurm_jobs() -> dict[str, str]:
    """Slurm job id -> final state, from the job completion records (JobCompLoc)."""
    records = Path(slurm_config("JobCompLoc")).read_text()
    return dict(re.findall(r"JobId=(\d+) .*?JobState=(\w+)", records))


def on_slurm(workdir: Path, *args: str, check: bool = True, **kwargs) -> subprocess.CompletedProcess:
    return snakemake(workdir, "--workflow-profile", str(PROFILE), *args, check=check, **kwargs)


# The smoke study's tables and the maps they come from: every rule that is a Slurm job
# (maps, adaptation, baselines) runs for them, and none of the figures, which run alike anywhere.
TARGETS = [f"results/{name}" for name in STUDY_TABLES]


@pytest.fixture(scope="module")
def local_smoke(tmp_path_factory) -> Path:
    """The same targets run locally on 2 cores; returns its results/ folder."""
    work = tmp_path_factory.mktemp("local-smoke")
    snakemake(work, "--configfile", str(SMOKE), "--cores", "2", "--", *TARGETS)
    return work / "results"


@pytest.fixture(scope="module")
def slurm_smoke(tmp_path_factory):
    work = tmp_path_factory.mktemp("slurm-smoke")
    started = time.monotonic()
    result = on_slurm(work, "--configfile", str(SMOKE), "--", *TARGETS, check=False)
    elapsed = time.monotonic() - started
    assert result.returncode == 0, result.stderr[-4000:]
    print(f"smoke workflow through Slurm: {elapsed:.0f} s")
    return work, result.stdout + result.stderr


# The smoke run's tests on one worker, the others on the second: the Slurm jobs of both wait
# on polling more than on the CPUs.
SMOKE_GROUP = pytest.mark.xdist_group("slurm-smoke")


@SMOKE_GROUP
def test_the_smoke_workflow_through_slurm_gives_the_local_bytes(slurm_smoke, local_smoke):
    work, _ = slurm_smoke
    names = [f"maps/{variant}/{MAP_FILE}" for variant in ("original", "modified")] + list(STUDY_TABLES)
    for name in names:
        assert (work / "results" / name).read_bytes() == (local_smoke / name).read_bytes(), name


@SMOKE_GROUP
def test_every_job_but_the_local_rules_ran_as_a_slurm_job(slurm_smoke):
    _, output = slurm_smoke
    rules = {jobid: rule for rule, jobid in RULE.findall(output)}
    submitted = {jobid: slurm_id for jobid, slurm_id, _ in SUBMITTED.findall(output)}
    remote = {jobid for jobid, rule in rules.items() if rule not in LOCAL and not rule.startswith("figure")}
    assert remote and set(submitted) == remote
    assert sorted(rules[j] for j in submitted) == sorted(["build_map"] * 2 + ["adapt"] * 2 + ["baseline"] * 6)
    states = completed_slurm_jobs()
    assert all(states.get(slurm_id) == "COMPLETED" for slurm_id in submitted.values()), states


def test_a_map_job_cancelled_mid_build_resumes_from_its_checkpoint(tmp_path):
    extra = tmp_path / "longer.yaml"
    extra.write_text("map_elites:\n  evaluations: 1500\n  checkpoint_every: 250\n")
    target = f"results/maps/original/{MAP_FILE}"
    argv = [*sys_snakemake(tmp_path), "--configfile", str(SMOKE), str(extra), "--", target]
    process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    checkpoint = checkpoint_dir(tmp_path / "results" / "maps" / "original") / CHECKPOINT_FILE
    deadline = time.monotonic() + 300
    while not checkpoint.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.2)
    assert checkpoint.exists(), "the map job wrote no checkpoint"
    # Other tests' jobs may be queued beside this one: this test's job is the one run in its folder.
    squeue = ["squeue", "-h", "-o", "%i %k %Z"]
    listed = subprocess.run(squeue, capture_output=True, text=True, check=True).stdout
    jobs = [line.split() for line in listed.splitlines()]
    here = tmp_path.resolve()
    (slurm_id,) = [job[0] for job in jobs if "rule_build_map" in job[1] and Path(job[2]) == here]
    subprocess.run(["scancel", slurm_id], check=True)
    output, _ = process.communicate(timeout=300)
    assert process.returncode != 0, output[-3000:]
    assert ".snakemake/slurm_logs/rule_build_map" in output  # the failed job's log is named

    resumed = on_slurm(tmp_path, "--configfile", str(SMOKE), str(extra), "--", target, check=False)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    log = (tmp_path / "results" / "logs" / "build_map" / "original.log").read_text()
    assert re.search(r"resuming from \S+ at (\d+) evaluations", log), log[-2000:]

    local = tmp_path / "local"
    snakemake(local, "--configfile", str(SMOKE), str(extra), "--cores", "2", "--", target)
    assert (tmp_path / target).read_bytes() == (local / target).read_bytes()


def test_the_slurm_profile_without_slurm_fails_at_once_naming_what_is_missing(tmp_path):
    # The interpreter's own directory and `which` (the plugin calls it) on
    # PATH: no sbatch, squeue or scancel.
    tools = tmp_path / "tools"
    tools.mkdir()
    (tools / "which").symlink_to(shutil.which("which"))
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{tools}"}
    started = time.monotonic()
    result = snakemake(
        tmp_path,
        "--workflow-profile",
        str(ROOT / "workflow" / "profiles" / "slurm"),
        "--configfile",
        str(SMOKE),
        check=False,
        env=env,
        timeout=120,
    )
    assert result.returncode != 0 and time.monotonic() - started < 60
    message = "the slurm executor needs Slurm's commands, and sbatch, squeue, scancel are not on PATH"
    assert message in result.stdout + result.stderr, result.stderr[-2000:]
    assert "Traceback" not in result.stdout + result.stderr
    assert not (tmp_path / "results").exists()


def sys_snakemake(workdir: Path) -> list[str]:
    return [*SNAKEMAKE, "--directory", str(workdir), "--workflow-profile", str(PROFILE)]


REAL_PROFILE = ROOT / "workflow" / "profiles" / "slurm"
# The real profile's thread requests with the test profile's polling, so short jobs are seen at once.
FAST_POLLING = ("--slurm-init-seconds-before-status-checks", "1", "--seconds-between-status-checks", "1")


def test_the_real_profile_stops_at_once_where_its_map_jobs_cannot_fit(tmp_path):
    # workflow/profiles/slurm asks 32 threads per map job; the test Slurm's node has 2 CPUs.
    cpus = os.cpu_count()
    started = time.monotonic()
    result = snakemake(
        tmp_path, "--workflow-profile", str(REAL_PROFILE), *FAST_POLLING, "--configfile", str(SMOKE),
        check=False, timeout=300,
    )  # fmt: skip
    said = result.stdout + result.stderr
    assert result.returncode != 0 and time.monotonic() - started < 120, said[-3000:]
    assert "build_map asks for 32 threads" in said and f"has {cpus} CPUs" in said, said[-3000:]
    assert f"--set-threads build_map={cpus}" in said and "no job was submitted" in said
    assert not SUBMITTED.search(said) and not (tmp_path / "results" / "maps" / "original").exists()


def test_the_real_profile_runs_once_sized_to_the_nodes(tmp_path):
    target = f"results/maps/original/{MAP_FILE}"
    # What is tested is the job's fit, not the map: a small one.
    small = tmp_path / "small.yaml"
    small.write_text("map_elites:\n  evaluations: 600\n  random_init: 200\n")
    result = snakemake(
        tmp_path, "--workflow-profile", str(REAL_PROFILE), *FAST_POLLING, "--set-threads",
        f"build_map={os.cpu_count()}", "--latency-wait", "5", "--configfile", str(SMOKE), str(small),
        "--", target,
        check=False, timeout=600,
    )  # fmt: skip
    assert result.returncode == 0, (result.stdout + result.stderr)[-3000:]
    assert SUBMITTED.search(result.stdout + result.stderr) and (tmp_path / target).exists()
