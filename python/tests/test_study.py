"""framesim.study: studies on a Dask LocalCluster give the serial run's numbers, survive a killed worker, resume
where they stopped and turn a bad configuration into one failed row. Small scenes (the 20 × 4 × 4 voxel bar)."""
import json
import logging
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from conftest import bar, cli, dynamic_bar

study = pytest.importorskip("framesim.study")
distributed = pytest.importorskip("distributed")
pandas = pytest.importorskip("pandas")

# Columns that depend on the machine and the moment, not on the configuration.
ENVIRONMENT_COLUMNS = list(study.TIMING_COLUMNS) + list(study.PLACEMENT_COLUMNS)
LAWS = ["linear", "corotational", "stable_neo_hookean", "st_venant_kirchhoff"]


def write(path, doc):
    path.write_text(json.dumps(doc))
    return path


def numbers(table):
    """The table without its timing and placement columns."""
    return table.drop(columns=[c for c in ENVIRONMENT_COLUMNS if c in table])


def local_cluster():
    return distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                    silence_logs=logging.CRITICAL)


def test_a_local_cluster_of_two_workers_gives_the_serial_tables_numbers(tmp_path):
    scene = write(tmp_path / "bar.json", bar())
    axes = {"frames.count": [3, 4, 6], "elasticity.law": LAWS}
    serial = study.Study(scene, axes=axes, folder=tmp_path / "serial").run("serial", progress=False)
    with local_cluster() as cluster:  # by its address, as a remote scheduler (tcp://host:8786) is given
        parallel = study.Study(scene, axes=axes, folder=tmp_path / "dask").run(cluster.scheduler_address,
                                                                             progress=False)
    assert len(serial) == 12 and (serial["status"] == "ok").all()
    assert list(serial["frames.count"]) == [3] * 4 + [4] * 4 + [6] * 4  # the product, first axis slowest
    assert serial["tip_uz"].lt(0).all() and serial["dofs"].nunique() == 3
    pandas.testing.assert_frame_equal(numbers(serial), numbers(parallel), check_exact=True)
    assert parallel["worker"].nunique() == 2  # both workers ran configurations
    assert all(Path(o, "stats.json").exists() for o in parallel["output"])


def test_a_worker_killed_mid_study_costs_a_retry_not_the_study(tmp_path):
    doc = dynamic_bar()
    doc["analysis"]["steps"] = 40  # about half a second a configuration
    scene = write(tmp_path / "dynamic_bar.json", doc)
    s = study.Study(scene, axes={"frames.count": list(range(3, 15))}, folder=tmp_path / "study")
    result = {}
    with local_cluster() as cluster, distributed.Client(cluster) as client:
        thread = threading.Thread(target=lambda: result.update(table=s.run(client, progress=False, frame=False)))
        thread.start()
        deadline = time.monotonic() + 60
        in_flight = {}
        while time.monotonic() < deadline and not in_flight:  # a row is written and a task runs on a worker
            if s.table_file.exists():
                in_flight = {a: keys for a, keys in client.processing().items() if keys}
            time.sleep(0.02)
        assert in_flight, "no task was running"
        address, keys = next(iter(in_flight.items()))
        pid = client.run(os.getpid, workers=[address])[address]
        os.kill(pid, signal.SIGKILL)
        thread.join(120)
    rows = result["table"]
    assert len(rows) == 12 and [r["status"] for r in rows] == ["ok"] * 12
    lost = {k.rsplit("-", 1)[1] for k in keys}
    retried = [r for r in rows if r["key"] in lost]
    assert retried and all(not r["worker"].endswith(f":{pid}") for r in retried)


def test_a_study_started_again_skips_the_configurations_already_done(tmp_path):
    scene = write(tmp_path / "bar.json", bar())
    folder = tmp_path / "study"
    first = study.Study(scene, axes={"frames.count": [3, 4]}, folder=folder).run("serial", progress=False, frame=False)
    assert len(folder.joinpath("table.jsonl").read_text().splitlines()) == 2
    bigger = study.Study(scene, axes={"frames.count": [3, 4, 5, 6]}, folder=folder)
    lost_key = bigger.tasks()[2]["key"]  # frames.count=5 as if its worker had been lost, then a line cut short
    with open(folder / "table.jsonl", "a") as f:
        f.write(json.dumps({"key": lost_key, "status": "worker lost", "error": "KilledWorker"}) + "\n")
        f.write('{"key": "0123456789abcdef", "sta')
    second = bigger.run("serial", progress=False, frame=False)
    assert [r["status"] for r in second] == ["ok"] * 4
    assert second[:2] == first  # the stored rows (same seconds, worker, output), not new runs
    s_lines = folder.joinpath("table.jsonl").read_text().splitlines()
    assert len(s_lines) == 2 + 2 + 2  # the stored rows, the two added, and 5 and 6 run now
    assert [json.loads(line)["key"] for line in s_lines[-2:]] == [t["key"] for t in bigger.tasks()[2:]]
    # The key is the resolved scene's: the base scene's own value given as an override is the same configuration.
    assert study.Study(scene, configurations=[{"frames.count": 4}], folder=folder).tasks()[0]["key"] == \
        study.Study(scene, configurations=[{}], folder=folder).tasks()[0]["key"]
    with pytest.raises(study.StudyError, match="resolve to the same scene"):
        study.Study(scene, configurations=[{"frames.count": 4}, {}], folder=folder).tasks()


