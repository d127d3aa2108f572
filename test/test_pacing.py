"""The flat-out simulation's pacing by the estimate (dron_path.sim.pacing), on a fake clock."""
import pytest

from dron_path.sim.pacing import EstimatePacing


class FakeClock:
    """Wall time that moves only when slept on."""

    def __init__(self):
        self.now = 100.0
        self.slept = []

    def __call__(self):
        return self.now

    def sleep(self, seconds):
        self.slept.append(seconds)
        self.now += seconds


def pacing(max_lead=0.1, lead_wait=0.5):
    clock = FakeClock()
    return EstimatePacing(max_lead, lead_wait, clock=clock, sleep=clock.sleep), clock


def test_no_estimate_yet_or_one_close_behind_holds_nothing():
    pace, clock = pacing()
    assert pace.before_step(0.0) is None and not clock.slept  # nothing heard: nothing to wait for
    pace.estimate(1.0)
    assert pace.before_step(1.05) is None and not clock.slept  # within max_lead
    assert pace.waited == 0.0


def test_an_estimate_that_catches_up_ends_the_wait():
    pace, clock = pacing()
    pace.estimate(1.0)
    calls = []

    def sleep(seconds):  # the estimate arrives during the third poll
        calls.append(seconds)
        clock.now += seconds
        if len(calls) == 3:
            pace.estimate(1.95)
    pace.sleep = sleep
    assert pace.before_step(2.0) is None and len(calls) == 3 and not pace.silent
    assert pace.waited == pytest.approx(sum(calls))


def test_a_silent_estimate_keeps_the_pace_so_far_until_it_moves():
    pace, clock = pacing()
    pace.before_step(0.0)  # the first step: the pace is counted from here
    clock.now += 2.0        # 6 s simulated in 2 s of wall time: 3 x real time ...
    pace.estimate(6.0)
    clock.now += 0.0
    assert pace.before_step(6.5) == "silent"  # ... then the estimate stands still for lead_wait
    assert pace.silent and pace.waited == pytest.approx(0.5, abs=0.01)
    assert pace.kept_pace == pytest.approx(6.5 / 2.5, rel=0.01)
    clock.slept.clear()
    began = clock.now
    for step in range(1, 401):  # 2 s of simulated time at 200 Hz
        pace.before_step(6.5 + step / 200)
    assert clock.now - began == pytest.approx(2.0 / pace.kept_pace, abs=0.01)  # not 0: no race ahead
    pace.estimate(6.0)  # the same stamp again: still silent
    assert pace.silent
    pace.estimate(8.4)  # it moves: waiting for it again
    assert not pace.silent and pace.before_step(8.45) is None


def test_a_stop_ends_the_wait_at_once():
    pace, clock = pacing(lead_wait=60.0)
    pace.estimate(1.0)
    assert pace.before_step(5.0, should_stop=lambda: True) == "silent" and clock.now - 100.0 < 0.01


def test_negative_settings_are_refused():
    with pytest.raises(ValueError, match="max_lead"):
        EstimatePacing(-0.1, 0.5)
