"""The documentation and the command line agree (issue 26, item 20): every flag of `nurbsub` the
docs name (README.md, docs/*.md: in backticks or code blocks) exists in the subcommand named with
it, and every flag of every subcommand's --help is in the CLI reference (docs/cli.md, a table per
subcommand). A feature said to be "on request" names the flag that requests it."""
import pathlib
import re
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
SUBCOMMANDS = ["subdivide", "convert", "info", "validate", "evaluate", "knots", "analyze", "tune"]

# Flags in the docs that belong to other programs: nurbsub-bench (docs/performance.md,
# quad-meshes.md), the figure scripts, cmake, ctest, pkg-config, valgrind, perf. A bare flag not
# in nurbsub's --help must be one of these.
OTHER_TOOLS = {
    "nurbsub-bench": {"--only", "--grids", "--degrees", "--trials", "--threads", "--no-peak", "--quick", "--json",
                      "--io-floor", "--cli"},
    "docs/figures scripts": {"--exe"},
    "cmake, ctest, pkg-config": {"--preset", "--install", "--prefix", "--cflags", "--libs", "--verbose", "--build",
                                 "--target"},
    "valgrind, perf": {"--tool", "--no-children"},
}
OTHER_FLAGS = set().union(*OTHER_TOOLS.values())

FLAG = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*|-[a-zA-Z])(?![\w-])")


def help_flags(exe, sub=None):
    """The flags --help lists (short and long), -h and --help included."""
    text = subprocess.run([exe, *([sub] if sub else []), "--help"], capture_output=True, text=True,
                          check=True).stdout
    flags = set()
    for line in text.splitlines():
        m = re.match(r"^  ((?:-\w,)?--[a-z][\w-]*)", line)  # options start at column 2
        if m:
            flags.update(m.group(1).split(","))
    return flags


@pytest.fixture
def flags(exe):
    return {sub: help_flags(exe, sub) for sub in [None, *SUBCOMMANDS]}


def snippets(path):
    """(line number, text) of each inline code span (spans may cross line breaks within a
    paragraph) and each code-block line of a Markdown file."""
    out, fenced, paragraph = [], False, []

    def end_paragraph():
        if paragraph:
            out.extend((paragraph[0][0], " ".join(span.split()))
                       for span in re.findall(r"`([^`]+)`", " ".join(t for _, t in paragraph)))
            paragraph.clear()

    for n, line in enumerate(path.read_text().splitlines(), 1):
        if line.lstrip().startswith("```"):
            end_paragraph()
            fenced = not fenced
        elif fenced or (line.startswith("    ") and not paragraph):
            text = line.strip()
            # A synopsis line continued ("    [--variant ...]") belongs to the command above it.
            if text[:1] in "[-" and out and out[-1][0] == n - 1 and out[-1][1].split()[:1] != []:
                text = " ".join(out[-1][1].split()[:2]) + " " + text
            out.append((n, text))
        elif not line.strip():
            end_paragraph()
        else:
            paragraph.append((n, line))
    end_paragraph()
    return out


def mentions():
    """(file:line, subcommand or None, flag) for each flag the docs name. A flag after
    `nurbsub SUB` (also build/.../nurbsub) or after a span starting with `SUB` belongs to SUB;
    a span that starts with a flag names a flag of some subcommand; other programs' command
    lines are skipped."""
    found = []
    for path in DOCS:
        for n, text in snippets(path):
            where = f"{path.relative_to(ROOT)}:{n}"
            for command in re.split(r"\s*(?:\||&&|;|>)\s*", text):
                words = command.split()
                if not words:
                    continue
                head = words[0].rsplit("/", 1)[-1]
                if head == "nurbsub":
                    sub = words[1] if len(words) > 1 and words[1] in SUBCOMMANDS else None
                    rest = " ".join(words[2 if sub else 1:])
                elif head in SUBCOMMANDS:
                    sub, rest = head, " ".join(words[1:])
                elif head.startswith("--"):
                    sub, rest = "any", command
                else:
                    continue  # another program's command line, or not a command
                found.extend((where, sub, f) for f in FLAG.findall(rest))
    return found


def test_every_flag_the_docs_name_exists(flags):
    everywhere = set().union(*flags.values())
    wrong = []
    for where, sub, flag in mentions():
        if sub == "any":
            ok = flag in everywhere or flag in OTHER_FLAGS
        else:
            # Global flags (--huge-pages, --version) may follow the subcommand too.
            ok = flag in flags[None] or (sub is not None and flag in flags[sub])
        if not ok:
            wrong.append(f"{where}: {flag}" + (f" is not a flag of `nurbsub {sub}`" if sub not in (None, "any")
                                                 else " is not a flag of nurbsub"))
    assert not wrong, "\n".join(wrong)


def test_the_docs_name_flags_at_all():
    # The parser above must see the flags the docs are known to name, or the test proves nothing.
    seen = {(sub, flag) for _, sub, flag in mentions()}
    assert ("subdivide", "--levels") in seen and ("any", "--isolines N".split()[0]) in seen
    assert ("analyze", "--characteristic-map") in seen and ("tune", "--max-degree") in seen


def reference_sections():
    """docs/cli.md: {subcommand or None (global options): flags in the first column of its tables}."""
    path = ROOT / "docs" / "cli.md"
    assert path.exists(), "docs/cli.md, the CLI reference, is missing"
    sections, current = {}, "preamble"
    for line in path.read_text().splitlines():
        m = re.match(r"^## (?:`nurbsub (\w+)`|(Global options))", line)
        if m:
            current = m.group(1)  # None for the global options
            sections[current] = set()
        elif line.startswith("|") and current != "preamble":
            first = line.split("|")[1]
            sections[current].update(FLAG.findall(" ".join(re.findall(r"`([^`]+)`", first))))
    return sections


def test_every_flag_of_every_subcommand_is_in_the_cli_reference(flags):
    sections = reference_sections()
    problems = []
    for sub in [None, *SUBCOMMANDS]:
        name = f"`nurbsub {sub}`" if sub else "Global options"
        if sub not in sections:
            problems.append(f"docs/cli.md has no section '## {name}'")
            continue
        for flag in sorted(flags[sub] - sections[sub] - {"-h", "--help"}):
            problems.append(f"docs/cli.md, {name}: {flag} (in --help) is not documented")
        for flag in sorted(sections[sub] - flags[sub]):
            problems.append(f"docs/cli.md, {name}: {flag} is documented but not in --help")
    assert not problems, "\n".join(problems)


def test_what_is_on_request_names_its_flag():
    # "ASCII on request" without a flag to request it was a gap (issue 26).
    wrong = [f"{path.relative_to(ROOT)}:{n}: {line.strip()}"
             for path in DOCS for n, line in enumerate(path.read_text().splitlines(), 1)
             if re.search(r"\bon request\b", line) and not FLAG.search(" ".join(re.findall(r"`([^`]+)`", line)))]
    assert not wrong, "\n".join(wrong)
