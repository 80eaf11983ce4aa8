from pathlib import Path

import pytest

from softarm_env.config import ConfigError, EnvConfig, default_yaml, load_config

ROOT = Path(__file__).resolve().parents[1]


def test_default_yaml_equals_dataclass_defaults():
    """The file lists every key (as generated), not only the loaded config's equality: a key
    missing from it would fall back to its default unseen."""
    path = ROOT / "configs" / "default.yaml"
    assert load_config(path) == EnvConfig()
    assert path.read_text() == default_yaml(), "regenerate: python -m softarm_env.config > configs/default.yaml"


def test_dict_overrides_nested_and_joint_list():
    cfg = load_config({"sim": {"physics_dt_s": 0.002}, "arm": {"joints": [{}, {"link_mass_kg": 2.0}, {}]}})
    assert cfg.sim.physics_dt_s == 0.002 and cfg.sim.substeps == 5
    assert cfg.arm.joints[1].link_mass_kg == 2.0
    assert cfg.arm.joints[1].name == EnvConfig().arm.joints[1].name  # other fields kept
    assert cfg.arm.joints[2] == EnvConfig().arm.joints[2]


def test_a_list_replaces_the_list():
    with pytest.raises(ConfigError, match="SoftArm has 3"):
        load_config({"arm": {"joints": [{}]}})
    cfg = load_config({"perception": {"cameras": [{}, {"position_m": [1.5, 1.2, 1.3]}]}})
    assert len(cfg.perception.cameras) == 2 and cfg.perception.cameras[1].width_px == 64


def test_a_yaml_list_longer_than_the_defaults(tmp_path):
    path = tmp_path / "three.yaml"
    path.write_text(
        "perception:\n  cameras:\n    - {}\n    - {position_m: [1.2, 1.5, 1.3]}\n"
        "    - {position_m: [-0.6, -0.3, 1.8], width_px: 80}\n"
    )
    cfg = load_config(path)
    assert len(cfg.perception.cameras) == 3
    assert cfg.perception.cameras[2].position_m == (-0.6, -0.3, 1.8) and cfg.perception.cameras[2].width_px == 80


def test_body_parts_merge_by_name():
    """Named entries update the part of that name, whatever their order; the others stay."""
    cfg = load_config(
        {"people": {"body_parts": [{"name": "torso", "transient_force_limit_n": 99.0}, {"name": "hand", "radius_m": 0.05}]}}
    )
    parts = {p.name: p for p in cfg.people.body_parts}
    default = {p.name: p for p in EnvConfig().people.body_parts}
    assert parts["torso"].transient_force_limit_n == 99.0 and parts["torso"].region == default["torso"].region
    assert parts["hand"].radius_m == 0.05 and parts["hand"].region == default["hand"].region
    assert parts["head"] == default["head"] and len(parts) == 5


def test_body_parts_must_all_be_named():
    from softarm_env.config import PeopleConfig, validate

    with pytest.raises(ConfigError, match="body_parts names"):
        validate(PeopleConfig, {"body_parts": [{"name": "hand"}]})


def test_unknown_key_is_named():
    with pytest.raises(ConfigError, match="physics_dt"):
        load_config({"sim": {"physics_dt": 0.001}})
    with pytest.raises(ConfigError, match="bogus"):
        load_config({"bogus": {}})


def test_out_of_range_names_key_and_range():
    with pytest.raises(ConfigError, match=r"task\.success_tolerance_rad.*\[0\.0001, 1\.0\]"):
        load_config({"task": {"success_tolerance_rad": 5.0}})
    with pytest.raises(ConfigError, match=r"arm\.joints\[2\]\.link_mass_kg"):
        load_config({"arm": {"joints": [{}, {}, {"link_mass_kg": -1.0}]}})
    with pytest.raises(ConfigError, match="nan"):
        load_config({"sim": {"gravity_m_per_s2": float("nan")}})


def test_control_period_must_be_whole_number_of_physics_steps():
    with pytest.raises(ConfigError, match="whole multiple"):
        load_config({"sim": {"physics_dt_s": 0.003, "control_dt_s": 0.01}})


def test_wrong_types_and_files(tmp_path):
    with pytest.raises(ConfigError, match="must be a number"):
        load_config({"sim": {"physics_dt_s": "fast"}})
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("sim: [1, 2\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_config(bad)
    with pytest.raises(ConfigError, match="choose one of"):
        load_config({"controller": {"action_mode": "telepathic"}})


def test_gym_make_takes_path_and_dict(make_env, tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("task:\n  time_limit_s: 0.5\n")
    env = make_env(config=str(path))
    assert env.unwrapped.config.task.time_limit_s == 0.5
    env2 = make_env(config={"reward": {"success_bonus": 3.0}})
    assert env2.unwrapped.config.reward.success_bonus == 3.0
