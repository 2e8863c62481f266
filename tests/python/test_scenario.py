"""Scenarios from files, text and dicts: round trips and the CLI's error lines."""
import os

import pytest

import rendezvous
from conftest import cli, cli_error_line, scenario_path


def test_scenario_error_is_a_value_error():
    assert issubclass(rendezvous.ScenarioError, ValueError)
    assert issubclass(rendezvous.ScenarioError, rendezvous.InvalidArgument)
    assert issubclass(rendezvous.SweepError, ValueError)


def test_from_yaml_reads_experiment1():
    sc = rendezvous.Scenario.from_yaml(scenario_path("experiment1_ideal.yaml"))
    assert sc.name == "experiment1_ideal"
    assert sc.num_robots == 6
    assert sc.robot_names == ["tb3_%d" % i for i in range(6)]
    assert sc.model_names == ["unicycle"] * 6
    assert sc.num_dofs == 2
    assert sc.duration == 40
    assert sc.delta == 0.6
    assert sc.seed == 1


def test_to_yaml_is_what_the_cli_writes_and_reads_back_to_itself(tmp_path):
    sc = rendezvous.Scenario.from_yaml(scenario_path("experiment1_ideal.yaml"),
                                       ["simulation.duration=0.1"])
    text = sc.to_yaml()
    cli("run", scenario_path("experiment1_ideal.yaml"), "--set", "simulation.duration=0.1",
        "--out", tmp_path / "cli", "--no-plots", "-q")
    assert (tmp_path / "cli" / "scenario.yaml").read_text() == text
    again = rendezvous.Scenario.from_text(text)
    assert again.to_yaml() == text
    path = tmp_path / "resolved.yaml"
    assert sc.to_yaml(path) == text
    assert rendezvous.Scenario.from_yaml(path).to_yaml() == text


def test_from_dict_equals_the_same_keys_in_a_file(tmp_path, small):
    import json
    path = tmp_path / "small.yaml"
    path.write_text(json.dumps(small))
    assert (rendezvous.Scenario.from_dict(small).to_yaml()
            == rendezvous.Scenario.from_yaml(path).to_yaml())


def test_from_dict_accepts_numpy_values(small):
    import numpy as np
    d = dict(small)
    d["controller"] = {"k_c": np.float64(5.0), "gamma": np.float32(0.5)}
    d["team"] = dict(small["team"], count=np.int64(3))
    d["team"]["initial"] = {"random": {"min": np.array([-2.0, -2.0]), "max": [2.0, 2.0],
                                       "min_separation": 0.8}}
    assert rendezvous.Scenario.from_dict(d).to_yaml() == rendezvous.Scenario.from_dict(small).to_yaml()


def test_with_overrides_and_with_seed_redo_the_source():
    sc = rendezvous.Scenario.from_yaml(scenario_path("experiment1_ideal.yaml"))
    k2 = sc.with_overrides("controller.k_c=2")
    assert "k_c: 2" in k2.to_yaml() and "k_c: 5" not in k2.to_yaml()
    assert sc.with_seed(1).to_yaml() == sc.to_yaml()
    other = sc.with_seed(2)
    assert other.seed == 2 and other.to_yaml() != sc.to_yaml()


BAD = {
    "malformed.yaml": "name: x\nteam: {count: 3\n",
    "unknown_key.yaml": "name: x\nteam: {count: 3, model: {type: unicycle}}\ngraph: {type: ring}\nbogus: 1\n",
    "bad_gain.yaml": "name: x\nteam: {count: 3, model: {type: unicycle}}\ngraph: {type: ring}\n"
                     "controller: {k_c: -1}\n",
    "bad_model.yaml": "name: x\nteam: {count: 3, model: {type: submarine}}\ngraph: {type: ring}\n",
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_from_yaml_error_is_the_cli_line(tmp_path, name):
    path = tmp_path / name
    path.write_text(BAD[name])
    expected = cli_error_line("validate", path)
    with pytest.raises(rendezvous.ScenarioError) as e:
        rendezvous.Scenario.from_yaml(path)
    assert str(e.value) == expected
    assert "\n" not in str(e.value)


def test_missing_file_error_is_the_cli_line(tmp_path):
    path = tmp_path / "absent.yaml"
    expected = cli_error_line("validate", path)
    with pytest.raises(rendezvous.ScenarioError) as e:
        rendezvous.Scenario.from_yaml(path)
    assert str(e.value) == expected


def test_override_error_is_the_cli_line():
    path = scenario_path("experiment1_ideal.yaml")
    expected = cli_error_line("validate", path, "--set", "controller.k_c=abc")
    with pytest.raises(rendezvous.ScenarioError) as e:
        rendezvous.Scenario.from_yaml(path, ["controller.k_c=abc"])
    assert str(e.value) == expected


def test_from_dict_error_names_the_key_path(tmp_path, small):
    import json
    small["controller"]["k_c"] = -1
    path = tmp_path / "small.yaml"
    path.write_text(json.dumps(small))
    expected = cli_error_line("validate", path)
    with pytest.raises(rendezvous.ScenarioError) as e:
        rendezvous.Scenario.from_dict(small)
    # The same line; only the origin (the file's name or "<dict>") may differ.
    assert str(e.value) == expected.replace(str(path), "<dict>")
    assert "controller.k_c" in str(e.value)


def test_from_dict_rejects_a_non_dict():
    with pytest.raises(rendezvous.ScenarioError, match="expected a dict"):
        rendezvous.Scenario.from_dict([1, 2])
