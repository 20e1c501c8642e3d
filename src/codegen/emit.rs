//! Rust source of a recorded model ([`super::trace`]): one `let` per node the
//! terms need, in the graph's order (operands first), constants inlined, sin and
//! cos of one angle from one `sin_cos`, then the stores of every entry; what only
//! the outputs s need comes last, behind `if outputs`.

use super::sym::{operands, Node};
use super::trace::TracedTerms;
use std::fmt::Write;

/// The fields [`super::CompiledTerms::evaluate_position`] writes.
pub(crate) const POSITION_FIELDS: [&str; 4] = ["phi", "phi_q", "s", "s_q"];

/// The body of `evaluate` (the statements of every field: what the fingerprint
/// hashes) and the number of `let` statements in it.
pub(crate) fn evaluate_body(t: &TracedTerms) -> (String, usize) {
    body_of(t, |_| true, Kept::None)
}

/// The values `evaluate_position_keeping` keeps for `evaluate_velocity`: the
/// sines, cosines and arc tangents that Φ and Φ_q need (always evaluated, so
/// always kept), in the order of the graph. The velocity pass reads them instead
/// of evaluating them again: they are its only long-latency operations on q.
pub(crate) fn kept_nodes(t: &TracedTerms) -> Vec<u32> {
    let needed = needed_nodes(t, &|f: &str| f == "phi" || f == "phi_q");
    t.tape
        .nodes
        .iter()
        .enumerate()
        .filter(|&(i, n)| needed[i] && matches!(n, Node::Sin(_) | Node::Cos(_) | Node::Atan2(..)))
        .map(|(i, _)| i as u32)
        .collect()
}

