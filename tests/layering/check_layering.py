"""Checks the layering of the whole tree against the table in docs/architecture.md.

Usage: check_layering.py ROOT CMAKE_LAYERS_FILE, or check_layering.py --self-test.

The table (the rows between "<!-- layers" and "<!-- end of layers -->") names every layer and the
layers it may use; a layer may use those and, through them, everything they may use. The library
layers are the folders of src/; the other rows are the folders apps/, python/, bench/ and tests/.
CMAKE_LAYERS_FILE has one line per library layer, "name:dep,dep,...", the links as
src/CMakeLists.txt records them. Rules:
- every link of a library layer (CMAKE_LAYERS_FILE) and every nurbsub_X named in a
  target_link_libraries() of apps/, python/, bench/ or tests/ is allowed by the table;
- an include of "nurbsub/L/x.hpp" or <nurbsub/L/x.hpp> is allowed where L is the including layer
  or one it may use, and the header exists as src/L/include/nurbsub/L/x.hpp (or x.hpp.in);
- an internal header of layer L, included as "L/x.hpp" or <L/x.hpp>, only from a folder whose
  CMakeLists.txt links nurbsub_test_support, in a row whose table entry may use test-support;
- any other quoted include names a file beside the including file (or a relative path to one),
  and in src/ never another layer's folder; outside src/ it may also name a file of the same
  folder tree (a test helper target's header); public headers include no internal header;
- no CMakeLists.txt adds src/ to an include path, except the line defining nurbsub_test_support.
Exits 1 and lists every violation.
"""
import pathlib
import re
import sys

SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".ipp")
TOP_ROWS = {"apps": ["apps"], "python": ["python"], "bench": ["bench"], "tests": ["tests"]}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
LINKS = re.compile(r"target_link_libraries\s*\(([^)]*)\)", re.S)
RAW_SRC = re.compile(r"(PROJECT_SOURCE_DIR|CMAKE_SOURCE_DIR|CMAKE_CURRENT_SOURCE_DIR}/\.\.)\}?/src\b")
SUPPORT = "test-support"


def read_table(root):
    text = (root / "docs" / "architecture.md").read_text()
    start, end = text.find("<!-- layers"), text.find("<!-- end of layers -->")
    if start < 0 or end < 0:
        raise SystemExit("docs/architecture.md: no layer table between '<!-- layers' and "
                         "'<!-- end of layers -->'")
    uses = {}
    for line in text[start:end].split("\n"):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 2 or not line.lstrip().startswith("|") or cells[0] in ("layer", "---"):
            continue
        uses[cells[0]] = [u.strip() for u in cells[1].split(",") if u.strip()]
    return uses


def closure(uses, row):
    seen, todo = set(), list(uses.get(row, []))
    while todo:
        r = todo.pop()
        if r not in seen:
            seen.add(r)
            todo.extend(uses.get(r, []))
    return seen


def nearest_cmakelists(f, top):
    d = f.parent
    while True:
        if (d / "CMakeLists.txt").is_file():
            return d / "CMakeLists.txt"
        if d == top or d == d.parent:
            return None
        d = d.parent


