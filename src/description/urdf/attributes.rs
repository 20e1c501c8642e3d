//! Attributes and children of elements: lookup, numbers, and the checks that
//! reject unknown or misspelled attributes and elements.

use super::{Reader, EXT_ROBOT, NAMESPACE};
use crate::description::spec::*;
use crate::error::{did_you_mean, Result};
use roxmltree::{Attribute, Node};
use std::ops::Range;

impl<'a, 'i> Reader<'a, 'i> {
    pub(super) fn attr(&self, n: &Node<'a, 'i>, name: &str) -> Option<Attribute<'a, 'i>> {
        n.attributes()
            .find(|a| a.name() == name && a.namespace().is_none())
    }

    pub(super) fn req(&self, n: &Node<'a, 'i>, name: &str, el: &str) -> Result<Attribute<'a, 'i>> {
        self.attr(n, name).ok_or_else(|| {
            self.err(
                &self.tag_range(n),
                el,
                format!("<{}> needs the attribute `{name}`", self.qname(n)),
                Some(format!("add {name}=\"...\"")),
            )
        })
    }

    pub(super) fn qname(&self, n: &Node) -> String {
        if n.tag_name().namespace() == Some(NAMESPACE) {
            format!("compound:{}", n.tag_name().name())
        } else {
            n.tag_name().name().to_string()
        }
    }

    pub(super) fn name_of(&self, a: &Attribute) -> Name {
        self.spanned(a.value().trim().to_string(), &a.range_value())
    }

    /// Whitespace-separated tokens of an attribute value with their byte ranges.
    pub(super) fn tokens(&self, a: &Attribute) -> Vec<(String, Range<usize>)> {
        let v = a.value();
        let r = a.range_value();
        // The raw text equals the value unless it contains entities; then give the
        // whole value's range to every token.
        let raw_ok = self.text.get(r.clone()) == Some(v);
        let mut out = Vec::new();
        let mut i = 0;
        let bytes = v.as_bytes();
        while i < bytes.len() {
            if bytes[i].is_ascii_whitespace() {
                i += 1;
                continue;
            }
            let s = i;
            while i < bytes.len() && !bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            let range = if raw_ok {
                r.start + s..r.start + i
            } else {
                r.clone()
            };
            out.push((v[s..i].to_string(), range));
        }
        out
    }

