"""Discrete local minima of a tabulated grid (the multi-step planner's starts)."""

import itertools

import numpy as np
import pytest

from lipsl.recovery.plan_grid import digits, local_minima


def _brute_minima(vals: np.ndarray) -> list[tuple[int, ...]]:
    """Grid points no neighbour (all 3^n - 1) is below, by direct enumeration."""
    out = []
    for idx in itertools.product(*(range(s) for s in vals.shape)):
        neighbours = [
            tuple(i + d for i, d in zip(idx, step, strict=True))
            for step in itertools.product((-1, 0, 1), repeat=vals.ndim)
        ]
        inside = [
            q for q in neighbours if all(0 <= i < s for i, s in zip(q, vals.shape, strict=True))
        ]
        if all(vals[q] >= vals[idx] for q in inside):
            out.append(idx)
    return out


@pytest.mark.parametrize("n", [1, 2, 3])
def test_digits_inverts_the_flat_index(n):
    na = 5
    out = np.empty(n, np.int64)
    for flat in range(na**n):
        digits(flat, na, n, out)
        assert tuple(out) == np.unravel_index(flat, (na,) * n)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_the_best_minimum_is_the_grid_minimum_and_all_are_true_minima(n):
    rng = np.random.default_rng(n)
    na = 9
    axis = np.linspace(-2.0, 2.0, na)
    grid = np.meshgrid(*(axis,) * n, indexing="ij")
    # a cost with several separated dips plus noise-free structure
    vals = sum(np.cos(2.2 * g) + 0.1 * g for g in grid) + 0.01 * rng.standard_normal(grid[0].shape)
    found = local_minima(vals.ravel(), na, n, 4)
    brute = _brute_minima(vals)
    assert len(found) >= 1
    assert np.unravel_index(found[0], vals.shape) == np.unravel_index(vals.argmin(), vals.shape)
    flat_vals = vals.ravel()[found]
    assert np.all(np.diff(flat_vals) >= 0), "best first"
    for f in found:
        assert tuple(int(i) for i in np.unravel_index(f, vals.shape)) in brute


def test_a_plateau_of_two_adjacent_minima_is_one_start():
    vals = np.array([3.0, 1.0, 1.0, 3.0, 2.0, 0.5, 2.0])
    found = local_minima(vals, vals.size, 1, 5)
    assert sorted(found.tolist()) == [1, 5]
    assert found[0] == 5
