//! `spec` → validated, indexed [`Model`].
//!
//! [`load_model`] reads a file (YAML; `.urdf` goes through the URDF importer when
//! available), [`parse_model`] parses text into a [`ModelSpec`] and [`compile`]
//! validates it. Every error is located: file, line and column, the element, what is
//! wrong and what would fix it.
//!
//! [`compile`] runs one method per section on a `Compiler` that holds the lookup
//! tables, each section in its own file and in the order they depend on each other:
//! `bodies` (with points; `inertia`, `shapes`), `joints` (the tree),
//! `actuators`, `coordinates`, `constraints`, `outputs` (and inputs),
//! `initial`, `proximity`; then the model is built here and checked
//! (`validation`).

mod actuators;
mod bodies;
mod constraints;
mod coordinates;
mod inertia;
mod initial;
mod joints;
mod outputs;
pub mod overrides;
mod proximity;
mod shapes;
mod validation;

use crate::description::expr::Expr;
use crate::description::spec::*;
use crate::error::{did_you_mean, Error, Pos, Result, Source};
use crate::math::{axis_angle, Mat3, Pose, Vec3};
use crate::model::*;
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// Read and compile a model file. `.yaml`/`.yml` files are parsed as the YAML
/// format; `.urdf` files as URDF with our extension elements.
pub fn load_model(path: impl AsRef<Path>) -> Result<Model> {
    let path = path.as_ref();
    let text = crate::description::input::read_input(path, "model")?;
    let name = path.display().to_string();
    if path.extension().and_then(|e| e.to_str()) == Some("urdf") {
        return crate::description::urdf::compile_urdf_str(&text, &name, path.parent());
    }
    compile_str(&text, &name).map_err(|e| model_expected(e, &text))
}

/// [`wrong_kind`] for a file read as a model: say so when it is a scenario.
pub(crate) fn model_expected(e: Error, text: &str) -> Error {
    wrong_kind(
        e,
        text,
        &["model:", "duration:"],
        "this looks like a scenario file (it has `model:` and `duration:`), but a model file was expected",
        "run scenarios with `compound simulate FILE`; `check`, `fk`, `ik` and `selfmotion` take a model file",
    )
}

/// When a file fails with "unknown field" and has all the top-level `keys` of the
/// other kind of file, say which kind of file was expected instead.
pub(crate) fn wrong_kind(e: Error, text: &str, keys: &[&str], message: &str, help: &str) -> Error {
    let top_level = |k: &str| text.lines().any(|l| l.starts_with(k));
    match e {
        Error::Model(mut d)
            if d.message.contains("unknown field") && keys.iter().all(|k| top_level(k)) =>
        {
            d.message = format!("{message} ({})", d.message);
            d.help = Some(help.into());
            Error::Model(d)
        }
        e => e,
    }
}

/// Parse and compile YAML text; `name` is used in messages.
pub fn compile_str(text: &str, name: &str) -> Result<Model> {
    let (spec, src) = parse_model(text, name)?;
    compile(&spec, &src)
}

/// Parse YAML text into the spec types, with located syntax and type errors.
pub fn parse_model(text: &str, name: &str) -> Result<(ModelSpec, Source)> {
    parse_yaml(text, name)
}

