//! Rust source of a recorded model ([`super::trace`]): one `let` per node the
//! terms need, in the graph's order (operands first), constants inlined, sin and
//! cos of one angle from one `sin_cos`, then the stores of every entry.

use super::sym::{operands, Node};
use super::trace::TracedTerms;
use std::fmt::Write;

/// The fields [`super::CompiledTerms::evaluate_position`] writes.
pub(crate) const POSITION_FIELDS: [&str; 4] = ["phi", "phi_q", "s", "s_q"];

/// The body of `evaluate` (the statements of every field: what the fingerprint
/// hashes) and the number of `let` statements in it.
pub(crate) fn evaluate_body(t: &TracedTerms) -> (String, usize) {
    body_of(t, |_| true)
}

/// The statements of the fields `wanted` accepts, and their number of `let`s.
pub(crate) fn body_of(t: &TracedTerms, wanted: impl Fn(&str) -> bool) -> (String, usize) {
    let nodes = &t.tape.nodes;
    let needed = needed_nodes(t, &wanted);
    let cos_of: std::collections::HashMap<u32, u32> = nodes
        .iter()
        .enumerate()
        .filter(|(i, _)| needed[*i])
        .filter_map(|(i, n)| match n {
            Node::Cos(a) => Some((*a, i as u32)),
            _ => None,
        })
        .collect();
    let sin_of: std::collections::HashMap<u32, u32> = nodes
        .iter()
        .enumerate()
        .filter(|(i, _)| needed[*i])
        .filter_map(|(i, n)| match n {
            Node::Sin(a) => Some((*a, i as u32)),
            _ => None,
        })
        .collect();
    let mut out = String::new();
    let _ = writeln!(out, "let q = &q[..{}];", t.k);
    let reads_qd = nodes
        .iter()
        .zip(&needed)
        .any(|(n, &u)| u && matches!(n, Node::Var(j) if *j as usize >= t.k));
    if reads_qd {
        let _ = writeln!(out, "let qd = &qd[..{}];", t.k);
    }
    let mut lets = 0;
    let mut done = vec![false; nodes.len()];
    let v = |i: u32| operand(t, i);
    for (i, n) in nodes.iter().enumerate() {
        if !needed[i] || done[i] {
            continue;
        }
        let expr = match *n {
            Node::Const(_) => continue,
            Node::Var(j) if (j as usize) < t.k => format!("q[{j}]"),
            Node::Var(j) => format!("qd[{}]", j as usize - t.k),
            Node::Add(a, b) => format!("{} + {}", v(a), v(b)),
            Node::Sub(a, b) => format!("{} - {}", v(a), v(b)),
            Node::Mul(a, b) => format!("{} * {}", v(a), v(b)),
            Node::Div(a, b) => format!("{} / {}", v(a), v(b)),
            Node::Neg(a) => format!("-{}", v(a)),
            Node::Sqrt(a) => format!("{}.sqrt()", v(a)),
            Node::Atan2(a, b) => format!("{}.atan2({})", v(a), v(b)),
            Node::Sin(a) | Node::Cos(a) => {
                if let (Some(&s), Some(&c)) = (sin_of.get(&a), cos_of.get(&a)) {
                    let _ = writeln!(out, "let (v{s}, v{c}) = {}.sin_cos();", v(a));
                    done[s as usize] = true;
                    done[c as usize] = true;
                    lets += 1;
                    continue;
                }
                match *n {
                    Node::Sin(_) => format!("{}.sin()", v(a)),
                    _ => format!("{}.cos()", v(a)),
                }
            }
        };
        let _ = writeln!(out, "let v{i} = {expr};");
        lets += 1;
    }
    for (name, entries) in &t.fields {
        if entries.is_empty() || !wanted(name) {
            continue;
        }
        let _ = writeln!(out, "let f = &mut o.{name}[..{}];", entries.len());
        for (e, &node) in entries.iter().enumerate() {
            let _ = writeln!(out, "f[{e}] = {};", operand(t, node));
        }
    }
    (out, lets)
}

/// Which nodes the stored entries depend on (operands precede their uses, so one
/// backward sweep).
fn needed_nodes(t: &TracedTerms, wanted: &impl Fn(&str) -> bool) -> Vec<bool> {
    let nodes = &t.tape.nodes;
    let mut needed = vec![false; nodes.len()];
    for (_, entries) in t.fields.iter().filter(|(name, _)| wanted(name)) {
        for &e in entries {
            needed[e as usize] = true;
        }
    }
    for i in (0..nodes.len()).rev() {
        if needed[i] {
            for a in operands(&nodes[i]).into_iter().flatten() {
                needed[a as usize] = true;
            }
        }
    }
    needed
}

/// A node as an operand: its variable, or its literal if it is a constant.
fn operand(t: &TracedTerms, i: u32) -> String {
    match t.tape.nodes[i as usize] {
        Node::Const(b) => literal(f64::from_bits(b)),
        _ => format!("v{i}"),
    }
}

/// An f64 literal that reads back to the same bits (`{:?}` is the shortest such),
/// parenthesised when negative.
pub(crate) fn literal(x: f64) -> String {
    if x.is_nan() {
        return "f64::NAN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            "f64::INFINITY"
        } else {
            "f64::NEG_INFINITY"
        }
        .into();
    }
    let s = format!("{x:?}");
    let s = if s.contains(['.', 'e']) {
        s
    } else {
        format!("{s}.0")
    };
    if x < 0.0 {
        format!("({s})")
    } else {
        s
    }
}

/// FNV-1a (64 bits) of `s`: the fingerprint of a model's generated terms.
pub(crate) fn fnv1a(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The whole source file for the type `type_name`.
pub(crate) fn source_file(t: &TracedTerms, model_name: &str, type_name: &str) -> String {
    let (body, lets) = evaluate_body(t);
    let (position, _) = body_of(t, |f| POSITION_FIELDS.contains(&f));
    let fp = fnv1a(&body);
    let mut out = String::new();
    let _ = write!(
        out,
        "// Generated by `compound codegen` from model `{model_name}`: M, S, Q^A, Φ, Φ_q,\n\
         // Φ_q q̇, Φ''[q̇, q̇], s, s_q, s_q q̇ and s''[q̇, q̇] as straight-line code ({lets}\n\
         // statements). Do not edit: regenerate it from the model.\n\n\
         /// The terms of model `{model_name}`, generated by `compound codegen`.\n\
         #[derive(Debug, Clone, Copy, Default)]\n\
         pub struct {type_name};\n\n\
         #[rustfmt::skip]\n\
         #[allow(clippy::all, clippy::pedantic, unused_variables, unused_parens)]\n\
         impl compound::codegen::CompiledTerms for {type_name} {{\n\
         fn fingerprint(&self) -> u64 {{ {fp:#018x} }}\n\
         fn dims(&self) -> compound::codegen::TermDims {{ compound::codegen::TermDims {{ k: {k}, nc: {nc}, m: {m} }} }}\n\
         fn evaluate_position(&self, q: &[f64], o: &mut compound::codegen::TermsOut<'_>) {{\n",
        k = t.k,
        nc = t.nc,
        m = t.m,
    );
    out.push_str(&position);
    out.push_str(
        "}\n\
         fn evaluate(&self, q: &[f64], qd: &[f64], o: &mut compound::codegen::TermsOut<'_>) {\n",
    );
    out.push_str(&body);
    out.push_str("}\n}\n");
    out
}
