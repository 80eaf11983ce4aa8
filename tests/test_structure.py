"""The redesign's promises that code can check: behaviour as recorded (within the stated
tolerance, over short horizons), one pybullet owner, small functions, one source for the
observation layout."""

import ast
from pathlib import Path

import numpy as np
import pytest
from reference_episodes import ATOL, CASES, PATH, RTOL, differences, record

from softarm_env.observation import SLOTS, markdown_table, obs_slices

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "softarm_env"


@pytest.mark.parametrize("case", sorted(CASES))
def test_episodes_equal_the_recording_within_tolerance(case):
    """Tens of steps of each case against tests/data/reference_episodes.npz, recorded on
    another machine perhaps: equal within RTOL / ATOL (reference_episodes.py says why; it
    re-records with --write)."""
    data = record(case)
    with np.load(PATH) as reference:
        missing = sorted(set(data) - set(reference.files))
        assert not missing, f"{missing} not recorded: re-record with python tests/reference_episodes.py --write"
        worst = differences(data, {k: reference[k] for k in data})
    beyond = {k: v for k, v in worst.items() if v > 1.0}
    assert not beyond, f"beyond rtol {RTOL} / atol {ATOL} (in units of the tolerance): {beyond}"


def test_only_the_sim_module_talks_to_pybullet():
    for path in PACKAGE.rglob("*.py"):
        if path.name == "sim.py" and path.parent == PACKAGE:
            continue
        text = path.read_text()
        assert "physicsClientId" not in text, path
        assert "import pybullet" not in text, path


def test_no_function_in_the_package_is_longer_than_60_lines():
    long = []
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = node.end_lineno - node.lineno + 1
                if length > 60:
                    long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({length} lines)")
    assert not long, long


def test_env_module_is_mostly_composition():
    # 240 lines before the info level, the perception source, the residual's fade and the
    # progress slots and the contact latch came; their parts live in their own modules
    # (step_info, progress, action)
    assert len((PACKAGE / "env.py").read_text().splitlines()) <= 265


def test_perception_and_control_import_neither_pybullet_nor_gymnasium():
    for sub in ("perception", "control"):
        for path in (PACKAGE / sub).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text())):
                names = (
                    [a.name for a in node.names]
                    if isinstance(node, ast.Import)
                    else [node.module or ""]
                    if isinstance(node, ast.ImportFrom)
                    else []
                )
                assert not any(n.split(".")[0] in ("pybullet", "gymnasium") for n in names), path


def test_readme_observation_table_is_the_specs():
    assert markdown_table() in (ROOT / "README.md").read_text()
    assert sum(s.width for s in SLOTS) == max(sl.stop for sl in obs_slices().values())