/// Parse any spec type from YAML with located errors.
pub fn parse_yaml<T: serde::de::DeserializeOwned>(text: &str, name: &str) -> Result<(T, Source)> {
    let src = Source {
        name: name.to_string(),
        text: text.to_string(),
    };
    if let Some((pos, tag)) = unknown_yaml_tag(text) {
        return Err(src.diag(
            pos,
            "",
            format!("unknown YAML tag '{}'", crate::error::excerpt(&tag, 40)),
            Some("remove the tag: the format uses plain YAML values (only the standard !!str, !!int, !!float, !!bool, !!null, !!seq and !!map tags are accepted)".into()),
        ));
    }
    match serde_saphyr::from_str::<T>(text) {
        Ok(spec) => Ok((spec, src)),
        Err(e) => {
            let pos = e
                .location()
                .map(|l| Pos::from_location(&l))
                .unwrap_or_default();
            let msg = yaml_message(&e);
            let line = text
                .lines()
                .nth((pos.line.max(1) - 1) as usize)
                .unwrap_or("");
            let help = if msg.contains("mapping") && line.trim_start().starts_with("inertia:") {
                Some("write the inertia as a mapping of its components about the centre of mass, e.g. `inertia: {izz: 40}` (ixx, iyy, izz, ixy, ixz, iyz)".into())
            } else {
                yaml_help(&msg)
            };
            Err(src.diag(pos, "", msg, help))
        }
    }
}

/// The first tag in `text` that is not a YAML core-schema tag (`!weird`), with its
/// position. Syntax errors are left to the deserializer, which locates them.
fn unknown_yaml_tag(text: &str) -> Option<(Pos, String)> {
    if !text.contains('!') {
        return None;
    }
    for ev in granit_parser::Parser::new_from_str(text) {
        let (ev, span) = ev.ok()?;
        if let Some(tag) = ev.tag() {
            if !tag.is_yaml_core_schema() {
                // The event starts at the value; the tag is the last '!' before it.
                let line = span.start.line();
                let col = span.start.col();
                let tag_col = text
                    .lines()
                    .nth(line.saturating_sub(1))
                    .and_then(|l| {
                        let before: String = l.chars().take(col + 1).collect();
                        before.rfind('!').map(|b| before[..b].chars().count())
                    })
                    .unwrap_or(col);
                let p = Pos {
                    line: line as u64,
                    column: tag_col as u64 + 1,
                    len: tag.original().chars().count().max(1) as u64,
                };
                return Some((p, tag.original()));
            }
        }
    }
    None
}

fn yaml_message(e: &serde_saphyr::Error) -> String {
    let text = e.to_string();
    if text.contains("budget") {
        return format!(
            "the YAML file exceeds the reader's limits ({}): a file may have up to about 250 000 YAML values (several thousand bodies) and a nesting depth of a few hundred; split the model or check that it is the right file",
            crate::error::excerpt(text.lines().next().unwrap_or(""), 120)
        );
    }
    yaml_first_line(e)
}

fn yaml_first_line(e: &serde_saphyr::Error) -> String {
    // The library's Display may embed its own location/snippet; keep the first line.
    let full = e.to_string();
    let mut first = full
        .lines()
        .next()
        .unwrap_or("invalid YAML")
        .trim()
        .to_string();
    // Drop the library's own "error: line X column Y: " prefix and policy hints.
    if let Some(rest) = first.strip_prefix("error: ") {
        first = rest.to_string();
    }
    if first.starts_with("line ") {
        if let Some(i) = first.find(": ") {
            first = first[i + 2..].to_string();
        }
    }
    if let Some(i) = first.find(", set DuplicateKeyPolicy") {
        first.truncate(i);
    }
    // Strip a trailing " at line X column Y" if present: we print our own location.
    match first.find(" at line ") {
        Some(i) => first[..i].to_string(),
        None => first,
    }
}

fn yaml_help(msg: &str) -> Option<String> {
    if msg.contains("unknown field") {
        Some(
            "check the spelling against docs/format.md; the expected fields are listed above"
                .into(),
        )
    } else if msg.contains("duplicate") {
        Some("each key may appear once per mapping; remove or rename one of them".into())
    } else if msg.contains("unknown variant") {
        Some("use one of the listed values".into())
    } else if msg.contains("missing field") {
        Some("add the field; docs/format.md lists what each element needs".into())
    } else if msg.contains("invalid type: string") {
        Some("this field takes a plain number: remove the quotes (quoted expressions such as \"sqrt(2)/2\" are allowed only where docs/format.md says so)".into())
    } else if msg.contains("invalid type") {
        Some("numbers may be written as plain numbers or as quoted expressions such as \"sqrt(2)/2\"".into())
    } else {
        None
    }
}

