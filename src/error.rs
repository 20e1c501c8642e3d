//! Errors. Every error says what is wrong, where (file, line and column, or the
//! element by name, or the configuration), and what to do about it.

use std::fmt;
use std::path::PathBuf;

/// A position in a source file (1-based line and column; 0 when unknown).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Pos {
    /// 1-based line, 0 if unknown.
    pub line: u64,
    /// 1-based column, 0 if unknown.
    pub column: u64,
    /// Length of the marked text in characters (at least 1 when known).
    pub len: u64,
}

impl Pos {
    /// From a serde-saphyr location.
    pub fn from_location(loc: &serde_saphyr::Location) -> Pos {
        Pos {
            line: loc.line(),
            column: loc.column(),
            len: loc.span().len().max(1),
        }
    }

    /// Whether the position is known.
    pub fn is_known(&self) -> bool {
        self.line > 0
    }
}

/// An error in a model or scenario file, located in the source.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// File name as given by the user (or `<string>`).
    pub file: String,
    /// Position in the file.
    pub pos: Pos,
    /// The element concerned, e.g. `joint 'j3'` (may be empty).
    pub element: String,
    /// What is wrong.
    pub message: String,
    /// What would fix it.
    pub help: Option<String>,
    /// The source line, for the excerpt.
    pub source_line: Option<String>,
}

/// Source lines longer than twice this many characters are shown as a window of
/// this many characters around the error.
const EXCERPT_HALF: usize = 100;

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.element.is_empty() {
            writeln!(f, "error: {}", self.message)?;
        } else {
            writeln!(f, "error: {}: {}", self.element, self.message)?;
        }
        if self.pos.is_known() {
            writeln!(
                f,
                "  --> {}:{}:{}",
                self.file, self.pos.line, self.pos.column
            )?;
            if let Some(src) = &self.source_line {
                let num = self.pos.line.to_string();
                let pad = " ".repeat(num.len());
                writeln!(f, "{pad} |")?;
                let col = (self.pos.column.max(1) - 1) as usize;
                // A long line is cut to a window around the column.
                let n = src.chars().count();
                let (start, end) = if n > 2 * EXCERPT_HALF {
                    let s = col.saturating_sub(EXCERPT_HALF / 2).min(n - EXCERPT_HALF);
                    (s, (s + EXCERPT_HALF).min(n))
                } else {
                    (0, n)
                };
                let shown: String = src.chars().skip(start).take(end - start).collect();
                let (pre, post) = (
                    if start > 0 { "…" } else { "" },
                    if end < n { "…" } else { "" },
                );
                writeln!(f, "{num} | {pre}{shown}{post}")?;
                let lead: String = pre
                    .chars()
                    .map(|_| ' ')
                    .chain(shown.chars().take(col.saturating_sub(start)).map(|c| {
                        if c == '\t' {
                            '\t'
                        } else {
                            ' '
                        }
                    }))
                    .collect();
                let width = (self.pos.len.max(1) as usize).min(end.saturating_sub(col).max(1));
                write!(f, "{pad} | {lead}{}", "^".repeat(width))?;
                if self.help.is_some() {
                    writeln!(f)?;
                }
            }
        } else {
            write!(f, "  --> {}", self.file)?;
            if self.help.is_some() {
                writeln!(f)?;
            }
        }
        match &self.help {
            Some(h) => write!(f, "help: {h}"),
            None => Ok(()),
        }
    }
}

/// The crate's error type.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A model or scenario file is malformed or inconsistent.
    #[error("{0}")]
    Model(Box<Diagnostic>),
    /// A numerical method failed (no convergence, singular matrix, ...).
    #[error("{0}")]
    Numerical(Box<NumericalError>),
}

/// A numerical failure, with the configuration at which it happened.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericalError {
    /// What failed (e.g. `assembly`, `forward kinematics`).
    pub what: String,
    /// The reason.
    pub message: String,
    /// Coordinate names and values at the failure (may be empty).
    pub configuration: Vec<(String, f64)>,
    /// What to try.
    pub help: Option<String>,
}

impl fmt::Display for NumericalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "error: {}: {}", self.what, self.message)?;
        if !self.configuration.is_empty() {
            let parts: Vec<String> = self
                .configuration
                .iter()
                .map(|(n, v)| format!("{n} = {v:.9}"))
                .collect();
            writeln!(f, "  at configuration: {}", parts.join(", "))?;
        }
        if let Some(h) = &self.help {
            write!(f, "help: {h}")?;
        }
        Ok(())
    }
}

/// Result alias.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// A numerical error.
    pub fn numerical(
        what: impl Into<String>,
        message: impl Into<String>,
        configuration: Vec<(String, f64)>,
        help: Option<String>,
    ) -> Error {
        Error::Numerical(Box::new(NumericalError {
            what: what.into(),
            message: message.into(),
            configuration,
            help,
        }))
    }

    /// The diagnostic, if this is a model-file error.
    pub fn diagnostic(&self) -> Option<&Diagnostic> {
        match self {
            Error::Model(d) => Some(d),
            _ => None,
        }
    }
}

/// Source text with its file name, used to build located diagnostics.
#[derive(Debug, Clone)]
pub struct Source {
    /// File name as shown to the user.
    pub name: String,
    /// The text.
    pub text: String,
}

impl Source {
    /// A diagnostic at `pos`.
    pub fn diag(
        &self,
        pos: Pos,
        element: impl Into<String>,
        message: impl Into<String>,
        help: Option<String>,
    ) -> Error {
        let source_line = if pos.is_known() {
            self.text
                .lines()
                .nth((pos.line - 1) as usize)
                .map(|s| s.to_string())
        } else {
            None
        };
        Error::Model(Box::new(Diagnostic {
            file: self.name.clone(),
            pos,
            element: element.into(),
            message: message.into(),
            help,
            source_line,
        }))
    }
}

/// At most `max` characters of `s`, with `…` when cut (user text echoed in a
/// message).
pub fn excerpt(s: &str, max: usize) -> String {
    match s.char_indices().nth(max) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    }
}

/// The closest candidate to `name` by edit distance, for "did you mean" hints.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = levenshtein(&name.to_lowercase(), &c.to_lowercase());
        let limit = (name.chars().count().max(c.chars().count()) / 3).max(1) + 1;
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c.to_string())
}

fn levenshtein(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        assert_eq!(
            did_you_mean("bom", ["boom", "stick", "bucket"]),
            Some("boom".into())
        );
        assert_eq!(did_you_mean("xyz", ["boom", "stick"]), None);
        assert_eq!(levenshtein("kitten", "sitting"), 3);
    }
}
