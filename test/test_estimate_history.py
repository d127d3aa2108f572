"""The pose at a reading's stamp (continuous sensing): nearest estimate within the tolerance, or
dropped and counted; a reading newer than every estimate waits for its own."""
import numpy as np
import pytest

from dron_path.localization.estimate_history import EstimateHistory, ReadingPoses


def pose(x):
    return np.array([x, 0.0, 1.0, 0.0])


def test_the_nearest_estimate_within_the_tolerance_is_the_readings_pose():
    history = EstimateHistory(span=5.0)
    for k in range(10):
        history.add(10.0 + 0.02 * k, pose(k))
    assert history.at(10.051, 0.05)[0] == 3  # 10.06 is nearest
    assert history.at(10.5, 0.05) is None  # 0.32 s after the newest
    assert history.at(9.9, 0.05) is None
    assert history.at(9.96, 0.05)[0] == 0  # 0.04 s before the first: within


def test_the_history_forgets_what_is_older_than_its_span_and_restarts_with_the_clock():
    history = EstimateHistory(span=1.0)
    for k in range(30):
        history.add(0.1 * k, pose(k))
    assert history.stamps[0] >= 2.9 - 1.0 - 1e-9
    history.add(0.5, pose(99))  # the clock went back (a simulator restarted)
    assert list(history.stamps) == [0.5]
    with pytest.raises(ValueError, match="span must be positive"):
        EstimateHistory(0)


def test_a_reading_with_no_estimate_near_its_stamp_is_dropped_and_counted():
    readings = ReadingPoses(tolerance=0.05)
    readings.estimate(1.00, pose(1))
    readings.reading(1.01)  # an estimate 10 ms before: marked from it
    readings.estimate(1.02, pose(2))
    readings.reading(1.5)  # newer than every estimate: waits
    assert readings.take()[:, 0].tolist() == [1.0] and list(readings.waiting) == [1.5]
    readings.estimate(2.0, pose(3))  # the estimate was silent for 1 s: 1.5 has none within 0.05
    assert readings.take().shape == (0, 4) and readings.dropped == 1 and readings.marked == 1


def test_a_reading_waits_for_the_estimate_of_its_moment():
    readings = ReadingPoses(tolerance=0.05)
    readings.estimate(1.00, pose(1))
    readings.reading(1.03)  # the EKF's estimate for 1.03 is still on its way
    readings.estimate(1.04, pose(2))
    assert readings.take()[:, 0].tolist() == [2.0]  # 1.04 is nearer than 1.00


def test_a_tolerance_that_is_not_positive_is_refused():
    with pytest.raises(ValueError, match="stamp_tolerance must be positive"):
        ReadingPoses(tolerance=0.0)


def test_the_truth_of_a_reading_sits_in_the_same_row_as_its_pose():
    """Decided apart, the two streams split the readings between cycles differently (a flown square:
    492 poses against 502 truths in its first cycle) and a dropped reading shifted every truth after
    it by one: row k of both is now the same reading, and a dropped one loses both rows."""
    readings = ReadingPoses(tolerance=0.05, truth_wait=1.0)
    assert readings.take_both()[1] is None  # no truth yet: a real drone
    readings.truth(0.0, pose(100))
    for k in range(1, 6):
        readings.reading(1.0 * k)
        readings.truth(1.0 * k, pose(100 + k))  # the truth comes first ...
        if k != 3:  # ... the estimate of reading 3 never comes: dropped
            readings.estimate(1.0 * k + 0.01, pose(k))
    readings.reading(6.0)
    readings.estimate(6.02, pose(6))  # the estimate of 6 came, its truth not yet: it waits
    poses, truths = readings.take_both()
    assert poses[:, 0].tolist() == [1, 2, 4, 5] and truths[:, 0].tolist() == [101, 102, 104, 105]
    assert readings.dropped == 1 and list(readings.waiting) == [6.0]
    readings.truth(6.0, pose(106))
    poses, truths = readings.take_both()
    assert (poses[:, 0].tolist(), truths[:, 0].tolist()) == ([6], [106])
    readings.reading(7.0)  # its truth never comes: after truth_wait of estimates it is decided, NaN beside it
    readings.estimate(7.01, pose(7))
    readings.estimate(7.9, pose(8))
    assert readings.take_both()[0].shape == (0, 4) and list(readings.waiting) == [7.0]
    readings.estimate(8.1, pose(9))
    poses, truths = readings.take_both()
    assert poses[:, 0].tolist() == [7] and np.isnan(truths).all() and truths.shape == (1, 4)
