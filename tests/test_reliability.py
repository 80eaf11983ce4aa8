"""Bad input and faults: every case gets a clear error naming the bad value, or a documented
recovery (README: "Errors and recovery"). Copies never share a physics world."""

import copy
import csv
import math
import pickle
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from softarm_env.config import ConfigError, load_config
from softarm_env.env import SoftArmHRCEnv

BLIND = {"perception": {"enabled": False}}  # fast envs where perception is not the point


def blind_env(**overrides) -> SoftArmHRCEnv:
    from softarm_env.config import merge

    return SoftArmHRCEnv(config=merge(BLIND, overrides))


# ---------------------------------------------------------------------------- config
@pytest.mark.parametrize("overrides, named", [(5, "5"), ("abc", "'abc'"), ([1, 2], "[1, 2]")])
def test_overrides_that_are_not_a_mapping(overrides, named):
    with pytest.raises(ConfigError, match="overrides") as err:
        load_config(None, overrides)
    assert named in str(err.value)


def test_a_config_that_is_not_a_source():
    with pytest.raises(ConfigError, match="float"):
        load_config(3.5)


def test_an_empty_config_file_is_refused(tmp_path):
    path = tmp_path / "empty.yaml"
    path.write_text("# nothing here\n")
    with pytest.raises(ConfigError, match="empty.yaml.*empty"):
        load_config(path)


def test_a_config_file_with_a_syntax_error_names_the_file(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("task: {time_limit_s: [1, \n")
    with pytest.raises(ConfigError, match="broken.yaml"):
        load_config(path)


def test_a_config_file_holding_a_list(tmp_path):
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="list.yaml.*mapping"):
        load_config(path)


@pytest.mark.parametrize(
    "overrides, named",
    [
        ({"task": {"time_limt_s": 3}}, "time_limt_s"),
        ({"task": {"time_limit_s": "long"}}, "'long'"),
        ({"task": {"time_limit_s": -1.0}}, "-1.0"),
        ({"sim": {"physics_dt_s": float("nan")}}, "nan"),
        ({"task": {"start_rad": [0.0, 0.1]}}, "start_rad"),
        ({"controller": {"action_mode": "relative"}}, "'relative'"),
        ({"people": {"withdrawal": {"trigger_force_n": -5.0}}}, "-5.0"),
        ({"people": {"random": {"kind_weights": [0, 0, 0, 0, 0]}}}, "kind_weights"),
        ({"perception": {"cameras": []}}, "cameras"),
    ],
)
def test_bad_config_values_name_the_key_and_value(overrides, named):
    with pytest.raises(ConfigError) as err:
        load_config(None, overrides)
    assert named in str(err.value)


@pytest.mark.parametrize("key, value", [("start_rad", [3.0, 0.0, 0.0]), ("target_rad", [0.0, 0.0, -2.5])])
def test_start_and_target_beyond_the_joint_limits_are_refused(key, value):
    with pytest.raises(ConfigError, match=f"{key}.*limit") as err:
        load_config(None, {"task": {key: value}})
    assert str(max(value, key=abs)) in str(err.value)


def test_a_grid_too_fine_for_memory_is_refused_up_front_with_its_size():
    with pytest.raises(ConfigError, match="grid_resolution_rad.*GB"):
        load_config(None, {"perception": {"grid_resolution_rad": [0.005, 0.005, 0.005]}})


@pytest.mark.parametrize(
    "camera, named",
    [
        ({"position_m": [1.0, 1.0, 1.0], "look_at_m": [1.0, 1.0, 1.0]}, "look_at_m"),
        ({"position_m": [0.0, 0.0, 3.0], "look_at_m": [0.0, 0.0, 0.0], "up": [0.0, 0.0, 1.0]}, "up"),
        ({"up": [0.0, 0.0, 0.0]}, "up"),
    ],
)
def test_degenerate_camera_poses_are_refused(camera, named):
    with pytest.raises(ConfigError, match=named):
        load_config(None, {"perception": {"cameras": [camera]}})


