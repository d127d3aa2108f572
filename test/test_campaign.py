"""Campaigns (dron_path.campaign) without a master: the file read strictly, seeds and perturbations,
the state of runs, the aggregation against numpy's, and the embedded cluster bound to loopback."""
import json
import math
from pathlib import Path

import numpy as np
import psutil
import pytest
import yaml

from dron_path.campaign import spec, store, table
from dron_path.campaign.main import main as campaign_main
from dron_path.planning import registry
from dron_path.planning.experiment import load_config, make_coverage
from dron_path.planning.perturbation import Perturbation

ROOT = Path(__file__).resolve().parents[1]
GOOD = {"results": "unused", "seed": 3, "groups": [
    {"name": "off", "kind": "offline", "maps": ["square"], "methods": ["Powell", "greedy"], "replicates": 2},
    {"name": "fly", "kind": "flown", "maps": ["square"], "methods": ["setcover"], "replicates": 1,
     "arguments": {"target": 0.1}}]}


def write(tmp_path, document):
    path = tmp_path / "campaign.yaml"
    path.write_text(yaml.safe_dump(document))
    return path


def changed(**group_changes):
    document = json.loads(json.dumps(GOOD))
    for key, value in group_changes.items():
        index, _, name = key.partition("__")
        document["groups"][int(index[1:])][name] = value
    return document


def test_a_good_file_gives_every_run_once_with_its_seed(tmp_path):
    campaign = spec.load(write(tmp_path, GOOD))
    assert [run.id for run in campaign.runs] == [
        "off-none-thesis-square-Powell-r00", "off-none-thesis-square-Powell-r01", "off-none-thesis-square-greedy-r00",
        "off-none-thesis-square-greedy-r01", "fly-square-setcover-r00"]
    seeds = {run.id: run.seed for run in campaign.runs}
    assert seeds["off-none-thesis-square-Powell-r00"] == seeds["off-none-thesis-square-greedy-r00"]  # one noise
    assert seeds["off-none-thesis-square-Powell-r00"] != seeds["off-none-thesis-square-Powell-r01"]  # per replicate
    assert campaign.flown[0].arguments == {"target": "0.1"}
    assert spec.load(write(tmp_path, GOOD)).runs == campaign.runs  # the same file, the same seeds


@pytest.mark.parametrize("document, says", [
    (dict(GOOD, colour="red"), "unknown key 'colour'"),
    (dict(GOOD, resuls="x"), "did you mean 'results'"),
    ({"seed": 1, "groups": GOOD["groups"]}, "results is missing"),
    (dict(GOOD, groups=[]), "groups is empty"),
    (changed(g0__maps=["nowhere"]), "groups[1]/maps: nowhere: no such map file"),
    (changed(g0__methods=["Powel"]), "groups[1]/methods: unknown method 'Powel'"),
    (changed(g0__replicates=0), "groups[1]/replicates must be at least 1"),
    (changed(g0__replicates=1.5), "groups[1]/replicates must be a whole number"),
    (changed(g0__flight="perfect"), "groups[1]/flight must be one of none, ideal"),
    (changed(g0__config={"optimizer": {"max_cycle": 3}}), "unknown parameter(s) max_cycle"),
    (changed(g0__config={"sensing": {"mode": "continuous"}}), "groups[1]/config/sensing/mode: continuous marks the "
                                                               "readings of a flight, and flight none flies none"),
    (changed(g0__arguments={"target": 0.1}), "groups[1]/arguments: a offline group has no arguments"),
    (changed(g1__arguments={"target": 1.5}), "groups[2]/arguments: target:=1.5: the coverage fraction"),
    (changed(g1__arguments={"colour": "red"}), "groups[2]/arguments: unknown key 'colour'"),
    (changed(g1__arguments={"resume": "/x"}), "groups[2]/arguments: unknown key 'resume'"),  # the campaign's own
    (changed(g1__kind="flying"), "groups[2]/kind must be one of offline, flown"),
    (changed(g1__timeout=-1), "groups[2]/timeout must be positive"),
])
def test_a_bad_file_is_refused_naming_the_key_and_the_reason(tmp_path, document, says):
    with pytest.raises(spec.CampaignError) as refused:
        spec.load(write(tmp_path, document))
    assert says in str(refused.value), str(refused.value)


