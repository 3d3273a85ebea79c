"""Errors from Python carry the command line's messages: bad model files, edits, drive files and
options raise ValueError; a run that fails raises RuntimeError (docs/python.md)."""

import pytest

import rfekit
from conftest import ONSHORE, cli_error


def test_a_bad_model_file_raises_the_cli_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(ONSHORE.read_text().replace("EI = 1.5e9", "EI = -3.0e8"))
    message, code = cli_error("simulate", bad, "--out", tmp_path / "out")
    assert code == 2 and f"{bad}:" in message and "'boom.section[0].EI'" in message
    with pytest.raises(ValueError) as error:
        rfekit.load_model(bad)
    assert str(error.value) == message
    # The same text as a string: the same message, with the string's source name.
    with pytest.raises(ValueError) as error:
        rfekit.load_model(bad.read_text(), source_name="mine.toml")
    assert str(error.value) == message.replace(str(bad), "mine.toml")


def test_a_toml_syntax_error_and_an_unknown_key(tmp_path):
    for name, text in [("syntax.toml", "[crane\nkind = 'onshore'\n"),
                       ("unknown.toml", ONSHORE.read_text().replace("[winch]", "[winch]\nradiuss = 1.0"))]:
        path = tmp_path / name
        path.write_text(text)
        message, _ = cli_error("simulate", path, "--out", tmp_path / "out")
        with pytest.raises(ValueError) as error:
            rfekit.load_model(path)
        assert str(error.value) == message


def test_a_missing_file(tmp_path):
    missing = tmp_path / "missing.toml"
    message, code = cli_error("simulate", missing, "--out", tmp_path / "out")
    with pytest.raises(ValueError) as error:
        rfekit.load_model(str(missing))
    assert str(error.value) == message and "expected a readable file" in message


def test_model_set_checks_the_value_like_a_model_file():
    model = rfekit.load_model(ONSHORE)
    with pytest.raises(ValueError) as error:
        model.set("load.mass", -1.0)
    python = str(error.value)
    assert python.startswith(f"{ONSHORE} [load.mass = -1.0]:")
    assert "key 'load.mass'" in python and "found -1.0" in python
    # The model is unchanged by a rejected value, and a valid one still applies.
    assert model.source == str(ONSHORE)
    model.set("load.mass", 6000.0)
    assert model.source.endswith("[load.mass = 6000.0]")
    # A key that does not exist: the model file's unknown-key message with its hint.
    with pytest.raises(ValueError, match=r"(?s)key 'load\.mas'.*did you mean 'mass'"):
        model.set("load.mas", 1.0)
    with pytest.raises(TypeError):
        model.set("load.mass", [1.0])


def test_model_set_message_equals_the_cli_on_the_edited_file(tmp_path):
    model = rfekit.load_model(ONSHORE)
    with pytest.raises(ValueError) as error:
        model.set("winch.radius", 0.0)
    python = str(error.value)
    # The same edit written to a file by the model's own text: the CLI names the same line,
    # column, key, expectation and value.
    prefix = f"{ONSHORE} [winch.radius = 0.0]"
    text = ONSHORE.read_text().replace("radius = 0.4 ", "radius = 0.0 ", 1)
    edited = tmp_path / "edited.toml"
    edited.write_text(text)
    message, _ = cli_error("simulate", edited, "--out", tmp_path / "out")
    assert python.replace(prefix, str(edited)) == message


def test_a_bad_drive_file_raises_the_cli_message(tmp_path):
    drive = tmp_path / "drive.csv"
    drive.write_text("t,torque\n0.0,0.1\n0.5,nan\n")
    message, code = cli_error("simulate", ONSHORE, "--drive", drive, "--out", tmp_path / "out")
    assert code == 2 and f"{drive}:3:" in message
    with pytest.raises(ValueError) as error:
        rfekit.simulate(rfekit.load_model(ONSHORE), drive=drive)
    assert str(error.value) == message


@pytest.mark.parametrize("kwargs, cli", [
    ({"boom": "stiff"}, ["--boom", "stiff"]),
    ({"boom": "rigid", "modes": 2}, ["--boom", "rigid", "--modes", 2]),
    ({"variant": "speed"}, ["--variant", "speed"]),
    ({"modes": 30}, ["--modes", 30]),
])
def test_bad_options_raise_value_error(tmp_path, kwargs, cli):
    message, code = cli_error("simulate", ONSHORE, *cli, "--out", tmp_path / "out")
    assert code == 2
    with pytest.raises(ValueError) as error:
        rfekit.simulate(rfekit.load_model(ONSHORE), **kwargs)
    # The CLI names options (--modes), Python keywords (modes=): the same rule and values.
    assert str(error.value)
    for word in ("rigid", "speed", "30", "stiff"):
        if word in " ".join(map(str, cli)):
            assert word in str(error.value)


def test_bad_optimize_options_raise_value_error():
    model = rfekit.load_model(ONSHORE)
    with pytest.raises(ValueError, match="method 'newton' is not known"):
        rfekit.optimize(model, method="newton")
    with pytest.raises(ValueError, match="starts must be >= 1"):
        rfekit.optimize(model, starts=0)
    with pytest.raises(ValueError, match="boom must be 'rigid' or 'modal'"):
        rfekit.optimize(model, boom="full")


def test_a_diverging_run_raises_runtime_error_with_the_cli_message(tmp_path):
    # RK4 with a step far above the stability limit of the full boom's highest frequency.
    args = ["--boom", "full", "--integrator", "rk4", "--dt", 0.01]
    message, code = cli_error("simulate", ONSHORE, *args, "--quiet", "--out", tmp_path / "out")
    assert code == 1
    with pytest.raises(RuntimeError) as error:
        rfekit.simulate(rfekit.load_model(ONSHORE), boom="full", integrator="rk4", dt=0.01)
    assert message == f"rfekit simulate: run failed: {error.value}"
    assert str(error.value).startswith("simulation failed: ")
