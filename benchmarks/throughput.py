"""Throughput of the batched evaluator against its two baselines, in one run.

1. a plain Python loop over ``mujoco.mj_step`` (one gait at a time, the
   same controls, sensors read every step);
2. a raw ``mujoco.rollout`` of the same model and controls (nothing else:
   no controller, no measures), with preallocated outputs and no state
   recording;
3. the project's :class:`ite.sim.simulation.Evaluator` (controller, rollout,
   descriptor, validity) on 1 and on ``--threads`` threads.

Prints evaluations per second (and per core) and the ratios the project
targets: evaluator / raw rollout >= 0.9, and >= 1.8x from 1 to 2 threads.

    python benchmarks/throughput.py --gaits 512 --threads 2

With ``--backend warp`` it times MuJoCo Warp instead (``pip install -e
'.[warp]'``): evaluations per second against the number of worlds stepped
together (``--worlds``, e.g. 1024,2048,4096,8192,16384 on a GPU, a few
dozen on a CPU), the device memory per world and the largest batch that
fits in 80 GiB, and the projected time of a 300,000-evaluation map and of
a study of ``--study-maps`` maps (default 65, the maps config/robustness.yaml
plans; ``snakemake -n --configfile config/robustness.yaml`` lists them).

    python benchmarks/throughput.py --backend warp --worlds 1024,2048,4096,8192,16384
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np
from mujoco import rollout

from ite.settings import SimulationSettings
from ite.sim.controller import random_gaits
from ite.sim.robot import build_model
from ite.sim.simulation import Evaluator


def best_of(repeats: int, fn) -> float:
    """Shortest wall time of ``repeats`` calls: the least disturbed by other load."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


#: Maps config/robustness.yaml plans (tests/qd/test_shipped.py counts them in a dry run), the default of
#: --study-maps; each of the paper's 300,000 evaluations.
ROBUSTNESS_MAPS = 65
MAP_EVALUATIONS = 300_000


