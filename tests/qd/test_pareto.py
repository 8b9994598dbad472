"""The Pareto map (ite.qd.pareto): fronts, the cap, selection, the file, builds and resumes."""

import numpy as np
import pytest
from helpers import killed_and_resumed, quick
from hypothesis import given, settings
from hypothesis import strategies as st

from ite.qd import maps, pareto, pareto_maps
from ite.qd.map_build import build_map
from ite.qd.pareto import ParetoMapElites
from ite.settings import MapElitesSettings, Settings
from ite.sim.controller import n_params


def brute_force_front(cells, points, birth):
    """Rows no other row of the cell beats, by two loops (the definition, independent of the code)."""
    keep = []
    for i in range(len(cells)):
        beaten = False
        for j in range(len(cells)):
            if i == j or cells[i] != cells[j]:
                continue
            at_least = all(points[j][k] >= points[i][k] for k in range(points.shape[1]))
            better = any(points[j][k] > points[i][k] for k in range(points.shape[1]))
            if at_least and (better or birth[j] < birth[i]):
                beaten = True
        keep.append(not beaten)
    return np.array(keep)


def test_a_member_is_beaten_when_another_of_its_cell_is_as_good_everywhere_and_better_or_older():
    cells = np.array([0, 0, 0, 0, 1])
    points = np.array(
        [
            [1.0, 1.0, -1.0],  # beaten by row 1 (better y_T, equal elsewhere)
            [2.0, 1.0, -1.0],
            [0.0, 3.0, -2.0],  # best max_forward: on the front
            [0.0, 3.0, -2.0],  # an exact tie of row 2, younger: out
            [0.0, 0.0, 0.0],  # alone in cell 1, though row 1 beats it
        ]
    )
    birth = np.array([0, 1, 2, 3, 4])
    assert pareto.beaten_in_cell(cells, points, birth).tolist() == [True, False, False, True, False]


grid_points = st.integers(1, 40).flatmap(
    lambda n: st.tuples(
        st.lists(st.integers(0, 3), min_size=n, max_size=n),
        st.lists(
            st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 0)), min_size=n, max_size=n
        ),
        st.permutations(list(range(n))),
    )
)


@settings(max_examples=150, deadline=None)
@given(grid_points)
def test_the_vectorised_front_is_the_definition(data):
    cells, points, birth = (np.array(x) for x in data)
    points = points.astype(float)
    expected = brute_force_front(cells, points, birth)
    assert (~pareto.beaten_in_cell(cells, points, birth)).tolist() == expected.tolist()


members = st.integers(pareto.FRONT_CAP + 1, 120).flatmap(
    lambda n: st.tuples(
        st.lists(
            st.tuples(
                st.floats(-1, 3, allow_nan=False),
                st.floats(-1, 3, allow_nan=False),
                st.floats(0, 0.05, allow_nan=False),
            ),
            min_size=n,
            max_size=n,
        ),
        st.lists(st.floats(0, pareto.LAMBDA_MAX), min_size=1, max_size=20),
    )
)


@settings(max_examples=150, deadline=None)
@given(members)
def test_pruning_never_loses_the_best_for_the_original_fitness_nor_for_eq7_up_to_lambda_1000(data):
    measures, lambdas = np.array(data[0]), np.array(data[1] + [0.0, pareto.LAMBDA_MAX])
    birth = np.arange(len(measures))[::-1].copy()
    keep = pareto.prune(measures, birth)
    assert keep.sum() == max(pareto.FRONT_CAP, pareto.protected_members(measures, birth).sum())
    assert measures[keep, 0].max() == measures[:, 0].max()
    for lam in lambdas:
        value = measures[:, 1] - lam * measures[:, 2]
        best_kept = value[keep].max()
        assert best_kept >= value.max() - 1e-12 * (1 + abs(value.max())), lam


def test_eq7_maximisers_walk_the_hull_from_the_farthest_to_the_straightest():
    # (max_forward, lateral variance): the hull vertices are 0 (lambda 0 .. 10),
    # 2 (10 .. 100) and 3 (100 ..); 1 lies below the hull, 4 is beaten by 3 everywhere.
    y = np.array([2.0, 1.4, 1.5, 0.5, 0.4])
    v = np.array([0.10, 0.06, 0.05, 0.04, 0.04])
    assert pareto.eq7_maximisers(y, v, 1000.0).tolist() == [0, 2, 3]
    assert pareto.eq7_maximisers(y, v, 50.0).tolist() == [0, 2]
    assert pareto.eq7_maximisers(y, v, 5.0).tolist() == [0]


def test_only_a_controller_that_walks_forward_at_some_time_enters_under_the_zero_null_performance():
    measures = np.array([[-0.1, 0.2, 0.0], [-0.1, 0.0, 0.0], [0.3, np.nan, 0.0]])
    valid = np.array([True, True, True])
    assert pareto.eligible_members(measures, valid, "zero").tolist() == [True, False, False]
    assert pareto.eligible_members(measures, valid, "empty").tolist() == [True, True, False]