@pytest.mark.parametrize(
    "camera",
    [
        {"position_m": [1.5, -1.2, 1.3], "look_at_m": [5.0, -5.0, 1.3]},  # looking away
        {"position_m": [6.0, 0.0, 0.5], "look_at_m": [0.0, 0.0, 0.5], "max_range_m": 4.0},  # the arm beyond its range
    ],
)
def test_a_camera_that_never_sees_the_arm_is_refused_before_any_table_is_built(tmp_path, camera):
    with pytest.raises(ConfigError, match="camera 0.*never sees the arm: no pixel looks, within its range"):
        SoftArmHRCEnv(config={"perception": {"cameras": [camera], "cache_dir": str(tmp_path)}})
    assert not list(tmp_path.iterdir())  # nothing was built


# ---------------------------------------------------------------------------- scenario files
def _scenario_file(tmp_path, text: str) -> str:
    path = tmp_path / "scenes.yaml"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize(
    "text, named",
    [
        ("mine: {people: [ {parts: [hand]\n", "scenes.yaml"),  # YAML syntax error
        ("mine: 5\n", "mine"),  # entry not a mapping
        ("mine: {people: [{parts: [hand], wrist_m: [0.4, 0.2]}]}\n", "wrist_m"),  # two values for three
        ("mine: {people: [{parts: [tail]}]}\n", "'tail'"),  # unknown body part
        ("- a\n- b\n", "scenes.yaml"),  # not a mapping of names
    ],
)
def test_scenario_files_are_validated_like_config(tmp_path, text, named):
    with pytest.raises(ConfigError) as err:
        blind_env(people={"scenario": "mine", "scenarios_file": _scenario_file(tmp_path, text)})
    assert named in str(err.value) and "scenes.yaml" in str(err.value)


def test_an_unknown_scenario_lists_the_known_ones():
    with pytest.raises(ConfigError, match="'nowhere'.*static_hand"):
        blind_env(people={"scenario": "nowhere"})


# ---------------------------------------------------------------------------- actions
@pytest.fixture(scope="module")
def env():
    e = blind_env()
    e.reset(seed=0)
    yield e
    e.close()


@pytest.mark.parametrize(
    "action, named",
    [
        ([np.nan, 0, 0, 0, 0, 0], "non-finite"),
        ([0, 0, np.inf, 0, 0, 0], "non-finite"),
        ([0.0] * 5, "shape"),
        (np.zeros((2, 6)), "shape"),
        (np.zeros(6, complex), "complex"),
        (["a"] * 6, "real numbers"),
        ({"torque": [0, 0, 0], "stiffness": [0, 0, 0]}, "array of 6 real numbers.*not a dict"),
        ("0 0 0 0 0 0", "not a str"),
    ],
)
def test_bad_actions(env, action, named):
    with pytest.raises(ValueError, match=named):
        env.step(action)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=6, max_size=6))
def test_any_six_floats_are_clipped_or_refused(env, values):
    a = np.array(values)
    if not np.all(np.isfinite(a)):
        with pytest.raises(ValueError, match="non-finite"):
            env.unwrapped.codec.check(a)
        return
    np.testing.assert_array_equal(env.unwrapped.codec.check(a), np.clip(a, -1, 1))


@settings(max_examples=30, deadline=None)
@given(st.floats(allow_nan=True, allow_infinity=True))
def test_any_time_limit_is_accepted_in_range_or_refused_naming_it(value):
    if math.isfinite(value) and 0.01 <= value <= 3600.0:
        assert load_config(None, {"task": {"time_limit_s": value}}).task.time_limit_s == value
    else:
        with pytest.raises(ConfigError, match="time_limit_s"):
            load_config(None, {"task": {"time_limit_s": value}})


# ---------------------------------------------------------------------------- lifecycle
def test_step_before_reset_on_the_unwrapped_env():
    e = blind_env()
    with pytest.raises(gym.error.ResetNeeded, match="reset"):
        e.step(np.zeros(6))
    e.close()


@pytest.mark.parametrize("call", ["step", "reset", "render"])
def test_calls_after_close_say_the_env_is_closed(call):
    e = blind_env()
    e.reset(seed=0)
    e.close()
    e.close()  # closing twice is fine
    with pytest.raises(RuntimeError, match="closed"):
        e.step(np.zeros(6)) if call == "step" else getattr(e, call)()