def check(root, cmake_layers):
    problems = []
    uses = read_table(root)
    src = root / "src"
    library = sorted(p.name for p in src.iterdir() if p.is_dir())
    for name in library:
        if name not in uses:
            problems.append(f"src/{name}: a layer folder without a row in docs/architecture.md")
    for name, deps in cmake_layers.items():
        allowed = closure(uses, name)
        for d in deps:
            if d not in allowed:
                problems.append(f"src/{name}: CMake links nurbsub_{d}, which the table does not let "
                                f"'{name}' use")

    rows = [(name, [src / name], True) for name in library]
    rows += [(row, [root / d for d in dirs], False) for row, dirs in TOP_ROWS.items()
             if any((root / d).is_dir() for d in dirs)]
    checked = 0
    for row, dirs, in_src in rows:
        allowed = closure(uses, row) | {row}
        for top in dirs:
            for cm in sorted(top.rglob("CMakeLists.txt")):
                text = cm.read_text()
                for n, line in enumerate(text.split("\n"), 1):
                    if "include_directories" in line and RAW_SRC.search(line) and \
                            "nurbsub_test_support" not in line:
                        problems.append(f"{cm.relative_to(root)}:{n}: adds src/ to an include path; "
                                        "internal headers are reached only through nurbsub_test_support")
                for m in LINKS.finditer(text):
                    for dep in re.findall(r"\bnurbsub_(\w+)", m.group(1)):
                        if dep in library and dep not in allowed:
                            problems.append(f"{cm.relative_to(root)}: links nurbsub_{dep}, which the "
                                            f"table does not let '{row}' use")
                        if dep == "test_support" and SUPPORT not in allowed:
                            problems.append(f"{cm.relative_to(root)}: links nurbsub_test_support, "
                                            f"which the table does not let '{row}' use")
            for f in sorted(top.rglob("*")):
                if f.suffix not in SOURCE_SUFFIXES or "build" in f.relative_to(root).parts[:1]:
                    continue
                public = in_src and (top / "include") in f.parents
                for m in INCLUDE.finditer(f.read_text(errors="replace")):
                    checked += 1
                    n = f.read_text(errors="replace")[:m.start()].count("\n") + 1
                    bracket, name = m.group(1), m.group(2)
                    where = f"{f.relative_to(root)}:{n}"
                    parts = name.split("/")
                    if parts[0] == "nurbsub" and len(parts) == 3 and parts[1] in library:
                        target = parts[1]
                        if target not in allowed:
                            problems.append(f"{where}: includes {name}, but '{row}' may not use "
                                            f"'{target}' (it may use: "
                                            f"{', '.join(sorted(closure(uses, row))) or 'none'})")
                        elif not ((src / target / "include" / name).is_file() or
                                  (src / target / "include" / (name + ".in")).is_file()):
                            problems.append(f"{where}: {name} is not a public header of '{target}'")
                        continue
                    if len(parts) == 2 and parts[0] in library and (src / name).is_file():
                        cm = nearest_cmakelists(f, top)
                        linked = cm is not None and "nurbsub_test_support" in cm.read_text()
                        if in_src and parts[0] != row:
                            problems.append(f"{where}: includes {name}, an internal header of "
                                            f"'{parts[0]}'")
                        elif not in_src and not (SUPPORT in allowed and linked):
                            problems.append(f"{where}: includes the internal header {name}; only "
                                            "targets linking nurbsub_test_support may")
                        elif in_src and public:
                            problems.append(f"{where}: the public header includes the internal "
                                            f"header {name}")
                        continue
                    if bracket == "<":
                        continue  # a system or third-party header
                    if public:
                        problems.append(f"{where}: the public header includes the internal header {name}")
                    elif not (f.parent / name).is_file() and \
                            (in_src or not any(True for _ in top.rglob(name))):
                        problems.append(f"{where}: {name} is neither a public header "
                                        "(nurbsub/LAYER/NAME) nor a file beside the including one")
                    elif in_src and (f.parent / name).resolve().parent != f.parent.resolve() and \
                            src / row not in (f.parent / name).resolve().parents:
                        problems.append(f"{where}: {name} reaches outside layer '{row}'")
    return problems, checked, len(rows)


def read_cmake_layers(path):
    deps = {}
    for line in pathlib.Path(path).read_text().split("\n"):
        if line.strip():
            name, _, rest = line.partition(":")
            deps[name] = [d for d in rest.split(",") if d]
    return deps


def main(argv):
    root = pathlib.Path(argv[0])
    problems, checked, rows = check(root, read_cmake_layers(argv[1]))
    for p in problems:
        print(p)
    print(f"{checked} includes in {rows} layers and folders checked: {len(problems)} violation(s)")
    return 1 if problems else 0


TABLE = """# Architecture
<!-- layers -->
| layer | may use | what |
| --- | --- | --- |
| low | | |
| high | low | |
| apps | high | |
| tests | high, test-support | |
<!-- end of layers -->
"""


