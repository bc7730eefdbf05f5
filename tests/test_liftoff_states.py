"""The lift-off states of a batch as columns: per-case dictionaries, indexing, the checks' columns.

The reference is the plain construction the batch path used before the columns: one
dictionary of Python floats per case, built from the arrays' ``tolist()``.
"""

from __future__ import annotations

import numpy as np
import pytest

from lipsl.recovery.liftoff_states import KEYS, KEYS_3D, LiftoffStates


def _columns(shape, keys, seed=0):
    rng = np.random.default_rng(seed)
    cols = {k: rng.normal(size=shape) for k in keys}
    cols["time"] = np.full(shape, 0.15)  # one value for all cases (a repeated float)
    return cols


def _reference(cols):
    """One dictionary per case, built directly from the columns."""
    keys = list(cols)
    flat = [cols[k].reshape(-1).tolist() for k in keys]
    out = np.empty(len(flat[0]), dtype=object)
    for i in range(out.size):
        out[i] = {k: flat[j][i] for j, k in enumerate(keys)}
    return out.reshape(np.shape(cols["x0"]))


@pytest.mark.parametrize("keys", [KEYS, KEYS_3D])
@pytest.mark.parametrize("shape", [(7,), (3, 4), (0,)])
def test_dictionaries_equal_the_direct_construction(keys, shape):
    cols = _columns(shape, keys)
    states = LiftoffStates(cols)
    got, ref = states.objects(), _reference(cols)
    assert got.shape == ref.shape == shape and got.dtype == object
    for idx in np.ndindex(shape):
        assert list(got[idx]) == list(keys)  # the key order of the JSON
        assert got[idx] == ref[idx]
        assert all(type(v) is float for v in got[idx].values())
        assert states[idx] == ref[idx]  # one case without writing the batch out


def test_indexing_picks_the_same_cases_as_the_object_array():
    cols = _columns((3, 4), KEYS_3D, seed=1)
    states, ref = LiftoffStates(cols), _reference(cols)
    for index in (1, (slice(None), 2), np.array([True, False, True]), (..., -1), [2, 0, 0]):
        picked = states[index]
        assert isinstance(picked, LiftoffStates)
        want = ref[index]
        assert picked.shape == want.shape
        assert list(picked.objects().reshape(-1)) == list(want.reshape(-1))
    assert states[2, 3] == ref[2, 3]
    assert states.reshape((12,))[5] == ref.reshape(-1)[5]


def test_columns_for_the_checks_and_zeros_for_the_frontal_plane():
    cols = _columns((5,), KEYS, seed=2)
    states = LiftoffStates(cols)
    np.testing.assert_array_equal(states.column("v0"), cols["v0"])
    np.testing.assert_array_equal(states.column("y0"), np.zeros(5))
    np.testing.assert_array_equal(states.column("vy0"), np.zeros(5))


def test_columns_in_another_order_are_refused():
    cols = _columns((2,), KEYS)
    with pytest.raises(ValueError, match="columns"):
        LiftoffStates({"v0": cols["v0"], "x0": cols["x0"], "time": cols["time"]})
