"""The random general lift-off states every benchmark times (one generator for all rows)."""

from __future__ import annotations

import numpy as np

#: Pelvis heights of the random states [m].
Z0_RANGE = (0.8, 1.0)


def cases(n: int, seed: int = 0, lateral: bool = False) -> dict[str, np.ndarray]:
    """Random general lift-off states (SI units); ``lateral``: with a frontal-plane state."""
    rng = np.random.default_rng(seed)
    out = {
        "v0": rng.uniform(-1.0, 1.0, n),
        "x0": rng.uniform(-0.1, 0.1, n),
        "swing_x0": rng.uniform(-0.3, 0.3, n),
        "swing_v0": rng.uniform(-0.8, 0.8, n),
        "pelvis_height": rng.uniform(*Z0_RANGE, n),
    }
    if lateral:
        out.update(
            y0=rng.uniform(-0.12, -0.05, n),
            vy0=rng.uniform(-0.6, 0.6, n),
            swing_y0=rng.uniform(-0.25, -0.15, n),
            swing_vy0=rng.uniform(-0.5, 0.5, n),
        )
    return out