/// What a body does with the kept values ([`kept_nodes`]).
#[derive(Clone, Copy)]
pub(crate) enum Kept<'a> {
    /// Nothing.
    None,
    /// Stores them into `kept` after the statements of Φ and the dynamics.
    Store(&'a [u32]),
    /// Reads them from `kept` instead of evaluating them.
    Load(&'a [u32]),
}

/// The fields of the outputs s (the trailing `if outputs { .. }` block).
const OUTPUT_FIELDS: [&str; 4] = ["s", "s_q", "s_d", "s_dd"];

/// The statements of the fields `wanted` accepts, and their number of `let`s:
/// those of Φ and the dynamics first, then, in an `if outputs { .. }` block, the
/// nodes only the outputs' fields need and their stores (a caller that reads
/// nothing of s skips them).
pub(crate) fn body_of(
    t: &TracedTerms,
    wanted: impl Fn(&str) -> bool,
    kept: Kept<'_>,
) -> (String, usize) {
    let nodes = &t.tape.nodes;
    let is_output = |f: &str| OUTPUT_FIELDS.contains(&f);
    let main = needed_nodes(t, &|f: &str| wanted(f) && !is_output(f));
    if let Kept::Store(list) = kept {
        // the kept nodes are Φ's and Φ_q's: the position body computes them first
        debug_assert!(list.iter().all(|&i| main[i as usize]));
    }
    let all = needed_nodes(t, &wanted);
    let loaded: std::collections::HashMap<u32, usize> = match kept {
        Kept::Load(list) => list.iter().enumerate().map(|(j, &i)| (i, j)).collect(),
        _ => Default::default(),
    };
    let pairs = SinCos::of(nodes, &all, &loaded);
    let mut out = String::new();
    let _ = writeln!(out, "let q = &q[..{}];", t.k);
    let reads_qd = nodes
        .iter()
        .zip(&all)
        .any(|(n, &u)| u && matches!(n, Node::Var(j) if *j as usize >= t.k));
    if reads_qd {
        let _ = writeln!(out, "let qd = &qd[..{}];", t.k);
    }
    if let Kept::Load(list) = kept {
        let _ = writeln!(out, "let kept = &kept[..{}];", list.len());
    }
    let mut done = vec![false; nodes.len()];
    let mut lets = emit_lets(&mut out, t, &main, &mut done, (&pairs, &loaded));
    emit_stores(&mut out, t, |f| wanted(f) && !is_output(f));
    if let Kept::Store(list) = kept {
        let _ = writeln!(out, "let c = &mut kept[..{}];", list.len());
        for (j, &i) in list.iter().enumerate() {
            let _ = writeln!(out, "c[{j}] = v{i};");
        }
    }
    out.push_str("if outputs {\n");
    lets += emit_lets(&mut out, t, &all, &mut done, (&pairs, &loaded));
    emit_stores(&mut out, t, |f| wanted(f) && is_output(f));
    out.push_str("}\n");
    (out, lets)
}

/// The sin and cos nodes of each angle (computed together by one `sin_cos`).
struct SinCos {
    sin_of: std::collections::HashMap<u32, u32>,
    cos_of: std::collections::HashMap<u32, u32>,
}

impl SinCos {
    /// The pairs among the `needed` nodes, leaving out those `loaded` (read from
    /// the kept values).
    fn of(
        nodes: &[Node],
        needed: &[bool],
        loaded: &std::collections::HashMap<u32, usize>,
    ) -> SinCos {
        let mut p = SinCos {
            sin_of: Default::default(),
            cos_of: Default::default(),
        };
        let wanted = |i: &usize| needed[*i] && !loaded.contains_key(&(*i as u32));
        for (i, n) in nodes.iter().enumerate().filter(|(i, _)| wanted(i)) {
            match *n {
                Node::Sin(a) => {
                    p.sin_of.insert(a, i as u32);
                }
                Node::Cos(a) => {
                    p.cos_of.insert(a, i as u32);
                }
                _ => {}
            }
        }
        p
    }
}

/// One `let` per node of `set` not `done` yet, in order (the `loaded` ones read
/// from `kept`); returns their number.
fn emit_lets(
    out: &mut String,
    t: &TracedTerms,
    set: &[bool],
    done: &mut [bool],
    (pairs, loaded): (&SinCos, &std::collections::HashMap<u32, usize>),
) -> usize {
    let mut lets = 0;
    let v = |i: u32| operand(t, i);
    for (i, n) in t.tape.nodes.iter().enumerate() {
        if !set[i] || done[i] {
            continue;
        }
        done[i] = true;
        if let Some(j) = loaded.get(&(i as u32)) {
            let _ = writeln!(out, "let v{i} = kept[{j}];");
            lets += 1;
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
                if let (Some(&s), Some(&c)) = (pairs.sin_of.get(&a), pairs.cos_of.get(&a)) {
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
    lets
}

/// The stores of every entry of the fields `which` accepts.
fn emit_stores(out: &mut String, t: &TracedTerms, which: impl Fn(&str) -> bool) {
    for (name, entries) in &t.fields {
        if entries.is_empty() || !which(name) {
            continue;
        }
        let _ = writeln!(out, "let f = &mut o.{name}[..{}];", entries.len());
        for (e, &node) in entries.iter().enumerate() {
            let _ = writeln!(out, "f[{e}] = {};", operand(t, node));
        }
    }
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

/// The fingerprint of recorded terms: the hash of the statements of their full
/// evaluation.
pub(crate) fn fingerprint(t: &TracedTerms) -> u64 {
    fnv1a(&evaluate_body(t).0)
}

/// The whole source file for the type `type_name`, and its fingerprint
/// ([`fingerprint`], of the same statements).
pub(crate) fn source_file(t: &TracedTerms, model_name: &str, type_name: &str) -> (String, u64) {
    // the name as it reads in a comment (no line break or control character)
    let model_name: String = model_name.escape_debug().collect();
    let (body, lets) = evaluate_body(t);
    let kept = kept_nodes(t);
    let (position, _) = body_of(t, |f| POSITION_FIELDS.contains(&f), Kept::None);
    let (keeping, _) = body_of(t, |f| POSITION_FIELDS.contains(&f), Kept::Store(&kept));
    let (velocity, _) = body_of(t, |f| !POSITION_FIELDS.contains(&f), Kept::Load(&kept));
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
         fn evaluate_position(&self, q: &[f64], outputs: bool, o: &mut compound::codegen::TermsOut<'_>) {{\n",
        k = t.k,
        nc = t.nc,
        m = t.m,
    );
    out.push_str(&position);
    out.push_str(
        "}\n\
         fn evaluate(&self, q: &[f64], qd: &[f64], outputs: bool, o: &mut compound::codegen::TermsOut<'_>) {\n",
    );
    out.push_str(&body);
    let _ = write!(
        out,
        "}}\n\
         fn kept_len(&self) -> usize {{ {} }}\n\
         fn evaluate_position_keeping(&self, q: &[f64], outputs: bool, o: &mut compound::codegen::TermsOut<'_>, kept: &mut [f64]) {{\n",
        kept.len()
    );
    out.push_str(&keeping);
    out.push_str(
        "}\n\
         fn evaluate_velocity(&self, q: &[f64], qd: &[f64], outputs: bool, o: &mut compound::codegen::TermsOut<'_>, kept: &[f64]) {\n",
    );
    out.push_str(&velocity);
    out.push_str("}\n}\n");
    (out, fp)
}
