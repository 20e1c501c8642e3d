//! The coordinates q: joint coordinates and actuator lengths, each name once, in
//! the order of `coordinates:` or of appearance.

use super::{pos, Compiler};
use crate::description::spec::*;
use crate::error::{did_you_mean, Result};
use crate::model::*;

impl Compiler<'_> {
    /// The coordinates in their order, their initial values, and the coordinates
    /// of every joint and actuator.
    pub(super) fn coordinates(&mut self) -> Result<()> {
        for (i, d) in self.coord_decls.iter().enumerate() {
            if let Some(o) = self.coord_decls[..i].iter().find(|o| o.name == d.name) {
                return Err(self.ctx.err(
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
        let order = self.coordinate_order()?;
        for &i in &order {
            let d = &self.coord_decls[i];
            self.coordinates.push(Coordinate {
                name: d.name.clone(),
                kind: d.kind,
                limits: d.limits,
                is_input: false,
            });
            self.initial.push(d.initial);
        }
        for (qi, c) in self.coordinates.iter().enumerate() {
            match c.kind {
                CoordinateKind::Joint { joint, .. } => {
                    self.joints[joint.0].coords.push(CoordId(qi))
                }
                CoordinateKind::ActuatorLength { actuator } => {
                    self.actuators[actuator].coord = CoordId(qi)
                }
            }
        }
        // joint coordinate lists must follow the joint's own dof order
        for j in self.joints.iter_mut() {
            j.coords.sort_by_key(|c| match self.coordinates[c.0].kind {
                CoordinateKind::Joint { dof, .. } => dof,
                _ => 0,
            });
        }
        Ok(())
    }

    /// The order of the declarations: as listed under `coordinates:` (each once),
    /// else by position in the file.
    fn coordinate_order(&self) -> Result<Vec<usize>> {
        let spec = self.spec;
        Ok(match &spec.coordinates {
            Some(list) => {
                let mut ord = Vec::new();
                for n in &list.value {
                    let Some(i) = self.coord_decls.iter().position(|d| d.name == n.value) else {
                        let help = did_you_mean(
                            &n.value,
                            self.coord_decls.iter().map(|d| d.name.as_str()),
                        )
                        .map(|d| format!("did you mean '{d}'?"));
                        return Err(self.ctx.err(
                            pos(n),
                            "coordinates",
                            format!("unknown coordinate '{}'", n.value),
                            help,
                        ));
                    };
                    if ord.contains(&i) {
                        return Err(self.ctx.err(
                            pos(n),
                            "coordinates",
                            format!("coordinate '{}' is listed twice", n.value),
                            None,
                        ));
                    }
                    ord.push(i);
                }
                if let Some(missing) = (0..self.coord_decls.len()).find(|i| !ord.contains(i)) {
                    return Err(self.ctx.err(pos(list), "coordinates", format!("the list does not contain coordinate '{}'", self.coord_decls[missing].name), Some("list every coordinate exactly once, or remove `coordinates:` to use the order of appearance".into())));
                }
                ord
            }
            None => {
                let mut ord: Vec<usize> = (0..self.coord_decls.len()).collect();
                ord.sort_by_key(|&i| {
                    (
                        self.coord_decls[i].pos.line,
                        self.coord_decls[i].pos.column,
                        i,
                    )
                });
                ord
            }
        })
    }

    /// A coordinate by name (with a located error naming the coordinates).
    pub(super) fn find_coord(&self, n: &Name, el: &str) -> Result<CoordId> {
        self.coordinates
            .iter()
            .position(|c| c.name == n.value)
            .map(CoordId)
            .ok_or_else(|| {
                let coord_names: Vec<&str> =
                    self.coordinates.iter().map(|c| c.name.as_str()).collect();
                let help = did_you_mean(&n.value, coord_names.iter().copied())
                    .map(|d| format!("did you mean '{d}'?"))
                    .unwrap_or_else(|| format!("coordinates: {}", coord_names.join(", ")));
                self.ctx.err(
                    pos(n),
                    el,
                    format!("unknown coordinate '{}'", n.value),
                    Some(help),
                )
            })
    }
}
