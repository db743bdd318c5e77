//! `ctask lsp` driven over stdio with JSON-RPC messages, as an editor drives it: the life
//! cycle, every feature on an example, and the robustness cases (malformed JSON, unknown
//! methods, positions past the end, UTF-16 columns, edit storms).

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::Duration;

use serde_json::{Value, json};

/// How long to wait for a message before the test gives up. It only keeps a broken server
/// from hanging the test run; it is not a performance threshold.
const PATIENCE: Duration = Duration::from_secs(120);

struct Client {
    child: Child,
    stdin: ChildStdin,
    messages: Receiver<Value>,
    next_id: i64,
}

impl Client {
    fn start() -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_ctask"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("the ctask binary starts");
        let stdin = child.stdin.take().unwrap();
        let stdout = child.stdout.take().unwrap();
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let mut len = None;
                loop {
                    let mut line = String::new();
                    if r.read_line(&mut line).unwrap_or(0) == 0 {
                        return;
                    }
                    let line = line.trim_end();
                    if line.is_empty() {
                        break;
                    }
                    if let Some(v) = line.strip_prefix("Content-Length: ") {
                        len = v.parse::<usize>().ok();
                    }
                }
                let mut body = vec![0; len.expect("every message has a Content-Length")];
                if r.read_exact(&mut body).is_err() {
                    return;
                }
                let v: Value = serde_json::from_slice(&body).expect("the server writes JSON");
                if tx.send(v).is_err() {
                    return;
                }
            }
        });
        Client {
            child,
            stdin,
            messages: rx,
            next_id: 1,
        }
    }

    fn raw(&mut self, bytes: &[u8]) {
        self.stdin.write_all(bytes).unwrap();
        self.stdin.flush().unwrap();
    }

    fn send(&mut self, v: &Value) {
        let body = v.to_string();
        self.raw(format!("Content-Length: {}\r\n\r\n{body}", body.len()).as_bytes());
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(&json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    fn request_id(&mut self, method: &str, params: Value) -> i64 {
        let id = self.next_id;
        self.next_id += 1;
        self.send(&json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        id
    }

    /// Sends a request and returns its response (skipping notifications in between).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.request_id(method, params);
        self.response(json!(id))
    }

    fn next(&self) -> Value {
        match self.messages.recv_timeout(PATIENCE) {
            Ok(v) => v,
            Err(RecvTimeoutError::Timeout) => panic!("the server sent nothing"),
            Err(RecvTimeoutError::Disconnected) => panic!("the server closed its output"),
        }
    }

    fn response(&self, id: Value) -> Value {
        loop {
            let m = self.next();
            if m.get("method").is_none() && m["id"] == id {
                return m;
            }
        }
    }

    /// The next publication of diagnostics for `uri` (earlier messages are skipped).
    fn published(&self, uri: &str) -> Value {
        loop {
            let m = self.next();
            if m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri {
                return m;
            }
        }
    }

    /// The next diagnostics published for `uri` with `version` (earlier ones are skipped).
    fn diagnostics(&self, uri: &str, version: i64) -> Vec<Value> {
        loop {
            let m = self.published(uri);
            if m["params"]["version"] == version {
                return m["params"]["diagnostics"].as_array().unwrap().clone();
            }
        }
    }

    /// `textDocument/didChange` of `uri` to `version` by `changes`.
    fn change(&mut self, uri: &str, version: i64, changes: Value) {
        self.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": changes}),
        );
    }

    /// A client that has started the server and initialized it.
    fn ready() -> Client {
        let mut c = Client::start();
        c.initialize();
        c
    }

    fn initialize(&mut self) -> Value {
        let r = self.request(
            "initialize",
            json!({"processId": null, "rootUri": null, "capabilities": {}}),
        );
        self.notify("initialized", json!({}));
        r
    }

    fn open(&mut self, uri: &str, text: &str) {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "ctask", "version": 1, "text": text}}),
        );
    }

    /// `shutdown`, `exit`, and the exit code.
    fn finish(mut self) -> i32 {
        let r = self.request("shutdown", Value::Null);
        assert_eq!(r["result"], Value::Null);
        self.notify("exit", Value::Null);
        self.child.wait().unwrap().code().unwrap()
    }
}

