"""Checks that no source of a layer includes a header of a layer it does not link.

Usage: check_layering.py SRC_DIR LAYERS_FILE, where LAYERS_FILE has one line per layer,
"name:dep,dep,...", as src/CMakeLists.txt records the links. Rules:
- "nurbsub/L/x.hpp" is allowed in layer K when L is K or K links L (directly or transitively),
  and the header exists as src/L/include/nurbsub/L/x.hpp (or is configured from x.hpp.in there);
- any other quoted include must name an internal header beside the including file;
- public headers must not include internal ones (an installed header could not find them).
Exits 1 and lists every violation.
"""
import pathlib
import re
import sys


def main() -> int:
    src = pathlib.Path(sys.argv[1])
    deps = {}
    for line in pathlib.Path(sys.argv[2]).read_text().split("\n"):
        if line.strip():
            name, _, rest = line.partition(":")
            deps[name] = [d for d in rest.split(",") if d]

    def reach(layer, seen=None):
        seen = set() if seen is None else seen
        for d in deps.get(layer, []):
            if d not in seen:
                seen.add(d)
                reach(d, seen)
        return seen

    folders = {p.name for p in src.iterdir() if p.is_dir()}
    missing = folders - set(deps)
    problems = [f"src/{m}: a folder that is not a layer (no nurbsub_layer call)" for m in sorted(missing)]
    include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
    checked = 0
    for layer in sorted(deps):
        allowed = reach(layer) | {layer}
        for f in sorted((src / layer).rglob("*")):
            if f.suffix not in (".cpp", ".hpp", ".h", ".ipp"):
                continue
            public = (src / layer / "include") in f.parents
            for n, line in enumerate(f.read_text().split("\n"), 1):
                m = include.match(line)
                if not m:
                    continue
                checked += 1
                name = m.group(1)
                where = f"{f.relative_to(src.parent)}:{n}"
                parts = name.split("/")
                if parts[0] == "nurbsub" and len(parts) == 3:
                    target = parts[1]
                    if target not in allowed:
                        problems.append(f"{where}: includes {name}, but layer '{layer}' does not link "
                                        f"'{target}' (it links: {', '.join(sorted(reach(layer))) or 'none'})")
                    elif not ((src / target / "include" / name).is_file() or
                              (src / target / "include" / (name + ".in")).is_file()):
                        # (a header configured by CMake from a template beside the public ones)
                        problems.append(f"{where}: {name} is not a public header of '{target}'")
                elif "/" in name:
                    problems.append(f"{where}: includes {name}: neither a public header "
                                    "(nurbsub/LAYER/NAME) nor an internal one beside the file")
                elif public:
                    problems.append(f"{where}: the public header includes the internal header {name}")
                elif not (f.parent / name).is_file():
                    problems.append(f"{where}: {name} is not beside the including file")
    for p in problems:
        print(p)
    print(f"{checked} includes in {len(deps)} layers checked: {len(problems)} violation(s)")
    return 1 if problems else 0


def self_test() -> int:
    """The checker on a small tree with one upward include, one foreign internal include and a
    public header including an internal one: all three must be reported, a clean tree not."""
    import subprocess
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        def put(path, text):
            (root / path).parent.mkdir(parents=True, exist_ok=True)
            (root / path).write_text(text)
        put("src/low/include/nurbsub/low/a.hpp", '#pragma once\n')
        put("src/low/inner.hpp", '#pragma once\n')
        put("src/low/a.cpp", '#include "nurbsub/low/a.hpp"\n#include "inner.hpp"\n')
        put("src/high/include/nurbsub/high/b.hpp", '#include "nurbsub/low/a.hpp"\n')
        put("src/high/b.cpp", '#include "nurbsub/high/b.hpp"\n')
        put("layers.txt", "low:\nhigh:low,other\nother:\n")
        run = lambda: subprocess.run([sys.executable, __file__, str(root / "src"), str(root / "layers.txt")],
                                     capture_output=True, text=True)
        clean = run()
        put("src/low/a.cpp", '#include "nurbsub/high/b.hpp"\n#include "low/inner.hpp"\n')
        put("src/high/include/nurbsub/high/b.hpp", '#include "inner.hpp"\n')
        bad = run()
    expected = ["does not link 'high'", "neither a public header", "includes the internal header"]
    ok = clean.returncode == 0 and bad.returncode == 1 and all(e in bad.stdout for e in expected)
    print("clean tree:", clean.stdout.strip())
    print("bad tree:", bad.stdout.strip())
    print("self-test", "passed" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(self_test() if sys.argv[1:] == ["--self-test"] else main())
