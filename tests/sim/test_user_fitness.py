"""A user's own fitness function in the modified arm: its lookup, its checks, its identity, its routing."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import quick

import ite
from ite.qd.identity import MapIdentity
from ite.qd.maps import MAP_FILE, read_map_file
from ite.settings import ConfigError, FitnessSettings, Settings
from ite.sim import fitness
from ite.sim.fitness import FitnessFunctionError

FILE = Path(__file__).with_name("fitness_functions.py")


def spec(name: str) -> str:
    """``fitness_functions.py:name`` by absolute path, so that no working directory matters."""
    return f"{FILE}:{name}"


def user(name: str, **params) -> FitnessSettings:
    return FitnessSettings(function=spec(name), params=params, version="1")


@pytest.fixture()
def paths():
    rng = np.random.default_rng(0)
    return np.cumsum(rng.normal(0, 0.01, (3, 4, 100, 2)), axis=-2)


def test_a_user_function_scores_the_modified_arm_only(paths):
    settings = user("eq7", w_distance=1.0, w_variance=0.0)
    assert np.array_equal(fitness.score("modified", paths, settings), np.max(paths[..., 1], axis=-1))
    # The original arm is y_T, in the length unit, whatever the function.
    assert np.array_equal(fitness.score("original", paths, settings), paths[..., -1, 1])
    assert fitness.score("modified", paths, settings).shape == (3, 4)


def test_a_user_function_sees_metres_and_its_value_is_used_as_it_is(paths):
    metres = fitness.score("modified", paths, user("eq7"))
    centimetres = FitnessSettings(length_unit="cm", function=spec("eq7"), params={}, version="1")
    assert np.array_equal(fitness.score("modified", paths, centimetres), metres)


def test_a_dotted_module_on_sys_path_is_found(paths):
    settings = FitnessSettings(function="ite.sim.fitness:modified", params={"w_variance": 0.1}, version="1")
    expected = fitness.modified(paths, 0.6, 0.1)
    assert np.array_equal(fitness.score("modified", paths, settings), expected)


@pytest.mark.parametrize(
    ("function", "message"),
    [
        ("no_such_module_of_anyones:f", r"module 'no_such_module_of_anyones' cannot be imported"),
        ("ite.sim.fitness:no_such_function", r"has no attribute 'no_such_function'"),
        ("no/such/file.py:f", r"no file .*no/such/file\.py"),
        (f"{FILE}:missing", r"has no attribute 'missing'"),
        (f"{FILE}:not_a_function", r"'not_a_function' is not callable"),
    ],
)
def test_a_function_that_cannot_be_imported_is_named(function, message, paths):
    settings = FitnessSettings(function=function, params={}, version="1")
    with pytest.raises(FitnessFunctionError, match=message) as error:
        fitness.score("modified", paths, settings)
    assert repr(function) in str(error.value)


@pytest.mark.parametrize(
    ("name", "params", "message"),
    [
        ("one_value", {}, r"returned shape \(1,\) for paths of shape \(3, 4, 100, 2\): .*shape \(3, 4\)"),
        ("nan", {}, r"returned 3 NaN or infinite values of 12"),
        ("infinite", {}, r"returned 12 NaN or infinite values of 12"),
        ("drifting", {}, r"is not deterministic: two calls on the same paths gave 12 different values"),
        ("raises", {"weight": 2}, r"raised RuntimeError\('weight 2 is too heavy'\)"),
    ],
)
def test_a_function_whose_values_cannot_be_used_is_named(name, params, message, paths):
    with pytest.raises(FitnessFunctionError, match=message) as error:
        fitness.score("modified", paths, user(name, **params))
    assert spec(name) in str(error.value)


@pytest.mark.parametrize(
    ("keys", "message"),
    [
        ({"params": [1, 2]}, r"fitness\.params of fitness function '.*' must be a mapping"),
        ({"params": {1: 2}}, r"fitness\.params of fitness function '.*': key 1 is not a string"),
        ({"params": {"w": float("nan")}}, r"must hold finite numbers"),
        ({"version": None}, r"fitness\.version of fitness function '.*' is missing"),
        ({"version": 1}, r"fitness\.version of fitness function '.*' must be a string, got 1"),
    ],
)
def test_params_and_version_are_checked_naming_the_function(keys, message):
    settings = {"function": "mine.fitness:f", "params": {}, "version": "1"} | keys
    with pytest.raises(ConfigError, match=message) as error:
        Settings.from_mapping({"fitness": settings})
    assert "'mine.fitness:f'" in str(error.value)


def test_params_or_a_version_without_a_function_and_a_bad_name_are_refused():
    with pytest.raises(ConfigError, match=r"fitness\.params is given without fitness\.function"):
        FitnessSettings(params={"w": 1})
    with pytest.raises(ConfigError, match=r"fitness\.version is given without fitness\.function"):
        FitnessSettings(version="1")
    with pytest.raises(ConfigError, match=r"fitness\.function must be 'module:attribute'.*got 'heading'"):
        FitnessSettings(function="heading", version="1")


def identity(settings: FitnessSettings, variant: str = "modified") -> MapIdentity:
    return MapIdentity.of(Settings(fitness=settings), variant, 0)


def test_the_identity_records_the_function_its_params_and_version():
    one = identity(FitnessSettings(function="mine.fitness:f", params={"a": 1, "b": [2]}, version="1"))
    same = identity(FitnessSettings(function="mine.fitness:f", params={"b": [2], "a": 1}, version="1"))
    assert one.digest == same.digest and one == same and hash(one) == hash(same)
    assert one.as_dict()["fitness"] == {
        "w_distance": 0.6,
        "w_variance": 0.4,
        "length_unit": "m",
        "function": "mine.fitness:f",
        "params": {"a": 1, "b": [2]},
        "version": "1",
    }
    others = [
        FitnessSettings(function="mine.fitness:f", params={"a": 1, "b": [2]}, version="2"),
        FitnessSettings(function="mine.fitness:f", params={"a": 2, "b": [2]}, version="1"),
        FitnessSettings(function="mine.fitness:g", params={"a": 1, "b": [2]}, version="1"),
        FitnessSettings(),
    ]
    assert len({one.digest, *(identity(other).digest for other in others)}) == 5
    assert MapIdentity.from_dict(one.as_dict()) == one


def test_without_a_function_the_identity_is_the_old_one():
    # The digests tests/study/test_study.py pins, which the shipped maps are found by.
    assert "function" not in identity(FitnessSettings()).as_dict()["fitness"]
    assert identity(FitnessSettings()).name() == "modified-seed0-" + identity(FitnessSettings()).digest
    assert MapIdentity.of(Settings(), "modified", 1).name() == "modified-seed1-d67268d6e1a04eb3"
    # The original arm ignores the function: its maps are shared with eq 7's studies.
    mine = FitnessSettings(function="mine.fitness:f", version="1")
    assert identity(mine, "original") == identity(FitnessSettings(), "original")
    assert Settings(fitness=mine).as_dict()["fitness"]["function"] == "mine.fitness:f"
    assert "function" not in Settings().as_dict()["fitness"]


def tiny(fitness: FitnessSettings | None = None, **map_elites) -> Settings:
    """:func:`helpers.quick`'s 1 s walks and small batches, with ``fitness``."""
    base = quick(**map_elites)
    return Settings(
        simulation=base.simulation, map_elites=base.map_elites, fitness=fitness or FitnessSettings()
    )


