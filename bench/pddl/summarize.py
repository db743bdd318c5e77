#!/usr/bin/env python3
"""Summarize a run.py TSV against the classical-planning peer anchors.

  python3 bench/pddl/summarize.py bench/out/pddl.tsv [--peers FILE] [--md-out FILE]

Writes Markdown to stdout (and to --md-out if given):

  * per-domain table: coverage and median wall (solved problems only) for
    ctask and pyperplan (both measured side by side by run.py) and for
    fd-lazy-ff and pyperplan-gbf-hff from the peers table, plus median plan
    lengths of ctask vs fd-lazy-ff over problems both solved;
  * target checks, each PASS/FAIL:
    (a) every problem fd-lazy-ff solves (peers table) is solved by ctask
        with a valid plan (valid == 1); failures listed;
    (b) ctask vs fd-lazy-ff wall time on the shared set: median ctask wall,
        median FD wall, median per-problem ratio ctask/FD (target <= 0.5;
        a problem ctask did not solve counts as ratio +inf);
    (c) speedup vs pyperplan measured side by side: median and geometric
        mean of pyperplan_wall / ctask_wall over shared problems both solved
        (target >= 20 for both);
    (d) generated large instances: each solved by ctask within the limit
        with a valid plan; wall times and plan lengths listed.

Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import statistics
import sys
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DEFAULT_TSV = REPO / "bench" / "out" / "pddl.tsv"
# ../shared beside the checkout, wherever the checkout is.
DEFAULT_PEERS = Path(__file__).resolve().parents[3] / "shared" / "benchmarks" / "peers" / "classical.tsv"
FD = "fd-lazy-ff"
PEER_PYPERPLAN = "pyperplan-gbf-hff"
INF = math.inf


def load(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f, delimiter="\t"))


def fnum(s: str | None) -> float | None:
    if s is None or s == "" or s == "NA":
        return None
    try:
        return float(s)
    except ValueError:
        return None


def solved(row: dict | None) -> bool:
    return row is not None and row.get("solved") == "1"


def med(xs: list[float]) -> float | None:
    return statistics.median(xs) if xs else None


def gmean(xs: list[float]) -> float | None:
    if not xs or any(x <= 0 for x in xs):
        return None
    return math.exp(sum(math.log(x) for x in xs) / len(xs))


def f2(x: float | None, nd: int = 2) -> str:
    if x is None:
        return "-"
    if x == INF:
        return "inf"
    return f"{x:.{nd}f}"


def f_len(x: float | None) -> str:
    if x is None:
        return "-"
    return f"{x:g}"


def table(header: list[str], rows: list[list[str]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |",
           "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def summarize(ours: list[dict], peers: list[dict], meta: dict | None,
              ratio_target: float, speedup_target: float) -> tuple[str, bool]:
    # index: (domain, problem) -> planner -> row
    mine: dict[tuple[str, str], dict[str, dict]] = defaultdict(dict)
    order: list[tuple[str, str]] = []
    for r in ours:
        k = (r["domain"], r["problem"])
        if k not in mine:
            order.append(k)
        mine[k][r["planner"]] = r
    peer: dict[tuple[str, str], dict[str, dict]] = defaultdict(dict)
    for r in peers:
        peer[(r["domain"], r["problem"])][r["planner"]] = r
    peer_domains = {d for d, _ in peer}
    shared_keys = [k for k in order if k in peer]
    gen_keys = [k for k in order if k[0] not in peer_domains]
    domains = []
    for d, _ in order:
        if d not in domains:
            domains.append(d)
    planners_run = {p for k in order for p in mine[k]}

    lines: list[str] = ["# PDDL benchmark summary", ""]
    if meta:
        lines.append(
            f"Run {meta.get('date', '?')} on {meta.get('host', '?')} "
            f"({meta.get('cpus', '?')} CPUs, load at start "
            f"{', '.join(f'{x:.2f}' for x in meta.get('loadavg_start', []))}); "
            f"limit {meta.get('limit_s', '?')} s; ctask `{meta.get('ctask_version', meta.get('ctask', '?'))}` "
            f"args `{' '.join(meta.get('ctask_args', []))}`; pyperplan "
            f"{meta.get('pyperplan_version', '?')} `{meta.get('pyperplan_config', '')}`; "
            f"commit {str(meta.get('git_commit', '?'))[:12]}.")
        if meta.get("rss_floor_kb"):
            lines.append(
                f"peak_rss_kb values include a floor of ~{meta['rss_floor_kb']} KiB "
                "inherited from the harness at fork (ru_maxrss of /bin/true).")
        lines.append("")
    lines.append("Coverage is solved/total; medians are over solved problems only "
                 "(wall seconds). FD and peer-pyperplan columns come from the "
                 "peers table (measured earlier, same limit); ctask and pyperplan "
                 "columns were measured side by side in this run.")
    lines.append("")

    # ------------------------------------------------------ per-domain table
    hdr = ["domain", "n", "ctask cov", "ctask med wall", "ctask valid",
           "pyperplan cov", "pyperplan med wall",
           f"{FD} cov", f"{FD} med wall", "peer pyperplan cov / med wall",
           "med len ctask / FD (both solved)"]
    rows = []
    tot = defaultdict(int)
    for d in domains:
        keys = [k for k in order if k[0] == d]
        n = len(keys)

        def cov_med(pl: str, src: dict) -> tuple[int, int, float | None]:
            have = [k for k in keys if pl in src.get(k, {})]
            sol = [src[k][pl] for k in have if solved(src[k][pl])]
            walls = [fnum(r["wall_s"]) for r in sol]
            return len(sol), len(have), med([w for w in walls if w is not None])

        c_s, c_n, c_m = cov_med("ctask", mine)
        p_s, p_n, p_m = cov_med("pyperplan", mine)
        f_s, f_n, f_m = cov_med(FD, peer)
        q_s, q_n, q_m = cov_med(PEER_PYPERPLAN, peer)
        c_valid = sum(1 for k in keys if solved(mine[k].get("ctask"))
                      and mine[k]["ctask"].get("valid") == "1")
        lens_c, lens_f = [], []
        for k in keys:
            c, f = mine[k].get("ctask"), peer.get(k, {}).get(FD)
            if solved(c) and solved(f) and fnum(c["plan_len"]) is not None \
                    and fnum(f["plan_len"]) is not None:
                lens_c.append(fnum(c["plan_len"]))
                lens_f.append(fnum(f["plan_len"]))
        for name, v in (("n", n), ("c_s", c_s), ("c_n", c_n), ("p_s", p_s),
                        ("p_n", p_n), ("f_s", f_s), ("f_n", f_n), ("q_s", q_s),
                        ("q_n", q_n), ("c_valid", c_valid)):
            tot[name] += v
        rows.append([
            d, str(n),
            f"{c_s}/{c_n}" if c_n else "-", f2(c_m),
            f"{c_valid}/{c_s}" if c_n else "-",
            f"{p_s}/{p_n}" if p_n else "-", f2(p_m),
            f"{f_s}/{f_n}" if f_n else "-", f2(f_m),
            f"{q_s}/{q_n} / {f2(q_m)}" if q_n else "-",
            f"{f_len(med(lens_c))} / {f_len(med(lens_f))}" if lens_c else "-",
        ])
    rows.append(["total", str(tot["n"]),
                 f"{tot['c_s']}/{tot['c_n']}" if tot["c_n"] else "-", "",
                 f"{tot['c_valid']}/{tot['c_s']}" if tot["c_n"] else "-",
                 f"{tot['p_s']}/{tot['p_n']}" if tot["p_n"] else "-", "",
                 f"{tot['f_s']}/{tot['f_n']}" if tot["f_n"] else "-", "",
                 f"{tot['q_s']}/{tot['q_n']}" if tot["q_n"] else "-", ""])
    lines += table(hdr, rows)
    lines.append("")

    # ---------------------------------------------------------------- targets
    verdicts: list[tuple[str, str]] = []
    lines += ["## Target checks", ""]

    # (a) coverage of FD-solved problems, with valid plans
    lines.append("### (a) ctask solves every problem fd-lazy-ff solves, with a valid plan")
    lines.append("")
    # peers-file order (domain, then the SOURCE.txt problem order)
    fd_solved = [k for k in peer if solved(peer[k].get(FD))]
    fails = []
    for k in fd_solved:
        c = mine.get(k, {}).get("ctask")
        if c is None:
            fails.append((k, "not run"))
        elif not solved(c):
            fails.append((k, f"not solved (wall {c['wall_s']} s)"))
        elif c.get("valid") == "0":
            fails.append((k, "plan INVALID"))
        elif c.get("valid") != "1":
            fails.append((k, "plan not validated"))
    if "ctask" not in planners_run:
        va = "SKIP"
        lines.append("ctask was not run.")
    else:
        va = "PASS" if not fails else "FAIL"
        lines.append(f"{len(fd_solved) - len(fails)}/{len(fd_solved)} fd-lazy-ff-solved "
                     "problems solved by ctask with a valid plan.")
        not_run = [k for k, why in fails if why == "not run"]
        listed = [(k, why) for k, why in fails if why != "not run"]
        if listed:
            lines.append("")
            lines += table(["domain", "problem", "reason"],
                           [[d, p, why] for (d, p), why in listed])
        if not_run:
            per_dom: dict[str, int] = defaultdict(int)
            for d, _ in not_run:
                per_dom[d] += 1
            lines.append("")
            lines.append(f"Not run by ctask in this TSV ({len(not_run)}): "
                         + ", ".join(f"{d} x{n}" for d, n in per_dom.items()) + ".")
    lines += ["", f"**(a) {va}**", ""]
    verdicts.append(("(a) coverage of fd-lazy-ff-solved problems, valid plans", va))

    # (b) wall time vs FD
    lines.append(f"### (b) ctask wall vs fd-lazy-ff wall (shared set; target median ratio <= {ratio_target:g})")
    lines.append("")
    walls_c, walls_f, ratios = [], [], []
    for k in fd_solved:
        c = mine.get(k, {}).get("ctask")
        f = peer[k][FD]
        fw = fnum(f["wall_s"])
        if c is None or fw is None:
            continue
        cw = fnum(c["wall_s"]) if solved(c) else INF
        walls_c.append(cw)
        walls_f.append(fw)
        ratios.append(cw / fw if cw != INF else INF)
    if not ratios:
        vb = "SKIP"
        lines.append("No shared problems with both a ctask row and an fd-lazy-ff solution.")
    else:
        mr = med(ratios)
        vb = "PASS" if mr is not None and mr <= ratio_target else "FAIL"
        fin = [r for r in ratios if r != INF]
        lines.append(f"Over {len(ratios)} problems (unsolved by ctask count as inf): "
                     f"median ctask wall {f2(med(walls_c), 3)} s, median FD wall "
                     f"{f2(med(walls_f), 3)} s, **median ratio ctask/FD {f2(mr, 3)}**; "
                     f"geometric mean over {len(fin)} solved {f2(gmean(fin), 3)}; "
                     f"max {f2(max(fin) if fin else None, 3)}.")
    lines += ["", f"**(b) {vb}**", ""]
    verdicts.append((f"(b) median ctask/FD wall ratio <= {ratio_target:g}", vb))

    # (c) speedup vs pyperplan (side by side)
    lines.append(f"### (c) speedup vs pyperplan, measured side by side (target >= {speedup_target:g})")
    lines.append("")

    def speedups(keys):
        sp, only_c, only_p = [], 0, 0
        for k in keys:
            c, p = mine[k].get("ctask"), mine[k].get("pyperplan")
            if c is None or p is None:
                continue
            if solved(c) and solved(p):
                cw, pw = fnum(c["wall_s"]), fnum(p["wall_s"])
                if cw and pw:
                    sp.append(pw / cw)
            elif solved(c):
                only_c += 1
            elif solved(p):
                only_p += 1
        return sp, only_c, only_p

    sp, only_c, only_p = speedups(shared_keys)
    if not sp:
        vc = "SKIP"
        lines.append("No shared problems solved by both ctask and pyperplan in this run.")
    else:
        m, g = med(sp), gmean(sp)
        vc = "PASS" if m >= speedup_target and g >= speedup_target else "FAIL"
        lines.append(f"Shared set, {len(sp)} problems both solved: **median "
                     f"pyperplan/ctask {f2(m, 1)}x, geometric mean {f2(g, 1)}x** "
                     f"(min {f2(min(sp), 1)}x, max {f2(max(sp), 1)}x). "
                     f"Solved by ctask only: {only_c}; by pyperplan only: {only_p}.")
        # Calibration: this run's pyperplan against the peer pyperplan rows
        # (same configuration, measured earlier). A ratio > 1 means pyperplan
        # ran slower here (interpreter build, machine noise), which inflates
        # the side-by-side speedup; the peer-anchored speedup divides it out.
        cal, sp_peer = [], []
        for k in shared_keys:
            c, p = mine[k].get("ctask"), mine[k].get("pyperplan")
            q = peer.get(k, {}).get(PEER_PYPERPLAN)
            if solved(p) and solved(q) and fnum(q["wall_s"]):
                cal.append(fnum(p["wall_s"]) / fnum(q["wall_s"]))
            if solved(c) and solved(q) and fnum(c["wall_s"]) and fnum(q["wall_s"]):
                sp_peer.append(fnum(q["wall_s"]) / fnum(c["wall_s"]))
        if cal:
            lines.append(f"Calibration: this run's pyperplan wall / peer "
                         f"{PEER_PYPERPLAN} wall, median {f2(med(cal), 2)} over "
                         f"{len(cal)} problems. Speedup against the peer "
                         f"pyperplan times instead ({len(sp_peer)} problems): "
                         f"median {f2(med(sp_peer), 1)}x, geometric mean "
                         f"{f2(gmean(sp_peer), 1)}x (informational).")
        sp_all, oc_all, _ = speedups(order)
        if len(sp_all) != len(sp):
            lines.append(f"Including generated instances ({len(sp_all)} both solved): "
                         f"median {f2(med(sp_all), 1)}x, geometric mean "
                         f"{f2(gmean(sp_all), 1)}x; ctask only: {oc_all}.")
    lines += ["", f"**(c) {vc}**", ""]
    verdicts.append((f"(c) speedup vs pyperplan >= {speedup_target:g} (median and geomean)", vc))

    # (d) generated instances
    lines.append("### (d) generated large instances")
    lines.append("")
    if not gen_keys:
        vd = "SKIP"
        lines.append("No generated instances in this run (use run.py --include-generated).")
    else:
        grow = []
        ok = True
        for k in gen_keys:
            c, p = mine[k].get("ctask"), mine[k].get("pyperplan")
            if c is None or not solved(c) or c.get("valid") != "1":
                ok = False

            def cell(r):
                if r is None:
                    return "-", "-", "-"
                if not solved(r):
                    return "no", f2(fnum(r["wall_s"])), "-"
                return ("yes" + ("" if r.get("valid") == "1" else
                                 " (INVALID)" if r.get("valid") == "0" else " (unvalidated)"),
                        f2(fnum(r["wall_s"])), r["plan_len"] or "-")
            cs, cw, cl = cell(c)
            ps, pw, pl = cell(p)
            grow.append([k[0], k[1], cs, cw, cl,
                         (c or {}).get("expanded") or "-",
                         (c or {}).get("peak_rss_kb") or "-", ps, pw, pl])
        vd = "PASS" if ok and "ctask" in planners_run else (
            "SKIP" if "ctask" not in planners_run else "FAIL")
        lines += table(["domain", "problem", "ctask solved", "ctask wall", "ctask len",
                        "ctask expanded", "ctask peak KiB", "pyperplan solved",
                        "pyperplan wall", "pyperplan len"], grow)
    lines += ["", f"**(d) {vd}**", ""]
    verdicts.append(("(d) generated large instances solved with valid plans", vd))

    lines += ["## Verdicts", ""]
    lines += table(["target", "result"], [[t, v] for t, v in verdicts])
    lines.append("")
    all_pass = all(v == "PASS" for _, v in verdicts)
    return "\n".join(lines), all_pass


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tsv", nargs="?", type=Path, default=DEFAULT_TSV,
                    help=f"run.py output (default {DEFAULT_TSV})")
    ap.add_argument("--peers", type=Path, default=DEFAULT_PEERS,
                    help=f"peer anchors TSV (default {DEFAULT_PEERS})")
    ap.add_argument("--md-out", type=Path, default=None,
                    help="also write the Markdown to this file")
    ap.add_argument("--ratio-target", type=float, default=0.5,
                    help="target (b): max median ctask/FD wall ratio (default 0.5)")
    ap.add_argument("--speedup-target", type=float, default=20.0,
                    help="target (c): min speedup vs pyperplan (default 20)")
    ap.add_argument("--strict", action="store_true",
                    help="exit 1 unless every target is PASS")
    args = ap.parse_args(argv)
    ours = load(args.tsv)
    peers = load(args.peers)
    meta = None
    meta_path = args.tsv.with_name(args.tsv.name + ".meta.json")
    if meta_path.is_file():
        try:
            meta = json.loads(meta_path.read_text())
        except ValueError:
            meta = None
    md, all_pass = summarize(ours, peers, meta, args.ratio_target,
                             args.speedup_target)
    sys.stdout.write(md)
    if args.md_out:
        args.md_out.parent.mkdir(parents=True, exist_ok=True)
        args.md_out.write_text(md)
    return 0 if (all_pass or not args.strict) else 1


if __name__ == "__main__":
    sys.exit(main())
