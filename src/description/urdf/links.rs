//! Links: their declaration, their inertia, and what they carry (points and
//! collision geometry), gathered per body of the model.

use super::{LinkContents, LinkInfo, Reader, STD_LINK};
use crate::compile::Ctx;
use crate::description::spec::*;
use crate::error::Result;
use crate::math::{sym_eigenvalues, Mat3, Pose};
use roxmltree::Node;
use std::collections::HashMap;
use std::ops::Range;

impl<'a, 'i> Reader<'a, 'i> {
    /// The `<link>` elements: unique names, known children, and whether each has
    /// a mass.
    pub(super) fn links(&self, root: &Node<'a, 'i>) -> Result<Vec<LinkInfo<'a, 'i>>> {
        let mut links: Vec<LinkInfo> = Vec::new();
        for l in self.std_children(root, "link") {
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
                &self.tag_range(root),
                "robot",
                "the robot has no <link>",
                Some("describe the bodies as <link name=\"...\"> elements".into()),
            ));
        }
        Ok(links)
    }

    /// The bodies (one per link that is neither the root nor merged), and the
    /// points and collision geometry of every link moved to the body it belongs
    /// to. Fills the tables `point_owner` and `mesh_only`.
    pub(super) fn link_contents(&mut self, ctx: &Ctx) -> Result<LinkContents> {
        let mut bodies: Vec<BodySpec> = Vec::new();
        let mut ground = GroundSpec {
            points: HashMap::new(),
            geometry: Vec::new(),
        };
        let mut point_owner: HashMap<(String, String), (String, Range<usize>)> = HashMap::new();
        let mut mesh_only: HashMap<String, String> = HashMap::new();
        let mut geometry_of: HashMap<String, Vec<GeometrySpec>> = HashMap::new();
        let mut points_of: HashMap<String, Vec<(Name, NumList)>> = HashMap::new();
        for (li, l) in self.links.iter().enumerate() {
            let el = format!("link '{}'", l.name);
            let t = &self.targets[li];
            if !t.merged && li != self.root_link {
                bodies.push(self.body(l, &el)?);
            }
            let mut meshes = Vec::new();
            for c in self.std_children(&l.node, "collision") {
                if let Some(g) = self.collision(&c, t, &el, &mut meshes)? {
                    geometry_of.entry(t.body.clone()).or_default().push(g);
                }
            }
            if !meshes.is_empty() {
                mesh_only.entry(t.body.clone()).or_insert(meshes.join(", "));
            }
            for p in l
                .node
                .children()
                .filter(|c| Self::is_ext(c) && c.tag_name().name() == "point")
            {
                let (name, name_range, xyz) = self.point(&p, l, t, &el, ctx, &point_owner)?;
                point_owner.insert(
                    (t.body.clone(), name.value.clone()),
                    (l.name.clone(), name_range),
                );
                points_of
                    .entry(t.body.clone())
                    .or_default()
                    .push((name, xyz));
            }
        }
        // A body with a box, cylinder, sphere or capsule besides its meshes is not
        // mesh-only.
        mesh_only.retain(|body, _| !geometry_of.contains_key(body));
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
        self.point_owner = point_owner;
        self.mesh_only = mesh_only;
        Ok(LinkContents { bodies, ground })
    }

    /// The body of a massive link: mass, centre of mass and inertia.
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
        let inertia = self.inertia(&inode, &Pose::from(&origin.tf).rot, el)?;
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

    /// An `<inertia>` about the centre of mass in the inertial frame `r`, rotated
    /// into the link frame: I_link = R I Rᵀ (only `izz` if the inertia is planar
    /// and R keeps the z axis).
    fn inertia(&self, inode: &Node<'a, 'i>, r: &Mat3<f64>, el: &str) -> Result<InertiaSpec> {
        const COMPS: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
        self.check_attrs(inode, &COMPS, &[], el)?;
        let mut c = [0.0; 6];
        for (k, name) in COMPS.iter().enumerate() {
            if let Some(a) = self.attr(inode, name) {
                c[k] = self.std_scalar(&a, el)?.0;
            }
        }
        let i_local = [[c[0], c[1], c[2]], [c[1], c[3], c[4]], [c[2], c[4], c[5]]];
        let planar = c[0] == 0.0 && c[1] == 0.0 && c[2] == 0.0 && c[3] == 0.0 && c[4] == 0.0;
        let range = self.tag_range(inode);
        let mut spec = InertiaSpec {
            matrix: None,
            principal: None,
            ixx: None,
            iyy: None,
            izz: None,
            ixy: None,
            ixz: None,
            iyz: None,
        };
        if planar && r[0][2] == 0.0 && r[1][2] == 0.0 {
            if c[5] <= 0.0 {
                return Err(self.err(
                    &range,
                    el,
                    format!("izz must be positive, got {}", c[5]),
                    None,
                ));
            }
            spec.izz = Some(self.spanned(NumSpec::Value(c[5]), &range));
            return Ok(spec);
        }
        let e = sym_eigenvalues(&i_local);
        if e[0].is_nan() || e[0] <= 0.0 {
            return Err(self.err(
                &range,
                el,
                format!("the inertia is not positive definite (eigenvalues {:.6e}, {:.6e}, {:.6e})", e[0], e[1], e[2]),
                Some("give the inertia about the centre of mass; the principal moments must be positive (check the signs of ixy, ixz, iyz); only izz alone is accepted as the planar form".into()),
            ));
        }
        // I_link = R I Rᵀ, exactly symmetric
        let w = crate::math::spatial::rotate_symmetric(r, &i_local);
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
        spec.matrix = Some(self.spanned(rows, &range));
        Ok(spec)
    }
}
