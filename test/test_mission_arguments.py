"""The mission's launch arguments checked before anything starts, and a results folder's conclusion
(no roscore)."""
import csv

import pytest

from dron_path.mission import arguments
from dron_path.mission.log import conclude, write_failed


@pytest.mark.parametrize("name, value, says", [
    ("method", "foo", "unknown method 'foo'; choose from Powell"),
    ("sensing", "sideways", "sensing:=sideways: what marks the map, one of at_pose, continuous"),
    ("map", "nonexistent", "no such map file (shipped maps: H, L, office, square)"),
    ("target", "1.5", "in (0, 1]"), ("target", "0", "in (0, 1]"), ("target", "nan", "in (0, 1]"),
    ("max_cycles", "-3", "at least 1"), ("max_cycles", "2.5", "a whole number"),
    ("real_time_factor", "-1", "at least 0"), ("resume", "/nonexistent", "cannot read the mission's record"),
    ("seed", "-1", "a whole number from 0"), ("seed", "1.5", "a whole number from 0"), ("seed", "x", "whole number")])
def test_each_wrong_argument_gets_one_line_saying_what_is_allowed(name, value, says):
    found = arguments.problems({name: value})
    assert len(found) == 1 and found[0].startswith(f"{name}:={value}: ") and says in found[0], found


def test_right_and_empty_arguments_pass(capsys):
    assert arguments.problems({"map": "L", "method": "setcover", "target": "1", "max_cycles": "500",
                               "real_time_factor": "0", "resume": "", "seed": "7"}) == []
    arguments.main(["map:=", "method:=", "target:=0.5"])
    assert capsys.readouterr().out == "ok\n"


def test_main_exits_1_with_a_line_per_problem(capsys):
    with pytest.raises(SystemExit) as stopped:
        arguments.main(["method:=foo", "target:=2"])
    assert stopped.value.code == 1
    lines = capsys.readouterr().err.splitlines()
    assert [line.split(":=")[0] for line in lines] == [f"{arguments.PREFIX}method", f"{arguments.PREFIX}target"]
    with pytest.raises(SystemExit, match="'colour:=red' is not one of map:="):
        arguments.main(["colour:=red"])


def test_a_folder_concludes_done_only_when_its_summary_says_done(tmp_path):
    done, line = conclude(tmp_path / "never")
    assert not done and "failed: the mission never started" in line
    summary = next(csv.DictReader(open(tmp_path / "never" / "summary.csv")))
    assert summary["ended"].startswith("failed: ")
    write_failed(tmp_path / "bad", "square", "foo", "optimizer: unknown method 'foo'")
    assert conclude(tmp_path / "bad") == (False, f"{tmp_path / 'bad'}: failed: optimizer: unknown method 'foo', "
                                                 "coverage 0.0 in 0 cycles")
    (tmp_path / "ok").mkdir()
    (tmp_path / "ok" / "summary.csv").write_text("map,ended,cycles,coverage\nsquare,done,3,0.2\n")
    assert conclude(tmp_path / "ok") == (True, f"{tmp_path / 'ok'}: done, coverage 0.2 in 3 cycles")
