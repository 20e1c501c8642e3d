//! The inertia of a body: a matrix, principal moments, or components (`izz`
//! alone for planar models), positive definite.

use super::{pos, Ctx};
use crate::description::spec::*;
use crate::error::{Pos, Result};
use crate::math::{sym_eigenvalues, Mat3};

pub(super) fn compile_inertia(
    ctx: &Ctx,
    spec: &Option<InertiaSpec>,
    el: &str,
    at: Pos,
) -> Result<Mat3<f64>> {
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