@pytest.fixture(scope="module")
def eq7_maps(tmp_path_factory):
    """A 300-evaluation modified map with eq 7, and the same with a user's function of eq 7's formula."""
    root = tmp_path_factory.mktemp("user-fitness")
    built = {}
    for name, settings in (("eq7", tiny()), ("user", tiny(user("eq7")))):
        built[name] = (root / name, ite.build_map("modified", 300, 2, root / name, settings, progress=False))
    return built


def test_a_user_function_of_eq_7s_formula_gives_eq_7s_map(eq7_maps):
    (_, eq7), (path, mine) = eq7_maps["eq7"], eq7_maps["user"]
    pd.testing.assert_frame_equal(mine, eq7, check_like=False)
    _, _, metadata, _ = read_map_file(path / MAP_FILE)
    assert metadata["fitness_function"] == {"name": spec("eq7"), "params": {}, "version": "1"}
    assert MapIdentity.from_metadata(metadata) == MapIdentity.of(
        tiny(user("eq7"), evaluations=300), "modified", 2
    )
    elites = ite.load_elites(path, quick(), user("eq7"))
    assert elites.fitness_settings.function == spec("eq7")
    with pytest.raises(ite.MapError, match="serves only its own weights and unit"):
        ite.load_elites(path, quick(), FitnessSettings())


def test_a_bad_function_fails_at_the_first_batch_and_writes_no_map(tmp_path):
    settings = tiny(user("nan"))
    with pytest.raises(FitnessFunctionError, match=r"fitness_functions\.py:nan' returned"):
        ite.build_map("modified", 300, 0, tmp_path / "map", settings, progress=False)
    assert not (tmp_path / "map" / MAP_FILE).exists()
    missing = Settings(fitness=FitnessSettings(function="no_such_module_of_anyones:f", version="1"))
    with pytest.raises(FitnessFunctionError, match="no_such_module_of_anyones"):
        ite.build_map("modified", 300, 0, tmp_path / "other", missing, progress=False)
    assert not (tmp_path / "other").exists()


def test_gp_units_do_not_rescale_a_user_function():
    from ite.adapt.experiments import gp_scale
    from ite.settings import AdaptationSettings

    centimetres = FitnessSettings(length_unit="cm", function=spec("eq7"), version="1")
    assert gp_scale(AdaptationSettings(gp_units="metres"), centimetres) == 1.0
    assert gp_scale(AdaptationSettings(gp_units="metres"), FitnessSettings(length_unit="cm")) == 100.0
