# Scenarios: the dict view, to_yaml, overrides, and validation errors exactly as the CLI prints them.
import subprocess

import pytest

import wmr


def test_dict_view_is_typed_and_complete(line):
    assert line.name == "paper-line" and line.controller == "hsmc" and line.plant == "analytic"
    assert line["time"]["duration"] == 20.0 and isinstance(line["time.duration"], float)
    assert line["disturbances.1.value"] == -1.2 and line["disturbances"][0]["axis"] == "x"
    assert line["controllers.hsmc.use_observer"] is False
    assert line["video.width"] == 640 and isinstance(line["video.width"], int)
    assert set(line.keys()) == set(line.to_dict()) and "robot.mass" in line and "robot.nope" not in line
    with pytest.raises(KeyError):
        line["time.nope"]
    # every key of `wmr validate --print` is in the view
    text = line.to_yaml()
    for k in line:
        assert "\n" + k + ":" in text


def test_to_yaml_round_trips(line):
    again = wmr.parse_scenario(line.to_yaml(), file="resolved.yaml")
    assert again.to_yaml() == line.to_yaml() and again.to_dict() == line.to_dict()


def test_to_yaml_is_validate_print(line, cli, source):
    out = subprocess.run([cli, "validate", source / "configs/paper/line.yaml", "--print"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout == line.to_yaml()


def test_sets_as_dict_or_list(line, source):
    a = wmr.load_scenario(source / "configs/paper/line.yaml", sets={"time.duration": 5, "controllers.hsmc.c1": 3.5,
                                                                   "video.ghost": False, "disturbances.0.start": 6})
    b = line.with_sets(["time.duration=5", "controllers.hsmc.c1=3.5", "video.ghost=false", "disturbances.0.start=6"])
    assert a.to_yaml() == b.to_yaml()
    assert a["time.duration"] == 5.0 and a["controllers.hsmc.c1"] == 3.5 and a["video.ghost"] is False
    assert line["time.duration"] == 20.0  # with_sets copies


def test_every_problem_at_once_with_file_line_key(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("name: bad\ntime:\n  duration: -1\n  physics_step: 0.001\nrobot:\n  mass: heavy\n  colour: red\n")
    with pytest.raises(wmr.ConfigError) as e:
        wmr.load_scenario(f, sets={"limits.max_speed": 0})
    problems = e.value.problems
    assert [(p.line, p.key) for p in problems if p.file == str(f)] == [(3, "time.duration"), (6, "robot.mass"),
                                                                         (7, "robot.colour")]
    assert any(p.file == "--set limits.max_speed=0" and p.key == "limits.max_speed" for p in problems)
    assert str(e.value).splitlines() == [str(p) for p in problems]
    assert str([p for p in problems if p.file == str(f)][0]).startswith(f"{f}:3: time.duration: ")
    assert isinstance(e.value, ValueError)


def test_same_messages_as_the_cli_for_the_bad_config_corpus(cli, source):
    files = sorted((source / "tests/bad_configs").glob("*.yaml"))
    assert len(files) > 20
    for f in files:
        cli_out = subprocess.run([cli, "validate", f], capture_output=True, text=True)
        assert cli_out.returncode == 2, f
        with pytest.raises(wmr.ConfigError) as e:
            wmr.load_scenario(f)
        assert str(e.value) == cli_out.stderr.rstrip("\n"), f


def test_not_a_regular_file(tmp_path):
    with pytest.raises(wmr.ConfigError, match="not a regular file"):
        wmr.load_scenario(tmp_path)


def test_a_relative_model_is_the_file_it_named_at_load(source, tmp_path, monkeypatch):
    (tmp_path / "sc").mkdir()
    (tmp_path / "sc/models").symlink_to(source / "models")
    (tmp_path / "sc/m.yaml").write_text("name: m\ntime: {duration: 0.5}\nplant: {type: analytic, model: models/scene.xml}\n")
    (tmp_path / "elsewhere").mkdir()
    model = str(tmp_path / "sc/models/scene.xml")
    monkeypatch.chdir(tmp_path)
    s = wmr.load_scenario("sc/m.yaml")
    monkeypatch.chdir(tmp_path / "elsewhere")  # a re-parse resolves against sc/, not here
    r = wmr.run(s, plant="mujoco")
    assert r.complete and r.scenario["plant.model"] == model and s.with_sets({"plant.type": "mujoco"})["plant.model"] == model
    monkeypatch.chdir(tmp_path)
    (tmp_path / "sc/nope.yaml").write_text("name: m\nplant:\n  model: models/nope.xml\n")
    s = wmr.load_scenario("sc/nope.yaml")
    monkeypatch.chdir(tmp_path / "elsewhere")
    with pytest.raises(wmr.ConfigError) as e:  # problems name the file as typed
        wmr.run(s, plant="mujoco")
    assert s.file == "sc/nope.yaml" and [(p.file, p.line, p.key) for p in e.value.problems] == [
        ("sc/nope.yaml", 3, "plant.model")]
    assert str(tmp_path / "sc/models/nope.xml") in e.value.problems[0].message
    # a relative model from an override: against the folder current at load
    monkeypatch.chdir(tmp_path / "sc")
    o = wmr.load_scenario(source / "configs/paper/line.yaml", sets={"plant.model": "models/scene.xml", "time.duration": 0.5})
    monkeypatch.chdir(tmp_path / "elsewhere")
    r = wmr.run(o, plant="mujoco")
    assert r.complete and r.scenario["plant.model"] == model and o.sets == ["plant.model=models/scene.xml", "time.duration=0.5"]
    (tmp_path / "sc/models").unlink()
    with pytest.raises(wmr.ConfigError) as e:
        o.with_sets({"plant.type": "mujoco"})
    assert [(p.file, p.key) for p in e.value.problems] == [("--set plant.model=models/scene.xml", "plant.model")]
