#!/usr/bin/env python3
"""Translate a compound model YAML (docs/format.md) into URDF with compound:
extension elements (docs/urdf.md).

    python3 models/tools/yaml_to_urdf.py models/excavator.yaml > models/excavator.urdf

The shipped models/excavator.urdf and models/forestry_crane.urdf are made with it;
tests/machines_urdf.rs checks that each compiles to the same model as its YAML
(coordinates, constraints, inputs, outputs, hydraulics, q0, and Phi, r, s, their
Jacobians, M, S and Q^A at random states). Edit the YAML and regenerate.

What it covers is what those machines use: bodies with principal or component
inertias, points, box, sphere and capsule geometry; fixed, revolute and prismatic
joints with translation-only origins; linear actuators; distance constraints;
point and coordinate outputs; hydraulics; initial values; gravity; parameters.
Anything else stops it with a message.

Numbers in standard URDF elements must be plain numbers, so expressions there
(inertias such as "8000 * (3.2^2 + 0.9^2) / 12", origins such as [boom_length, 0,
0]) are evaluated here, with the YAML text kept in a comment beside them. In
compound: elements the YAML text is kept as written (expressions are allowed
there). Comment blocks of the YAML (the header, the one before `hydraulics:`, the
one before a constraint) are carried over as XML comments.

Needs PyYAML (Debian: python3-yaml; PyPI: PyYAML).
"""

import math
import sys

import yaml


def fail(msg):
    sys.exit(f"yaml_to_urdf: {msg}")


class Expr:
    """Evaluate the numbers of the YAML format (docs/format.md §3) in Python."""

    FUNCS = {
        "sqrt": math.sqrt, "sin": math.sin, "cos": math.cos, "tan": math.tan,
        "asin": math.asin, "acos": math.acos, "atan": math.atan,
        "atan2": math.atan2, "abs": abs, "exp": math.exp, "ln": math.log,
        "pi": math.pi,
    }

    def __init__(self, parameters):
        self.env = dict(self.FUNCS)
        pending = dict(parameters or {})
        # Parameters may refer to each other: evaluate until nothing changes.
        while pending:
            done = [k for k, v in pending.items() if self._try(v) is not None]
            if not done:
                fail(f"cannot evaluate parameters {sorted(pending)}")
            for k in done:
                self.env[k] = self._try(pending.pop(k))

    def _try(self, v):
        try:
            return self(v)
        except NameError:
            return None

    def __call__(self, v):
        if isinstance(v, bool):
            fail(f"a number was expected, got {v!r}")
        if isinstance(v, (int, float)):
            return float(v)
        return float(eval(str(v).replace("^", "**"), {"__builtins__": {}}, self.env))


def num(x):
    """A float as the shortest text that reads back to the same double."""
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def raw(v):
    """A YAML number or expression as written, for a compound: attribute."""
    if isinstance(v, float):
        return num(v)
    return str(v)


def raw_list(vs):
    out = [raw(v) for v in vs]
    for t in out:
        if " " in t:
            fail(f"'{t}': an expression in a vector must not contain spaces (docs/urdf.md §1)")
    return " ".join(out)


def xml_comment(text, indent):
    text = text.replace("--", "- -").rstrip()
    lines = text.split("\n")
    if len(lines) == 1:
        return [f"{indent}<!-- {lines[0]} -->"]
    return [f"{indent}<!--"] + [f"{indent}  {l}".rstrip() for l in lines] + [f"{indent}-->"]


class Comments:
    """The comment blocks of the YAML text, each keyed by the line after it."""

    def __init__(self, text):
        self.header = []
        self.blocks = []  # (next non-comment line, [comment lines])
        block = []
        in_header = True
        for line in text.split("\n"):
            s = line.strip()
            if s.startswith("#"):
                (self.header if in_header else block).append(s[1:].strip() if s != "#" else "")
            else:
                if block:
                    self.blocks.append((s, block))
                    block = []
                if s:
                    in_header = False

    def before(self, predicate):
        for line, block in self.blocks:
            if predicate(line):
                return "\n".join(block)
        return None


