#!/usr/bin/env python3
"""lambda, mu0 and mu2 against valence for degrees 3, 5, 7 (docs/analysis.md), from the built CLI:

    python3 docs/figures/plot-spectrum.py [--exe build/ci/apps/nurbsub/nurbsub] [--out docs/figures/spectrum.png]

For each degree d in 3, 5, 7 and valence n in 3..30 it runs
`nurbsub analyze --degree d --valence n --ev-rule RULE --json` with the unmodified rule (left) and
the bounded-curvature table (right), and plots lambda^2 (solid), mu0 (dashed) and mu2 (dotted)
per degree; lambda itself in the top row. Bounded curvature is lambda^2 = mu0 = mu2: the three
curves coincide on the right.
"""
import argparse
import json
import pathlib
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def analyze(exe, d, n, rule):
    cmd = [str(exe), "analyze", "--degree", str(d), "--valence", str(n), "--ev-rule", rule, "--json"]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=ROOT / "build" / "ci" / "apps" / "nurbsub" / "nurbsub")
    ap.add_argument("--out", default=ROOT / "docs" / "figures" / "spectrum.png")
    ap.add_argument("--max-valence", type=int, default=30)
    a = ap.parse_args()
    valences = list(range(3, a.max_valence + 1))
    colours = {3: "tab:blue", 5: "tab:orange", 7: "tab:green"}
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    for col, rule in enumerate(["unmodified", "bounded-curvature"]):
        for d in (3, 5, 7):
            rows = [analyze(a.exe, d, n, rule) for n in valences]
            lam = [r["lambda"] for r in rows]
            axes[0][col].plot(valences, lam, color=colours[d], label=f"d = {d}")
            axes[1][col].plot(valences, [x * x for x in lam], color=colours[d], label=f"lambda^2, d = {d}")
            axes[1][col].plot(valences, [r["mu0"] for r in rows], "--", color=colours[d], label=f"mu0, d = {d}")
            axes[1][col].plot(valences, [r["mu2"] for r in rows], ":", color=colours[d], linewidth=2,
                              label=f"mu2, d = {d}")
        axes[0][col].set_title(f"{rule}: lambda")
        axes[1][col].set_title(f"{rule}: lambda^2, mu0 (dashed), mu2 (dotted)", fontsize=10)
        axes[1][col].set_xlabel("valence n")
        for ax in axes[:, col]:
            ax.grid(True, alpha=0.3)
        axes[0][col].legend(loc="lower right")
    axes[1][0].legend(loc="lower right", fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(a.out)


if __name__ == "__main__":
    main()
