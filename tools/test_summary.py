"""Prints one closing line for `make test`: the pytest and rostest JUnit results added up."""
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path


def main(folder):
    totals = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
    # pytest's file, and rostest's one per .test file (its rosunit-*.xml repeat the same cases)
    files = sorted(Path(folder).glob("pytest.xml")) + sorted(Path(folder).rglob("rostest-*.xml"))
    for path in files:
        root = ElementTree.parse(path).getroot()
        suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
        for suite in suites:
            for key in totals:
                totals[key] += int(suite.get(key, 0) or 0)
    failed = totals["failures"] + totals["errors"]
    passed = totals["tests"] - failed - totals["skipped"]
    print(f"tests: {passed} passed, {failed} failed, {totals['skipped']} skipped")
    return 1 if failed or not files else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
