"""The headroom of a residual, measured on the held-out suite before any training: the
baseline, no avoidance at all, and a privileged reference (the same baseline fed the
people's geometric C-obstacle, no camera), paired against the baseline, and every episode
the baseline fails, classified.

    python -m agents.headroom --episodes 200 --out results/headroom
    python -m agents.headroom --episodes 200 --out results/headroom --resume      # after an interruption
    python -m agents.headroom --episodes 200 --out results/headroom --workers 2   # episodes in 2 processes

Rows (policy specs: agents.policies.loading): `baseline` (C-force + CF-VST from the depth maps),
`baseline:none:max` (no C-force, full stiffness: no avoidance) and `privileged`
(`perception.source: ground_truth`). Every policy runs the same test-split episodes
(agents/evaluation/episodes.py `cases`). Each episode that does not reach the target is classified
(agents/evaluation/ends.py `classify_end`): target occupied, target in the grey area, time limit with
a person in the way, time limit while slow, limit cycle, local minimum, physics blow-up.

Writes `headroom.md` (the tables), `headroom.json` (summaries, paired differences,
classes) and `episodes_<policy>.jsonl` (one line per finished episode, which --resume
reads back; a resume with another env config is refused, episodes of other code run again, and
every row names the git revision it ran on). An existing
--out is never overwritten unless --overwrite is given.
"""

from __future__ import annotations

import argparse
import itertools
import json
import subprocess
import sys
from collections import Counter
from pathlib import Path

import gymnasium as gym
from tqdm import tqdm

import softarm_env  # noqa: F401
from agents.policies.loading import load_policy
from softarm_env.config import ConfigError, config_to_dict, load_config

from .ends import END_KINDS, PathRecorder, classify_end
from .episodes import (
    EPISODE_S,
    NAMED,
    PAIRED_METRICS,
    Case,
    case_of,
    cases,
    evaluate,
    means,
    paired_differences,
    paired_table,
    summary_table,
)
from .suite import check_out

POLICIES = {"baseline": "baseline", "no avoidance": "baseline:none:max", "privileged reference": "privileged"}
OUTPUTS = ("headroom.md", "headroom.json")


def _slug(name: str) -> str:
    return name.replace(" ", "_")