def test_two_groups_giving_one_id_are_refused(tmp_path):
    document = changed()
    document["groups"].append(dict(document["groups"][0]))
    with pytest.raises(spec.CampaignError, match="give their groups different names"):
        spec.load(write(tmp_path, document))


def test_a_bad_file_runs_nothing_and_exits_2(tmp_path, capsys):
    results = tmp_path / "results"
    path = write(tmp_path, dict(changed(g0__replicates=0), results=str(results)))
    assert campaign_main([str(path)]) == 2
    assert "replicates must be at least 1" in capsys.readouterr().err
    assert not results.exists()


def test_replicate_0_is_the_loop_itself_and_a_seed_moves_starts_and_grid():
    unmoved = Perturbation.from_dict({})
    starts = np.arange(80, dtype=float).reshape(20, 4)
    np.testing.assert_array_equal(unmoved.starts(starts), starts)
    assert unmoved.grid_offset(0.25, 16) == (0.0, 0.0, 0.0)
    moved = Perturbation.from_dict({"seed": 11}).starts(starts)
    shift = np.linalg.norm(moved[:, :3] - starts[:, :3], axis=1)
    np.testing.assert_allclose(shift, 0.001, rtol=1e-9)
    np.testing.assert_allclose(np.abs(moved[:, 3] - starts[:, 3]), np.radians(0.1), rtol=1e-9)
    np.testing.assert_array_equal(Perturbation.from_dict({"seed": 11}).starts(starts), moved)  # seeded
    offset = Perturbation.from_dict({"seed": 11}).grid_offset(0.25, 16)
    assert all(0 <= o for o in offset) and offset[0] < 0.25 and offset[2] < 2 * math.pi / 16
    assert Perturbation.from_dict({"seed": 12}).grid_offset(0.25, 16) != offset
    with pytest.raises(ValueError, match="seed must be null or a whole number"):
        Perturbation.from_dict({"seed": -1})


def _cycles(method, seed, cycles=6):
    config = load_config()
    config["sonar"]["occlusion"] = False
    config["perturbation"]["seed"] = seed
    loop = registry.make(make_coverage("square", config), method, config)
    return np.array([c.pose for c in loop.run(max_cycles=cycles)])


@pytest.mark.parametrize("method", ["Powell", "greedy"])
def test_the_same_seed_gives_the_same_offline_cycles_and_another_seed_other_ones(method):
    first = _cycles(method, 5)
    np.testing.assert_array_equal(first, _cycles(method, 5))
    assert not np.array_equal(first, _cycles(method, 6))
    assert not np.array_equal(first, _cycles(method, None))


def test_spread_equals_numpys_median_range_and_iqr():
    rng = np.random.default_rng(4)
    values = rng.integers(80, 200, size=12).astype(float)
    cell = table.spread(values)
    assert cell["median"] == pytest.approx(np.median(values))
    assert (cell["low"], cell["high"]) == (values.min(), values.max())
    q25, q75 = np.percentile(values, [25, 75])
    assert cell["iqr"] == pytest.approx(q75 - q25)
    assert table.spread(values[:9])["iqr"] is None  # under 10 replicates: no IQR
    censored = table.spread([100.0, 120.0, math.inf])  # a replicate that never reached it
    assert censored["median"] == 120.0 and censored["high"] == math.inf


def _row(replicate, cycles_to_100, group="g", method="Powell"):
    return {"id": f"{method}-{replicate}", "group": group, "kind": "offline", "map": "square", "method": method,
            "state": store.DONE, "cycles_to_25": 8, "cycles_to_50": 20, "cycles_to_75": 40,
            "cycles_to_100": cycles_to_100, "coverage": 1.0 if cycles_to_100 != "" else 0.97, "cycles": 150,
            "path_m": 100.0, "sim_seconds": "", "wall_seconds": 3.0}


