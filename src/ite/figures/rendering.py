"""Offscreen rendering: choosing MuJoCo's GL backend before mujoco is first imported.

MuJoCo reads ``MUJOCO_GL`` once, when a process first imports ``mujoco``.
On a machine without a display the default backend (GLFW) cannot open a
window, so figures and videos need an offscreen one. :func:`select_backend`
runs when the ``ite`` package is imported, before any of its modules imports
mujoco:

- a user's ``MUJOCO_GL`` or ``PYOPENGL_PLATFORM`` is always respected;
- with a display (``DISPLAY`` or ``WAYLAND_DISPLAY``) MuJoCo's default stays;
- otherwise the first of :data:`OFFSCREEN` whose library is found is set,
  for MuJoCo and PyOpenGL alike (EGL works through Mesa's software renderer
  where there is no GPU).

:func:`make_renderer` opens a renderer and, where none can be opened, raises
:class:`RenderingError` saying what was tried, so that a job's log tells why
a figure lacks its rendering instead of changing it silently.
"""

from __future__ import annotations

import ctypes.util
import os
import sys
from collections.abc import MutableMapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import mujoco
    import numpy as np

#: Offscreen backends, in the order they are tried, with the library each needs.
OFFSCREEN: dict[str, str] = {"egl": "EGL", "osmesa": "OSMesa"}


class RenderingError(RuntimeError):
    """No offscreen rendering on this machine; the message says what was tried and how to fix it."""


@dataclass(frozen=True)
class BackendChoice:
    """What :func:`select_backend` decided and why.

    Attributes
    ----------
    backend : str or None
        The ``MUJOCO_GL`` in effect (None: MuJoCo's default).
    reason : str
        One sentence: the user's setting, a display, the library found, or
        what was missing.
    """

    backend: str | None
    reason: str


def select_backend(environ: MutableMapping[str, str] | None = None) -> BackendChoice:
    """Set ``MUJOCO_GL`` (and ``PYOPENGL_PLATFORM``) in ``environ`` to an offscreen backend where needed."""
    environ = os.environ if environ is None else environ
    user = {key: environ[key] for key in ("MUJOCO_GL", "PYOPENGL_PLATFORM") if key in environ}
    if user:
        settings = ", ".join(f"{key}={value}" for key, value in user.items())
        return BackendChoice(environ.get("MUJOCO_GL"), f"the user's setting ({settings})")
    if environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY"):
        return BackendChoice(None, "a display is available: MuJoCo's default backend")
    if "mujoco" in sys.modules:
        return BackendChoice(None, "mujoco was imported before ite, too late to choose a backend")
    missing = []
    for backend, library in OFFSCREEN.items():
        if ctypes.util.find_library(library):
            environ["MUJOCO_GL"] = backend
            environ["PYOPENGL_PLATFORM"] = backend
            return BackendChoice(backend, f"no display; lib{library} found, so MUJOCO_GL={backend}")
        missing.append(f"{backend} (lib{library} not found)")
    return BackendChoice(None, f"no display and no offscreen library: tried {', '.join(missing)}")


#: The choice made when the package was imported.
CHOICE: BackendChoice = BackendChoice(None, "not chosen yet")


def make_renderer(model: mujoco.MjModel, width: int, height: int) -> mujoco.Renderer:
    """A ``mujoco.Renderer`` of ``width`` x ``height`` pixels.

    Raises
    ------
    RenderingError
        When no GL context can be created, naming the backend in effect, why
        it was chosen and the error.
    """
    import mujoco

    try:
        return mujoco.Renderer(model, height=height, width=width)
    except Exception as error:  # any failure to create a GL context means: no rendering here
        raise RenderingError(
            f"cannot render offscreen with MUJOCO_GL={os.environ.get('MUJOCO_GL', '(unset)')} "
            f"({CHOICE.reason}): {error}.{_untried(os.environ.get('MUJOCO_GL'))} Install Mesa's "
            "EGL (Debian: libegl1) or OSMesa (libosmesa6), or set MUJOCO_GL to a backend that "
            "works here"
        ) from None


def _untried(failed: str | None) -> str:
    """The offscreen backends a process that failed with ``failed`` did not try, as advice."""
    # MuJoCo binds its backend at import, so another one needs another process.
    others = [backend for backend in OFFSCREEN if backend != failed]
    if not others:
        return ""
    settings = " or ".join(f"MUJOCO_GL={backend}" for backend in others)
    return f" Not tried (one backend per process): {', '.join(others)}; to try, set {settings}."


def check_rendering() -> None:
    """Raise :class:`RenderingError` unless an offscreen frame can be rendered here."""
    import mujoco

    from ite.sim.robot import build_model

    model = build_model()
    renderer = make_renderer(model, 64, 48)
    try:
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        renderer.update_scene(data)
        renderer.render()
    except Exception as error:
        raise RenderingError(f"offscreen rendering fails ({CHOICE.reason}): {error}") from None
    finally:
        renderer.close()


def render_robot(model: mujoco.MjModel, width: int = 640, height: int = 480) -> np.ndarray:
    """Offscreen MuJoCo rendering of ``model`` in its initial pose.

    Raises
    ------
    RenderingError
        Where no offscreen backend works, saying which were tried.
    """
    renderer = make_renderer(model, width, height)
    import mujoco  # after make_renderer, which chose the GL backend

    try:
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        camera = mujoco.MjvCamera()
        camera.lookat[:] = [0.0, 0.0, 0.08]
        camera.distance = 0.9
        camera.azimuth = -120.0
        camera.elevation = -30.0
        renderer.update_scene(data, camera)
        return renderer.render().copy()
    finally:
        renderer.close()
