//! Positions and located errors: byte ranges of the XML text to line and column.

use super::{Reader, NAMESPACE};
use crate::description::spec::Spanned;
use crate::error::{Error, Pos};
use roxmltree::Node;
use serde_saphyr::Location;
use std::ops::Range;

// Locations

/// A serde-saphyr location (1-based line and column, length in characters).
fn make_location(line: u64, column: u64, len: u64) -> Location {
    // `Location` has no public constructor with a position, but deserializes from
    // its fields.
    serde_json::from_value(serde_json::json!({
        "line": line,
        "column": column,
        "span": {"offset": 0, "len": len, "byte_info": [0, len]},
    }))
    .unwrap_or(Location::UNKNOWN)
}

impl<'a, 'i> Reader<'a, 'i> {
    pub(super) fn pos(&self, range: &Range<usize>) -> Pos {
        let start = range.start.min(self.text.len());
        let line = match self.line_starts.binary_search(&start) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let ls = self.line_starts[line];
        let col = self
            .text
            .get(ls..start)
            .map(|s| s.chars().count())
            .unwrap_or(0)
            + 1;
        let end = range.end.clamp(start, self.text.len());
        let len = self
            .text
            .get(start..end)
            .map(|s| s.chars().count())
            .unwrap_or(1)
            .max(1);
        Pos {
            line: line as u64 + 1,
            column: col as u64,
            len: len as u64,
        }
    }

    pub(super) fn loc(&self, range: &Range<usize>) -> Location {
        let p = self.pos(range);
        make_location(p.line, p.column, p.len)
    }

    pub(super) fn spanned<T>(&self, v: T, range: &Range<usize>) -> Spanned<T> {
        let l = self.loc(range);
        Spanned::new(v, l, l)
    }

    pub(super) fn err(
        &self,
        range: &Range<usize>,
        element: impl Into<String>,
        msg: impl Into<String>,
        help: Option<String>,
    ) -> Error {
        self.src.diag(self.pos(range), element, msg, help)
    }

    /// The range of an element's tag name (after `<`).
    pub(super) fn tag_range(&self, n: &Node) -> Range<usize> {
        let start = n.range().start + 1;
        let len = self
            .text
            .get(start..)
            .map(|s| {
                s.find(|c: char| c.is_whitespace() || c == '>' || c == '/')
                    .unwrap_or(s.len())
            })
            .unwrap_or(0);
        start..start + len
    }

    pub(super) fn describe(&self, n: &Node) -> String {
        let tag = n.tag_name().name();
        let prefix = if n.tag_name().namespace() == Some(NAMESPACE) {
            "compound:"
        } else {
            ""
        };
        match n.attribute("name") {
            Some(name) => format!("{prefix}{tag} '{name}'"),
            None => format!("<{prefix}{tag}>"),
        }
    }
}