def test_the_table_aggregates_replicates_and_marks_the_thesis_figure():
    rows = [_row(r, c) for r, c in enumerate((150, 160, 175, ""))]
    cell = table.aggregate(rows)[0]
    assert cell["n"] == 4 and cell["figures"]["cycles_to_100"]["low"] == 150
    assert cell["figures"]["cycles_to_100"]["high"] == math.inf
    assert cell["thesis"]["cycles_to_100"] == (169.0, True)   # 169 lies within 150-never
    assert cell["thesis"]["cycles_to_50"] == (28.0, False)    # every replicate took 20
    text = table.markdown([cell])
    assert "| Powell | 4 of 4 | 8 | 20 | 40 | 167.5 [150-never] | 8/28*/44*/169 |" in text


def test_a_flown_table_shows_the_ground_truth_and_the_estimate_errors():
    rows = [dict(_row(r, c), kind="flown", coverage_truth=truth, estimate_error_p95_m=0.1,
                 reading_error_p95_m=reading) for r, (c, truth, reading) in
            enumerate(((12, 0.9990, 0.05), (13, 0.9996, 0.07), (12, 1.0, "")))]
    cell = table.aggregate(rows)[0]
    assert cell["figures"]["coverage_truth"]["low"] == 0.999 and cell["figures"]["reading_error_p95_m"]["n"] == 2
    text = table.markdown([cell])
    assert "from the ground truth [%] | estimate error p95 [m] | at the readings p95 [m] |" in text
    assert "| 100.0 [99.9-100.0] | 0.10 | 0.06 [0.05-0.07] |" in text
    assert "from the ground truth" not in table.markdown(table.aggregate([_row(0, 150)]))  # offline: not


def test_the_comparison_with_the_thesis_names_the_closest_group_per_figure():
    rows = [_row(r, c, group="near") for r, c in enumerate((165, 169, 180))]
    rows += [_row(r, c, group="far") for r, c in enumerate((300, 320, ""))]
    for row in rows[3:]:
        row["id"], row["cycles_to_50"] = "far-" + row["id"], 28  # "far" is the thesis's to 50 %
    text = table.thesis_comparison(table.aggregate(rows))
    # near: 25 % (8) and 100 % (169) inside, 50 % (20 against 28) and 75 % (40 against 44) not
    assert "| near | 2 of 4 |" in text and "| far | 2 of 4 |" in text
    assert "| square | Powell | 100 % | 169 | 169 (near) | near |" in text
    assert "| square | Powell | 50 % | 28 | 28 (far) | far |" in text
    assert table.distance(math.inf, math.inf) == 0.0 and table.distance(200.0, math.inf) == math.inf
    assert table.distance(338.0, 169.0) == pytest.approx(math.log(2.0))
    assert table.thesis_comparison(table.aggregate([dict(rows[0], map="office")])) == ""  # no thesis cell


def test_a_record_is_written_whole_and_read_back(tmp_path):
    store.write(tmp_path, "a-run", {"state": store.RUNNING, "attempts": [{"attempt": 1}]})
    assert store.read(tmp_path, "a-run")["state"] == store.RUNNING
    assert store.read(tmp_path, "none") is None
    assert list((tmp_path / "runs" / "a-run").iterdir()) == [tmp_path / "runs" / "a-run" / "run.json"]


def test_the_embedded_cluster_listens_on_loopback_only():
    from dron_path.campaign.engine import local_client

    client = local_client(1, dashboard=True)
    try:
        processes = [psutil.Process()] + psutil.Process().children(recursive=True)
        listening = [c.laddr for p in processes for c in p.net_connections(kind="inet") if c.status == psutil.CONN_LISTEN]
        assert listening, "the cluster listens nowhere?"
        assert all(address.ip in ("127.0.0.1", "::1") for address in listening), listening
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()


@pytest.mark.parametrize("path", sorted((ROOT / "campaigns").glob("*.yaml")),
                         ids=lambda p: p.name)
