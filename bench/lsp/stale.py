#!/usr/bin/env python3
"""Hover latency right after an edit of a large document: the time from sending a hover
(just after a keystroke, while the new version is being checked) to its answer.

    cargo build --release -p ctask-cli
    python3 bench/lsp/stale.py [--binary target/release/ctask] [--bytes 5000000] [--edits 20]

The hover is on a name far from the edit. A server that answers queries from the analysis
of the current version only makes the hover wait for the check of the edited text; one
that answers from the last finished analysis does not.
"""
import argparse
import os
import statistics
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import gen  # noqa: E402
from latency import Server, pct  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", default=os.path.join(ROOT, "target", "release", "ctask"))
    ap.add_argument("--bytes", type=int, default=5_000_000)
    ap.add_argument("--edits", type=int, default=20)
    a = ap.parse_args()

    d = tempfile.mkdtemp(prefix="ctask-lsp-bench-")
    path = os.path.join(d, "big.ctask")
    # gen.py writes about 40 bytes a line; grow the line count until the file is large enough.
    lines = max(1000, a.bytes // 40)
    while True:
        sys.argv = ["gen.py", str(lines), path]
        gen.main()
        if os.path.getsize(path) >= a.bytes:
            break
        lines = int(lines * a.bytes / os.path.getsize(path)) + 1000
    text = open(path).read()
    rows = text.split("\n")
    uri = "file://" + path
    s = Server(a.binary)
    s.request("initialize", {"processId": None, "rootUri": None, "capabilities": {}})
    s.notify("initialized", {})
    s.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "ctask", "version": 1, "text": text}})
    s.diagnostics(uri, 1)

    row = next(i for i, l in enumerate(rows) if l.startswith("  object glass0:"))
    col = rows[row].index(") as glass") - 1
    # The hover: the first call of `drive_near`, near the end of the file.
    hrow = max(i for i, l in enumerate(rows) if l == "  drive_near(o)")
    version = 1
    times = []
    idle = []
    checks = []
    answered = 0
    for i in range(a.edits):
        version += 1
        t_edit = time.perf_counter()
        s.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": version}, "contentChanges": [
            {"range": {"start": {"line": row, "character": col}, "end": {"line": row, "character": col + 1}},
             "text": str(i % 10)}]})
        t0 = time.perf_counter()
        r = s.request("textDocument/hover", {"textDocument": {"uri": uri}, "position": {"line": hrow, "character": 4}})
        times.append((time.perf_counter() - t0) * 1000)
        if r.get("result"):
            answered += 1
        # Let the check of this version finish, so that each hover follows one fresh edit.
        t, _ = s.diagnostics(uri, version)
        checks.append((t - t_edit) * 1000)
        # The same hover with nothing being checked, for comparison.
        t0 = time.perf_counter()
        s.request("textDocument/hover", {"textDocument": {"uri": uri}, "position": {"line": hrow, "character": 4}})
        idle.append((time.perf_counter() - t0) * 1000)

    s.request("shutdown", None)
    s.notify("exit", None)
    s.p.wait(timeout=30)
    print(f"file: {len(text)} bytes, {len(rows)} lines")
    print(f"hover after an edit: n={len(times)} median {statistics.median(times):.1f} ms, "
          f"p95 {pct(times, 0.95):.1f} ms, max {max(times):.1f} ms; {answered} with a result")
    print(f"edit → diagnostics (one check of the file, what a hover waited for when queries "
          f"needed the current analysis): median {statistics.median(checks):.1f} ms, "
          f"max {max(checks):.1f} ms")
    print(f"hover with nothing being checked: median {statistics.median(idle):.1f} ms, "
          f"max {max(idle):.1f} ms")


if __name__ == "__main__":
    main()