def _archive(**options):
    return ParetoMapElites(0, Settings(map_elites=MapElitesSettings(**options)))


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 60), st.integers(0, 2**32 - 1))
def test_a_batch_inserted_at_once_is_the_batch_inserted_one_by_one(n, seed):
    rng = np.random.default_rng(seed)
    k = n_params(Settings().simulation.layout)
    params = rng.integers(0, 21, size=(n, k)) * 0.05
    descriptor = rng.choice([0.0, 1.0], size=(n, 6))
    descriptor[:, 2:] = 0.0  # four cells at most, so that fronts meet
    measures = np.column_stack([rng.integers(-2, 3, n), rng.integers(-2, 3, n), rng.integers(0, 3, n)]) * 0.5
    valid = rng.random(n) > 0.1
    at_once, one_by_one = _archive(), _archive()
    at_once.insert(params, descriptor, valid, measures, np.arange(n))
    for i in range(n):
        one_by_one.insert(
            params[i : i + 1], descriptor[i : i + 1], valid[i : i + 1], measures[i : i + 1], [i]
        )
    a, b = at_once.members(), one_by_one.members()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])


def test_a_parent_is_a_uniform_cell_then_a_uniform_member():
    archive = _archive(random_init=0)
    k = archive.n_params
    # Cell A holds one member, of all-zero parameters; cell B nine, of all-one parameters.
    params = np.vstack([np.zeros(k), np.ones((9, k))])
    descriptor = np.vstack([np.zeros(6), np.ones((9, 6))])
    measures = np.column_stack([np.zeros(10), np.zeros(10), np.zeros(10)])
    measures[1:, 0] = np.arange(9)  # B's nine trade y_T for max_forward: a front of nine
    measures[1:, 1] = -np.arange(9)
    archive.insert(params, descriptor, np.ones(10, bool), measures, np.arange(10))
    assert len(archive.members()["cell"]) == 10
    # Evaluation 0 is the tripod; with no random start every later one is a mutant.
    children = archive.ask(4001)[1:]
    from_a = np.mean(children.sum(axis=1) <= 1.0 + 1e-9)
    # One of two cells (0.5), not one of ten members (0.1): 4000 draws put it within 0.05.
    assert abs(from_a - 0.5) < 0.05


def _tiny_pareto(tmp_path, name="pareto", evaluations=400):
    return build_map("pareto", evaluations, 3, tmp_path / name, quick(), threads=2, progress=False)


def test_a_pareto_build_holds_fronts_in_cells_of_their_descriptors_and_reads_back(tmp_path):
    frame = _tiny_pareto(tmp_path)
    back = pareto_maps.load_pareto(tmp_path / "pareto")
    assert back.attrs["checksum"] == frame.attrs["checksum"]
    assert back.attrs["fitness"] == "pareto" and back.attrs["front_cap"] == pareto.FRONT_CAP
    assert len(back) == back.attrs["elites"] > back.attrs["cells"] > 0
    members = pareto_maps.frame_members(back)
    points = pareto.objectives(members["measures"])
    assert not pareto.beaten_in_cell(members["cell"], points, members["birth"]).any()
    assert members["birth"].max() < 400
    # The log records members and the share of occupied cells.
    log = (tmp_path / "pareto" / maps.LOG_FILE).read_text().splitlines()
    assert log[-1].split(",")[2] == str(len(back))


def test_each_kind_refuses_to_be_read_as_the_other(tmp_path):
    _tiny_pareto(tmp_path)
    build_map("original", 100, 3, tmp_path / "plain", quick(), progress=False)
    with pytest.raises(maps.MapError, match=r"holds a Pareto map.*not a map of one fitness"):
        maps.load_map(tmp_path / "pareto")
    with pytest.raises(maps.MapError, match="not a Pareto map but a map of one fitness"):
        pareto_maps.load_pareto(tmp_path / "plain")


def test_a_damaged_pareto_map_is_refused(tmp_path):
    _tiny_pareto(tmp_path)
    path = tmp_path / "pareto" / maps.MAP_FILE
    raw = path.read_bytes()
    path.write_bytes(raw.replace(b",0,", b",1,", 1))
    with pytest.raises(maps.MapError, match="damaged"):
        pareto_maps.load_pareto(path)


def test_a_pareto_map_whose_member_is_beaten_is_refused_though_its_checksum_holds(tmp_path):
    frame = _tiny_pareto(tmp_path)
    rows = frame.groupby("cell").filter(lambda cell: len(cell) >= 2).index
    assert len(rows), "the tiny build should have a cell of two members"
    broken = frame.copy()
    first, second = rows[0], rows[1]
    for column in maps.MEASURE_COLUMNS:
        broken.loc[second, column] = broken.loc[first, column]
    broken.loc[second, "forward_distance"] -= 1.0
    broken.attrs = dict(frame.attrs)
    pareto_maps.save_pareto(broken, tmp_path / "broken.csv")
    with pytest.raises(maps.MapError, match="beaten by another of its cell"):
        pareto_maps.load_pareto(tmp_path / "broken.csv")


def test_a_pareto_build_resumed_after_sigkill_ends_with_the_same_bytes(tmp_path):
    reference = tmp_path / "reference"
    build_map("pareto", 800, 4, reference, quick(), threads=1, progress=False)
    out, _, _ = killed_and_resumed(tmp_path, "pareto", 800, 4)
    assert (out / maps.MAP_FILE).read_bytes() == (reference / maps.MAP_FILE).read_bytes()
