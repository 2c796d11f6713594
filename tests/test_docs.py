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


# Code paths the pages name in backticks: from the checkout's root, or short forms rooted in the
# package (blender/compat.py), native/src (detail/parallel.hpp) or anywhere under native/ (x.cpp).
FULL_PATH = re.compile(r"`((?:addon|native|scripts|tests|blender_tests|docs)/[A-Za-z0-9_./-]+)`")
SHORT_PATH = re.compile(r"`((?:blender|growth|faces|io|cli|testing)/[A-Za-z0-9_./-]+\.(?:py|js)"
                        r"|detail/[A-Za-z0-9_.-]+\.[ch]pp|[A-Za-z0-9_]+\.[ch]pp)`")


def missing_paths(page: Path, root: Path = ROOT) -> list:
    """The files and folders a page names in backticks that the checkout does not have."""
    text = page.read_text(encoding="utf-8")
    native_names = {p.name for p in (root / "native").rglob("*") if p.is_file()}
    missing = [path for path in FULL_PATH.findall(text) if not (root / path).exists()]
    for path in SHORT_PATH.findall(text):
        if path.startswith("detail/"):
            found = (root / "native" / "src" / path).exists()
        elif "/" in path:
            found = (root / "addon" / "coremorph" / path).exists()
        else:
            found = path in native_names
        if not found:
            missing.append(path)
    return missing


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(ROOT)) for p in PAGES])
def test_code_paths_named_exist(page):
    assert missing_paths(page) == []


def test_a_missing_code_path_is_caught(tmp_path):
    (tmp_path / "native" / "src" / "detail").mkdir(parents=True)
    (tmp_path / "native" / "src" / "detail" / "parallel.hpp").write_text("", encoding="utf-8")
    (tmp_path / "addon" / "coremorph" / "blender").mkdir(parents=True)
    (tmp_path / "addon" / "coremorph" / "blender" / "compat.py").write_text("", encoding="utf-8")
    page = tmp_path / "page.md"
    page.write_text("`detail/parallel.hpp` `blender/compat.py` `parallel.hpp` `native/src/detail/`\n"
                    "`detail/gone.cpp` `growth/planar.py` `scripts/gone.sh` `gone.hpp`\n", encoding="utf-8")
    assert sorted(missing_paths(page, tmp_path)) == ["detail/gone.cpp", "gone.hpp", "growth/planar.py", "scripts/gone.sh"]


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