/// The character offset of byte `byte` of `s` (expression errors count bytes).
fn char_offset(s: &str, byte: usize) -> usize {
    s.get(..byte).map(|t| t.chars().count()).unwrap_or(byte)
}

/// Whether `s` is an identifier `[A-Za-z_][A-Za-z0-9_]*` (usable in expressions).
fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
        && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}

/// Position of a top-level key `key:` found by searching the source text (for
/// values that carry no position of their own, such as an empty list).
fn key_pos(src: &Source, key: &str) -> Option<Pos> {
    src.text.lines().enumerate().find_map(|(i, line)| {
        let rest = line.strip_prefix(key)?;
        rest.trim_start().starts_with(':').then_some(Pos {
            line: i as u64 + 1,
            column: 1,
            len: key.chars().count() as u64,
        })
    })
}

pub(crate) fn pos<T>(s: &Spanned<T>) -> Pos {
    Pos::from_location(&s.referenced)
}

/// Evaluation context: the source (for messages) and resolved parameters.
pub(crate) struct Ctx<'a> {
    pub src: &'a Source,
    pub params: HashMap<String, f64>,
    /// Whether the file may declare `parameters:` (models do, scenarios do not).
    pub has_parameters: bool,
}

impl<'a> Ctx<'a> {
    pub fn err(
        &self,
        p: Pos,
        element: impl Into<String>,
        msg: impl Into<String>,
        help: Option<String>,
    ) -> Error {
        self.src.diag(p, element, msg, help)
    }

    /// Position of character `offset` of an expression that starts at `p`, allowing for quotes.
    fn expr_pos(&self, p: Pos, offset: usize) -> Pos {
        let mut col = p.column;
        if let Some(line) = self.src.text.lines().nth(p.line.saturating_sub(1) as usize) {
            if let Some(c) = line.chars().nth(col.saturating_sub(1) as usize) {
                if c == '"' || c == '\'' {
                    col += 1;
                }
            }
        }
        Pos {
            line: p.line,
            column: col + offset as u64,
            len: 1,
        }
    }

    pub fn num(&self, n: &Num, element: &str) -> Result<f64> {
        self.num_in(n, element, None)
    }

    /// Evaluate `n`; `declared` are all parameter names of the file (for "did you
    /// mean" while the parameters are still being resolved), default the resolved ones.
    fn num_in(&self, n: &Num, element: &str, declared: Option<&[&str]>) -> Result<f64> {
        let p = pos(n);
        match &n.value {
            NumSpec::Value(v) => {
                if v.is_finite() {
                    Ok(*v)
                } else {
                    Err(self.err(p, element, format!("{v} is not a finite number"), None))
                }
            }
            NumSpec::Expr(s) => {
                let e = Expr::parse(s).map_err(|e| {
                    self.err(
                        self.expr_pos(p, char_offset(s, e.offset)),
                        element,
                        format!("bad expression \"{s}\": {}", e.message),
                        None,
                    )
                })?;
                e.eval(&|name| self.params.get(name).copied()).map_err(|err| {
                    let at = self.expr_pos(p, char_offset(s, err.offset));
                    let mut vars = Vec::new();
                    e.variables(&mut vars);
                    let unknown = vars
                        .into_iter()
                        .find(|(v, o)| *o == err.offset && !self.params.contains_key(v))
                        .map(|(v, _)| v)
                        .filter(|_| err.message.starts_with("unknown parameter"));
                    let Some(name) = unknown else {
                        return self.err(
                            at,
                            element,
                            format!("bad expression \"{s}\": {}", err.message),
                            None,
                        );
                    };
                    let mut known: Vec<&str> = match declared {
                        Some(d) => d.to_vec(),
                        None => self.params.keys().map(|s| s.as_str()).collect(),
                    };
                    known.sort();
                    known.dedup();
                    let help = if !self.has_parameters {
                        "this file has no parameters: write a number, or an expression of numbers and pi (names of parameters are known only in model files)".to_string()
                    } else if let Some(d) = did_you_mean(&name, known.iter().copied()) {
                        format!("did you mean '{d}'?")
                    } else if known.is_empty() {
                        format!(
                            "no parameters are declared: add `parameters: {{{name}: VALUE}}` at the top level of the file"
                        )
                    } else {
                        format!(
                            "add `{name}: VALUE` under `parameters:`, or use one of the declared parameters: {}",
                            known.join(", ")
                        )
                    };
                    let at = Pos {
                        len: name.chars().count().max(1) as u64,
                        ..at
                    };
                    self.err(
                        at,
                        element,
                        format!("bad expression \"{s}\": unknown parameter '{name}'"),
                        Some(help),
                    )
                })
            }
        }
    }

