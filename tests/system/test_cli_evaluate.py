"""`ite evaluate` and `ite export-model`: outputs and bad input."""

import json
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from ite.cli import main
from ite.sim.controller import tripod

KEYS = {
    "forward_distance",
    "max_forward",
    "lateral_variance",
    "descriptor",
    "fitness_original",
    "fitness_modified",
    "valid",
}


def run_json(capsys, *argv):
    assert main(["evaluate", *argv, "--json"]) == 0
    out = capsys.readouterr().out
    return json.loads(out)


def test_tripod_json_has_the_documented_keys(capsys):
    rows = run_json(capsys, "--gait", "tripod")
    assert len(rows) == 1 and KEYS <= set(rows[0])
    row = rows[0]
    assert row["valid"] is True and row["forward_distance"] >= 0.2
    assert len(row["descriptor"]) == 6
    assert row["fitness_original"] == row["forward_distance"]
    assert row["fitness_modified"] == pytest.approx(0.6 * row["max_forward"] - 0.4 * row["lateral_variance"])


def test_params_csv_and_npy_give_the_same_results(tmp_path, capsys):
    gaits = np.vstack([tripod(), np.full(36, 0.5)])
    np.savetxt(tmp_path / "g.csv", gaits, delimiter=",")
    np.save(tmp_path / "g.npy", gaits)
    a = run_json(capsys, "--params", str(tmp_path / "g.csv"))
    b = run_json(capsys, "--params", str(tmp_path / "g.npy"))
    assert a == b and len(a) == 2


def test_random_gaits_are_seeded(capsys):
    a = run_json(capsys, "--random", "3", "--seed", "4")
    b = run_json(capsys, "--random", "3", "--seed", "4")
    c = run_json(capsys, "--random", "3", "--seed", "5")
    assert a == b and a != c


def test_reality_gap_changes_the_robot_only_when_asked(capsys):
    plain = run_json(capsys, "--gait", "tripod", "--seed", "2")
    nominal = run_json(capsys, "--gait", "tripod")
    gapped = run_json(capsys, "--gait", "tripod", "--seed", "2", "--reality-gap")
    assert plain == nominal and gapped != plain


