"""How a flat-out simulation (real_time_factor 0, simulated time) is paced by the localization.

Flat out, the drone must not outrun its own localization on a busy machine: stepping waits while
simulated time is more than ``max_lead`` ahead of the newest estimate's stamp, for at most
``lead_wait`` of wall time.  Past that the estimate is taken as silent (a dead EKF, or one starved
of its measurements by a dropped link), and until it moves again the simulation keeps the pace it
had: simulated over wall seconds since it started.  Racing ahead instead, a 2 s link drop took 80 ms
of wall time, too short for flight_guard's watch to be scheduled once, so the fault was never seen
as a fault.  Plain Python with an injected clock and sleep, so it is tested without ROS.
"""

import time

POLL = 0.0005     # [s of wall time] between looks at the estimate while waiting for it
MIN_SLEEP = 0.002  # [s of wall time] a shorter lead is not worth a sleep


class EstimatePacing:
    """``estimate(stamp)`` from the estimate's subscriber; ``before_step(sim_time)`` before each step
    (it blocks as the pacing says); ``waited`` [s of wall time] spent waiting for the estimate,
    ``silent`` whether the estimate is taken as silent (the pace kept is ``kept_pace``)."""

    def __init__(self, max_lead, lead_wait, clock=time.monotonic, sleep=time.sleep):
        if max_lead < 0 or lead_wait < 0:
            raise ValueError(f"max_lead and lead_wait must be >= 0, got {max_lead}, {lead_wait}")
        self.max_lead, self.lead_wait = float(max_lead), float(lead_wait)
        self.clock, self.sleep = clock, sleep
        self.lead_stamp = None   # [s of sim time] the newest estimate's stamp, None: nothing to wait for
        self.gave_up_at = None   # the stamp the estimate stood at when waiting stopped
        self.waited = 0.0
        self.kept_pace = None    # [sim s / wall s] kept while the estimate is silent
        self._start = None       # (wall, sim) of the first step
        self._silent_since = None  # (wall, sim) when the estimate was taken as silent

    @property
    def silent(self):
        return self.gave_up_at is not None

    def estimate(self, stamp):
        """An estimate stamped ``stamp`` [s of sim time]: waiting resumes once it moves."""
        if self.gave_up_at is None or stamp > self.gave_up_at:
            self.lead_stamp, self.gave_up_at, self._silent_since = stamp, None, None

    def before_step(self, sim_time, should_stop=lambda: False):
        """Wait as the pacing says before stepping from ``sim_time``; returns "silent" when this call
        took the estimate as silent (the caller says so once), else None."""
        now = self.clock()
        if self._start is None:
            self._start = (now, sim_time)
        if self._silent_since is not None:
            self._keep_pace(sim_time)
            return None
        if self.lead_stamp is None or sim_time - self.lead_stamp <= self.max_lead:
            return None
        began = now
        while self.lead_stamp is not None and sim_time - self.lead_stamp > self.max_lead:
            if self.clock() - began > self.lead_wait or should_stop():
                self.waited += self.clock() - began
                self._go_silent(sim_time)
                return "silent"
            self.sleep(POLL)
        self.waited += self.clock() - began
        return None

    def _go_silent(self, sim_time):
        now = self.clock()
        wall0, sim0 = self._start
        self.kept_pace = (sim_time - sim0) / (now - wall0) if now > wall0 else None
        self.gave_up_at, self.lead_stamp = self.lead_stamp, None
        self._silent_since = (now, sim_time)

    def _keep_pace(self, sim_time):
        if not self.kept_pace:
            return
        wall0, sim0 = self._silent_since
        ahead = (sim_time - sim0) / self.kept_pace - (self.clock() - wall0)
        if ahead > MIN_SLEEP:
            self.sleep(ahead)