    pub fn list(&self, l: &NumList, len: usize, element: &str, what: &str) -> Result<Vec<f64>> {
        if l.value.len() != len {
            return Err(self.err(
                pos(l),
                element,
                format!("`{what}` needs {len} numbers but has {}", l.value.len()),
                Some(format!(
                    "write it as a list of {len}, e.g. [{}]",
                    vec!["0"; len].join(", ")
                )),
            ));
        }
        l.value.iter().map(|n| self.num(n, element)).collect()
    }

    pub fn vec3(&self, l: &NumList, element: &str, what: &str) -> Result<Vec3<f64>> {
        let v = self.list(l, 3, element, what)?;
        Ok([v[0], v[1], v[2]])
    }

    pub fn pose(&self, p: &Option<PoseSpec>, element: &str) -> Result<Pose<f64>> {
        let Some(p) = p else {
            return Ok(Pose::IDENTITY);
        };
        let trans = match &p.xyz {
            Some(l) => self.vec3(l, element, "xyz")?,
            None => [0.0; 3],
        };
        let rpy = match &p.rpy {
            Some(l) => self.vec3(l, element, "rpy")?,
            None => [0.0; 3],
        };
        Ok(Pose::from_xyz_rpy(&trans, &rpy))
    }
}

/// Resolve `parameters` in dependency order; detect bad names, unknown names and cycles.
pub(crate) fn resolve_parameters<'a>(
    src: &'a Source,
    params: &HashMap<Name, Num>,
) -> Result<Ctx<'a>> {
    let mut ctx = Ctx {
        src,
        params: HashMap::new(),
        has_parameters: true,
    };
    let by_name: HashMap<&str, (&Name, &Num)> = params
        .iter()
        .map(|(k, v)| (k.value.as_str(), (k, v)))
        .collect();
    let mut keys: Vec<&Name> = params.keys().collect();
    keys.sort_by_key(|k| (k.referenced.line(), k.referenced.column(), k.value.clone()));
    for k in keys {
        if !is_identifier(&k.value) {
            return Err(ctx.err(
                pos(k),
                format!("parameter '{}'", k.value),
                "a parameter name must be an identifier (a letter or '_', then letters, digits or '_'), otherwise expressions cannot refer to it",
                Some(match suggest_identifier(&k.value) {
                    Some(n) => format!("rename it, e.g. to '{n}', and update the expressions that use it"),
                    None => "rename it, e.g. to 'width_1'".into(),
                }),
            ));
        }
        if k.value == "pi"
            || crate::description::expr::Expr::parse(&format!("{}(1)", k.value)).is_ok()
        {
            return Err(ctx.err(
                pos(k),
                format!("parameter '{}'", k.value),
                "this name is reserved (a constant or function)",
                Some("choose another name".into()),
            ));
        }
    }
    let mut names: Vec<&str> = by_name.keys().copied().collect();
    names.sort();
    for n in &names {
        resolve_parameter(n, &by_name, &names, &mut ctx)?;
    }
    Ok(ctx)
}

