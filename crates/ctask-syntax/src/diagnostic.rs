//! Diagnostics as plain data. Rendering lives in the front ends (CLI, editor server).

use crate::span::Span;

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Severity {
    Error,
    Warning,
    Note,
}

impl Severity {
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Note => "note",
        }
    }
}

/// A secondary location with its own message ("first defined here").
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Label {
    pub span: Span,
    pub message: String,
}

/// One replacement of a span of text by another text (an insertion when the span is empty).
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Edit {
    pub span: Span,
    pub text: String,
}

/// A change that resolves a diagnostic, as data, so that an editor can apply it without
/// reading the message: a title for the menu and the edits, which never overlap.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Fix {
    pub title: String,
    pub edits: Vec<Edit>,
}

/// One finding about the input: a stable code, a severity, a message, the primary span,
/// secondary labels, an optional hint and the fixes that resolve it.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Diagnostic {
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
    pub span: Span,
    pub labels: Vec<Label>,
    pub hint: Option<String>,
    pub fixes: Vec<Fix>,
}

/// The longest message, label or hint a diagnostic keeps, in bytes: names are quoted in
/// messages, and a program may name things with tens of kilobytes.
pub const MAX_MESSAGE: usize = 1000;

/// `text` cut to at most [`MAX_MESSAGE`] bytes (at a character boundary), with `…` where it
/// was cut.
fn clip_text(text: &mut String) {
    if text.len() <= MAX_MESSAGE {
        return;
    }
    let mut at = MAX_MESSAGE;
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    text.truncate(at);
    text.push('…');
}

impl Diagnostic {
    /// The diagnostic with its message, labels and hint cut to [`MAX_MESSAGE`] bytes each.
    pub fn clipped(mut self) -> Self {
        clip_text(&mut self.message);
        for l in &mut self.labels {
            clip_text(&mut l.message);
        }
        if let Some(h) = &mut self.hint {
            clip_text(h);
        }
        self
    }

    pub fn new(
        severity: Severity,
        code: &'static str,
        message: impl Into<String>,
        span: Span,
    ) -> Self {
        Diagnostic {
            code,
            severity,
            message: message.into(),
            span,
            labels: Vec::new(),
            hint: None,
            fixes: Vec::new(),
        }
    }

    pub fn error(code: &'static str, message: impl Into<String>, span: Span) -> Self {
        Self::new(Severity::Error, code, message, span)
    }

    pub fn warning(code: &'static str, message: impl Into<String>, span: Span) -> Self {
        Self::new(Severity::Warning, code, message, span)
    }

    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    /// A "did you mean" hint for the name at `span`, with replacing it as a fix.
    pub fn with_suggestion(mut self, span: Span, replacement: &str) -> Self {
        self.hint = Some(format!("did you mean `{replacement}`?"));
        self.with_fix(
            format!("Replace with `{replacement}`"),
            vec![Edit {
                span,
                text: replacement.to_string(),
            }],
        )
    }

    pub fn with_fix(mut self, title: impl Into<String>, edits: Vec<Edit>) -> Self {
        self.fixes.push(Fix {
            title: title.into(),
            edits,
        });
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// True when any diagnostic is an error.
pub fn has_errors(diags: &[Diagnostic]) -> bool {
    diags.iter().any(Diagnostic::is_error)
}
