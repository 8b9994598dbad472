"""The package's shape: no import cycle between its modules, no Snakemake inside."""

import ast
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "ite"
PHASES = ("sim", "qd", "adapt", "study", "figures")


def modules() -> set[str]:
    """Every module of the package by its full dotted name, read from the tree (subpackages too)."""
    found = set()
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        found.add(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return found


def _resolve(module: str, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".")[: -node.level] if not module.endswith("__init__") else module.split(".")
    return ".".join([*base, node.module] if node.module else base)


def import_graph() -> dict[str, set[str]]:
    """Module -> the package modules it imports, from every import statement (lazy ones too)."""
    known = modules()
    graph = {}
    for module in known:
        path = PACKAGE.parent.joinpath(*module.split("."))
        path = path / "__init__.py" if path.is_dir() else path.with_suffix(".py")
        targets = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                source = _resolve(module, node)
                for alias in node.names:
                    # "from ite.qd import maps" imports ite.qd.maps; "from ite.qd.maps import X" ite.qd.maps.
                    targets.add(f"{source}.{alias.name}" if f"{source}.{alias.name}" in known else source)
            elif isinstance(node, ast.Import):
                targets |= {alias.name for alias in node.names}
            elif isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "import_module":
                named = node.args[0] if node.args else None
                if isinstance(named, ast.Constant) and isinstance(named.value, str):
                    targets.add(named.value)
        graph[module] = {t for t in targets if t in known} - {module}
    return graph


def phase_of(module: str) -> int | None:
    """The index of the module's phase in ``ite.PHASES``; None for the package's top level."""
    parts = module.split(".")
    return list(PHASES).index(parts[1]) if len(parts) > 1 and parts[1] in PHASES else None


def test_the_tree_is_the_phases_and_every_module_is_read():
    known = modules()
    import ite

    assert tuple(ite.PHASES) == PHASES
    listed = {f"ite.{phase}.{name}" for phase, names in ite.PHASES.items() for name in names}
    in_phases = {m for m in known if phase_of(m) is not None and m.count(".") == 2}
    assert in_phases == listed, sorted(in_phases ^ listed)
    assert {f"ite.{phase}" for phase in PHASES} <= known
    assert {"ite", "ite.settings", "ite.cli", "ite.files", "ite.arrays"} <= known
    graph = import_graph()
    assert set(graph) == known
    # The graph is read, not assumed: a few edges every version has.
    assert "ite.qd.maps" in graph["ite.qd.map_build"] and "ite.adapt.gp" in graph["ite.adapt.mboa"]
    assert "ite.sim.simulation" in graph["ite.cli"] and "ite.figures.rendering" in graph["ite"]


def test_the_package_has_no_import_cycle():
    graph = import_graph()
    # The package's __init__ imports the GL backend choice first; a phase's
    # module importing ``ite`` itself is the package being loaded, not a loop.
    graph = {m: targets - {"ite"} for m, targets in graph.items()}
    state: dict[str, int] = {}

    def visit(module: str, trail: list[str]) -> None:
        state[module] = 1
        for target in sorted(graph[module]):
            assert state.get(target) != 1, "import cycle: " + " -> ".join([*trail, module, target])
            if target not in state:
                visit(target, [*trail, module])
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [])


def test_no_phase_imports_a_later_one_and_the_base_imports_no_phase():
    order = list(PHASES)
    for module, targets in import_graph().items():
        phase = phase_of(module)
        for target in targets:
            target_phase = phase_of(target)
            if target_phase is None:
                # Only the command line, the cluster check and the package's own
                # __init__ (the GL backend) may reach into the phases from the top level.
                continue
            if phase is None:
                top = ("ite", "ite.cli", "ite.cli_base", "ite.cli_maps", "ite.cluster")
                assert module in top, f"{module} imports {target}"
            else:
                later = f"{module} ({order[phase]}) imports {target} ({order[target_phase]})"
                assert target_phase <= phase, later
    assert "ite.sim.controller" not in import_graph()["ite.settings"]


def test_modules_stay_small():
    sizes = {str(p.relative_to(PACKAGE)): len(p.read_text().splitlines()) for p in PACKAGE.rglob("*.py")}
    assert max(sizes.values()) <= 650, sizes


def test_package_never_imports_snakemake():
    for path in PACKAGE.rglob("*.py"):
        assert not re.search(r"^\s*(import|from)\s+snakemake", path.read_text(), flags=re.M), path


def test_the_conda_environment_lists_every_runtime_dependency():
    import yaml

    root = PACKAGE.parents[1]
    # tomllib is Python 3.11+; the project supports 3.10, and this list is plain.
    block = re.search(r"^dependencies = \[(.*?)^\]", (root / "pyproject.toml").read_text(), re.M | re.S)
    requirements = re.findall(r'^\s*"([^"]+)"', block.group(1), re.M)

    def name(requirement: str) -> str:
        return re.split(r"[<>=!~ ]", requirement, maxsplit=1)[0].lower()

    needed = {name(r) for r in requirements} - {"snakemake"}  # it runs the jobs, not in them
    assert {"mujoco", "numpy", "imageio-ffmpeg"} <= needed
    environment = yaml.safe_load((root / "workflow" / "envs" / "ite.yaml").read_text())
    listed = set()
    for entry in environment["dependencies"]:
        for requirement in entry["pip"] if isinstance(entry, dict) else [entry]:
            listed.add(name(requirement).removesuffix("-base"))  # conda's matplotlib-base
    assert needed <= listed, sorted(needed - listed)


def test_no_benchmark_script_shadows_an_installed_module():
    # `python benchmarks/X.py` puts benchmarks/ first on sys.path: a script named like a
    # module another package tries to import (numba tries coverage, as the script
    # coverage.py was once named) is imported in its place.
    import importlib.machinery
    import sys

    root = PACKAGE.parents[1]
    path = [p for p in sys.path if "benchmarks" not in p]
    scripts = sorted((root / "benchmarks").glob("*.py"))
    assert scripts
    for script in scripts:
        found = importlib.machinery.PathFinder.find_spec(script.stem, path)
        assert found is None, f"benchmarks/{script.name} shadows the installed {found.origin}"
        # Modules a dependency imports when they are there, installed or not.
        assert script.stem not in ("coverage", "cloudpickle", "tbb"), f"numba would import {script.name}"
    assert importlib.machinery.PathFinder.find_spec("numpy", path) is not None  # the check can see one
