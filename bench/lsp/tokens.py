#!/usr/bin/env python3
"""Time of `ctask lsp`'s semantic tokens (textDocument/semanticTokens/full) for whole files,
measured by driving the real binary over stdio: open each file, wait for its diagnostics,
then request its tokens a few times. Long lines are the case to watch: every token's
position is a UTF-16 column on its line.

    cargo build --release -p ctask-cli
    python3 bench/lsp/tokens.py [--binary target/release/ctask] [--runs 3] FILE...
"""
import argparse
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from latency import Server  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", default=os.path.join(ROOT, "target", "release", "ctask"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    s = Server(a.binary)
    s.request("initialize", {"processId": None, "rootUri": None, "capabilities": {}})
    s.notify("initialized", {})
    print("| file | bytes | lines | tokens | median | max |")
    print("|---|---|---|---|---|---|")
    for version, path in enumerate(a.files, start=1):
        text = open(path, encoding="utf-8").read()
        uri = "file://" + os.path.abspath(path)
        s.notify("textDocument/didOpen", {"textDocument": {
            "uri": uri, "languageId": "ctask", "version": version, "text": text}})
        s.diagnostics(uri, version)
        times, count = [], 0
        for _ in range(a.runs):
            t0 = time.perf_counter()
            r = s.request("textDocument/semanticTokens/full", {"textDocument": {"uri": uri}})
            times.append(time.perf_counter() - t0)
            count = len(r["result"]["data"]) // 5
        print(f"| {os.path.basename(path)} | {len(text.encode())} | {text.count(chr(10)) + 1} "
              f"| {count} | {statistics.median(times):.3f} s | {max(times):.3f} s |")
        s.notify("textDocument/didClose", {"textDocument": {"uri": uri}})
    s.p.stdin.close()
    s.p.wait()


if __name__ == "__main__":
    main()
