"""A map's figures on stdout, for launch files' command= attributes: ``code_size`` is the floor
codes' printed size [m], which the tracker's model takes.

    rosrun dron_path map_info code_size [<map>]     # no map: the shared default (config/nodes.yaml)
"""
import sys

from dron_path.world.maps import MapFileError, default_map, load_map


def main(argv=None):
    argv = sys.argv if argv is None else argv
    if len(argv) not in (2, 3) or argv[1] != "code_size":
        sys.exit("usage: map_info code_size [<map>]")
    name = argv[2] if len(argv) == 3 else default_map()
    try:
        sizes = {marker.size for marker in load_map(name).qr_markers}
    except MapFileError as error:
        sys.exit(f"map_info: {error}")
    if len(sizes) != 1:
        sys.exit(f"map_info: map {name} has codes of {len(sizes)} sizes ({sorted(sizes)}); the tracker needs one")
    print(sizes.pop())