/// The path of a file of `examples/`.
fn example_path(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn example(name: &str) -> String {
    std::fs::read_to_string(example_path(name)).unwrap()
}

fn example_uri(name: &str) -> String {
    uri_of(&std::fs::canonicalize(example_path(name)).unwrap())
}

fn pos(text: &str, needle: &str, inside: usize) -> Value {
    let off = text.find(needle).expect("needle in text") + inside;
    let line = text[..off].matches('\n').count();
    let start = text[..off].rfind('\n').map_or(0, |i| i + 1);
    let character: usize = text[start..off].encode_utf16().count();
    json!({"line": line, "character": character})
}

#[test]
fn features_on_an_example() {
    let mut c = Client::start();
    let init = c.initialize();
    let caps = &init["result"]["capabilities"];
    assert_eq!(caps["textDocumentSync"]["change"], 2, "incremental sync");
    for cap in [
        "hoverProvider",
        "definitionProvider",
        "documentSymbolProvider",
        "completionProvider",
        "semanticTokensProvider",
        "documentFormattingProvider",
        "documentRangeFormattingProvider",
        "referencesProvider",
        "documentHighlightProvider",
        "renameProvider",
        "foldingRangeProvider",
        "workspaceSymbolProvider",
        "codeActionProvider",
        "signatureHelpProvider",
    ] {
        assert!(!caps[cap].is_null(), "{cap} missing");
    }

    // The example, with an unknown action and a second `grasp` (a diagnostic with a label).
    let uri = example_uri("pick_place.ctask");
    let text = example("pick_place.ctask").replace("  drive_near(s)", "  drive_nearr(s)")
        + "\naction grasp(o: object) = hand close\n";
    c.open(&uri, &text);
    let diags = c.diagnostics(&uri, 1);
    let codes: Vec<&str> = diags.iter().map(|d| d["code"].as_str().unwrap()).collect();
    assert_eq!(codes, ["C0101", "C0201"], "{diags:#?}");
    let unknown = &diags[0];
    assert_eq!(unknown["range"]["start"], pos(&text, "drive_nearr(s)", 0));
    assert_eq!(unknown["severity"], 1);
    assert_eq!(unknown["source"], "ctask");
    assert!(
        unknown["message"]
            .as_str()
            .unwrap()
            .contains("did you mean `drive_near`?")
    );
    let related = &diags[1]["relatedInformation"][0];
    assert_eq!(related["message"], "first defined here");
    assert_eq!(related["location"]["uri"], uri.as_str());
    assert_eq!(
        related["location"]["range"]["start"],
        pos(&text, "grasp(o: object) = sequence", 0)
    );

    // The quick fix of the unknown name replaces it with the suggestion.
    let fixes = c.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri}, "range": unknown["range"], "context": {"diagnostics": [unknown]}}),
    );
    let fix = &fixes["result"][0];
    assert_eq!(fix["kind"], "quickfix", "{fixes:#?}");
    assert_eq!(fix["diagnostics"][0]["code"], "C0101");
    let edit = &fix["edit"]["changes"][uri.as_str()][0];
    assert_eq!(edit["newText"], "drive_near");
    assert_eq!(edit["range"], unknown["range"]);

    let at = |needle: &str, inside: usize| json!({"textDocument": {"uri": uri}, "position": pos(&text, needle, inside)});
    let h = c.request("textDocument/hover", at("pick_place(glass", 2));
    let value = h["result"]["contents"]["value"].as_str().unwrap();
    assert!(
        value.contains("action pick_place(o: object, s: surface)"),
        "{value}"
    );

    let sig = c.request(
        "textDocument/signatureHelp",
        at("pick_place(glass, table_b", 18),
    );
    let sig = &sig["result"];
    assert_eq!(
        sig["signatures"][0]["label"],
        "action pick_place(o: object, s: surface)"
    );
    assert_eq!(sig["activeParameter"], 1);
    assert_eq!(
        sig["signatures"][0]["parameters"][1]["label"],
        json!([29, 39])
    );

    let d = c.request("textDocument/definition", at("move arm to tuck", 12));
    let loc = &d["result"][0];
    assert_eq!(loc["uri"], uri.as_str());
    assert_eq!(loc["range"]["start"], pos(&text, "tuck: arm", 0));

    let s = c.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri}}),
    );
    let names: Vec<&str> = s["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names[..3], ["mm", "kitchen", "drive_near"]);

    let comp = c.request("textDocument/completion", at("  grasp(o)\n", 2));
    // An action starts there: actions and action keywords, most relevant first.
    assert_eq!(comp["result"]["isIncomplete"], false);
    let items = comp["result"]["items"].as_array().unwrap();
    let labels: Vec<&str> = items.iter().map(|i| i["label"].as_str().unwrap()).collect();
    for want in ["grasp", "place", "sequence", "move"] {
        assert!(labels.contains(&want), "{want} not offered");
    }
    assert!(
        !labels.contains(&"table_b"),
        "an entity does not start an action"
    );
    let sort: Vec<&str> = items
        .iter()
        .map(|i| i["sortText"].as_str().unwrap())
        .collect();
    assert!(sort.windows(2).all(|w| w[0] < w[1]), "{sort:?}");

    let t = c.request(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": uri}}),
    );
    let data = t["result"]["data"].as_array().unwrap();
    assert!(data.len() > 500 && data.len() % 5 == 0);
    // The first token is `robot` (a keyword, type 0) on the first line of code.
    assert_eq!(
        data[..5],
        [json!(3), json!(0), json!(5), json!(0), json!(0)]
    );

    // Formatting a misindented copy gives back one edit with the example's layout.
    let messy = text.replace("\n  hand close\n", "\n        hand close\n");
    c.change(&uri, 2, json!([{"text": messy}]));
    let f = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    assert_eq!(f["result"][0]["newText"].as_str().unwrap(), text);

    assert_eq!(c.finish(), 0);
}