# ---------------------------------------------------------------------------- reset options
def test_reset_options_set_the_start_and_target():
    e = blind_env()
    start, target = [0.2, 0.5, 0.1], [-0.3, 0.7, 0.4]
    obs, info = e.reset(seed=1, options={"start_rad": start, "target_rad": target})
    np.testing.assert_allclose(info["start_angle_rad"], start)
    np.testing.assert_allclose(info["target_angle_rad"], target)
    np.testing.assert_allclose(e.joint_state[0], start, atol=1e-9)
    _, info = e.reset(seed=1)  # options hold for one reset only
    assert not np.allclose(info["target_angle_rad"], target)
    e.close()


@pytest.mark.parametrize(
    "options, named",
    [
        (5, "mapping"),
        ({"start": [0, 0, 0]}, "'start'"),
        ({"start_rad": [0.0, 0.1]}, "start_rad"),
        ({"target_rad": [0.0, np.nan, 0.0]}, "nan"),
        ({"target_rad": [0.0, 0.0, 9.0]}, "9.0"),
        ({"start_rad": "not-a-list"}, "'start_rad' = 'not-a-list' must be a sequence of 3 finite joint angles in rad"),
        ({"start_rad": "0.1"}, "'start_rad' = '0.1' must be a sequence of 3"),
        ({"target_rad": [0.0, "x", 0.0]}, "'target_rad'"),
        ({"target_rad": {"a": 1}}, "'target_rad'"),
    ],
)
def test_bad_reset_options(options, named):
    e = blind_env()
    with pytest.raises(ValueError) as err:
        e.reset(seed=0, options=options)
    assert named in str(err.value)
    e.close()


# ---------------------------------------------------------------------------- copies
def test_a_deep_copy_is_an_independent_env():
    e = blind_env()
    e.reset(seed=0)
    twin = copy.deepcopy(e)
    assert twin.sim.client_id != e.sim.client_id
    twin.reset(seed=0)
    q_before = e.joint_state[0]
    for _ in range(20):
        twin.step(np.ones(6, np.float32))
    np.testing.assert_array_equal(e.joint_state[0], q_before)  # the original did not move
    twin.close()
    e.step(np.zeros(6, np.float32))  # and still runs
    e.close()


def test_a_pickle_holds_the_constructor_arguments_and_rebuilds_a_fresh_env():
    e = blind_env(task={"time_limit_s": 2.0})
    data = pickle.dumps(e)
    assert len(data) < 100_000
    twin = pickle.loads(data)
    assert twin.config == e.config and twin.sim.client_id != e.sim.client_id
    a = e.reset(seed=4)[0]
    b = twin.reset(seed=4)[0]
    np.testing.assert_array_equal(a, b)
    e.close()
    twin.close()


# ---------------------------------------------------------------------------- cache
def test_a_cache_dir_that_is_an_existing_file_is_a_config_error_naming_it(tmp_path):
    a_file = tmp_path / "tables.bin"
    a_file.write_text("not a folder")
    with pytest.raises(ConfigError, match=r"perception\.cache_dir: .*tables\.bin' is an existing file, not a folder"):
        load_config(None, {"perception": {"cache_dir": str(a_file)}})
    assert load_config(None, {"perception": {"cache_dir": str(tmp_path)}}).perception.cache_dir == str(tmp_path)


