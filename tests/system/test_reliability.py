"""Kill and resume, determinism, and the safety of inputs (docs/reliability.md)."""

import contextlib
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT, SMOKE, STUDY_TABLES, snakemake

from ite.qd.checkpoint import CHECKPOINT_FILE, checkpoint_dir
from ite.qd.map_build import build_map
from ite.qd.maps import LOG_FILE, MAP_FILE
from ite.settings import load_settings

QUICK_MAP = "simulation: {duration: 1.0}\nmap_elites: {batch_size: 32, random_init: 40}\n"


def last_logged_evaluations(live_log: Path) -> int:
    """Evaluations done by the last batch the running map logged (0 before the first)."""
    try:
        rows = [line for line in live_log.read_text().splitlines()[1:] if line.strip()]
    except OSError:
        return 0
    return int(float(rows[-1].split(",")[1])) if rows else 0


def test_build_map_survives_sigkills_at_random_points(tmp_path):
    config = tmp_path / "quick.yaml"
    config.write_text(QUICK_MAP)
    evaluations, every, batch = 1500, 100, 32
    reference = tmp_path / "reference"
    build_map("modified", evaluations, 5, reference, load_settings(config), progress=False)

    out = tmp_path / "killed"
    argv = [sys.executable, "-m", "ite.cli", "build-map", "--fitness", "modified"]
    argv += ["--evaluations", str(evaluations), "--seed", "5", "--out", str(out)]
    argv += ["--checkpoint-every", str(every), "--config", str(config)]
    checkpoint = checkpoint_dir(out) / CHECKPOINT_FILE
    live_log = checkpoint_dir(out) / LOG_FILE
    rng = np.random.default_rng(2024)
    redone = []
    for kill in range(3):
        start_at = last_logged_evaluations(live_log)
        # Kill once the run has got a random distance past where it started.
        target = start_at + int(rng.integers(every, 3 * every))
        process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 120
        while last_logged_evaluations(live_log) < target and process.poll() is None:
            assert time.monotonic() < deadline, "the map did not progress"
            time.sleep(0.005)
        os.kill(process.pid, signal.SIGKILL)
        assert process.wait() == -signal.SIGKILL, f"kill {kill + 1}: the run ended before the kill"
        done = last_logged_evaluations(live_log)
        with np.load(checkpoint) as saved:
            kept = int(saved["evaluations"])
        redone.append(done - kept)
        assert not (out / MAP_FILE).exists()
    finish = subprocess.run(argv, capture_output=True, text=True, timeout=300)
    assert finish.returncode == 0, finish.stderr
    print(f"survived {len(redone)} SIGKILLs; evaluations redone after each: {redone}")
    # A checkpoint follows the first batch end past each multiple of `every`.
    assert all(0 <= r <= every + batch for r in redone), redone
    assert (out / MAP_FILE).read_bytes() == (reference / MAP_FILE).read_bytes()
    assert (out / LOG_FILE).read_text().splitlines()[0] == (reference / LOG_FILE).read_text().splitlines()[0]
    assert not checkpoint.parent.exists()


def wait_for(condition, process, seconds: float) -> None:
    deadline = time.monotonic() + seconds
    while not condition():
        assert process.poll() is None, "the workflow ended before the kill"
        assert time.monotonic() < deadline, "timed out waiting for the workflow"
        time.sleep(0.02)


def test_killed_workflow_resumes_to_the_same_bytes_on_one_core(smoke_run, tmp_path):
    """SIGKILL the smoke workflow (1 core) in map building; unlock, rerun, compare with the 2-core run.

    This one run also checks determinism: the same config run twice, with 1
    and with 2 threads, gives the same maps and summary.
    """
    work = tmp_path / "killed"
    work.mkdir()
    command = [*snakemake_argv(work), "--configfile", str(SMOKE), "--cores", "1"]
    process = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    maps = work / "results" / "maps"

    def one_map_done_and_the_other_checkpointed() -> Path | None:
        for done, running in (("original", "modified"), ("modified", "original")):
            checkpoint = maps / f"{running}.checkpoint" / CHECKPOINT_FILE
            if (maps / done / MAP_FILE).exists() and checkpoint.exists():
                return checkpoint
        return None

    try:
        wait_for(one_map_done_and_the_other_checkpointed, process, 240)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    checkpoint = one_map_done_and_the_other_checkpointed()
    running = checkpoint.parent.name.removesuffix(".checkpoint")
    with np.load(checkpoint) as saved:
        resumed_at = int(saved["evaluations"])
    print(f"killed the workflow with the {running} map at its checkpoint of {resumed_at} evaluations")

    snakemake(work, "--configfile", str(SMOKE), "--unlock")
    # The tables, not the figures: what a kill could corrupt is the maps and what is computed from them.
    tables = [f"results/{table}" for table in STUDY_TABLES]
    resumed = snakemake(
        work, "--configfile", str(SMOKE), "--cores", "1", "--rerun-incomplete", "--", *tables, check=False
    )
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    log = (work / "results" / "logs" / "build_map" / f"{running}.log").read_text()
    assert f"resuming from {checkpoint.resolve()} at {resumed_at} evaluations" in log
    for variant in ("original", "modified"):
        name = Path("maps") / variant / MAP_FILE
        assert (work / "results" / name).read_bytes() == (smoke_run / name).read_bytes(), variant
    for table in STUDY_TABLES:
        assert (work / "results" / table).read_bytes() == (smoke_run / table).read_bytes(), table


def snakemake_argv(workdir: Path) -> list[str]:
    from conftest import SNAKEMAKE

    return [*SNAKEMAKE, "--directory", str(workdir)]


# --- safety of inputs --------------------------------------------------------------


def source_files() -> list[Path]:
    folders = [ROOT / "src", ROOT / "workflow", ROOT / "benchmarks"]
    return [p for folder in folders for p in folder.rglob("*") if p.suffix in {".py", ".smk"}]


def test_yaml_is_only_loaded_safely():
    for path in source_files():
        text = path.read_text()
        assert not re.search(r"yaml\.(load|unsafe_load|full_load)\(", text), path


def test_arrays_are_loaded_without_pickle_and_nothing_unpickles_files():
    for path in source_files():
        text = path.read_text()
        for call in re.finditer(r"np\.load\(([^)]*)\)", text):
            assert "allow_pickle=False" in call.group(1), (path, call.group(0))
        assert not re.search(
            r"^\s*(import pickle|from pickle|import dill|import joblib)", text, flags=re.M
        ), path
        assert "read_pickle" not in text, path


def test_no_rule_runs_a_shell_command():
    for path in [ROOT / "Snakefile", *(ROOT / "workflow" / "rules").glob("*.smk")]:
        text = path.read_text()
        assert not re.search(r"^\s*(shell|run):", text, flags=re.M), path


@pytest.mark.parametrize("key", ["results", "output", "out", "path", "directory", "dir"])
def test_no_config_key_names_an_output_location(key):
    # Every output lies under results/ of the working directory; no config
    # value can send one elsewhere.
    schema = (ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text()
    assert not re.search(rf"^\s+{key}:", schema, flags=re.M)
