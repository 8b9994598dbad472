"""The package's shape: no import cycle between its modules, no Snakemake inside."""

import ast
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "ite"


def import_graph() -> dict[str, set[str]]:
    """Module -> the package modules it imports, from every import statement (lazy ones too)."""
    modules = {p.stem for p in PACKAGE.glob("*.py")} - {"__init__"}
    graph = {}
    for module in modules:
        tree = ast.parse((PACKAGE / f"{module}.py").read_text())
        targets = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module:
                if node.module == "ite":
                    targets |= {alias.name for alias in node.names}
                elif node.module.startswith("ite."):
                    targets.add(node.module.split(".")[1])
            elif isinstance(node, ast.Import):
                targets |= {a.name.split(".")[1] for a in node.names if a.name.startswith("ite.")}
        graph[module] = (targets & modules) - {module}
    return graph


def test_the_package_has_no_import_cycle():
    graph = import_graph()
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
    assert {"maps", "map_elites", "checkpoint", "map_build", "gp", "mboa", "experiments"} <= set(graph)


def test_modules_stay_small():
    sizes = {p.name: len(p.read_text().splitlines()) for p in PACKAGE.glob("*.py")}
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
