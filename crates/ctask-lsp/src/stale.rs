//! Answers from the last finished analysis while a newer version of the document is being
//! checked. A query's positions are mapped from the current text back to the analysed one
//! through the edits made since, and the positions of its result forward again; a query
//! whose position, or a result whose range, lies in text edited since cannot be answered
//! from that analysis, and the request is refused as "content modified" (the editor asks
//! again).

use lsp_types as lsp;
use serde_json::Value;

use crate::documents::{Edit, Side, backward, forward, offset};
use ctask_syntax::SourceFile;

/// An older text, the current one and the edits between them.
pub struct Stale<'a> {
    pub old: &'a SourceFile,
    pub new: &'a SourceFile,
    pub edits: &'a [Edit],
}

impl Stale<'_> {
    fn to_old(&self, p: lsp::Position) -> Option<lsp::Position> {
        let o = backward(self.edits, offset(&self.new.text, p))?;
        let q = self.old.position_utf16(o);
        Some(lsp::Position {
            line: q.line,
            character: q.character,
        })
    }

    fn to_new(&self, p: lsp::Position, side: Side) -> Option<lsp::Position> {
        // Results are many (an outline of a large file), so the line index finds them.
        let o = self.old.offset_utf16(ctask_syntax::Position {
            line: p.line,
            character: p.character,
        });
        let o = forward(self.edits, o, side)?;
        let q = self.new.position_utf16(o);
        Some(lsp::Position {
            line: q.line,
            character: q.character,
        })
    }

    fn line_to_new(&self, line: u32, side: Side) -> Option<u32> {
        let lines = self.old.line_count();
        let r = self
            .old
            .line_range((line as usize).min(lines.saturating_sub(1)));
        let o = match side {
            Side::Start => r.start,
            Side::End => r.end,
        };
        let o = forward(self.edits, o, side)?;
        Some(self.new.line_of(o) as u32)
    }

    /// Maps every position of request parameters (they are all in the document) to the
    /// analysed text; false when one lies in edited text.
    pub fn params_to_old(&self, v: &mut Value) -> bool {
        match v {
            Value::Object(m) => {
                if let Some(p) = as_position(m) {
                    return match self.to_old(p) {
                        Some(q) => {
                            set_position(m, q);
                            true
                        }
                        None => false,
                    };
                }
                m.values_mut().all(|x| self.params_to_old(x))
            }
            Value::Array(xs) => xs.iter_mut().all(|x| self.params_to_old(x)),
            _ => true,
        }
    }

    /// Maps every position of a result that is in the document `doc` to the current text:
    /// positions under an object naming another `uri`, or under another URI's key of a
    /// workspace edit's `changes`, are left alone. False when one lies in edited text.
    pub fn result_to_new(&self, v: &mut Value, doc: &str) -> bool {
        self.walk(v, doc, true, Side::Start)
    }

    fn walk(&self, v: &mut Value, doc: &str, mine: bool, side: Side) -> bool {
        match v {
            Value::Object(m) => {
                let mine = match m.get("uri").or_else(|| m.get("targetUri")) {
                    Some(Value::String(u)) => u == doc,
                    _ => mine,
                };
                if let Some(p) = as_position(m) {
                    if !mine {
                        return true;
                    }
                    return match self.to_new(p, side) {
                        Some(q) => {
                            set_position(m, q);
                            true
                        }
                        None => false,
                    };
                }
                if mine
                    && let (Some(s), Some(e)) = (
                        m.get("startLine").and_then(Value::as_u64),
                        m.get("endLine").and_then(Value::as_u64),
                    )
                {
                    // A folding range: lines, not positions.
                    let (Some(s), Some(e)) = (
                        self.line_to_new(s as u32, Side::Start),
                        self.line_to_new(e as u32, Side::End),
                    ) else {
                        return false;
                    };
                    m.insert("startLine".into(), s.into());
                    m.insert("endLine".into(), e.into());
                    m.remove("startCharacter");
                    m.remove("endCharacter");
                    return true;
                }
                for (k, x) in m.iter_mut() {
                    let side = match k.as_str() {
                        "end" => Side::End,
                        _ => Side::Start,
                    };
                    // `changes` of a workspace edit: edits by URI.
                    let ok = if k == "changes"
                        && let Value::Object(by_uri) = x
                    {
                        by_uri
                            .iter_mut()
                            .all(|(u, edits)| self.walk(edits, doc, u == doc, Side::Start))
                    } else {
                        self.walk(x, doc, mine, side)
                    };
                    if !ok {
                        return false;
                    }
                }
                true
            }
            Value::Array(xs) => xs.iter_mut().all(|x| self.walk(x, doc, mine, side)),
            _ => true,
        }
    }
}

