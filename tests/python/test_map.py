"""rfekit.map_query against `rfekit map query` (docs/python.md, docs/map.md): on a 2 x 2 map of the
onshore model on the rigid boom (30 evaluations per node, built once by the CLI), the same query
gives the same summary, trajectory and drive to the last digit, with and without refinement, and
bad points raise ValueError with the CLI's message."""

import numpy as np
import pytest

import rfekit
from conftest import cli_error, read_json, run_cli
from test_api import trajectory_csv, without_wall_times

AXES = ["--axis", "load.mass=8000,12000", "--axis", "deck.heave_amplitude=0.5,1.5"]
BETWEEN = {"load.mass": 10000.0, "deck.heave_amplitude": 0.75}


@pytest.fixture(scope="module")
def map_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("map") / "map.h5"
    run_cli("map", "build", *AXES, "--boom", "rigid", "--max-evaluations", 30, "--threads", 2,
            "--quiet", "--out", path)
    return path


def cli_query(map_path, out, point, *extra):
    args = ["map", "query", map_path, "--quiet", "--out", out, *extra]
    for key, value in point.items():
        args += ["--at", f"{key}={value!r}"]
    proc = run_cli(*args, check=False)
    assert proc.returncode in (0, 3), proc.stderr
    return proc.returncode, read_json(out / "summary.json")


def comparable(summary):
    """A query summary without what depends on the run's time and machine."""
    return {k: without_wall_times(v) for k, v in summary.items() if k not in ("provenance", "wall_seconds")}


def test_map_query_equals_the_cli(map_path, tmp_path):
    code, cli = cli_query(map_path, tmp_path, BETWEEN)
    q = rfekit.map_query(map_path, BETWEEN)
    assert comparable(q.summary) == comparable(cli)
    assert q.objective == cli["interpolated"]["objective"]
    assert len(q.nodes) == 4 and sum(n["weight"] for n in q.nodes) == pytest.approx(1.0, abs=1e-15)
    # The CLI's exit code 3 is checks_passed False, with the same failed checks.
    assert q.checks_passed == (code == 0)
    assert q.failed_checks == cli["result_checks"]["failed"]
    # The trajectory and the drive file, column by column.
    csv = trajectory_csv(tmp_path / "trajectory.csv")
    np.testing.assert_array_equal(q.interpolated.t, csv["t"])
    for name in csv:
        if name != "t":
            np.testing.assert_array_equal(q.interpolated.channels[name], csv[name], err_msg=name)
    with open(tmp_path / "drive.csv", encoding="utf-8") as f:
        assert q.drive_csv == f.read()
    assert set(q.drives) == {"torque"}
    assert "MapQueryResult(" in repr(q)


def test_keywords_name_the_axes_with_underscores(map_path):
    a = rfekit.map_query(map_path, BETWEEN)
    b = rfekit.map_query(map_path, load_mass=10000, deck_heave_amplitude=0.75)
    c = rfekit.map_query(map_path, {"load.mass": 10000}, deck_heave_amplitude=0.75)
    assert a.objective == b.objective == c.objective
    np.testing.assert_array_equal(a.decision, b.decision)


def test_at_a_node_it_is_that_nodes_optimum(map_path):
    q = rfekit.map_query(map_path, {"load.mass": 12000, "deck.heave_amplitude": 1.5})
    assert len(q.nodes) == 1 and q.nodes[0]["weight"] == 1.0
    assert q.objective == q.nodes[0]["objective"]


def test_refined_query_equals_the_cli(map_path, tmp_path):
    code, cli = cli_query(map_path, tmp_path, BETWEEN, "--refine", "--threads", 1)
    q = rfekit.map_query(map_path, BETWEEN, refine=True, threads=1)
    assert comparable(q.summary) == comparable(cli)
    assert q.refined.objective == cli["refined"]["objective"]
    assert q.checks_passed == (code == 0)
    with open(tmp_path / "refined_drive.csv", encoding="utf-8") as f:
        assert q.refined_drive_csv == f.read()


@pytest.mark.parametrize("point, cli_at", [
    ({"load.mass": 13000, "deck.heave_amplitude": 1.0}, ["load.mass=13000", "deck.heave_amplitude=1"]),
    ({"load.mass": 9000}, ["load.mass=9000"]),
    ({"load.mass": 9000, "deck.heave_amplitude": 1.0, "deck.heave_phase": 3.0},
     ["load.mass=9000", "deck.heave_amplitude=1", "deck.heave_phase=3"]),
])
def test_bad_points_raise_the_cli_message(map_path, tmp_path, point, cli_at):
    args = ["map", "query", map_path, "--out", tmp_path]
    for a in cli_at:
        args += ["--at", a]
    message, code = cli_error(*args)
    assert code == 2
    with pytest.raises(ValueError) as e:
        rfekit.map_query(map_path, point)
    # The CLI prefixes the option ("--at "); the text after it is the same.
    assert str(e.value) in message, (str(e.value), message)


def test_unknown_keyword_and_missing_file(map_path, tmp_path):
    with pytest.raises(ValueError, match="'load_mas' names no axis of the map"):
        rfekit.map_query(map_path, load_mas=9000, deck_heave_amplitude=1)
    with pytest.raises(ValueError, match="load.mass is given twice"):
        rfekit.map_query(map_path, {"load.mass": 9000}, load_mass=9000, deck_heave_amplitude=1)
    with pytest.raises(ValueError, match="none.h5"):
        rfekit.map_query(tmp_path / "none.h5", BETWEEN)
