//! `spec` → validated, indexed [`Model`].
//!
//! [`load_model`] reads a file (YAML; `.urdf` goes through the URDF importer when
//! available), [`parse_model`] parses text into a [`ModelSpec`] and [`compile`]
//! validates it. Every error is located: file, line and column, the element, what is
//! wrong and what would fix it.

pub mod overrides;

use crate::description::expr::Expr;
use crate::description::spec::*;
use crate::error::{did_you_mean, Error, Pos, Result, Source};
use crate::math::{axis_angle, rpy, sym_eigenvalues, Mat3, Vec3};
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

    pub fn pose(&self, p: &Option<PoseSpec>, element: &str) -> Result<Iso> {
        let Some(p) = p else { return Ok(Iso::IDENTITY) };
        let trans = match &p.xyz {
            Some(l) => self.vec3(l, element, "xyz")?,
            None => [0.0; 3],
        };
        let rot = match &p.rpy {
            Some(l) => {
                let r = self.vec3(l, element, "rpy")?;
                rpy(r[0], r[1], r[2])
            }
            None => Iso::IDENTITY.rot,
        };
        Ok(Iso { rot, trans })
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

struct CoordDecl {
    name: String,
    pos: Pos,
    kind: CoordinateKind,
    limits: Option<(f64, f64)>,
    initial: Option<f64>,
}

/// Compile a parsed spec.
pub fn compile(spec: &ModelSpec, src: &Source) -> Result<Model> {
    let ctx = resolve_parameters(src, &spec.parameters)?;
    let gravity = match &spec.gravity {
        Some(g) => ctx.vec3(g, "gravity", "gravity")?,
        None => [0.0, 0.0, -9.81],
    };

    // ---- bodies and points
    let mut bodies = vec![Body {
        name: "ground".into(),
        mass: 0.0,
        com: [0.0; 3],
        inertia: [[0.0; 3]; 3],
        parent_joint: None,
        shapes: Vec::new(),
    }];
    let mut points: Vec<Point> = vec![Point {
        name: "origin".into(),
        body: BodyId::GROUND,
        local: [0.0; 3],
    }];
    let mut body_pos: Vec<Pos> = vec![Pos::default()];
    if let Some(g) = &spec.ground {
        let mut pts: Vec<_> = g.points.iter().collect();
        pts.sort_by_key(|(k, _)| (k.referenced.line(), k.referenced.column()));
        for (k, v) in pts {
            if k.value == "origin" {
                return Err(ctx.err(
                    pos(k),
                    "ground",
                    "the point name 'origin' is reserved (every body has it)",
                    Some("choose another name".into()),
                ));
            }
            points.push(Point {
                name: k.value.clone(),
                body: BodyId::GROUND,
                local: ctx.vec3(v, &format!("ground point '{}'", k.value), "point")?,
            });
        }
        bodies[0].shapes = compile_shapes(&ctx, &g.geometry, "ground")?;
    }
    for b in &spec.bodies {
        let el = format!("body '{}'", b.name.value);
        if b.name.value == "ground" {
            return Err(ctx.err(
                pos(&b.name),
                &el,
                "'ground' is the fixed frame and cannot be declared as a body",
                Some("rename the body, or put ground points under `ground: points:`".into()),
            ));
        }
        if let Some(i) = bodies.iter().position(|x| x.name == b.name.value) {
            let first = body_pos[i];
            return Err(ctx.err(
                pos(&b.name),
                &el,
                format!(
                    "duplicate body name (first declared at line {})",
                    first.line
                ),
                Some("body names must be unique".into()),
            ));
        }
        let mass = ctx.num(&b.mass, &el)?;
        if mass <= 0.0 {
            return Err(ctx.err(pos(&b.mass), &el, format!("mass must be positive, got {mass}"), Some("give the body's mass in kg; a massless link can be merged into its neighbour with a fixed joint".into())));
        }
        let com = match &b.com {
            Some(c) => ctx.vec3(c, &el, "com")?,
            None => [0.0; 3],
        };
        let inertia = compile_inertia(&ctx, &b.inertia, &el, pos(&b.name))?;
        let id = BodyId(bodies.len());
        let mut pts: Vec<_> = b.points.iter().collect();
        pts.sort_by_key(|(k, _)| (k.referenced.line(), k.referenced.column()));
        points.push(Point {
            name: "origin".into(),
            body: id,
            local: [0.0; 3],
        });
        for (k, v) in pts {
            if k.value == "origin" {
                return Err(ctx.err(
                    pos(k),
                    &el,
                    "the point name 'origin' is reserved (it is the body frame origin)",
                    Some("choose another name".into()),
                ));
            }
            points.push(Point {
                name: k.value.clone(),
                body: id,
                local: ctx.vec3(v, &format!("point '{}' of {el}", k.value), "point")?,
            });
        }
        let shapes = compile_shapes(&ctx, &b.geometry, &el)?;
        bodies.push(Body {
            name: b.name.value.clone(),
            mass,
            com,
            inertia,
            parent_joint: None,
            shapes,
        });
        body_pos.push(pos(&b.name));
    }
    let body_names: Vec<String> = bodies.iter().map(|b| b.name.clone()).collect();
    let find_body = |n: &Name, el: &str| -> Result<BodyId> {
        body_names
            .iter()
            .position(|b| *b == n.value)
            .map(BodyId)
            .ok_or_else(|| {
                let help = did_you_mean(&n.value, body_names.iter().map(|s| s.as_str()))
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| format!("declared bodies: {}", body_names.join(", ")));
                ctx.err(
                    pos(n),
                    el,
                    format!("unknown body '{}'", n.value),
                    Some(help),
                )
            })
    };
    let find_point = |r: &PointRef, el: &str| -> Result<PointId> {
        let b = find_body(&r.body, el)?;
        points
            .iter()
            .position(|p| p.body == b && p.name == r.point.value)
            .map(PointId)
            .ok_or_else(|| {
                let names: Vec<&str> = points
                    .iter()
                    .filter(|p| p.body == b)
                    .map(|p| p.name.as_str())
                    .collect();
                let help = did_you_mean(&r.point.value, names.iter().copied())
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| {
                        format!("points of '{}': {}", r.body.value, names.join(", "))
                    });
                ctx.err(
                    pos(&r.point),
                    el,
                    format!("body '{}' has no point '{}'", r.body.value, r.point.value),
                    Some(help),
                )
            })
    };

    // ---- joints: a tree rooted at ground
    let mut coord_decls: Vec<CoordDecl> = Vec::new();
    let mut raw_joints: Vec<(Joint, Pos)> = Vec::new();
    let mut joint_coord_names: Vec<Vec<String>> = Vec::new();
    for j in &spec.joints {
        let el = format!("joint '{}'", j.name.value);
        if let Some((_, p)) = raw_joints.iter().find(|(x, _)| x.name == j.name.value) {
            return Err(ctx.err(
                pos(&j.name),
                &el,
                format!("duplicate joint name (first declared at line {})", p.line),
                Some("joint names must be unique".into()),
            ));
        }
        let parent = find_body(&j.parent, &el)?;
        let child = find_body(&j.child, &el)?;
        if child == BodyId::GROUND {
            return Err(ctx.err(
                pos(&j.child),
                &el,
                "ground cannot be the child of a joint",
                Some("swap parent and child: the tree is rooted at ground".into()),
            ));
        }
        if parent == child {
            return Err(ctx.err(
                pos(&j.child),
                &el,
                "a joint cannot connect a body to itself",
                None,
            ));
        }
        if let Some((other, _)) = raw_joints.iter().find(|(x, _)| x.child == child) {
            return Err(ctx.err(
                pos(&j.child),
                &el,
                format!("body '{}' is already the child of joint '{}'; the joints must form a tree (one parent per body)", j.child.value, other.name),
                Some("close kinematic loops with a `constraints:` entry (coincident or distance) instead of a second joint".into()),
            ));
        }
        let origin = ctx.pose(&j.origin, &el)?;
        let kind = match j.kind.value {
            JointType::Revolute | JointType::Prismatic => {
                let Some(a) = &j.axis else {
                    return Err(ctx.err(
                        pos(&j.kind),
                        &el,
                        "a revolute or prismatic joint needs an `axis`",
                        Some("add e.g. `axis: [0, 0, 1]`".into()),
                    ));
                };
                let a = ctx.vec3(a, &el, "axis")?;
                let nrm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                if nrm < 1e-12 {
                    return Err(ctx.err(
                        pos(j.axis.as_ref().expect("checked")),
                        &el,
                        "the axis is zero",
                        Some("give a nonzero direction".into()),
                    ));
                }
                let axis = [a[0] / nrm, a[1] / nrm, a[2] / nrm];
                if j.kind.value == JointType::Revolute {
                    JointKind::Revolute { axis }
                } else {
                    JointKind::Prismatic { axis }
                }
            }
            JointType::Fixed => JointKind::Fixed,
            JointType::Spherical => JointKind::Spherical,
        };
        if !matches!(
            kind,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. }
        ) {
            if let Some(a) = &j.axis {
                return Err(ctx.err(
                    pos(a),
                    &el,
                    "this joint type takes no `axis`",
                    Some("remove it".into()),
                ));
            }
        }
        let jid = JointId(raw_joints.len());
        // coordinates
        let names: Vec<&Name> = match (kind.ncoords(), &j.coordinate, &j.coordinates) {
            (0, None, None) => vec![],
            (0, Some(c), _) => return Err(ctx.err(pos(c), &el, "a fixed joint has no coordinate", Some("remove `coordinate`".into()))),
            (0, _, Some(c)) => return Err(ctx.err(pos(c), &el, "a fixed joint has no coordinates", Some("remove `coordinates`".into()))),
            (1, Some(c), None) => vec![c],
            (1, None, Some(c)) if c.value.len() == 1 => vec![&c.value[0]],
            (1, _, _) => return Err(ctx.err(pos(&j.name), &el, "a revolute or prismatic joint needs exactly one `coordinate: NAME`", None)),
            (4, None, Some(c)) if c.value.len() == 4 => c.value.iter().collect(),
            (_, _, _) => return Err(ctx.err(pos(&j.name), &el, "a spherical joint needs `coordinates: [e0, e1, e2, e3]` (four Euler parameter names)", None)),
        };
        let limits = match &j.limits {
            Some(l) => {
                if kind.ncoords() != 1 {
                    return Err(ctx.err(
                        pos(l),
                        &el,
                        "limits are only supported on revolute and prismatic joints",
                        None,
                    ));
                }
                Some(limits_pair(&ctx, l, &el)?)
            }
            None => None,
        };
        let initial: Vec<Option<f64>> = match &j.initial {
            None => vec![None; names.len()],
            Some(NumList1::One(n)) if names.len() == 1 => vec![Some(ctx.num(n, &el)?)],
            Some(NumList1::Many(l)) if l.value.len() == names.len() => ctx
                .list(l, names.len(), &el, "initial")?
                .into_iter()
                .map(Some)
                .collect(),
            Some(NumList1::One(n)) => {
                return Err(ctx.err(
                    pos(n),
                    &el,
                    format!("`initial` needs {} values for this joint", names.len()),
                    None,
                ))
            }
            Some(NumList1::Many(l)) => {
                return Err(ctx.err(
                    pos(l),
                    &el,
                    format!(
                        "`initial` needs {} value(s) for this joint, got {}",
                        names.len(),
                        l.value.len()
                    ),
                    None,
                ))
            }
        };
        for (dof, (n, init)) in names.iter().zip(initial).enumerate() {
            coord_decls.push(CoordDecl {
                name: n.value.clone(),
                pos: pos(*n),
                kind: CoordinateKind::Joint { joint: jid, dof },
                limits,
                initial: init,
            });
        }
        joint_coord_names.push(names.iter().map(|n| n.value.clone()).collect());
        raw_joints.push((
            Joint {
                name: j.name.value.clone(),
                kind,
                parent,
                child,
                origin,
                coords: Vec::new(),
            },
            pos(&j.name),
        ));
    }
    for (i, b) in bodies.iter().enumerate().skip(1) {
        if !raw_joints.iter().any(|(j, _)| j.child == BodyId(i)) {
            return Err(ctx.err(
                body_pos[i],
                format!("body '{}'", b.name),
                "no joint has this body as its child, so it is not connected to ground",
                Some("add a joint with `child:` this body (a `fixed` joint if it does not move relative to its parent)".into()),
            ));
        }
    }
    // Topological order from ground; bodies in a cycle not containing ground are unreachable.
    let mut order: Vec<usize> = Vec::new();
    let mut reached: HashSet<BodyId> = HashSet::from([BodyId::GROUND]);
    loop {
        let before = order.len();
        for (i, (j, _)) in raw_joints.iter().enumerate() {
            if !order.contains(&i) && reached.contains(&j.parent) {
                order.push(i);
                reached.insert(j.child);
            }
        }
        if order.len() == raw_joints.len() {
            break;
        }
        if order.len() == before {
            let (j, p) = raw_joints
                .iter()
                .enumerate()
                .find(|(i, _)| !order.contains(i))
                .map(|(_, x)| x)
                .expect("some joint is unordered");
            return Err(ctx.err(
                *p,
                format!("joint '{}'", j.name),
                format!("body '{}' is not connected to ground: its chain of parents forms a loop", bodies[j.parent.0].name),
                Some("the joints must form a tree rooted at ground; close loops with `constraints:` instead".into()),
            ));
        }
    }
    let mut old_to_new = vec![0; raw_joints.len()];
    for (new, &old) in order.iter().enumerate() {
        old_to_new[old] = new;
    }
    let mut joints: Vec<Joint> = order.iter().map(|&i| raw_joints[i].0.clone()).collect();
    for d in coord_decls.iter_mut() {
        if let CoordinateKind::Joint { joint, dof } = d.kind {
            d.kind = CoordinateKind::Joint {
                joint: JointId(old_to_new[joint.0]),
                dof,
            };
        }
    }
    for (i, j) in joints.iter().enumerate() {
        bodies[j.child.0].parent_joint = Some(JointId(i));
    }

    // ---- actuators
    let mut actuators: Vec<Actuator> = Vec::new();
    let mut act_pos: Vec<Pos> = Vec::new();
    for a in &spec.actuators {
        let el = format!("actuator '{}'", a.name.value);
        if let Some(i) = actuators.iter().position(|x| x.name == a.name.value) {
            return Err(ctx.err(
                pos(&a.name),
                &el,
                format!(
                    "duplicate actuator name (first declared at line {})",
                    act_pos[i].line
                ),
                None,
            ));
        }
        let from = find_point(&a.from, &el)?;
        let to = find_point(&a.to, &el)?;
        if points[from.0].body == points[to.0].body {
            return Err(ctx.err(
                pos(&a.to.body),
                &el,
                "both ends are on the same body, so the length cannot change",
                Some("attach the ends to two different bodies".into()),
            ));
        }
        let limits = match &a.limits {
            Some(l) => {
                let (lo, hi) = limits_pair(&ctx, l, &el)?;
                if lo <= 0.0 {
                    let at = l
                        .value
                        .first()
                        .map(pos)
                        .filter(|q| q.is_known())
                        .unwrap_or(pos(l));
                    return Err(ctx.err(
                        at,
                        &el,
                        format!("the lower length limit must be positive, got {lo}"),
                        Some("an actuator length is the distance between its end points; give `limits: [shortest, longest]` in m with 0 < shortest < longest".into()),
                    ));
                }
                Some((lo, hi))
            }
            None => None,
        };
        let initial = match &a.initial {
            Some(n) => {
                let v = ctx.num(n, &el)?;
                if v <= 0.0 {
                    return Err(ctx.err(
                        pos(n),
                        &el,
                        format!("the initial length must be positive, got {v}"),
                        Some("an actuator length is the distance between its end points: give it in m (> 0), or leave `initial` out to take it from the geometry of the initial guess".into()),
                    ));
                }
                Some(v)
            }
            None => None,
        };
        coord_decls.push(CoordDecl {
            name: a.coordinate.value.clone(),
            pos: pos(&a.coordinate),
            kind: CoordinateKind::ActuatorLength {
                actuator: actuators.len(),
            },
            limits,
            initial,
        });
        actuators.push(Actuator {
            name: a.name.value.clone(),
            coord: CoordId(0),
            from,
            to,
        });
        act_pos.push(pos(&a.name));
    }

    // ---- coordinates and their order
    for (i, d) in coord_decls.iter().enumerate() {
        if let Some(o) = coord_decls[..i].iter().find(|o| o.name == d.name) {
            return Err(ctx.err(
                d.pos,
                format!("coordinate '{}'", d.name),
                format!(
                    "duplicate coordinate name (first used at line {})",
                    o.pos.line
                ),
                Some("every coordinate needs its own name".into()),
            ));
        }
    }
    let order: Vec<usize> = match &spec.coordinates {
        Some(list) => {
            let mut ord = Vec::new();
            for n in &list.value {
                let Some(i) = coord_decls.iter().position(|d| d.name == n.value) else {
                    let help = did_you_mean(&n.value, coord_decls.iter().map(|d| d.name.as_str()))
                        .map(|d| format!("did you mean '{d}'?"));
                    return Err(ctx.err(
                        pos(n),
                        "coordinates",
                        format!("unknown coordinate '{}'", n.value),
                        help,
                    ));
                };
                if ord.contains(&i) {
                    return Err(ctx.err(
                        pos(n),
                        "coordinates",
                        format!("coordinate '{}' is listed twice", n.value),
                        None,
                    ));
                }
                ord.push(i);
            }
            if let Some(missing) = (0..coord_decls.len()).find(|i| !ord.contains(i)) {
                return Err(ctx.err(pos(list), "coordinates", format!("the list does not contain coordinate '{}'", coord_decls[missing].name), Some("list every coordinate exactly once, or remove `coordinates:` to use the order of appearance".into())));
            }
            ord
        }
        None => {
            let mut ord: Vec<usize> = (0..coord_decls.len()).collect();
            ord.sort_by_key(|&i| (coord_decls[i].pos.line, coord_decls[i].pos.column, i));
            ord
        }
    };
    let mut coordinates: Vec<Coordinate> = Vec::new();
    let mut initial: Vec<Option<f64>> = Vec::new();
    for &i in &order {
        let d = &coord_decls[i];
        coordinates.push(Coordinate {
            name: d.name.clone(),
            kind: d.kind,
            limits: d.limits,
            is_input: false,
        });
        initial.push(d.initial);
    }
    let coord_names: Vec<String> = coordinates.iter().map(|c| c.name.clone()).collect();
    let find_coord = |n: &Name, el: &str| -> Result<CoordId> {
        coord_names
            .iter()
            .position(|c| *c == n.value)
            .map(CoordId)
            .ok_or_else(|| {
                let help = did_you_mean(&n.value, coord_names.iter().map(|s| s.as_str()))
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| format!("coordinates: {}", coord_names.join(", ")));
                ctx.err(
                    pos(n),
                    el,
                    format!("unknown coordinate '{}'", n.value),
                    Some(help),
                )
            })
    };
    for (qi, c) in coordinates.iter().enumerate() {
        match c.kind {
            CoordinateKind::Joint { joint, .. } => joints[joint.0].coords.push(CoordId(qi)),
            CoordinateKind::ActuatorLength { actuator } => actuators[actuator].coord = CoordId(qi),
        }
    }
    // joint coordinate lists must follow the joint's own dof order
    for j in joints.iter_mut() {
        j.coords.sort_by_key(|c| match coordinates[c.0].kind {
            CoordinateKind::Joint { dof, .. } => dof,
            _ => 0,
        });
    }

    // ---- constraints (Φ rows): actuators, loop constraints, Euler normalisations
    let mut constraints: Vec<ConstraintBlock> = Vec::new();
    let mut row = 0;
    let mut push = |name: String, c: Constraint, constraints: &mut Vec<ConstraintBlock>| {
        let r = c.rows();
        constraints.push(ConstraintBlock {
            name,
            constraint: c,
            row,
        });
        row += r;
    };
    for (i, a) in actuators.iter().enumerate() {
        push(
            format!("actuator '{}'", a.name),
            Constraint::ActuatorLength { actuator: i },
            &mut constraints,
        );
    }
    let mut constraint_names: Vec<(String, Option<Pos>)> = Vec::new();
    for (ci, c) in spec.constraints.iter().enumerate() {
        let name = c
            .name
            .as_ref()
            .map(|n| n.value.clone())
            .unwrap_or_else(|| format!("#{}", ci + 1));
        let el = format!("constraint '{name}'");
        let p = pos(&c.kind);
        let need_pts = |ctx: &Ctx| -> Result<(PointId, PointId)> {
            match (&c.a, &c.b) {
                (Some(a), Some(b)) => {
                    let pa = find_point(a, &el)?;
                    let pb = find_point(b, &el)?;
                    if points[pa.0].body == points[pb.0].body {
                        return Err(ctx.err(pos(&b.body), &el, "both points are on the same body, so the constraint is either always or never satisfied", Some("connect points on two different bodies".into())));
                    }
                    Ok((pa, pb))
                }
                _ => Err(ctx.err(
                    p,
                    &el,
                    "needs two points `a: {body: .., point: ..}` and `b: {body: .., point: ..}`",
                    None,
                )),
            }
        };
        // Names, given or default, must be unique (they identify the rows in messages).
        let name_pos = c.name.as_ref().map(pos).unwrap_or(p);
        if let Some((_, first)) = constraint_names.iter().find(|(n, _)| *n == name) {
            let first = match first {
                Some(fp) => format!("first used at line {}", fp.line),
                None => format!("the default name of the unnamed constraint {name}"),
            };
            return Err(ctx.err(
                name_pos,
                &el,
                format!("duplicate constraint name '{name}' ({first})"),
                Some("give every constraint a distinct `name:` (or leave it out to get the default `#N`)".into()),
            ));
        }
        constraint_names.push((name.clone(), c.name.as_ref().map(pos)));
        // Every field that does not belong to the type is an error, never ignored.
        let (type_name, allowed): (&str, &[&str]) = match c.kind.value {
            ConstraintType::Distance => ("distance", &["a", "b", "length"]),
            ConstraintType::Coincident => ("coincident", &["a", "b", "planar", "normal"]),
            ConstraintType::Mimic => ("mimic", &["coordinate", "leader", "ratio", "offset"]),
        };
        let known = |q: Pos| if q.is_known() { q } else { p };
        let present: [(&str, Option<Pos>); 9] = [
            ("a", c.a.as_ref().map(|r| known(pos(&r.body)))),
            ("b", c.b.as_ref().map(|r| known(pos(&r.body)))),
            ("length", c.length.as_ref().map(|n| known(pos(n)))),
            ("planar", c.planar.map(|_| p)),
            ("normal", c.normal.as_ref().map(|n| known(pos(n)))),
            ("coordinate", c.coordinate.as_ref().map(|n| known(pos(n)))),
            ("leader", c.leader.as_ref().map(|n| known(pos(n)))),
            ("ratio", c.ratio.as_ref().map(|n| known(pos(n)))),
            ("offset", c.offset.as_ref().map(|n| known(pos(n)))),
        ];
        for (field, at) in present {
            if let Some(at) = at {
                if !allowed.contains(&field) {
                    let list: Vec<String> = allowed.iter().map(|f| format!("`{f}`")).collect();
                    return Err(ctx.err(
                        at,
                        &el,
                        format!("field `{field}` does not apply to a {type_name} constraint"),
                        Some(format!(
                            "remove `{field}`; a {type_name} constraint takes {} (and an optional `name`)",
                            list.join(", ")
                        )),
                    ));
                }
            }
        }
        let cons = match c.kind.value {
            ConstraintType::Distance => {
                let (a, b) = need_pts(&ctx)?;
                let Some(l) = &c.length else {
                    return Err(ctx.err(p, &el, "a distance constraint needs `length`", None));
                };
                let length = ctx.num(l, &el)?;
                if length <= 0.0 {
                    return Err(ctx.err(
                        pos(l),
                        &el,
                        format!("length must be positive, got {length}"),
                        Some("for points that coincide use `type: coincident`".into()),
                    ));
                }
                Constraint::Distance { a, b, length }
            }
            ConstraintType::Coincident => {
                let (a, b) = need_pts(&ctx)?;
                let components = if c.planar == Some(true) {
                    let n = c.normal.as_ref().map(|n| n.value.index()).unwrap_or(2);
                    (0..3).filter(|&i| i != n).collect()
                } else {
                    if let Some(n) = &c.normal {
                        return Err(ctx.err(
                            pos(n),
                            &el,
                            "`normal` needs `planar: true`",
                            Some("add `planar: true` for a 2-equation (planar) coincidence, or remove `normal` for the 3D one".into()),
                        ));
                    }
                    vec![0, 1, 2]
                };
                Constraint::Coincident { a, b, components }
            }
            ConstraintType::Mimic => {
                let (Some(f), Some(l)) = (&c.coordinate, &c.leader) else {
                    return Err(ctx.err(
                        p,
                        &el,
                        "a mimic constraint needs `coordinate` (the follower) and `leader`",
                        None,
                    ));
                };
                let follower = find_coord(f, &el)?;
                let leader = find_coord(l, &el)?;
                if follower == leader {
                    return Err(ctx.err(pos(l), &el, "a coordinate cannot mimic itself", None));
                }
                let ratio = c
                    .ratio
                    .as_ref()
                    .map(|r| ctx.num(r, &el))
                    .transpose()?
                    .unwrap_or(1.0);
                let offset = c
                    .offset
                    .as_ref()
                    .map(|r| ctx.num(r, &el))
                    .transpose()?
                    .unwrap_or(0.0);
                Constraint::Mimic {
                    follower,
                    leader,
                    ratio,
                    offset,
                }
            }
        };
        push(el, cons, &mut constraints);
    }
    for (ji, j) in joints.iter().enumerate() {
        if j.kind == JointKind::Spherical {
            push(
                format!("Euler-parameter normalisation of joint '{}'", j.name),
                Constraint::EulerNormalization { joint: JointId(ji) },
                &mut constraints,
            );
        }
    }
    let n_constraints = row;

    // ---- inputs and outputs
    let mut inputs: Vec<CoordId> = Vec::new();
    for n in &spec.inputs {
        let c = find_coord(n, "inputs")?;
        if inputs.contains(&c) {
            return Err(ctx.err(
                pos(n),
                "inputs",
                format!("coordinate '{}' is listed twice", n.value),
                None,
            ));
        }
        inputs.push(c);
        coordinates[c.0].is_input = true;
    }
    let mut outputs: Vec<Output> = Vec::new();
    for (oi, o) in spec.outputs.iter().enumerate() {
        let el = format!("output #{}", oi + 1);
        let given = [
            o.point.is_some(),
            o.coordinate.is_some(),
            o.rotation.is_some(),
        ]
        .iter()
        .filter(|x| **x)
        .count();
        let p = Some(output_pos(o))
            .filter(|q| q.is_known())
            .or_else(|| key_pos(ctx.src, "outputs"))
            .unwrap_or_default();
        if given != 1 {
            return Err(ctx.err(p, &el, "an output needs exactly one of `point` (with `component`), `coordinate` or `rotation`", Some("e.g. `{point: {body: bucket, point: B2}, component: x}`".into())));
        }
        if o.component.is_some() && o.point.is_none() {
            return Err(ctx.err(p, &el, "`component` goes with `point`", None));
        }
        let (kind, default_name, is_angle) = if let Some(r) = &o.point {
            let point = find_point(r, &el)?;
            let Some(comp) = &o.component else {
                return Err(ctx.err(
                    pos(&r.point),
                    &el,
                    "a point output needs `component: x`, `y` or `z`",
                    None,
                ));
            };
            let axis = comp.value.index();
            (
                OutputKind::PointComponent { point, axis },
                format!(
                    "{}.{}.{}",
                    r.body.value,
                    r.point.value,
                    ["x", "y", "z"][axis]
                ),
                false,
            )
        } else if let Some(c) = &o.coordinate {
            let id = find_coord(c, &el)?;
            let ang = matches!(coordinates[id.0].kind, CoordinateKind::Joint { joint, .. } if matches!(joints[joint.0].kind, JointKind::Revolute { .. }));
            (OutputKind::Coordinate(id), c.value.clone(), ang)
        } else {
            let r = o.rotation.as_ref().expect("one is given");
            let body = find_body(&r.body, &el)?;
            if body == BodyId::GROUND {
                return Err(ctx.err(pos(&r.body), &el, "the ground does not rotate", None));
            }
            let a = match &r.axis {
                Some(a) => ctx.vec3(a, &el, "axis")?,
                None => [0.0, 0.0, 1.0],
            };
            let nrm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            if nrm < 1e-12 {
                return Err(ctx.err(pos(&r.body), &el, "the rotation axis is zero", None));
            }
            let axis = [a[0] / nrm, a[1] / nrm, a[2] / nrm];
            let reference = perpendicular(&axis);
            (
                OutputKind::Rotation {
                    body,
                    axis,
                    reference,
                },
                format!("{}.angle", r.body.value),
                true,
            )
        };
        let name = o
            .name
            .as_ref()
            .map(|n| n.value.clone())
            .unwrap_or(default_name);
        if outputs.iter().any(|x| x.name == name) {
            return Err(ctx.err(
                p,
                &el,
                format!("duplicate output name '{name}'"),
                Some("give the outputs distinct `name:`s".into()),
            ));
        }
        outputs.push(Output {
            name,
            kind,
            is_angle,
        });
    }

    // ---- initial configuration
    let mut initial_map: Vec<_> = spec.initial.iter().collect();
    initial_map.sort_by_key(|(k, _)| (k.referenced.line(), k.referenced.column()));
    for (k, v) in initial_map {
        let c = find_coord(k, "initial")?;
        if initial[c.0].is_some() {
            return Err(ctx.err(
                pos(k),
                "initial",
                format!(
                    "coordinate '{}' already has an initial value in its joint or actuator",
                    k.value
                ),
                Some("give it in one place only".into()),
            ));
        }
        let value = ctx.num(v, "initial")?;
        if let CoordinateKind::ActuatorLength { actuator } = coordinates[c.0].kind {
            if value <= 0.0 {
                return Err(ctx.err(
                    pos(v),
                    "initial",
                    format!(
                        "coordinate '{}' is the length of actuator '{}' and must be positive, got {value}",
                        k.value, actuators[actuator].name
                    ),
                    Some("give the distance between the actuator's end points in m (> 0), or leave it out to take it from the geometry of the initial guess".into()),
                ));
            }
        }
        initial[c.0] = Some(value);
    }
    let mut q_guess: Vec<f64> = initial.iter().map(|v| v.unwrap_or(0.0)).collect();
    for j in &joints {
        if j.kind == JointKind::Spherical && j.coords.iter().all(|c| initial[c.0].is_none()) {
            q_guess[j.coords[0].0] = 1.0;
        }
    }
    for (qi, c) in coordinates.iter().enumerate() {
        if initial[qi].is_none() {
            if let Some((lo, hi)) = c.limits {
                if !(lo..=hi).contains(&q_guess[qi]) {
                    q_guess[qi] = 0.5 * (lo + hi);
                }
            }
        }
    }

    // ---- proximity pairs
    let mut proximity = Vec::new();
    for pspec in &spec.proximity {
        let el = format!("proximity pair '{}'–'{}'", pspec.a.value, pspec.b.value);
        let a = find_body(&pspec.a, &el)?;
        let b = find_body(&pspec.b, &el)?;
        if a == b {
            return Err(ctx.err(
                pos(&pspec.b),
                &el,
                "a body cannot be paired with itself",
                None,
            ));
        }
        for (id, n) in [(a, &pspec.a), (b, &pspec.b)] {
            if bodies[id.0].shapes.is_empty() {
                return Err(ctx.err(
                    pos(n),
                    &el,
                    format!("body '{}' has no geometry", n.value),
                    Some("add `geometry:` to the body".into()),
                ));
            }
        }
        let margin = ctx.num(&pspec.margin, &el)?;
        let stiffness = pspec
            .stiffness
            .as_ref()
            .map(|s| ctx.num(s, &el))
            .transpose()?
            .unwrap_or(100.0);
        let delta = pspec
            .delta
            .as_ref()
            .map(|s| ctx.num(s, &el))
            .transpose()?
            .unwrap_or(0.01);
        if margin <= 0.0 || stiffness <= 0.0 || delta <= 0.0 {
            return Err(ctx.err(
                pos(&pspec.a),
                &el,
                "margin, stiffness and delta must be positive",
                None,
            ));
        }
        proximity.push(ProximityPair {
            a,
            b,
            margin,
            stiffness,
            delta,
        });
    }

    let model = Model {
        name: spec.name.clone().unwrap_or_else(|| {
            Path::new(&src.name)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "model".into())
        }),
        gravity,
        bodies,
        joints,
        coordinates,
        points,
        actuators,
        constraints,
        inputs,
        outputs,
        initial,
        q_guess,
        proximity,
        hydraulics: Vec::new(),
        n_constraints,
    };
    check_dimensions(&model, &ctx, spec)?;
    let mut model = model;
    model.hydraulics = crate::hydraulics::compile::compile_hydraulics(&ctx, spec, &model)?;
    // Actuator lengths not given: take them from the geometry of the guess.
    let poses = crate::kinematics::maps::body_poses_f64(&model, &model.q_guess);
    for a in &model.actuators {
        if model.initial[a.coord.0].is_none() {
            let pa = poses[model.points[a.from.0].body.0].point(&model.points[a.from.0].local);
            let pb = poses[model.points[a.to.0].body.0].point(&model.points[a.to.0].local);
            let d = crate::math::sub(&pa, &pb);
            model.q_guess[a.coord.0] = crate::math::dot(&d, &d).sqrt();
        }
    }
    Ok(model)
}