def test_every_shipped_campaign_reads(path):
    campaign = spec.load(path)
    assert campaign.runs and str(campaign.results).startswith("results/campaigns/")


def test_a_map_files_band_plot_is_named_by_its_stem(tmp_path):
    results = tmp_path / "results"
    folder = store.run_folder(results, "g-square_0.05-Powell-r00")
    folder.mkdir(parents=True)
    (folder / "cycles.csv").write_text("cycle,coverage\n1,0.3\n2,0.6\n")
    rows = [{"id": "g-square_0.05-Powell-r00", "state": store.DONE, "group": "g",
             "map": "config/maps/density/square_0.05.yaml", "method": "Powell"}]
    (written,) = table.plot_bands(results, rows, tmp_path)
    assert written == tmp_path / "coverage_g_square_0.05.png" and written.stat().st_size > 1000


def test_runs_start_in_the_files_order(tmp_path):
    """Dask runs tasks of one priority in no set order: the engine gives each run its place in the
    file, so with one worker the groups run as written (a campaign puts its slow groups last)."""
    import subprocess
    import sys

    results = tmp_path / "results"
    names = ["zulu", "alpha", "mike"]  # neither alphabetical nor reversed
    path = write(tmp_path, {"results": str(results), "groups": [
        {"name": name, "kind": "offline", "maps": ["square"], "methods": ["Powell"],
         "config": {"optimizer": {"max_cycles": 1}}} for name in names]})
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "campaign"), str(path), "--workers", "1",
                           "--no-dashboard"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    began = {name: store.read(results, f"{name}-none-thesis-square-Powell-r00")["attempts"][0]["began"] for name in names}
    assert sorted(names, key=began.get) == names


def test_groups_takes_only_the_groups_named_and_refuses_an_unknown_one(tmp_path, capsys):
    results = tmp_path / "results"
    path = write(tmp_path, {"results": str(results), "groups": [
        {"name": name, "kind": "offline", "maps": ["square"], "methods": ["Powell"],
         "config": {"optimizer": {"max_cycles": 1}}} for name in ("zulu", "alpha")]})
    assert campaign_main([str(path), "--groups", "alpha", "bravo"]) == 2
    assert "has no group bravo (its groups: zulu, alpha)" in capsys.readouterr().err and not results.exists()
    # --table runs nothing (no cluster): what --groups chose is what the run and the exit status count
    assert campaign_main([str(path), "--groups", "alpha", "--table"]) == 1
    out, err = capsys.readouterr()
    assert "1 runs of the other groups left for later" in out and "0 of 1 runs done (of the groups alpha)" in out
    assert "alpha-none-thesis-square-Powell-r00: never ran" in err and "zulu" not in err

    # the copy the campaign keeps beside its results is a campaign file too: resumed from it
    assert campaign_main([str(results / "campaign.yaml"), "--groups", "alpha", "--table"]) == 1
    assert "0 of 1 runs done (of the groups alpha)" in capsys.readouterr().out


