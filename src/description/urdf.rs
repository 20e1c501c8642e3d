//! URDF import with `compound` extension elements (`docs/urdf.md`).
//!
//! A URDF file describes a kinematic tree: links with inertial data and collision
//! geometry, and revolute, continuous, prismatic and fixed joints. What URDF cannot
//! say — loop closures, linear actuators whose length is a coordinate, named
//! points, the input and output lists, the initial configuration, gravity and
//! proximity limits — is written in elements of the namespace [`NAMESPACE`]
//! (prefix `compound:` by convention), which other URDF tools ignore.
//!
//! The importer reads the whole file with `roxmltree`, which keeps the position of
//! every element and attribute, translates it into the same [`ModelSpec`] the YAML
//! format deserializes into (every name and number keeps its URDF line and column),
//! and hands it to [`crate::compile()`]: all semantic checks are shared with the
//! YAML format, and all of their messages point into the URDF file.
//!
//! Conventions (URDF): the child link frame is parent link frame · joint origin ·
//! joint motion; the inertial origin places the centre of mass and the axes of the
//! inertia tensor, which is rotated into the link frame as I_link = R I Rᵀ. The root
//! link (the only link that is no joint's child) is the fixed `ground`. A link with
//! no `<inertial>` (or zero mass) that hangs on a `fixed` joint is merged into its
//! parent: its collision geometry, points and child joints move to the parent.

use crate::compile::resolve_parameters;
use crate::description::spec::*;
use crate::error::{did_you_mean, Error, Pos, Result, Source};
use crate::math::{mat_mul, rpy, sym_eigenvalues, Mat3, Vec3};
use crate::model::Model;
use roxmltree::{Attribute, Document, Node};
use serde_saphyr::Location;
use std::collections::HashMap;
use std::ops::Range;
use std::path::Path;

/// The XML namespace of the extension elements and attributes:
/// `<robot name="..." xmlns:compound="https://compound.dev/urdf">`.
pub const NAMESPACE: &str = "https://compound.dev/urdf";

/// Read and compile a `.urdf` file (see [`compile_urdf_str`]).
pub fn load_urdf(path: impl AsRef<Path>) -> Result<Model> {
    let path = path.as_ref();
    let text = crate::description::input::read_input(path, "URDF")?;
    compile_urdf_str(&text, &path.display().to_string(), path.parent())
}

/// Compile URDF text (with `compound:` extension elements) into a [`Model`].
///
/// `name` is the file name used in messages. `base_dir` is the directory file
/// references are relative to; `compound` reads no mesh data, so it is only used to
/// name skipped mesh files in messages.
pub fn compile_urdf_str(text: &str, name: &str, base_dir: Option<&Path>) -> Result<Model> {
    let (spec, src) = parse_urdf(text, name, base_dir)?;
    crate::compile::compile(&spec, &src)
}

/// Translate URDF text into the model spec of the YAML format (not yet validated by
/// [`crate::compile()`]), with the source for located messages.
pub fn parse_urdf(text: &str, name: &str, base_dir: Option<&Path>) -> Result<(ModelSpec, Source)> {
    let src = Source {
        name: name.to_string(),
        text: text.to_string(),
    };
    if let Some(at) = ["xmlns:xacro", "<xacro:", "${"]
        .iter()
        .filter_map(|m| text.find(m))
        .min()
    {
        let line = text[..at].matches('\n').count() as u64 + 1;
        let column = text[..at]
            .rsplit('\n')
            .next()
            .map_or(0, |l| l.chars().count()) as u64
            + 1;
        return Err(src.diag(
            Pos {
                line,
                column,
                len: 2,
            },
            "",
            "the file still contains xacro macros (`xacro:` elements or `${…}` substitutions), which compound does not expand",
            Some("expand it with xacro first: `xacro robot.urdf.xacro > robot.urdf`".into()),
        ));
    }
    let doc = match Document::parse(text) {
        Ok(d) => d,
        Err(e) => {
            let p = e.pos();
            let mut msg = e.to_string();
            if let Some(i) = msg.rfind(" at ") {
                if msg[i + 4..].chars().all(|c| c.is_ascii_digit() || c == ':') {
                    msg.truncate(i);
                }
            }
            return Err(src.diag(
                Pos {
                    line: u64::from(p.row),
                    column: u64::from(p.col),
                    len: 1,
                },
                "",
                format!("invalid XML: {msg}"),
                Some("the file must be well-formed XML: check for unclosed tags, unquoted attribute values and stray '<' or '&'".into()),
            ));
        }
    };
    let r = Reader::new(&doc, &src, base_dir);
    let spec = r.read()?;
    Ok((spec, src))
}

// ---------------------------------------------------------------------------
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

const STD_ROBOT: &[&str] = &["link", "joint", "material", "transmission", "gazebo"];
const STD_LINK: &[&str] = &["inertial", "visual", "collision"];
const STD_JOINT: &[&str] = &[
    "origin",
    "parent",
    "child",
    "axis",
    "limit",
    "mimic",
    "dynamics",
    "calibration",
    "safety_controller",
];
const EXT_ROBOT: &[&str] = &[
    "parameter",
    "gravity",
    "actuator",
    "distance",
    "coincident",
    "coordinates",
    "inputs",
    "output",
    "initial",
    "proximity",
];

/// A rigid transform with f64 entries.
#[derive(Clone, Copy, Debug)]
struct Tf {
    rot: Mat3<f64>,
    trans: Vec3<f64>,
}

impl Tf {
    const IDENTITY: Tf = Tf {
        rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        trans: [0.0; 3],
    };
    fn point(&self, p: &Vec3<f64>) -> Vec3<f64> {
        let r = &self.rot;
        let mut out = self.trans;
        for i in 0..3 {
            out[i] += r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2];
        }
        out
    }
    fn then(&self, b: &Tf) -> Tf {
        Tf {
            rot: mat_mul(&self.rot, &b.rot),
            trans: self.point(&b.trans),
        }
    }
}

/// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll).
fn rpy_of(r: &Mat3<f64>) -> Vec3<f64> {
    let sp = (-r[2][0]).clamp(-1.0, 1.0);
    if sp.abs() > 1.0 - 1e-12 {
        [0.0, sp.asin(), (-r[0][1]).atan2(r[1][1])]
    } else {
        [r[2][1].atan2(r[2][2]), sp.asin(), r[1][0].atan2(r[0][0])]
    }
}

/// Rotation matrix of a quaternion (x, y, z, w), normalised.
fn quat_matrix(q: [f64; 4]) -> Option<Mat3<f64>> {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if n.is_nan() || n <= 1e-12 {
        return None;
    }
    let (x, y, z, w) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    Some([
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ])
}

/// Resolves `link`/`point` attributes to a point reference.
type ResolveFn<'x> = dyn Fn(&Attribute, Option<&Attribute>, &str) -> Result<PointRef> + 'x;
/// Finds a link by name (with a located error).
type FindLinkFn<'x> = dyn Fn(&str, &Range<usize>, &str) -> Result<usize> + 'x;

/// An `<origin>`: the transform and the spec pose (with locations).
struct Origin {
    tf: Tf,
    spec: Option<PoseSpec>,
}

/// What a link becomes in the model.
#[derive(Clone)]
struct Target {
    /// Body name in the spec (`ground` for the root link).
    body: String,
    /// Pose of the link frame in the body frame (identity unless merged).
    tf: Tf,
    /// The link is merged into `body`.
    merged: bool,
}

