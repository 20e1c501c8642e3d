//! A recording scalar: every operation of the generic kinematic code on [`Sym`]
//! appends a node to a thread-local expression graph ([`Tape`]), folded and
//! shared as it is built:
//!
//! - constants are folded (two constants give a constant; x + 0, x · 1, x · 0,
//!   −(−x) reduce), so the structural zeros of a model (axes, unit offsets, planar
//!   motion) vanish from the graph;
//! - every node is hash-consed (commutative operands in a canonical order), so a
//!   subexpression computed twice is one node (common-subexpression elimination).
//!
//! Derivatives are taken on the graph in forward mode ([`Tape::derivative`]): the
//! chain rule of a dual number, applied once to the recorded expression instead of
//! at every evaluation.

use crate::math::Real;
use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A node of the expression graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Node {
    /// A constant (its bits).
    Const(u64),
    /// Input variable i.
    Var(u32),
    /// a + b.
    Add(u32, u32),
    /// a − b.
    Sub(u32, u32),
    /// a · b.
    Mul(u32, u32),
    /// a / b.
    Div(u32, u32),
    /// −a.
    Neg(u32),
    /// sin a.
    Sin(u32),
    /// cos a.
    Cos(u32),
    /// √a.
    Sqrt(u32),
    /// atan2(a, b).
    Atan2(u32, u32),
}

/// The expression graph: nodes in creation order (every operand before its use),
/// their values at the recording point, and the index of each distinct node.
#[derive(Debug, Default)]
pub(crate) struct Tape {
    pub(crate) nodes: Vec<Node>,
    values: Vec<f64>,
    index: HashMap<Node, u32>,
    derivatives: HashMap<(u32, u32), u32>,
    /// Most nodes allowed ([`Tape::exhausted`] once more were asked for).
    limit: usize,
    exhausted: bool,
}

/// The operands of a node.
pub(crate) fn operands(n: &Node) -> [Option<u32>; 2] {
    match *n {
        Node::Const(_) | Node::Var(_) => [None, None],
        Node::Neg(a) | Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) => [Some(a), None],
        Node::Add(a, b)
        | Node::Sub(a, b)
        | Node::Mul(a, b)
        | Node::Div(a, b)
        | Node::Atan2(a, b) => [Some(a), Some(b)],
    }
}

thread_local! {
    static TAPE: RefCell<Option<Tape>> = const { RefCell::new(None) };
}

/// A scalar recorded on the thread's [`Tape`] (between [`Tape::record`]'s start
/// and end); its value at the recording point is kept for [`Real::value`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sym(pub(crate) u32);

fn with_tape<R>(f: impl FnOnce(&mut Tape) -> R) -> R {
    TAPE.with(|t| {
        let mut t = t.borrow_mut();
        f(t.as_mut()
            .expect("a Sym operation outside Tape::record (a codegen bug)"))
    })
}

impl Tape {
    /// Run `f` with a fresh tape of at most `limit` nodes on this thread and return
    /// the tape with `f`'s result.
    pub(crate) fn record<R>(limit: usize, f: impl FnOnce() -> R) -> (Tape, R) {
        TAPE.with(|t| {
            let mut tape = Tape {
                limit,
                ..Tape::default()
            };
            // node 0: the constant 0, also the placeholder past the limit
            tape.constant(0.0);
            *t.borrow_mut() = Some(tape);
        });
        let r = f();
        let tape = TAPE.with(|t| t.borrow_mut().take()).unwrap_or_default();
        (tape, r)
    }

    /// Whether the graph outgrew its limit (its nodes past it are placeholders).
    pub(crate) fn exhausted(&self) -> bool {
        self.exhausted
    }

    /// The value of node `i` at the recording point.
    pub(crate) fn value(&self, i: u32) -> f64 {
        self.values[i as usize]
    }

