"""A restarted EKF's placement: the last estimate carried over the gap by the dead-reckoning."""
from math import pi

import numpy as np
import pytest

from dron_path.localization.placement import carried_forward


def test_the_dead_reckonings_displacement_moves_the_last_estimate():
    moved = carried_forward([1.0, 0.2, 0.5, 0.0], [3.0, 4.0, 0.5, 0.0], [3.5, 4.0, 0.6, 0.0], 1.5, 5.0)
    np.testing.assert_allclose(moved, [1.5, 0.2, 0.6], atol=1e-9)


def test_the_displacement_is_turned_from_the_dead_reckonings_heading_into_the_estimates():
    # the dead-reckoning's yaw reads 90 degrees less than the estimate's: its +x is the estimate's +y
    moved = carried_forward([1.0, 1.0, 0.5, pi / 2], [0.0, 0.0, 0.5, 0.0], [0.4, 0.0, 0.5, 0.0], 1.0, 5.0)
    np.testing.assert_allclose(moved, [1.0, 1.4, 0.5], atol=1e-9)


@pytest.mark.parametrize("then, now", [(None, [0, 0, 0, 0]), ([0, 0, 0, 0], None),
                                       ([0, 0, 0, 0], [np.nan, 0, 0, 0])])
def test_no_dead_reckoning_carries_nothing(then, now):
    assert carried_forward([1.0, 1.0, 0.5, 0.0], then, now, 1.0, 5.0) is None


def test_a_dead_reckoning_that_restarted_meanwhile_is_not_believed():
    # back at its origin from 4 m away within 1 s: faster than the drone flies
    assert carried_forward([1.0, 1.0, 0.5, 0.0], [4.0, 0.0, 0.5, 0.0], [0.0, 0.0, 0.0, 0.0], 0.5, 5.0) is None
    # the same distance over 2 s is within 5 m/s
    assert carried_forward([1.0, 1.0, 0.5, 0.0], [4.0, 0.0, 0.5, 0.0], [0.0, 0.0, 0.5, 0.0], 2.0, 5.0) is not None
