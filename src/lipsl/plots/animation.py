"""Stick-figure animation and stroboscopic still of a recovery step (matplotlib, Pillow).

Both draw the frame table of :func:`lipsl.analyses.frames.step_frames` as they receive it
(columns ``t``, ``swing_phase``, ``pelvis_position``, ``pelvis_height``, ``stance_foot``,
``swing_foot``, ``capture_point``); nothing of the model is computed here. Each leg keeps its
colour through the step: the initial stance leg grey (dashed once it trails after
touchdown), the swing leg green (the new stance leg after touchdown).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ._style import COLORS, pyplot

__all__ = ["animate_step", "plot_strobe"]

#: Resolution of the animation frames [dots per inch].
DPI = 100
#: Colour of the trailing (initial stance) leg after touchdown.
TRAILING = "0.55"


def _limits(fr: dict[str, np.ndarray], width: float) -> tuple[float, float]:
    xs = np.concatenate([fr["pelvis_position"], fr["swing_foot"], fr["stance_foot"]])
    lo, hi = float(xs.min()), float(xs.max())
    pad = max(0.2, 0.5 * (width - (hi - lo)))
    return lo - pad, hi + pad


def _view_height(fr: dict[str, np.ndarray]) -> float:
    """Height of the side view [m]: from 0.08 m below the ground to 1.25 z0."""
    return float(fr["pelvis_height"][0]) * 1.25 + 0.08


def _setup(ax: Any, fr: dict[str, np.ndarray], aspect: float = 1.6) -> None:
    z0 = float(fr["pelvis_height"][0])
    lo, hi = _limits(fr, aspect * _view_height(fr))
    ax.set_xlim(lo, hi)
    ax.set_ylim(-0.08, z0 * 1.25)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="k", lw=1.2)
    ax.set_xlabel("horizontal position x [m from the initial stance foot]")
    ax.set_ylabel("height z [m]")
    ax.grid(True, alpha=0.3)


def _pose(ax: Any, fr: dict[str, np.ndarray], i: int, alpha: float = 1.0) -> list[Any]:
    """Draw one pose; each leg keeps its colour: grey initial stance leg, green swing leg."""
    xp, z0 = fr["pelvis_position"][i], fr["pelvis_height"][i]
    st, sw = fr["stance_foot"][i], fr["swing_foot"][i]
    grey, green = COLORS["stance_foot"], COLORS["swing_foot"]
    if fr["swing_phase"][i]:  # grey leg stands on the initial foot, green leg swings
        legs = ((st, grey, "-", 3.0), (sw, green, "-", 3.0))
        feet = ((st, grey, "^", 9), (sw, green, "o", 6))
    else:  # the green leg has landed and bears the body; the grey leg trails
        legs = ((st, green, "-", 3.0), (sw, TRAILING, "--", 2.0))
        feet = ((st, green, "^", 9), (sw, TRAILING, "o", 6))
    artists = []
    for foot, color, ls, lw in legs:
        artists += ax.plot([foot, xp], [0.0, z0], color=color, ls=ls, lw=lw, alpha=alpha)
    artists += ax.plot([xp], [z0], "o", color=COLORS["pelvis"], ms=14, mec="k", alpha=alpha)
    for foot, color, marker, ms in feet:
        artists += ax.plot([foot], [0.0], marker, color=color, ms=ms, alpha=alpha)
    return artists


def _legend(ax: Any) -> None:
    ax.plot([], [], color=COLORS["stance_foot"], lw=3, label="initial stance leg")
    ax.plot([], [], color=TRAILING, lw=2, ls="--", label="  ... trailing after touchdown")
    ax.plot([], [], color=COLORS["swing_foot"], lw=3, label="swing leg (stance after touchdown)")
    ax.plot([], [], "^", color="0.3", label="foot bearing the body")
    ax.plot([], [], "o", color=COLORS["pelvis"], mec="k", label="pelvis (mass M)")
    ax.plot([], [], "X", color=COLORS["capture_point"], label=r"capture point $\xi$")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)


def _gif_writer(fps: int) -> Any:
    """Pillow GIF writer of matplotlib (a clear message when Pillow is missing)."""
    from matplotlib.animation import PillowWriter

    try:
        import PIL  # noqa: F401
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("animations need Pillow: pip install 'lipsl[plot]'") from None
    return PillowWriter(fps=fps)


def _phase_label(fr: dict[str, np.ndarray], i: int) -> str:
    phase = "swing" if fr["swing_phase"][i] else "after touchdown"
    return f"t = {fr['t'][i]:.2f} s ({phase})"


def _write_gif(plt: Any, fig: Any, writer: Any, path: str | Path, n: int, draw: Any) -> Path:
    """Lay out ``fig`` once at frame 0, then write frames ``0 .. n-1`` (``draw(i)``) and close."""
    draw(0)
    fig.canvas.draw()  # lay out once (constrained layout), then freeze it for speed
    fig.set_layout_engine("none")
    path = Path(path)
    with plt.rc_context({"savefig.bbox": "standard"}), writer.saving(fig, str(path), DPI):
        for i in range(n):  # one draw per frame
            draw(i)
            writer.grab_frame()
    plt.close(fig)
    return path


def animate_step(
    frames: dict[str, np.ndarray], path: str | Path, *, title: str = "", fps: int = 12
) -> Path:
    """Write a stick-figure GIF of the recovery step, one image per row of ``frames``.

    Parameters
    ----------
    frames : dict
        Frame table of :func:`lipsl.analyses.frames.step_frames`.
    path : str or pathlib.Path
        Output file (``.gif``).
    title : str, optional
        Figure title.
    fps : int, optional
        Frames per second of the GIF [1/s].

    Returns
    -------
    pathlib.Path
    """
    writer = _gif_writer(fps)
    plt = pyplot()
    fr = frames
    fig, ax = plt.subplots(figsize=(7.8, 3.4), constrained_layout=True)
    _setup(ax, fr)
    _legend(ax)
    ax.set_title(title)
    (trail,) = ax.plot([], [], color=COLORS["pelvis"], lw=1, alpha=0.6)
    (cp,) = ax.plot([], [], "X", color=COLORS["capture_point"], ms=10)
    label = ax.text(0.02, 0.95, "", transform=ax.transAxes, ha="left", va="top", fontsize=9)
    pose: list[Any] = []

    def draw(i: int) -> None:
        for a in pose:
            a.remove()
        pose[:] = _pose(ax, fr, i)
        trail.set_data(fr["pelvis_position"][: i + 1], fr["pelvis_height"][: i + 1])
        cp.set_data([fr["capture_point"][i]], [0.0])
        label.set_text(_phase_label(fr, i))

    return _write_gif(plt, fig, writer, path, len(fr["t"]), draw)


def _time_labels(ax: Any, fr: dict[str, np.ndarray]) -> None:
    """One label per pose in a row above the figure, each joined to its pelvis by a line.

    Poses early in the swing stand almost on top of each other, so the labels are spread
    evenly over the poses' range (in the order of the pelvis positions) instead of being
    written at each pelvis, where they would collide.
    """
    xp, z0 = fr["pelvis_position"], float(fr["pelvis_height"][0])
    order = np.argsort(xp, kind="stable")
    lo, hi = ax.get_xlim()
    width = max(float(xp.max() - xp.min()), 0.2 * (len(xp) - 1))
    centre = 0.5 * float(xp.max() + xp.min())
    left = min(max(centre - width / 2, lo + 0.06), hi - 0.06 - width)
    spots = np.linspace(left, left + width, len(xp))
    y = z0 + 0.14
    for spot, i in zip(spots, order, strict=True):
        ax.plot([spot, xp[i]], [y - 0.012, z0 + 0.035], color="0.5", lw=0.6)
        ax.text(spot, y, f"{fr['t'][i]:.2f} s", ha="center", va="bottom", fontsize=7)


def plot_strobe(frames: dict[str, np.ndarray], *, title: str = "") -> tuple[Any, Any]:
    """Stroboscopic still: every row of ``frames`` as one pose, later poses darker.

    Parameters
    ----------
    frames : dict
        Frame table of :func:`lipsl.analyses.frames.strobe_frames` (at least 2 rows).
    title : str, optional
        Figure title.

    Returns
    -------
    fig, ax
    """
    plt = pyplot()
    fr = frames
    n = len(fr["t"])
    fig, ax = plt.subplots(figsize=(7.6, 4.2), constrained_layout=True)
    _setup(ax, fr, aspect=1.2)
    ax.set_ylim(-0.08, float(fr["pelvis_height"][0]) * 1.32)
    for i in range(n):
        alpha = 0.25 + 0.75 * i / (n - 1)
        _pose(ax, fr, i, alpha=alpha)
        ax.plot([fr["capture_point"][i]], [0.0], "X", color=COLORS["capture_point"], alpha=alpha)
    _time_labels(ax, fr)
    _legend(ax)
    ax.set_title(title)
    return fig, ax
