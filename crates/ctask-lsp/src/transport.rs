//! The JSON-RPC transport: `Content-Length` framing over a byte stream, on two threads.
//!
//! lsp-server's own stdio transport ends its reader on the first malformed message, which
//! would end the server; an editor (or a person typing into a pipe) must not be able to do
//! that. This reader resynchronises on garbage headers, answers a body that is not JSON with
//! a ParseError (id `null`) and a JSON value that is not a message with an InvalidRequest,
//! and keeps reading. It feeds an ordinary [`lsp_server::Connection`].

use std::io::{self, BufRead, Read, Write};
use std::thread;

use crossbeam_channel::{Receiver, Sender, select};
use lsp_server::{Connection, ErrorCode, Message};
use serde_json::{Value, json};

/// A body larger than this is read and dropped: no `.ctask` file comes near it (sources are
/// capped at 64 MiB), and it bounds the reader's memory.
const MAX_BODY: usize = 128 << 20;
/// A header line longer than this is garbage.
const MAX_HEADER_LINE: usize = 8 << 10;

/// The two transport threads; join them after the connection is dropped.
#[derive(Debug)]
pub struct Threads {
    reader: thread::JoinHandle<()>,
    writer: thread::JoinHandle<io::Result<()>>,
}

impl Threads {
    /// Waits for the writer to flush what is queued. The reader is left alone: it may be
    /// blocked on a stdin that never closes, and the process ends anyway.
    pub fn join_writer(self) -> io::Result<()> {
        drop(self.reader);
        self.writer
            .join()
            .unwrap_or_else(|_| Err(io::Error::other("the writer thread panicked")))
    }
}

/// Starts the reader and writer threads over `input` and `output`.
pub fn connect<R, W>(input: R, output: W) -> (Connection, Threads)
where
    R: BufRead + Send + 'static,
    W: Write + Send + 'static,
{
    let (to_server, from_client) = crossbeam_channel::bounded::<Message>(0);
    let (to_client, from_server) = crossbeam_channel::unbounded::<Message>();
    let (raw_tx, raw_rx) = crossbeam_channel::unbounded::<Value>();
    let reader = thread::Builder::new()
        .name("lsp-reader".into())
        .spawn(move || read_loop(input, to_server, raw_tx))
        .expect("spawning a thread succeeds unless the process is out of resources");
    let writer = thread::Builder::new()
        .name("lsp-writer".into())
        .spawn(move || write_loop(output, from_server, raw_rx))
        .expect("spawning a thread succeeds unless the process is out of resources");
    (
        Connection {
            sender: to_client,
            receiver: from_client,
        },
        Threads { reader, writer },
    )
}

/// What one framed read produced.
#[derive(Debug, PartialEq)]
enum Frame {
    Body(Vec<u8>),
    /// A body was too large and was skipped.
    Skipped,
    Eof,
}

fn read_loop<R: BufRead>(mut input: R, to_server: Sender<Message>, raw: Sender<Value>) {
    loop {
        let body = match read_frame(&mut input) {
            Ok(Frame::Body(b)) => b,
            Ok(Frame::Skipped) => continue,
            Ok(Frame::Eof) | Err(_) => return,
        };
        match classify(&body) {
            Ok(msg) => {
                if to_server.send(msg).is_err() {
                    return;
                }
            }
            Err(reply) => {
                if raw.send(reply).is_err() {
                    return;
                }
            }
        }
    }
}

/// A message, or the error response to send for a body that is not one.
fn classify(body: &[u8]) -> Result<Message, Value> {
    let value: Value = match serde_json::from_slice(body) {
        Ok(v) => v,
        Err(e) => {
            return Err(error_reply(
                Value::Null,
                ErrorCode::ParseError,
                &format!("the message is not JSON: {e}"),
            ));
        }
    };
    let is_object = value.is_object();
    let id = value.get("id").cloned().unwrap_or(Value::Null);
    match serde_json::from_value::<Message>(value) {
        Ok(m) if is_object => Ok(m),
        _ => {
            // Only numbers and strings are ids; anything else cannot be echoed back.
            let id = match id {
                Value::Number(_) | Value::String(_) => id,
                _ => Value::Null,
            };
            Err(error_reply(
                id,
                ErrorCode::InvalidRequest,
                "the message is not a JSON-RPC request, response or notification",
            ))
        }
    }
}