fn check_dimensions(model: &Model, ctx: &Ctx, spec: &ModelSpec) -> Result<()> {
    let (k, n, m, nc) = (model.nq(), model.ny(), model.nz(), model.nc());
    // The first input; with none, the `inputs:` key, else the first coordinate's
    // joint or actuator, else the first constraint.
    let first_input = spec
        .inputs
        .first()
        .map(pos)
        .filter(|q| q.is_known())
        .or_else(|| key_pos(ctx.src, "inputs"))
        .or_else(|| {
            spec.joints
                .iter()
                .find(|j| j.kind.value != JointType::Fixed)
                .map(|j| pos(&j.name))
        })
        .or_else(|| spec.actuators.first().map(|a| pos(&a.name)))
        .or_else(|| spec.constraints.first().map(|c| pos(&c.kind)))
        .or_else(|| spec.joints.first().map(|j| pos(&j.name)))
        .unwrap_or_default();
    if nc + n != k {
        let list: Vec<String> = model
            .constraints
            .iter()
            .map(|c| format!("{} ({} eq.)", c.name, c.constraint.rows()))
            .collect();
        let help = if nc + n > k {
            format!("remove {} input(s) or constraint equation(s); with k = {k} coordinates the inputs and constraints together must number k", nc + n - k)
        } else if n == 0 {
            format!("list the {} actuated coordinate(s) under `inputs: [..]` (or add constraint equations); every coordinate must be either driven or determined by a constraint", k - nc)
        } else {
            format!("add {} input(s) (actuated coordinates) or constraint equation(s); every coordinate must be either driven or determined by a constraint", k - nc - n)
        };
        return Err(ctx.err(
            first_input,
            "inputs",
            format!(
                "inconsistent degrees of freedom: k = {k} coordinates and n = {n} inputs need k − n = {} constraint equations, but the model has {nc}{}",
                k as i64 - n as i64,
                if list.is_empty() { String::new() } else { format!(": {}", list.join(", ")) }
            ),
            Some(help),
        ));
    }
    if m > n {
        let p = spec
            .outputs
            .first()
            .map(output_pos)
            .filter(|q| q.is_known())
            .or_else(|| key_pos(ctx.src, "outputs"))
            .unwrap_or_default();
        return Err(ctx.err(
            p,
            "outputs",
            format!(
                "m = {m} outputs exceed n = {n} inputs: the task cannot be achieved by the inputs"
            ),
            Some(format!(
                "remove {} output(s) or add input(s); the m outputs must be achievable by the n inputs (m ≤ n)",
                m - n
            )),
        ));
    }
    Ok(())
}

