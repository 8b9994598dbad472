"""The MuJoCo Warp backend (``simulation.backend: warp``): a batch of gaits stepped together.

Every gait of a batch is one world of one MuJoCo Warp data set, built from
the model :func:`ite.sim.robot.build_model` makes (damage and reality gap
included). The controls of every step of every world are staged on the
device once per batch; each step a kernel copies that step's row into the
worlds' controls, ``mujoco_warp.step`` advances every world, and a second
kernel appends the sensor readings to a device buffer, which is copied back
once at the end. On a CUDA device the three launches of one step are
captured in a graph and replayed, so a step costs one launch from Python.
The readings go through the same :meth:`ite.sim.evaluation.BatchEvaluator._measure`
as the C backend's, so an :class:`~ite.sim.evaluation.Evaluation` means the same
whatever the backend.

Warp computes in 32-bit floats and its solver differs in details from the C
library's: the two agree closely, not bit for bit (docs/architecture.md
has the measured agreement), which is why the backend is part of a map's
identity. Warp compiles its kernels on first use (about 30 s on a CPU for
this model) and caches them in ``~/.cache/warp``.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

try:
    import warp as wp

    # Warp reports every kernel module it loads; a job log has no use for that.
    wp.config.log_level = wp.LOG_WARNING
    import mujoco_warp as mjw
except ImportError as error:  # pragma: no cover - the message is the point
    raise ImportError(
        f"simulation.backend 'warp' needs MuJoCo Warp ({error.name} is not installed): "
        "pip install -e '.[warp]'"
    ) from None

from ite.settings import ConfigError, SimulationSettings
from ite.sim.evaluation import BatchEvaluator, Evaluation

#: Contacts allocated per world: the hexapod has 7 contact pairs (6 feet and
#: the torso against the floor) and rarely more than 4 active contacts.
NCONMAX = 64
#: Constraint rows allocated per world (pyramidal friction: 4 rows a contact, and joint limits).
NJMAX = 512


@wp.kernel
def _set_controls(
    controls: wp.array3d(dtype=wp.float32), step: wp.array(dtype=wp.int32), ctrl: wp.array2d(dtype=wp.float32)
):
    world, actuator = wp.tid()
    ctrl[world, actuator] = controls[step[0], world, actuator]


@wp.kernel
def _record_sensors(
    sensordata: wp.array2d(dtype=wp.float32),
    step: wp.array(dtype=wp.int32),
    record: wp.array3d(dtype=wp.float32),
):
    world, index = wp.tid()
    record[step[0], world, index] = sensordata[world, index]


@wp.kernel
def _next_step(step: wp.array(dtype=wp.int32)):
    step[0] = step[0] + 1


def device_name() -> str:
    """The Warp device batches run on: the first CUDA GPU, else the CPU."""
    return str(wp.get_preferred_device())


class WarpEvaluator(BatchEvaluator):
    """Evaluates gaits with MuJoCo Warp, every gait of a batch a world stepped in parallel.

    Parameters
    ----------
    model : mujoco.MjModel
        The robot, as for the C backend.
    settings : SimulationSettings
    batch_size : int
        Worlds stepped together; a GPU wants thousands (docs/architecture.md).
    device : str, optional
        A Warp device (``"cuda:0"``, ``"cpu"``); default the preferred one.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        settings: SimulationSettings | None = None,
        batch_size: int = 256,
        device: str | None = None,
    ) -> None:
        super().__init__(model, settings, batch_size)
        wp.init()
        self.device = wp.get_device(device)
        self._data0 = mujoco.MjData(model)
        mujoco.mj_setState(model, self._data0, self._initial_state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        mujoco.mj_forward(model, self._data0)
        with wp.ScopedDevice(self.device):
            self._model = mjw.put_model(model)
        check_batch_fits(self, batch_size)

    def world_bytes(self) -> int:
        """Device memory one world takes: its MuJoCo Warp data plus its controls and sensor record."""
        return world_bytes(self.model, self.settings)

    def _evaluate_batch(self, params: np.ndarray) -> Evaluation:
        n = len(params)
        steps, nu, nsensor = self.settings.n_steps, self.model.nu, self.model.nsensordata
        # (step, world, actuator): each step's row of every world is contiguous on the device.
        controls = np.ascontiguousarray(self.controls(params).transpose(1, 0, 2), dtype=np.float32)
        with wp.ScopedDevice(self.device):
            data = mjw.put_data(self.model, self._data0, nworld=n, nconmax=NCONMAX, njmax=NJMAX)
            staged = wp.array(controls, dtype=wp.float32)
            record = wp.zeros((steps, n, nsensor), dtype=wp.float32)
            step = wp.zeros(1, dtype=wp.int32)

            def one_step() -> None:
                wp.launch(_set_controls, dim=(n, nu), inputs=[staged, step, data.ctrl])
                mjw.step(self._model, data)
                wp.launch(_record_sensors, dim=(n, nsensor), inputs=[data.sensordata, step, record])
                wp.launch(_next_step, dim=1, inputs=[step])

            if self.device.is_cuda:
                with wp.ScopedCapture() as capture:
                    one_step()
                # The capture ran nothing: replay it once per step.
                for _ in range(steps):
                    wp.capture_launch(capture.graph)
            else:
                for _ in range(steps):
                    one_step()
            sensordata = record.numpy()
        return self._measure(np.ascontiguousarray(sensordata.transpose(1, 0, 2), dtype=np.float64))


def world_bytes(model: mujoco.MjModel, settings: SimulationSettings) -> int:
    """Device bytes per world, measured on a data set of two worlds minus one of one."""
    data0 = mujoco.MjData(model)
    mujoco.mj_forward(model, data0)

    def size(nworld: int) -> int:
        with wp.ScopedDevice("cpu"):
            return _array_bytes(
                mjw.put_data(model, data0, nworld=nworld, nconmax=NCONMAX, njmax=NJMAX), set()
            )

    buffers = 4 * settings.n_steps * (model.nu + model.nsensordata)
    return size(2) - size(1) + buffers


def _array_bytes(obj: object, seen: set[int]) -> int:
    """Bytes of the Warp arrays of a MuJoCo Warp data set, nested structs (contacts, constraints) included."""
    total = 0
    for value in vars(obj).values():
        if isinstance(value, wp.array):
            if id(value) not in seen:
                seen.add(id(value))
                total += int(value.capacity or 0)
        elif dataclasses.is_dataclass(value):
            total += _array_bytes(value, seen)
    return total


def free_bytes(device: wp.context.Device) -> int:
    """Memory free for new worlds on ``device`` (the host's available memory for the CPU)."""
    if device.is_cuda:
        return int(device.free_memory)
    with open("/proc/meminfo") as handle:
        available = next(line for line in handle if line.startswith("MemAvailable"))
    return int(available.split()[1]) * 1024


def largest_batch(per_world: int, free: int) -> int:
    """The most worlds that fit in ``free`` bytes, keeping a tenth spare."""
    return max(0, math.floor(0.9 * free / per_world))


def check_batch_fits(evaluator: WarpEvaluator, batch_size: int) -> None:
    """Refuse a batch the device cannot hold, naming the largest that fits."""
    per_world = evaluator.world_bytes()
    free = free_bytes(evaluator.device)
    fits = largest_batch(per_world, free)
    if batch_size > fits:
        raise ConfigError(
            f"a batch of {batch_size:,} worlds needs about {batch_size * per_world / 2**30:.1f} GiB on "
            f"{evaluator.device}, which has {free / 2**30:.1f} GiB free: the largest batch that fits is "
            f"{fits:,} (map_elites.batch_size)"
        )