fn error_reply(id: Value, code: ErrorCode, message: &str) -> Value {
    json!({"jsonrpc": "2.0", "id": id, "error": {"code": code as i32, "message": message}})
}

/// Reads headers up to an empty line, then the body. Lines that are not `Name: value`
/// headers are skipped, an empty line before any valid `Content-Length` starts over, and a
/// `Content-Length:` header counts wherever it starts in its line: a message whose length
/// could not be read (`abc`, `-5`, `12abc`, a misspelt name) leaves its body unread, and
/// clients send no line break after a body, so the next message's header follows that body
/// on the same line. Garbage thus costs only the message it hits.
fn read_frame<R: BufRead>(input: &mut R) -> io::Result<Frame> {
    let mut length: Option<usize> = None;
    let mut line = Vec::new();
    loop {
        line.clear();
        let n = read_line_capped(input, &mut line)?;
        if n == 0 {
            return Ok(Frame::Eof);
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end_matches(['\r', '\n']);
        if text.is_empty() {
            if let Some(len) = length {
                return read_body(input, len);
            }
            continue;
        }
        if let Some(value) = content_length(text) {
            // A header that cannot be read spoils the message: its body is skipped as
            // garbage up to the next `Content-Length:`.
            length = value.trim().parse().ok();
        }
    }
}

/// The value of the last `Content-Length:` header in `line` (a header runs to the end of its
/// line, so only the last one can be whole), matched without regard to case.
fn content_length(line: &str) -> Option<&str> {
    const NAME: &[u8] = b"content-length:";
    let bytes = line.as_bytes();
    let at = bytes
        .windows(NAME.len())
        .rposition(|w| w.eq_ignore_ascii_case(NAME))?;
    // `NAME` is ASCII, so `at + NAME.len()` is a character boundary.
    Some(&line[at + NAME.len()..])
}

/// Reads one line (with its `\n`), keeping at most the last [`MAX_HEADER_LINE`] bytes of
/// it: a header that follows an unread body on its line is at the line's end.
fn read_line_capped<R: BufRead>(input: &mut R, out: &mut Vec<u8>) -> io::Result<usize> {
    let mut total = 0;
    loop {
        let buf = match input.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if buf.is_empty() {
            return Ok(total);
        }
        let (used, done) = match buf.iter().position(|&b| b == b'\n') {
            Some(i) => (i + 1, true),
            None => (buf.len(), false),
        };
        out.extend_from_slice(&buf[..used]);
        if out.len() > 2 * MAX_HEADER_LINE {
            out.drain(..out.len() - MAX_HEADER_LINE);
        }
        input.consume(used);
        total += used;
        if done {
            if out.len() > MAX_HEADER_LINE {
                out.drain(..out.len() - MAX_HEADER_LINE);
            }
            return Ok(total);
        }
    }
}

fn read_body<R: BufRead>(input: &mut R, len: usize) -> io::Result<Frame> {
    if len > MAX_BODY {
        let skipped = io::copy(&mut input.take(len as u64), &mut io::sink())?;
        return Ok(if skipped < len as u64 {
            Frame::Eof
        } else {
            Frame::Skipped
        });
    }
    let mut body = vec![0u8; len];
    match input.read_exact(&mut body) {
        Ok(()) => Ok(Frame::Body(body)),
        Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => Ok(Frame::Eof),
        Err(e) => Err(e),
    }
}

fn write_loop<W: Write>(
    mut out: W,
    messages: Receiver<Message>,
    raw: Receiver<Value>,
) -> io::Result<()> {
    let mut raw_open = true;
    loop {
        let text = if raw_open {
            select! {
                recv(messages) -> m => match m {
                    Ok(m) => message_text(&m)?,
                    Err(_) => return Ok(()),
                },
                recv(raw) -> v => match v {
                    Ok(v) => v.to_string(),
                    Err(_) => {
                        raw_open = false;
                        continue;
                    }
                },
            }
        } else {
            match messages.recv() {
                Ok(m) => message_text(&m)?,
                Err(_) => return Ok(()),
            }
        };
        write!(out, "Content-Length: {}\r\n\r\n", text.len())?;
        out.write_all(text.as_bytes())?;
        out.flush()?;
    }
}

/// The JSON text of a message, as lsp-server would write it.
fn message_text(m: &Message) -> io::Result<String> {
    let mut buf = Vec::new();
    m.write(&mut buf)?;
    // `Message::write` frames the text; keep only the body.
    let start = buf
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .map_or(0, |i| i + 4);
    String::from_utf8(buf.split_off(start)).map_err(io::Error::other)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(input: &str) -> Vec<Frame> {
        let mut r = io::Cursor::new(input.as_bytes().to_vec());
        let mut out = Vec::new();
        loop {
            let f = read_frame(&mut r).unwrap();
            if f == Frame::Eof {
                return out;
            }
            out.push(f);
        }
    }

    #[test]
    fn resyncs_after_garbage_headers() {
        let f = frames(
            "garbage\r\n\r\nContent-Length: 2\r\n\r\n{}Content-Type: x\r\ncontent-length:3\n\n[1]",
        );
        assert_eq!(
            f,
            vec![Frame::Body(b"{}".to_vec()), Frame::Body(b"[1]".to_vec())]
        );
    }

    /// After each kind of header whose length cannot be read, the bad message's body runs
    /// into the next header (no line break after a body, as clients send it); the 20
    /// well-formed messages after it all arrive.
    #[test]
    fn bad_headers_cost_only_their_own_message() {
        let good = |i: usize| {
            let body = format!(r#"{{"jsonrpc":"2.0","id":{i},"method":"shutdown"}}"#);
            format!("Content-Length: {}\r\n\r\n{body}", body.len())
        };
        let body = r#"{"jsonrpc":"2.0","id":0,"method":"x","params":{"a":"b: c"}}"#;
        for bad in [
            "Content-Length: abc",
            "Content-Length: -5",
            "Content-Length: 12abc",
            "Content-Lenght: 60",
            "Content-Length:",
            "Content-Type: application/json",
        ] {
            let mut input = format!("{bad}\r\n\r\n{body}");
            for i in 1..=20 {
                input.push_str(&good(i));
            }
            let f = frames(&input);
            assert_eq!(f.len(), 20, "after `{bad}`: {f:?}");
            for (i, frame) in f.iter().enumerate() {
                let Frame::Body(b) = frame else {
                    panic!("after `{bad}`: {frame:?}")
                };
                let v: Value = serde_json::from_slice(b).unwrap();
                assert_eq!(v["id"], i + 1, "after `{bad}`");
            }
        }
    }

    #[test]
    fn a_header_after_a_long_unread_body_is_found() {
        let garbage = "x".repeat(5 * MAX_HEADER_LINE);
        let f = frames(&format!(
            "Content-Length: nope\r\n\r\n{garbage}Content-Length: 2\r\n\r\n{{}}"
        ));
        assert_eq!(f, vec![Frame::Body(b"{}".to_vec())]);
    }

    #[test]
    fn a_truncated_body_is_the_end() {
        assert_eq!(frames("Content-Length: 10\r\n\r\n{}"), vec![]);
    }

    #[test]
    fn bodies_that_are_not_messages_get_error_replies() {
        let e = classify(b"{not json").unwrap_err();
        assert_eq!(e["error"]["code"], -32700);
        assert_eq!(e["id"], Value::Null);
        let e = classify(br#"{"jsonrpc":"2.0","id":7}"#).unwrap_err();
        assert_eq!(e["error"]["code"], -32600);
        assert_eq!(e["id"], 7);
        let e = classify(b"[1, 2]").unwrap_err();
        assert_eq!(e["error"]["code"], -32600);
        assert!(classify(br#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#).is_ok());
    }
}
