//! Conversions between the analyses' plain data (byte spans, diagnostics) and LSP types.

use std::str::FromStr;

use ctask_ide::{Analysis, MAIN};
use ctask_syntax::{Diagnostic, FileId, Severity, SourceFile, SourceMap, Span};
use lsp_types as lsp;

/// The LSP range of a span of `file`.
pub fn range(file: &SourceFile, span: Span) -> lsp::Range {
    let a = file.position_utf16(span.start as usize);
    let b = file.position_utf16(span.end as usize);
    lsp::Range {
        start: lsp::Position {
            line: a.line,
            character: a.character,
        },
        end: lsp::Position {
            line: b.line,
            character: b.character,
        },
    }
}

/// The byte offset of an LSP position in the analysed file (clamped into the text).
pub fn offset(a: &Analysis, pos: lsp::Position) -> usize {
    crate::documents::offset(&a.sources.get(MAIN).text, pos)
}

/// The file path a `file:` URI names (percent-decoded); other URIs are kept as they are,
/// so that an unsaved buffer still gets a stable name.
pub fn uri_to_path(uri: &lsp::Uri) -> String {
    let s = uri.as_str();
    let Some(rest) = s.strip_prefix("file://") else {
        return s.to_string();
    };
    // `file://host/path`: only the local host is meaningful here.
    let path = match rest.find('/') {
        Some(i) => &rest[i..],
        None => rest,
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && let (Some(h), Some(l)) = (
                bytes.get(i + 1).and_then(|c| (*c as char).to_digit(16)),
                bytes.get(i + 2).and_then(|c| (*c as char).to_digit(16)),
            )
        {
            out.push((h * 16 + l) as u8);
            i += 3;
            continue;
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The `file:` URI of a path (absolute paths only; others are taken as they are).
pub fn path_to_uri(path: &str) -> Option<lsp::Uri> {
    if !path.starts_with('/') {
        return lsp::Uri::from_str(path).ok();
    }
    let mut s = String::from("file://");
    for b in path.bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    lsp::Uri::from_str(&s).ok()
}

/// The URI of a file of the analysis: the document's own for the analysed file.
pub fn file_uri(sources: &SourceMap, doc: &lsp::Uri, file: FileId) -> Option<lsp::Uri> {
    if file == MAIN {
        Some(doc.clone())
    } else {
        path_to_uri(&sources.get(file).path)
    }
}

/// Where `span` is, in the document `doc` for the analysed file.
pub fn location(sources: &SourceMap, doc: &lsp::Uri, span: Span) -> Option<lsp::Location> {
    Some(lsp::Location {
        uri: file_uri(sources, doc, span.file)?,
        range: range(sources.get(span.file), span),
    })
}

/// An LSP diagnostic: the code, the severity, source `ctask`, the message with the hint
/// after it, and the secondary labels as related information.
pub fn diagnostic(sources: &SourceMap, doc: &lsp::Uri, d: &Diagnostic) -> lsp::Diagnostic {
    let file = sources.get(d.span.file);
    let severity = match d.severity {
        Severity::Error => lsp::DiagnosticSeverity::ERROR,
        Severity::Warning => lsp::DiagnosticSeverity::WARNING,
        Severity::Note => lsp::DiagnosticSeverity::INFORMATION,
    };
    let related: Vec<lsp::DiagnosticRelatedInformation> = d
        .labels
        .iter()
        .filter_map(|l| {
            Some(lsp::DiagnosticRelatedInformation {
                location: location(sources, doc, l.span)?,
                message: l.message.clone(),
            })
        })
        .collect();
    let message = match &d.hint {
        Some(h) => format!("{}\nhint: {h}", d.message),
        None => d.message.clone(),
    };
    lsp::Diagnostic {
        range: range(file, d.span),
        severity: Some(severity),
        code: Some(lsp::NumberOrString::String(d.code.to_string())),
        code_description: None,
        source: Some("ctask".to_string()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        tags: None,
        data: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_round_trip_with_escapes() {
        let u = path_to_uri("/tmp/a b/é.ctask").unwrap();
        assert_eq!(u.as_str(), "file:///tmp/a%20b/%C3%A9.ctask");
        assert_eq!(uri_to_path(&u), "/tmp/a b/é.ctask");
        let u = lsp::Uri::from_str("untitled:Untitled-1").unwrap();
        assert_eq!(uri_to_path(&u), "untitled:Untitled-1");
    }
}
