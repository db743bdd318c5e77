#!/usr/bin/env python3
"""Latency of each request kind of `ctask lsp` right after an edit, on the 5 000-line
benchmark file, measured by driving the real binary over stdio as an editor does.

    cargo build --release -p ctask-cli
    python3 bench/lsp/requests.py [--binary target/release/ctask] [--lines 5000] [--rounds 50]

Each round is one keystroke (a digit of a glass's position changes) followed at once by
one request, timed from sending the request to its response, so that every answer needs
the analysis of the text just changed. The requests are asked where an editor asks them,
in an action in the middle of the file that has a misspelt call (so that the code action
has a fix to offer): hover and definition on a call, completion where an action starts
(cut to the most relevant, isIncomplete) and as an argument, signature help in a call's
arguments, the code action of the misspelt call, and the document-wide requests. Request
kinds the server does not advertise are left out.
"""
import argparse
import os
import shutil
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
    ap.add_argument("--lines", type=int, default=5000)
    ap.add_argument("--rounds", type=int, default=50)
    a = ap.parse_args()

    d = tempfile.mkdtemp(prefix="ctask-lsp-requests-")
    path = os.path.join(d, "big.ctask")
    sys.argv = ["gen.py", str(a.lines), path]
    gen.main()
    text = open(path).read()
    lines = text.split("\n")
    # The action in the middle of the file, with its first call misspelt.
    head = next(i for i, l in enumerate(lines) if l.startswith("action pick_place224("))
    lines[head + 1] = "  drive_nearx(o)"
    text = "\n".join(lines)
    uri = "file://" + path

    s = Server(a.binary)
    caps = s.request("initialize", {"processId": None, "rootUri": None, "capabilities": {}})["result"]["capabilities"]
    s.notify("initialized", {})
    s.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "ctask", "version": 1, "text": text}})
    _, diags = s.diagnostics(uri, 1)
    assert [x["code"] for x in diags] == ["C0101"], diags

    doc = {"uri": uri}

    def at(row, col):
        return {"textDocument": doc, "position": {"line": row, "character": col}}

    grasp = (head + 2, 3)  # inside `grasp` of `  grasp(o)`
    place = (head + 5, len("  place(o, "))
    whole = {"start": {"line": 0, "character": 0}, "end": {"line": len(lines), "character": 0}}
    kinds = [
        ("hover", "hoverProvider", "textDocument/hover", lambda: at(*grasp)),
        ("definition", "definitionProvider", "textDocument/definition", lambda: at(*grasp)),
        ("completion, where an action starts", "completionProvider", "textDocument/completion", lambda: at(head + 2, 2)),
        ("completion, an argument", "completionProvider", "textDocument/completion", lambda: at(*place)),
        ("signature help", "signatureHelpProvider", "textDocument/signatureHelp", lambda: at(*place)),
        ("code action (quick fix)", "codeActionProvider", "textDocument/codeAction",
         lambda: {"textDocument": doc, "range": {"start": {"line": head + 1, "character": 2}, "end": {"line": head + 1, "character": 2}},
                  "context": {"diagnostics": []}}),
        ("references", "referencesProvider", "textDocument/references",
         lambda: dict(at(*grasp), context={"includeDeclaration": True})),
        ("document highlight", "documentHighlightProvider", "textDocument/documentHighlight", lambda: at(*grasp)),
        ("prepare rename", "prepareProvider", "textDocument/prepareRename", lambda: at(*grasp)),
        ("rename", "renameProvider", "textDocument/rename", lambda: dict(at(*grasp), newName="grasp_it")),
        ("document symbols", "documentSymbolProvider", "textDocument/documentSymbol", lambda: {"textDocument": doc}),
        ("folding ranges", "foldingRangeProvider", "textDocument/foldingRange", lambda: {"textDocument": doc}),
        ("workspace symbols", "workspaceSymbolProvider", "workspace/symbol", lambda: {"query": "pick"}),
        ("semantic tokens (full)", "semanticTokensProvider", "textDocument/semanticTokens/full", lambda: {"textDocument": doc}),
        ("formatting", "documentFormattingProvider", "textDocument/formatting",
         lambda: {"textDocument": doc, "options": {"tabSize": 2, "insertSpaces": True}}),
        ("range formatting", "documentRangeFormattingProvider", "textDocument/rangeFormatting",
         lambda: {"textDocument": doc, "range": whole, "options": {"tabSize": 2, "insertSpaces": True}}),
    ]
    rename = caps.get("renameProvider")
    caps["prepareProvider"] = isinstance(rename, dict) and rename.get("prepareProvider")
    kinds = [k for k in kinds if caps.get(k[1])]

    row = next(i for i, l in enumerate(lines) if l.startswith("  object glass0:"))
    col = lines[row].index(") as glass") - 1
    version = 1
    times = {k[0]: [] for k in kinds}
    checks = {}
    refused = {}
    for r in range(a.rounds):
        for name, _, method, params in kinds:
            version += 1
            s.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": version}, "contentChanges": [
                {"range": {"start": {"line": row, "character": col}, "end": {"line": row, "character": col + 1}},
                 "text": str((r + version) % 10)}]})
            t0 = time.perf_counter()
            m = s.request(method, params())
            times[name].append((time.perf_counter() - t0) * 1000)
            # Requests whose edits must fit the text exactly (rename, semantic tokens) are
            # refused with ContentModified while the new text is being checked; that is an
            # answer too, and counted.
            if "error" in m:
                assert m["error"]["code"] == -32801 and method in REFUSED_WHILE_CHECKING, (name, m)
                refused[name] = refused.get(name, 0) + 1
            else:
                checks[name] = m.get("result")

    # The answers are the ones an editor wants, not errors or empty lists.
    comp = checks.get("completion, where an action starts")
    if comp is not None:
        labels = [i["label"] for i in comp["items"]]
        assert comp["isIncomplete"] and "grasp" in labels and "sequence" in labels, labels[:20]
    fix = checks.get("code action (quick fix)")
    if fix is not None:
        assert fix and fix[0]["title"] == "Replace with `drive_near`", fix
    sig = checks.get("signature help")
    if sig is not None:
        assert sig["signatures"][0]["label"] == "action place(o: object, s: surface)" and sig["activeParameter"] == 1, sig

    s.request("shutdown", None)
    s.notify("exit", None)
    s.p.wait(timeout=30)
    shutil.rmtree(d)

    print(f"file: {len(lines)} lines, {len(text)} bytes; {a.rounds} rounds of keystroke + request per kind")
    print("| request (right after an edit) | n | median | p95 | max | refused while checking |")
    print("|---|---|---|---|---|---|")
    for name, _, _, _ in kinds:
        xs = times[name]
        print(f"| {name} | {len(xs)} | {statistics.median(xs):.1f} ms | {pct(xs, 0.95):.1f} ms | {max(xs):.1f} ms | {refused.get(name, 0)} |")


# The requests the server refuses with ContentModified while a newer text is being checked.
REFUSED_WHILE_CHECKING = {"textDocument/prepareRename", "textDocument/rename", "textDocument/semanticTokens/full"}


if __name__ == "__main__":
    main()
