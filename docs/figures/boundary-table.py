#!/usr/bin/env python3
"""The table of boundary vertices' leading eigenvalues in docs/analysis.md, from the built CLI:

    python3 docs/figures/boundary-table.py [--exe build/ci/apps/nurbsub/nurbsub] [--max-faces 6]

For each degree d in 3, 5, 7 and k = 1..max-faces faces it runs
`nurbsub analyze --degree d --boundary edge-only --faces k --json` (and edge-and-corner at k = 1)
and prints one Markdown row: lambda_interior (the interior block's leading eigenvalue), the
interior block's second, and the three leading eigenvalues of the matrix after 1, each marked c
(the boundary curve's block), i (the interior's) or ci (both).
"""
import argparse
import json
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]


def analyze(exe, d, k, rule):
    cmd = [str(exe), "analyze", "--degree", str(d), "--boundary", rule, "--faces", str(k), "--json"]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def real(z):
    return z[0] if isinstance(z, list) else z


def origin(out, x):
    near = lambda vs: any(abs(real(v) - x) < 1e-10 for v in vs)  # noqa: E731
    return ("c" if near(out["curve_eigenvalues"]) else "") + ("i" if near(out["interior_eigenvalues"]) else "")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=ROOT / "build" / "ci" / "apps" / "nurbsub" / "nurbsub")
    ap.add_argument("--max-faces", type=int, default=6)
    a = ap.parse_args()
    print("| d | k | rule | lambda_interior | interior 2nd | lambda_1 | lambda_2 | lambda_3 |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for d in (3, 5, 7):
        for k in range(1, a.max_faces + 1):
            for rule in ("edge-only", "edge-and-corner") if k == 1 else ("edge-only",):
                out = analyze(a.exe, d, k, rule)
                interior = sorted((real(v) for v in out["interior_eigenvalues"]), reverse=True)
                second = f"{interior[1]:.6f}" if len(interior) > 1 else "-"
                lead = [real(v) for v in out["eigenvalues"][1:4]]
                cells = " | ".join(f"{x:.6f} ({origin(out, x)})" for x in lead)
                print(f"| {d} | {k} | {rule} | {out['lambda_interior']:.6f} | {second} | {cells} |")


if __name__ == "__main__":
    main()
