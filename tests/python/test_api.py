"""The Python API against the command line (docs/python.md): the same runs give the same numbers
to the last digit (the CLI's summary.json read back; JSON keeps every double exactly), the arrays
have the documented shapes and units, and the model edit reads like a model file."""

import csv

import numpy as np
import pytest

import rfekit
from conftest import ONSHORE, SOURCE_DIR, read_json, run_cli


def without_wall_times(value):
    """A summary without its wall times (the only numbers that differ from run to run)."""
    if isinstance(value, dict):
        return {k: without_wall_times(v) for k, v in value.items() if k != "wall_seconds"}
    if isinstance(value, list):
        return [without_wall_times(v) for v in value]
    return value


def trajectory_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {name: data[:, k] for k, name in enumerate(header)}


@pytest.mark.parametrize("options", [
    {},
    {"boom": "rigid"},
    {"modes": 2, "dt": 5e-4},
    {"variant": "acceleration", "modes": 1},
])
def test_simulate_equals_the_cli(tmp_path, options):
    args = ["simulate", ONSHORE, "--quiet", "--out", tmp_path]
    for key, value in options.items():
        args += [f"--{key}", value]
    run_cli(*args)
    cli = read_json(tmp_path / "summary.json")

    run = rfekit.simulate(rfekit.load_model(ONSHORE), **options)
    assert run.ok and run.summary["ok"]
    assert run.objective == cli["objective"]
    assert run.objective_name == "Omega"
    assert run.feasible == cli["feasible"]
    assert [c["name"] for c in cli["constraints"]] == list(run.constraints)
    for c in cli["constraints"]:
        assert run.constraints[c["name"]]["value"] == c["value"], c["name"]
        assert run.constraints[c["name"]]["limit"] == c["limit"]
        assert run.constraints[c["name"]]["satisfied"] == c["satisfied"]
    for name, value in run.metrics.items():
        assert value == cli[name], name
    assert (run.dof, run.steps, run.integrator) == (cli["dof"], cli["steps"], cli["integrator"])
    # The summary is the CLI's, except the run's wall time.
    for key in ("objective", "constraints", "checks", "model_name", "variant", "options",
                "trajectory_columns", "dof", "steps", "rhs_evaluations", "drive", "command"):
        assert run.summary[key] == cli[key], key

    # trajectory.csv holds the trajectory channels at every output step (printed to round-trip).
    table = trajectory_csv(tmp_path / "trajectory.csv")
    np.testing.assert_array_equal(run.t, table["t"])
    for name in table:
        if name != "t":
            np.testing.assert_array_equal(run.channels[name], table[name], err_msg=name)


def test_telescopic_torque_variant_equals_the_cli(tmp_path):
    telescopic = SOURCE_DIR / "examples" / "telescopic.toml"
    run_cli("simulate", telescopic, "--variant", "torque", "--boom", "rigid", "--quiet", "--out",
            tmp_path)
    cli = read_json(tmp_path / "summary.json")
    run = rfekit.simulate(rfekit.load_model(telescopic), variant="torque", boom="rigid")
    assert run.ok and run.summary["variant"] == "torque"
    assert run.objective == cli["objective"]
    assert run.metrics["final_angle"] == pytest.approx(np.pi / 2, abs=1e-8)
    np.testing.assert_array_equal(run.channels["slewing_torque"],
                                  trajectory_csv(tmp_path / "trajectory.csv")["slewing_torque"])


def test_simulate_arrays_have_the_documented_shapes_and_units():
    run = rfekit.simulate(rfekit.default_model())
    n = run.t.shape
    assert run.t.ndim == 1 and n[0] > 100
    assert np.all(np.diff(run.t) > 0)
    assert set(run.channels) >= {"rope_force", "alpha", "phi", "y_N", "y_d"}
    for name, values in run.channels.items():
        assert values.shape == n, name
        assert name in run.units
    assert run.units["rope_force"] == "N"
    assert run.units["phi"] == "rad"
    np.testing.assert_array_equal(run.rope_force, run.channels["rope_force"])  # attribute access
    with pytest.raises(AttributeError):
        run.no_such_channel
    assert "Omega" in repr(run) and "array(shape=" in repr(run)
    # The model's initial drive: a callable of t in s, on scalars and arrays.
    (name, drive), = run.drives.items()
    assert name == "torque" and run.drive_units[name] == "m_N g r_b"  # the torque's unit
    values = drive(run.t)
    assert values.shape == n and values[0] == drive(float(run.t[0]))


