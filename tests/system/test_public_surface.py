"""The package's public surface: ``ite.__all__``, the former module paths, the names the docs promise."""

import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

import ite

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")), ROOT / "config" / "README.md"]


def test_every_public_name_resolves_from_ite_and_is_the_defining_modules():
    for name in ite.__all__:
        value = getattr(ite, name)
        home = importlib.import_module(ite._PUBLIC[name])
        assert value is getattr(home, name), name
    assert sorted(ite.__all__) == ite.__all__ and len(set(ite.__all__)) == len(ite.__all__)
    with pytest.raises(AttributeError, match="no_such_name"):
        _ = ite.no_such_name


def test_the_former_module_paths_still_import_with_every_name_they_offered():
    import ite.map_elites as old_map_elites
    import ite.mboa as old_mboa
    from ite.maps import MAP_FILE, load_map, save_map  # the spellings of the README and the notes

    from ite.adapt import experiments, gp
    from ite.qd import checkpoint, map_build, maps
    from ite.qd.map_elites import MapElites

    assert (load_map, save_map, MAP_FILE) == (maps.load_map, maps.save_map, maps.MAP_FILE)
    assert old_map_elites.MapElites is MapElites
    # Names that had moved out of a module before the split are still offered there.
    assert old_map_elites.load_map is maps.load_map and old_map_elites.build_map is map_build.build_map
    assert old_map_elites.checkpoint_dir is checkpoint.checkpoint_dir
    assert old_mboa.gp_posterior is gp.gp_posterior and old_mboa.Matern52 is gp.Matern52
    assert old_mboa.run_experiment is experiments.run_experiment and old_mboa.METHODS == experiments.METHODS
    design = importlib.import_module("ite.study.design")
    assert all(getattr(ite.study, name) is getattr(design, name) for name in ite.study._DESIGN)
    with pytest.raises(AttributeError, match=r"'ite\.study' has no attribute 're'"):
        _ = ite.study.re
    with pytest.raises(AttributeError, match=r"ite\.mboa.*no_such_name"):
        _ = old_mboa.no_such_name
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("ite.no_such_module")
    for former, home in ite.FORMER_MODULES.items():
        if former != "ite.warp_backend":  # importing it is the check that MuJoCo Warp is installed
            assert importlib.import_module(former).home == home


def _promised_names() -> set[str]:
    """Every dotted ``ite.`` name the docs write in backticks."""
    names = set()
    for path in DOCS:
        for match in re.finditer(r"`(ite(?:\.[A-Za-z_][A-Za-z0-9_]*)+)", path.read_text()):
            names.add(match.group(1))
    return names


def test_every_name_the_docs_promise_resolves():
    promised = _promised_names()
    assert {"ite.qd.maps.load_map", "ite.study.design.plan"} <= promised
    for dotted in sorted(promised):
        parts = dotted.split(".")
        # The longest importable prefix, then attributes.
        for cut in range(len(parts), 0, -1):
            try:
                value = importlib.import_module(".".join(parts[:cut]))
                break
            except ModuleNotFoundError:
                continue
        for attribute in parts[cut:]:
            assert hasattr(value, attribute), f"{dotted} (from {DOCS}) does not resolve at {attribute}"
            value = getattr(value, attribute)


def test_importing_the_package_and_its_phases_stays_light():
    # The GL backend is chosen before mujoco's first import; ribs and matplotlib load when first used.
    code = (
        "import sys, ite, ite.sim, ite.qd, ite.adapt, ite.study, ite.figures; "
        "print(sorted(m for m in ('mujoco', 'ribs', 'matplotlib', 'pandas') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_every_ite_name_of_the_python_and_extending_pages_imports_from_ite():
    # What a reader of these two pages writes as ite.<name> must be on the public surface.
    pages = [ROOT / "docs" / "python.md", ROOT / "docs" / "extending.md"]
    used = {m[1] for page in pages for m in re.finditer(r"\bite\.([A-Za-z_][A-Za-z0-9_]*)", page.read_text())}
    assert {"build_map", "score", "FitnessSettings", "FitnessFunctionError"} <= used
    for name in sorted(used):
        if name.startswith("__") or name in ite.PHASES:
            continue  # ite.__all__ itself, and ite.sim, the phase a page points into
        assert name in ite.__all__, f"ite.{name} is used by the docs but not in ite.__all__"
        namespace = {}
        exec(f"from ite import {name}", namespace)
        assert namespace[name] is getattr(ite, name)
