"""Top-view + side-view animation of a recovery step in both planes (matplotlib, Pillow).

Draws the frame table of :func:`lipsl.analyses.frames.step_frames` of a swing with a frontal
plane (the columns of the side view plus ``pelvis_position_y``, ``stance_foot_y``,
``swing_foot_y``, ``capture_point_y``) as it receives it: above, the top view (x forward,
y to the left) with the legs projected on the ground; below, the side view (x, z) of
:mod:`lipsl.plots.animation`, both on the same x range and scale. Nothing of the model is
computed here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ._style import COLORS, pyplot
from .animation import (
    TRAILING,
    _gif_writer,
    _legend,
    _phase_label,
    _pose,
    _setup,
    _view_height,
    _write_gif,
)

__all__ = ["animate_top_side"]


def _top_limits(fr: dict[str, np.ndarray]) -> tuple[float, float]:
    ys = np.concatenate(
        [
            fr["pelvis_position_y"],
            fr["swing_foot_y"],
            fr["stance_foot_y"],
            fr["capture_point_y"],
            [0.0],
        ]
    )
    return float(ys.min()) - 0.12, float(ys.max()) + 0.12


def _top_pose(ax: Any, fr: dict[str, np.ndarray], i: int) -> list[Any]:
    """Legs projected on the ground, feet and pelvis of frame ``i`` seen from above."""
    xp, yp = fr["pelvis_position"][i], fr["pelvis_position_y"][i]
    st = (fr["stance_foot"][i], fr["stance_foot_y"][i])
    sw = (fr["swing_foot"][i], fr["swing_foot_y"][i])
    grey, green = COLORS["stance_foot"], COLORS["swing_foot"]
    if fr["swing_phase"][i]:
        legs = ((st, grey, "-", "^", 9), (sw, green, "-", "o", 6))
    else:
        legs = ((st, green, "-", "^", 9), (sw, TRAILING, "--", "o", 6))
    artists = []
    for (fx, fy), color, ls, marker, ms in legs:
        artists += ax.plot([fx, xp], [fy, yp], color=color, ls=ls, lw=2.5)
        artists += ax.plot([fx], [fy], marker, color=color, ms=ms, mec="k", mew=0.5)
    artists += ax.plot([xp], [yp], "o", color=COLORS["pelvis"], ms=12, mec="k")
    return artists


def _layout(plt: Any, fr: dict[str, np.ndarray], title: str) -> tuple[Any, Any, Any]:
    """The figure: top view above the side view, equal scales and widths, one legend below."""
    lo, hi = _top_limits(fr)
    z_span = _view_height(fr)
    fig, (top, side) = plt.subplots(
        2, 1, figsize=(8.2, 7.4), constrained_layout=True,
        gridspec_kw={"height_ratios": [hi - lo, z_span]},  # equal scales: equal widths
    )  # fmt: skip
    _setup(side, fr, aspect=1.2)
    top.set_xlim(side.get_xlim())
    top.set_ylim(lo, hi)
    top.set_aspect("equal")
    top.set_xlabel("x [m from the initial stance foot], forward")
    top.set_ylabel("y [m], to the left")
    top.set_title("top view", fontsize=10)
    side.set_title("side view", fontsize=10)
    top.plot(fr["capture_point"], fr["capture_point_y"], color=COLORS["capture_point"], lw=0.8,
             alpha=0.4, label="capture-point path (top view)")  # fmt: skip
    top.axhline(0.0, color="0.6", lw=0.6)
    _legend(side)
    handles, labels = side.get_legend_handles_labels()
    side.get_legend().remove()
    h, lab = top.get_legend_handles_labels()
    fig.legend(handles + h, labels + lab, loc="outside lower center", ncol=3, fontsize=8)
    fig.suptitle(title, fontsize=10)
    return fig, top, side


def animate_top_side(
    frames: dict[str, np.ndarray], path: str | Path, *, title: str = "", fps: int = 12
) -> Path:
    """Write a GIF of the recovery step seen from above and from the side.

    Parameters
    ----------
    frames : dict
        Frame table of :func:`lipsl.analyses.frames.step_frames` with the lateral columns.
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
    fig, top, side = _layout(plt, fr, title)
    trails = [ax.plot([], [], color=COLORS["pelvis"], lw=1, alpha=0.6)[0] for ax in (top, side)]
    cps = [ax.plot([], [], "X", color=COLORS["capture_point"], ms=10)[0] for ax in (top, side)]
    label = top.text(0.02, 0.92, "", transform=top.transAxes, ha="left", va="top", fontsize=9)
    pose: list[Any] = []

    def draw(i: int) -> None:
        for a in pose:
            a.remove()
        pose[:] = _top_pose(top, fr, i) + _pose(side, fr, i)
        trails[0].set_data(fr["pelvis_position"][: i + 1], fr["pelvis_position_y"][: i + 1])
        trails[1].set_data(fr["pelvis_position"][: i + 1], fr["pelvis_height"][: i + 1])
        cps[0].set_data([fr["capture_point"][i]], [fr["capture_point_y"][i]])
        cps[1].set_data([fr["capture_point"][i]], [0.0])
        label.set_text(_phase_label(fr, i))

    return _write_gif(plt, fig, writer, path, len(fr["t"]), draw)
