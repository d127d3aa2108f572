"""Prints one closing line for `make test`: the pytest and rostest JUnit results added up."""
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path


def suites(path):
    """The testsuites of a JUnit file; a file that is not XML (a test node killed while writing it)
    is one suite with one error, named."""
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError as error:
        print(f"{path}: not a JUnit result ({error}): counted as an error", file=sys.stderr)
        return [ElementTree.Element("testsuite", tests="1", errors="1")]
    return [root] if root.tag == "testsuite" else root.findall("testsuite")


def failed_cases(suite):
    """The names (class.name) of a suite's failed or erroring test cases."""
    return [f"{case.get('classname', '')}.{case.get('name', '')}".lstrip(".")
            for case in suite.iter("testcase")
            if case.find("failure") is not None or case.find("error") is not None]


def main(folder):
    totals = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
    names = []
    # pytest's files (its unit and system tiers) and each rostest test node's cases (rosunit-*.xml);
    # a .test file's own rostest-*.xml holds one case for the whole launch (passed even when a case
    # inside failed), counted only when the launch itself failed (a test node that crashed or never
    # reported)
    files = sorted(Path(folder).glob("pytest*.xml")) + sorted(Path(folder).rglob("rosunit-*.xml"))
    for path in files:
        for suite in suites(path):
            for key in totals:
                totals[key] += int(suite.get(key, 0) or 0)
            names += failed_cases(suite)
    launches = sorted(Path(folder).rglob("rostest-*.xml"))
    for path in launches:
        for suite in suites(path):
            broken = int(suite.get("failures", 0) or 0) + int(suite.get("errors", 0) or 0)
            totals["tests"] += broken
            totals["errors"] += broken
            if broken:
                names.append(f"{path.name}: the launch itself")
    files += launches
    failed = totals["failures"] + totals["errors"]
    passed = totals["tests"] - failed - totals["skipped"]
    for name in names:  # the closing lines name what failed: a CI log's tail is often all one sees
        print(f"failed: {name}")
    print(f"tests: {passed} passed, {failed} failed, {totals['skipped']} skipped")
    return 1 if failed or not files else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
