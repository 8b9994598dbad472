"""Videos of a gait: the robot walking for one evaluation, rendered offscreen, its path drawn on.

A clip is made from the same simulation as the evaluation: the same model
(damage and reality gap included), timestep and controls, the states
recorded by the evaluation's own rollout (:meth:`ite.sim.simulation.Evaluator.trajectory`).
Frame k shows the robot at sample ``k * 100 / fps`` (every fourth 10 ms
sample at 25 frames per second, t = 0 first), with a camera that follows the
body, the path traced on the floor so far, the straight start-goal line
(x = 0 of the start frame, dashed), and a caption: the elapsed time, what
is shown (damage, variant) and the measured maximum forward distance and
lateral variance of the whole walk. Clips go to H.264 MP4 through
imageio-ffmpeg; :func:`side_by_side` puts two clips of one length in one
frame.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from ite.figures.rendering import make_renderer
from ite.settings import SAMPLE_INTERVAL, RealityGap, SimulationSettings, section_from_mapping
from ite.sim.simulation import Evaluation, Evaluator, make_evaluator

if TYPE_CHECKING:
    from ite.adapt.result import AdaptationResult

DEFAULT_FPS = 25
DEFAULT_SIZE = (640, 480)
#: The workflow's videos for the report: a page reaches Snakemake's report as a data: URL, which
#: Chromium refuses to open in a frame above 2 MiB (:data:`DATA_URL_LIMIT`). At the defaults a
#: side-by-side walk of 5 s was 2.9 MB of MP4, at this size and 20 frames a second still 1.2 MB
#: (a data: URL of 2.1 MiB); at 10 a second, the GIF's rate, it is half that.
REPORT_FPS = 10
REPORT_SIZE = (320, 240)
#: The largest data: URL Chromium opens in a frame, in bytes.
DATA_URL_LIMIT = 2 * 2**20
#: Samples per second of the evaluation (one every 10 ms): the fps must divide it.
SAMPLE_RATE = round(1 / SAMPLE_INTERVAL)
_PATH_RGBA = {"original": (0.75, 0.31, 0.30, 1.0), "modified": (0.31, 0.51, 0.74, 1.0)}
_DEFAULT_PATH_RGBA = (0.95, 0.6, 0.1, 1.0)
_LINE_RGBA = (0.1, 0.1, 0.1, 0.8)
_GRID_RGBA = (0.55, 0.55, 0.55, 0.6)
# Height of the traced path and the reference line: just above the floor.
_FLOOR = 0.003


def check_fps(fps: int) -> int:
    """``fps`` if it divides the 100 samples per second, else a ValueError that says so."""
    if isinstance(fps, bool) or not isinstance(fps, int) or fps < 1 or SAMPLE_RATE % fps:
        raise ValueError(f"fps must divide {SAMPLE_RATE} (1, 2, 4, 5, 10, 20, 25, 50, 100), got {fps!r}")
    return fps


def check_size(size: Sequence[int]) -> tuple[int, int]:
    """``(width, height)``, each even (H.264's colour sampling needs it) and from 64 to 3840."""
    width, height = (int(v) for v in size)
    for name, value in (("width", width), ("height", height)):
        if value % 2 or not 64 <= value <= 3840:
            raise ValueError(f"video {name} must be an even number of pixels from 64 to 3840, got {value}")
    return width, height


@dataclass(frozen=True)
class Clip:
    """A rendered walk.

    Attributes
    ----------
    frames : numpy.ndarray
        ``(F, height, width, 3)`` uint8 images.
    times : numpy.ndarray
        ``(F,)`` the simulated time of each frame (s).
    body_xy : numpy.ndarray
        ``(F, 2)`` the body's (x, y) drawn in each frame, in metres from the
        start, in the start frame: the evaluation's path at those times.
    evaluation : Evaluation
        The evaluation the clip shows (one gait).
    """

    frames: np.ndarray
    times: np.ndarray
    body_xy: np.ndarray
    evaluation: Evaluation


def _add_segment(scene: mujoco.MjvScene, start: np.ndarray, end: np.ndarray, width: float, rgba) -> None:
    if scene.ngeom >= scene.maxgeom:
        return
    geom = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(
        geom, mujoco.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3), np.eye(3).ravel(), rgba
    )
    mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, width, start, end)
    scene.ngeom += 1


