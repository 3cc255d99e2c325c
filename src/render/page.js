// The teaching page's glue: sliders and inputs to numbers, numbers to the drawing and the
// panel. Every number comes from the generated omega() and frames() above; this script only
// reads the controls, converts the file's angle unit to radians, projects and draws.
"use strict";
(function () {
  const C = JSON.parse(document.getElementById("dhomega-config").textContent);
  const SVG = "http://www.w3.org/2000/svg";
  const COLORS = ["#c62828", "#2e7d32", "#1565c0"];
  const NAMES = ["x", "y", "z"];
  const toRadians = C.unit === "degree" ? Math.PI / 180 : 1;
  const sub = (n) => String(n).replace(/[0-9]/g, (d) => "₀₁₂₃₄₅₆₇₈₉"[d]);

  // The query string sets the controls: ?q=0,90,0&qd=1,0,0&qdd=0,0,0&set=L1:0.5,beta:30
  const query = new URLSearchParams(window.location.search);
  const list = (key) => (query.get(key) || "").split(",").filter((s) => s !== "").map(Number);
  const given = { q: list("q"), qd: list("qd"), qdd: list("qdd") };
  // Maps, not plain objects: a symbol may be named __proto__, constructor or toString.
  const sets = new Map();
  for (const item of (query.get("set") || "").split(",")) {
    const [name, value] = item.split(":");
    if (name && value !== undefined) sets.set(name, Number(value));
  }
  for (let j = 0; j < C.joints.length; j++) {
    if (j < given.q.length && Number.isFinite(given.q[j])) {
      // A slider clamps a value past its range: widen it, so the page shows the
      // configuration the address asks for, never a nearby one.
      const slider = document.getElementById("q" + (j + 1));
      const v = given.q[j];
      if (v < Number(slider.min)) slider.min = String(v);
      if (v > Number(slider.max)) slider.max = String(v);
      slider.value = String(v);
    }
    if (j < given.qd.length && Number.isFinite(given.qd[j])) {
      document.getElementById("qd" + (j + 1)).value = String(given.qd[j]);
    }
    const qdd = document.getElementById("qdd" + (j + 1));
    if (qdd && j < given.qdd.length && Number.isFinite(given.qdd[j])) {
      qdd.value = String(given.qdd[j]);
    }
  }
  for (const s of C.symbols) {
    if (sets.has(s.name) && Number.isFinite(sets.get(s.name))) {
      document.getElementById("symbol-" + s.index).value = String(sets.get(s.name));
    }
  }

  function read() {
    const q = C.joints.map((joint, j) => {
      const v = Number(document.getElementById("q" + (j + 1)).value);
      return joint.kind === "revolute" ? v * toRadians : v;
    });
    const qd = C.joints.map((_, j) => Number(document.getElementById("qd" + (j + 1)).value));
    const symbols = new Map();
    for (const s of C.symbols) {
      const v = Number(document.getElementById("symbol-" + s.index).value);
      symbols.set(s.name, s.angle ? v * toRadians : v);
    }
    return { q, qd, symbols };
  }

  function element(name, attributes, text) {
    const e = document.createElementNS(SVG, name);
    for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, String(v));
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function draw(F) {
    const svg = document.getElementById("drawing");
    const size = C.drawing.size;
    const [right, up] = C.drawing.view;
    const project = (p) => [
      right[0] * p[0] + right[1] * p[1] + right[2] * p[2],
      up[0] * p[0] + up[1] * p[1] + up[2] * p[2],
    ];
    const origins = F.map((f) => [f[9], f[10], f[11]]);
    // A frame's name: its number, or t for the tool frame (the last, with a [tool]).
    const name = (i) => (C.drawing.tool && i === F.length - 1 ? "t" : String(i));
    const label = (i) => (name(i) === "t" ? "ₜ" : sub(i));
    const L = C.drawing.axisLength;
    const tips = [];
    F.forEach((f, i) => {
      for (const axis of C.drawing.axes) {
        const d = [f[axis], f[3 + axis], f[6 + axis]];
        tips.push({ i, axis, at: origins[i].map((o, k) => o + L * d[k]) });
      }
    });
    // Scale: fixed by the reach, smaller only when the drawing would leave the picture.
    let extent = C.drawing.reach;
    for (const p of origins.concat(tips.map((t) => t.at))) {
      const [u, v] = project(p);
      extent = Math.max(extent, Math.abs(u), Math.abs(v));
    }
    const s = (size / 2 - 30) / extent;
    const px = (p) => {
      const [u, v] = project(p);
      return [size / 2 + s * u, size / 2 - s * v];
    };
    while (svg.firstChild) svg.removeChild(svg.firstChild);
    svg.appendChild(element("rect", { width: size, height: size, fill: "#ffffff" }));
    for (let i = 1; i < origins.length; i++) {
      const [a, b] = [px(origins[i - 1]), px(origins[i])];
      svg.appendChild(element("line", { x1: a[0], y1: a[1], x2: b[0], y2: b[1], stroke: "#555555", "stroke-width": 5, "stroke-linecap": "round" }));
    }
    for (const t of tips) {
      const [a, b] = [px(origins[t.i]), px(t.at)];
      svg.appendChild(element("line", { id: NAMES[t.axis] + name(t.i), x1: a[0], y1: a[1], x2: b[0], y2: b[1], stroke: COLORS[t.axis], "stroke-width": 1.8 }));
      const at = px(origins[t.i].map((o, k) => o + 1.15 * (t.at[k] - o)));
      svg.appendChild(element("text", { x: at[0], y: at[1], fill: COLORS[t.axis], "font-size": 12, "text-anchor": "middle", "dominant-baseline": "central" }, NAMES[t.axis] + label(t.i)));
    }
    C.joints.forEach((joint, j) => {
      const at = px(origins[C.convention === "standard" ? j : j + 1]);
      if (joint.kind === "revolute") {
        svg.appendChild(element("circle", { cx: at[0], cy: at[1], r: 7, fill: "none", stroke: "#222222", "stroke-width": 1.5 }));
      } else {
        svg.appendChild(element("rect", { x: at[0] - 7, y: at[1] - 7, width: 14, height: 14, fill: "none", stroke: "#222222", "stroke-width": 1.5 }));
      }
    });
    origins.forEach((o, i) => {
      const [x, y] = px(o);
      svg.appendChild(element("circle", { id: "O" + name(i), cx: x, cy: y, r: 3, fill: "#000000", "data-base": o.join(",") }));
    });
  }

  function update() {
    const { q, qd, symbols } = read();
    C.joints.forEach((_, j) => {
      document.getElementById("q" + (j + 1) + "-value").textContent =
        document.getElementById("q" + (j + 1)).value;
    });
    const omegaArgs = C.omegaParams.map((name) => symbols.get(name));
    const framesArgs = C.framesParams.map((name) => symbols.get(name));
    const w = omega(q, qd, ...omegaArgs);
    w.forEach((v, i) => {
      for (let c = 0; c < 3; c++) {
        const cell = document.getElementById("w" + (i + 1) + NAMES[c]);
        cell.dataset.value = String(v[c]);
        cell.textContent = Math.abs(v[c]) < 1e-14 ? "0" : v[c].toPrecision(6);
      }
    });
    draw(frames(q, ...framesArgs));
    if (C.dynamicsParams) {
      const qdd = C.joints.map((_, j) => Number(document.getElementById("qdd" + (j + 1)).value));
      const values = C.dynamicsParams.map((name) => symbols.get(name));
      // Symbolic inertial data: the values fixed for a robot come from parameters().
      const args = C.dynamicsSetup ? [parameters(...values)] : values;
      const show = (id, x) => {
        const cell = document.getElementById(id);
        cell.dataset.value = String(x);
        cell.textContent = Math.abs(x) < 1e-14 ? "0" : x.toPrecision(6);
      };
      const tau = inverse_dynamics(q, qd, qdd, ...args);
      const G = gravity(q, ...args);
      tau.forEach((x, j) => show("tau" + (j + 1), x));
      G.forEach((x, j) => show("G" + (j + 1), x));
      if (C.dynamicsFriction) {
        friction(qd, ...args).forEach((x, j) => show("F" + (j + 1), x));
      }
      if (C.dynamicsMass) {
        mass_matrix(q, ...args).forEach((row, i) =>
          row.forEach((x, j) => show("M" + (i + 1) + "_" + (j + 1), x)));
      }
    }
  }

  for (const input of document.querySelectorAll("#controls input, #dynamics input")) {
    input.addEventListener("input", update);
  }
  update();

  // Every formula is MathML the browser lays out; the status line says how many rendered.
  const closed = Array.from(document.querySelectorAll("details:not([open])"));
  closed.forEach((d) => { d.open = true; });
  const maths = Array.from(document.querySelectorAll("math"));
  const rendered = maths.filter((m) => {
    const r = m.getBoundingClientRect();
    return r.width > 0 && r.height > 0 && m.namespaceURI === "http://www.w3.org/1998/Math/MathML";
  });
  closed.forEach((d) => { d.open = false; });
  const status = document.getElementById("status");
  status.dataset.mathTotal = String(maths.length);
  status.dataset.mathRendered = String(rendered.length);
  status.dataset.ready = "1";
})();