def test_an_unusable_cache_folder_falls_back_to_memory_with_a_warning(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    cfg = {"perception": {"cache_dir": str(blocker / "cache"), "cameras": [{}], "grid_resolution_rad": [0.3, 0.3, 0.3]}}
    with pytest.warns(UserWarning, match="cache.*memory"):
        e = SoftArmHRCEnv(config=cfg)
    e.reset(seed=0)
    e.step(np.zeros(6, np.float32))
    with pytest.warns(UserWarning, match="cache.*memory"):
        twin = SoftArmHRCEnv(config=cfg)
    assert twin.perception.tables[0] is e.perception.tables[0]  # built once per process
    twin.close()
    e.close()


# ---------------------------------------------------------------------------- CLIs
@pytest.mark.parametrize(
    "argv, named",
    [
        (["--policy", "baseline", "--episodes", "0", "--per-named", "0"], "no episodes"),
        (["--policy", "baseline", "--episodes", "-3"], "--episodes -3"),
        (["--policy", "baseline", "--per-named", "-1"], "--per-named -1"),
        (["--policy", "baseline", "--policy", "nonsense"], "nonsense"),
    ],
)
def test_suite_cli_validates_arguments_before_running(argv, named, tmp_path):
    from agents.suite import main

    out = tmp_path / "suite"
    with pytest.raises(SystemExit, match=named):
        main(argv + ["--out", str(out)])
    assert not out.exists()


def test_suite_cli_refuses_an_output_path_that_is_a_file(tmp_path):
    from agents.suite import main

    out = tmp_path / "file.txt"
    out.write_text("mine")
    with pytest.raises(SystemExit, match="file.txt"):
        main(["--policy", "baseline", "--episodes", "1", "--per-named", "0", "--out", str(out)])
    assert out.read_text() == "mine"


@pytest.mark.parametrize("overwrite", [[], ["--overwrite"]])
def test_suite_cli_refuses_an_output_that_is_a_file_before_loading_or_running(tmp_path, monkeypatch, overwrite):
    """`python -m agents.suite --out X`, X an existing file: refused by name, --overwrite or
    not, before any policy is loaded or episode runs; the file is left as it was."""
    import agents.evaluation.suite as suite_cli

    def never(*args, **kwargs):
        raise AssertionError("a policy was loaded or an episode ran before --out was checked")

    monkeypatch.setattr(suite_cli, "load_policy", never)
    monkeypatch.setattr(suite_cli, "evaluate", never)
    out = tmp_path / "results.csv"
    out.write_text("mine")
    with pytest.raises(SystemExit, match=r"--out '.*results\.csv' is a file, not a folder"):
        suite_cli.main(["--policy", "baseline", "--policy", "models/ppo_residual.zip", "--out", str(out), *overwrite])
    assert out.read_text() == "mine"


def test_suite_cli_refuses_an_output_below_a_file_before_any_episode(tmp_path, monkeypatch):
    import agents.evaluation.suite as suite_cli

    def no_episodes(*args, **kwargs):
        raise AssertionError("an episode ran before --out was checked")

    monkeypatch.setattr(suite_cli, "evaluate", no_episodes)
    blocker = tmp_path / "file.txt"
    blocker.write_text("mine")
    with pytest.raises(SystemExit, match="file.txt' is a file"):
        suite_cli.main(["--policy", "baseline", "--episodes", "1", "--per-named", "0", "--out", str(blocker / "suite")])
    assert blocker.read_text() == "mine"


def test_train_cli_refuses_nonpositive_timesteps():
    import importlib.util

    spec = importlib.util.spec_from_file_location("train_cli", Path(__file__).resolve().parents[1] / "train.py")
    cli = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cli)
    with pytest.raises(SystemExit, match="total_timesteps.*0"):
        cli.main(["--total-timesteps", "0", "--out", "/tmp/never-written-run"])
    assert not Path("/tmp/never-written-run").exists()


def test_train_paper_and_sweep_clis_refuse_an_output_that_is_a_file(tmp_path):
    import importlib.util

    from agents.paper import reproduce as paper
    from agents.training import sweep

    out = tmp_path / "file.txt"
    out.write_text("mine")
    spec = importlib.util.spec_from_file_location("train_cli", Path(__file__).resolve().parents[1] / "train.py")
    cli = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cli)
    with pytest.raises(SystemExit, match="is a file"):
        cli.main(["--out", str(out)])
    with pytest.raises(SystemExit, match="is a file"):
        paper.main(["--out", str(out)])
    root = Path(__file__).resolve().parents[1]
    with pytest.raises(SystemExit, match="is a file"):
        sweep.main(["--config", str(root / "configs" / "sweep" / "residual_scale.yaml"), "--out", str(out)])
    assert out.read_text() == "mine"


@pytest.mark.parametrize(
    "module, argv, named",
    [
        ("agents.rollout", ["--episodes", "0"], "--episodes 0"),
        ("agents.video", ["--every", "0"], "--every 0"),
        ("agents.video", ["--out", "episode.avi"], "gif, .mp4 or .png"),
    ],
)
def test_other_clis_validate_arguments(module, argv, named):
    import importlib

    with pytest.raises(SystemExit, match=named):
        importlib.import_module(module).main(argv)


def test_no_warning_when_all_is_well():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        e = blind_env()
        e.reset(seed=0)
        e.step(np.zeros(6, np.float32))
        e.close()