    fn constant_of(&self, i: u32) -> Option<f64> {
        match self.nodes[i as usize] {
            Node::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }

    /// The node for `n` (an existing one if equal), with its value.
    fn intern(&mut self, n: Node) -> u32 {
        if let Some(&i) = self.index.get(&n) {
            return i;
        }
        if self.nodes.len() >= self.limit {
            self.exhausted = true;
            return 0;
        }
        let value = self.evaluate_node(&n, |i| self.values[i as usize]);
        let i = self.nodes.len() as u32;
        self.nodes.push(n);
        self.values.push(value);
        self.index.insert(n, i);
        i
    }

    /// The value of `n` with its operands' values from `v`.
    pub(crate) fn evaluate_node(&self, n: &Node, v: impl Fn(u32) -> f64) -> f64 {
        match *n {
            Node::Const(b) => f64::from_bits(b),
            Node::Var(_) => f64::NAN,
            Node::Add(a, b) => v(a) + v(b),
            Node::Sub(a, b) => v(a) - v(b),
            Node::Mul(a, b) => v(a) * v(b),
            Node::Div(a, b) => v(a) / v(b),
            Node::Neg(a) => -v(a),
            Node::Sin(a) => v(a).sin(),
            Node::Cos(a) => v(a).cos(),
            Node::Sqrt(a) => v(a).sqrt(),
            Node::Atan2(a, b) => v(a).atan2(v(b)),
        }
    }

    /// A constant node (−0 is kept as +0: a structural zero has no sign).
    pub(crate) fn constant(&mut self, x: f64) -> u32 {
        let x = if x == 0.0 { 0.0 } else { x };
        let n = Node::Const(x.to_bits());
        if let Some(&i) = self.index.get(&n) {
            return i;
        }
        if self.nodes.len() >= self.limit.max(1) {
            self.exhausted = true;
            return 0;
        }
        let i = self.nodes.len() as u32;
        self.nodes.push(n);
        self.values.push(x);
        self.index.insert(n, i);
        i
    }

    /// Input variable `i` with value `x` at the recording point.
    pub(crate) fn variable(&mut self, i: u32, x: f64) -> u32 {
        let id = self.intern(Node::Var(i));
        if let Some(v) = self.values.get_mut(id as usize) {
            *v = x;
        }
        id
    }

    pub(crate) fn add(&mut self, a: u32, b: u32) -> u32 {
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => self.constant(x + y),
            (Some(0.0), _) => b,
            (_, Some(0.0)) => a,
            _ => match self.nodes[b as usize] {
                // a + (−c) = a − c
                Node::Neg(c) => self.sub(a, c),
                _ => match self.nodes[a as usize] {
                    Node::Neg(c) => self.sub(b, c),
                    _ => self.intern(Node::Add(a.min(b), a.max(b))),
                },
            },
        }
    }