#[test]
fn protocol_errors_are_answered_and_the_server_carries_on() {
    let mut c = Client::start();
    // Before `initialize`, requests are refused.
    let r = c.request("textDocument/hover", json!({}));
    assert_eq!(r["error"]["code"], -32002);
    c.initialize();

    // A body that is not JSON: ParseError with id null.
    c.raw(b"Content-Length: 9\r\n\r\n{not json");
    let r = c.response(Value::Null);
    assert_eq!(r["error"]["code"], -32700);
    // Bytes that are not UTF-8 are not JSON either.
    c.raw(b"Content-Length: 4\r\n\r\n\"\xff\xfe\"");
    assert_eq!(c.response(Value::Null)["error"]["code"], -32700);
    // JSON that is not a message: InvalidRequest, with the id when there is one.
    c.send(&json!({"jsonrpc": "2.0", "id": 99}));
    assert_eq!(c.response(json!(99))["error"]["code"], -32600);
    c.send(&json!([1, 2, 3]));
    assert_eq!(c.response(Value::Null)["error"]["code"], -32600);
    // Garbage headers and stray bytes before a good message are skipped.
    c.raw(b"X-Nonsense\r\nnot a header at all\r\n\r\n");
    let r = c.request("textDocument/nonsense", json!({}));
    assert_eq!(r["error"]["code"], -32601);
    // Unknown notifications are ignored; malformed parameters of known ones too.
    c.notify("$/unknown", json!({"x": 1}));
    c.notify("textDocument/didOpen", json!({"textDocument": 5}));
    // Bad parameters of a request: InvalidParams.
    let r = c.request("textDocument/hover", json!({"textDocument": 5}));
    assert_eq!(r["error"]["code"], -32602);
    // A query about a document that is not open: null.
    let r = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": "file:///nowhere.ctask"}, "position": {"line": 0, "character": 0}}),
    );
    assert_eq!(r["result"], Value::Null);

    // Positions past the end of lines and of the file are clamped, not errors.
    let uri = "file:///tmp/ctask-lsp-test/clamp.ctask";
    c.open(uri, "action a(o: object) = hand open\n");
    c.diagnostics(uri, 1);
    for (line, character) in [(0, 500), (7, 3), (u32::MAX, u32::MAX)] {
        let r = c.request(
            "textDocument/hover",
            json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": character}}),
        );
        assert!(r.get("error").is_none(), "{r}");
        let r = c.request(
            "textDocument/completion",
            json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": character}}),
        );
        assert!(r["result"]["items"].is_array(), "{r}");
    }
    c.change(
        &uri,
        2,
        json!([
            {"range": {"start": {"line": 90, "character": 0}, "end": {"line": 99, "character": 9}}, "text": "\ntask t in w = a(x)\n"},
        ]),
    );
    let d = c.diagnostics(uri, 2);
    // The text went to the end of the file: the task names an unknown world.
    assert!(d.iter().any(|d| d["range"]["start"]["line"] == 2), "{d:#?}");

    // After `shutdown`, requests are invalid; `exit` then ends with 0.
    let r = c.request("shutdown", Value::Null);
    assert_eq!(r["result"], Value::Null);
    let r = c.request("textDocument/hover", json!({}));
    assert_eq!(r["error"]["code"], -32600);
    c.notify("exit", Value::Null);
    assert_eq!(c.child.wait().unwrap().code(), Some(0));
}