def test_loops_compile_without_a_writable_cache(monkeypatch):
    """Where numba can write no cache (a read-only install and home), the package still
    imports: its loops are compiled per process instead."""
    import numba

    from softarm_env import compiled as compiled_module

    real_njit = numba.njit

    def njit_without_cache(*args, **kwargs):
        if kwargs.get("cache"):
            raise RuntimeError("cannot cache function 'f': no locator available for file 'x.py'")
        return real_njit(*args, **kwargs)

    monkeypatch.setattr(compiled_module, "njit", njit_without_cache)

    def add_one(x):
        return x + 1.0

    assert compiled_module.compiled(add_one)(1.5) == 2.5


def test_suite_in_processes_gives_the_rows_of_one_process():
    from agents.evaluation.episodes import cases, evaluate
    from agents.evaluation.suite import CHUNK, evaluate_in_processes
    from agents.policies.loading import load_policy
    from softarm_env.config import load_config

    cfg = load_config(None, {"perception": {"enabled": False}})
    suite_cases = cases("validation", CHUNK + 1, 0)  # two chunks
    specs = ["baseline", "baseline:none:min", "escape:0.1"]
    spread = evaluate_in_processes(specs, cfg, suite_cases, workers=2, episode_s=0.5)
    for spec in specs:
        policy, run_cfg = load_policy(spec, cfg)
        one = evaluate(policy, run_cfg, suite_cases, spec, episode_s=0.5, progress=False)
        keys = ("seed", "success", "steps", "impulse_ns", "final_distance_rad")
        assert [[r[k] for k in keys] for r in spread[spec]] == [[r[k] for k in keys] for r in one]
    # each process ran the policy it was given: a lower stiffness moves the arm otherwise
    assert [r["final_distance_rad"] for r in spread["baseline:none:min"]] != [
        r["final_distance_rad"] for r in spread["baseline"]
    ]


def test_suite_from_recorded_episodes_tables_them_again_and_pairs_them(tmp_path, monkeypatch):
    """`--from-episodes`: the recorded rows of two suites, tabled and paired as one run of both
    would; no episode runs; a policy in two files, an unknown name and a bad value are refused."""
    import agents.evaluation.suite as suite_cli
    from agents.evaluation.episodes import cases, evaluate, paired_differences
    from agents.policies.loading import load_policy
    from softarm_env.config import load_config

    cfg = load_config(None)
    suite_cases = cases("validation", 3, 0)
    rows = {}
    for spec in ("baseline", "baseline:none:max"):
        policy, run_cfg = load_policy(spec, cfg)
        rows[spec] = evaluate(policy, run_cfg, suite_cases, spec, episode_s=1.0, progress=False)
        (tmp_path / spec).mkdir()
        suite_cli.write_table({spec: rows[spec]}, tmp_path / spec)
    files = [str(tmp_path / spec / "episodes.csv") for spec in rows]

    def never(*args, **kwargs):
        raise AssertionError("--from-episodes ran an episode")

    monkeypatch.setattr(suite_cli, "evaluate", never)
    out = tmp_path / "both"
    argv = ["--from-episodes", *files, "--policy", "baseline", "--policy", "baseline:none:max", "--out", str(out)]
    tabled = suite_cli.main(argv)
    expected = paired_differences(rows["baseline:none:max"], rows["baseline"])
    paired = {r["metric"]: r for r in csv.DictReader(open(out / "paired.csv"))}
    for metric, d in expected.items():
        assert float(paired[metric]["mean"]) == pytest.approx(d.mean, rel=1e-5, abs=1e-9, nan_ok=True)
    assert [r["seed"] for r in tabled["baseline"]] == [r["seed"] for r in rows["baseline"]]
    with pytest.raises(SystemExit, match="more than one file"):
        suite_cli.main(["--from-episodes", files[0], files[0], "--policy", "baseline", "--out", str(tmp_path / "x")])
    with pytest.raises(SystemExit, match="'privileged'"):
        suite_cli.main(["--from-episodes", *files, "--policy", "privileged", "--out", str(tmp_path / "y")])
    bad = tmp_path / "bad.csv"
    bad.write_text(open(files[0]).read().replace(",True,", ",yes,", 1))
    with pytest.raises(SystemExit, match=r"line \d+: success = 'yes'"):
        suite_cli.main(["--from-episodes", str(bad), "--policy", "baseline", "--out", str(tmp_path / "z")])
