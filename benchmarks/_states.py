"""The random general lift-off states every benchmark times (one generator for all rows).

``cases``: the core's states; ``foot_cases``: the finite-foot and waist-pull batches built on them.
"""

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


#: The finite foot, the CoP rectangle and the two pulls of the extension rows (SI units).
FOOT = {"cop_front": 0.1, "cop_back": 0.05}
RECT = {**FOOT, "cop_medial": 0.02, "cop_lateral": 0.04}
PULL_SWING = {"pull_duration": 0.4, "reaction_time": 0.15}  # the pull still acts 0.25 s
PULL_OVER = {"pull_duration": 0.1, "reaction_time": 0.2}  # over before lift-off


def foot_cases(n: int, seed: int = 5) -> dict[str, dict]:
    """The extension batches: finite foot, CoP rectangle (3D), pulls (SI units)."""
    base = cases(n, seed)
    lat = cases(n, seed, lateral=True)
    rng = np.random.default_rng(seed + 1)
    force = {"pull_force": rng.uniform(40.0, 120.0, n), "pelvis_height": base["pelvis_height"]}
    return {
        "finite foot": {**base, **FOOT},
        "finite foot 3D (CoP rectangle)": {**lat, **RECT},
        "pull during the swing": {**force, **PULL_SWING},
        "pull over before lift-off": {**force, **PULL_OVER},
        "pull during the swing + finite foot": {**force, **PULL_SWING, **FOOT},
        "lateral pull during the swing, 3D": {
            **force, "pull_force_y": -0.5 * force["pull_force"], "swing_y0": -0.2,
            **PULL_SWING, **RECT,
        },
    }  # fmt: skip