def test_a_bad_configuration_is_one_failed_row_with_its_message(tmp_path):
    scene = write(tmp_path / "bar.json", bar())
    configurations = [{"frames.count": 3}, {"frames.cont": 3}, {"frames.count": 4},
                      {"elasticity.law": "stable_neo_hookean", "solver.max_iterations": 1},
                      {"loads.0.region": {"min": [5, 5, 5], "max": [6, 6, 6]}}]
    rows = study.Study(scene, configurations=configurations, folder=tmp_path / "s").run("serial", progress=False,
                                                                                        frame=False)
    assert [r["status"] for r in rows] == ["ok", "bad input", "ok", "solver failed", "bad input"]
    assert "/frames/cont" in rows[1]["error"] and "did you mean 'count'" in rows[1]["error"]
    assert "iteration cap" in rows[3]["error"] and rows[3]["exit_code"] == 4
    assert "/loads/0" in rows[4]["error"] and "no material point" in rows[4]["error"]
    assert rows[0]["error"] == "" and rows[2]["dofs"] > rows[0]["dofs"]


def test_the_subprocess_isolation_gives_the_inline_numbers(tmp_path):
    if cli() is None:
        pytest.skip("no framesim executable (FRAMESIM_CLI)")
    scene = write(tmp_path / "bar.json", bar())
    axes = {"frames.count": [3, 5], "elasticity.law": ["linear", "corotational"]}
    inline = study.Study(scene, axes=axes, folder=tmp_path / "a").run("serial", progress=False)
    isolated = study.Study(scene, axes=axes, folder=tmp_path / "b", isolation="subprocess",
                           framesim=cli()).run("serial", progress=False)
    pandas.testing.assert_frame_equal(numbers(inline), numbers(isolated), check_exact=True)
    bad = study.Study(scene, configurations=[{"loads.0.region.min": [5, 5, 5], "loads.0.region.max": [6, 6, 6]}],
                      folder=tmp_path / "c", isolation="subprocess", framesim=cli()).run("serial", progress=False)
    assert list(bad["status"]) == ["bad input"] and "no material point" in bad["error"][0]


def test_a_spec_file_runs_with_python_dash_m(tmp_path):
    write(tmp_path / "bar.json", bar())
    spec = write(tmp_path / "spec.json", {"scene": "bar.json", "command": "run", "combine": "zip",
                                          "axes": {"frames.count": [3, 4], "model.frame_type": ["affine", "quadratic"]}})
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    p = subprocess.run([sys.executable, "-m", "framesim.study", str(spec), "--scheduler", "serial", "-o",
                        str(tmp_path / "out"), "--no-progress"], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert "2 configurations" in p.stdout and "2 ok" in p.stdout
    table = pandas.read_csv(tmp_path / "out" / "table.csv")
    assert list(table["model.frame_type"]) == ["affine", "quadratic"] and list(table["dofs"]) == [48, 150]


@pytest.mark.parametrize("spec, message", [
    ({"scene": "bar.json", "axis": {}}, re.escape("unknown key 'axis' (did you mean 'axes'?)")),
    ({"scene": "bar.json", "axes": {"frames.count": 4}}, "axis 'frames.count' must be a non-empty list"),
    ({"scene": "bar.json", "combine": "zip", "axes": {"frames.count": [3, 4], "model.frame_type": ["affine"]}},
     "zip needs axes of equal length"),
    ({"scene": "missing.json"}, "scene file .*missing.json.* does not exist"),
    ({"scene": "bar.json", "options": {"sweep": "frames.count=3,4"}}, "'sweep' is not an option of run"),
])
def test_a_bad_spec_names_the_file_and_the_key(tmp_path, spec, message):
    write(tmp_path / "bar.json", bar())
    path = write(tmp_path / "spec.json", spec)
    with pytest.raises(study.StudyError, match=message) as e:
        study.load_spec(path).tasks()
    assert str(path) in str(e.value)
