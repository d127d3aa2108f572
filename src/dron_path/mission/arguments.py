"""mission.launch's arguments, checked before anything starts: each wrong one gets one line saying
what is allowed, and the launch stops (it runs this as a command parameter, at parse time).

    rosrun dron_path check_mission map:=<map> method:=<planner> sensing:=<at_pose|continuous> \\
        target:=<fraction> max_cycles:=<n> real_time_factor:=<x> resume:=<folder> seed:=<n>
                                                               # an empty value: the node's default
"""

import math
import sys

from dron_path.mission.flown import SENSING
from dron_path.mission.log import MissionRecordError, read_record
from dron_path.planning import registry
from dron_path.world.maps import MapFileError, load_map

CHECKED = ("map", "method", "sensing", "target", "max_cycles", "real_time_factor", "resume", "seed")
PREFIX = "mission.launch: "  # each line's start: the launch file whose arguments they are


def _number(text):
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def problems(given):
    """One line per wrong argument of ``given`` ({name: text}; '' or absent: the default)."""
    found = []
    if given.get("map"):
        try:
            load_map(given["map"])
        except MapFileError as error:
            found.append(f"map:={given['map']}: {error}")
    if given.get("method"):
        try:
            registry.find(given["method"])
        except ValueError as error:
            found.append(f"method:={given['method']}: {error}")
    if given.get("sensing") and given["sensing"] not in SENSING:
        found.append(f"sensing:={given['sensing']}: what marks the map, one of {', '.join(SENSING)}")
    if given.get("target"):
        value = _number(given["target"])
        if value is None or not 0.0 < value <= 1.0:
            found.append(f"target:={given['target']}: the coverage fraction to land at, in (0, 1] (0.5: half the map)")
    if given.get("max_cycles"):
        value = _number(given["max_cycles"])
        if value is None or value < 1 or value != int(value):
            found.append(f"max_cycles:={given['max_cycles']}: a whole number of cycles, at least 1 (the thesis's 500)")
    if given.get("real_time_factor"):
        value = _number(given["real_time_factor"])
        if value is None or value < 0:
            found.append(f"real_time_factor:={given['real_time_factor']}: simulated seconds per wall second, "
                         "at least 0 (0: as fast as possible)")
    if given.get("seed"):
        value = _number(given["seed"])
        if value is None or value < 0 or value != int(value) or value >= 2 ** 31:
            found.append(f"seed:={given['seed']}: the sensor noise's seed, a whole number from 0 to 2147483647")
    if given.get("resume"):
        try:
            read_record(given["resume"])
        except MissionRecordError as error:
            found.append(f"resume:={given['resume']}: {error}")
    return found


def main(argv=None):
    """Exit 1 with one line per wrong argument (on stderr); print "ok" (the parameter's value) otherwise."""
    given = {}
    for item in sys.argv[1:] if argv is None else argv:
        name, separator, value = item.partition(":=")
        if not separator or name not in CHECKED:
            sys.exit(f"check_mission: {item!r} is not one of {', '.join(f'{n}:=' for n in CHECKED)}")
        given[name] = value
    found = problems(given)
    for line in found:
        print(f"{PREFIX}{line}", file=sys.stderr)
    if found:
        sys.exit(1)
    print("ok")
