"""The adaptation result document (ite.adapt.result): its layout, its bytes, malformed documents refused."""

import json
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
from helpers import corner_map, result_document

from ite.adapt import experiments
from ite.adapt.mboa import Measurement
from ite.adapt.result import AdaptationResult, ResultError
from ite.settings import AdaptationSettings, Settings
from ite.study.analysis import summary_row

SAVED = sorted((Path(__file__).parents[1] / "data" / "results").glob("*.json"))


@pytest.mark.parametrize("path", SAVED, ids=[p.stem for p in SAVED])
def test_a_document_of_an_earlier_version_reads_and_writes_back_to_the_same_bytes(path):
    text = path.read_text()
    result = AdaptationResult.read(path)
    assert result.to_json() == text
    assert list(json.loads(text)) == [f.name for f in fields(AdaptationResult)]
    assert result.variant == "original" and result.damage == "leg-1" and result.seed == 0
    assert result.path_array().shape == (500, 2) and result.iterations == len(result.trials)


def test_the_summary_row_is_read_from_the_result():
    result = AdaptationResult.read(SAVED[0])
    row = summary_row(result)
    document = json.loads(SAVED[0].read_text())
    assert row == {
        "variant": "original",
        "map_seed": document["map_seed"],
        "damage": "leg-1",
        "seed": 0,
        "iterations": document["iterations"],
        "stopped_by": document["stopped_by"],
        "best_performance": document["best_performance"],
        "forward_distance": document["forward_distance"],
        "max_forward": document["max_forward"],
        "lateral_variance": document["lateral_variance"],
        "valid": document["best_valid"],
    }


class _Scripted:
    """A damaged robot that measures the given performances in turn, on a straight path."""

    def __init__(self, performances):
        self.performances = list(performances)

    def __call__(self, params):
        value = self.performances.pop(0)
        path = np.column_stack([np.zeros(3), np.linspace(0, value, 3)])
        return Measurement(value, True, np.full(6, 0.5), path, value, value, 0.0)


def test_the_result_of_a_run_holds_its_trials_and_its_best_answer():
    elites = corner_map([0.2, 0.9, 0.4])
    robot = _Scripted([0.3, 0.85, 0.1])
    run = experiments.run_method("mboa", elites, robot, AdaptationSettings(max_trials=3))
    result = AdaptationResult.of(run, elites, "leg-2", 4, Settings())
    assert (result.method, result.damage, result.seed, result.map_size) == ("mboa", "leg-2", 4, 3)
    assert result.iterations == len(result.trials) == len(run.trials)
    assert result.best_trial == run.best.index and result.best_performance == run.best.performance
    assert [t["index"] for t in result.trials] == list(range(1, result.iterations + 1))
    assert result.path == [[0.0, 0.0], [0.0, result.max_forward / 2], [0.0, result.max_forward]]
    assert AdaptationResult.from_json(result.to_json()) == result


@pytest.mark.parametrize(
    ("document", "message"),
    [
        ([1, 2], "is a JSON list, not an object"),
        (result_document(drop=("seed", "path")), "lacks seed, path"),
        (result_document(seed=True), "its seed is not an integer"),
        (result_document(map_seed="0"), "its map_seed is not an integer or null"),
        (result_document(best_valid=1), "its best_valid is not true or false"),
        (result_document(path=[[0.0]]), "its path is not a list of [x, y] pairs"),
        (result_document(trials=[1]), "its trials is not a list of mappings"),
        (result_document(fitness={"w_distance": 0.6}), "its fitness is not a mapping with a name"),
    ],
)
def test_a_malformed_document_is_refused_naming_the_file_and_the_fault(tmp_path, document, message):
    path = tmp_path / "result.json"
    path.write_text(json.dumps(document))
    with pytest.raises(ResultError, match=r"result\.json is not an adaptation result") as error:
        AdaptationResult.read(path)
    assert message in str(error.value)


def test_a_file_that_is_no_json_or_is_missing_is_refused(tmp_path):
    (tmp_path / "notes.json").write_text("not json")
    with pytest.raises(ResultError, match=r"notes\.json is not an adaptation result: it is not JSON"):
        AdaptationResult.read(tmp_path / "notes.json")
    with pytest.raises(ResultError, match=r"missing\.json is not an adaptation result: No such file"):
        AdaptationResult.read(tmp_path / "missing.json")
    assert AdaptationResult.from_dict(result_document()).to_dict() == result_document()
