//! Arithmetic expressions over named parameters.
//!
//! Any numeric field of a model file may be written as an expression such as
//! `sqrt(0.8275^2 + 0.5^2)` or `L3 / 2`. The grammar is
//!
//! ```text
//! expr   := term (('+' | '-') term)*
//! term   := unary (('*' | '/') unary)*
//! unary  := ('-' | '+') unary | power
//! power  := atom ('^' unary)?          (right associative: 2^3^2 = 2^9)
//! atom   := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
//! ```
//!
//! Functions: `sqrt`, `sin`, `cos`, `tan`, `asin`, `acos`, `atan`, `atan2(y, x)`,
//! `exp`, `ln`, `abs`, `min(a, b)`, `max(a, b)`; constant: `pi`.
//!
//! ```
//! use compound::description::expr::Expr;
//! let e = Expr::parse("sqrt(a^2 + b^2)").unwrap();
//! let v = e.eval(&|n: &str| match n { "a" => Some(3.0), "b" => Some(4.0), _ => None }).unwrap();
//! assert_eq!(v, 5.0);
//! ```

use std::fmt;

/// The deepest nesting of parentheses, calls, signs and powers an expression may
/// have (parsing and evaluation recurse once per level).
pub const MAX_EXPR_DEPTH: usize = 64;

/// The most nodes (numbers, names, operators, calls) an expression may have; this
/// also bounds the depth of the tree a flat sum `a + b + c + ...` builds.
pub const MAX_EXPR_NODES: usize = 1000;

/// An error in an expression, with the character offset where it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct ExprError {
    /// Byte offset into the expression text (0-based).
    pub offset: usize,
    /// What is wrong and how to fix it.
    pub message: String,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at character {}: {}", self.offset + 1, self.message)
    }
}

impl std::error::Error for ExprError {}

/// A parsed expression tree.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A literal number.
    Num(f64),
    /// A named parameter, with its offset in the source.
    Var(String, usize),
    /// Unary minus.
    Neg(Box<Expr>),
    /// A binary operation.
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// A function call, with its offset in the source.
    Call(Func, Vec<Expr>, usize),
}

/// Binary operators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

/// Built-in functions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Func {
    /// Square root.
    Sqrt,
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// Arc sine.
    Asin,
    /// Arc cosine.
    Acos,
    /// Arc tangent.
    Atan,
    /// Two-argument arc tangent `atan2(y, x)`.
    Atan2,
    /// Exponential.
    Exp,
    /// Natural logarithm.
    Ln,
    /// Absolute value.
    Abs,
    /// Minimum of two values.
    Min,
    /// Maximum of two values.
    Max,
}

impl Func {
    const ALL: [(&'static str, Func, usize); 13] = [
        ("sqrt", Func::Sqrt, 1),
        ("sin", Func::Sin, 1),
        ("cos", Func::Cos, 1),
        ("tan", Func::Tan, 1),
        ("asin", Func::Asin, 1),
        ("acos", Func::Acos, 1),
        ("atan", Func::Atan, 1),
        ("atan2", Func::Atan2, 2),
        ("exp", Func::Exp, 1),
        ("ln", Func::Ln, 1),
        ("abs", Func::Abs, 1),
        ("min", Func::Min, 2),
        ("max", Func::Max, 2),
    ];

    fn lookup(name: &str) -> Option<(Func, usize)> {
        Self::ALL
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|&(_, f, a)| (f, a))
    }

    fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, f, _)| *f == self)
            .map(|(n, _, _)| *n)
            .unwrap_or("?")
    }
}

struct Parser<'a> {
    src: &'a str,
    bytes: &'a [u8],
    pos: usize,
    /// Current nesting depth (see [`MAX_EXPR_DEPTH`]).
    depth: usize,
    /// Nodes built so far (see [`MAX_EXPR_NODES`]).
    nodes: usize,
}

impl<'a> Parser<'a> {
    fn err<T>(&self, offset: usize, message: impl Into<String>) -> Result<T, ExprError> {
        Err(ExprError {
            offset,
            message: message.into(),
        })
    }

