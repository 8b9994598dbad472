"""Modified IT&E: Intelligent Trial and Error with a path-aware fitness, on a MuJoCo hexapod.

A replication of A. Albadin, C. Albitar and A. Jafar, "Modified IT and E
Algorithm for Mobile Robot Self-Adaptation to Failure", Journal of Global
Research in Computer Sciences 13(1), 2022, doi:10.4172/2229-371X.13.1.005.

The package follows the method. Each phase is a subpackage that imports
only the phases before it (``tests/system/test_architecture.py`` holds it):

``ite.sim``
    The robot, its controller (eq 9), one evaluation, its descriptor (eq 10)
    and the two fitness functions (eq 7-8).
``ite.qd``
    MAP-Elites and the behaviour-performance map it fills: the map file,
    checkpoints, the build loop, a map's identity, shipped maps; the Pareto
    map that serves every fitness, and the maps extracted from it.
``ite.adapt``
    M-BOA after damage: the Gaussian process whose prior mean is the map,
    acquisition, stopping, one experiment and its result document.
``ite.study``
    The study's design (scenarios, which maps), its statistics and the
    verdict on the paper's claims.
``ite.figures``
    The paper's figures, the robustness figures, videos and offscreen
    rendering.

Below them sit ``settings`` (the typed config), ``files``, ``arrays`` and,
above them all, ``cli`` (with ``cli_base`` and ``cli_maps``) and ``cluster``. The names of :data:`__all__` are
the public surface, importable from ``ite`` itself and loaded on first use
(ribs and matplotlib take seconds). The modules that lived at the top of
the package before it was split by phase (``ite.maps``, ``ite.mboa``, ...)
still import, and still offer every public name they offered then.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import types
from typing import Any

from ite.figures import rendering as _rendering

__version__ = "0.1.0"

# Before any module of the package imports mujoco, which reads MUJOCO_GL once.
_rendering.CHOICE = _rendering.select_backend()

#: The phases in the order they may import one another, each with its modules.
PHASES: dict[str, tuple[str, ...]] = {
    "sim": ("behaviour", "controller", "evaluation", "fitness", "robot", "simulation", "warp_backend"),
    "qd": (
        "checkpoint",
        "elites",
        "extraction",
        "identity",
        "map_build",
        "map_elites",
        "maps",
        "pareto",
        "pareto_maps",
        "shipped",
    ),
    "adapt": ("experiments", "gp", "mboa", "result"),
    "study": (
        "analysis",
        "claims",
        "design",
        "inference",
        "map_comparison",
        "map_sharing",
        "robustness",
        "sources",
        "sweep",
        "verdict",
    ),
    "figures": (
        "captions",
        "panels",
        "plots",
        "plots_robustness",
        "plots_sources",
        "plots_supplementary",
        "plots_sweep",
        "rendering",
        "video",
    ),
}

_SURFACE: dict[str, tuple[str, ...]] = {
    "ite.settings": (
        "AdaptationSettings",
        "ConfigError",
        "FitnessSettings",
        "MapElitesSettings",
        "RealityGap",
        "Settings",
        "SimulationSettings",
        "load_settings",
        "read_config",
    ),
    "ite.sim.behaviour": ("descriptor", "forward_distance", "lateral_variance", "max_forward"),
    "ite.sim.controller": ("check_params", "joint_targets", "random_gaits", "tripod"),
    "ite.sim.evaluation": ("Evaluation", "Status"),
    "ite.sim.fitness": ("FitnessFunctionError", "score"),
    "ite.sim.robot": ("build_model", "parse_damage"),
    "ite.sim.simulation": ("Evaluator", "make_evaluator"),
    "ite.qd.checkpoint": (
        "CHECKPOINT_FILE",
        "LOCK_FILE",
        "checkpoint_dir",
        "read_checkpoint",
        "write_checkpoint",
    ),
    "ite.qd.elites": ("ElitesMap", "load_elites", "map_fitness"),
    "ite.qd.extraction": ("ExtractionError", "extract_map", "write_extracted_map"),
    "ite.qd.pareto": ("ParetoMapElites",),
    "ite.qd.pareto_maps": ("load_pareto",),
    "ite.qd.identity": ("MapIdentity",),
    "ite.qd.shipped": ("shipped_map",),
    "ite.qd.map_build": ("build_map", "upgrade_map"),
    "ite.qd.map_elites": ("MapElites", "Origin"),
    "ite.qd.maps": (
        "CENTRES",
        "FORMAT_VERSION",
        "LOG_COLUMNS",
        "LOG_FILE",
        "MAP_FILE",
        "MapError",
        "cell_bins",
        "cell_index",
        "check_compatible",
        "is_map_file",
        "load_map",
        "map_metadata",
        "save_map",
    ),
    "ite.adapt.gp": ("GaussianProcess", "MapPrior", "Matern52", "gp_posterior"),
    "ite.adapt.mboa": ("UCB", "Adaptation", "MaxTrials", "RandomElites", "RatioStop"),
    "ite.adapt.experiments": (
        "METHODS",
        "RANDOM_MAP_STREAM",
        "DamagedRobot",
        "experiment_document",
        "result_document",
        "run_experiment",
        "run_method",
        "single_trial",
    ),
    "ite.adapt.result": ("AdaptationResult", "ResultError"),
    "ite.study.design": ("layer", "plan"),
    "ite.study.inference": ("holm", "map_interval", "within_map_interval"),
    "ite.study.claims": ("assess",),
    "ite.study.sweep": ("lambda_star", "penalty_points"),
    "ite.figures.plots": ("plot_map", "plot_maps"),
}

#: Public name -> the module that defines it.
_PUBLIC: dict[str, str] = {name: module for module, names in _SURFACE.items() for name in names}

__all__ = sorted(_PUBLIC)

#: Former top-level module -> where it lives now. ``design``, ``elites``, ``result``,
#: ``sweep``, ``captions``, ``plots_sweep``, ``extraction``, ``pareto``, ``pareto_maps``, ``map_comparison``,
#: ``map_sharing``, ``sources`` and ``plots_sources`` are new; the
#: former ``ite.study`` is the study phase, which offers its names.
FORMER_MODULES: dict[str, str] = {
    f"ite.{module}": f"ite.{phase}.{module}"
    for phase, modules in PHASES.items()
    for module in modules
    if module
    not in (
        "design",
        "elites",
        "result",
        "sweep",
        "captions",
        "plots_sweep",
        "extraction",
        "pareto",
        "pareto_maps",
        "map_comparison",
        "map_sharing",
        "sources",
        "plots_sources",
    )
}


def __getattr__(name: str) -> Any:
    if name in _PUBLIC:
        return getattr(importlib.import_module(_PUBLIC[name]), name)
    if name in PHASES or f"ite.{name}" in FORMER_MODULES:
        return importlib.import_module(f"ite.{name}")
    raise AttributeError(f"module 'ite' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


class _FormerModule(types.ModuleType):
    """A former module path: its names come from the module now there, then from :data:`__all__`.

    The second lookup keeps working the names that once moved out of a
    module and were still offered there (``ite.map_elites.load_map``,
    ``ite.mboa.gp_posterior``).
    """

    def __init__(self, name: str, home: str) -> None:
        super().__init__(name, f"Former path of {home}.")
        self.home = home

    def __getattr__(self, name: str) -> Any:
        module = importlib.import_module(self.home)
        if hasattr(module, name):
            return getattr(module, name)
        if name in _PUBLIC:
            return __getattr__(name)
        raise AttributeError(f"module {self.__name__!r} (now {self.home!r}) has no attribute {name!r}")


class _FormerModuleFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Answers imports of :data:`FORMER_MODULES` that no file answers any more."""

    def find_spec(self, fullname: str, path: Any = None, target: Any = None) -> Any:
        if fullname not in FORMER_MODULES:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec: Any) -> types.ModuleType:
        return _FormerModule(spec.name, FORMER_MODULES[spec.name])

    def exec_module(self, module: types.ModuleType) -> None:
        """Nothing to run: the module resolves its names on first use."""


if not any(isinstance(finder, _FormerModuleFinder) for finder in sys.meta_path):
    sys.meta_path.append(_FormerModuleFinder())
