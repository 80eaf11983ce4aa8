"""The redesign's promises that code can check: behaviour as recorded (within the stated
tolerance, over short horizons), one pybullet owner, small functions, one source for the
observation layout, no import circles."""

import ast
from pathlib import Path

import numpy as np
import pytest
from reference_episodes import ATOL, CASES, PATH, RTOL, differences, record

from softarm_env.observation import SLOTS, markdown_table, obs_slices

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "softarm_env"
PACKAGES = ("softarm_env", "agents")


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
    assert len((PACKAGE / "env.py").read_text().splitlines()) <= 250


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


def import_graph(root: Path, packages: tuple[str, ...]) -> dict[str, set[str]]:
    """module -> the modules of `packages` (below `root`) it imports, anywhere in its code
    (module level, inside functions, under `if`): relative imports resolved, `from pkg
    import name` an import of pkg.name where that is a module, else of pkg (its __init__)."""
    files = {}
    for package in packages:
        for path in (root / package).rglob("*.py"):
            parts = path.relative_to(root).with_suffix("").parts
            files[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    graph = {}
    for name, path in files.items():
        here = name if path.name == "__init__.py" else name.rpartition(".")[0]
        targets = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = here.split(".")[: len(here.split(".")) - node.level + 1]
                    base = ".".join(up + ([node.module] if node.module else []))
                targets.update(f"{base}.{a.name}" if f"{base}.{a.name}" in files else base for a in node.names)
        graph[name] = set()
        for target in targets:
            while target and target not in files:  # `import a.b.c` of a non-module: its package
                target = target.rpartition(".")[0]
            if target and target != name:
                graph[name].add(target)
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """A cycle of the graph as its nodes, the first repeated at the end; None if it has none."""
    done, path = set(), []

    def visit(node: str) -> list[str] | None:
        if node in path:
            return path[path.index(node) :] + [node]
        if node in done:
            return None
        path.append(node)
        for nxt in sorted(graph.get(node, ())):
            cycle = visit(nxt)
            if cycle:
                return cycle
        path.pop()
        done.add(node)
        return None

    return next((c for c in map(visit, sorted(graph)) if c), None)


def test_no_import_circles():
    """softarm_env and agents import in one direction (agents: policies <- evaluation <-
    training, the paper on policies and evaluation), function-level imports included."""
    graph = import_graph(ROOT, PACKAGES)
    assert {"agents.policies.loading", "agents.evaluation.suite", "agents.training.warm_start"} <= set(graph)
    cycle = find_cycle(graph)
    assert cycle is None, "import circle: " + " -> ".join(cycle)


def test_agents_subpackages_import_only_those_below_them():
    """policies <- evaluation <- training; paper on policies and evaluation; none of them on
    the commands at agents/ top level."""
    below = {"policies": set(), "evaluation": {"policies"}, "training": {"policies", "evaluation"}}
    below["paper"] = {"policies", "evaluation"}
    wrong = []
    for module, targets in import_graph(ROOT, PACKAGES).items():
        parts = module.split(".")
        if parts[0] != "agents" or len(parts) < 2 or parts[1] not in below:
            continue
        for target in targets:
            where = target.split(".")
            if where[0] == "agents" and (len(where) < 3 or where[1] not in below[parts[1]] | {parts[1]}):
                wrong.append(f"{module} -> {target}")
    assert not wrong, wrong


def test_the_import_circle_check_catches_a_lazy_circle(tmp_path):
    """The circle agents had before its subpackages (suite -> training -> warm_start, whose
    function imported load_policy from suite) is found, and a graph without it passes."""
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"b"}}) == ["b", "c", "b"]
    pkg = tmp_path / "old"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("from .baselines import BaselinePolicy\n")
    (pkg / "baselines.py").write_text("import numpy as np\n")
    (pkg / "suite.py").write_text("from .baselines import BaselinePolicy\nfrom .training import load_model\n")
    (pkg / "training.py").write_text("from .warm_start import WarmStartParams\n")
    (pkg / "warm_start.py").write_text("def teacher_policy():\n    from .suite import load_policy\n")
    graph = import_graph(tmp_path, ("old",))
    assert graph["old"] == {"old.baselines"} and graph["old.warm_start"] == {"old.suite"}
    assert find_cycle(graph) == ["old.suite", "old.training", "old.warm_start", "old.suite"]
    (pkg / "warm_start.py").write_text("def teacher_policy():\n    from old import baselines\n")
    assert import_graph(tmp_path, ("old",))["old.warm_start"] == {"old.baselines"}
    assert find_cycle(import_graph(tmp_path, ("old",))) is None
