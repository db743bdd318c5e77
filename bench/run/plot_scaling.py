#!/usr/bin/env python3
"""Plot a scaling TSV (bench/run/scaling.py) as a PNG: planning time against n.

Usage: plot_scaling.py [TSV] [--out PNG]
       (defaults: bench/out/run/scaling.tsv, docs/img/table_clearing_scaling.png)

Log-log axes: every run as a faint dot, the median planning time per n as a
line, p10-p90 as bars (nearest rank, unsolved runs counted as +inf and drawn
at the top of the axes with a marker), the least-squares fit t = a n^b over
the medians (as scaling.py computes it) dashed, and a slope-2 line (the
"no worse than quadratic" target) through the first median, dotted.

Needs matplotlib (`pip install matplotlib`).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402
from scaling import fit_power  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("tsv", type=Path, nargs="?", default=common.OUT_DIR / "scaling.tsv")
    ap.add_argument("--out", type=Path,
                    default=common.REPO / "docs" / "img" / "table_clearing_scaling.png")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    rows = common.read_tsv(args.tsv)
    ns = sorted({int(r["n"]) for r in rows})
    seeds = len({r["seed"] for r in rows})

    fig, ax = plt.subplots(figsize=(8.5, 5.2), dpi=120)
    med, lo, hi, fails = [], [], [], []
    all_t = [common.fnum(r["planning_s"]) for r in rows if r["solved"] == "1"]
    top = max(all_t) * 2.5
    for i, n in enumerate(ns):
        rs = [r for r in rows if int(r["n"]) == n]
        ts = [common.fnum(r["planning_s"]) if r["solved"] == "1" else math.inf for r in rs]
        med.append(common.median(ts))
        lo.append(common.percentile(ts, 10))
        hi.append(common.percentile(ts, 90))
        fails.append(sum(1 for t in ts if math.isinf(t)))
        # Every run, spread a little sideways so that equal times stay visible.
        k = len(ts)
        xs = [n * math.exp(0.06 * ((j / max(k - 1, 1)) - 0.5)) for j in range(k)]
        ax.scatter([x for x, t in zip(xs, ts) if math.isfinite(t)],
                   [t for t in ts if math.isfinite(t)], s=12, color="tab:blue",
                   alpha=0.45, linewidths=0, zorder=2, label="one run" if i == 0 else None)
        if any(math.isinf(t) for t in ts):
            ax.scatter([x for x, t in zip(xs, ts) if math.isinf(t)],
                       [top] * sum(1 for t in ts if math.isinf(t)), s=28, marker="x",
                       color="tab:red", linewidths=1.4, zorder=5,
                       label="unsolved run (drawn at the top)"
                       if "unsolved run (drawn at the top)" not in
                       ax.get_legend_handles_labels()[1] else None)
    # The median line joins the n whose median is a solved time; an n whose median is
    # unsolved gets a triangle at the top of the axes.
    ok = [j for j, m in enumerate(med) if math.isfinite(m)]
    ax.errorbar([ns[j] for j in ok], [med[j] for j in ok],
                yerr=[[med[j] - lo[j] for j in ok], [min(hi[j], top) - med[j] for j in ok]],
                fmt="o-", color="tab:blue", ecolor="tab:blue", elinewidth=1.2,
                capsize=4, lw=2, ms=6, zorder=4,
                label="median planning time, bars p10–p90")
    bad = [j for j, m in enumerate(med) if not math.isfinite(m)]
    if bad:
        ax.scatter([ns[j] for j in bad], [top] * len(bad), marker="^", s=60,
                   color="tab:red", zorder=5, label="median unsolved")
    if any(fails):
        ax.text(0.98, 0.03, "unsolved runs: " + ", ".join(
                    f"{f}/{len([r for r in rows if int(r['n']) == n])} at n = {n}"
                    for n, f in zip(ns, fails) if f),
                transform=ax.transAxes, ha="right", va="bottom", fontsize=8,
                color="tab:red", bbox=dict(fc="white", ec="0.8", alpha=0.9))
    finite = [(n, t) for n, t in zip(ns, med) if math.isfinite(t)]
    grid = [ns[0] * (ns[-1] / ns[0]) ** (j / 50) for j in range(51)]
    if len(finite) >= 2:
        a, b = fit_power(finite)
        ax.plot(grid, [a * g ** b for g in grid], "--", color="tab:orange", lw=1.5,
                label=f"least-squares fit of the medians: {a:.3g} s · $n^{{{b:.2f}}}$",
                zorder=3)
    n0, t0 = finite[0]
    ax.plot(grid, [t0 * (g / n0) ** 2 for g in grid], ":", color="0.35", lw=1.5,
            label="slope 2 (quadratic) through the first median", zorder=3)

    ax.set_xscale("log")
    ax.set_yscale("log")
    # Under each n, how many of its glasses stand in the plate's way (the generator's
    # share; the same for every seed).
    in_way = {}
    for r in rows:
        in_way.setdefault(int(r["n"]), r.get("path_glasses", ""))
    ax.set_xticks(ns)
    ax.set_xticklabels([str(n) for n in ns])
    ax.minorticks_off()
    yt = [v * 10.0 ** e for e in range(-3, 4) for v in (1, 3)]
    ax.set_yticks(yt)
    ax.set_yticklabels([f"{v:g}" for v in yt])
    ax.set_xlim(ns[0] / 1.25, ns[-1] * 1.25)
    lows = [t for t in all_t if t > 0]
    ax.set_ylim(min(lows) / 1.6, top * 1.3)
    xlabel = "glasses on the table (n)"
    if all(in_way.get(n) for n in ns):
        xlabel += ("; of them in the plate's way: "
                   + ", ".join(str(in_way[n]) for n in ns))
    ax.set_xlabel(xlabel)
    ax.set_ylabel("planning time per run (s, log scale)")
    ax.set_title(args.title or f"Table clearing: ctask run planning time vs. glasses "
                 f"({seeds} seeds per n, one core)", fontsize=11)
    ax.grid(True, which="major", color="0.88", lw=0.8)
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda j: (not labels[j].startswith("median planning"),
                                                      labels[j] == "one run"))
    ax.legend([handles[j] for j in order], [labels[j] for j in order], loc="upper left",
              fontsize=9, framealpha=0.95)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out)
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