/// Position of an output: its name, else its point, coordinate or rotation body.
fn output_pos(o: &OutputSpec) -> Pos {
    o.name.as_ref().map(pos).unwrap_or_else(|| {
        o.point
            .as_ref()
            .map(|r| pos(&r.body))
            .or(o.coordinate.as_ref().map(pos))
            .or(o.rotation.as_ref().map(|r| pos(&r.body)))
            .unwrap_or_default()
    })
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

fn perpendicular(a: &Vec3<f64>) -> Vec3<f64> {
    // The world axis least aligned with a, projected orthogonal to a.
    let i = (0..3)
        .min_by(|&i, &j| a[i].abs().total_cmp(&a[j].abs()))
        .unwrap_or(0);
    let mut e = [0.0; 3];
    e[i] = 1.0;
    let d = e[0] * a[0] + e[1] * a[1] + e[2] * a[2];
    let u = [e[0] - d * a[0], e[1] - d * a[1], e[2] - d * a[2]];
    let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    [u[0] / n, u[1] / n, u[2] / n]
}

fn compile_inertia(ctx: &Ctx, spec: &Option<InertiaSpec>, el: &str, at: Pos) -> Result<Mat3<f64>> {
    let Some(s) = spec else {
        return Err(ctx.err(at, el, "missing `inertia`", Some("give `inertia: {izz: ..}` (planar), `{principal: [ixx, iyy, izz]}` or `{matrix: [[..], [..], [..]]}`".into())));
    };
    let comps = [&s.ixx, &s.iyy, &s.izz, &s.ixy, &s.ixz, &s.iyz];
    let n_comp = comps.iter().filter(|c| c.is_some()).count();
    let forms = usize::from(s.matrix.is_some())
        + usize::from(s.principal.is_some())
        + usize::from(n_comp > 0);
    if forms != 1 {
        return Err(ctx.err(at, el, "give the inertia in exactly one form: `matrix`, `principal`, or components `ixx`..`iyz` (or `izz` alone for planar models)", None));
    }
    let g = |o: &Option<Num>| -> Result<f64> {
        o.as_ref()
            .map(|n| ctx.num(n, el))
            .transpose()
            .map(|v| v.unwrap_or(0.0))
    };
    let mut planar_only = false;
    let m = if let Some(mat) = &s.matrix {
        if mat.value.len() != 3 {
            return Err(ctx.err(pos(mat), el, "`matrix` needs 3 rows", None));
        }
        let mut m = [[0.0; 3]; 3];
        for (i, r) in mat.value.iter().enumerate() {
            let row = ctx.list(r, 3, el, "inertia row")?;
            m[i] = [row[0], row[1], row[2]];
        }
        for i in 0..3 {
            for j in 0..i {
                if (m[i][j] - m[j][i]).abs() > 1e-12 * (1.0 + m[i][j].abs()) {
                    return Err(ctx.err(pos(mat), el, format!("the inertia matrix is not symmetric: entry ({},{}) = {} but ({},{}) = {}", i + 1, j + 1, m[i][j], j + 1, i + 1, m[j][i]), None));
                }
            }
        }
        m
    } else if let Some(p) = &s.principal {
        let v = ctx.vec3(p, el, "principal")?;
        [[v[0], 0.0, 0.0], [0.0, v[1], 0.0], [0.0, 0.0, v[2]]]
    } else {
        let (ixx, iyy, izz, ixy, ixz, iyz) = (
            g(&s.ixx)?,
            g(&s.iyy)?,
            g(&s.izz)?,
            g(&s.ixy)?,
            g(&s.ixz)?,
            g(&s.iyz)?,
        );
        planar_only = s.izz.is_some() && n_comp == 1;
        [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]
    };
    if planar_only {
        if m[2][2] <= 0.0 {
            return Err(ctx.err(
                at,
                el,
                format!("izz must be positive, got {}", m[2][2]),
                None,
            ));
        }
        return Ok(m);
    }
    // Where the tensor is written: the matrix, the principal list or the first component.
    let form_at = s
        .matrix
        .as_ref()
        .map(pos)
        .or(s.principal.as_ref().map(pos))
        .or(comps.iter().find_map(|c| c.as_ref().map(pos)))
        .filter(|q| q.is_known())
        .unwrap_or(at);
    let e = sym_eigenvalues(&m);
    if e[0] <= 0.0 {
        return Err(ctx.err(
            form_at,
            el,
            format!("the inertia is not positive definite (eigenvalues {:.6e}, {:.6e}, {:.6e})", e[0], e[1], e[2]),
            Some("inertia about the centre of mass must have positive principal moments; check signs of the products of inertia".into()),
        ));
    }
    // Triangle inequality of the principal moments: each is at most the sum of the
    // other two (equality for a flat plate), up to a relative rounding tolerance.
    let trace = e[0] + e[1] + e[2];
    if e[2] > e[0] + e[1] + 1e-9 * trace {
        return Err(ctx.err(
            form_at,
            el,
            format!(
                "the principal moments of inertia {:.6e}, {:.6e}, {:.6e} violate the triangle inequality: the largest, {:.6e}, exceeds the sum of the other two, {:.6e}",
                e[0], e[1], e[2], e[2], e[0] + e[1]
            ),
            Some("no rigid body has these moments (each principal moment must be at most the sum of the other two); check the values, their units and which axis is which; for a planar model give `izz` alone".into()),
        ));
    }
    Ok(m)
}

fn compile_shapes(ctx: &Ctx, geo: &[GeometrySpec], el: &str) -> Result<Vec<Shape>> {
    let mut out = Vec::new();
    for g in geo {
        let p = pos(&g.shape);
        let positive = |n: &Option<Num>, what: &str| -> Result<f64> {
            let Some(n) = n else {
                return Err(ctx.err(p, el, format!("this shape needs `{what}`"), None));
            };
            let v = ctx.num(n, el)?;
            if v <= 0.0 {
                return Err(ctx.err(
                    pos(n),
                    el,
                    format!("`{what}` must be positive, got {v}"),
                    None,
                ));
            }
            Ok(v)
        };
        // Fields that do not belong to the shape are errors, never ignored.
        let (shape_name, allowed): (&str, &[&str]) = match g.shape.value {
            ShapeType::Box => ("box", &["size", "origin"]),
            ShapeType::Sphere => ("sphere", &["radius", "origin"]),
            ShapeType::Cylinder => ("cylinder", &["radius", "length", "origin"]),
            ShapeType::Capsule => ("capsule", &["from", "to", "radius"]),
        };
        let known = |q: Pos| if q.is_known() { q } else { p };
        let origin_pos = g.origin.as_ref().map(|o| {
            o.xyz
                .as_ref()
                .or(o.rpy.as_ref())
                .map(|l| known(pos(l)))
                .unwrap_or(p)
        });
        let present: [(&str, Option<Pos>); 6] = [
            ("size", g.size.as_ref().map(|l| known(pos(l)))),
            ("radius", g.radius.as_ref().map(|n| known(pos(n)))),
            ("length", g.length.as_ref().map(|n| known(pos(n)))),
            ("from", g.from.as_ref().map(|l| known(pos(l)))),
            ("to", g.to.as_ref().map(|l| known(pos(l)))),
            ("origin", origin_pos),
        ];
        for (field, at) in present {
            if let Some(at) = at {
                if !allowed.contains(&field) {
                    let list: Vec<String> = allowed.iter().map(|f| format!("`{f}`")).collect();
                    let help = if g.shape.value == ShapeType::Capsule && field == "origin" {
                        "a capsule is placed by `from`/`to`; remove `origin` and give the segment end points in the body frame".to_string()
                    } else {
                        format!("remove `{field}`; a {shape_name} takes {}", list.join(", "))
                    };
                    return Err(ctx.err(
                        at,
                        el,
                        format!("field `{field}` does not apply to a {shape_name}"),
                        Some(help),
                    ));
                }
            }
        }
        let shape = match g.shape.value {
            ShapeType::Box => {
                let Some(s) = &g.size else {
                    return Err(ctx.err(p, el, "a box needs `size: [lx, ly, lz]`", None));
                };
                let s = ctx.vec3(s, el, "size")?;
                if s.iter().any(|v| *v <= 0.0) {
                    return Err(ctx.err(p, el, "box sizes must be positive", None));
                }
                Shape::Cuboid {
                    half_extents: [s[0] / 2.0, s[1] / 2.0, s[2] / 2.0],
                    pose: ctx.pose(&g.origin, el)?,
                }
            }
            ShapeType::Sphere => Shape::Ball {
                radius: positive(&g.radius, "radius")?,
                pose: ctx.pose(&g.origin, el)?,
            },
            ShapeType::Cylinder => Shape::Cylinder {
                radius: positive(&g.radius, "radius")?,
                length: positive(&g.length, "length")?,
                pose: ctx.pose(&g.origin, el)?,
            },
            ShapeType::Capsule => {
                let (Some(a), Some(b)) = (&g.from, &g.to) else {
                    return Err(ctx.err(
                        p,
                        el,
                        "a capsule needs `from: [..]`, `to: [..]` and `radius`",
                        None,
                    ));
                };
                Shape::Capsule {
                    a: ctx.vec3(a, el, "from")?,
                    b: ctx.vec3(b, el, "to")?,
                    radius: positive(&g.radius, "radius")?,
                }
            }
        };
        out.push(shape);
    }
    Ok(out)
}

/// Rodrigues rotation (re-exported for model builders).
pub fn rotation(axis: &Vec3<f64>, angle: f64) -> Mat3<f64> {
    axis_angle(axis, angle)
}