def test_plain_output_has_one_line_per_gait(capsys):
    assert main(["evaluate", "--random", "2", "--damage", "leg-3"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 2 and all("descriptor=[" in line and "valid=" in line for line in lines)


def bad_params(tmp_path):
    cases = {}
    np.savetxt(tmp_path / "short.csv", np.zeros((1, 35)), delimiter=",")
    cases["short.csv"] = "36 parameters"
    np.savetxt(tmp_path / "high.csv", np.full((1, 36), 2.0), delimiter=",")
    cases["high.csv"] = "outside"
    (tmp_path / "nan.csv").write_text(",".join(["nan"] * 36) + "\n")
    cases["nan.csv"] = "NaN"
    (tmp_path / "words.csv").write_text("a,b,c\n")
    cases["words.csv"] = "cannot read"
    (tmp_path / "broken.npy").write_bytes(b"\x93NUMPY garbage")
    cases["broken.npy"] = "cannot read"
    np.save(tmp_path / "objects.npy", np.array([{"a": 1}], dtype=object), allow_pickle=True)
    cases["objects.npy"] = "cannot read"
    cases["missing.csv"] = "does not exist"
    (tmp_path / "empty.csv").write_text("")
    cases["empty.csv"] = "one gait per row"
    np.savez(tmp_path / "archive.npz", a=np.zeros((1, 36)))
    (tmp_path / "archive.npz").rename(tmp_path / "archive.npy")
    cases["archive.npy"] = "not a single .npy array"
    np.save(tmp_path / "complex.npy", np.zeros((1, 36), complex))
    cases["complex.npy"] = "not real numbers"
    (tmp_path / "latin1.csv").write_bytes(b"\xff\xfe\x00" * 20)
    cases["latin1.csv"] = "cannot read"
    return cases


def test_bad_params_files_give_one_line_and_exit_1(tmp_path, capsys):
    for name, message in bad_params(tmp_path).items():
        assert main(["evaluate", "--params", str(tmp_path / name)]) == 1, name
        captured = capsys.readouterr()
        assert captured.out == ""
        assert message in captured.err and captured.err.count("\n") == 1, (name, captured.err)


@pytest.mark.parametrize(
    ("argv", "status", "message"),
    [
        (["evaluate", "--gait", "tripod", "--damage", "leg-7"], 1, "unknown damage 'leg-7'"),
        (["evaluate", "--random", "0"], 2, "from 1 to 100,000"),
        (["evaluate", "--random", "2", "--threads", "0"], 2, "positive integer"),
        (["evaluate", "--random", "2", "--seed", "-1"], 2, "integer >= 0"),
        (["evaluate"], 2, "required"),
        (["evaluate", "--gait", "tripod", "--random", "2"], 2, "not allowed"),
        (["export-model", "--damage", "wing-1"], 1, "unknown damage"),
        (["evaluate", "--random", "1000000000000"], 2, "from 1 to 100,000"),
    ],
)
def test_bad_arguments_name_the_problem(argv, status, message, capsys):
    with pytest.raises(SystemExit) if status == 2 else _no_raise():
        code = main(argv)
        assert code == status
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


class _no_raise:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def test_bad_config_is_reported(tmp_path, capsys):
    config = tmp_path / "c.yaml"
    config.write_text("simulation:\n  timestep: 0.003\n")
    assert main(["evaluate", "--gait", "tripod", "--config", str(config)]) == 1
    assert "simulation.timestep" in capsys.readouterr().err
    config.write_text("simulation:\n  time_step: 0.01\n")
    assert main(["evaluate", "--gait", "tripod", "--config", str(config)]) == 1
    assert "unknown key simulation.time_step" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("scenarios", "message"),
    [
        ("  a:\n    adaptation: {kapa: 1}\n", "scenario 'a': unknown key adaptation.kapa"),
        ("  a:\n    variants: [original]\n", "scenario 'a' changes variants"),
        ("  Paper: {}\n", "scenario name 'Paper' must match"),
        ("  a:\n    simulation: {timestep: 0.003}\n", "scenario 'a': simulation.timestep"),
    ],
)
def test_a_study_config_gives_its_base_settings_and_its_scenarios_are_checked(
    tmp_path, capsys, scenarios, message
):
    config = tmp_path / "study.yaml"
    config.write_text(
        "simulation: {duration: 1.0}\nscenarios:\n  paper: {}\n  cm:\n    fitness: {length_unit: cm}\n"
    )
    assert main(["evaluate", "--gait", "tripod", "--config", str(config), "--json"]) == 0
    capsys.readouterr()
    config.write_text(f"scenarios:\n{scenarios}")
    assert main(["evaluate", "--gait", "tripod", "--config", str(config)]) == 1
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


def test_export_model_refuses_unwritable_outputs_and_leaves_nothing(tmp_path, capsys):
    assert main(["export-model", "-o", str(tmp_path)]) == 1
    assert "is a directory" in capsys.readouterr().err
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["export-model", "-o", str(blocker / "robot.xml")]) == 1
    assert "cannot write" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_config_that_is_not_utf8_or_not_yaml_is_one_line(tmp_path, capsys):
    config = tmp_path / "c.yaml"
    config.write_bytes(b"\xff\xfe simulation")
    assert main(["evaluate", "--gait", "tripod", "--config", str(config)]) == 1
    assert "not UTF-8" in capsys.readouterr().err
    config.write_text("simulation: [1, 2\n")
    assert main(["evaluate", "--gait", "tripod", "--config", str(config)]) == 1
    err = capsys.readouterr().err
    assert "not valid YAML" in err and "line" in err and err.count("\n") == 1
    config.write_text("simulaton:\n  timestep: 0.01\n")
    assert main(["evaluate", "--gait", "tripod", "--config", str(config)]) == 1
    assert "unknown config key simulaton" in capsys.readouterr().err


def test_export_model_writes_a_loadable_mjcf(tmp_path):
    out = tmp_path / "robot.xml"
    assert main(["export-model", "--damage", "leg-2", "-o", str(out)]) == 0
    model = mujoco.MjModel.from_xml_path(str(out))
    assert model.nu == 15


def test_exported_model_is_the_simulated_model_bit_for_bit(tmp_path):
    from ite.sim.simulation import Evaluator, make_evaluator

    out = tmp_path / "robot.xml"
    assert main(["export-model", "--damage", "leg-4", "-o", str(out)]) == 0
    gaits = np.vstack([tripod(), np.full(36, 0.35)])
    with Evaluator(mujoco.MjModel.from_xml_path(str(out))) as evaluator:
        exported = evaluator.evaluate(gaits)
    with make_evaluator("leg-4") as evaluator:
        simulated = evaluator.evaluate(gaits)
    assert exported.path.tobytes() == simulated.path.tobytes()


def test_console_script_prints_only_json(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "ite.cli", "evaluate", "--random", "2", "--threads", "2", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert len(json.loads(result.stdout)) == 2


@pytest.mark.parametrize(
    "command",
    ["evaluate --gait tripod", "build-map --fitness original --seed 0 --evaluations 8 -o {tmp}/map"],
)
def test_the_warp_backend_without_its_packages_says_how_to_install_them(tmp_path, command):
    # Whether or not warp is installed here: a child process that cannot import it.
    argv = [*command.format(tmp=tmp_path).split(), "--backend", "warp"]
    code = (
        "import sys; sys.modules['warp'] = None; sys.modules['mujoco_warp'] = None\n"
        "from ite.cli import main\n"
        f"sys.exit(main({argv!r}))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 1
    assert result.stderr.count("\n") == 1 and "pip install -e '.[warp]'" in result.stderr
    assert list(tmp_path.iterdir()) == []  # no map, no checkpoint directory, no lock
