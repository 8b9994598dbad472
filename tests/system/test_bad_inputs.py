"""The catalogue of bad inputs (docs/reliability.md): each one refused cleanly.

For every case the command must exit non-zero, print one line on stderr
that names the problem, raise no traceback, write nothing, and leave the
results already in the working directory byte for byte as they were.
"""

import json
import re
from pathlib import Path

import numpy as np
import pytest

from ite.cli import main
from ite.qd.checkpoint import checkpoint_dir
from ite.qd.map_build import build_map
from ite.qd.maps import LOG_FILE, MAP_FILE

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    """A small map with the default settings and one built with another duration."""
    base = tmp_path_factory.mktemp("maps")
    build_map("original", 600, 0, base / "default", progress=False)
    other = base / "other.yaml"
    other.write_text("simulation: {duration: 1.0}\n")
    from ite.settings import load_settings

    build_map("original", 300, 0, base / "short", load_settings(other), progress=False)
    return base


def write(path: Path, content: str | bytes) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


def copy_map(source: Path, target: Path) -> Path:
    target.mkdir(parents=True)
    for name in (MAP_FILE, LOG_FILE):
        (target / name).write_bytes((source / name).read_bytes())
    return target


def config(work: Path, text: str) -> str:
    return str(write(work / "bad.yaml", text))


def params(work: Path, array: np.ndarray, name: str = "gaits.csv") -> str:
    path = work / name
    if name.endswith(".npy"):
        np.save(path, array)
    else:
        np.savetxt(path, array, delimiter=",")
    return str(path)


