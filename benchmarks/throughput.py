"""Throughput of the batched evaluator against its two baselines, in one run.

1. a plain Python loop over ``mujoco.mj_step`` (one gait at a time, the
   same controls, sensors read every step);
2. a raw ``mujoco.rollout`` of the same model and controls (nothing else:
   no controller, no measures), with preallocated outputs and no state
   recording;
3. the project's :class:`ite.simulation.Evaluator` (controller, rollout,
   descriptor, validity) on 1 and on ``--threads`` threads.

Prints evaluations per second (and per core) and the ratios the project
targets: evaluator / raw rollout >= 0.9, and >= 1.8x from 1 to 2 threads.

    python benchmarks/throughput.py --gaits 512 --threads 2
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np
from mujoco import rollout

from ite.controller import random_gaits
from ite.robot import build_model
from ite.settings import SimulationSettings
from ite.simulation import Evaluator


def best_of(repeats: int, fn) -> float:
    """Shortest wall time of ``repeats`` calls: the least disturbed by other load."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gaits", type=int, default=512)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--timestep", type=float, default=SimulationSettings().timestep)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--python-gaits", type=int, default=32, help="gaits for the slow mj_step loop")
    args = parser.parse_args()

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
