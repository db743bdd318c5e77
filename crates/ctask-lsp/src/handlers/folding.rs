//! `textDocument/foldingRange`: line ranges from the item structure.

use ctask_ide::{Analysis, FoldKind};
use lsp_types as lsp;

pub fn folding_ranges(a: &Analysis) -> Vec<lsp::FoldingRange> {
    ctask_ide::folding_ranges(a)
        .into_iter()
        .map(|f| lsp::FoldingRange {
            start_line: f.start_line,
            end_line: f.end_line,
            kind: match f.kind {
                FoldKind::Region => Some(lsp::FoldingRangeKind::Region),
                FoldKind::Imports => Some(lsp::FoldingRangeKind::Imports),
                FoldKind::Comment => Some(lsp::FoldingRangeKind::Comment),
            },
            ..Default::default()
        })
        .collect()
}
