"""The drone's state and battery read from a raw ardrone_autonomy/Navdata, as genpy would deserialize them."""
from io import BytesIO

import pytest

from dron_path.msg import Navdata
from dron_path.ros.navdata_state import state_and_battery


def serialized(message):
    buffer = BytesIO()
    message.serialize(buffer)
    return buffer.getvalue()


@pytest.mark.parametrize("frame_id", ["", "ardrone_base_link", "ü" * 7])
def test_state_and_battery_match_the_full_message(frame_id):
    navdata = Navdata(batteryPercent=37.5, state=4, altd=812, tags_count=2, tags_type=[1, 2])
    navdata.header.frame_id = frame_id
    navdata.header.seq = 123456
    assert state_and_battery(serialized(navdata)) == (4, pytest.approx(37.5))


def test_a_short_buffer_is_refused_by_its_length():
    raw = serialized(Navdata(state=3))
    with pytest.raises(ValueError, match=r"not a Navdata message \(18 bytes\)"):
        state_and_battery(raw[:18])