fn as_position(m: &serde_json::Map<String, Value>) -> Option<lsp::Position> {
    if m.len() != 2 {
        return None;
    }
    Some(lsp::Position {
        line: u32::try_from(m.get("line")?.as_u64()?).ok()?,
        character: u32::try_from(m.get("character")?.as_u64()?).ok()?,
    })
}

fn set_position(m: &mut serde_json::Map<String, Value>, p: lsp::Position) {
    m.insert("line".into(), p.line.into());
    m.insert("character".into(), p.character.into());
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn positions_map_back_for_the_query_and_forward_for_the_answer() {
        let old = SourceFile::new("/x.ctask", "action a(o: object) = hand open\nb(x)\n");
        // A line went in at the top, and `b` became `bb`.
        let new = SourceFile::new(
            "/x.ctask",
            "// new\naction a(o: object) = hand open\nbb(x)\n",
        );
        let edits = [
            Edit {
                start: 0,
                end: 0,
                len: 7,
            },
            Edit {
                start: 39,
                end: 40,
                len: 2,
            },
        ];
        let s = Stale {
            old: &old,
            new: &new,
            edits: &edits,
        };
        let mut p = json!({"textDocument": {"uri": "file:///x.ctask"}, "position": {"line": 1, "character": 7}});
        assert!(s.params_to_old(&mut p));
        assert_eq!(p["position"], json!({"line": 0, "character": 7}));
        // The cursor inside the replaced `bb`.
        let mut p = json!({"position": {"line": 2, "character": 1}});
        assert!(!s.params_to_old(&mut p));

        let range = |l0: u32, c0: u32, l1: u32, c1: u32| json!({"start": {"line": l0, "character": c0}, "end": {"line": l1, "character": c1}});
        let mut r = json!([
            {"uri": "file:///x.ctask", "range": range(0, 7, 0, 8)},
            {"uri": "file:///other.ctask", "range": range(0, 7, 0, 8)},
        ]);
        assert!(s.result_to_new(&mut r, "file:///x.ctask"));
        assert_eq!(r[0]["range"], range(1, 7, 1, 8));
        assert_eq!(
            r[1]["range"],
            range(0, 7, 0, 8),
            "another file is left alone"
        );
        // A workspace edit's changes by URI, and folding ranges by line.
        let mut r =
            json!({"changes": {"file:///x.ctask": [{"range": range(0, 0, 0, 6), "newText": "x"}]}});
        assert!(s.result_to_new(&mut r, "file:///x.ctask"));
        assert_eq!(
            r["changes"]["file:///x.ctask"][0]["range"],
            range(1, 0, 1, 6)
        );
        let mut r = json!([{"startLine": 0, "endLine": 0}]);
        assert!(s.result_to_new(&mut r, "file:///x.ctask"));
        assert_eq!(r[0], json!({"startLine": 1, "endLine": 1}));
        // A result about the replaced `b` cannot be mapped.
        let mut r = json!({"range": range(1, 0, 1, 1)});
        assert!(!s.result_to_new(&mut r, "file:///x.ctask"));
    }
}
