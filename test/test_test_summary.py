"""tools/test_summary.py: `make test`'s closing lines count every result and name each failure."""
import subprocess
import sys
from pathlib import Path

SUMMARY = Path(__file__).resolve().parents[1] / "tools" / "test_summary.py"

PYTEST = """<testsuites><testsuite tests="3" failures="1" errors="0" skipped="1">
<testcase classname="test.test_a" name="test_ok"/>
<testcase classname="test.test_a" name="test_broken"><failure message="assert 1 == 2"/></testcase>
<testcase classname="test.test_a" name="test_skipped"><skipped/></testcase>
</testsuite></testsuites>"""


def _summary(folder):
    return subprocess.run([sys.executable, str(SUMMARY), str(folder)], capture_output=True, text=True)


def test_a_failure_is_counted_and_named_across_both_tiers(tmp_path):
    (tmp_path / "pytest-unit.xml").write_text(PYTEST)
    (tmp_path / "pytest-system.xml").write_text('<testsuite tests="1" failures="0"><testcase name="flies"/></testsuite>')
    result = _summary(tmp_path)
    assert result.returncode == 1
    assert "failed: test.test_a.test_broken" in result.stdout
    assert result.stdout.strip().splitlines()[-1] == "tests: 2 passed, 1 failed, 1 skipped"


def test_a_launch_that_broke_is_named_and_a_clean_run_passes(tmp_path):
    (tmp_path / "pytest.xml").write_text(PYTEST.replace('failures="1"', 'failures="0"')
                                         .replace('<failure message="assert 1 == 2"/>', ""))
    assert _summary(tmp_path).returncode == 0
    rostest = tmp_path / "rostest" / "dron_path"
    rostest.mkdir(parents=True)
    (rostest / "rostest-test_x.xml").write_text('<testsuite tests="1" failures="0" errors="1">'
                                                '<testcase name="x"><error/></testcase></testsuite>')
    result = _summary(tmp_path)
    assert result.returncode == 1
    assert "failed: rostest-test_x.xml: the launch itself" in result.stdout