/// The parameters that the expression of `v` refers to and that are declared.
fn parameter_dependencies<'b>(
    v: &Num,
    by_name: &HashMap<&'b str, (&'b Name, &'b Num)>,
) -> Vec<&'b str> {
    let mut out = Vec::new();
    if let NumSpec::Expr(s) = &v.value {
        if let Ok(e) = Expr::parse(s) {
            let mut vars = Vec::new();
            e.variables(&mut vars);
            for (dep, _) in vars {
                if let Some((dk, _)) = by_name.get_key_value(dep.as_str()) {
                    out.push(*dk);
                }
            }
        }
    }
    out
}

/// Evaluate parameter `name` after the parameters it depends on: a depth-first
/// topological order with an explicit stack (a chain of 10⁵ dependent parameters
/// needs no deep recursion), refusing cycles with the cycle named.
fn resolve_parameter<'b>(
    name: &'b str,
    by_name: &HashMap<&'b str, (&'b Name, &'b Num)>,
    declared: &[&str],
    ctx: &mut Ctx,
) -> Result<()> {
    if ctx.params.contains_key(name) {
        return Ok(());
    }
    // (parameter, its dependencies, the next dependency to visit)
    let mut stack: Vec<(&'b str, Vec<&'b str>, usize)> =
        vec![(name, parameter_dependencies(by_name[name].1, by_name), 0)];
    let mut on_stack: HashSet<&'b str> = HashSet::from([name]);
    while let Some((top, deps, next)) = stack.last_mut() {
        if let Some(&dep) = deps.get(*next) {
            *next += 1;
            if ctx.params.contains_key(dep) {
                continue;
            }
            if on_stack.contains(dep) {
                let start = stack.iter().position(|(s, _, _)| *s == dep).unwrap_or(0);
                let mut cycle: Vec<&str> = stack[start..].iter().map(|(s, _, _)| *s).collect();
                cycle.push(dep);
                let (k, _) = by_name[dep];
                return Err(ctx.err(
                    pos(k),
                    format!("parameter '{dep}'"),
                    format!(
                        "parameters depend on each other in a cycle: {}",
                        cycle.join(" -> ")
                    ),
                    Some("define one of them by a number".into()),
                ));
            }
            on_stack.insert(dep);
            stack.push((dep, parameter_dependencies(by_name[dep].1, by_name), 0));
            continue;
        }
        let top = *top;
        let (_, v) = by_name[top];
        let val = ctx.num_in(v, &format!("parameter '{top}'"), Some(declared))?;
        ctx.params.insert(top.to_string(), val);
        on_stack.remove(top);
        stack.pop();
    }
    Ok(())
}

/// `w-1` → `w_1`: a valid identifier close to `s`, if there is an obvious one.
fn suggest_identifier(s: &str) -> Option<String> {
    let mut t: String = s
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if t.starts_with(|c: char| c.is_ascii_digit()) {
        t.insert(0, '_');
    }
    (is_identifier(&t) && t.chars().any(|c| c.is_ascii_alphanumeric())).then_some(t)
}

/// A coordinate as declared by a joint or an actuator, before the order is known.
struct CoordDecl {
    name: String,
    pos: Pos,
    kind: CoordinateKind,
    limits: Option<(f64, f64)>,
    initial: Option<f64>,
}

