"""The mission's events as data: what the optimizer, its mission watch and flight_guard decided
(dron_path/MissionEvent on /mission_events), one row each in the results folder's events.csv,
appended as they happen so that a mission killed mid-flight keeps what it had decided."""

import csv
from dataclasses import dataclass, fields
from pathlib import Path

WAITED, PLACED, RESTORED, GOAL, GUARDED, STOPPED, DONE = (
    "waited", "placed", "restored", "goal", "guarded", "stopped", "done")  # msg/MissionEvent.msg's kinds
KINDS = (WAITED, PLACED, RESTORED, GOAL, GUARDED, STOPPED, DONE)
FILENAME = "events.csv"


@dataclass(frozen=True)
class Event:
    time: float   # [s] ROS time of the decision (simulated time in simulation)
    source: str   # the node that decided
    kind: str     # one of KINDS
    subject: str  # what it concerns: a node, a mode, an outcome
    reason: str   # why, in words

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"event kind {self.kind!r} is not one of {', '.join(KINDS)}")


COLUMNS = tuple(field.name for field in fields(Event))


class EventsFile:
    """events.csv in ``folder``, appended to and flushed one event at a time."""

    def __init__(self, folder):
        self.path = Path(folder) / FILENAME

    def append(self, event):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        new = not self.path.exists()
        with open(self.path, "a", newline="") as stream:
            writer = csv.writer(stream)
            if new:
                writer.writerow(COLUMNS)
            writer.writerow([f"{event.time:.3f}", event.source, event.kind, event.subject, event.reason])


def read_events(folder):
    """The Events of a results folder, in the order they were written ([] when it has none)."""
    path = Path(folder) / FILENAME
    if not path.exists():
        return []
    with open(path, newline="") as stream:
        return [Event(float(row["time"]), row["source"], row["kind"], row["subject"], row["reason"])
                for row in csv.DictReader(stream)]


def account(events, respawns=0, respawned=True):
    """A short account of a run: respawns (counted by whoever watched the processes), placements,
    waits, restorations, flight_guard's modes in order; "-" when nothing happened."""
    notes = [f"respawned x{respawns}"] if respawns else []
    kinds = [event.kind for event in events]
    if PLACED in kinds:
        notes.append("EKF placed at the last estimate")
    if kinds.count(WAITED):
        notes.append(f"optimizer waited x{kinds.count(WAITED)}")
    if RESTORED in kinds:
        notes.append("seen set restored")
    modes = []
    for event in events:
        if event.kind == GUARDED and event.subject not in modes and event.subject not in ("nominal", "reset"):
            modes.append(event.subject)
    if modes:
        notes.append("flight_guard " + ", ".join(modes))
    if not respawned:
        notes.append("not respawned")
    return ", ".join(notes) or "-"