def warp(args: argparse.Namespace) -> None:
    """Evaluations per second of MuJoCo Warp against the number of worlds, and what they project."""
    from ite.sim.warp_backend import WarpEvaluator, device_name, largest_batch, world_bytes

    settings = SimulationSettings(timestep=args.timestep, backend="warp")
    model = build_model(timestep=settings.timestep)
    per_world = world_bytes(model, settings)
    print(f"device: {device_name()}; dt={settings.timestep} steps/eval={settings.n_steps}")
    print(
        f"device memory per world: {per_world / 2**10:.1f} KiB; "
        f"largest batch in 80 GiB: {largest_batch(per_world, 80 * 2**30):,} worlds"
    )
    rng = np.random.default_rng(0)
    best = 0.0
    for worlds in (int(w) for w in args.worlds.split(",")):
        gaits = random_gaits(rng, worlds)
        with WarpEvaluator(model, settings, batch_size=worlds) as evaluator:
            started = time.perf_counter()
            evaluator.evaluate(gaits)  # the first call compiles (or loads) the kernels
            first = time.perf_counter() - started
            rate = worlds / best_of(args.repeats, lambda ev=evaluator, g=gaits: ev.evaluate(g))
        best = max(best, rate)
        print(f"{worlds:6d} worlds: {rate:9.1f} evals/s  (first call {first:.1f} s)")
    print(
        f"projected {MAP_EVALUATIONS:,}-evaluation map at the best rate: "
        f"{MAP_EVALUATIONS / best / 60:.1f} min"
    )
    print(
        f"projected study of {args.study_maps} maps (experiments not counted): "
        f"{args.study_maps * MAP_EVALUATIONS / best / 3600:.2f} h"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gaits", type=int, default=512)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--timestep", type=float, default=SimulationSettings().timestep)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--python-gaits", type=int, default=32, help="gaits for the slow mj_step loop")
    parser.add_argument("--backend", choices=["mujoco", "warp"], default="mujoco")
    parser.add_argument("--worlds", default="8,16,32", help="warp: comma-separated world counts")
    parser.add_argument(
        "--study-maps",
        type=int,
        default=ROBUSTNESS_MAPS,
        help=f"warp: maps of the study to project (default {ROBUSTNESS_MAPS}, config/robustness.yaml's)",
    )
    args = parser.parse_args()
    if args.backend == "warp":
        warp(args)
        return

    settings = SimulationSettings(timestep=args.timestep)
    model = build_model(timestep=settings.timestep)
    gaits = random_gaits(np.random.default_rng(0), args.gaits)
    n = len(gaits)
    print(
        f"model: nq={model.nq} nu={model.nu} dt={settings.timestep} steps/eval={settings.n_steps} gaits={n}"
    )

    single = Evaluator(model, settings, threads=1, batch_size=n)
    control = single.controls(gaits)
    initial = np.tile(single.initial_state, (n, 1))
    warm = np.zeros((n, model.nv))
    sensordata = np.empty((n, settings.n_steps, model.nsensordata))

    results: dict[str, float] = {}

    # 1. Python mj_step loop.
    data = mujoco.MjData(model)
    loop_gaits = min(args.python_gaits, n)

    def python_loop() -> None:
        for g in range(loop_gaits):
            mujoco.mj_setState(model, data, single.initial_state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
            data.qacc_warmstart[:] = 0
            for step in range(settings.n_steps):
                data.ctrl[:] = control[g, step]
                mujoco.mj_step(model, data)
                sensordata[g, step] = data.sensordata

    results["python mj_step loop, 1 thread"] = loop_gaits / best_of(1, python_loop)

    # 2. Raw rollout, 1 and N threads.
    for threads in sorted({1, args.threads}):
        pool = rollout.Rollout(nthread=threads if threads > 1 else 0)
        datas = [mujoco.MjData(model) for _ in range(threads)]
        models = [model] * n

        def raw(pool=pool, datas=datas, models=models) -> None:
            pool.rollout(
                models,
                datas,
                initial,
                control,
                skip_checks=True,
                nstep=settings.n_steps,
                initial_warmstart=warm,
                state=None,
                sensordata=sensordata,
            )

        results[f"raw rollout, {threads} thread(s)"] = n / best_of(args.repeats, raw)
        pool.close()

    # 3. The evaluator, 1 and N threads.
    single.close()
    for threads in sorted({1, args.threads}):
        with Evaluator(model, settings, threads=threads, batch_size=256) as evaluator:
            results[f"evaluator, {threads} thread(s)"] = n / best_of(
                args.repeats, lambda ev=evaluator: ev.evaluate(gaits)
            )

    for name, rate in results.items():
        threads = int(name.split(", ")[1].split(" ")[0])
        print(f"{name:34s} {rate:8.1f} evals/s  {rate / threads:7.1f} evals/s/core")
    t = args.threads
    ev1, raw1 = results["evaluator, 1 thread(s)"], results["raw rollout, 1 thread(s)"]
    print(f"evaluator / raw rollout, 1 thread:   {ev1 / raw1:.3f}")
    if t > 1:
        print(
            f"evaluator / raw rollout, {t} threads: "
            f"{results[f'evaluator, {t} thread(s)'] / results[f'raw rollout, {t} thread(s)']:.3f}"
        )
        print(
            f"evaluator speed-up 1 -> {t} threads: "
            f"{results[f'evaluator, {t} thread(s)'] / results['evaluator, 1 thread(s)']:.2f}x"
        )
    print(f"raw rollout / python loop, 1 thread: {raw1 / results['python mj_step loop, 1 thread']:.2f}x")
    best = results[f"evaluator, {t} thread(s)"]
    print(f"projected 300,000 evaluations on {t} threads: {300_000 / best / 60:.1f} min")


if __name__ == "__main__":
    main()