def _revision() -> str:
    """The code's git revision, with a digest of the uncommitted changes to the package and
    agents/ (episodes of other code are not resumed), or 'unknown'."""
    import hashlib

    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True).stdout
        diff = subprocess.run(
            ["git", "diff", "HEAD", "--", "softarm_env", "agents"], cwd=root, capture_output=True, check=True
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head.strip() + (f"+{hashlib.sha256(diff).hexdigest()[:12]}" if diff else "")


def _load_done(path: Path, meta: dict) -> list[dict]:
    """The episodes a previous run with the same env config and code revision finished
    (resume). Another env config is refused; episodes of another code revision run again,
    so that every paired difference compares two episodes of the same code."""
    if not path.is_file():
        return []
    lines = path.read_text().splitlines()
    saved = json.loads(lines[0]) if lines else {}
    if saved.get("env_config") != meta["env_config"]:
        raise SystemExit(f"--resume: {path} was written for another env config; pass --overwrite to start anew")
    rows = []
    for line in lines[1:]:
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:  # a line cut off by an interruption: that episode runs again
            continue
    same = [r for r in rows if r.get("revision") == meta["revision"]]
    if len(same) < len(rows):
        print(f"note: {len(rows) - len(same)} episodes of {path} come from another code revision; they run again")
    return same


CHUNK = 15  # episodes per task when the work is spread over processes


def run_chunk(name: str, spec: str, env_cfg: dict, chunk: list[Case], path: Path, revision: str, progress: bool = True) -> int:
    """Run `chunk` of the policy's cases, classify each end and append each row to `path`
    as it finishes (one write per line, so processes can share the file); returns the count."""
    policy, cfg = load_policy(spec, load_config(env_cfg))
    recorder = PathRecorder()

    def classify(env: gym.Env, row: dict) -> None:
        row.update(classify_end(env, recorder.path_rad, row["success"], row["end"]), revision=revision)
        with path.open("a") as fh:
            fh.write(json.dumps(row) + "\n")

    evaluate(policy, cfg, chunk, name, EPISODE_S, hook=recorder, after=classify, progress=progress)
    return len(chunk)


def _run_task(task: tuple) -> int:
    return run_chunk(*task, progress=False)


def run_all(
    env_cfg, suite_cases: list[Case], out: Path, meta: dict, resume: bool, workers: int, report_only: bool = False
) -> dict[str, list[dict]]:
    """Every policy's rows, in case order: the episodes not yet in episodes_<policy>.jsonl
    (all, unless resuming) run in `workers` processes, the policies' chunks taken in turn.
    With report_only nothing runs, and the rows are those of the cases every policy finished."""
    env_dict = config_to_dict(env_cfg)
    per_policy, paths = [], {}
    for name, spec in POLICIES.items():
        load_policy(spec, env_cfg)  # a bad spec fails before any episode
        path = paths[name] = out / f"episodes_{_slug(name)}.jsonl"
        if report_only:
            continue
        done = {case_of(r) for r in (_load_done(path, meta) if resume else [])}
        if not path.is_file() or not resume:
            path.write_text(json.dumps(meta) + "\n")
        todo = [c for c in suite_cases if c not in done]
        per_policy.append(
            [(name, spec, env_dict, todo[i : i + CHUNK], path, meta["revision"]) for i in range(0, len(todo), CHUNK)]
        )
    tasks = [t for turn in itertools.zip_longest(*per_policy) for t in turn if t is not None]
    if workers == 1:
        for task in tasks:
            run_chunk(*task)
    elif tasks:
        import multiprocessing as mp

        with mp.get_context("spawn").Pool(workers) as pool, tqdm(total=sum(len(t[3]) for t in tasks), desc="episodes") as bar:
            for n in pool.imap_unordered(_run_task, tasks):
                bar.update(n)
    rows = {name: {case_of(r): r for r in _load_done(path, meta)} for name, path in paths.items()}
    common = [c for c in suite_cases if all(c in r for r in rows.values())]
    if not report_only and len(common) != len(suite_cases):
        raise RuntimeError(f"{len(suite_cases) - len(common)} episodes are missing from {out} after the run")
    return {name: [r[c] for c in common] for name, r in rows.items()}


def class_table(results: dict[str, list[dict]], baseline: str = "baseline") -> str:
    """Markdown: per end class of the baseline's episodes, how many, and how many of those
    same episodes each other policy reaches the target in."""
    others = [n for n in results if n != baseline]
    base = results[baseline]
    failed = [i for i, r in enumerate(base) if not r["success"]]
    header = ["baseline's end", "episodes", "share of failures"] + [f"{n} succeeds" for n in others]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    counts = Counter(base[i]["kind"] for i in failed)
    for kind in END_KINDS[1:]:
        index = [i for i in failed if base[i]["kind"] == kind]
        if not index:
            continue
        wins = [str(sum(results[n][i]["success"] for i in index)) for n in others]
        lines.append(f"| {kind} | {counts[kind]} | {counts[kind] / len(failed):.2f} | " + " | ".join(wins) + " |")
    wins = [str(sum(results[n][i]["success"] for i in failed)) for n in others]
    lines.append(f"| all failures | {len(failed)} | {'1.00' if failed else '–'} | " + " | ".join(wins) + " |")
    return "\n".join(lines)


def own_classes(results: dict[str, list[dict]]) -> dict[str, dict[str, int]]:
    """policy -> end class -> episodes, over every policy's own episodes."""
    return {n: dict(Counter(r["kind"] for r in rows)) for n, rows in results.items()}


def report(results: dict[str, list[dict]], n_random: int, per_named: int) -> tuple[str, dict]:
    """(headroom.md, headroom.json) of the three policies' rows."""
    n, planned = len(results["baseline"]), n_random + per_named * len(NAMED)
    scope = f"{n} episodes" if n == planned else f"{n} of the {planned} planned episodes (a partial report)"
    md = "\n\n".join(
        [
            f"# Headroom on the held-out suite ({scope}; suite of {n_random} of the training distribution, "
            f"{per_named} per named scenario; test split, {EPISODE_S:g} s each)",
            "## Each policy (mean ± 95 % Student t half-width over episodes)\n\n" + summary_table(results),
            "## Paired against the baseline (policy - baseline per episode: mean [95 % Student t interval])\n\n"
            + paired_table(results, "baseline"),
            "## The baseline's failed episodes, by how they ended, and who reaches the target in them\n\n"
            + class_table(results),
            "## Every policy's own episodes, by how they ended\n\n"
            + "\n".join(
                f"- {name}: " + ", ".join(f"{k} {v}" for k, v in sorted(c.items())) for name, c in own_classes(results).items()
            ),
        ]
    )
    data = {
        "episodes": n,
        "summaries": {name: means(rows) for name, rows in results.items()},
        "paired_against_baseline": {
            name: {m: vars(d) for m, d in paired_differences(rows, results["baseline"]).items() if m in PAIRED_METRICS}
            for name, rows in results.items()
            if name != "baseline"
        },
        "baseline_failures": {k: v for k, v in own_classes(results)["baseline"].items() if k != "success"},
        "classes": own_classes(results),
    }
    return md + "\n", data


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=200, help="episodes of the training distribution (test split)")
    parser.add_argument("--per-named", type=int, default=3, help="episodes per named scenario")
    parser.add_argument("--env-config", default=None, help="env config YAML (default: the defaults)")
    parser.add_argument("--out", type=Path, default=Path("results") / "headroom")
    parser.add_argument("--workers", type=int, default=1, help="processes running episodes (default 1)")
    parser.add_argument("--resume", action="store_true", help="continue an interrupted run in --out")
    parser.add_argument(
        "--report-only", action="store_true", help="run nothing: the tables of the episodes every policy finished so far"
    )
    parser.add_argument("--overwrite", action="store_true", help="start anew in an existing --out")
    args = parser.parse_args(argv)
    for flag, value in (("--episodes", args.episodes), ("--per-named", args.per_named)):
        if value < 0:
            raise SystemExit(f"{flag} {value}: must be 0 or more")
    if args.workers < 1:
        raise SystemExit(f"--workers {args.workers}: must be 1 or more")
    if args.resume and args.overwrite:
        raise SystemExit("--resume and --overwrite: choose one")
    episode_files = tuple(f"episodes_{_slug(n)}.jsonl" for n in POLICIES)
    if args.report_only and (args.resume or args.overwrite):
        raise SystemExit("--report-only runs nothing; it goes without --resume and --overwrite")
    keep = args.resume or args.report_only
    check_out(args.out, OUTPUTS + (() if keep else episode_files), args.overwrite or keep)
    try:
        env_cfg = load_config(args.env_config)
        suite_cases = cases("test", args.episodes, args.per_named)
    except (ConfigError, ValueError) as exc:
        raise SystemExit(str(exc)) from None
    if not suite_cases:
        raise SystemExit("--episodes 0 and --per-named 0: the suite would have no episodes")
    args.out.mkdir(parents=True, exist_ok=True)
    meta = json.loads(json.dumps({"revision": _revision(), "env_config": config_to_dict(env_cfg)}))  # as read back
    results = run_all(env_cfg, suite_cases, args.out, meta, args.resume, args.workers, args.report_only)
    if not results["baseline"]:
        raise SystemExit(f"--report-only: no episode in {args.out} that every policy finished")
    md, data = report(results, args.episodes, args.per_named)
    (args.out / "headroom.md").write_text(md)
    revisions = sorted({r.get("revision", "unrecorded") for rows in results.values() for r in rows})
    (args.out / "headroom.json").write_text(json.dumps({**data, "revisions": revisions}, indent=1, default=float))
    print(md)
    print(f"wrote {args.out}/headroom.md, headroom.json, episodes_*.jsonl")
    print(f"reproduce: python -m agents.headroom {' '.join(sys.argv[1:] if argv is None else argv)}")
    return {"results": results, **data}


if __name__ == "__main__":
    main()
