"""The README and docs/: every link resolves inside the repository (files and headings), none
leaves it, and the README stays a manual of at most 400 lines."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
README_MAX_LINES = 400

FENCE = re.compile(r"^\s*(```|~~~)")
INLINE_CODE = re.compile(r"`[^`]*`")
LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]*)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
AUTOLINK = re.compile(r"<((?:https?|ftp|mailto):[^>\s]+)>")
BARE_URL = re.compile(r"\b(?:https?|ftp)://\S+|\bwww\.\w[\w-]*\.\w+")
SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def prose_lines(text: str) -> list[tuple[int, str]]:
    """(line number, line without inline code) for every line outside fenced code blocks."""
    out, fenced = [], False
    for number, line in enumerate(text.splitlines(), 1):
        if FENCE.match(line):
            fenced = not fenced
            continue
        if not fenced:
            out.append((number, INLINE_CODE.sub("``", line)))
    return out


def links(text: str) -> list[tuple[int, str]]:
    """(line number, target) of every Markdown link, image and reference definition."""
    found = []
    for number, line in prose_lines(text):
        found += [(number, m.group(1)) for m in LINK.finditer(line)]
        found += [(number, m.group(1)) for m in AUTOLINK.finditer(line)]
        ref = REFERENCE.match(line)
        if ref:
            found.append((number, ref.group(1)))
    return found


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*]|<[^>]+>", "", heading.strip()).lower()
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path: Path) -> set[str]:
    """Every heading anchor of a Markdown page (repeated headings get -1, -2, ... as on GitHub)."""
    seen: dict[str, int] = {}
    out = set()
    fenced = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if FENCE.match(line):
            fenced = not fenced
            continue
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if fenced or not m:
            continue
        base = slug(m.group(1))
        n = seen.get(base, 0)
        seen[base] = n + 1
        out.add(base if n == 0 else f"{base}-{n}")
    return out


def broken(page: Path, target: str) -> str | None:
    """Why `target` (a link on `page`) does not resolve inside the repository, or None."""
    if SCHEME.match(target) or target.startswith("//"):
        return "links outside the repository"
    file_part, _, fragment = target.partition("#")
    dest = (page.parent / file_part).resolve() if file_part else page
    try:
        dest.relative_to(ROOT)
    except ValueError:
        return "points outside the repository"
    if not dest.exists():
        return f"{dest.relative_to(ROOT)} does not exist"
    if fragment:
        if dest.suffix != ".md":
            return "a fragment on a file that is not Markdown"
        if fragment not in anchors(dest):
            return f"no heading #{fragment} in {dest.relative_to(ROOT)}"
    return None


def test_the_link_checker_catches_what_it_should(tmp_path):
    page = ROOT / "README.md"
    assert broken(page, "docs/no-such-page.md") and broken(page, "#no-such-heading")
    assert broken(page, "https://example.org/") and broken(page, "mailto:a@b.c") and broken(page, "../../etc/passwd")
    assert broken(page, "LICENSE#x")
    assert broken(page, "LICENSE") is None and broken(page, "#quick-start") is None
    assert slug("Sweeps on Ray Tune (`agents/sweep.py`)") == "sweeps-on-ray-tune-agentssweeppy"
    assert slug("Fig. 11: stuck states") == "fig-11-stuck-states" and slug("The `info_level` key") == "the-info_level-key"
    text = 'a [link](x.md) and `[not](code.md)`\n```\n[nor](this.md)\n```\n![img](y.png "t")\n[r]: z.md\n'
    assert [t for _, t in links(text)] == ["x.md", "y.png", "z.md"]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_link_resolves_inside_the_repository(page):
    text = page.read_text(encoding="utf-8")
    problems = [f"line {n}: ({t}) {why}" for n, t in links(text) if (why := broken(page, t))]
    problems += [f"line {n}: a bare address {m.group(0)!r}" for n, line in prose_lines(text) for m in BARE_URL.finditer(line)]
    assert not problems, f"{page.relative_to(ROOT)}:\n" + "\n".join(problems)


def test_the_readme_is_a_manual_of_at_most_400_lines():
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= README_MAX_LINES, f"README.md has {len(lines)} lines; at most {README_MAX_LINES}"


def test_the_readme_names_the_set_up_the_test_and_the_slow_test_commands():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert 'pip install torch==2.13.0 -e ".[dev,sweep,datasets]" && python -m agents.suite' in text
    assert "python -m pytest -q\n" in text and "python -m pytest -q -m slow" in text


def test_no_file_names_a_session_of_the_project():
    """A reader has no sessions: dates, commits and model versions say when."""
    import subprocess

    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    pattern = re.compile(r"\bsessions? \d+|\bsession's\b|\bthis session\b", re.IGNORECASE)
    hits = [
        f"{name}:{i}"
        for name in files
        if name.endswith((".md", ".py", ".yaml", ".yml", ".toml")) and (ROOT / name).is_file()
        for i, line in enumerate((ROOT / name).read_text(encoding="utf-8").splitlines(), 1)
        if pattern.search(line) and name != "tests/test_docs.py"
    ]
    assert not hits, hits