/// A header whose length cannot be read leaves its body unread; clients send no line break
/// after a body, so that body runs into the next message's header. The server finds that
/// header, and every well-formed request after the bad one is answered.
#[test]
fn a_bad_header_costs_only_its_own_message() {
    let mut c = Client::ready();
    for bad in [
        "Content-Length: abc",
        "Content-Length: -5",
        "Content-Length: 12abc",
        "Content-Lenght: 52",
    ] {
        let body = r#"{"jsonrpc":"2.0","id":"lost","method":"shutdown"}"#;
        c.raw(format!("{bad}\r\n\r\n{body}").as_bytes());
        let ids: Vec<i64> = (0..20)
            .map(|_| c.request_id("textDocument/nonsense", json!({})))
            .collect();
        for id in ids {
            let r = c.response(json!(id));
            assert_eq!(r["error"]["code"], -32601, "after `{bad}`: {r}");
        }
    }
    assert_eq!(c.finish(), 0);
}

#[test]
fn exit_without_shutdown_is_code_1() {
    let mut c = Client::ready();
    c.notify("exit", Value::Null);
    assert_eq!(c.child.wait().unwrap().code(), Some(1));
}

#[test]
fn utf16_columns_with_astral_characters() {
    let mut c = Client::ready();
    let uri = "file:///tmp/ctask-lsp-test/utf16.ctask";
    // Comments with characters outside the basic plane put the names at UTF-16 columns
    // that differ from byte and character columns.
    let text =
        "/* 😀😀 é */ action a(o: object) = hand open\n/* 🤖 */ action b(o: object) = zz(o)\n";
    c.open(uri, text);
    let d = c.diagnostics(uri, 1);
    let unknown = d
        .iter()
        .find(|d| d["code"] == "C0101")
        .expect("unknown action");
    assert_eq!(
        unknown["range"]["start"],
        json!({"line": 1, "character": 31})
    );
    assert_eq!(unknown["range"]["start"], pos(text, "zz(o)", 0));

    // Edits by UTF-16 ranges, one of them starting inside a surrogate pair (which clamps
    // past the pair instead of splitting it).
    c.change(
        &uri,
        2,
        json!([
            {"range": {"start": {"line": 1, "character": 31}, "end": {"line": 1, "character": 33}}, "text": "a"},
            {"range": {"start": {"line": 0, "character": 4}, "end": {"line": 0, "character": 4}}, "text": "x"},
        ]),
    );
    let d = c.diagnostics(uri, 2);
    assert!(d.iter().all(|d| d["code"] != "C0101"), "{d:#?}");
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": {"line": 1, "character": 31}}),
    );
    let v = h["result"]["contents"]["value"].as_str().unwrap();
    assert!(v.contains("action a(o: object)"), "{v}");
    assert_eq!(c.finish(), 0);
}

