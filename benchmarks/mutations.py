"""Break the package on purpose, one realistic mistake at a time, and see whether the tests notice.

Each mutation replaces one exact piece of ``src/ite`` in a copy of the
package (the checkout is never touched), then runs the tests that concern
it against that copy (``PYTHONPATH`` puts the copy first). A mutation the
tests pass is a *survivor*: a behaviour no test holds. The script prints one
line per mutation and the score, and exits with status 1 if any survive.

    python benchmarks/mutations.py                 # every mutation (several minutes on 2 cores)
    python benchmarks/mutations.py --only holm ci  # those whose name contains a word given
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Mutation:
    name: str
    module: str  # under src/ite
    old: str
    new: str
    tests: tuple[str, ...]  # under tests/, with optional ::selection


MUTATIONS: tuple[Mutation, ...] = (
    Mutation(
        "eq 7 weights swapped",
        "sim/fitness.py",
        "return w_distance * max_forward(xy) - w_variance * lateral_variance(xy)",
        "return w_variance * max_forward(xy) - w_distance * lateral_variance(xy)",
        ("sim/test_behaviour_fitness.py",),
    ),
    Mutation(
        "eq 8 as mean |x| instead of mean x^2",
        "sim/behaviour.py",
        "return np.mean(x * x, axis=-1)",
        "return np.mean(np.abs(x), axis=-1)",
        ("sim/test_behaviour_fitness.py",),
    ),
    Mutation(
        "cell index off by half a bin",
        "qd/maps.py",
        "np.floor(d * (N_BINS - 1) + 0.5 + _TIE_EPS)",
        "np.floor(d * (N_BINS - 1) + _TIE_EPS)",
        ("qd/test_maps.py",),
    ),
    Mutation(
        "eq 9 period halved",
        "sim/controller.py",
        "SAMPLES_PER_PERIOD = 200",
        "SAMPLES_PER_PERIOD = 100",
        ("sim/test_controller.py",),
    ),
    Mutation(
        "UCB subtracts the uncertainty (eq 6)",
        "adapt/mboa.py",
        "return int(np.argmax(mu + self.kappa * sigma))",
        "return int(np.argmax(mu - self.kappa * sigma))",
        ("adapt/test_mboa.py",),
    ),
    Mutation(
        "stop rule (eq 11) against the smallest prediction",
        "adapt/mboa.py",
        "max(valid) >= self.ratio * float(np.max(mu))",
        "max(valid) >= self.ratio * float(np.min(mu))",
        ("adapt/test_mboa.py",),
    ),
    Mutation(
        "mutation may leave the gene unchanged",
        "qd/map_elites.py",
        "shift = rng.integers(1, len(GRID), size=n)",
        "shift = rng.integers(0, len(GRID), size=n)",
        ("qd/test_map_elites.py",),
    ),
    Mutation(
        "ratio upside down (modified / original)",
        "study/analysis.py",
        "return float(np.mean(original)) / denominator",
        "return denominator / float(np.mean(original))",
        ("study/test_analysis.py", "study/test_claims.py"),
    ),
    Mutation(
        "variants swapped in the summary",
        "study/analysis.py",
        '"variant": result.variant,',
        '"variant": {"original": "modified", "modified": "original"}[result.variant],',
        ("study/test_analysis.py",),
    ),
    Mutation(
        "map-level interval with too many degrees of freedom",
        "study/inference.py",
        "        df = n - 1\n",
        "        df = 4 * n\n",
        ("study/test_inference.py", "study/test_claims.py"),
    ),
    Mutation(
        "Holm's multiplier off by one",
        "study/inference.py",
        "scaled = np.minimum(1.0, (m - np.arange(m)) * p_values[order])",
        "scaled = np.minimum(1.0, (m - 1 - np.arange(m)) * p_values[order])",
        ("study/test_inference.py",),
    ),
    Mutation(
        "conditional interval ignores its strata",
        "study/inference.py",
        "rows = np.flatnonzero(member == group)",
        "rows = np.arange(len(member))",
        ("study/test_inference.py",),
    ),
    Mutation(
        "original map read in centimetres left in metres",
        "qd/elites.py",
        "factor = target.unit_scale / self.fitness_settings.unit_scale",
        "factor = 1.0",
        (
            "qd/test_maps.py",
            "study/test_robustness_study.py::test_the_original_map_read_in_centimetres_adapts_as_in_metres",
        ),
    ),
    Mutation(
        "original maps identified by their unit again",
        "qd/identity.py",
        'fitness = settings.fitness if variant == "modified" else None',
        "fitness = settings.fitness",
        ("study/test_study.py",),
    ),
    Mutation(
        "shipped archive checksum not checked",
        "qd/shipped.py",
        "if _sha256(data) != expected:",
        "if False:",
        ("qd/test_shipped.py",),
    ),
    Mutation(
        "atomic write drops its data",
        "files.py",
        "handle.write(payload)",
        "handle.write(b'')",
        ("system/test_reliability.py", "qd/test_maps.py"),
    ),
)


def apply(package: Path, mutation: Mutation) -> None:
    if not mutation.old:
        return  # the control: nothing changed
    path = package / mutation.module
    text = path.read_text()
    if text.count(mutation.old) != 1:
        raise SystemExit(
            f"mutation {mutation.name!r}: its text is not found once in src/ite/{mutation.module}"
        )
    path.write_text(text.replace(mutation.old, mutation.new))


def run(mutation: Mutation, timeout: int) -> tuple[bool, float]:
    """True when the tests caught the mutation (they failed); and the seconds they took."""
    with tempfile.TemporaryDirectory() as scratch:
        source = Path(scratch) / "src"
        shutil.copytree(ROOT / "src", source, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        apply(source / "ite", mutation)
        env = {**os.environ, "PYTHONPATH": f"{source}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
        tests = [str(ROOT / "tests" / t) for t in mutation.tests]
        command = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests]
        started = time.monotonic()
        try:
            result = subprocess.run(
                command, cwd=scratch, env=env, capture_output=True, text=True, timeout=timeout
            )
            caught = result.returncode != 0
        except subprocess.TimeoutExpired:
            caught = True  # a hang is noticed too
        return caught, time.monotonic() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="*", default=[], help="run the mutations whose name contains a word")
    parser.add_argument("--timeout", type=int, default=900, help="seconds per mutation's tests")
    args = parser.parse_args()
    chosen = [m for m in MUTATIONS if not args.only or any(w in m.name for w in args.only)]
    if not chosen:
        parser.error("no mutation matches --only")
    # Unmutated, the chosen tests must pass, or every "caught" would mean nothing.
    control = Mutation(
        "none (the control)", "files.py", "", "", tuple(sorted({t for m in chosen for t in m.tests}))
    )
    caught, seconds = run(control, args.timeout)
    print(f"{'FAILED  ' if caught else 'passed  '} the unmutated tests ({seconds:.0f} s)", flush=True)
    if caught:
        sys.exit(2)
    survivors = []
    for mutation in chosen:
        caught, seconds = run(mutation, args.timeout)
        print(f"{'caught  ' if caught else 'SURVIVED'} {mutation.name} ({seconds:.0f} s)", flush=True)
        if not caught:
            survivors.append(mutation.name)
    print(f"{len(chosen) - len(survivors)} of {len(chosen)} mutations caught")
    sys.exit(1 if survivors else 0)


if __name__ == "__main__":
    main()
