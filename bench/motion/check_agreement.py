#!/usr/bin/env python3
"""Compare ctask's validity checker with the OMPL runner's compiled checker, state by state.

usage: check_agreement.py OMPL_BENCH CTASK [PROBLEMS_JSON] [N]

For every problem: N uniform random states in the limits, plus N/4 states within ~1e-7 of a
contact (found by bisecting between a valid and an invalid random state), are written to a
file and checked by `ompl_bench check` and `ctask experiment motion --check-states`; prints
per problem the number of states, how many are valid, and mismatches. Exit 1 on any
mismatch among the uniform states. Standard library only; seeded for reproducibility.
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.split()


def main():
    ompl, ctask = sys.argv[1], sys.argv[2]
    suite = sys.argv[3] if len(sys.argv) > 3 else os.path.join(
        os.path.dirname(__file__), "..", "..", "..", "shared", "benchmarks", "motion", "problems.json")
    n = int(sys.argv[4]) if len(sys.argv) > 4 else 5000
    probs = json.load(open(suite))["problems"]
    rng = random.Random(20261213)
    bad = 0
    tmp = tempfile.mkdtemp(prefix="ctask-agree-")
    print("| problem | uniform states | valid | mismatches | near-contact states | mismatches |")
    print("|---|---|---|---|---|---|")
    for p in probs:
        lim = p["limits"]
        uni = [[rng.uniform(lo, hi) for lo, hi in lim] for _ in range(n)]
        path = os.path.join(tmp, p["id"] + ".txt")

        def check(states, who):
            with open(path, "w") as f:
                for s in states:
                    f.write(" ".join(repr(v) for v in s) + "\n")
            if who == "ompl":
                return run([ompl, "check", suite, p["id"], path])
            return run([ctask, "experiment", "motion", suite, "--problem", p["id"], "--check-states", path])

        a, b = check(uni, "ompl"), check(uni, "ctask")
        mism = sum(x != y for x, y in zip(a, b))
        bad += mism
        # Near-contact states: bisect between a valid and an invalid uniform state.
        valid = [s for s, v in zip(uni, a) if v == "1"]
        invalid = [s for s, v in zip(uni, a) if v == "0"]
        near = []
        if valid and invalid:
            pairs = [(rng.choice(valid), rng.choice(invalid)) for _ in range(n // 4)]
            lo = [v for v, _ in pairs]
            hi = [w for _, w in pairs]
            for _ in range(24):
                mid = [[(x + y) / 2 for x, y in zip(u, v)] for u, v in zip(lo, hi)]
                res = check(mid, "ompl")
                lo = [m if r == "1" else l for m, r, l in zip(mid, res, lo)]
                hi = [m if r == "0" else h for m, r, h in zip(mid, res, hi)]
            near = lo + hi
        c, d = check(near, "ompl"), check(near, "ctask")
        near_mism = sum(x != y for x, y in zip(c, d))
        print("| %s | %d | %d | %d | %d | %d |" % (p["id"], len(uni), a.count("1"), mism, len(near), near_mism))
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