#[test]
fn an_edit_storm_ends_in_the_diagnostics_of_the_last_version() {
    let mut c = Client::ready();
    let uri = example_uri("blocks_rearrange.ctask");
    let text = example("blocks_rearrange.ctask");
    c.open(&uri, &text);
    // Type a new action one character at a time, with no pause between keystrokes, and
    // ask for completions and hovers in between as an editor does.
    let typed = "\naction extra(o: block) = sequence { grasp(o) place_on(o, T) bogus(o) }\n";
    let end_line = text.matches('\n').count();
    let mut version = 1;
    let mut col = 0u32;
    let mut line = end_line as u32;
    for ch in typed.chars() {
        version += 1;
        c.change(
            &uri,
            version,
            json!([
                {"range": {"start": {"line": line, "character": col}, "end": {"line": line, "character": col}}, "text": ch.to_string()},
            ]),
        );
        if ch == '\n' {
            line += 1;
            col = 0;
        } else {
            col += 1;
        }
        if version % 10 == 0 {
            let id = c.request_id(
                "textDocument/completion",
                json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": col}}),
            );
            let _ = id;
        }
    }
    let d = c.diagnostics(&uri, version);
    let bogus: Vec<&Value> = d.iter().filter(|d| d["code"] == "C0101").collect();
    assert_eq!(bogus.len(), 1, "{d:#?}");
    assert_eq!(bogus[0]["range"]["start"]["line"], end_line + 1);
    // The document the server holds is exactly the text typed.
    let full = text.clone() + typed;
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": pos(&full, "extra(o", 1)}),
    );
    assert!(
        h["result"]["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("action extra(o: block)")
    );
    assert_eq!(c.finish(), 0);
}

/// A fresh directory for files a test writes.
fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ctask-lsp-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn uri_of(p: &std::path::Path) -> String {
    format!("file://{}", p.display())
}

#[test]
fn references_highlights_rename_folding_symbols_and_range_formatting() {
    let mut c = Client::ready();
    let uri = example_uri("blocks_rearrange.ctask");
    let text = example("blocks_rearrange.ctask");
    c.open(&uri, &text);
    assert!(c.diagnostics(&uri, 1).is_empty());
    let at = |needle: &str, inside: usize| json!({"textDocument": {"uri": uri}, "position": pos(&text, needle, inside)});

    // The PDDL predicate `next-to`: declared in the domain, used in effects, bound, and
    // named in the plan goal and in the task goal.
    let mut p = at("predicate next-to", 12);
    p["context"] = json!({"includeDeclaration": true});
    let r = c.request("textDocument/references", p.clone());
    let locs = r["result"].as_array().unwrap();
    assert_eq!(locs.len(), 8, "{r}");
    assert!(locs.iter().all(|l| l["uri"] == uri.as_str()));
    assert!(
        locs.iter()
            .any(|l| l["range"]["start"] == pos(&text, "next-to C A", 0))
    );
    p["context"] = json!({"includeDeclaration": false});
    let r = c.request("textDocument/references", p);
    assert_eq!(r["result"].as_array().unwrap().len(), 7);

    let h = c.request("textDocument/documentHighlight", at("move arm to home", 13));
    let hs = h["result"].as_array().unwrap();
    assert_eq!(hs.len(), 2, "{h}");
    assert_eq!(hs[0]["kind"], 3, "the definition is a write");
    assert_eq!(hs[1]["kind"], 2);

    let r = c.request("textDocument/prepareRename", at("action grasp(", 8));
    assert_eq!(r["result"]["placeholder"], "grasp");
    assert_eq!(
        r["result"]["range"]["start"],
        pos(&text, "grasp(o: block)", 0)
    );
    let mut p = at("action grasp(", 8);
    p["newName"] = json!("take");
    let r = c.request("textDocument/rename", p.clone());
    let edits = r["result"]["changes"][uri.as_str()].as_array().unwrap();
    assert_eq!(edits.len(), 2, "{r}");
    assert!(edits.iter().all(|e| e["newText"] == "take"));
    p["newName"] = json!("place_on");
    let r = c.request("textDocument/rename", p.clone());
    assert_eq!(r["error"]["code"], -32803, "{r}");
    assert!(r["error"]["message"].as_str().unwrap().contains("already"));
    p["newName"] = json!("sequence");
    assert_eq!(c.request("textDocument/rename", p)["error"]["code"], -32803);
    let r = c.request("textDocument/prepareRename", at("via birrt", 5));
    assert_eq!(r["error"]["code"], -32803, "{r}");

    let f = c.request(
        "textDocument/foldingRange",
        json!({"textDocument": {"uri": uri}}),
    );
    let folds = f["result"].as_array().unwrap();
    let robot = pos(&text, "robot panda {", 0)["line"].clone();
    assert!(
        folds
            .iter()
            .any(|f| f["startLine"] == robot && f["kind"] == "region"),
        "{f}"
    );
    assert!(folds.iter().any(|f| f["kind"] == "comment"));

    let s = c.request("workspace/symbol", json!({"query": "place_on"}));
    let names: Vec<&str> = s["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["place_on"], "{s}");

    // Range formatting: only the misindented line the range touches changes.
    let messy = text.replace("\n  hand close\n", "\n        hand close\n");
    c.change(&uri, 2, json!([{"text": messy}]));
    let line = pos(&messy, "        hand close", 0)["line"].clone();
    let r = c.request(
        "textDocument/rangeFormatting",
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": 2, "insertSpaces": true},
               "range": {"start": {"line": line, "character": 0}, "end": {"line": line, "character": 3}}}),
    );
    let e = r["result"].as_array().unwrap();
    assert_eq!(e.len(), 1, "{r}");
    assert_eq!(e[0]["newText"], "  hand close\n");
    assert_eq!(e[0]["range"]["start"]["line"], line);
    assert_eq!(c.finish(), 0);
}