    pub(crate) fn sub(&mut self, a: u32, b: u32) -> u32 {
        if a == b {
            return self.constant(0.0);
        }
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => self.constant(x - y),
            (Some(0.0), _) => self.neg(b),
            (_, Some(0.0)) => a,
            _ => match self.nodes[b as usize] {
                // a − (−c) = a + c
                Node::Neg(c) => self.add(a, c),
                _ => self.intern(Node::Sub(a, b)),
            },
        }
    }

    pub(crate) fn mul(&mut self, a: u32, b: u32) -> u32 {
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(0.0), _) | (_, Some(0.0)) => return self.constant(0.0),
            (Some(1.0), _) => return b,
            (_, Some(1.0)) => return a,
            (Some(-1.0), _) => return self.neg(b),
            (_, Some(-1.0)) => return self.neg(a),
            _ => {}
        }
        // signs outside: (−a) b = −(a b), so the products are shared
        match (self.nodes[a as usize], self.nodes[b as usize]) {
            (Node::Neg(x), Node::Neg(y)) => self.mul(x, y),
            (Node::Neg(x), _) => {
                let p = self.mul(x, b);
                self.neg(p)
            }
            (_, Node::Neg(y)) => {
                let p = self.mul(a, y);
                self.neg(p)
            }
            _ => self.intern(Node::Mul(a.min(b), a.max(b))),
        }
    }

    pub(crate) fn div(&mut self, a: u32, b: u32) -> u32 {
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => self.constant(x / y),
            (Some(0.0), _) => self.constant(0.0),
            (_, Some(1.0)) => a,
            _ => self.intern(Node::Div(a, b)),
        }
    }

    pub(crate) fn neg(&mut self, a: u32) -> u32 {
        match self.nodes[a as usize] {
            Node::Const(b) => self.constant(-f64::from_bits(b)),
            Node::Neg(x) => x,
            _ => self.intern(Node::Neg(a)),
        }
    }

    fn unary(&mut self, a: u32, n: Node, f: impl Fn(f64) -> f64) -> u32 {
        match self.constant_of(a) {
            Some(x) => self.constant(f(x)),
            None => self.intern(n),
        }
    }

    pub(crate) fn sin(&mut self, a: u32) -> u32 {
        self.unary(a, Node::Sin(a), f64::sin)
    }

    pub(crate) fn cos(&mut self, a: u32) -> u32 {
        self.unary(a, Node::Cos(a), f64::cos)
    }

    pub(crate) fn sqrt(&mut self, a: u32) -> u32 {
        self.unary(a, Node::Sqrt(a), f64::sqrt)
    }

    pub(crate) fn atan2(&mut self, a: u32, b: u32) -> u32 {
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(y), Some(x)) => self.constant(y.atan2(x)),
            _ => self.intern(Node::Atan2(a, b)),
        }
    }

    /// ∂(node i)/∂(variable `var`), as a node (forward mode, memoised; an explicit
    /// stack, not recursion, so a deep graph cannot exhaust the thread's stack).
    pub(crate) fn derivative(&mut self, root: u32, var: u32) -> u32 {
        let mut stack = vec![root];
        while let Some(&i) = stack.last() {
            if self.derivatives.contains_key(&(i, var)) {
                stack.pop();
                continue;
            }
            let before = stack.len();
            for a in operands(&self.nodes[i as usize]).into_iter().flatten() {
                if !self.derivatives.contains_key(&(a, var)) {
                    stack.push(a);
                }
            }
            if stack.len() > before {
                continue;
            }
            let d = self.derivative_of_node(i, var);
            self.derivatives.insert((i, var), d);
            stack.pop();
        }
        self.derivatives[&(root, var)]
    }

    /// The derivative of node `i` from its operands' derivatives (all known).
    fn derivative_of_node(&mut self, i: u32, var: u32) -> u32 {
        let d = |t: &Tape, a: u32| t.derivatives[&(a, var)];
        match self.nodes[i as usize] {
            Node::Const(_) => self.constant(0.0),
            Node::Var(v) => self.constant(if v == var { 1.0 } else { 0.0 }),
            Node::Add(a, b) => {
                let (da, db) = (d(self, a), d(self, b));
                self.add(da, db)
            }
            Node::Sub(a, b) => {
                let (da, db) = (d(self, a), d(self, b));
                self.sub(da, db)
            }
            Node::Mul(a, b) => {
                let (da, db) = (d(self, a), d(self, b));
                let (x, y) = (self.mul(da, b), self.mul(a, db));
                self.add(x, y)
            }
            Node::Div(a, b) => {
                // (a/b)' = (a' − (a/b) b') / b
                let (da, db) = (d(self, a), d(self, b));
                let t = self.mul(i, db);
                let num = self.sub(da, t);
                self.div(num, b)
            }
            Node::Neg(a) => {
                let da = d(self, a);
                self.neg(da)
            }
            Node::Sin(a) => {
                let da = d(self, a);
                let c = self.cos(a);
                self.mul(c, da)
            }
            Node::Cos(a) => {
                let da = d(self, a);
                let s = self.sin(a);
                let p = self.mul(s, da);
                self.neg(p)
            }
            Node::Sqrt(a) => {
                // (√a)' = a' / (2√a)
                let da = d(self, a);
                let two = self.constant(2.0);
                let den = self.mul(two, i);
                self.div(da, den)
            }
            Node::Atan2(y, x) => {
                // d atan2(y, x) = (x dy − y dx) / (x² + y²)
                let (dy, dx) = (d(self, y), d(self, x));
                let (a, b) = (self.mul(x, dy), self.mul(y, dx));
                let num = self.sub(a, b);
                let (xx, yy) = (self.mul(x, x), self.mul(y, y));
                let den = self.add(xx, yy);
                self.div(num, den)
            }
        }
    }

    /// The values of every node for the variable values `vars` (an interpreter of
    /// the graph, the test oracle of the emitted code).
    pub(crate) fn evaluate(&self, vars: &[f64]) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.nodes.len());
        for n in &self.nodes {
            let x = match *n {
                Node::Var(i) => vars[i as usize],
                _ => self.evaluate_node(n, |i| v[i as usize]),
            };
            v.push(x);
        }
        v
    }
}

impl Sym {
    /// Input variable `i` with value `x` at the recording point.
    pub(crate) fn variable(i: u32, x: f64) -> Sym {
        Sym(with_tape(|t| t.variable(i, x)))
    }

    /// ∂self/∂(variable `var`).
    pub(crate) fn derivative(self, var: u32) -> Sym {
        Sym(with_tape(|t| t.derivative(self.0, var)))
    }
}

