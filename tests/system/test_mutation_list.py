"""benchmarks/mutations.py stays applicable: each breakage's text is in its file once, its tests exist."""

from pathlib import Path

import pytest
from helpers import load_benchmark

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def mutations():
    return load_benchmark("mutations", "mutations")


def test_every_mutation_applies_to_the_tree_and_names_existing_tests(mutations):
    assert len(mutations.MUTATIONS) >= 40
    assert len({m.name for m in mutations.MUTATIONS}) == len(mutations.MUTATIONS)
    for mutation in mutations.MUTATIONS:
        text = (ROOT / mutation.path).read_text()
        assert text.count(mutation.old) == 1, f"{mutation.name}: not found once in {mutation.path}"
        assert mutation.new != mutation.old, mutation.name
        for test in mutation.tests:
            assert (ROOT / "tests" / test.split("::")[0]).is_file(), f"{mutation.name}: no {test}"
    # The breakages reach beyond the package: the workflow's rules and scripts, the test fixtures.
    tops = {Path(m.path).parts[0] for m in mutations.MUTATIONS}
    assert {"src", "workflow", "tests"} <= tops
    assert any(m.path.startswith("workflow/scripts/") for m in mutations.MUTATIONS)


def test_the_checkout_is_copied_whole_less_environments_outputs_history_and_caches(mutations, tmp_path):
    source = tmp_path / "checkout"
    kept = [
        "Snakefile",
        "src/ite/cluster.py",
        "workflow/rules/common.smk",
        "workflow/scripts/experiments.py",
        "config/smoke.yaml",
        "tests/cluster/profile/config.yaml",
        "docs/results/claims.csv",  # only the top-level results/ is an output
        "tests/data/results/x.csv",
    ]
    left_out = [
        ".venv/bin/python",
        "results/maps/original/map.csv",
        ".snakemake/log/a.log",
        ".git/HEAD",
        "src/ite/__pycache__/cluster.cpython-312.pyc",
        "src/modified_ite.egg-info/PKG-INFO",
        ".pytest_cache/v/x",
        "tests/.hypothesis/examples/x",
    ]
    for name in kept + left_out:
        (source / name).parent.mkdir(parents=True, exist_ok=True)
        (source / name).write_text(name)
    target = tmp_path / "copy"
    mutations.copy_checkout(source, target)
    copied = sorted(str(p.relative_to(target)) for p in target.rglob("*") if p.is_file())
    assert copied == sorted(kept)
    assert (target / "docs/results/claims.csv").read_text() == "docs/results/claims.csv"