def self_test():
    """A clean small tree passes; each kind of violation, planted alone, is reported alone."""
    import tempfile

    def tree(root):
        files = {
            "docs/architecture.md": TABLE,
            "src/low/include/nurbsub/low/a.hpp": "#pragma once\n",
            "src/low/inner.hpp": "#pragma once\n",
            "src/low/a.cpp": '#include "nurbsub/low/a.hpp"\n#include "inner.hpp"\n#include <vector>\n',
            "src/high/include/nurbsub/high/b.hpp": '#include <nurbsub/low/a.hpp>\n',
            "src/high/b.cpp": '#include "nurbsub/high/b.hpp"\n',
            "apps/main.cpp": '#include "nurbsub/high/b.hpp"\n',
            "apps/CMakeLists.txt": "target_link_libraries(app PRIVATE nurbsub_high)\n",
            "tests/CMakeLists.txt": "target_include_directories(nurbsub_test_support INTERFACE "
                                    "${PROJECT_SOURCE_DIR}/src)\nadd_test(NAME x COMMAND c "
                                    "${PROJECT_SOURCE_DIR}/src)\n",
            "tests/t/CMakeLists.txt": "target_link_libraries(t PRIVATE nurbsub_high nurbsub_test_support)\n",
            "tests/t/t.cpp": '#include "low/inner.hpp"\n#include "../u/u.hpp"\n',
            "tests/u/u.hpp": "#pragma once\n",
        }
        for path, text in files.items():
            (root / path).parent.mkdir(parents=True, exist_ok=True)
            (root / path).write_text(text)
        return {"low": [], "high": ["low"]}

    plants = {
        "an upward quoted include": ("src/low/a.cpp", '#include "nurbsub/high/b.hpp"\n', None,
                                     "may not use 'high'"),
        "an upward angle-bracket include": ("src/low/a.cpp", "#include <nurbsub/high/b.hpp>\n", None,
                                            "may not use 'high'"),
        "a CMake link against the table": (None, None, {"low": ["high"], "high": ["low"]},
                                           "CMake links nurbsub_high"),
        "another layer's internal header in src": ("src/high/b.cpp", '#include "low/inner.hpp"\n', None,
                                                   "an internal header of 'low'"),
        "a public header including an internal one": ("src/high/include/nurbsub/high/b.hpp",
                                                      '#include "inner.hpp"\n', None,
                                                      "includes the internal header"),
        "an internal header in apps": ("apps/main.cpp", '#include "low/inner.hpp"\n', None,
                                       "only targets linking nurbsub_test_support"),
        "an internal header in a test without test support": (
            "tests/t/CMakeLists.txt", "target_link_libraries(t PRIVATE nurbsub_high)\n", None,
            "only targets linking nurbsub_test_support"),
        "src/ on an include path": ("apps/CMakeLists.txt",
                                    "target_include_directories(app PRIVATE ${PROJECT_SOURCE_DIR}/src)\n",
                                    None, "adds src/ to an include path"),
        "a link the table does not allow": ("apps/CMakeLists.txt",
                                            "target_link_libraries(app PRIVATE nurbsub_test_support)\n",
                                            None, "links nurbsub_test_support"),
        "a missing public header": ("apps/main.cpp", '#include "nurbsub/high/nothing.hpp"\n', None,
                                    "not a public header"),
    }
    ok = True
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d) / "clean"
        layers = tree(root)
        problems, _, _ = check(root, layers)
        print("clean tree:", problems or "no violation")
        ok = ok and not problems
        for i, (what, (path, text, cmake, expected)) in enumerate(plants.items()):
            root = pathlib.Path(d) / f"plant{i}"
            layers = tree(root)
            if path:
                (root / path).write_text(text)
            problems, _, _ = check(root, cmake or layers)
            found = len(problems) == 1 and expected in problems[0]
            print(f"{what}: {'reported' if found else 'NOT REPORTED AS EXPECTED'}: {problems}")
            ok = ok and found
    print("self-test", "passed" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(self_test() if sys.argv[1:] == ["--self-test"] else main(sys.argv[1:]))
