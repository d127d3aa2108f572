"""rosrun dron_path planners [--load module:Class ...]: every planner ``method:=`` can name, with
the configuration keys each reads and their defaults (dron_path.planning.registry)."""

import argparse
import sys

from dron_path import settings
from dron_path.planning import registry


def describe(registration, config):
    """The lines of one planner: its name, origin and summary, then each key it reads = its default."""
    lines = [f"{registration.name}  ({registration.origin})", f"    {registration.summary}" if registration.summary
             else "    (no docstring)"]
    for section, keys in registration.reads.items():
        values = registration.defaults if section == registry.OUTSIDE_SECTION else config[section]
        for key in values if keys is None else keys:
            lines.append(f"    {section}/{key}: {values[key]!r}")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--load", nargs="+", default=[], metavar="MODULE:CLASS",
                        help="outside planners named by their class, listed after the registered ones")
    args = parser.parse_args(argv)
    config = settings.defaults("coverage.yaml")
    try:
        found = list(registry.registered().values()) + [registry.find(name) for name in args.load]
    except ValueError as error:
        print(f"planners: {error}", file=sys.stderr)
        return 1
    for registration in found:
        print("\n".join(describe(registration, config)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