def truncated_map(work: Path, maps: Path) -> str:
    out = copy_map(maps / "default", work / "truncated")
    data = (out / MAP_FILE).read_bytes()
    (out / MAP_FILE).write_bytes(data[: len(data) // 2])
    return str(out)


def flipped_byte_map(work: Path, maps: Path) -> str:
    out = copy_map(maps / "default", work / "flipped")
    data = bytearray((out / MAP_FILE).read_bytes())
    data[-10] = ord("7") if data[-10] != ord("7") else ord("3")
    (out / MAP_FILE).write_bytes(bytes(data))
    return str(out)


def foreign_map(work: Path, maps: Path) -> str:
    write(work / "foreign" / MAP_FILE, "cell,fitness\n1,2\n")
    return str(work / "foreign")


def adapt(map_dir: str, *extra: str, out: str = "out.json") -> list[str]:
    return ["adapt", "--map", map_dir, "--damage", "leg-1", "--seed", "0", "--out", out, *extra]


def build(out: str, *extra: str) -> list[str]:
    return ["build-map", "--fitness", "original", "--evaluations", "300", "--seed", "1", "--out", out, *extra]


# id -> (argument builder, exit status, message fragment). Builders get the
# working directory and the maps' folder, and return the argv.
CASES = {
    # config keys, types and ranges
    "config-unknown-section": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--config", config(w, "simulaton: {}\n")],
        1,
        "unknown config key simulaton",
    ),
    "config-unknown-key": (
        lambda w, m: [
            "evaluate",
            "--gait",
            "tripod",
            "--config",
            config(w, "simulation: {time_step: 0.01}\n"),
        ],
        1,
        "unknown key simulation.time_step",
    ),
    "config-wrong-type": (
        lambda w, m: [
            "evaluate",
            "--gait",
            "tripod",
            "--config",
            config(w, "simulation: {timestep: fast}\n"),
        ],
        1,
        "simulation.timestep must be a number",
    ),
    "config-timestep-not-dividing-10ms": (
        lambda w, m: [
            "evaluate",
            "--gait",
            "tripod",
            "--config",
            config(w, "simulation: {timestep: 0.003}\n"),
        ],
        1,
        "simulation.timestep 0.003 must divide",
    ),
    "config-negative-range": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--config", config(w, "reality_gap: {mass: -0.1}\n")],
        1,
        "reality_gap.mass",
    ),
    "config-factor-range-too-wide": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--config", config(w, "reality_gap: {gain: 1.5}\n")],
        1,
        "reality_gap.gain must be < 1",
    ),
    "config-unknown-length-unit": (
        lambda w, m: [
            "evaluate",
            "--gait",
            "tripod",
            "--config",
            config(w, "fitness: {length_unit: furlong}\n"),
        ],
        1,
        "fitness.length_unit",
    ),
    "config-zero-length-unit": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--config", config(w, "fitness: {length_unit: 0}\n")],
        1,
        "fitness.length_unit must be one of m, dm, cm, mm or a number of units per metre > 0, got 0",
    ),
    "config-boolean-length-unit": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--config", config(w, "fitness: {length_unit: yes}\n")],
        1,
        "units per metre > 0, got True",
    ),
    "config-zero-trials": (
        lambda w, m: adapt(str(m / "default"), "--config", config(w, "adaptation: {max_trials: 0}\n")),
        1,
        "adaptation.max_trials",
    ),
    "config-negative-kappa": (
        lambda w, m: adapt(str(m / "default"), "--config", config(w, "adaptation: {kappa: -1}\n")),
        1,
        "adaptation.kappa",
    ),
    "config-zero-batch": (
        lambda w, m: build(str(w / "new"), "--config", config(w, "map_elites: {batch_size: 0}\n")),
        1,
        "map_elites.batch_size",
    ),
    "config-not-yaml": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--config", config(w, "simulation: [1, 2\n")],
        1,
        "not valid YAML",
    ),
    "config-not-utf8": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--config", str(write(w / "bad.yaml", b"\xff\xfe x"))],
        1,
        "not UTF-8",
    ),
    "config-not-a-mapping": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--config", config(w, "- simulation\n")],
        1,
        "must hold a mapping",
    ),
    "config-missing": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--config", str(w / "absent.yaml")],
        1,
        "cannot read config file",
    ),
    # damage names
    "damage-unknown": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--damage", "leg-7"],
        1,
        "unknown damage 'leg-7'",
    ),
    "damage-twice": (
        lambda w, m: ["evaluate", "--gait", "tripod", "--damage", "leg-1,leg-1"],
        1,
        "names leg 1 twice",
    ),
    "damage-blocked-out-of-range": (
        lambda w, m: ["export-model", "--damage", "blocked-2-knee=80", "-o", str(w / "m.xml")],
        1,
        "within +-45 degrees",
    ),
    "damage-unknown-for-adapt": (
        lambda w, m: [*adapt(str(m / "default"))[:4], "wing-2", "--seed", "0", "--out", "o.json"],
        1,
        "unknown damage 'wing-2'",
    ),
    # params files
    "params-wrong-count": (
        lambda w, m: ["evaluate", "--params", params(w, np.zeros((2, 35)))],
        1,
        "36 parameters",
    ),
    "params-nan": (lambda w, m: ["evaluate", "--params", params(w, np.full((1, 36), np.nan))], 1, "NaN"),
    "params-out-of-range": (
        lambda w, m: ["evaluate", "--params", params(w, np.full((1, 36), 1.5))],
        1,
        "outside [0, 1]",
    ),
    "params-negative": (
        lambda w, m: ["evaluate", "--params", params(w, np.full((1, 36), -0.05), "g.npy")],
        1,
        "outside [0, 1]",
    ),
    "params-not-numbers": (
        lambda w, m: ["evaluate", "--params", str(write(w / "g.csv", "a,b\n"))],
        1,
        "cannot read",
    ),
    "params-3d-array": (
        lambda w, m: ["evaluate", "--params", params(w, np.zeros((2, 3, 36)), "g.npy")],
        1,
        "one gait per row",
    ),
    "params-empty": (
        lambda w, m: ["evaluate", "--params", str(write(w / "g.csv", ""))],
        1,
        "one gait per row",
    ),
    "params-missing": (lambda w, m: ["evaluate", "--params", str(w / "absent.csv")], 1, "does not exist"),
    # maps
    "map-missing": (lambda w, m: adapt(str(w / "nowhere")), 1, "cannot use map"),
    "map-truncated": (lambda w, m: adapt(truncated_map(w, m)), 1, "damaged"),
    "map-corrupted-byte": (lambda w, m: adapt(flipped_byte_map(w, m)), 1, "damaged"),
    "map-not-an-ite-map": (lambda w, m: adapt(foreign_map(w, m)), 1, "cannot use map"),
    "map-other-simulation-settings": (lambda w, m: adapt(str(m / "short")), 1, "simulation.duration"),
    # outputs that already hold something else
    "out-foreign-directory": (
        lambda w, m: build(str(write(w / "theirs" / "notes.txt", "mine").parent)),
        1,
        "not a map's (notes.txt)",
    ),
    "out-finished-map-without-overwrite": (
        lambda w, m: build(str(w / "previous" / "map")),
        1,
        "--overwrite",
    ),
    "out-is-a-file": (lambda w, m: build(str(w / "previous" / "result.json")), 1, "not a directory"),
    "out-json-is-a-directory": (
        lambda w, m: adapt(str(m / "default"), out=str(w / "previous")),
        1,
        "is a directory",
    ),
    "out-under-a-file": (
        lambda w, m: ["export-model", "-o", str(w / "previous" / "result.json" / "m.xml")],
        1,
        "cannot write",
    ),
    # arguments
    "arg-zero-evaluations": (
        lambda w, m: [
            "build-map",
            "--fitness",
            "original",
            "--evaluations",
            "0",
            "--seed",
            "0",
            "--out",
            "x",
        ],
        2,
        "positive integer",
    ),
    "arg-negative-seed": (
        lambda w, m: [*adapt(str(m / "default"))[:5], "--seed", "-1", "--out", "o.json"],
        2,
        "integer >= 0",
    ),
    "arg-unknown-method": (lambda w, m: adapt(str(m / "default"), "--method", "guess"), 2, "invalid choice"),
    "arg-unknown-fitness": (
        lambda w, m: ["build-map", "--fitness", "fastest", "--evaluations", "5", "--seed", "0", "--out", "x"],
        2,
        "invalid choice",
    ),
}


def snapshot(directory: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(directory)): p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()
    }


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input_is_refused_cleanly(case, maps, tmp_path, monkeypatch, capsys):
    build_argv, status, message = CASES[case]
    monkeypatch.chdir(tmp_path)
    # Earlier results that must come through untouched.
    copy_map(maps / "default", tmp_path / "previous" / "map")
    write(tmp_path / "previous" / "result.json", json.dumps({"iterations": 3}))
    argv = build_argv(tmp_path, maps)
    before = snapshot(tmp_path)
    try:
        code = main(argv)
    except SystemExit as exit_:  # argparse's usage errors
        code = exit_.code
    captured = capsys.readouterr()
    assert code == status, (case, captured.err)
    assert message in captured.err, (case, captured.err)
    assert captured.err.count("\n") == 1 and "Traceback" not in captured.err, captured.err
    assert captured.out == ""
    assert snapshot(tmp_path) == before, case
    assert not any(checkpoint_dir(p).exists() for p in tmp_path.rglob("*") if p.is_dir())


def test_the_catalogue_is_documented_case_by_case():
    text = (ROOT / "docs" / "reliability.md").read_text()
    documented = set(re.findall(r"^\| `([a-z0-9-]+)` \|", text, flags=re.M))
    assert documented == set(CASES)
    assert len(CASES) >= 25