    /// A plain number of a standard URDF attribute.
    pub(super) fn std_number(
        &self,
        tok: &str,
        range: &Range<usize>,
        el: &str,
        what: &str,
    ) -> Result<f64> {
        match tok.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.err(
                range,
                el,
                format!("`{what}`: '{tok}' is not a finite number"),
                Some("URDF values are plain decimal numbers such as 0.25 or -1.5e-3 (expressions are accepted only in compound: elements)".into()),
            )),
        }
    }

    /// A list of exactly `n` plain numbers: values with their spec form.
    pub(super) fn std_list(
        &self,
        a: &Attribute,
        n: usize,
        el: &str,
    ) -> Result<(Vec<f64>, NumList)> {
        let toks = self.tokens(a);
        if toks.len() != n {
            return Err(self.err(
                &a.range_value(),
                el,
                format!(
                    "`{}` needs {n} numbers separated by spaces, got {}",
                    a.name(),
                    toks.len()
                ),
                Some(format!(
                    "write e.g. {}=\"{}\"",
                    a.name(),
                    vec!["0"; n].join(" ")
                )),
            ));
        }
        let mut vals = Vec::new();
        let mut nums = Vec::new();
        for (t, r) in &toks {
            let v = self.std_number(t, r, el, a.name())?;
            vals.push(v);
            nums.push(self.spanned(NumSpec::Value(v), r));
        }
        Ok((vals, self.spanned(nums, &a.range_value())))
    }

    pub(super) fn std_scalar(&self, a: &Attribute, el: &str) -> Result<(f64, Num)> {
        let (v, l) = self.std_list(a, 1, el)?;
        Ok((v[0], l.value.into_iter().next().expect("one number")))
    }

    /// A number of an extension attribute: a literal or an expression.
    pub(super) fn ext_num(&self, a: &Attribute) -> Num {
        let v = a.value().trim();
        let r = a.range_value();
        let lead = a.value().len() - a.value().trim_start().len();
        let range = if self.text.get(r.clone()) == Some(a.value()) {
            r.start + lead..r.start + lead + v.len()
        } else {
            r
        };
        match v.parse::<f64>() {
            Ok(x) => self.spanned(NumSpec::Value(x), &range),
            Err(_) => self.spanned(NumSpec::Expr(v.to_string()), &range),
        }
    }

    /// A vector of an extension attribute (numbers or expressions without spaces).
    pub(super) fn ext_list(&self, a: &Attribute) -> NumList {
        let nums = self
            .tokens(a)
            .into_iter()
            .map(|(t, r)| match t.parse::<f64>() {
                Ok(x) => self.spanned(NumSpec::Value(x), &r),
                Err(_) => self.spanned(NumSpec::Expr(t.to_string()), &r),
            })
            .collect();
        self.spanned(nums, &a.range_value())
    }

    /// Reject attributes not in `allowed` (unqualified) and any `compound:` attribute
    /// not in `ext_allowed`.
    pub(super) fn check_attrs(
        &self,
        n: &Node,
        allowed: &[&str],
        ext_allowed: &[&str],
        el: &str,
    ) -> Result<()> {
        for a in n.attributes() {
            let ns = a.namespace();
            let (ok, list) = match ns {
                None => (allowed.contains(&a.name()), allowed),
                Some(NAMESPACE) => (ext_allowed.contains(&a.name()), ext_allowed),
                Some(_) => (true, allowed),
            };
            if !ok {
                let shown = if ns.is_some() {
                    format!("compound:{}", a.name())
                } else {
                    a.name().to_string()
                };
                let help = did_you_mean(a.name(), list.iter().copied())
                    .map(|d| format!("did you mean `{d}`?"))
                    .unwrap_or_else(|| {
                        if list.is_empty() {
                            "this element takes no such attributes; see docs/urdf.md".into()
                        } else {
                            format!("allowed: {}", list.join(", "))
                        }
                    });
                return Err(self.err(
                    &a.range_qname(),
                    el,
                    format!("unknown attribute `{shown}` on <{}>", self.qname(n)),
                    Some(help),
                ));
            }
        }
        Ok(())
    }

    pub(super) fn is_ext(n: &Node) -> bool {
        n.is_element() && n.tag_name().namespace() == Some(NAMESPACE)
    }

    pub(super) fn is_std(n: &Node) -> bool {
        n.is_element() && n.tag_name().namespace().is_none()
    }

    /// An unknown child: an error for `compound:` elements, and for unqualified
    /// names close to a known one (a typo); other elements are left to other tools.
    pub(super) fn check_child(
        &self,
        c: &Node,
        std_known: &[&str],
        ext_known: &[&str],
        el: &str,
    ) -> Result<()> {
        let name = c.tag_name().name();
        if Self::is_ext(c) && !ext_known.contains(&name) {
            let place = if EXT_ROBOT.contains(&name) {
                " (it belongs directly inside <robot>)".to_string()
            } else if name == "point" {
                " (it belongs inside a <link>)".to_string()
            } else {
                String::new()
            };
            let all: Vec<&str> = EXT_ROBOT
                .iter()
                .chain(["point", "a", "b", "from", "to"].iter())
                .copied()
                .collect();
            let help = if ext_known.is_empty() {
                "see docs/urdf.md for where each compound: element goes".to_string()
            } else {
                did_you_mean(name, ext_known.iter().copied())
                    .or_else(|| did_you_mean(name, all.iter().copied()))
                    .map(|d| format!("did you mean <compound:{d}>?"))
                    .unwrap_or_else(|| {
                        format!(
                            "allowed here: {}",
                            ext_known
                                .iter()
                                .map(|s| format!("<compound:{s}>"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    })
            };
            let known_anywhere = all.contains(&name);
            let msg = if known_anywhere {
                format!("<compound:{name}> is not allowed here{place}")
            } else {
                format!("unknown element <compound:{name}>")
            };
            return Err(self.err(&self.tag_range(c), el, msg, Some(help)));
        }
        if Self::is_std(c) && !std_known.contains(&name) {
            if let Some(d) = did_you_mean(name, std_known.iter().copied()) {
                return Err(self.err(
                    &self.tag_range(c),
                    el,
                    format!("unknown element <{name}>"),
                    Some(format!("did you mean <{d}>?")),
                ));
            }
        }
        Ok(())
    }

    pub(super) fn std_children(&self, n: &Node<'a, 'i>, tag: &str) -> Vec<Node<'a, 'i>> {
        n.children()
            .filter(|c| Self::is_std(c) && c.tag_name().name() == tag)
            .collect()
    }

    pub(super) fn one_std(
        &self,
        n: &Node<'a, 'i>,
        tag: &str,
        el: &str,
    ) -> Result<Option<Node<'a, 'i>>> {
        let v = self.std_children(n, tag);
        if v.len() > 1 {
            return Err(self.err(
                &self.tag_range(&v[1]),
                el,
                format!("<{tag}> is given more than once"),
                Some("give it once".into()),
            ));
        }
        Ok(v.into_iter().next())
    }

    /// Reject the children of an extension element other than the `compound:`
    /// elements `ext`.
    pub(super) fn no_std_children(&self, n: &Node, el: &str, ext: &[&str]) -> Result<()> {
        for c in n.children().filter(|c| c.is_element()) {
            self.check_child(&c, &[], ext, el)?;
        }
        Ok(())
    }
}