#[test]
fn rename_and_references_reach_the_open_files_that_import_a_file() {
    let d = scratch("imports");
    let lib = d.join("lib.ctask");
    let main = d.join("main.ctask");
    let lib_text = "action helper(o: object) = hand open\n";
    let main_text =
        "import \"lib.ctask\"\naction twice(o: object) = sequence { helper(o) helper(o) }\n";
    std::fs::write(&lib, lib_text).unwrap();
    std::fs::write(&main, main_text).unwrap();
    let mut c = Client::ready();
    let (lib_uri, main_uri) = (uri_of(&lib), uri_of(&main));
    c.open(&lib_uri, lib_text);
    c.diagnostics(&lib_uri, 1);
    c.open(&main_uri, main_text);
    c.diagnostics(&main_uri, 1);
    // From the definition, in the file that is imported: the uses in the importer.
    let p = json!({"textDocument": {"uri": lib_uri}, "position": {"line": 0, "character": 8},
                   "context": {"includeDeclaration": true}});
    let r = c.request("textDocument/references", p);
    let uris: Vec<&str> = r["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["uri"].as_str().unwrap())
        .collect();
    assert_eq!(
        uris,
        [lib_uri.as_str(), main_uri.as_str(), main_uri.as_str()],
        "{r}"
    );
    let p = json!({"textDocument": {"uri": lib_uri}, "position": {"line": 0, "character": 8},
                   "newName": "assist"});
    let r = c.request("textDocument/rename", p);
    let changes = &r["result"]["changes"];
    assert_eq!(
        changes[lib_uri.as_str()].as_array().unwrap().len(),
        1,
        "{r}"
    );
    assert_eq!(
        changes[main_uri.as_str()].as_array().unwrap().len(),
        2,
        "{r}"
    );
    // From a use in the importer: the definition in the imported file.
    let p = json!({"textDocument": {"uri": main_uri}, "position": pos(main_text, "helper(o) helper", 1),
                   "newName": "twice"});
    let r = c.request("textDocument/rename", p);
    assert_eq!(r["error"]["code"], -32803, "a clash: {r}");
    assert_eq!(c.finish(), 0);
    let _ = std::fs::remove_dir_all(&d);
}

/// Errors in an imported file reach the editor: on the import line, and for the imported
/// file's URI; fixing the file on disk (reported by the client) or in the editor checks
/// the importer again.
#[test]
fn diagnostics_of_imported_files_and_rechecks_when_they_change() {
    let d = scratch("imported-diags");
    let lib = d.join("lib.ctask");
    let main = d.join("main.ctask");
    std::fs::write(&lib, "action helper(o: object) = nope(o)\n").unwrap();
    let main_text = "import \"lib.ctask\"\ntask t in w = helper(x)\n";
    std::fs::write(&main, main_text).unwrap();
    let (lib_uri, main_uri) = (uri_of(&lib), uri_of(&main));
    let mut c = Client::ready();
    c.open(&main_uri, main_text);
    let diags = c.diagnostics(&main_uri, 1);
    let import = diags
        .iter()
        .find(|d| d["code"] == "E0001")
        .unwrap_or_else(|| panic!("{diags:#?}"));
    assert_eq!(import["range"]["start"], pos(main_text, "\"lib.ctask\"", 0));
    assert_eq!(import["severity"], 1);
    assert!(
        import["message"]
            .as_str()
            .unwrap()
            .contains("unknown action `nope`")
    );
    assert_eq!(
        import["relatedInformation"][0]["location"]["uri"],
        lib_uri.as_str()
    );
    // The imported file's own diagnostics, for its URI.
    let m = c.published(&lib_uri);
    assert_eq!(m["params"]["diagnostics"][0]["code"], "C0101", "{m}");

    // Fixed on disk, as the client reports it.
    std::fs::write(&lib, "action helper(o: object) = hand open\n").unwrap();
    c.notify(
        "workspace/didChangeWatchedFiles",
        json!({"changes": [{"uri": lib_uri, "type": 2}]}),
    );
    let diags = c.diagnostics(&main_uri, 1);
    assert!(diags.iter().all(|d| d["code"] != "E0001"), "{diags:#?}");
    let m = c.published(&lib_uri);
    assert_eq!(m["params"]["diagnostics"], json!([]), "cleared: {m}");

    // Broken again in the editor, unsaved: the importer sees the editor's text.
    c.open(&lib_uri, "action helper(o: object) = hand open\n");
    c.diagnostics(&lib_uri, 1);
    c.change(
        &lib_uri,
        2,
        json!([{"text": "action helper(o: object) = zap(o)\n"}]),
    );
    loop {
        let diags = c.diagnostics(&main_uri, 1);
        if diags
            .iter()
            .any(|d| d["code"] == "E0001" && d["message"].as_str().unwrap().contains("`zap`"))
        {
            break;
        }
    }
    assert_eq!(c.finish(), 0);
    let _ = std::fs::remove_dir_all(&d);
}

/// A query sent right after an edit is answered for the edited text (from the last
/// finished analysis, mapped across the edit, or from the new one): the hover names the
/// same action, at its place in the new text.
#[test]
fn queries_right_after_an_edit_answer_for_the_new_text() {
    let mut c = Client::ready();
    let uri = example_uri("pick_place.ctask");
    let text = example("pick_place.ctask");
    c.open(&uri, &text);
    c.diagnostics(&uri, 1);
    let mut version = 1;
    let mut now = text.clone();
    for i in 0..10 {
        version += 1;
        // Lines go in at the top, so every name moves down.
        let line = format!("// note {i}\n");
        now = line.clone() + &now;
        c.change(
            &uri,
            version,
            json!([
                {"range": {"start": {"line": 0, "character": 0}, "end": {"line": 0, "character": 0}}, "text": line},
            ]),
        );
        let h = c.request(
            "textDocument/hover",
            json!({"textDocument": {"uri": uri}, "position": pos(&now, "pick_place(glass", 2)}),
        );
        if h.get("error").is_some() {
            // Refused as content modified: allowed, never anything else.
            assert_eq!(h["error"]["code"], -32801, "{h}");
            continue;
        }
        let v = h["result"]["contents"]["value"].as_str().unwrap();
        assert!(
            v.contains("action pick_place(o: object, s: surface)"),
            "{v}"
        );
        assert_eq!(
            h["result"]["range"]["start"],
            pos(&now, "pick_place(glass", 0)
        );
    }
    assert_eq!(c.finish(), 0);
}