class Writer:
    def __init__(self, spec, comments, source):
        self.spec = spec
        self.c = comments
        self.source = source
        self.e = Expr(spec.get("parameters"))
        self.out = []
        self.hyd = {h["coordinate"]: h for h in spec.get("hydraulics", [])}

    def w(self, line=""):
        self.out.append(line)

    def vec(self, vs):
        return " ".join(num(self.e(v)) for v in vs)

    def annotated(self, vs):
        """Evaluated vector, and the YAML text if it had expressions."""
        exprs = any(isinstance(v, str) for v in vs)
        return self.vec(vs), ("[" + ", ".join(raw(v) for v in vs) + "]") if exprs else None

    def write(self):
        s = self.spec
        known = {"name", "parameters", "gravity", "ground", "bodies", "joints", "actuators",
                 "constraints", "coordinates", "inputs", "outputs", "initial", "proximity",
                 "hydraulics"}
        for k in s:
            if k not in known:
                fail(f"unknown top-level key '{k}'")
        self.w('<?xml version="1.0"?>')
        header = "\n".join(self.c.header)
        note = (f"Generated from {self.source} by models/tools/yaml_to_urdf.py: edit the YAML\n"
                f"and regenerate. The same machine in URDF with compound: extension elements\n"
                f"(docs/urdf.md); tests/machines_urdf.rs checks that both compile to the same\n"
                f"model. The YAML's comments follow.\n\n")
        self.out += xml_comment(note + header, "")
        self.w(f'<robot name="{s.get("name", "model")}" xmlns:compound="https://compound.dev/urdf">')
        self.w()
        for k, v in (s.get("parameters") or {}).items():
            self.w(f'  <compound:parameter name="{k}" value="{raw(v)}"/>'
                   f'  <!-- = {num(self.e(v))} -->' if isinstance(v, str) else
                   f'  <compound:parameter name="{k}" value="{raw(v)}"/>')
        if "gravity" in s:
            self.w(f'  <compound:gravity xyz="{raw_list(s["gravity"])}"/>')
        self.w()
        self.ground()
        for b in s.get("bodies", []):
            self.body(b)
        for j in s.get("joints", []):
            self.joint(j)
        self.extensions()
        self.w("</robot>")
        return "\n".join(self.out) + "\n"

    def ground(self):
        g = self.spec.get("ground") or {}
        if set(g) - {"points", "geometry"}:
            fail("ground: only points and geometry are supported")
        self.w("  <!-- The root link is the fixed ground. -->")
        if not g:
            self.w('  <link name="ground"/>')
        else:
            self.w('  <link name="ground">')
            for shape in g.get("geometry", []):
                self.geometry(shape)
            self.points(g.get("points", {}))
            self.w("  </link>")
        self.w()

    def body(self, b):
        if set(b) - {"name", "mass", "com", "inertia", "points", "geometry"}:
            fail(f"body {b['name']}: unsupported keys {sorted(set(b) - {'name'})}")
        self.w(f'  <link name="{b["name"]}">')
        self.w("    <inertial>")
        if "com" in b:
            xyz, text = self.annotated(b["com"])
            self.w(f'      <origin xyz="{xyz}"/>' + (f"  <!-- {text} -->" if text else ""))
        mass = b["mass"]
        self.w(f'      <mass value="{num(self.e(mass))}"/>'
               + (f"  <!-- {mass} -->" if isinstance(mass, str) else ""))
        self.inertia(b["name"], b.get("inertia") or {})
        self.w("    </inertial>")
        for shape in b.get("geometry", []):
            self.geometry(shape)
        self.points(b.get("points", {}))
        self.w("  </link>")
        self.w()

    def inertia(self, body, i):
        comps = dict.fromkeys(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"], 0)
        if "principal" in i:
            comps["ixx"], comps["iyy"], comps["izz"] = i["principal"]
        elif "matrix" in i:
            m = i["matrix"]
            comps.update(ixx=m[0][0], ixy=m[0][1], ixz=m[0][2], iyy=m[1][1], iyz=m[1][2], izz=m[2][2])
        else:
            for k in comps:
                if k in i:
                    comps[k] = i[k]
        exprs = [f"{k} = {v}" for k, v in comps.items() if isinstance(v, str)]
        if exprs:
            self.w(f"      <!-- {'; '.join(exprs)} -->")
        attrs = " ".join(f'{k}="{num(self.e(v))}"' for k, v in comps.items())
        self.w(f"      <inertia {attrs}/>")

    def geometry(self, g):
        shape = g["shape"]
        if shape == "capsule":
            a = [self.e(v) for v in g["from"]]
            b = [self.e(v) for v in g["to"]]
            d = [bi - ai for ai, bi in zip(a, b)]
            length = math.sqrt(sum(x * x for x in d))
            mid = [(ai + bi) / 2 for ai, bi in zip(a, b)]
            # R = Rz(yaw) Ry(pitch) turns the capsule's local z axis onto b - a.
            pitch = math.atan2(math.hypot(d[0], d[1]), d[2])
            yaw = math.atan2(d[1], d[0]) if math.hypot(d[0], d[1]) > 0 else 0.0
            rpy = f' rpy="0 {num(pitch)} {num(yaw)}"' if pitch != 0 or yaw != 0 else ""
            self.w("    <collision>")
            self.w(f"      <!-- capsule from [{', '.join(raw(v) for v in g['from'])}] to "
                   f"[{', '.join(raw(v) for v in g['to'])}]: URDF capsules lie along local z -->")
            self.w(f'      <origin xyz="{" ".join(num(x) for x in mid)}"{rpy}/>')
            self.w(f'      <geometry><capsule radius="{num(self.e(g["radius"]))}" length="{num(length)}"/></geometry>')
            self.w("    </collision>")
            return
        o = g.get("origin") or {}
        self.w("    <collision>")
        if o:
            rpy = f' rpy="{self.vec(o["rpy"])}"' if "rpy" in o else ""
            self.w(f'      <origin xyz="{self.vec(o.get("xyz", [0, 0, 0]))}"{rpy}/>')
        if shape == "box":
            self.w(f'      <geometry><box size="{self.vec(g["size"])}"/></geometry>')
        elif shape == "sphere":
            self.w(f'      <geometry><sphere radius="{num(self.e(g["radius"]))}"/></geometry>')
        else:
            fail(f"geometry shape '{shape}' is not supported by this script")
        self.w("    </collision>")

    def points(self, pts):
        for n, p in pts.items():
            self.w(f'    <compound:point name="{n}" xyz="{raw_list(p)}"/>')

    def joint(self, j):
        kind = j["type"]
        lim = j.get("limits")
        if kind == "revolute":
            urdf_type = "revolute" if lim else "continuous"
        elif kind in ("prismatic", "fixed"):
            urdf_type = kind
        else:
            fail(f"joint {j['name']}: type '{kind}' is not supported")
        coord = j.get("coordinate")
        attr = f' compound:coordinate="{coord}"' if coord and coord != j["name"] else ""
        self.w(f'  <joint name="{j["name"]}" type="{urdf_type}"{attr}>')
        o = j.get("origin") or {}
        if set(o) - {"xyz"}:
            fail(f"joint {j['name']}: only xyz origins are supported")
        if o:
            xyz, text = self.annotated(o["xyz"])
            self.w(f'    <origin xyz="{xyz}"/>' + (f"  <!-- {text} -->" if text else ""))
        self.w(f'    <parent link="{j["parent"]}"/>')
        self.w(f'    <child link="{j["child"]}"/>')
        if kind != "fixed":
            self.w(f'    <axis xyz="{self.vec(j["axis"])}"/>')
        if lim:
            effort, velocity, note = self.effort_velocity(coord or j["name"], kind)
            self.w(f'    <limit lower="{num(self.e(lim[0]))}" upper="{num(self.e(lim[1]))}" '
                   f'effort="{num(effort)}" velocity="{num(velocity)}"/>' + note)
        self.w("  </joint>")
        self.w()

    def effort_velocity(self, coord, kind):
        """URDF's effort and velocity limits (read by other tools, not by compound),
        from the coordinate's hydraulics: p_max A and Q_max / A (cylinder),
        p_max V_g / 2 pi and 2 pi Q_max / V_g (motor)."""
        h = self.hyd.get(coord)
        if not h or "pressure_limit" not in h or "flow_limit" not in h:
            return 0.0, 0.0, "  <!-- effort, velocity: not stated -->"
        p, q = self.e(h["pressure_limit"]), self.e(h["flow_limit"])
        if "displacement" in h:
            per_rad = self.e(h["displacement"]) / (2 * math.pi)
            return p * per_rad, q / per_rad, "  <!-- effort p_max V_g / 2 pi, velocity 2 pi Q_max / V_g -->"
        area = math.pi * self.e(h["bore"]) ** 2 / 4
        return p * area, q / area, "  <!-- effort p_max A_cap, velocity Q_max / A_cap -->"

    @staticmethod
    def ref(tag, r):
        return f'<compound:{tag} link="{r["body"]}" point="{r["point"]}"/>'

    def extensions(self):
        s = self.spec
        for a in s.get("actuators", []):
            if a.get("type", "linear") != "linear":
                fail(f"actuator {a['name']}: only linear actuators")
            lim = a.get("limits")
            lu = f' lower="{raw(lim[0])}" upper="{raw(lim[1])}"' if lim else ""
            ini = f' initial="{raw(a["initial"])}"' if "initial" in a else ""
            self.w(f'  <compound:actuator name="{a["name"]}" type="linear" '
                   f'coordinate="{a["coordinate"]}"{lu}{ini}>')
            self.w(f'    {self.ref("from", a["from"])}')
            self.w(f'    {self.ref("to", a["to"])}')
            self.w("  </compound:actuator>")
        self.w()
        for c in s.get("constraints", []):
            if c["type"] != "distance":
                fail(f"constraint {c.get('name')}: only distance constraints")
            text = self.c.before(lambda l, n=c.get("name"): f"name: {n}," in l)
            if text:
                self.out += xml_comment(text, "  ")
            self.w(f'  <compound:distance name="{c["name"]}" length="{raw(c["length"])}">')
            self.w(f'    {self.ref("a", c["a"])}')
            self.w(f'    {self.ref("b", c["b"])}')
            self.w("  </compound:distance>")
        self.w()
        if "coordinates" in s:
            self.w(f'  <compound:coordinates order="{" ".join(s["coordinates"])}"/>')
        if "inputs" in s:
            self.w(f'  <compound:inputs coordinates="{" ".join(s["inputs"])}"/>')
        self.w()
        for o in s.get("outputs", []):
            name = f' name="{o["name"]}"' if "name" in o else ""
            if "point" in o:
                p = o["point"]
                self.w(f'  <compound:output{name} link="{p["body"]}" point="{p["point"]}" '
                       f'component="{o["component"]}"/>')
            elif "coordinate" in o:
                self.w(f'  <compound:output{name} coordinate="{o["coordinate"]}"/>')
            else:
                fail("only point and coordinate outputs are supported")
        self.w()
        if s.get("hydraulics"):
            text = self.c.before(lambda l: l.startswith("hydraulics:"))
            if text:
                self.out += xml_comment(text, "  ")
            for h in s["hydraulics"]:
                attrs = " ".join(f'{k}="{raw(v)}"' for k, v in h.items())
                self.w(f"  <compound:hydraulic {attrs}/>")
            self.w()
        for p in s.get("proximity", []):
            attrs = " ".join(f'{k}="{raw(v)}"' for k, v in p.items())
            self.w(f"  <compound:proximity {attrs}/>")
        if s.get("initial"):
            self.w("  <!-- q0 -->")
            for k, v in s["initial"].items():
                self.w(f'  <compound:initial coordinate="{k}" value="{raw(v)}"/>')


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    text = open(path, encoding="utf-8").read()
    sys.stdout.write(Writer(yaml.safe_load(text), Comments(text), path).write())


if __name__ == "__main__":
    main()
