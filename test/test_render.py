"""render_mission refuses what is not a bag instead of picturing an empty room (no roscore)."""
import pytest

from dron_path.ros import render


def test_a_missing_bag_is_refused_by_name(tmp_path):
    with pytest.raises(SystemExit, match=f"render_mission: no bag at {tmp_path / 'mission.bag'}"):
        render.main([str(tmp_path / "mission.bag")])
    assert not (tmp_path / "mission.png").exists()