@pytest.mark.parametrize("stop", ["ctrl_c", "sigterm_in_background"])
def test_ctrl_c_keeps_the_finished_runs_and_the_next_invocation_goes_on(tmp_path, stop):
    """A campaign stopped while a long run runs, with SIGINT to its process group (Ctrl-C) or with
    SIGTERM to it alone, started with SIGINT ignored (as a non-interactive shell's `&` starts it):
    exit 130, the finished run done, the long one still running in its record (its process gone),
    resumed by the next."""
    import os
    import signal
    import subprocess
    import sys
    import time

    def ignore_sigint():
        signal.signal(signal.SIGINT, signal.SIG_IGN)

    results = tmp_path / "results"
    path = write(tmp_path, {"results": str(results), "groups": [
        {"name": "quick", "kind": "offline", "maps": ["square"], "methods": ["greedy"], "config": {"optimizer": {"target": 0.2}}},
        {"name": "long", "kind": "offline", "maps": [str(ROOT / "config/maps/density/square_0.0125.yaml")],
         "methods": ["Powell"]}]})  # 640,000 points: many minutes
    script = ROOT / "scripts" / "campaign"
    campaign = subprocess.Popen([sys.executable, str(script), str(path), "--workers", "2", "--no-dashboard"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
                                preexec_fn=ignore_sigint if stop == "sigterm_in_background" else None)
    quick, long_run = "quick-none-thesis-square-greedy-r00", "long-none-thesis-square_0.0125-Powell-r00"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and (store.read(results, quick) or {}).get("state") != store.DONE:
        time.sleep(0.5)
    long_record = store.read(results, long_run)
    assert long_record and long_record["state"] == store.RUNNING, long_record
    if stop == "ctrl_c":
        os.killpg(campaign.pid, signal.SIGINT)  # Ctrl-C reaches the terminal's whole process group
    else:
        campaign.send_signal(signal.SIGTERM)  # a batch system's time limit, or kill <pid>
    output, _ = campaign.communicate(timeout=120)
    assert campaign.returncode == 130, output
    assert store.read(results, quick)["state"] == store.DONE
    stopped = store.read(results, long_run)
    assert stopped["state"] == store.RUNNING and stopped["attempts"][-1]["outcome"] == "stopped"
    assert not Path(f"/proc/{stopped['attempts'][-1]['pid']}").exists()
    assert "KeyboardInterrupt" in (store.run_folder(results, long_run) / "offline.log").read_text()  # Ctrl-C, not SIGKILL
    again = subprocess.run([sys.executable, str(script), str(path), "--table"], capture_output=True, text=True, timeout=60)
    assert "2 runs, 1 done before, 1 to run (1 interrupted, to resume)" in again.stdout
    assert again.returncode == 1 and long_run in again.stderr


def test_a_run_dies_with_its_worker_even_one_that_ignores_ctrl_c():
    """orphans: the run's program gets SIGINT when its parent dies (kill -9), and hears it although
    the parent ignored SIGINT (as the embedded cluster's worker does)."""
    import os
    import signal
    import subprocess
    import sys
    import time

    parent_code = ("import os, signal, subprocess, sys\n"
                   "signal.signal(signal.SIGINT, signal.SIG_IGN)\n"
                   "child = subprocess.Popen([sys.executable, '-m', 'dron_path.campaign.orphans', 'sleep', '600'],\n"
                   "                         env=dict(os.environ, DRON_PATH_PARENT_PID=str(os.getpid())))\n"
                   "print(child.pid, flush=True)\n"
                   "child.wait()\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    parent = subprocess.Popen([sys.executable, "-c", parent_code], stdout=subprocess.PIPE, text=True, env=env)
    child = int(parent.stdout.readline())
    time.sleep(0.5)  # the child has exec'd sleep
    assert Path(f"/proc/{child}").exists()
    os.kill(parent.pid, signal.SIGKILL)
    parent.wait()
    deadline = time.monotonic() + 20
    while Path(f"/proc/{child}").exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not Path(f"/proc/{child}").exists(), "the run outlived its worker"


def test_the_density_table_and_plot_come_from_the_replicates(tmp_path, capsys):
    from dron_path.campaign import density

    header = "id,group,map,method,state,cycles_to_100,coverage\n"
    (tmp_path / "replicates.csv").write_text(header + "".join([
        "a,spacing-100mm,square,BFGS,done,200,1.0\n", "b,spacing-100mm,square,BFGS,done,180,1.0\n",
        "c,spacing-100mm,square,dogleg,done,,0.86\n", "d,scipy-step-100mm,square,BFGS,done,,0.79\n",
        "e,spacing-100mm,square,Powell,running,,0.3\n"]))
    density.main([str(tmp_path)])
    printed = capsys.readouterr().out
    assert "| BFGS | never (79.0 %) | 190 [180-200] |" in printed  # groups by points, then name
    assert "| dogleg | - | never (86.0 %) |" in printed and "Powell" not in printed  # a run not done is left out
    assert (tmp_path / "density.png").stat().st_size > 1000