    fn skip_ws(&mut self) {
        while self.pos < self.bytes.len() && self.bytes[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }

    /// The (possibly multi-byte) character at byte `pos`, for messages: a byte
    /// printed `as char` turns `π` into mojibake.
    fn char_at(&self, pos: usize) -> char {
        self.src
            .get(pos..)
            .and_then(|s| s.chars().next())
            .unwrap_or('\u{fffd}')
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_ws();
        self.bytes.get(self.pos).copied()
    }

    /// Enter one nesting level; refuses past [`MAX_EXPR_DEPTH`].
    fn enter(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_EXPR_DEPTH {
            return self.err(
                self.pos,
                format!("the expression is nested more than {MAX_EXPR_DEPTH} levels deep (parentheses, calls, signs or powers): simplify it or split it into parameters"),
            );
        }
        Ok(())
    }

    /// Count one node; refuses past [`MAX_EXPR_NODES`].
    fn node(&mut self, e: Expr) -> Result<Expr, ExprError> {
        self.nodes += 1;
        if self.nodes > MAX_EXPR_NODES {
            return self.err(
                self.pos,
                format!("the expression has more than {MAX_EXPR_NODES} numbers, names and operators: split it into parameters"),
            );
        }
        Ok(e)
    }

    fn expr(&mut self) -> Result<Expr, ExprError> {
        self.enter()?;
        let e = self.sum();
        self.depth -= 1;
        e
    }

    fn sum(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.term()?;
        while let Some(c) = self.peek() {
            let op = match c {
                b'+' => BinOp::Add,
                b'-' => BinOp::Sub,
                _ => break,
            };
            self.pos += 1;
            let rhs = self.term()?;
            lhs = self.node(Expr::Bin(op, Box::new(lhs), Box::new(rhs)))?;
        }
        Ok(lhs)
    }

    fn term(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.unary()?;
        while let Some(c) = self.peek() {
            let op = match c {
                b'*' => BinOp::Mul,
                b'/' => BinOp::Div,
                _ => break,
            };
            self.pos += 1;
            let rhs = self.unary()?;
            lhs = self.node(Expr::Bin(op, Box::new(lhs), Box::new(rhs)))?;
        }
        Ok(lhs)
    }

    /// A unary one nesting level down (after a sign or `^`).
    fn nested_unary(&mut self) -> Result<Expr, ExprError> {
        self.enter()?;
        let e = self.unary();
        self.depth -= 1;
        e
    }

    fn unary(&mut self) -> Result<Expr, ExprError> {
        match self.peek() {
            Some(b'-') => {
                self.pos += 1;
                let e = Expr::Neg(Box::new(self.nested_unary()?));
                self.node(e)
            }
            Some(b'+') => {
                self.pos += 1;
                self.nested_unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Expr, ExprError> {
        let base = self.atom()?;
        if self.peek() == Some(b'^') {
            self.pos += 1;
            let exp = self.nested_unary()?;
            return self.node(Expr::Bin(BinOp::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Expr, ExprError> {
        let start = {
            self.skip_ws();
            self.pos
        };
        match self.peek() {
            None => self.err(
                start,
                "expected a number, a name or '(' but the expression ends here",
            ),
            Some(b'(') => {
                self.pos += 1;
                let e = self.expr()?;
                if self.peek() != Some(b')') {
                    return self.err(
                        self.pos,
                        "expected ')' to close the '(' opened here".to_string()
                            + &format!(" (at character {})", start + 1),
                    );
                }
                self.pos += 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => self.number(start),
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => {
                while self.pos < self.bytes.len()
                    && (self.bytes[self.pos].is_ascii_alphanumeric()
                        || self.bytes[self.pos] == b'_')
                {
                    self.pos += 1;
                }
                let name = &self.src[start..self.pos];
                if self.peek() == Some(b'(') {
                    let Some((func, arity)) = Func::lookup(name) else {
                        let names: Vec<&str> = Func::ALL.iter().map(|(n, _, _)| *n).collect();
                        return self.err(
                            start,
                            format!(
                                "unknown function '{name}'; known functions: {}",
                                names.join(", ")
                            ),
                        );
                    };
                    self.pos += 1;
                    let mut args = vec![self.expr()?];
                    while self.peek() == Some(b',') {
                        self.pos += 1;
                        args.push(self.expr()?);
                    }
                    if self.peek() != Some(b')') {
                        return self.err(
                            self.pos,
                            format!("expected ')' or ',' in the call of '{name}'"),
                        );
                    }
                    self.pos += 1;
                    if args.len() != arity {
                        return self.err(
                            start,
                            format!(
                                "'{name}' takes {arity} argument(s) but {} were given",
                                args.len()
                            ),
                        );
                    }
                    self.node(Expr::Call(func, args, start))
                } else if name == "pi" {
                    self.node(Expr::Num(std::f64::consts::PI))
                } else {
                    self.node(Expr::Var(name.to_string(), start))
                }
            }
            Some(_) => {
                let c = self.char_at(start);
                self.err(start, format!("unexpected character '{c}'{}", pi_hint(c)))
            }
        }
    }

    fn number(&mut self, start: usize) -> Result<Expr, ExprError> {
        let b = self.bytes;
        let mut p = self.pos;
        while p < b.len() && (b[p].is_ascii_digit() || b[p] == b'.') {
            p += 1;
        }
        if p < b.len() && (b[p] == b'e' || b[p] == b'E') {
            let mut q = p + 1;
            if q < b.len() && (b[q] == b'+' || b[q] == b'-') {
                q += 1;
            }
            if q < b.len() && b[q].is_ascii_digit() {
                while q < b.len() && b[q].is_ascii_digit() {
                    q += 1;
                }
                p = q;
            }
        }
        let text = &self.src[start..p];
        self.pos = p;
        match text.parse::<f64>() {
            Ok(v) => self.node(Expr::Num(v)),
            Err(_) => self.err(start, format!("'{text}' is not a valid number")),
        }
    }
}

/// Prints the expression fully parenthesised, so that parsing the text gives an
/// expression of the same value: `Expr::parse(&e.to_string())` evaluates exactly
/// as `e` (property tested in tests/properties.rs).
impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expr::Num(v) if *v < 0.0 => write!(f, "(-{:?})", -v),
            Expr::Num(v) => write!(f, "{v:?}"),
            Expr::Var(n, _) => write!(f, "{n}"),
            Expr::Neg(a) => write!(f, "(-{a})"),
            Expr::Bin(op, a, b) => {
                let o = match op {
                    BinOp::Add => '+',
                    BinOp::Sub => '-',
                    BinOp::Mul => '*',
                    BinOp::Div => '/',
                    BinOp::Pow => '^',
                };
                write!(f, "({a} {o} {b})")
            }
            Expr::Call(func, args, _) => {
                write!(f, "{}(", func.name())?;
                for (i, a) in args.iter().enumerate() {
                    if i > 0 {
                        write!(f, ", ")?;
                    }
                    write!(f, "{a}")?;
                }
                write!(f, ")")
            }
        }
    }
}

/// Advice for a character that has an ASCII spelling in expressions.
fn pi_hint(c: char) -> &'static str {
    match c {
        'π' | 'Π' => " (write `pi` for π)",
        '−' | '–' => " (write `-` for minus)",
        '×' | '·' | '⋅' => " (write `*` for multiplication)",
        _ => "",
    }
}

impl Expr {
    /// Parse an expression. Refuses expressions nested deeper than
    /// [`MAX_EXPR_DEPTH`] or larger than [`MAX_EXPR_NODES`], so that parsing,
    /// evaluation and dropping the tree recurse a bounded number of times.
    pub fn parse(src: &str) -> Result<Expr, ExprError> {
        let mut p = Parser {
            src,
            bytes: src.as_bytes(),
            pos: 0,
            depth: 0,
            nodes: 0,
        };
        let e = p.expr()?;
        if p.peek().is_some() {
            let c = p.char_at(p.pos);
            return p.err(
                p.pos,
                format!(
                    "unexpected '{c}' after a complete expression (missing operator?){}",
                    pi_hint(c)
                ),
            );
        }
        Ok(e)
    }

    /// The names of the parameters this expression refers to, with their offsets.
    pub fn variables(&self, out: &mut Vec<(String, usize)>) {
        match self {
            Expr::Num(_) => {}
            Expr::Var(n, o) => out.push((n.clone(), *o)),
            Expr::Neg(a) => a.variables(out),
            Expr::Bin(_, a, b) => {
                a.variables(out);
                b.variables(out);
            }
            Expr::Call(_, args, _) => args.iter().for_each(|a| a.variables(out)),
        }
    }

    /// Evaluate with a parameter lookup. Errors on unknown names and on results that
    /// are not finite (division by zero, sqrt of a negative number, ...).
    pub fn eval(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<f64, ExprError> {
        let (v, off) = self.eval_inner(lookup)?;
        if !v.is_finite() {
            return Err(ExprError {
                offset: off,
                message: format!("the expression evaluates to {v}, which is not a finite number"),
            });
        }
        Ok(v)
    }

    fn eval_inner(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<(f64, usize), ExprError> {
        Ok(match self {
            Expr::Num(v) => (*v, 0),
            Expr::Var(n, o) => match lookup(n) {
                Some(v) => (v, *o),
                None => {
                    return Err(ExprError {
                        offset: *o,
                        message: format!("unknown parameter '{n}'; define it under `parameters:`"),
                    })
                }
            },
            Expr::Neg(a) => {
                let (v, o) = a.eval_inner(lookup)?;
                (-v, o)
            }
            Expr::Bin(op, a, b) => {
                let (x, o) = a.eval_inner(lookup)?;
                let (y, _) = b.eval_inner(lookup)?;
                let v = match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    BinOp::Mul => x * y,
                    BinOp::Div => {
                        if y == 0.0 {
                            return Err(ExprError {
                                offset: o,
                                message: "division by zero".into(),
                            });
                        }
                        x / y
                    }
                    BinOp::Pow => x.powf(y),
                };
                (v, o)
            }
            Expr::Call(f, args, o) => {
                let mut vals = [0.0; 2];
                for (i, a) in args.iter().enumerate().take(2) {
                    vals[i] = a.eval_inner(lookup)?.0;
                }
                let [x, y] = vals;
                let v = match f {
                    Func::Sqrt => x.sqrt(),
                    Func::Sin => x.sin(),
                    Func::Cos => x.cos(),
                    Func::Tan => x.tan(),
                    Func::Asin => x.asin(),
                    Func::Acos => x.acos(),
                    Func::Atan => x.atan(),
                    Func::Atan2 => x.atan2(y),
                    Func::Exp => x.exp(),
                    Func::Ln => x.ln(),
                    Func::Abs => x.abs(),
                    Func::Min => x.min(y),
                    Func::Max => x.max(y),
                };
                if !v.is_finite() {
                    return Err(ExprError {
                        offset: *o,
                        message: format!("{}({x}) is not a finite number", f.name()),
                    });
                }
                (v, *o)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(s: &str) -> Result<f64, ExprError> {
        Expr::parse(s)?.eval(&|n| match n {
            "a" => Some(2.0),
            "L_CD" => Some(1.5),
            _ => None,
        })
    }

    #[test]
    fn precedence_and_associativity() {
        assert_eq!(ev("1 + 2 * 3").unwrap(), 7.0);
        assert_eq!(ev("(1 + 2) * 3").unwrap(), 9.0);
        assert_eq!(ev("2^3^2").unwrap(), 512.0);
        assert_eq!(ev("-2^2").unwrap(), -4.0);
        assert_eq!(ev("8 / 4 / 2").unwrap(), 1.0);
        assert_eq!(ev("10 - 4 - 3").unwrap(), 3.0);
        assert_eq!(ev("1.5e2 + a").unwrap(), 152.0);
        assert_eq!(ev("2 * L_CD").unwrap(), 3.0);
        assert!((ev("atan2(1, 1) * 4 - pi").unwrap()).abs() < 1e-15);
        let lcd = ev("sqrt(0.8275^2 + 0.5^2)").unwrap();
        assert!((lcd - 0.966_828).abs() < 1e-6);
    }

    #[test]
    fn errors_have_positions() {
        let e = ev("1 + b").unwrap_err();
        assert_eq!(e.offset, 4);
        assert!(e.message.contains("unknown parameter 'b'"));
        let e = ev("1 + ").unwrap_err();
        assert_eq!(e.offset, 4);
        let e = ev("sqrt(-1)").unwrap_err();
        assert!(e.message.contains("not a finite"));
        let e = ev("foo(1)").unwrap_err();
        assert!(e.message.contains("unknown function 'foo'"));
        let e = ev("atan2(1)").unwrap_err();
        assert!(e.message.contains("takes 2 argument"));
        let e = ev("(1 + 2").unwrap_err();
        assert!(e.message.contains("expected ')'"));
        let e = ev("1 / 0").unwrap_err();
        assert!(e.message.contains("division by zero"));
        let e = ev("2 3").unwrap_err();
        assert_eq!(e.offset, 2);
        let e = ev("1 $ 2").unwrap_err();
        assert_eq!(e.offset, 2);
    }
}