def _floor_marks(start: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, float, tuple]]:
    """Segments on the floor of every frame: a 20 cm grid, and the start frame's line x = 0, dashed."""
    x0, y0 = start

    def point(x: float, y: float, z: float) -> np.ndarray:
        return np.array([x0 + x, y0 + y, z])

    marks = [
        (point(x, -0.6, 0.001), point(x, 2.0, 0.001), 0.001, _GRID_RGBA) for x in np.arange(-1.0, 1.01, 0.2)
    ]
    marks += [
        (point(-1.0, y, 0.001), point(1.0, y, 0.001), 0.001, _GRID_RGBA) for y in np.arange(-0.6, 2.01, 0.2)
    ]
    marks += [
        (point(0.0, y, _FLOOR), point(0.0, y + 0.05, _FLOOR), 0.002, _LINE_RGBA)
        for y in np.arange(-0.2, 1.6, 0.1)
    ]
    return marks


def _caption(image: np.ndarray, lines: Sequence[str]) -> np.ndarray:
    from PIL import Image, ImageDraw, ImageFont

    canvas = Image.fromarray(image)
    draw = ImageDraw.Draw(canvas)
    size = max(12, image.shape[0] // 30)
    font = ImageFont.load_default(size=size)
    y = 6
    for line in lines:
        box = draw.textbbox((8, y), line, font=font)
        draw.rectangle((box[0] - 4, box[1] - 2, box[2] + 4, box[3] + 2), fill=(255, 255, 255))
        draw.text((8, y), line, fill=(20, 20, 20), font=font)
        y = box[3] + 6
    return np.asarray(canvas)


def render_clip(
    evaluator: Evaluator,
    params: np.ndarray,
    title: str,
    variant: str | None = None,
    fps: int = DEFAULT_FPS,
    size: Sequence[int] = DEFAULT_SIZE,
) -> Clip:
    """Simulate one gait with ``evaluator`` and render it (see the module docstring).

    Parameters
    ----------
    evaluator : Evaluator
        The robot: damaged and perturbed as the evaluation should be.
    params : numpy.ndarray
        ``(P,)`` the gait.
    title : str
        What the clip shows, for the caption (the damage, the variant...).
    variant : str, optional
        ``original`` or ``modified``: the colour of the traced path.
    fps : int
        Frames per second; must divide 100.
    size : (int, int)
        Width and height in pixels.

    Raises
    ------
    ite.figures.rendering.RenderingError
        Where no offscreen backend works.
    """
    fps = check_fps(fps)
    width, height = check_size(size)
    model = evaluator.model
    evaluation, states = evaluator.trajectory(params)
    start = evaluator.start_xy
    # The path of sample k - 1 is row k of `states`; row 0 is the start.
    path = np.vstack([np.zeros(2), evaluation.path[0]])
    samples = np.arange(0, len(states), SAMPLE_RATE // fps)
    rgba = _PATH_RGBA.get(variant or "", _DEFAULT_PATH_RGBA)
    measured = (
        f"max forward {evaluation.max_forward[0]:.3f} m, "
        f"lateral variance {evaluation.lateral_variance[0]:.2g} m^2"
        + ("" if evaluation.valid[0] else " (the body touched the ground: invalid)")
    )
    data = mujoco.MjData(model)
    camera = mujoco.MjvCamera()
    # Behind and to the left of the start, high enough to see the trail past the body.
    camera.distance, camera.azimuth, camera.elevation = 1.4, -120.0, -35.0
    fixed = _floor_marks(start)
    frames, drawn = [], []
    renderer = make_renderer(model, width, height)
    try:
        for k in samples:
            mujoco.mj_setState(model, data, states[k], mujoco.mjtState.mjSTATE_FULLPHYSICS)
            mujoco.mj_forward(model, data)
            body = data.site("torso").xpos
            drawn.append(body[:2] - start)
            camera.lookat[:] = [body[0], body[1], 0.05]
            renderer.update_scene(data, camera)
            scene = renderer.scene
            for a, b, thickness, colour in fixed:
                _add_segment(scene, a, b, thickness, colour)
            # Every other sample keeps the geoms few; the last one is where the body is now.
            trace = np.vstack([path[: k + 1 : 2], path[k]]) + start
            for a, b in itertools.pairwise(trace):
                _add_segment(scene, np.r_[a, _FLOOR], np.r_[b, _FLOOR], 0.004, rgba)
            image = renderer.render()
            lines = [f"t = {k * SAMPLE_INTERVAL:.2f} s of {evaluator.settings.duration:g} s", title, measured]
            frames.append(_caption(image, lines))
    finally:
        renderer.close()
    return Clip(
        frames=np.stack(frames),
        times=samples * SAMPLE_INTERVAL,
        body_xy=np.array(drawn),
        evaluation=evaluation,
    )


@dataclass(frozen=True)
class Subject:
    """What a clip shows: a gait on a robot, and how to caption it."""

    params: np.ndarray
    damage: str
    seed: int | None
    simulation: SimulationSettings
    reality_gap: RealityGap | None
    variant: str | None
    title: str

    def clip(self, fps: int = DEFAULT_FPS, size: Sequence[int] = DEFAULT_SIZE) -> Clip:
        """Simulate and render it (:func:`render_clip`).

        Raises
        ------
        ValueError
            For a subject simulated by another backend than MuJoCo's C
            library, the only one that records the states a video is drawn
            from: replaying it on the C library would show another walk.
        """
        if self.simulation.backend != "mujoco":
            raise ValueError(
                f"videos are drawn from the states MuJoCo's C library records; this walk was simulated "
                f"by simulation.backend {self.simulation.backend!r}"
            )
        with make_evaluator(self.damage, self.simulation, self.reality_gap, self.seed) as evaluator:
            return render_clip(evaluator, self.params, self.title, self.variant, fps, size)


def result_subject(result: AdaptationResult) -> Subject:
    """The answer of an adaptation result on that experiment's robot.

    Raises
    ------
    ValueError
        When the result holds no gait to replay, or settings this package cannot use.
    """
    if result.best_params is None:
        raise ValueError("it holds no best_params to replay")
    return Subject(
        params=np.asarray(result.best_params, float),
        damage=result.damage,
        seed=result.seed,
        simulation=section_from_mapping(SimulationSettings, "simulation", result.simulation),
        reality_gap=section_from_mapping(RealityGap, "reality_gap", result.reality_gap),
        variant=result.variant,
        title=f"{result.damage}, seed {result.seed}'s robot; {result.variant} IT&E, {result.method}",
    )


def replays(result: AdaptationResult, clip: Clip) -> bool:
    """Whether ``clip`` walks exactly the walk ``result`` measured."""
    evaluation = clip.evaluation
    replayed = (float(evaluation.max_forward[0]), float(evaluation.lateral_variance[0]))
    return replayed == (result.max_forward, result.lateral_variance)


def side_by_side(left: Clip, right: Clip) -> np.ndarray:
    """The frames of two clips of one length and size, the first on the left."""
    if left.frames.shape != right.frames.shape:
        raise ValueError(f"clips differ in shape: {left.frames.shape} and {right.frames.shape}")
    return np.concatenate([left.frames, right.frames], axis=2)


def write_mp4(frames: np.ndarray, path: str | Path, fps: int = DEFAULT_FPS) -> None:
    """Write ``(F, H, W, 3)`` uint8 frames as an H.264 MP4, atomically (no partial file on failure)."""
    import imageio.v2 as imageio

    path = Path(path)
    tmp = path.with_name(f".{path.stem}.tmp.mp4")
    try:
        writer = imageio.get_writer(
            tmp, fps=fps, codec="libx264", pixelformat="yuv420p", macro_block_size=1, quality=7
        )
        try:
            for frame in frames:
                writer.append_data(frame)
        finally:
            writer.close()
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def html_page(mp4: str | Path, title: str, caption: str) -> str:
    """A self-contained HTML page that plays the MP4 file ``mp4``, embedded as data.

    Snakemake's report shows images, PDF and HTML; a bare MP4 would only be a
    download there, so each video is wrapped in such a page.
    """
    import base64
    import html

    data = base64.b64encode(Path(mp4).read_bytes()).decode()
    page = (
        '<!DOCTYPE html>\n<html lang="en">\n<head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title></head>\n<body>\n"
        f"<h3>{html.escape(title)}</h3>\n"
        '<video controls loop muted playsinline style="max-width: 100%">'
        f'<source type="video/mp4" src="data:video/mp4;base64,{data}"></video>\n'
        f"<p>{html.escape(caption)}</p>\n</body>\n</html>\n"
    )
    # The report embeds the page itself as base64 once more.
    url = 4 * -(-len(page.encode()) // 3)
    if url > DATA_URL_LIMIT:
        raise ValueError(
            f"the video page of {mp4} would reach the report as a data: URL of {url / 2**20:.1f} MiB, above "
            f"the {DATA_URL_LIMIT / 2**20:.0f} MiB a browser opens in a frame: render it smaller or at fewer "
            "frames per second"
        )
    return page
