"""The repository's documents stand alone.

- No tracked text file points to documents outside the repository (a parent folder's files, or
  the names of the working notes the project was started from), so a clone anywhere can follow
  every reference.
- Every relative link in README.md and docs/**/*.md reaches a file or folder of the repository.
"""
import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("NURBSUB_SOURCE_DIR", Path(__file__).resolve().parents[2]))
OUTSIDE = re.compile(r"\.\./shared|\b(?:EXTRAORDINARY|ALGORITHM|BOUNDARIES)\.md\b")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
TEXT_SUFFIXES = {".md", ".cpp", ".hpp", ".h", ".py", ".pyi", ".txt", ".cmake", ".json", ".toml",
                 ".sh", ".in", ".cfg", ".yml", ".yaml"}


def tracked_files():
    try:
        out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                             check=True).stdout
        names = [n for n in out.splitlines() if n]
    except (OSError, subprocess.CalledProcessError):
        names = [str(p.relative_to(ROOT)) for p in ROOT.rglob("*")
                 if p.is_file() and "build" not in p.relative_to(ROOT).parts[:1]]
    return [ROOT / n for n in names]


def text_files():
    for p in tracked_files():
        if (p.suffix in TEXT_SUFFIXES or p.name in {"CMakeLists.txt", "run", "install-deps"}) \
                and p.is_file() and p != Path(__file__).resolve():
            yield p


def test_no_file_points_outside_the_repository():
    offenders = []
    for p in text_files():
        for n, line in enumerate(p.read_text(errors="replace").splitlines(), 1):
            if OUTSIDE.search(line):
                offenders.append(f"{p.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not offenders, "references outside the repository:\n" + "\n".join(offenders)


def markdown_files():
    yield ROOT / "README.md"
    yield from sorted((ROOT / "docs").rglob("*.md"))


@pytest.mark.parametrize("md", list(markdown_files()), ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(md):
    broken = []
    for n, line in enumerate(md.read_text().splitlines(), 1):
        for target in LINK.findall(line):
            if re.match(r"[a-z]+:", target) or target.startswith("#"):
                continue  # a URL or an anchor in the same page
            path = target.split("#", 1)[0]
            if not (md.parent / path).exists():
                broken.append(f"{md.relative_to(ROOT)}:{n}: {target}")
    assert not broken, "links to nothing:\n" + "\n".join(broken)


def test_the_checks_see_what_they_look_for(tmp_path):
    assert OUTSIDE.search("see ../shared/notes") and OUTSIDE.search("as ALGORITHM.md says")
    assert not OUTSIDE.search("docs/spec/curves.md")
    assert LINK.findall("a [b](c.md#x) d [e](https://f)") == ["c.md#x", "https://f"]
