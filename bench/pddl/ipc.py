#!/usr/bin/env python3
"""Copy the later-half IPC problems that ctask is measured on into a folder.

The problems come from the Fast Downward benchmark collection
(https://github.com/aibasel/downward-benchmarks), an unofficial collection of
the IPC instances. They are not ctask's to check in, so this script copies
them out of a checkout (a work tree or a bare clone) into a folder outside
the repository, `/tmp/ctask-ipc` unless `--out` says otherwise.

The selection: one domain per IPC satisficing family from 2000 to 2014 that
the shared set (../shared/benchmarks/pddl) does not use, in the newest
satisficing formulation of the collection (so `elevators-sat11-strips`, not
`elevators-sat08-strips`), and from each the middle, three-quarter and last
problem in natural file order (1-based positions ceil(n/2), ceil(3n/4), n).

Layout written: `<out>/<domain>/<problem>.pddl` with the domain file beside
it, `domain.pddl` when the domain has one and `domain-<problem>.pddl` when
every problem has its own; `<out>/manifest.tsv` lists
`domain problem domain_file problem_file`, which `ipc_run.py` reads.

Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys
from pathlib import Path

from run import natural_key

# One domain per family, with the IPC that introduced the family. The shared
# set's families (blocks, depot, driverlog, gripper, logistics, miconic,
# rovers, satellite, zenotravel) are left out.
DOMAINS = [
    ("freecell", 2000),
    ("schedule", 2000),
    ("airport", 2004),
    ("optical-telegraphs", 2004),
    ("philosophers", 2004),
    ("pipesworld-notankage", 2004),
    ("pipesworld-tankage", 2004),
    ("psr-large", 2004),
    ("openstacks-sat14-strips", 2006),
    ("pathways", 2006),
    ("storage", 2006),
    ("tpp", 2006),
    ("trucks", 2006),
    ("elevators-sat11-strips", 2008),
    ("parcprinter-sat11-strips", 2008),
    ("pegsol-sat11-strips", 2008),
    ("scanalyzer-sat11-strips", 2008),
    ("sokoban-sat11-strips", 2008),
    ("transport-sat14-strips", 2008),
    ("woodworking-sat11-strips", 2008),
    ("barman-sat14-strips", 2011),
    ("floortile-sat14-strips", 2011),
    ("nomystery-sat11-strips", 2011),
    ("parking-sat14-strips", 2011),
    ("tidybot-sat11-strips", 2011),
    ("visitall-sat14-strips", 2011),
    ("cavediving-14-adl", 2014),
    ("childsnack-sat14-strips", 2014),
    ("citycar-sat14-adl", 2014),
    ("ged-sat14-strips", 2014),
    ("hiking-sat14-strips", 2014),
    ("maintenance-sat14-adl", 2014),
    ("tetris-sat14-strips", 2014),
    ("thoughtful-sat14-strips", 2014),
]


class Source:
    """Reads files from a work tree, or through git from a bare clone."""

    def __init__(self, root: Path):
        self.root = root
        self.bare = not (root / DOMAINS[0][0]).is_dir()

    def _git(self, *args: str) -> bytes:
        return subprocess.run(["git", "--git-dir", str(self.root), *args],
                              check=True, capture_output=True).stdout

    def listdir(self, d: str) -> list[str]:
        if not self.bare:
            return [p.name for p in (self.root / d).iterdir()]
        out = self._git("ls-tree", "--name-only", f"HEAD:{d}").decode()
        return [ln for ln in out.splitlines() if ln]

    def read(self, path: str) -> bytes:
        if not self.bare:
            return (self.root / path).read_bytes()
        return self._git("show", f"HEAD:{path}")


def later_half(problems: list[str]) -> list[str]:
    n = len(problems)
    picks = sorted({math.ceil(n / 2), math.ceil(3 * n / 4), n})
    return [problems[i - 1] for i in picks]


def select(src: Source, domain: str) -> list[tuple[str, str, str]]:
    """(problem name, domain file in source, problem file in source)."""
    files = src.listdir(domain)
    probs = sorted((f for f in files if f.endswith(".pddl") and "domain" not in f),
                   key=natural_key)
    rows = []
    for p in later_half(probs):
        stem = p[:-len(".pddl")]
        if "domain.pddl" in files:
            dfile = "domain.pddl"
        elif f"domain_{p}" in files:
            dfile = f"domain_{p}"
        elif f"{stem}-domain.pddl" in files:
            dfile = f"{stem}-domain.pddl"
        elif f"{stem.split('-')[0]}-domain.pddl" in files:
            dfile = f"{stem.split('-')[0]}-domain.pddl"
        else:
            raise SystemExit(f"ipc.py: no domain file for {domain}/{p}")
        rows.append((stem, f"{domain}/{dfile}", f"{domain}/{p}"))
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--src", type=Path, required=True,
                    help="a checkout of downward-benchmarks (work tree or bare)")
    ap.add_argument("--out", type=Path, default=Path("/tmp/ctask-ipc"),
                    help="where to copy the problems (default /tmp/ctask-ipc)")
    args = ap.parse_args(argv)
    src = Source(args.src)
    manifest = []
    for domain, _year in DOMAINS:
        ddir = args.out / domain
        ddir.mkdir(parents=True, exist_ok=True)
        rows = select(src, domain)
        shared_domain = all(r[1] == rows[0][1] for r in rows)
        for stem, dsrc, psrc in rows:
            dname = "domain.pddl" if shared_domain else f"domain-{stem}.pddl"
            (ddir / dname).write_bytes(src.read(dsrc))
            (ddir / f"{stem}.pddl").write_bytes(src.read(psrc))
            manifest.append((domain, stem, f"{domain}/{dname}", f"{domain}/{stem}.pddl"))
    with open(args.out / "manifest.tsv", "w") as f:
        f.write("domain\tproblem\tdomain_file\tproblem_file\n")
        for row in manifest:
            f.write("\t".join(row) + "\n")
    print(f"ipc.py: {len(manifest)} problems of {len(DOMAINS)} domains in {args.out}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
