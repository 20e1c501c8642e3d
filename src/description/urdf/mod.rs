//! URDF import with `compound` extension elements (`docs/urdf.md`).
//!
//! A URDF file describes a kinematic tree: links with inertial data and collision
//! geometry, and revolute, continuous, prismatic and fixed joints. What URDF cannot
//! say — loop closures, linear actuators whose length is a coordinate, named
//! points, the input and output lists, the initial configuration, gravity,
//! proximity limits and hydraulic data — is written in elements of the namespace
//! [`NAMESPACE`] (prefix `compound:` by convention), which other URDF tools ignore.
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
//!
//! The reader works in the order of the file's dependencies, one method per
//! section, each in its own file: the links (`links`: declarations, inertia and
//! the points and collision geometry they carry, `collision`), the joints and the
//! tree they form (`joints`, `tree`: which body each link becomes), the
//! extension elements at the top level (`extensions`: parameters, gravity,
//! coordinates, inputs, initial values, proximity; `actuators`, `loops`,
//! `outputs`, `hydraulics`; point references in `points`). Locations and
//! attribute parsing are in `positions` and `attributes`, transforms in `frames`.

mod actuators;
mod attributes;
mod collision;
mod extensions;
mod frames;
mod hydraulics;
mod joints;
mod links;
mod loops;
mod outputs;
mod points;
mod positions;
mod tree;

use crate::compile::resolve_parameters;
use crate::description::spec::*;
use crate::error::{Pos, Result, Source};
use crate::model::Model;
use frames::Origin;
use nalgebra::Isometry3;
use roxmltree::{Document, Node};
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
    let mut r = Reader::new(&doc, &src, base_dir);
    let spec = r.read()?;
    Ok((spec, src))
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
    "hydraulic",
];

/// What a link becomes in the model.
#[derive(Clone)]
struct Target {
    /// Body name in the spec (`ground` for the root link).
    body: String,
    /// Pose of the link frame in the body frame (identity unless merged).
    tf: Isometry3<f64>,
    /// The link is merged into `body`.
    merged: bool,
}

/// A `<link>` as declared.
struct LinkInfo<'a, 'i> {
    node: Node<'a, 'i>,
    name: String,
    name_range: Range<usize>,
    /// It has an `<inertial>` with a nonzero mass.
    massive: bool,
}

/// A `<joint>` as declared (first pass: the tree structure).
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

/// The reader of one URDF document: the text with its line starts, and the lookup
/// tables that each section fills for the sections after it.
struct Reader<'a, 'i> {
    doc: &'a Document<'i>,
    src: &'a Source,
    text: &'i str,
    line_starts: Vec<usize>,
    base_dir: Option<&'a Path>,
    /// The `<link>` elements in file order (`Reader::links`).
    links: Vec<LinkInfo<'a, 'i>>,
    /// The `<joint>` elements in file order (`Reader::joints`).
    joints: Vec<JointInfo<'a, 'i>>,
    /// The root link (the fixed `ground`), an index into `links` (`Reader::tree`).
    root_link: usize,
    /// What each link becomes, by index of `links` (`Reader::tree`).
    targets: Vec<Target>,
    /// Points declared on each body: (body, point) -> (link it was declared on,
    /// range of its name) (`Reader::link_contents`).
    point_owner: HashMap<(String, String), (String, Range<usize>)>,
    /// Bodies whose only collision geometry is meshes, with the mesh files
    /// (`Reader::link_contents`).
    mesh_only: HashMap<String, String>,
}

/// The specs of the links: moving bodies and the ground.
struct LinkContents {
    bodies: Vec<BodySpec>,
    ground: GroundSpec,
}

/// The specs of the joints, with what the extension elements need of them.
struct JointSpecs {
    joints: Vec<JointSpec>,
    /// `<mimic>` constraints, with their position in the file.
    mimics: Vec<(usize, ConstraintSpec)>,
    /// The coordinates of the joints that mimic no other, with their position in
    /// the file: the inputs of a plain URDF.
    default_inputs: Vec<(usize, Name)>,
}

/// What the top-level extension elements say.
#[derive(Default)]
struct Extensions {
    gravity: Option<NumList>,
    actuators: Vec<ActuatorSpec>,
    /// Constraints (with `<mimic>`), with their position in the file.
    constraints: Vec<(usize, ConstraintSpec)>,
    coordinates: Option<Spanned<Vec<Name>>>,
    inputs: Option<Vec<Name>>,
    outputs: Vec<OutputSpec>,
    initial: HashMap<Name, Num>,
    proximity: Vec<ProximitySpec>,
    /// `<compound:hydraulic>` elements in file order.
    hydraulics: Vec<HydraulicSpec>,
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
            links: Vec::new(),
            joints: Vec::new(),
            root_link: 0,
            targets: Vec::new(),
            point_owner: HashMap::new(),
            mesh_only: HashMap::new(),
        }
    }

    /// The whole document, section by section, in the order the sections depend on
    /// each other.
    fn read(&mut self) -> Result<ModelSpec> {
        let root = self.doc.root_element();
        self.check_root(&root)?;
        let robot_name = root.attribute("name").map(|s| s.to_string());
        self.links = self.links(&root)?;
        self.joints = self.joints(&root)?;
        self.tree(&root)?;
        // Parameters are needed to place the points of merged links.
        let parameters = self.parameters(&root)?;
        let ctx = resolve_parameters(self.src, &parameters)?;
        let LinkContents { bodies, ground } = self.link_contents(&ctx)?;
        let JointSpecs {
            joints,
            mimics,
            default_inputs,
        } = self.joint_specs()?;
        let mut ext = self.extensions(&root, mimics)?;
        ext.constraints.sort_by_key(|(p, _)| *p);
        let inputs = match ext.inputs {
            Some(v) => v,
            None => {
                // Plain URDF: every joint coordinate that does not mimic another.
                let mut default_inputs = default_inputs;
                default_inputs.sort_by_key(|(p, _)| *p);
                default_inputs.into_iter().map(|(_, n)| n).collect()
            }
        };
        Ok(ModelSpec {
            name: robot_name,
            parameters,
            gravity: ext.gravity,
            ground: Some(ground),
            bodies,
            joints,
            actuators: ext.actuators,
            constraints: ext.constraints.into_iter().map(|(_, c)| c).collect(),
            coordinates: ext.coordinates,
            inputs,
            outputs: ext.outputs,
            initial: ext.initial,
            proximity: ext.proximity,
            hydraulics: ext.hydraulics,
        })
    }

    /// The root element: `<robot>`, the `compound` prefix bound to [`NAMESPACE`], and
    /// only known children.
    fn check_root(&self, root: &Node) -> Result<()> {
        for ns in root.namespaces() {
            if ns.name() == Some("compound") && ns.uri() != NAMESPACE {
                return Err(self.err(
                    &self.tag_range(root),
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
                &self.tag_range(root),
                "",
                format!(
                    "the root element is <{}>, expected <robot>",
                    self.qname(root)
                ),
                Some("a URDF file is a single <robot name=\"...\"> element".into()),
            ));
        }
        for c in root.children().filter(|c| c.is_element()) {
            self.check_child(&c, STD_ROBOT, EXT_ROBOT, "robot")?;
        }
        Ok(())
    }
}
