// compound view: draws one or two runs embedded as JSON in #view-data.
// Written for compound (no third-party code). A small painter's-algorithm
// renderer on a 2D canvas: planar machines in an x-y view (pan, zoom), spatial
// machines in 3D (orbit, pan, zoom). See docs/viewer.md.
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("view-data").textContent);
  const $ = (id) => document.getElementById(id);
  const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
  const RUN_COLOR = ["#1f77b4", "#d62728"];
  const PATH_COLOR = ["#e1007a", "#008c78", "#783cc8"];

  function f32(b64) {
    const s = atob(b64);
    const u = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
    return new Float32Array(u.buffer);
  }
  function fmt(v) {
    if (!isFinite(v)) return String(v);
    const a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(3);
    return String(Number(v.toPrecision(5)));
  }

  // ---- geometry in the body frame: lists of faces (arrays of points) ----
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => { const n = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / n, a[1] / n, a[2] / n]; };
  function xf(pose, v) {
    const r = pose.r, p = pose.p;
    return [r[0] * v[0] + r[1] * v[1] + r[2] * v[2] + p[0],
      r[3] * v[0] + r[4] * v[1] + r[5] * v[2] + p[1],
      r[6] * v[0] + r[7] * v[1] + r[8] * v[2] + p[2]];
  }
  function boxFaces(h, pose) {
    const c = [];
    for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1])
      c.push(xf(pose, [sx * h[0], sy * h[1], sz * h[2]]));
    return [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
      .map((f) => f.map((i) => c[i]));
  }
  function tubeFaces(a, b, r, n) {
    const ax = norm(sub(b, a));
    const t = Math.abs(ax[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
    const e1 = norm(cross(ax, t)), e2 = cross(ax, e1);
    const ring = (c) => Array.from({ length: n }, (_, k) => {
      const th = 2 * Math.PI * k / n;
      return add(c, add(mul(e1, r * Math.cos(th)), mul(e2, r * Math.sin(th))));
    });
    const ra = ring(a), rb = ring(b), faces = [ra.slice().reverse(), rb];
    for (let k = 0; k < n; k++) faces.push([ra[k], ra[(k + 1) % n], rb[(k + 1) % n], rb[k]]);
    return faces;
  }
  function ballFaces(c, r, nl, nm) {
    const p = (i, j) => {
      const th = Math.PI * i / nm - Math.PI / 2, ph = 2 * Math.PI * j / nl;
      return add(c, [r * Math.cos(th) * Math.cos(ph), r * Math.cos(th) * Math.sin(ph), r * Math.sin(th)]);
    };
    const faces = [];
    for (let i = 0; i < nm; i++) for (let j = 0; j < nl; j++)
      faces.push([p(i, j), p(i, j + 1), p(i + 1, j + 1), p(i + 1, j)]);
    return faces;
  }
  function shapeFaces(s) {
    switch (s.kind) {
      case "box": return boxFaces(s.half, s.pose);
      case "ball": return ballFaces(s.pose.p, s.radius, 10, 6);
      case "cylinder":
        return tubeFaces(xf(s.pose, [0, 0, -s.length / 2]), xf(s.pose, [0, 0, s.length / 2]), s.radius, 16);
      case "capsule":
        return tubeFaces(s.a, s.b, s.radius, 12)
          .concat(ballFaces(s.a, s.radius, 8, 4), ballFaces(s.b, s.radius, 8, 4));
      default: return [];
    }
  }

  // ---- runs ----
  const runs = D.runs.map((r, ri) => {
    const sc = r.scene, nb = sc.bodies.length;
    const run = { data: r, index: ri, t: f32(r.t), poses: f32(sc.poses), nb, cols: {}, units: {} };
    for (const c of r.columns) { run.cols[c.name] = f32(c.values); run.units[c.name] = c.unit; }
    run.units.t = "s";
    run.faces = sc.bodies.map((b) => b.shapes.flatMap(shapeFaces));
    run.paths = sc.paths.map((p) => ({ name: p.name, actual: f32(p.actual), desired: p.desired ? f32(p.desired) : null }));
    // Barrel and rod lengths of each cylinder from its shortest and longest length.
    run.cyl = sc.actuators.map((a) => {
      let lo = Infinity, hi = 0;
      for (let k = 0; k < r.frames; k += Math.max(1, Math.floor(r.frames / 200))) {
        const l = Math.hypot(...sub(pointAt(run, a.b, k), pointAt(run, a.a, k)));
        lo = Math.min(lo, l); hi = Math.max(hi, l);
      }
      const len = Math.min(0.97 * lo, Math.max(0.55 * hi, 0.5 * lo));
      return { barrel: len, rod: len };
    });
    return run;
  });
  function bodyPose(run, k, b) {
    const o = 7 * (k * run.nb + b), P = run.poses;
    const w = P[o], x = P[o + 1], y = P[o + 2], z = P[o + 3];
    return {
      r: [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
        2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
        2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
      p: [P[o + 4], P[o + 5], P[o + 6]],
    };
  }
  function pointAt(run, pi, k) {
    const pt = run.data.scene.points[pi];
    return xf(bodyPose(run, k, pt.body), pt.local);
  }
  function frameAt(run, t) {
    const T = run.t;
    let lo = 0, hi = T.length - 1;
    if (t <= T[0]) return 0;
    if (t >= T[hi]) return hi;
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (T[m] <= t) lo = m; else hi = m; }
    return lo;
  }

  // ---- bounds and camera ----
  const planar = runs.every((r) => r.data.scene.planar);
  const up = runs[0].data.scene.up;
  let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  const grow = (p) => { for (let i = 0; i < 3; i++) { if (isFinite(p[i])) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); } } };
  for (const run of runs) {
    const step = Math.max(1, Math.floor(run.data.frames / 50));
    for (let k = 0; k < run.data.frames; k += step) {
      for (let b = 1; b < run.nb; b++) {
        const pose = bodyPose(run, k, b);
        grow(pose.p);
        if (k === 0) for (const f of run.faces[b]) for (const v of f) grow(xf(pose, v));
      }
      for (let p = 0; p < run.data.scene.points.length; p++) grow(pointAt(run, p, k));
    }
  }
  if (!isFinite(lo[0])) { lo = [-1, -1, -1]; hi = [1, 1, 1]; }
  const center = mul(add(lo, hi), 0.5);
  const radius = Math.max(0.5 * Math.hypot(...sub(hi, lo)), 1e-3);
  const e1 = norm(cross(up, Math.abs(up[0]) < 0.9 ? [1, 0, 0] : [0, 0, 1]));
  const e2 = cross(up, e1);
  const cam = {};
  function resetCamera() {
    cam.target = center.slice(); cam.yaw = -0.9; cam.pitch = 0.35; cam.dist = 3.2 * radius;
    cam.scale = 1; // planar: pixels per metre factor relative to fit
  }
  resetCamera();
  const canvas = $("scene"), ctx = canvas.getContext("2d");
  let W = 800, H = 560, fitScale = 1, focal = 1;
  let eye, right, upv, fwd;
  function setupView() {
    const n = runs.length > 1 && !$("overlay").checked ? 2 : 1;
    fitScale = Math.min(W / (2.3 * radius * (planar ? n : 1)), H / (2.3 * radius));
    focal = H / (2 * Math.tan(0.45));
    if (!planar) {
      const cp = Math.cos(cam.pitch);
      const dir = add(add(mul(e1, cp * Math.cos(cam.yaw)), mul(e2, cp * Math.sin(cam.yaw))), mul(up, Math.sin(cam.pitch)));
      eye = add(cam.target, mul(dir, cam.dist));
      fwd = mul(dir, -1);
      right = norm(cross(fwd, up));
      upv = cross(right, fwd);
    }
  }
  // World point -> [screen x, screen y, depth, pixels per metre].
  function project(p) {
    if (planar) {
      const s = fitScale * cam.scale;
      return [W / 2 + s * (p[0] - cam.target[0]), H / 2 - s * (p[1] - cam.target[1]), -p[2], s];
    }
    const d = sub(p, eye), z = dot(d, fwd);
    if (z < 0.02 * cam.dist) return null;
    return [W / 2 + focal * dot(d, right) / z, H / 2 - focal * dot(d, upv) / z, z, focal / z];
  }
  function runOffset(run) {
    if (run.index === 0 || $("overlay").checked) return [0, 0, 0];
    return planar ? [2.3 * radius, 0, 0] : mul(e1, 2.3 * radius);
  }

  // ---- state ----
  const tmin = Math.min(...runs.map((r) => r.t[0]));
  const tmax = Math.max(...runs.map((r) => r.t[r.t.length - 1]));
  const nSteps = Math.max(...runs.map((r) => r.data.frames)) - 1;
  const state = { t: tmin, playing: false, speed: 1, dirty: true, rendered: 0, stamps: [] };

  // Coordinates near a structural limit: within 5 % of the range of a limit.
  function limitHits(run, k) {
    const hits = [];
    for (const c of run.data.scene.coords) {
      if (!c.limits || !run.cols[c.name]) continue;
      const [l, h] = c.limits, q = run.cols[c.name][k], band = 0.05 * (h - l);
      if (q < l + band || q > h - band) hits.push({ c, q, side: q < l + band ? "lower" : "upper", lim: q < l + band ? l : h });
    }
    return hits;
  }

  // ---- scene drawing ----
  const LIGHT = norm([0.4, 0.8, 0.45]);
  function shade(rgb, f, alpha) {
    const c = rgb.map((v) => Math.round(Math.min(255, v * f)));
    return `rgba(${c[0]},${c[1]},${c[2]},${alpha})`;
  }
  function drawScene() {
    setupView();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "#fbfbfb"; ctx.fillRect(0, 0, canvas.width, canvas.height);
    const dpr = canvas.width / W;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    drawGround();
    const items = [], labels = [], limitText = [];
    for (const run of runs) {
      const k = frameAt(run, state.t), off = runOffset(run), sc = run.data.scene;
      const alpha = run.index === 0 ? 1 : 0.6;
      const hits = limitHits(run, k);
      const hotBodies = new Set(hits.filter((h) => h.c.body != null).map((h) => h.c.body));
      const hotAct = new Set(hits.filter((h) => h.c.actuator != null).map((h) => h.c.actuator));
      for (const h of hits) limitText.push(`${runs.length > 1 ? run.data.label + ": " : ""}${h.c.name} = ${fmt(h.q)} ${h.c.unit} near its ${h.side} limit ${fmt(h.lim)} ${h.c.unit}`);
      for (let b = 0; b < run.nb; b++) {
        const pose = bodyPose(run, k, b), body = sc.bodies[b];
        const hot = hotBodies.has(b);
        for (const f of run.faces[b]) {
          const w = f.map((v) => add(xf(pose, v), off));
          const pr = w.map(project);
          if (pr.some((p) => !p)) continue;
          const n = norm(cross(sub(w[1], w[0]), sub(w[2], w[0])));
          const lum = 0.55 + 0.45 * Math.abs(dot(n, LIGHT));
          const depth = pr.reduce((s, p) => s + p[2], 0) / pr.length;
          items.push({ kind: "poly", pr, depth, fill: shade(body.color, lum, 0.85 * alpha), stroke: hot ? "#ff0000" : shade(body.color, 0.6, alpha), lw: hot ? 3 : 1 });
        }
        for (const [a, e] of body.skeleton) {
          const pa = project(add(xf(pose, a), off)), pe = project(add(xf(pose, e), off));
          if (!pa || !pe) continue;
          items.push({ kind: "line", pr: [pa, pe], depth: (pa[2] + pe[2]) / 2, color: hot ? "#ff0000" : shade(body.color, 1, alpha), w: 0.025 * radius, cap: "round" });
        }
        if ($("names").checked && b > 0) { const p = project(add(pose.p, off)); if (p) labels.push([p, body.name]); }
        if ($("frames").checked) for (let i = 0; i < 3; i++) {
          const ax = [0, 0, 0]; ax[i] = 0.12 * radius;
          const p0 = project(add(pose.p, off)), p1 = project(add(xf(pose, ax), off));
          if (p0 && p1) items.push({ kind: "line", pr: [p0, p1], depth: p0[2] - 1e-6, color: ["#e00", "#0a0", "#00e"][i], w: 0, px: 2 });
        }
      }
      sc.actuators.forEach((a, i) => {
        const A = add(pointAt(run, a.a, k), off), B = add(pointAt(run, a.b, k), off);
        const d = norm(sub(B, A)), cy = run.cyl[i], hot = hotAct.has(i);
        const pa = project(A), pb = project(B), pm = project(add(A, mul(d, cy.barrel))), pr = project(sub(B, mul(d, cy.rod)));
        if (!pa || !pb || !pm || !pr) return;
        const depth = (pa[2] + pb[2]) / 2 - 1e-3 * radius;
        items.push({ kind: "line", pr: [pr, pb], depth, color: hot ? "#ff0000" : `rgba(150,150,160,${alpha})`, w: 0.012 * radius, cap: "butt" });
        items.push({ kind: "line", pr: [pa, pm], depth: depth - 1e-6, color: hot ? "#ff0000" : `rgba(170,20,20,${alpha})`, w: 0.03 * radius, cap: "butt" });
        if ($("names").checked) labels.push([pm, a.name]);
      });
      for (const l of sc.links) {
        const pa = project(add(pointAt(run, l.a, k), off)), pb = project(add(pointAt(run, l.b, k), off));
        if (pa && pb) items.push({ kind: "line", pr: [pa, pb], depth: (pa[2] + pb[2]) / 2, color: `rgba(30,30,30,${alpha})`, w: 0.01 * radius, cap: "round" });
      }
      for (let p = 0; p < sc.points.length; p++) {
        const pp = project(add(pointAt(run, p, k), off));
        if (pp) items.push({ kind: "pin", pr: [pp], depth: pp[2] - 2e-3 * radius, alpha });
      }
    }
    items.sort((a, b) => b.depth - a.depth);
    for (const it of items) drawItem(it);
    for (const run of runs) drawPaths(run);
    ctx.font = "12px sans-serif"; ctx.fillStyle = "#111";
    for (const [p, s] of labels) ctx.fillText(s, p[0] + 4, p[1] - 4);
    setText("limits", limitText.length ? "at a structural limit (highlighted red): " + limitText.join("; ") : "");
    setText("time", `t = ${state.t.toFixed(3)} s`);
    state.rendered++;
  }
  // Change text only when it differs: a DOM write forces a layout of the page.
  const shown = {};
  function setText(id, text) {
    if (shown[id] !== text) { shown[id] = text; $(id).textContent = text; }
  }
  function drawItem(it) {
    if (it.kind === "poly") {
      ctx.beginPath();
      it.pr.forEach((p, i) => (i ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1])));
      ctx.closePath();
      ctx.fillStyle = it.fill; ctx.fill();
      ctx.strokeStyle = it.stroke; ctx.lineWidth = it.lw; ctx.stroke();
    } else if (it.kind === "line") {
      const [a, b] = it.pr;
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]);
      ctx.strokeStyle = it.color; ctx.lineCap = it.cap || "butt";
      ctx.lineWidth = it.px || Math.max(1.5, it.w * (a[3] + b[3]) / 2); ctx.stroke();
    } else {
      const p = it.pr[0];
      ctx.beginPath(); ctx.arc(p[0], p[1], 3, 0, 2 * Math.PI);
      ctx.fillStyle = `rgba(0,0,0,${it.alpha})`; ctx.fill();
    }
  }
  function polyline(P, n, stride, dash, color, width) {
    ctx.beginPath(); let open = false;
    for (let k = 0; k < n; k++) {
      const p = project([P[3 * k], P[3 * k + 1], P[3 * k + 2]].map((v, i) => v + stride[i]));
      if (!p || !isFinite(p[0]) || !isFinite(p[1])) { open = false; continue; }
      if (open) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]);
      open = true;
    }
    ctx.setLineDash(dash); ctx.strokeStyle = color; ctx.lineWidth = width; ctx.stroke(); ctx.setLineDash([]);
  }
  function drawPaths(run) {
    const k = frameAt(run, state.t), off = runOffset(run), n = run.data.frames;
    run.paths.forEach((p, i) => {
      const c = PATH_COLOR[i % PATH_COLOR.length];
      ctx.globalAlpha = 0.35; polyline(p.actual, n, off, [], c, 1.5); ctx.globalAlpha = 1;
      polyline(p.actual, k + 1, off, [], c, 2.5);
      // The desired path last, dashed, so it stays visible above the actual one.
      if (p.desired) polyline(p.desired, n, off, [7, 5], "#000", 1.5);
    });
  }
  function drawGround() {
    if (planar) {
      const p = project([0, 0, 0]);
      if (!p) return;
      ctx.strokeStyle = "#bbb"; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(0, p[1]); ctx.lineTo(W, p[1]); ctx.moveTo(p[0], 0); ctx.lineTo(p[0], H); ctx.stroke();
      return;
    }
    ctx.strokeStyle = "#ddd"; ctx.lineWidth = 1;
    const g = radius * 0.5, base = sub(center, mul(up, dot(sub(center, [0, 0, 0]), up)));
    for (let i = -4; i <= 4; i++) {
      for (const [u, v] of [[e1, e2], [e2, e1]]) {
        const a = project(add(base, add(mul(u, i * g), mul(v, -4 * g)))), b = project(add(base, add(mul(u, i * g), mul(v, 4 * g))));
        if (a && b) { ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); }
      }
    }
  }

  // ---- charts ----
  const charts = [];
  function buildCharts() {
    const byTitle = new Map();
    for (const run of runs) for (const c of run.data.charts) {
      if (!byTitle.has(c.title)) byTitle.set(c.title, { title: c.title, unit: c.unit, hlines: c.hlines, series: [] });
      for (const s of c.series) byTitle.get(c.title).series.push({ run, s });
    }
    const box = $("charts");
    for (const ch of byTitle.values()) {
      const div = document.createElement("div"); div.className = "chart";
      const h = document.createElement("h3"); h.textContent = ch.title; div.appendChild(h);
      const cv = document.createElement("canvas"); cv.height = 150; div.appendChild(cv);
      const lg = document.createElement("div"); lg.className = "legend"; div.appendChild(lg);
      const names = new Map();
      ch.series.forEach(({ run, s }) => {
        const key = s.label.replace(/ desired$/, "");
        if (!names.has(key)) names.set(key, PALETTE[names.size % PALETTE.length]);
      });
      ch.color = (s) => names.get(s.label.replace(/ desired$/, ""));
      lg.innerHTML = [...names].map(([n, c]) => `<span style="color:${c}">━ ${n.replace(/[<&]/g, "")}</span>`).join(" ")
        + (runs.length > 1 ? ` <span>(${runs.map((r, i) => (i ? "faint: " : "bold: ") + r.data.label).join(", ").replace(/[<&]/g, "")})</span>` : "");
      box.appendChild(div);
      ch.canvas = cv; charts.push(ch);
      cv.addEventListener("mousemove", (e) => hover(ch, e));
      cv.addEventListener("mouseleave", () => { $("tip").hidden = true; });
      cv.addEventListener("click", (e) => { setTime(chartTime(ch, e)); });
    }
  }
  function chartTime(ch, e) {
    const r = ch.canvas.getBoundingClientRect();
    return ch.x0 + (e.clientX - r.left - ch.pl) / ch.pw * (ch.x1 - ch.x0);
  }
  function layoutChart(ch) {
    const cv = ch.canvas, dpr = window.devicePixelRatio || 1;
    const w = cv.parentElement.clientWidth || 400;
    cv.style.width = w + "px"; cv.style.height = "150px";
    cv.width = Math.round(w * dpr); cv.height = Math.round(150 * dpr);
    ch.w = w; ch.h = 150; ch.pl = 62; ch.pr = 8; ch.pt = 6; ch.pb = 22;
    ch.pw = w - ch.pl - ch.pr; ch.ph = ch.h - ch.pt - ch.pb;
    let ylo = Infinity, yhi = -Infinity;
    for (const { run, s } of ch.series) {
      const v = run.cols[s.col]; if (!v) continue;
      for (let i = 0; i < v.length; i++) if (isFinite(v[i])) { ylo = Math.min(ylo, v[i]); yhi = Math.max(yhi, v[i]); }
    }
    for (const hl of ch.hlines) { ylo = Math.min(ylo, hl); yhi = Math.max(yhi, hl); }
    if (!isFinite(ylo)) { ylo = -1; yhi = 1; }
    if (yhi - ylo < 1e-12 * Math.max(1, Math.abs(yhi))) { ylo -= 0.5 * Math.abs(ylo) || 1; yhi += 0.5 * Math.abs(yhi) || 1; }
    const pad = 0.06 * (yhi - ylo);
    ch.y0 = ylo - pad; ch.y1 = yhi + pad; ch.x0 = tmin; ch.x1 = tmax > tmin ? tmax : tmin + 1;
    // Static layer: axes and curves, drawn once per resize.
    const off = document.createElement("canvas"); off.width = cv.width; off.height = cv.height;
    const g = off.getContext("2d"); g.setTransform(dpr, 0, 0, dpr, 0, 0);
    const X = (t) => ch.pl + (t - ch.x0) / (ch.x1 - ch.x0) * ch.pw;
    const Y = (v) => ch.pt + (ch.y1 - v) / (ch.y1 - ch.y0) * ch.ph;
    ch.X = X; ch.Y = Y;
    g.fillStyle = "#fff"; g.fillRect(0, 0, ch.w, ch.h);
    g.strokeStyle = "#e5e5e5"; g.fillStyle = "#444"; g.font = "11px sans-serif"; g.lineWidth = 1;
    for (let i = 0; i <= 4; i++) {
      const v = ch.y0 + (ch.y1 - ch.y0) * i / 4, y = Y(v);
      g.beginPath(); g.moveTo(ch.pl, y); g.lineTo(ch.pl + ch.pw, y); g.stroke();
      g.fillText(fmt(Number(v.toPrecision(3))), 4, y + 4);
    }
    for (let i = 0; i <= 5; i++) {
      const t = ch.x0 + (ch.x1 - ch.x0) * i / 5;
      g.fillText(fmt(Number(t.toPrecision(3))) + (i === 5 ? " s" : ""), X(t) - (i === 5 ? 24 : 8), ch.h - 6);
    }
    g.setLineDash([4, 3]); g.strokeStyle = "#888";
    for (const hl of ch.hlines) { g.beginPath(); g.moveTo(ch.pl, Y(hl)); g.lineTo(ch.pl + ch.pw, Y(hl)); g.stroke(); }
    for (const { run, s } of ch.series) {
      const v = run.cols[s.col]; if (!v) continue;
      g.setLineDash(s.dashed ? [6, 4] : []);
      g.strokeStyle = s.dashed ? "#000" : ch.color(s);
      g.globalAlpha = run.index === 0 ? 1 : 0.45; g.lineWidth = run.index === 0 ? 1.6 : 3;
      g.beginPath(); let open = false;
      const step = Math.max(1, Math.floor(v.length / (2 * ch.pw)));
      for (let i = 0; i < v.length; i += step) {
        if (!isFinite(v[i])) { open = false; continue; }
        const x = X(run.t[i]), y = Y(v[i]);
        if (open) g.lineTo(x, y); else g.moveTo(x, y);
        open = true;
      }
      g.stroke(); g.globalAlpha = 1;
    }
    g.setLineDash([]);
    g.strokeStyle = "#999"; g.strokeRect(ch.pl, ch.pt, ch.pw, ch.ph);
    ch.layer = off;
  }
  function drawCharts() {
    for (const ch of charts) {
      const g = ch.canvas.getContext("2d"), dpr = ch.canvas.width / ch.w;
      g.setTransform(1, 0, 0, 1, 0, 0); g.drawImage(ch.layer, 0, 0);
      g.setTransform(dpr, 0, 0, dpr, 0, 0);
      const x = ch.X(state.t);
      g.strokeStyle = "#e1007a"; g.lineWidth = 1.5;
      g.beginPath(); g.moveTo(x, ch.pt); g.lineTo(x, ch.pt + ch.ph); g.stroke();
    }
  }
  function hover(ch, e) {
    const t = chartTime(ch, e), tip = $("tip");
    const lines = [`t = ${fmt(t)} s`];
    for (const { run, s } of ch.series) {
      const v = run.cols[s.col]; if (!v) continue;
      const k = frameAt(run, t), u = run.units[s.col] || "";
      lines.push(`${runs.length > 1 ? run.data.label + " " : ""}${s.label}: ${fmt(v[k])}${u ? " " + u : ""}`);
    }
    tip.textContent = lines.join("\n");
    tip.hidden = false;
    tip.style.left = e.pageX + 14 + "px"; tip.style.top = e.pageY + 10 + "px";
  }

  // ---- tables ----
  function fillTable(id, key) {
    const tab = $(id), rows = new Map();
    runs.forEach((r, i) => { for (const [n, v] of r.data[key]) { if (!rows.has(n)) rows.set(n, []); rows.get(n)[i] = v; } });
    const head = document.createElement("tr");
    for (const h of [key === "metrics" ? "metric" : "", ...runs.map((r) => r.data.label)]) {
      const th = document.createElement("th"); th.textContent = h; head.appendChild(th);
    }
    tab.appendChild(head);
    if (!rows.size) { const tr = document.createElement("tr"); const td = document.createElement("td"); td.textContent = "none (no " + key + ".json)"; tr.appendChild(td); tab.appendChild(tr); }
    for (const [n, vs] of rows) {
      const tr = document.createElement("tr");
      for (const c of [n, ...runs.map((_, i) => vs[i] ?? "-")]) { const td = document.createElement("td"); td.textContent = c; tr.appendChild(td); }
      tab.appendChild(tr);
    }
  }

  // ---- controls ----
  function setTime(t) {
    state.t = Math.min(tmax, Math.max(tmin, t));
    const v = String(Math.round((state.t - tmin) / ((tmax - tmin) || 1) * nSteps));
    if ($("slider").value !== v) $("slider").value = v;
    state.dirty = true;
  }
  function step(dir) {
    const run = runs[0], k = frameAt(run, state.t + 1e-9 * (tmax - tmin));
    const kk = Math.min(run.t.length - 1, Math.max(0, k + dir));
    setTime(run.t[kk]);
  }
  function setPlaying(p) {
    state.playing = p;
    if (p && state.t >= tmax) setTime(tmin);
    $("play").textContent = p ? "pause" : "play";
    state.last = null;
  }
  $("slider").max = String(nSteps);
  $("slider").addEventListener("input", (e) => { setTime(tmin + (tmax - tmin) * Number(e.target.value) / (nSteps || 1)); });
  $("play").addEventListener("click", () => setPlaying(!state.playing));
  $("prev").addEventListener("click", () => { setPlaying(false); step(-1); });
  $("next").addEventListener("click", () => { setPlaying(false); step(1); });
  $("speed").addEventListener("change", (e) => { state.speed = Number(e.target.value); });
  for (const id of ["names", "frames", "overlay"]) $(id).addEventListener("change", () => { state.dirty = true; });
  $("reset").addEventListener("click", () => { resetCamera(); state.dirty = true; });
  if (runs.length < 2) $("overlay-box").hidden = true;
  document.addEventListener("keydown", (e) => {
    if (e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); setPlaying(!state.playing); }
    if (e.key === "ArrowRight") { setPlaying(false); step(1); }
    if (e.key === "ArrowLeft") { setPlaying(false); step(-1); }
  });
  let drag = null;
  canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button !== 0 || planar }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const s = planar ? fitScale * cam.scale : focal / cam.dist;
      if (planar) { cam.target[0] -= dx / s; cam.target[1] += dy / s; }
      else cam.target = add(cam.target, add(mul(right, -dx / s), mul(upv, dy / s)));
    } else {
      cam.yaw -= 0.008 * dx;
      cam.pitch = Math.max(-1.5, Math.min(1.5, cam.pitch + 0.008 * dy));
    }
    state.dirty = true;
  });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    const f = Math.exp(-0.0015 * e.deltaY);
    if (planar) cam.scale *= f; else cam.dist /= f;
    state.dirty = true;
  }, { passive: false });
  $("hint").textContent = (planar ? "planar machine (x–y view): drag to pan, wheel to zoom" : "spatial machine: drag to orbit, shift-drag to pan, wheel to zoom")
    + "; space plays, ← → step frames; click a chart to jump there.";
  $("legend").textContent = runs.map((r, i) => `${runs.length > 1 ? (i ? "B (faint): " : "A: ") : ""}${r.data.label} (model ${r.data.model}, ${r.data.frames} frames)`).join("   ");

  function resize() {
    const box = canvas.parentElement, dpr = window.devicePixelRatio || 1;
    W = Math.max(320, box.clientWidth); H = Math.max(300, Math.round(Math.min(0.7 * W, window.innerHeight - 140)));
    canvas.style.width = W + "px"; canvas.style.height = H + "px";
    canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
    for (const ch of charts) layoutChart(ch);
    state.dirty = true;
  }
  function loop(now) {
    state.stamps.push(now); if (state.stamps.length > 120) state.stamps.shift();
    if (state.playing) {
      if (state.last != null) {
        const t = state.t + state.speed * (now - state.last) / 1000;
        if (t >= tmax) { setTime(tmax); setPlaying(false); } else setTime(t);
      }
      state.last = now;
    }
    if (state.dirty) { state.dirty = false; drawScene(); drawCharts(); }
    requestAnimationFrame(loop);
  }
  buildCharts();
  fillTable("metrics", "metrics");
  fillTable("summary", "summary");
  window.addEventListener("resize", resize);
  resize();
  drawScene(); drawCharts();
  requestAnimationFrame(loop);

  // Hooks for the browser test (.ci/browser.sh) and for scripting the page.
  window.__view = {
    ready: true,
    runs: runs.length,
    planar,
    tmin, tmax,
    time: () => state.t,
    setTime: (t) => { setTime(t); drawScene(); drawCharts(); },
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    playing: () => state.playing,
    setSpeed: (s) => { state.speed = s; },
    rendered: () => state.rendered,
    fps: () => { const s = state.stamps; return s.length > 1 ? 1000 * (s.length - 1) / (s[s.length - 1] - s[0]) : 0; },
    charts: () => charts.length,
    inkedPixels: () => {
      const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 251) + Math.abs(d[i + 1] - 251) + Math.abs(d[i + 2] - 251) > 30) n++;
      return n;
    },
  };
})();
