"""maps: {source: pareto} through the workflow: one Pareto map per seed, built once, both maps extracted."""

import pytest
from conftest import ROOT, SMOKE, job_counts, snakemake

from ite.qd import maps, pareto_maps
from ite.settings import read_config
from ite.study import design

PARETO = ROOT / "tests" / "data" / "pareto-maps.yaml"


@pytest.fixture(scope="module")
def extracted(tmp_path_factory):
    """The workflow run up to the extracted maps of tests/data/pareto-maps.yaml; (workdir, plan, output)."""
    work = tmp_path_factory.mktemp("pareto-workflow")
    config = {**read_config(SMOKE), **read_config(PARETO)}
    study = design.plan({"variants": ["original", "modified"], "map_seed": 0, **config})
    targets = [spec.path for spec in study.maps.values() if spec.source is not None]
    result = snakemake(work, "--configfile", str(SMOKE), str(PARETO), "--cores", "2", *targets, check=False)
    assert result.returncode == 0, result.stderr[-4000:]
    return work, study, result.stderr


def test_each_seed_builds_one_pareto_map_and_extracts_both_variants_from_it(extracted):
    work, study, output = extracted
    assert job_counts(output) == {"build_map": 2, "extract_map": 4, "total": 6}
    for spec in study.maps.values():
        if spec.source is None:
            continue
        frame = maps.load_map(work / spec.path, identity=spec.identity)
        source = pareto_maps.load_pareto(work / study.maps[spec.source].path)
        assert frame.attrs["source"] == spec.source and source.attrs["seed"] == spec.seed
        assert (work / spec.directory / maps.LOG_FILE).read_bytes() == (
            work / study.maps[spec.source].directory / maps.LOG_FILE
        ).read_bytes()


def test_the_adaptation_jobs_read_the_extracted_maps(extracted):
    work = extracted[0]
    dry = snakemake(work, "--configfile", str(SMOKE), str(PARETO), "-n", "--cores", "2")
    counts = job_counts(dry.stdout + dry.stderr)
    # Nothing is built or extracted again; each map seed's two arms adapt.
    assert "build_map" not in counts and "extract_map" not in counts
    assert counts["adapt"] == 4


def test_a_run_that_may_build_nothing_names_the_pareto_maps_it_lacks():
    config = {**read_config(SMOKE), **read_config(PARETO), "variants": ["original", "modified"]}
    config["map_seed"] = 0
    words = design.unavailable_maps(design.plan(config), set(), lambda spec: False)
    assert words == "base (map seeds 0-1) lacks pareto seed 0, pareto seed 1"
