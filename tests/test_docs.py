"""The README stays a front page, the docs' links resolve, and the README's example runs."""

import os
import re
import subprocess
import sys
import unicodedata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = sorted((ROOT / "docs").glob("*.md"))
PAGES = [README] + DOCS

# [text](target) and ![alt](target); the target ends at whitespace or ')' (no titles are used).
LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^(```|~~~)")


def prose(text: str) -> str:
    """The text outside fenced code blocks, where links are links."""
    kept, fenced = [], False
    for line in text.splitlines():
        if FENCE.match(line.strip()):
            fenced = not fenced
            continue
        if not fenced:
            kept.append(line)
    return "\n".join(kept)


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link in a heading keeps its text
    text = text.strip().lower()
    kept = []
    for ch in text:
        if ch in " -_" or ch.isalnum() or unicodedata.category(ch).startswith("M"):
            kept.append("-" if ch == " " else ch)
    return "".join(kept)


def anchors(path: Path) -> set:
    """Every heading's anchor in a Markdown file, with GitHub's -1, -2 … for repeats."""
    seen, result = {}, set()
    for line in prose(path.read_text(encoding="utf-8")).splitlines():
        match = re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if not match:
            continue
        base = slug(match.group(2))
        count = seen.get(base, 0)
        seen[base] = count + 1
        result.add(base if count == 0 else f"{base}-{count}")
    return result


def broken_links(page: Path) -> list:
    """The relative links and images of one page that name no file or no heading there."""
    broken = []
    for target in LINK.findall(prose(page.read_text(encoding="utf-8"))):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):  # http:, https:, mailto:
            continue
        path_part, _, anchor = target.partition("#")
        dest = (page.parent / path_part).resolve() if path_part else page
        if not dest.exists():
            broken.append(f"{target}: no file {dest.relative_to(ROOT) if ROOT in dest.parents else dest}")
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
            broken.append(f"{target}: no heading #{anchor} in {dest.name}")
    return broken


def test_slugs_follow_github():
    assert slug("Install in Blender") == "install-in-blender"
    assert slug("2D fronts (`scripts/bench.py fronts`)") == "2d-fronts-scriptsbenchpy-fronts"
    assert slug("Whole heads: closed meshes through the sphere domain") == "whole-heads-closed-meshes-through-the-sphere-domain"
    assert slug("Scans: Detect Landmarks") == "scans-detect-landmarks"


def test_a_missing_file_or_heading_is_caught(tmp_path):
    page = tmp_path / "page.md"
    (tmp_path / "there.md").write_text("# Here\n\n## Two words\n", encoding="utf-8")
    page.write_text("[a](there.md#two-words) [b](there.md#nowhere) ![c](gone.png)\n"
                    "```\n[not a link](inside-a-fence.md)\n```\n", encoding="utf-8")
    broken = broken_links(page)
    assert len(broken) == 2, broken
    assert any("#nowhere" in b for b in broken) and any("gone.png" in b for b in broken)


def test_readme_is_a_front_page():
    lines = README.read_text(encoding="utf-8").count("\n")
    assert lines <= 210, f"README.md has {lines} lines; move detail into docs/"


def test_architecture_fits_on_a_page():
    lines = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8").count("\n")
    assert lines <= 120, f"docs/architecture.md has {lines} lines"


def test_architecture_shows_its_picture():
    images = [t for t in LINK.findall(prose((ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")))
              if t.endswith((".svg", ".png"))]
    assert images, "docs/architecture.md has no picture of the layers"


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(ROOT)) for p in PAGES])
def test_links_and_images_resolve(page):
    assert broken_links(page) == []


def readme_example() -> str:
    match = re.search(r"^```python\n(.*?)^```", README.read_text(encoding="utf-8"), re.M | re.S)
    assert match, "README.md has no ```python block"
    return match.group(1)


def test_readme_example_runs(tmp_path):
    """The first Python block of the README, run as a user would, from an empty folder."""
    code = readme_example()
    assert 0 < code.count("\n") <= 14, "the README's example should stay about ten lines"
    env = dict(os.environ, PYTHONPATH=str(ROOT / "addon"))
    run = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip(), "the example prints what it made"
    assert list(tmp_path.iterdir()) == [], "the example leaves no files behind"
