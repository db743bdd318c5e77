//! The one error every renderer returns: either the input cannot be drawn (a document that
//! reads as JSON but holds something no picture can show) or the drawing itself failed.

use std::fmt;

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RenderError {
    /// What is wrong with the input, in words that name the part of the document.
    Input(String),
    /// The drawing backend refused an element; a bug, reported rather than unwrapped.
    Draw(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Input(m) => write!(f, "{m}"),
            RenderError::Draw(m) => write!(f, "drawing failed: {m}"),
        }
    }
}

impl std::error::Error for RenderError {}

impl RenderError {
    pub(crate) fn input(m: impl Into<String>) -> Self {
        RenderError::Input(m.into())
    }
}

/// plotters reports its errors as boxed errors of its backend; they all become `Draw`.
impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for RenderError
{
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        RenderError::Draw(e.to_string())
    }
}