def test_modes_equal_the_cli(tmp_path):
    run_cli("modes", ONSHORE, "--elements", 40, "--modes", 4, "--json", tmp_path / "modes.json")
    cli = read_json(tmp_path / "modes.json")
    result = rfekit.modes(rfekit.load_model(ONSHORE), elements=40, modes=4)
    assert result.frequencies_hz.shape == (4,) and result.omega.shape == (4,)
    assert result.shapes.shape == (40, 4)
    assert list(result.frequencies_hz) == cli["frequencies_hz"]
    assert result.method == cli["method"] and result.elements == cli["elements"]
    np.testing.assert_allclose(result.omega, 2 * np.pi * result.frequencies_hz, rtol=1e-15)
    assert np.all(np.diff(result.frequencies_hz) > 0)


def test_model_set_equals_a_model_file_with_that_value(tmp_path):
    model = rfekit.load_model(ONSHORE)
    model.set("load.mass", 7000)
    assert model.source.endswith("[load.mass = 7000]")
    assert "7000" in model.text
    edited = tmp_path / "heavy.toml"
    edited.write_text(model.text)
    run_cli("simulate", edited, "--quiet", "--out", tmp_path / "out")
    cli = read_json(tmp_path / "out" / "summary.json")
    run = rfekit.simulate(model)
    assert run.objective == cli["objective"]
    assert run.objective != rfekit.simulate(rfekit.load_model(ONSHORE)).objective


def test_load_model_takes_a_toml_string_or_a_path():
    text = ONSHORE.read_text()
    from_text = rfekit.load_model(text)
    assert from_text.source == "<string>" and from_text.kind == "onshore"
    from_path = rfekit.load_model(ONSHORE)
    assert from_path.source == str(ONSHORE)
    assert rfekit.default_model().source == "built-in"
    assert rfekit.simulate(from_text).objective == rfekit.simulate(from_path).objective
    assert "variants=['torque', 'acceleration']" in repr(from_path)


def test_optimize_equals_the_cli(tmp_path):
    budget = ["--max-evaluations", 40, "--threads", 2, "--no-rigid"]
    run_cli("optimize", ONSHORE, *budget, "--quiet", "--out", tmp_path)
    cli = read_json(tmp_path / "summary.json")
    result = rfekit.optimize(rfekit.load_model(ONSHORE), max_evaluations=40, threads=2, rigid=False)
    assert result.method == cli["method"] == "cobyla"
    assert result.initial_objective == cli["objective_initial"]
    assert result.objective == cli["objective_optimal"]
    assert list(result.decision) == cli["decision"]
    assert result.verification.objective == cli["verification"]["objective"]
    assert result.evaluations == cli["evaluations"]
    for key in ("objective_initial", "objective_optimal", "decision", "verification",
                "constraints", "evaluations", "feasible"):
        if key in cli:
            assert without_wall_times(result.summary[key]) == without_wall_times(cli[key]), key
    assert result.rigid_optimal is None
    # The optimum's drive: the function drive.csv describes; verify replays it on the full model.
    with open(tmp_path / "drive.csv", encoding="utf-8") as f:
        assert result.drive_csv == f.read()
    replay = rfekit.verify(rfekit.load_model(ONSHORE), result)
    assert replay.objective == result.verification.objective
    run_cli("verify", ONSHORE, "--drive", tmp_path / "drive.csv", "--quiet", "--out", tmp_path / "v")
    assert rfekit.verify(rfekit.load_model(ONSHORE), tmp_path / "drive.csv").objective == \
        read_json(tmp_path / "v" / "summary.json")["objective"]
    t = np.linspace(0.0, 5.0, 11)
    arrays = result.drive_arrays(t)
    assert set(arrays) == {"torque"} and arrays["torque"].shape == (11,)
    assert "OptimizeResult(" in repr(result)
    assert result.checks_passed and result.summary["result_checks"] == cli["result_checks"]


def test_failed_checks_are_reported_as_the_cli_does(tmp_path):
    # The CLI's exit code 3 case: an agreement tolerance no replay meets.
    budget = ["--max-evaluations", 30, "--threads", 1, "--no-rigid", "--verify-tolerance", 1e-6]
    proc = run_cli("optimize", ONSHORE, *budget, "--quiet", "--out", tmp_path, check=False)
    assert proc.returncode == 3, proc.stderr
    cli = read_json(tmp_path / "summary.json")
    result = rfekit.optimize(rfekit.load_model(ONSHORE), max_evaluations=30, threads=1,
                             rigid=False, verify_tolerance=1e-8)
    assert not result.checks_passed
    assert [c["check"] for c in result.failed_checks] == ["verification_agreement"]
    assert result.failed_checks == cli["result_checks"]["failed"]


def test_optimize_does_not_depend_on_threads():
    model = rfekit.load_model(ONSHORE)
    one = rfekit.optimize(model, max_evaluations=25, threads=1, rigid=False, verify=False)
    two = rfekit.optimize(model, max_evaluations=25, threads=2, rigid=False, verify=False)
    assert one.objective == two.objective
    np.testing.assert_array_equal(one.decision, two.decision)
    assert one.verification is None
