"""benchmarks/mutations.py stays applicable: each breakage's text is in its module once, its tests exist."""

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_every_mutation_applies_to_the_tree_and_names_existing_tests():
    spec = importlib.util.spec_from_file_location("mutations", ROOT / "benchmarks" / "mutations.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["mutations"] = module
    try:
        spec.loader.exec_module(module)
    finally:
        del sys.modules["mutations"]
    assert len(module.MUTATIONS) >= 16
    for mutation in module.MUTATIONS:
        text = (ROOT / "src" / "ite" / mutation.module).read_text()
        assert text.count(mutation.old) == 1, f"{mutation.name}: not found once in {mutation.module}"
        for test in mutation.tests:
            assert (ROOT / "tests" / test.split("::")[0]).is_file(), f"{mutation.name}: no {test}"