struct LinkInfo<'a, 'i> {
    node: Node<'a, 'i>,
    name: String,
    name_range: Range<usize>,
    massive: bool,
}

struct JointInfo<'a, 'i> {
    node: Node<'a, 'i>,
    name: String,
    name_range: Range<usize>,
    kind: String,
    kind_range: Range<usize>,
    parent: String,
    parent_range: Range<usize>,
    child: String,
    child_range: Range<usize>,
    origin: Origin,
}

struct Reader<'a, 'i> {
    doc: &'a Document<'i>,
    src: &'a Source,
    text: &'i str,
    line_starts: Vec<usize>,
    base_dir: Option<&'a Path>,
}

impl<'a, 'i> Reader<'a, 'i> {
    fn new(doc: &'a Document<'i>, src: &'a Source, base_dir: Option<&'a Path>) -> Self {
        let text = doc.input_text();
        let mut line_starts = vec![0];
        for (i, b) in text.bytes().enumerate() {
            if b == b'\n' {
                line_starts.push(i + 1);
            }
        }
        Reader {
            doc,
            src,
            text,
            line_starts,
            base_dir,
        }
    }

    // ---- positions and errors

    fn pos(&self, range: &Range<usize>) -> Pos {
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

    fn loc(&self, range: &Range<usize>) -> Location {
        let p = self.pos(range);
        make_location(p.line, p.column, p.len)
    }

    fn spanned<T>(&self, v: T, range: &Range<usize>) -> Spanned<T> {
        let l = self.loc(range);
        Spanned::new(v, l, l)
    }

    fn err(
        &self,
        range: &Range<usize>,
        element: impl Into<String>,
        msg: impl Into<String>,
        help: Option<String>,
    ) -> Error {
        self.src.diag(self.pos(range), element, msg, help)
    }

    /// The range of an element's tag name (after `<`).
    fn tag_range(&self, n: &Node) -> Range<usize> {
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

    fn describe(&self, n: &Node) -> String {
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

    // ---- attributes

    fn attr(&self, n: &Node<'a, 'i>, name: &str) -> Option<Attribute<'a, 'i>> {
        n.attributes()
            .find(|a| a.name() == name && a.namespace().is_none())
    }

    fn req(&self, n: &Node<'a, 'i>, name: &str, el: &str) -> Result<Attribute<'a, 'i>> {
        self.attr(n, name).ok_or_else(|| {
            self.err(
                &self.tag_range(n),
                el,
                format!("<{}> needs the attribute `{name}`", self.qname(n)),
                Some(format!("add {name}=\"...\"")),
            )
        })
    }

    fn qname(&self, n: &Node) -> String {
        if n.tag_name().namespace() == Some(NAMESPACE) {
            format!("compound:{}", n.tag_name().name())
        } else {
            n.tag_name().name().to_string()
        }
    }

    fn name_of(&self, a: &Attribute) -> Name {
        self.spanned(a.value().trim().to_string(), &a.range_value())
    }

    /// Whitespace-separated tokens of an attribute value with their byte ranges.
    fn tokens(&self, a: &Attribute) -> Vec<(String, Range<usize>)> {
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
    fn std_number(&self, tok: &str, range: &Range<usize>, el: &str, what: &str) -> Result<f64> {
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
    fn std_list(&self, a: &Attribute, n: usize, el: &str) -> Result<(Vec<f64>, NumList)> {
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

    fn std_scalar(&self, a: &Attribute, el: &str) -> Result<(f64, Num)> {
        let (v, l) = self.std_list(a, 1, el)?;
        Ok((v[0], l.value.into_iter().next().expect("one number")))
    }

    /// A number of an extension attribute: a literal or an expression.
    fn ext_num(&self, a: &Attribute) -> Num {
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
    fn ext_list(&self, a: &Attribute) -> NumList {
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
    fn check_attrs(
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

    fn is_ext(n: &Node) -> bool {
        n.is_element() && n.tag_name().namespace() == Some(NAMESPACE)
    }

    fn is_std(n: &Node) -> bool {
        n.is_element() && n.tag_name().namespace().is_none()
    }

    /// An unknown child: an error for `compound:` elements, and for unqualified
    /// names close to a known one (a typo); other elements are left to other tools.
    fn check_child(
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

    fn std_children(&self, n: &Node<'a, 'i>, tag: &str) -> Vec<Node<'a, 'i>> {
        n.children()
            .filter(|c| Self::is_std(c) && c.tag_name().name() == tag)
            .collect()
    }

    fn one_std(&self, n: &Node<'a, 'i>, tag: &str, el: &str) -> Result<Option<Node<'a, 'i>>> {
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

    // ---- standard elements

    fn origin(&self, n: Option<Node<'a, 'i>>, el: &str) -> Result<Origin> {
        let Some(o) = n else {
            return Ok(Origin {
                tf: Tf::IDENTITY,
                spec: None,
            });
        };
        self.check_attrs(&o, &["xyz", "rpy", "quat_xyzw"], &[], el)?;
        let mut spec = PoseSpec::default();
        let mut tf = Tf::IDENTITY;
        if let Some(a) = self.attr(&o, "xyz") {
            let (v, l) = self.std_list(&a, 3, el)?;
            tf.trans = [v[0], v[1], v[2]];
            spec.xyz = Some(l);
        }
        let rpy_a = self.attr(&o, "rpy");
        if let Some(a) = self.attr(&o, "quat_xyzw") {
            if rpy_a.is_some() {
                return Err(self.err(
                    &a.range_qname(),
                    el,
                    "both `rpy` and `quat_xyzw` are given",
                    Some("give the orientation one way".into()),
                ));
            }
            let toks = self.tokens(&a);
            let mut q = [0.0; 4];
            if toks.len() != 4 {
                return Err(self.err(
                    &a.range_value(),
                    el,
                    format!("`quat_xyzw` needs 4 numbers (x y z w), got {}", toks.len()),
                    None,
                ));
            }
            for (i, (t, r)) in toks.iter().enumerate() {
                q[i] = self.std_number(t, r, el, "quat_xyzw")?;
            }
            let Some(rot) = quat_matrix(q) else {
                return Err(self.err(&a.range_value(), el, "the quaternion is zero", None));
            };
            let e = rpy_of(&rot);
            tf.rot = rot;
            let nums = e
                .iter()
                .map(|v| self.spanned(NumSpec::Value(*v), &a.range_value()))
                .collect();
            spec.rpy = Some(self.spanned(nums, &a.range_value()));
        } else if let Some(a) = rpy_a {
            let (v, l) = self.std_list(&a, 3, el)?;
            tf.rot = rpy(v[0], v[1], v[2]);
            spec.rpy = Some(l);
        }
        Ok(Origin {
            tf,
            spec: Some(spec),
        })
    }

    fn read(&self) -> Result<ModelSpec> {
        let root = self.doc.root_element();
        for ns in root.namespaces() {
            if ns.name() == Some("compound") && ns.uri() != NAMESPACE {
                return Err(self.err(
                    &self.tag_range(&root),
                    "robot",
                    format!(
                        "the prefix `compound` is bound to \"{}\", not to the compound namespace",
                        ns.uri()
                    ),
                    Some(format!("write xmlns:compound=\"{NAMESPACE}\"")),
                ));
            }
        }
        if root.tag_name().name() != "robot" || root.tag_name().namespace().is_some() {
            return Err(self.err(
                &self.tag_range(&root),
                "",
                format!(
                    "the root element is <{}>, expected <robot>",
                    self.qname(&root)
                ),
                Some("a URDF file is a single <robot name=\"...\"> element".into()),
            ));
        }
        for c in root.children().filter(|c| c.is_element()) {
            self.check_child(&c, STD_ROBOT, EXT_ROBOT, "robot")?;
        }
        let robot_name = root.attribute("name").map(|s| s.to_string());

        // ---- links
        let mut links: Vec<LinkInfo> = Vec::new();
        for l in self.std_children(&root, "link") {
            let a = self.req(&l, "name", "link")?;
            let name = a.value().trim().to_string();
            let el = format!("link '{name}'");
            if let Some(first) = links.iter().find(|x| x.name == name) {
                return Err(self.err(
                    &a.range_value(),
                    &el,
                    format!(
                        "duplicate link name (first declared at line {})",
                        self.pos(&first.name_range).line
                    ),
                    Some("link names must be unique".into()),
                ));
            }
            for c in l.children().filter(|c| c.is_element()) {
                self.check_child(&c, STD_LINK, &["point"], &el)?;
            }
            let massive = match self.one_std(&l, "inertial", &el)? {
                Some(i) => match self.one_std(&i, "mass", &el)? {
                    Some(m) => match self.attr(&m, "value") {
                        Some(v) => self.std_scalar(&v, &el)?.0 != 0.0,
                        None => false,
                    },
                    None => false,
                },
                None => false,
            };
            links.push(LinkInfo {
                node: l,
                name,
                name_range: a.range_value(),
                massive,
            });
        }
        if links.is_empty() {
            return Err(self.err(
                &self.tag_range(&root),
                "robot",
                "the robot has no <link>",
                Some("describe the bodies as <link name=\"...\"> elements".into()),
            ));
        }
        let link_names: Vec<&str> = links.iter().map(|l| l.name.as_str()).collect();
        let find_link = |name: &str, range: &Range<usize>, el: &str| -> Result<usize> {
            link_names.iter().position(|l| *l == name).ok_or_else(|| {
                let help = did_you_mean(name, link_names.iter().copied())
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| format!("links: {}", link_names.join(", ")));
                self.err(range, el, format!("unknown link '{name}'"), Some(help))
            })
        };

        // ---- joints (first pass: structure)
        let mut joints: Vec<JointInfo> = Vec::new();
        for j in self.std_children(&root, "joint") {
            let a = self.req(&j, "name", "joint")?;
            let name = a.value().trim().to_string();
            let el = format!("joint '{name}'");
            if let Some(first) = joints.iter().find(|x| x.name == name) {
                return Err(self.err(
                    &a.range_value(),
                    &el,
                    format!(
                        "duplicate joint name (first declared at line {})",
                        self.pos(&first.name_range).line
                    ),
                    Some("joint names must be unique".into()),
                ));
            }
            self.check_attrs(&j, &["name", "type"], &["coordinate"], &el)?;
            for c in j.children().filter(|c| c.is_element()) {
                self.check_child(&c, STD_JOINT, &[], &el)?;
            }
            let t = self.req(&j, "type", &el)?;
            let kind = t.value().trim().to_string();
            match kind.as_str() {
                "revolute" | "continuous" | "prismatic" | "fixed" => {}
                "floating" | "planar" | "spherical" => {
                    return Err(self.err(
                        &t.range_value(),
                        &el,
                        format!("joint type '{kind}' is not supported"),
                        Some("compound reads revolute, continuous, prismatic and fixed joints; build other joints from these (a chain of revolute joints through massive links), or close loops with <compound:coincident>".into()),
                    ))
                }
                _ => {
                    let help = did_you_mean(
                        &kind,
                        ["revolute", "continuous", "prismatic", "fixed"],
                    )
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| {
                        "use revolute, continuous, prismatic or fixed".into()
                    });
                    return Err(self.err(
                        &t.range_value(),
                        &el,
                        format!("unknown joint type '{kind}'"),
                        Some(help),
                    ));
                }
            }
            let link_ref = |tag: &str| -> Result<(String, Range<usize>)> {
                let Some(n) = self.one_std(&j, tag, &el)? else {
                    return Err(self.err(
                        &self.tag_range(&j),
                        &el,
                        format!("the joint has no <{tag} link=\"...\"/>"),
                        Some(format!("add <{tag} link=\"LINK\"/>")),
                    ));
                };
                self.check_attrs(&n, &["link"], &[], &el)?;
                let a = self.req(&n, "link", &el)?;
                let v = a.value().trim().to_string();
                find_link(&v, &a.range_value(), &el)?;
                Ok((v, a.range_value()))
            };
            let (parent, parent_range) = link_ref("parent")?;
            let (child, child_range) = link_ref("child")?;
            if parent == child {
                return Err(self.err(
                    &child_range,
                    &el,
                    "a joint cannot connect a link to itself",
                    None,
                ));
            }
            if let Some(o) = joints.iter().find(|x| x.child == child) {
                return Err(self.err(
                    &child_range,
                    &el,
                    format!("link '{child}' is already the child of joint '{}'; the joints must form a tree (one parent per link)", o.name),
                    Some("close kinematic loops with <compound:coincident> or <compound:distance> instead of a second joint".into()),
                ));
            }
            let origin = self.origin(self.one_std(&j, "origin", &el)?, &el)?;
            joints.push(JointInfo {
                node: j,
                name,
                name_range: a.range_value(),
                kind,
                kind_range: t.range_value(),
                parent,
                parent_range,
                child,
                child_range,
                origin,
            });
        }

        // ---- the root and the targets of the links
        let roots: Vec<usize> = (0..links.len())
            .filter(|&i| !joints.iter().any(|j| j.child == links[i].name))
            .collect();
        if roots.len() != 1 {
            let (range, msg, help) = if roots.is_empty() {
                (
                    self.tag_range(&root),
                    "every link is the child of a joint, so there is no root link (the joints form a loop)".to_string(),
                    "one link, the fixed base, must be no joint's child; close loops with <compound:coincident> or <compound:distance>".to_string(),
                )
            } else {
                let names: Vec<&str> = roots.iter().map(|&i| links[i].name.as_str()).collect();
                (
                    links[roots[1]].name_range.clone(),
                    format!(
                        "the links {} are not connected by joints: a URDF has exactly one root link",
                        names.join(", ")
                    ),
                    "connect each link to the tree with a <joint> (type fixed if it does not move)".to_string(),
                )
            };
            return Err(self.err(&range, "robot", msg, Some(help)));
        }
        let root_idx = roots[0];
        for (i, l) in links.iter().enumerate() {
            if i != root_idx && l.name == "ground" {
                return Err(self.err(
                    &l.name_range,
                    format!("link '{}'", l.name),
                    "the name 'ground' is reserved for the fixed world frame (the root link)",
                    Some("rename the link; only the root link may be called 'ground'".into()),
                ));
            }
        }
        let mut targets: Vec<Option<Target>> = vec![None; links.len()];
        targets[root_idx] = Some(Target {
            body: "ground".into(),
            tf: Tf::IDENTITY,
            merged: false,
        });
        // Joints in parent-before-child order (also detects links cut off by a cycle).
        let mut order: Vec<usize> = Vec::new();
        loop {
            let before = order.len();
            for (ji, j) in joints.iter().enumerate() {
                if order.contains(&ji) {
                    continue;
                }
                let p = link_names.iter().position(|l| *l == j.parent).unwrap_or(0);
                let c = link_names.iter().position(|l| *l == j.child).unwrap_or(0);
                let Some(pt) = targets[p].clone() else {
                    continue;
                };
                order.push(ji);
                targets[c] = Some(if links[c].massive {
                    Target {
                        body: j.child.clone(),
                        tf: Tf::IDENTITY,
                        merged: false,
                    }
                } else if j.kind == "fixed" {
                    Target {
                        body: pt.body.clone(),
                        tf: pt.tf.then(&j.origin.tf),
                        merged: true,
                    }
                } else {
                    return Err(self.err(
                        &links[c].name_range,
                        format!("link '{}'", j.child),
                        format!(
                            "the link moves (joint '{}' is {}) but has no mass",
                            j.name, j.kind
                        ),
                        Some("give it an <inertial> with <mass value=\"...\"> > 0 and an <inertia>; only links on fixed joints may be massless (they are merged into their parent)".into()),
                    ));
                });
            }
            if order.len() == joints.len() {
                break;
            }
            if order.len() == before {
                let j = joints
                    .iter()
                    .enumerate()
                    .find(|(i, _)| !order.contains(i))
                    .map(|(_, j)| j)
                    .expect("an unordered joint");
                return Err(self.err(
                    &j.parent_range,
                    format!("joint '{}'", j.name),
                    format!(
                        "link '{}' is not connected to the root link: its chain of parents forms a loop",
                        j.parent
                    ),
                    Some("the joints must form a tree; close loops with <compound:coincident> or <compound:distance>".into()),
                ));
            }
        }
        let targets: Vec<Target> = targets
            .into_iter()
            .map(|t| {
                t.unwrap_or(Target {
                    body: "ground".into(),
                    tf: Tf::IDENTITY,
                    merged: false,
                })
            })
            .collect();
        let link_index = |name: &str| link_names.iter().position(|l| *l == name).unwrap_or(0);

        // ---- parameters (needed to place points of merged links)
        let mut parameters: HashMap<Name, Num> = HashMap::new();
        for p in root
            .children()
            .filter(|c| Self::is_ext(c) && c.tag_name().name() == "parameter")
        {
            let el = "compound:parameter";
            self.check_attrs(&p, &["name", "value"], &[], el)?;
            let n = self.req(&p, "name", el)?;
            let v = self.req(&p, "value", el)?;
            let name = self.name_of(&n);
            if let Some((k, _)) = parameters.iter().find(|(k, _)| k.value == name.value) {
                return Err(self.err(
                    &n.range_value(),
                    format!("parameter '{}'", name.value),
                    format!(
                        "duplicate parameter (first declared at line {})",
                        k.referenced.line()
                    ),
                    None,
                ));
            }
            parameters.insert(name, self.ext_num(&v));
        }
        let ctx = resolve_parameters(self.src, &parameters)?;

        // ---- bodies, ground, points and geometry
        let mut bodies: Vec<BodySpec> = Vec::new();
        let mut ground = GroundSpec {
            points: HashMap::new(),
            geometry: Vec::new(),
        };
        // Points added to each body: name -> (link it was declared on, range).
        let mut point_owner: HashMap<(String, String), (String, Range<usize>)> = HashMap::new();
        let mut mesh_only: HashMap<String, String> = HashMap::new();
        let mut geometry_of: HashMap<String, Vec<GeometrySpec>> = HashMap::new();
        let mut points_of: HashMap<String, Vec<(Name, NumList)>> = HashMap::new();
        for (li, l) in links.iter().enumerate() {
            let el = format!("link '{}'", l.name);
            let t = &targets[li];
            if !t.merged && li != root_idx {
                bodies.push(self.body(l, &el)?);
            }
            // geometry
            let mut meshes = Vec::new();
            for c in self.std_children(&l.node, "collision") {
                if let Some(g) = self.collision(&c, t, &el, &mut meshes)? {
                    geometry_of.entry(t.body.clone()).or_default().push(g);
                }
            }
            if !meshes.is_empty() {
                mesh_only.entry(t.body.clone()).or_insert(meshes.join(", "));
            }
            // points
            for p in l
                .node
                .children()
                .filter(|c| Self::is_ext(c) && c.tag_name().name() == "point")
            {
                let pel = format!("point of {el}");
                self.check_attrs(&p, &["name", "xyz"], &[], &pel)?;
                let n = self.req(&p, "name", &pel)?;
                let name = self.name_of(&n);
                let pel = format!("point '{}' of {el}", name.value);
                if name.value == "origin" {
                    return Err(self.err(
                        &n.range_value(),
                        &pel,
                        "the point name 'origin' is reserved (it is the link frame origin)",
                        Some("choose another name".into()),
                    ));
                }
                let xyz = match self.attr(&p, "xyz") {
                    Some(a) => self.ext_list(&a),
                    None => {
                        return Err(self.err(
                            &self.tag_range(&p),
                            &pel,
                            "<compound:point> needs `xyz` (its position in the link frame)",
                            Some("add xyz=\"x y z\"".into()),
                        ))
                    }
                };
                let key = (t.body.clone(), name.value.clone());
                if let Some((owner, r)) = point_owner.get(&key) {
                    let msg = if *owner == l.name {
                        format!(
                            "duplicate point name (first declared at line {})",
                            self.pos(r).line
                        )
                    } else {
                        format!(
                            "the link is merged into '{}' (it has no mass and hangs on a fixed joint), which already has a point '{}' (line {})",
                            t.body,
                            name.value,
                            self.pos(r).line
                        )
                    };
                    return Err(self.err(
                        &n.range_value(),
                        &pel,
                        msg,
                        Some("point names must be unique per body".into()),
                    ));
                }
                point_owner.insert(key, (l.name.clone(), n.range_value()));
                let xyz = if t.merged {
                    let v = ctx.vec3(&xyz, &pel, "xyz")?;
                    let w = t.tf.point(&v);
                    let nums = w
                        .iter()
                        .map(|x| Spanned::new(NumSpec::Value(*x), xyz.referenced, xyz.defined))
                        .collect();
                    Spanned::new(nums, xyz.referenced, xyz.defined)
                } else {
                    xyz
                };
                points_of
                    .entry(t.body.clone())
                    .or_default()
                    .push((name, xyz));
            }
        }
        for b in bodies.iter_mut() {
            if let Some(g) = geometry_of.remove(&b.name.value) {
                b.geometry = g;
            }
            for (n, v) in points_of.remove(&b.name.value).unwrap_or_default() {
                b.points.insert(n, v);
            }
        }
        ground.geometry = geometry_of.remove("ground").unwrap_or_default();
        for (n, v) in points_of.remove("ground").unwrap_or_default() {
            ground.points.insert(n, v);
        }

        // ---- joints (second pass: spec)
        let mut jspecs: Vec<JointSpec> = Vec::new();
        let mut mimics: Vec<(usize, ConstraintSpec)> = Vec::new();
        let mut joint_coord: HashMap<String, Name> = HashMap::new();
        let mut default_inputs: Vec<(usize, Name)> = Vec::new();
        for j in &joints {
            let el = format!("joint '{}'", j.name);
            let c = link_index(&j.child);
            if targets[c].merged {
                continue; // a massless link on a fixed joint: merged into its parent
            }
            let p = link_index(&j.parent);
            let pt = &targets[p];
            let origin = if pt.merged {
                let tf = pt.tf.then(&j.origin.tf);
                let r = j.name_range.clone();
                let e = rpy_of(&tf.rot);
                let xyz = tf
                    .trans
                    .iter()
                    .map(|v| self.spanned(NumSpec::Value(*v), &r))
                    .collect();
                let rpyv = e
                    .iter()
                    .map(|v| self.spanned(NumSpec::Value(*v), &r))
                    .collect();
                Some(PoseSpec {
                    xyz: Some(self.spanned(xyz, &r)),
                    rpy: Some(self.spanned(rpyv, &r)),
                })
            } else {
                j.origin.spec.clone()
            };
            let kind = match j.kind.as_str() {
                "revolute" | "continuous" => JointType::Revolute,
                "prismatic" => JointType::Prismatic,
                _ => JointType::Fixed,
            };
            let moving = kind != JointType::Fixed;
            let coord_attr = j.node.attribute_node((NAMESPACE, "coordinate"));
            let coordinate = if moving {
                let n = match &coord_attr {
                    Some(a) => self.name_of(a),
                    None => self.spanned(j.name.clone(), &j.name_range),
                };
                joint_coord.insert(j.name.clone(), n.clone());
                Some(n)
            } else {
                if coord_attr.is_some() {
                    return Err(self.err(
                        &j.name_range,
                        &el,
                        "a fixed joint has no coordinate",
                        Some("remove compound:coordinate".into()),
                    ));
                }
                None
            };
            let axis = if moving {
                match self.one_std(&j.node, "axis", &el)? {
                    Some(a) => {
                        self.check_attrs(&a, &["xyz"], &[], &el)?;
                        let x = self.req(&a, "xyz", &el)?;
                        Some(self.std_list(&x, 3, &el)?.1)
                    }
                    None => {
                        let r = j.kind_range.clone();
                        let nums = [1.0, 0.0, 0.0]
                            .iter()
                            .map(|v| self.spanned(NumSpec::Value(*v), &r))
                            .collect();
                        Some(self.spanned(nums, &r))
                    }
                }
            } else {
                None
            };
            let mut limits = None;
            if let Some(l) = self.one_std(&j.node, "limit", &el)? {
                self.check_attrs(
                    &l,
                    &[
                        "lower",
                        "upper",
                        "effort",
                        "velocity",
                        "acceleration",
                        "deceleration",
                        "jerk",
                    ],
                    &[],
                    &el,
                )?;
                for a in l.attributes() {
                    self.std_scalar(&a, &el)?;
                }
                let lo = self.attr(&l, "lower");
                let hi = self.attr(&l, "upper");
                if matches!(j.kind.as_str(), "revolute" | "prismatic")
                    && (lo.is_some() || hi.is_some())
                {
                    let num = |a: &Option<Attribute>| -> Result<Num> {
                        match a {
                            Some(a) => Ok(self.std_scalar(a, &el)?.1),
                            None => Ok(self.spanned(NumSpec::Value(0.0), &self.tag_range(&l))),
                        }
                    };
                    limits = Some(self.spanned(vec![num(&lo)?, num(&hi)?], &self.tag_range(&l)));
                }
            }
            if let Some(m) = self.one_std(&j.node, "mimic", &el)? {
                if !moving {
                    return Err(self.err(
                        &self.tag_range(&m),
                        &el,
                        "a fixed joint cannot mimic another joint",
                        Some("remove <mimic>".into()),
                    ));
                }
                self.check_attrs(&m, &["joint", "multiplier", "offset"], &[], &el)?;
                let lead = self.req(&m, "joint", &el)?;
                let ratio = self
                    .attr(&m, "multiplier")
                    .map(|a| self.std_scalar(&a, &el).map(|x| x.1))
                    .transpose()?;
                let offset = self
                    .attr(&m, "offset")
                    .map(|a| self.std_scalar(&a, &el).map(|x| x.1))
                    .transpose()?;
                mimics.push((
                    m.range().start,
                    ConstraintSpec {
                        name: Some(self.spanned(format!("mimic {}", j.name), &self.tag_range(&m))),
                        kind: self.spanned(ConstraintType::Mimic, &self.tag_range(&m)),
                        a: None,
                        b: None,
                        length: None,
                        planar: None,
                        normal: None,
                        coordinate: coordinate.clone(),
                        leader: Some(self.name_of(&lead)),
                        ratio,
                        offset,
                    },
                ));
            } else if let Some(c) = &coordinate {
                default_inputs.push((j.node.range().start, c.clone()));
            }
            jspecs.push(JointSpec {
                name: self.spanned(j.name.clone(), &j.name_range),
                kind: self.spanned(kind, &j.kind_range),
                parent: self.spanned(pt.body.clone(), &j.parent_range),
                child: self.spanned(j.child.clone(), &j.child_range),
                origin,
                axis,
                coordinate,
                coordinates: None,
                limits,
                initial: None,
            });
        }
        // Mimic leaders are joint names in URDF: translate to coordinate names.
        for (_, m) in mimics.iter_mut() {
            if let Some(l) = &mut m.leader {
                match joint_coord.get(&l.value) {
                    Some(c) => l.value = c.value.clone(),
                    None => {
                        let names: Vec<&str> = joint_coord.keys().map(|s| s.as_str()).collect();
                        let help = did_you_mean(&l.value, names.iter().copied())
                            .map(|d| format!("did you mean '{d}'?"))
                            .unwrap_or_else(|| {
                                "name a revolute, continuous or prismatic joint".into()
                            });
                        return Err(self.src.diag(
                            crate::error::Pos::from_location(&l.referenced),
                            m.name.as_ref().map(|n| n.value.clone()).unwrap_or_default(),
                            format!("unknown joint '{}' (or it has no coordinate)", l.value),
                            Some(help),
                        ));
                    }
                }
            }
        }

        // ---- extension elements at the top level
        let resolve = |link_attr: &Attribute,
                       point_attr: Option<&Attribute>,
                       el: &str|
         -> Result<PointRef> {
            let lname = link_attr.value().trim();
            let li = find_link(lname, &link_attr.range_value(), el)?;
            let t = &targets[li];
            let pname = point_attr
                .map(|a| a.value().trim().to_string())
                .unwrap_or_else(|| "origin".into());
            let prange = point_attr
                .map(|a| a.range_value())
                .unwrap_or(link_attr.range_value());
            if pname != "origin" {
                match point_owner.get(&(t.body.clone(), pname.clone())) {
                    Some((owner, _)) if owner == lname => {}
                    _ => {
                        let mut names: Vec<&str> = point_owner
                            .iter()
                            .filter(|(_, (o, _))| o == lname)
                            .map(|((_, p), _)| p.as_str())
                            .collect();
                        names.sort();
                        names.insert(0, "origin");
                        let help = did_you_mean(&pname, names.iter().copied())
                            .map(|d| format!("did you mean '{d}'?"))
                            .unwrap_or_else(|| format!("points of '{lname}': {} (declare others with <compound:point> inside the <link>)", names.join(", ")));
                        return Err(self.err(
                            &prange,
                            el,
                            format!("link '{lname}' has no point '{pname}'"),
                            Some(help),
                        ));
                    }
                }
            } else if t.merged {
                return Err(self.err(
                    &link_attr.range_value(),
                    el,
                    format!("link '{lname}' has no mass and is merged into '{}', so its origin is not a point of a body", t.body),
                    Some(format!("declare <compound:point name=\"...\" xyz=\"0 0 0\"/> inside link '{lname}' and refer to it")),
                ));
            }
            Ok(PointRef {
                body: self.spanned(t.body.clone(), &link_attr.range_value()),
                point: self.spanned(pname, &prange),
            })
        };
        let point_ref = |n: &Node<'a, 'i>, tag: &str, el: &str| -> Result<PointRef> {
            let v: Vec<Node> = n
                .children()
                .filter(|c| Self::is_ext(c) && c.tag_name().name() == tag)
                .collect();
            let Some(c) = v.first() else {
                return Err(self.err(
                    &self.tag_range(n),
                    el,
                    format!("missing <compound:{tag} link=\"...\" point=\"...\"/>"),
                    Some("add it; `point` may be omitted for the link origin".into()),
                ));
            };
            if v.len() > 1 {
                return Err(self.err(
                    &self.tag_range(&v[1]),
                    el,
                    format!("<compound:{tag}> is given twice"),
                    None,
                ));
            }
            self.check_attrs(c, &["link", "point"], &[], el)?;
            let l = self.req(c, "link", el)?;
            resolve(&l, self.attr(c, "point").as_ref(), el)
        };
        let no_std_children = |n: &Node, el: &str, ext: &[&str]| -> Result<()> {
            for c in n.children().filter(|c| c.is_element()) {
                self.check_child(&c, &[], ext, el)?;
            }
            Ok(())
        };

        let mut gravity = None;
        let mut actuators = Vec::new();
        let mut constraints: Vec<(usize, ConstraintSpec)> = mimics;
        let mut coordinates = None;
        let mut inputs: Option<Vec<Name>> = None;
        let mut outputs = Vec::new();
        let mut initial: HashMap<Name, Num> = HashMap::new();
        let mut proximity = Vec::new();
        for e in root.children().filter(|c| Self::is_ext(c)) {
            let tag = e.tag_name().name();
            let el = self.describe(&e);
            match tag {
                "parameter" => {}
                "gravity" => {
                    self.check_attrs(&e, &["xyz"], &[], &el)?;
                    no_std_children(&e, &el, &[])?;
                    if gravity.is_some() {
                        return Err(self.err(
                            &self.tag_range(&e),
                            &el,
                            "gravity is given twice",
                            None,
                        ));
                    }
                    gravity = Some(self.ext_list(&self.req(&e, "xyz", &el)?));
                }
                "actuator" => {
                    self.check_attrs(
                        &e,
                        &["name", "type", "coordinate", "lower", "upper", "initial"],
                        &[],
                        &el,
                    )?;
                    no_std_children(&e, &el, &["from", "to"])?;
                    let name = self.name_of(&self.req(&e, "name", &el)?);
                    let kind = match self.attr(&e, "type") {
                        None => None,
                        Some(a) if a.value().trim() == "linear" => {
                            Some(self.spanned(ActuatorType::Linear, &a.range_value()))
                        }
                        Some(a) => {
                            return Err(self.err(
                                &a.range_value(),
                                &el,
                                format!("unknown actuator type '{}'", a.value()),
                                Some("the only type is `linear`".into()),
                            ))
                        }
                    };
                    let coordinate = self.name_of(&self.req(&e, "coordinate", &el)?);
                    let limits = self.ext_limits(&e, &el)?;
                    let initial = self.attr(&e, "initial").map(|a| self.ext_num(&a));
                    actuators.push(ActuatorSpec {
                        name,
                        kind,
                        coordinate,
                        from: point_ref(&e, "from", &el)?,
                        to: point_ref(&e, "to", &el)?,
                        limits,
                        initial,
                    });
                }
                "distance" | "coincident" => {
                    let allowed: &[&str] = if tag == "distance" {
                        &["name", "length"]
                    } else {
                        &["name", "planar", "normal"]
                    };
                    self.check_attrs(&e, allowed, &[], &el)?;
                    no_std_children(&e, &el, &["a", "b"])?;
                    let name = self.attr(&e, "name").map(|a| self.name_of(&a));
                    let kind_range = self.tag_range(&e);
                    let (kind, length, planar, normal) = if tag == "distance" {
                        let l = self.req(&e, "length", &el)?;
                        (ConstraintType::Distance, Some(self.ext_num(&l)), None, None)
                    } else {
                        let planar = match self.attr(&e, "planar") {
                            None => None,
                            Some(a) => match a.value().trim() {
                                "true" | "1" => Some(true),
                                "false" | "0" => Some(false),
                                v => {
                                    return Err(self.err(
                                        &a.range_value(),
                                        &el,
                                        format!("`planar` must be true or false, got '{v}'"),
                                        None,
                                    ))
                                }
                            },
                        };
                        let normal = match self.attr(&e, "normal") {
                            None => None,
                            Some(a) => {
                                let ax = match a.value().trim() {
                                    "x" => Axis::X,
                                    "y" => Axis::Y,
                                    "z" => Axis::Z,
                                    v => {
                                        return Err(self.err(
                                            &a.range_value(),
                                            &el,
                                            format!("`normal` must be x, y or z, got '{v}'"),
                                            None,
                                        ))
                                    }
                                };
                                Some(self.spanned(ax, &a.range_value()))
                            }
                        };
                        (ConstraintType::Coincident, None, planar, normal)
                    };
                    constraints.push((
                        e.range().start,
                        ConstraintSpec {
                            name,
                            kind: self.spanned(kind, &kind_range),
                            a: Some(point_ref(&e, "a", &el)?),
                            b: Some(point_ref(&e, "b", &el)?),
                            length,
                            planar,
                            normal,
                            coordinate: None,
                            leader: None,
                            ratio: None,
                            offset: None,
                        },
                    ));
                }
                "coordinates" => {
                    self.check_attrs(&e, &["order"], &[], &el)?;
                    no_std_children(&e, &el, &[])?;
                    if coordinates.is_some() {
                        return Err(self.err(
                            &self.tag_range(&e),
                            &el,
                            "<compound:coordinates> is given twice",
                            None,
                        ));
                    }
                    let a = self.req(&e, "order", &el)?;
                    let names = self
                        .tokens(&a)
                        .into_iter()
                        .map(|(t, r)| self.spanned(t.to_string(), &r))
                        .collect();
                    coordinates = Some(self.spanned(names, &a.range_value()));
                }
                "inputs" => {
                    self.check_attrs(&e, &["coordinates"], &[], &el)?;
                    no_std_children(&e, &el, &[])?;
                    if inputs.is_some() {
                        return Err(self.err(
                            &self.tag_range(&e),
                            &el,
                            "<compound:inputs> is given twice",
                            Some("list all inputs in one element".into()),
                        ));
                    }
                    let a = self.req(&e, "coordinates", &el)?;
                    inputs = Some(
                        self.tokens(&a)
                            .into_iter()
                            .map(|(t, r)| self.spanned(t.to_string(), &r))
                            .collect(),
                    );
                }
                "output" => {
                    self.check_attrs(
                        &e,
                        &[
                            "name",
                            "link",
                            "point",
                            "component",
                            "coordinate",
                            "rotation",
                        ],
                        &[],
                        &el,
                    )?;
                    no_std_children(&e, &el, &[])?;
                    outputs.push(self.output(&e, &el, &resolve, &targets, &find_link)?);
                }
                "initial" => {
                    self.check_attrs(&e, &["coordinate", "value"], &[], &el)?;
                    no_std_children(&e, &el, &[])?;
                    let c = self.name_of(&self.req(&e, "coordinate", &el)?);
                    let v = self.ext_num(&self.req(&e, "value", &el)?);
                    if let Some((k, _)) = initial.iter().find(|(k, _)| k.value == c.value) {
                        return Err(self.src.diag(
                            crate::error::Pos::from_location(&c.referenced),
                            &el,
                            format!(
                                "coordinate '{}' already has an initial value (line {})",
                                c.value,
                                k.referenced.line()
                            ),
                            Some("give it once".into()),
                        ));
                    }
                    initial.insert(c, v);
                }
                "proximity" => {
                    self.check_attrs(&e, &["a", "b", "margin", "stiffness", "delta"], &[], &el)?;
                    no_std_children(&e, &el, &[])?;
                    let side = |attr: &str| -> Result<Name> {
                        let a = self.req(&e, attr, &el)?;
                        let li = find_link(a.value().trim(), &a.range_value(), &el)?;
                        let body = targets[li].body.clone();
                        if let Some(m) = mesh_only.get(&body) {
                            let has_primitive = if body == "ground" {
                                !ground.geometry.is_empty()
                            } else {
                                bodies
                                    .iter()
                                    .any(|b| b.name.value == body && !b.geometry.is_empty())
                            };
                            if !has_primitive {
                                return Err(self.err(
                                    &a.range_value(),
                                    &el,
                                    format!("link '{}' has only mesh collision geometry ({m}), which compound does not read", a.value().trim()),
                                    Some("add a <collision> with a <box>, <cylinder>, <sphere> or <capsule> approximating it".into()),
                                ));
                            }
                        }
                        Ok(self.spanned(body, &a.range_value()))
                    };
                    let a = side("a")?;
                    let b = side("b")?;
                    proximity.push(ProximitySpec {
                        a,
                        b,
                        margin: self.ext_num(&self.req(&e, "margin", &el)?),
                        stiffness: self.attr(&e, "stiffness").map(|a| self.ext_num(&a)),
                        delta: self.attr(&e, "delta").map(|a| self.ext_num(&a)),
                    });
                }
                _ => {} // rejected by check_child above
            }
        }
        constraints.sort_by_key(|(p, _)| *p);
        let inputs = match inputs {
            Some(v) => v,
            None => {
                // Plain URDF: every joint coordinate that does not mimic another.
                default_inputs.sort_by_key(|(p, _)| *p);
                default_inputs.into_iter().map(|(_, n)| n).collect()
            }
        };

        Ok(ModelSpec {
            name: robot_name,
            parameters,
            gravity,
            ground: Some(ground),
            bodies,
            joints: jspecs,
            actuators,
            constraints: constraints.into_iter().map(|(_, c)| c).collect(),
            coordinates,
            inputs,
            outputs,
            initial,
            proximity,
            hydraulics: Vec::new(),
        })
    }

    fn ext_limits(&self, e: &Node<'a, 'i>, el: &str) -> Result<Option<NumList>> {
        let lo = self.attr(e, "lower");
        let hi = self.attr(e, "upper");
        match (&lo, &hi) {
            (None, None) => Ok(None),
            (Some(l), Some(h)) => {
                let r = l.range_value().start.min(h.range_value().start)
                    ..l.range_value().end.max(h.range_value().end);
                Ok(Some(
                    self.spanned(vec![self.ext_num(l), self.ext_num(h)], &r),
                ))
            }
            _ => Err(self.err(
                &self.tag_range(e),
                el,
                "give both `lower` and `upper`, or neither",
                None,
            )),
        }
    }

    fn output(
        &self,
        e: &Node<'a, 'i>,
        el: &str,
        resolve: &ResolveFn,
        targets: &[Target],
        find_link: &FindLinkFn,
    ) -> Result<OutputSpec> {
        let name = self.attr(e, "name").map(|a| self.name_of(&a));
        let link = self.attr(e, "link");
        let point = self.attr(e, "point");
        let comp = self.attr(e, "component");
        let coord = self.attr(e, "coordinate");
        let rot = self.attr(e, "rotation");
        let forms = usize::from(point.is_some())
            + usize::from(coord.is_some())
            + usize::from(rot.is_some());
        if forms != 1 {
            return Err(self.err(
                &self.tag_range(e),
                el,
                "an output needs exactly one of `point` (with `link` and `component`), `coordinate` or `rotation` (with `link`)",
                Some("e.g. <compound:output name=\"x_tip\" link=\"stick\" point=\"B2\" component=\"x\"/>".into()),
            ));
        }
        let mut out = OutputSpec {
            name,
            point: None,
            component: None,
            coordinate: None,
            rotation: None,
        };
        if let Some(c) = &coord {
            if link.is_some() || comp.is_some() {
                return Err(self.err(
                    &self.tag_range(e),
                    el,
                    "a coordinate output takes no `link` or `component`",
                    None,
                ));
            }
            out.coordinate = Some(self.name_of(c));
            return Ok(out);
        }
        let Some(link) = link else {
            return Err(self.err(&self.tag_range(e), el, "this output needs `link`", None));
        };
        if let Some(p) = &point {
            let r = resolve(&link, Some(p), el)?;
            let Some(c) = comp else {
                return Err(self.err(
                    &self.tag_range(e),
                    el,
                    "a point output needs component=\"x\", \"y\" or \"z\"",
                    None,
                ));
            };
            let ax = match c.value().trim() {
                "x" => Axis::X,
                "y" => Axis::Y,
                "z" => Axis::Z,
                v => {
                    return Err(self.err(
                        &c.range_value(),
                        el,
                        format!("`component` must be x, y or z, got '{v}'"),
                        None,
                    ))
                }
            };
            if out.name.is_none() {
                out.name = Some(self.spanned(
                    format!(
                        "{}.{}.{}",
                        link.value().trim(),
                        p.value().trim(),
                        c.value().trim()
                    ),
                    &self.tag_range(e),
                ));
            }
            out.point = Some(r);
            out.component = Some(self.spanned(ax, &c.range_value()));
            return Ok(out);
        }
        if comp.is_some() {
            return Err(self.err(
                &self.tag_range(e),
                el,
                "`component` goes with `point`",
                None,
            ));
        }
        let rot = rot.expect("one form is given");
        let li = find_link(link.value().trim(), &link.range_value(), el)?;
        let t = &targets[li];
        if t.merged {
            return Err(self.err(
                &link.range_value(),
                el,
                format!("link '{}' has no mass and is merged into '{}'; a rotation output needs a moving body", link.value().trim(), t.body),
                Some(format!("use link=\"{}\"", t.body)),
            ));
        }
        if out.name.is_none() {
            out.name =
                Some(self.spanned(format!("{}.angle", link.value().trim()), &self.tag_range(e)));
        }
        out.rotation = Some(RotationSpec {
            body: self.spanned(t.body.clone(), &link.range_value()),
            axis: Some(self.ext_list(&rot)),
        });
        Ok(out)
    }

    fn body(&self, l: &LinkInfo<'a, 'i>, el: &str) -> Result<BodySpec> {
        let inertial = self
            .one_std(&l.node, "inertial", el)?
            .expect("massive links have <inertial>");
        for c in inertial.children().filter(|c| c.is_element()) {
            self.check_child(&c, &["origin", "mass", "inertia"], &[], el)?;
        }
        let origin = self.origin(self.one_std(&inertial, "origin", el)?, el)?;
        let m = self.one_std(&inertial, "mass", el)?.expect("checked");
        self.check_attrs(&m, &["value"], &[], el)?;
        let (_, mass) = self.std_scalar(&self.req(&m, "value", el)?, el)?;
        let Some(inode) = self.one_std(&inertial, "inertia", el)? else {
            return Err(self.err(
                &self.tag_range(&inertial),
                el,
                "<inertial> has no <inertia>",
                Some("add <inertia ixx=\"..\" ixy=\"..\" ixz=\"..\" iyy=\"..\" iyz=\"..\" izz=\"..\"/> (about the centre of mass, in the inertial frame)".into()),
            ));
        };
        const COMPS: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
        self.check_attrs(&inode, &COMPS, &[], el)?;
        let mut c = [0.0; 6];
        for (k, name) in COMPS.iter().enumerate() {
            if let Some(a) = self.attr(&inode, name) {
                c[k] = self.std_scalar(&a, el)?.0;
            }
        }
        let i_local = [[c[0], c[1], c[2]], [c[1], c[3], c[4]], [c[2], c[4], c[5]]];
        let r = origin.tf.rot;
        let planar = c[0] == 0.0 && c[1] == 0.0 && c[2] == 0.0 && c[3] == 0.0 && c[4] == 0.0;
        let range = self.tag_range(&inode);
        let inertia = if planar && r[0][2] == 0.0 && r[1][2] == 0.0 {
            if c[5] <= 0.0 {
                return Err(self.err(
                    &range,
                    el,
                    format!("izz must be positive, got {}", c[5]),
                    None,
                ));
            }
            InertiaSpec {
                matrix: None,
                principal: None,
                ixx: None,
                iyy: None,
                izz: Some(self.spanned(NumSpec::Value(c[5]), &range)),
                ixy: None,
                ixz: None,
                iyz: None,
            }
        } else {
            let e = sym_eigenvalues(&i_local);
            if e[0].is_nan() || e[0] <= 0.0 {
                return Err(self.err(
                    &range,
                    el,
                    format!("the inertia is not positive definite (eigenvalues {:.6e}, {:.6e}, {:.6e})", e[0], e[1], e[2]),
                    Some("give the inertia about the centre of mass; the principal moments must be positive (check the signs of ixy, ixz, iyz); only izz alone is accepted as the planar form".into()),
                ));
            }
            // I_link = R I Rᵀ
            let mut w = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    let mut s = 0.0;
                    for k in 0..3 {
                        for l2 in 0..3 {
                            s += r[i][k] * i_local[k][l2] * r[j][l2];
                        }
                    }
                    w[i][j] = s;
                }
            }
            for i in 0..3 {
                for j in 0..i {
                    let avg = 0.5 * (w[i][j] + w[j][i]);
                    w[i][j] = avg;
                    w[j][i] = avg;
                }
            }
            let rows = w
                .iter()
                .map(|row| {
                    let nums = row
                        .iter()
                        .map(|v| self.spanned(NumSpec::Value(*v), &range))
                        .collect();
                    self.spanned(nums, &range)
                })
                .collect();
            InertiaSpec {
                matrix: Some(self.spanned(rows, &range)),
                principal: None,
                ixx: None,
                iyy: None,
                izz: None,
                ixy: None,
                ixz: None,
                iyz: None,
            }
        };
        let com = origin.spec.as_ref().and_then(|s| s.xyz.clone());
        Ok(BodySpec {
            name: self.spanned(l.name.clone(), &l.name_range),
            mass,
            com,
            inertia: Some(inertia),
            points: HashMap::new(),
            geometry: Vec::new(),
        })
    }

    /// One `<collision>`: its shape in the frame of the target body.
    fn collision(
        &self,
        c: &Node<'a, 'i>,
        t: &Target,
        el: &str,
        meshes: &mut Vec<String>,
    ) -> Result<Option<GeometrySpec>> {
        for ch in c.children().filter(|c| c.is_element()) {
            self.check_child(&ch, &["origin", "geometry"], &[], el)?;
        }
        let origin = self.origin(self.one_std(c, "origin", el)?, el)?;
        let Some(g) = self.one_std(c, "geometry", el)? else {
            return Err(self.err(
                &self.tag_range(c),
                el,
                "<collision> has no <geometry>",
                None,
            ));
        };
        let shapes: Vec<Node> = g.children().filter(|c| c.is_element()).collect();
        if shapes.len() != 1 {
            return Err(self.err(
                &self.tag_range(&g),
                el,
                format!("<geometry> needs exactly one shape, got {}", shapes.len()),
                Some("use one of <box>, <cylinder>, <sphere>, <capsule> (or <mesh>, which compound skips)".into()),
            ));
        }
        let s = shapes[0];
        let range = self.tag_range(&s);
        let tf = t.tf.then(&origin.tf);
        let pose = |me: &Self| -> Option<PoseSpec> {
            if !t.merged {
                return origin.spec.clone();
            }
            let e = rpy_of(&tf.rot);
            let xyz = tf
                .trans
                .iter()
                .map(|v| me.spanned(NumSpec::Value(*v), &range))
                .collect();
            let r = e
                .iter()
                .map(|v| me.spanned(NumSpec::Value(*v), &range))
                .collect();
            Some(PoseSpec {
                xyz: Some(me.spanned(xyz, &range)),
                rpy: Some(me.spanned(r, &range)),
            })
        };
        let mut spec = GeometrySpec {
            shape: self.spanned(ShapeType::Box, &range),
            size: None,
            radius: None,
            length: None,
            from: None,
            to: None,
            origin: None,
        };
        let num =
            |name: &str| -> Result<(f64, Num)> { self.std_scalar(&self.req(&s, name, el)?, el) };
        match s.tag_name().name() {
            "box" => {
                self.check_attrs(&s, &["size"], &[], el)?;
                spec.size = Some(self.std_list(&self.req(&s, "size", el)?, 3, el)?.1);
                spec.origin = pose(self);
            }
            "sphere" => {
                self.check_attrs(&s, &["radius"], &[], el)?;
                spec.shape = self.spanned(ShapeType::Sphere, &range);
                spec.radius = Some(num("radius")?.1);
                spec.origin = pose(self);
            }
            "cylinder" => {
                self.check_attrs(&s, &["radius", "length"], &[], el)?;
                spec.shape = self.spanned(ShapeType::Cylinder, &range);
                spec.radius = Some(num("radius")?.1);
                spec.length = Some(num("length")?.1);
                spec.origin = pose(self);
            }
            "capsule" => {
                self.check_attrs(&s, &["radius", "length"], &[], el)?;
                spec.shape = self.spanned(ShapeType::Capsule, &range);
                spec.radius = Some(num("radius")?.1);
                let (len, len_num) = num("length")?;
                if len < 0.0 {
                    return Err(self.err(
                        &self
                            .attr(&s, "length")
                            .map(|a| a.range_value())
                            .unwrap_or(range.clone()),
                        el,
                        format!("the capsule length must not be negative, got {len}"),
                        None,
                    ));
                }
                let _ = len_num;
                let ends = [
                    tf.point(&[0.0, 0.0, -0.5 * len]),
                    tf.point(&[0.0, 0.0, 0.5 * len]),
                ];
                let list = |p: &Vec3<f64>| -> NumList {
                    let nums = p
                        .iter()
                        .map(|v| self.spanned(NumSpec::Value(*v), &range))
                        .collect();
                    self.spanned(nums, &range)
                };
                spec.from = Some(list(&ends[0]));
                spec.to = Some(list(&ends[1]));
            }
            "mesh" => {
                let f = s.attribute("filename").unwrap_or("?");
                let shown = match self.base_dir {
                    Some(d) if !f.contains("://") => d.join(f).display().to_string(),
                    _ => f.to_string(),
                };
                meshes.push(shown);
                return Ok(None);
            }
            other => {
                let help = did_you_mean(other, ["box", "cylinder", "sphere", "capsule", "mesh"])
                    .map(|d| format!("did you mean <{d}>?"))
                    .unwrap_or_else(|| "use <box>, <cylinder>, <sphere> or <capsule>".into());
                return Err(self.err(&range, el, format!("unknown shape <{other}>"), Some(help)));
            }
        }
        Ok(Some(spec))
    }
}
