"""The v1 observation layout extends v0's ``OBS`` block by block, and ``mirror_permutation``
gives the same answer for its ``FlatLayout`` and its ``(start, stop, name, kind)`` form."""

import numpy as np

from slung_env.envs.observation import OBS, OBS_LAYOUT, mirror_permutation
from slung_env.envs.tracking import (
    LOOKAHEAD_S,
    LOOKAHEAD_SIZE,
    TRACKING_OBS,
    TRACKING_OBS_LAYOUT,
    TRACKING_OBS_SIZE,
)


def test_v1_layout_starts_with_the_v0_layout() -> None:
    assert TRACKING_OBS.fields[:len(OBS.fields)] == OBS.fields
    assert TRACKING_OBS_SIZE == OBS.size + LOOKAHEAD_SIZE
    assert TRACKING_OBS.names()[len(OBS.fields):] == (
        *(f"lookahead_{h:g}s" for h in LOOKAHEAD_S), "reference_vel")
    assert TRACKING_OBS_LAYOUT[:len(OBS_LAYOUT)] == OBS_LAYOUT


def test_mirror_permutation_accepts_both_layout_forms() -> None:
    for flat, tuples in ((OBS, OBS_LAYOUT), (TRACKING_OBS, TRACKING_OBS_LAYOUT)):
        p1, s1 = mirror_permutation(flat)
        p2, s2 = mirror_permutation(tuples)
        np.testing.assert_array_equal(p1, p2)
        np.testing.assert_array_equal(s1, s2)
    p0, s0 = mirror_permutation()
    np.testing.assert_array_equal(p0, mirror_permutation(OBS)[0])
    np.testing.assert_array_equal(s0, mirror_permutation(OBS)[1])
