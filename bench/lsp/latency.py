#!/usr/bin/env python3
"""Edit → publishDiagnostics latency of `ctask lsp` on a large file, measured by driving the
real binary over stdio as an editor does.

    cargo build --release -p ctask-cli
    python3 bench/lsp/latency.py [--binary target/release/ctask] [--lines 5000] [--edits 100]

Three measurements:
- single edits: one keystroke (a digit changes in an object's position), then wait for the
  diagnostics of that version; the time from sending the change to receiving them;
- typing bursts: 20 keystrokes sent back to back (no pause), then the time from the last
  keystroke to the diagnostics of the last version (the worker skips superseded versions);
- an injected error: the same, for an edit that makes an action name unknown, checking that
  the published diagnostics carry it.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import queue

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import gen  # noqa: E402


class Server:
    def __init__(self, binary):
        self.p = subprocess.Popen([binary, "lsp"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        self.q = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()
        self.next_id = 1

    def _read(self):
        out = self.p.stdout
        while True:
            length = None
            while True:
                line = out.readline()
                if not line:
                    return
                line = line.strip()
                if not line:
                    break
                if line.lower().startswith(b"content-length:"):
                    length = int(line.split(b":")[1])
            body = out.read(length)
            self.q.put((time.perf_counter(), json.loads(body)))

    def send(self, msg):
        body = json.dumps(msg).encode()
        self.p.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.p.stdin.flush()

    def request(self, method, params):
        i = self.next_id
        self.next_id += 1
        self.send({"jsonrpc": "2.0", "id": i, "method": method, "params": params})
        while True:
            _, m = self.q.get(timeout=120)
            if m.get("id") == i and "method" not in m:
                return m

    def notify(self, method, params):
        self.send({"jsonrpc": "2.0", "method": method, "params": params})

    def diagnostics(self, uri, version):
        while True:
            t, m = self.q.get(timeout=120)
            p = m.get("params", {})
            if m.get("method") == "textDocument/publishDiagnostics" and p.get("uri") == uri \
                    and p.get("version") == version:
                return t, p["diagnostics"]


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", default=os.path.join(ROOT, "target", "release", "ctask"))
    ap.add_argument("--lines", type=int, default=5000)
    ap.add_argument("--edits", type=int, default=100)
    ap.add_argument("--bursts", type=int, default=20)
    a = ap.parse_args()

    d = tempfile.mkdtemp(prefix="ctask-lsp-bench-")
    path = os.path.join(d, "big.ctask")
    sys.argv = ["gen.py", str(a.lines), path]
    gen.main()
    text = open(path).read()
    lines = text.split("\n")
    uri = "file://" + path
    s = Server(a.binary)
    s.request("initialize", {"processId": None, "rootUri": None, "capabilities": {}})
    s.notify("initialized", {})
    t0 = time.perf_counter()
    s.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "ctask", "version": 1, "text": text}})
    t, diags = s.diagnostics(uri, 1)
    assert diags == [], diags
    open_ms = (t - t0) * 1000

    # The digit to change: the last one of the first glass's position.
    row = next(i for i, l in enumerate(lines) if l.startswith("  object glass0:"))
    col = lines[row].index(") as glass") - 1
    version = 1

    def keystroke(ch):
        nonlocal version
        version += 1
        s.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": version}, "contentChanges": [
            {"range": {"start": {"line": row, "character": col}, "end": {"line": row, "character": col + 1}}, "text": ch}]})

    single = []
    for i in range(a.edits):
        t0 = time.perf_counter()
        keystroke(str(i % 10))
        t, diags = s.diagnostics(uri, version)
        assert diags == [], diags
        single.append((t - t0) * 1000)

    bursts = []
    for i in range(a.bursts):
        for k in range(20):
            keystroke(str((i + k) % 10))
        t0 = time.perf_counter()
        t, diags = s.diagnostics(uri, version)
        bursts.append((t - t0) * 1000)

    # An error: `drive_near(o)` of the first action becomes `drive_nearx(o)`.
    row2 = next(i for i, l in enumerate(lines) if l == "  drive_near(o)")
    errors = []
    for i in range(a.bursts):
        version += 1
        insert = i % 2 == 0
        change = {"range": {"start": {"line": row2, "character": 12}, "end": {"line": row2, "character": 12 if insert else 13}},
                  "text": "x" if insert else ""}
        t0 = time.perf_counter()
        s.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": version}, "contentChanges": [change]})
        t, diags = s.diagnostics(uri, version)
        codes = [x["code"] for x in diags]
        assert codes == (["C0101"] if insert else []), codes
        errors.append((t - t0) * 1000)

    s.request("shutdown", None)
    s.notify("exit", None)
    s.p.wait(timeout=30)

    print(f"file: {a.lines} lines requested, {len(lines)} written, {len(text)} bytes")
    print(f"open → diagnostics: {open_ms:.1f} ms")
    for name, xs in [("single edit", single), ("after a 20-keystroke burst", bursts), ("edit with an error", errors)]:
        print(f"{name}: n={len(xs)} median {statistics.median(xs):.1f} ms, p95 {pct(xs, 0.95):.1f} ms, max {max(xs):.1f} ms")


if __name__ == "__main__":
    main()