macro_rules! binary {
    ($tr:ident, $m:ident, $f:ident, $tra:ident, $ma:ident) => {
        impl $tr for Sym {
            type Output = Sym;
            #[inline]
            fn $m(self, o: Sym) -> Sym {
                Sym(with_tape(|t| t.$f(self.0, o.0)))
            }
        }
        impl $tr<f64> for Sym {
            type Output = Sym;
            #[inline]
            fn $m(self, o: f64) -> Sym {
                Sym(with_tape(|t| {
                    let c = t.constant(o);
                    t.$f(self.0, c)
                }))
            }
        }
        impl $tra for Sym {
            #[inline]
            fn $ma(&mut self, o: Sym) {
                *self = $tr::$m(*self, o);
            }
        }
    };
}

binary!(Add, add, add, AddAssign, add_assign);
binary!(Sub, sub, sub, SubAssign, sub_assign);
binary!(Mul, mul, mul, MulAssign, mul_assign);

impl Neg for Sym {
    type Output = Sym;
    #[inline]
    fn neg(self) -> Sym {
        Sym(with_tape(|t| t.neg(self.0)))
    }
}

impl Real for Sym {
    fn cst(x: f64) -> Self {
        Sym(with_tape(|t| t.constant(x)))
    }
    fn value(&self) -> f64 {
        with_tape(|t| t.value(self.0))
    }
    fn sin_cos(self) -> (Self, Self) {
        with_tape(|t| (Sym(t.sin(self.0)), Sym(t.cos(self.0))))
    }
    fn sqrt(self) -> Self {
        Sym(with_tape(|t| t.sqrt(self.0)))
    }
    fn atan2(self, x: Self) -> Self {
        Sym(with_tape(|t| t.atan2(self.0, x.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Folding, sharing and the derivative rules against closed forms.
    #[test]
    fn graph_folds_shares_and_differentiates() {
        let (tape, (f, x, _y, zero, shared)) = Tape::record(1000, || {
            let x = Sym::variable(0, 0.3);
            let y = Sym::variable(1, -1.7);
            let (s, c) = x.sin_cos();
            // f = x² sin x + y cos x + atan2(y, x) + √(x² + y²)
            let f = x * x * s + y * c + y.atan2(x) + (x * x + y * y).sqrt();
            let zero = (x * 0.0 + y * 1.0 - y) * 3.0;
            let shared = (x * y) == (y * x);
            (f, x, y, zero, shared)
        });
        assert!(!tape.exhausted());
        assert!(shared, "x y and y x are one node");
        assert_eq!(
            tape.constant_of(zero.0),
            Some(0.0),
            "x·0 + y·1 − y folds to 0"
        );
        let (xv, yv) = (0.3_f64, -1.7_f64);
        let r = (xv * xv + yv * yv).sqrt();
        let fv = xv * xv * xv.sin() + yv * xv.cos() + yv.atan2(xv) + r;
        assert!((tape.value(f.0) - fv).abs() < 1e-15);
        let mut tape = tape;
        // variables 0 (x) and 1 (y)
        let (dfx, dfy) = (tape.derivative(f.0, 0), tape.derivative(f.0, 1));
        let (dxv, dyv) = (tape.derivative(x.0, 0), tape.derivative(x.0, 1));
        let v = tape.evaluate(&[xv, yv]);
        let r2 = xv * xv + yv * yv;
        let fx = 2.0 * xv * xv.sin() + xv * xv * xv.cos() - yv * xv.sin() - yv / r2 + xv / r;
        let fy = xv.cos() + xv / r2 + yv / r;
        assert!((v[dfx as usize] - fx).abs() < 1e-14, "∂f/∂x");
        assert!((v[dfy as usize] - fy).abs() < 1e-14, "∂f/∂y");
        assert_eq!((v[dxv as usize], v[dyv as usize]), (1.0, 0.0));
        // the interpreter at another point
        let v = tape.evaluate(&[1.1, 0.4]);
        let fv = 1.21 * 1.1_f64.sin()
            + 0.4 * 1.1_f64.cos()
            + 0.4_f64.atan2(1.1)
            + (1.21_f64 + 0.16).sqrt();
        assert!((v[f.0 as usize] - fv).abs() < 1e-14);
    }

    /// A graph past its limit says so instead of growing.
    #[test]
    fn graph_stops_at_its_limit() {
        let (tape, _) = Tape::record(10, || {
            let mut x = Sym::variable(0, 0.5);
            for _ in 0..20 {
                x = x * x + 1.0;
            }
            x
        });
        assert!(tape.exhausted());
        assert!(tape.nodes.len() <= 10, "{} nodes", tape.nodes.len());
    }
}
