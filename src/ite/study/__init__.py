"""The study: its design, its statistics and the verdict on the paper's claims.

Modules: ``design`` (scenarios and the maps they need), ``analysis``
(per-experiment summary and statistics), ``inference`` (map-level and
within-map intervals), ``claims`` and ``verdict`` (the claims assessed and
written), ``robustness`` (the scenarios compared).

The names of ``design`` are offered here too (``ite.study.plan``), as the
former module ``ite.study`` offered them; they load on first use.
"""

from __future__ import annotations

import importlib
from typing import Any

#: What the former module ``ite.study`` offered, now in ``ite.study.design``.
_DESIGN = (
    "NAME",
    "RESULTS",
    "SCENARIO_KEYS",
    "SECTIONS",
    "VARIANTS",
    "MapSpec",
    "Plan",
    "Study",
    "check_scenarios",
    "layer",
    "plan",
)


def __getattr__(name: str) -> Any:
    if name not in _DESIGN:
        raise AttributeError(f"module 'ite.study' has no attribute {name!r}")
    return getattr(importlib.import_module("ite.study.design"), name)