/// The compiler of one spec: the evaluation context and the tables that each
/// section fills for the sections after it (and for the model).
struct Compiler<'a> {
    spec: &'a ModelSpec,
    ctx: Ctx<'a>,
    /// Ground first (`Compiler::ground`, `Compiler::bodies`).
    bodies: Vec<Body>,
    /// Where each body is declared (the ground: unknown).
    body_pos: Vec<Pos>,
    /// Every body's `origin` and named points.
    points: Vec<Point>,
    /// Joint coordinates and actuator lengths in declaration order.
    coord_decls: Vec<CoordDecl>,
    /// Parents before children (`Compiler::joints`).
    joints: Vec<Joint>,
    actuators: Vec<Actuator>,
    /// In their final order (`Compiler::coordinates`).
    coordinates: Vec<Coordinate>,
    /// Given initial values, by coordinate.
    initial: Vec<Option<f64>>,
    constraints: Vec<ConstraintBlock>,
    /// Rows of Φ so far.
    n_constraints: usize,
    inputs: Vec<CoordId>,
    outputs: Vec<Output>,
    q_guess: Vec<f64>,
    proximity: Vec<ProximityPair>,
}

impl<'a> Compiler<'a> {
    /// Only the ground with its `origin` point.
    fn new(spec: &'a ModelSpec, ctx: Ctx<'a>) -> Self {
        Compiler {
            spec,
            ctx,
            bodies: vec![Body {
                name: "ground".into(),
                mass: 0.0,
                com: [0.0; 3],
                inertia: [[0.0; 3]; 3],
                parent_joint: None,
                shapes: Vec::new(),
            }],
            body_pos: vec![Pos::default()],
            points: vec![Point {
                name: "origin".into(),
                body: BodyId::GROUND,
                local: [0.0; 3],
            }],
            coord_decls: Vec::new(),
            joints: Vec::new(),
            actuators: Vec::new(),
            coordinates: Vec::new(),
            initial: Vec::new(),
            constraints: Vec::new(),
            n_constraints: 0,
            inputs: Vec::new(),
            outputs: Vec::new(),
            q_guess: Vec::new(),
            proximity: Vec::new(),
        }
    }
}

/// Compile a parsed spec.
pub fn compile(spec: &ModelSpec, src: &Source) -> Result<Model> {
    let ctx = resolve_parameters(src, &spec.parameters)?;
    let gravity = match &spec.gravity {
        Some(g) => ctx.vec3(g, "gravity", "gravity")?,
        None => [0.0, 0.0, -9.81],
    };
    let mut c = Compiler::new(spec, ctx);
    c.ground()?;
    c.bodies()?;
    c.joints()?;
    c.actuators()?;
    c.coordinates()?;
    c.constraints()?;
    c.inputs()?;
    c.outputs()?;
    c.initial()?;
    c.proximity()?;

    let plane = Model::plane_of(&c.joints);
    let mut model = Model {
        name: spec.name.clone().unwrap_or_else(|| {
            Path::new(&src.name)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "model".into())
        }),
        gravity,
        bodies: c.bodies,
        joints: c.joints,
        coordinates: c.coordinates,
        points: c.points,
        actuators: c.actuators,
        constraints: c.constraints,
        inputs: c.inputs,
        outputs: c.outputs,
        initial: c.initial,
        q_guess: c.q_guess,
        proximity: c.proximity,
        hydraulics: Vec::new(),
        n_constraints: c.n_constraints,
        plane,
    };
    validation::check_dimensions(&model, &c.ctx, spec)?;
    model.hydraulics = crate::hydraulics::compile::compile_hydraulics(&c.ctx, spec, &model)?;
    initial::actuator_lengths_from_guess(&mut model);
    Ok(model)
}

fn limits_pair(ctx: &Ctx, l: &NumList, el: &str) -> Result<(f64, f64)> {
    let v = ctx.list(l, 2, el, "limits")?;
    if v[0] >= v[1] {
        return Err(ctx.err(
            pos(l),
            el,
            format!("limits [{}, {}] are not increasing", v[0], v[1]),
            Some("write `limits: [lower, upper]` with lower < upper".into()),
        ));
    }
    Ok((v[0], v[1]))
}

/// Rodrigues rotation (re-exported for model builders).
pub fn rotation(axis: &Vec3<f64>, angle: f64) -> Mat3<f64> {
    axis_angle(axis, angle)
}
