// web/unit-drawing.js — schematic SVG of a vertical unit from its JSON (docs/API.md "Unit
// definition"), built with DOM methods only (CSP: no innerHTML, no inline styles).
// z runs downwards from the top of the shaft, as in the contract. Axial positions are to
// scale; radial sizes are schematic (shaft width proportional to diameter, exaggerated), so
// that slender shafts stay visible.

const NS = 'http://www.w3.org/2000/svg';
let drawingSerial = 0;

function el(name, attrs, parent) {
  const e = document.createElementNS(NS, name);
  if (attrs) {
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  }
  if (parent) parent.appendChild(e);
  return e;
}

function text(parent, x, y, str, cls, anchor) {
  const t = el('text', { x, y, class: cls || 'lbl' }, parent);
  if (anchor) t.setAttribute('text-anchor', anchor);
  t.textContent = str;
  return t;
}

function num(v, fallback) {
  return typeof v === 'number' && Number.isFinite(v) ? v : fallback;
}

function niceStep(span) {
  if (!(span > 0)) return 1;
  const raw = span / 8;
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 2.5, 5, 10]) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

// The rim offset l with its sign and which way the rim sits (docs/MODEL.md §5, paper B's sign:
// l > 0 is the rim centre below the hub; paper D's "lifted" rim is typed negative, see
// docs/rim_offset.md).
export function fmtRimOffset(l) {
  return (l > 0 ? '+' : '') + fmtLen(l);
}
export function rimSide(l) {
  if (l === 0) return 'rim centre at the hub';
  return 'rim centre ' + fmtLen(Math.abs(l)) + (l > 0 ? ' below' : ' above') + ' the hub';
}

export function fmtLen(m) {
  const a = Math.abs(m);
  if (a === 0) return '0 m';
  if (a < 0.01) return (m * 1000).toPrecision(3).replace(/\.?0+$/, '') + ' mm';
  return m.toPrecision(4).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '') + ' m';
}

// Shaft geometry: sections stacked from z = 0 downwards.
export function shaftSections(unit) {
  const out = [];
  let z = 0;
  const secs = (unit && unit.shaft && Array.isArray(unit.shaft.sections)) ? unit.shaft.sections : [];
  for (const s of secs) {
    const len = num(s.length, 0);
    out.push({ z0: z, z1: z + len, od: num(s.outer_diameter, 0), id: num(s.inner_diameter, 0),
               material: s.material, elements: s.elements, name: s.name });
    z += len;
  }
  return out;
}

// Masses (kg): shaft from section volumes and material densities, rigid bodies summed.
export function massSummary(unit) {
  const mats = (unit && unit.materials) || {};
  let shaft = 0;
  for (const s of shaftSections(unit)) {
    const m = mats[s.material];
    const rho = m ? num(m.rho, 0) : 0;
    shaft += rho * Math.PI / 4 * (s.od * s.od - s.id * s.id) * (s.z1 - s.z0);
  }
  let bodies = 0;
  for (const b of (unit.rigid_bodies || [])) bodies += num(b.mass, 0);
  return { shaft, bodies, total: shaft + bodies };
}

// Place labels top to bottom without overlap: each wants y, gets y' >= previous + gap.
function spreadLabels(items, gap, yMin, yMax) {
  items.sort((a, b) => a.y - b.y);
  let prev = -Infinity;
  for (const it of items) {
    it.ly = Math.max(it.y, prev + gap, yMin);
    prev = it.ly;
  }
  // If the stack ran off the bottom, push it back up.
  let over = items.length ? items[items.length - 1].ly - yMax : 0;
  for (let i = items.length - 1; i >= 0 && over > 0; i--) {
    items[i].ly -= over;
    const next = i > 0 ? items[i - 1].ly + gap : -Infinity;
    over = next - items[i].ly;
  }
}

export function drawUnit(unit) {
  const id = 'u' + (++drawingSerial);
  const secs = shaftSections(unit);
  const L = secs.length ? secs[secs.length - 1].z1 : 1;
  const W = 780, top = 34, bottom = 48;
  const H = 620;
  const cx = 240;
  const sy = (H - top - bottom) / (L > 0 ? L : 1);
  const Y = (z) => top + z * sy;
  let dmax = 0;
  for (const s of secs) dmax = Math.max(dmax, s.od);
  // Widest section at true scale, but at most 24 px; the others in proportion to it.
  const wmax = Math.min(24, (dmax / 2) * sy);
  const halfW = (d) => (dmax > 0 ? Math.max(2.5, wmax * d / dmax) : 4);
  const shaftHalfAt = (z) => {
    for (const s of secs) if (z >= s.z0 - 1e-12 && z <= s.z1 + 1e-12) return halfW(s.od);
    return secs.length ? halfW(secs[secs.length - 1].od) : 4;
  };

  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, class: 'unit-drawing', role: 'img' });
  const title = el('title', null, svg);
  title.textContent = 'Schematic of ' + (unit.name || 'unit') + ' (z downwards, radial sizes not to scale)';
  const defs = el('defs', null, svg);
  const hatch = el('pattern', { id: id + '-hatch', width: 6, height: 6, patternUnits: 'userSpaceOnUse',
                                patternTransform: 'rotate(45)' }, defs);
  el('rect', { width: 6, height: 6, class: 'hatch-bg' }, hatch);
  el('line', { x1: 0, y1: 0, x2: 0, y2: 6, class: 'hatch-line' }, hatch);

  // z axis with ticks (m).
  const ax = el('g', { class: 'axis' }, svg);
  el('line', { x1: 60, y1: Y(0), x2: 60, y2: Y(L) }, ax);
  const step = niceStep(L);
  for (let z = 0; z <= L + step * 1e-6; z += step) {
    el('line', { x1: 55, y1: Y(z), x2: 60, y2: Y(z) }, ax);
    text(ax, 50, Y(z) + 4, String(+z.toFixed(6)), 'tick', 'end');
  }
  text(ax, 60, 16, 'z (m) \u2193', 'tick', 'middle');
  el('line', { x1: cx, y1: Y(0) - 14, x2: cx, y2: Y(L) + 14, class: 'centerline' }, svg);

  const labels = [];
  const want = (z, xFrom, str, cls) => labels.push({ y: Y(z), xFrom, str, cls: cls || 'lbl' });

  // Generator rim (drawn behind the shaft): spans hub_z + rim_offset ± rim_height/2.
  const gen = unit.generator;
  if (gen && typeof gen.hub_z === 'number') {
    const g = el('g', { class: 'generator' }, svg);
    const hub = gen.hub_z, off = num(gen.rim_offset, 0), h = num(gen.rim_height, 0);
    const zc = hub + off;
    const ya = Y(zc - h / 2), yb = Y(zc + h / 2);
    const rIn = 120, rW = 14, rimH = Math.max(4, yb - ya);
    for (const sgn of [-1, 1]) {
      const x0 = sgn > 0 ? cx + rIn : cx - rIn - rW;
      el('line', { x1: cx, y1: Y(hub), x2: sgn > 0 ? x0 : x0 + rW, y2: Y(zc), class: 'spider' }, g);
      el('rect', { x: x0, y: Math.min(ya, Y(zc) - 2), width: rW, height: rimH, class: 'rim' }, g);
      const xs = sgn > 0 ? x0 + rW + 4 : x0 - 4 - 8;
      el('rect', { x: xs, y: Math.min(ya, Y(zc) - 2) - 6, width: 8, height: rimH + 12, class: 'stator' }, g);
    }
    let s = 'generator rim, h ' + fmtLen(h);
    if (off !== 0) s += ', offset l = ' + fmtRimOffset(off);
    if (typeof gen.air_gap === 'number') s += ', air gap ' + fmtLen(gen.air_gap);
    want(zc, cx + rIn + rW + 16, s, 'lbl gen');
    if (off !== 0) want(zc, cx + rIn + rW + 16, rimSide(off), 'lbl gen rim-side');
  }

  // Turbine runner with its discharge ring; the gap stands for the radial clearance.
  const tur = unit.turbine;
  if (tur && typeof tur.z === 'number') {
    const g = el('g', { class: 'turbine' }, svg);
    const y = Y(tur.z), rT = 78, hw = shaftHalfAt(tur.z);
    const pts = [[cx - hw, y - 10], [cx + hw, y - 10], [cx + rT, y - 2], [cx + rT - 8, y + 10],
                 [cx - rT + 8, y + 10], [cx - rT, y - 2]];
    el('polygon', { points: pts.map((p) => p.join(',')).join(' '), class: 'runner' }, g);
    for (const sgn of [-1, 1]) {
      const x = cx + sgn * (rT + 6);
      el('line', { x1: x, y1: y - 14, x2: x, y2: y + 14, class: 'ring' }, g);
    }
    let s = 'turbine';
    if (typeof tur.radius === 'number') s += ', R ' + fmtLen(tur.radius);
    if (typeof tur.clearance === 'number') s += ', clearance ' + fmtLen(tur.clearance);
    want(tur.z, cx + rT + 10, s, 'lbl tur');
  }

  // Shaft sections to scale along z, width proportional to diameter.
  const sg = el('g', { class: 'shaft' }, svg);
  for (const s of secs) {
    const hw = halfW(s.od);
    el('rect', { x: cx - hw, y: Y(s.z0), width: 2 * hw, height: Math.max(0.5, Y(s.z1) - Y(s.z0)), class: 'section' }, sg);
    if (s.id > 0 && dmax > 0) {
      const hi = Math.max(1, wmax * s.id / dmax);
      el('rect', { x: cx - hi, y: Y(s.z0), width: 2 * hi, height: Math.max(0.5, Y(s.z1) - Y(s.z0)), class: 'bore' }, sg);
    }
  }

  // Rigid bodies: blocks centred at z, width growing with mass.
  const bodies = Array.isArray(unit.rigid_bodies) ? unit.rigid_bodies : [];
  let mmax = 0;
  for (const b of bodies) mmax = Math.max(mmax, num(b.mass, 0));
  const bg = el('g', { class: 'bodies' }, svg);
  bodies.forEach((b, i) => {
    if (typeof b.z !== 'number') return;
    const hw = shaftHalfAt(b.z) + 10 + (mmax > 0 ? 36 * Math.sqrt(num(b.mass, 0) / mmax) : 10);
    el('rect', { x: cx - hw, y: Y(b.z) - 7, width: 2 * hw, height: 14, rx: 2, class: 'body' }, bg);
    const name = b.name || 'rigid body ' + (i + 1);
    want(b.z, cx + hw + 6, name + ', ' + fmtMass(num(b.mass, 0)), 'lbl body-lbl');
  });

  // Bearings: pads against the shaft, hatched support behind them, on both sides. A bearing
  // on a flexible support (bracket) is drawn with it: pad, support mass (when m > 0), the
  // support's spring (and damper when c > 0) to the hatched ground.
  const brg = Array.isArray(unit.bearings) ? unit.bearings : [];
  const gg = el('g', { class: 'bearings' }, svg);
  brg.forEach((b, i) => {
    if (typeof b.z !== 'number') return;
    const y = Y(b.z), hw = shaftHalfAt(b.z);
    const name = b.name || 'bearing ' + (i + 1);
    const sup = supportOf(b);
    if (!sup) {
      for (const sgn of [-1, 1]) {
        const xp = sgn > 0 ? cx + hw : cx - hw - 5;
        el('rect', { x: xp, y: y - 8, width: 5, height: 16, class: 'pad' }, gg);
        const xs = sgn > 0 ? cx + hw + 5 : cx - hw - 5 - 18;
        el('rect', { x: xs, y: y - 13, width: 18, height: 26, class: 'support', fill: `url(#${id}-hatch)` }, gg);
      }
      want(b.z, cx + hw + 27, name, 'lbl brg-lbl');
      return;
    }
    const sg = el('g', { class: 'bearing-support', 'data-support': name, 'data-kxx': sup.k[0][0], 'data-kyy': sup.k[1][1],
                         'data-m': sup.m, 'data-c': sup.cxx }, gg);
    let xOut = 0;
    for (const sgn of [-1, 1]) {
      const xp = sgn > 0 ? cx + hw : cx - hw - 5;
      el('rect', { x: xp, y: y - 8, width: 5, height: 16, class: 'pad' }, sg);
      let x = sgn > 0 ? cx + hw + 5 : cx - hw - 5; // outer face of the pad
      if (sup.m > 0) {
        el('rect', { x: sgn > 0 ? x : x - 14, y: y - 12, width: 14, height: 24, class: 'support-mass' }, sg);
        x += sgn * 14;
      }
      const len = 36, x2 = x + sgn * len;
      const damped = sup.cxx > 0 || sup.cyy > 0;
      const ys = damped ? y - 5 : y;
      spring(sg, x, x2, ys);
      if (damped) dashpot(sg, x, x2, y + 6);
      // the support's end plate and ground
      el('line', { x1: x, y1: ys - 1 - (damped ? 5 : 6), x2: x, y2: (damped ? y + 11 : y + 6), class: 'support-link' }, sg);
      el('line', { x1: x2, y1: y - 15, x2: x2, y2: y + 15, class: 'support-link' }, sg);
      el('rect', { x: sgn > 0 ? x2 : x2 - 9, y: y - 15, width: 9, height: 30, class: 'support ground', fill: `url(#${id}-hatch)` }, sg);
      if (sgn > 0) xOut = x2 + 9;
    }
    want(b.z, xOut + 2, name, 'lbl brg-lbl');
    want(b.z, xOut + 2, supportText(sup), 'lbl sup-lbl');
  });

  // Labels in a column on the right, leader lines to their components.
  const lx = cx + 200;
  spreadLabels(labels, 15, 14, H - 8);
  const lg = el('g', { class: 'labels' }, svg);
  for (const it of labels) {
    el('polyline', { points: `${it.xFrom},${it.y} ${lx - 20},${it.ly} ${lx - 4},${it.ly}`, class: 'leader' }, lg);
    text(lg, lx, it.ly + 4, it.str, it.cls);
  }
  text(svg, cx, H - 6, 'shaft length ' + fmtLen(L) + ' \u2014 radial sizes schematic', 'tick', 'middle');
  return svg;
}

// A bearing's support (API: bearings[i].support = {k, c?, m?}) with defaults, or null.
export function supportOf(b) {
  const s = b && b.support;
  if (!s || typeof s !== 'object' || !Array.isArray(s.k)) return null;
  const m2 = (a) => [[num(a?.[0]?.[0], 0), num(a?.[0]?.[1], 0)], [num(a?.[1]?.[0], 0), num(a?.[1]?.[1], 0)]];
  const k = m2(s.k), c = m2(s.c);
  return { k, c, m: num(s.m, 0), cxx: c[0][0], cyy: c[1][1] };
}

function fmtSci(v) {
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e5 || a < 1e-2) return v.toExponential(3).replace(/\.?0+e/, 'e').replace('e+', 'e');
  return String(+v.toPrecision(4));
}

// "support 1e9 N/m, 5 t" (kxx, or kxx / kyy when they differ; "massless" for m = 0).
export function supportText(sup) {
  const kx = sup.k[0][0], ky = sup.k[1][1];
  const kt = kx === ky ? fmtSci(kx) : fmtSci(kx) + ' / ' + fmtSci(ky);
  return 'support ' + kt + ' N/m, ' + (sup.m > 0 ? fmtMass(sup.m) : 'massless');
}

// A zigzag spring from x1 to x2 at height y (either direction).
function spring(parent, x1, x2, y) {
  const n = 6, lead = 4, dx = (x2 - x1 - Math.sign(x2 - x1) * 2 * lead) / n, amp = 4;
  const pts = [[x1, y], [x1 + Math.sign(x2 - x1) * lead, y]];
  for (let i = 0; i < n; i++) pts.push([pts[1][0] + dx * (i + 0.5), y + (i % 2 ? amp : -amp)]);
  pts.push([x2 - Math.sign(x2 - x1) * lead, y], [x2, y]);
  el('polyline', { points: pts.map((p) => p.join(',')).join(' '), class: 'spring' }, parent);
}

// A dashpot (cup and piston) from x1 to x2 at height y.
function dashpot(parent, x1, x2, y) {
  const s = Math.sign(x2 - x1), L = Math.abs(x2 - x1);
  const c0 = x1 + s * L * 0.35, c1 = x1 + s * L * 0.8; // cup from c0 (open) to c1 (bottom)
  const g = el('g', { class: 'dashpot' }, parent);
  el('line', { x1: x1, y1: y, x2: x1 + s * L * 0.55, y2: y }, g);
  el('line', { x1: x1 + s * L * 0.55, y1: y - 3, x2: x1 + s * L * 0.55, y2: y + 3 }, g);
  el('polyline', { points: `${c0},${y - 4} ${c1},${y - 4} ${c1},${y + 4} ${c0},${y + 4}` }, g);
  el('line', { x1: c1, y1: y, x2: x2, y2: y }, g);
}

export function fmtMass(kg) {
  if (kg >= 1000) return (kg / 1000).toPrecision(4).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '') + ' t';
  return kg.toPrecision(3).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '') + ' kg';
}

// ---- component panels (issues 4-6): generator rim, turbine runner, geometry bearings ----
// Small schematic SVGs with dimension lines; lengths are labelled with their true values,
// the drawing itself exaggerates small quantities (air gap, clearance) so they stay visible.

function dim(parent, x1, y1, x2, y2, label, lx, ly, anchor) {
  const g = el('g', { class: 'dim' }, parent);
  el('line', { x1, y1, x2, y2 }, g);
  // end ticks perpendicular to the dimension line
  const dx = x2 - x1, dy = y2 - y1, L = Math.hypot(dx, dy) || 1;
  const nx = -dy / L * 4, ny = dx / L * 4;
  for (const [x, y] of [[x1, y1], [x2, y2]]) el('line', { x1: x - nx, y1: y - ny, x2: x + nx, y2: y + ny }, g);
  if (label) text(g, lx, ly, label, 'dimlbl', anchor || 'start');
  return g;
}

function arrow(parent, x1, y1, x2, y2, cls) {
  const g = el('g', { class: cls || 'force' }, parent);
  el('line', { x1, y1, x2, y2 }, g);
  const a = Math.atan2(y2 - y1, x2 - x1), s = 7;
  const p = [[x2, y2], [x2 - s * Math.cos(a - 0.4), y2 - s * Math.sin(a - 0.4)], [x2 - s * Math.cos(a + 0.4), y2 - s * Math.sin(a + 0.4)]];
  el('polygon', { points: p.map((q) => q.join(',')).join(' ') }, g);
  return g;
}

// Generator: side view of shaft, spider, rim (height h, centre l below the hub) and stator
// across the air gap dR (docs/MODEL.md §5: l > 0 means the rim centre lies below the hub).
export function drawGenerator(gen) {
  const W = 420, H = 270;
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, class: 'panel-drawing generator-drawing', role: 'img' });
  el('title', null, svg).textContent = 'Generator rim: height h, offset l from the hub, air gap \u0394R (schematic)';
  const h = num(gen.rim_height, 0), l = num(gen.rim_offset, 0), dR = num(gen.air_gap, NaN);
  const cx = 120, yHub = 120;
  // vertical scale: rim height and offset share one scale, at most 150 px for h + |l|
  const span = Math.max(h, 1e-9) + 2 * Math.abs(l);
  const s = h > 0 || l !== 0 ? 150 / Math.max(span, h) : 0;
  const rimH = Math.max(10, h * s), yC = yHub + l * s;
  const xRim = 230, rimW = 22, gap = 12;
  el('line', { x1: cx, y1: 20, x2: cx, y2: H - 20, class: 'centerline' }, svg);
  el('rect', { x: cx - 7, y: 20, width: 14, height: H - 40, class: 'section' }, svg);
  el('line', { x1: cx + 7, y1: yHub, x2: xRim, y2: yC, class: 'spider' }, svg);
  el('rect', { x: xRim, y: yC - rimH / 2, width: rimW, height: rimH, class: 'rim' }, svg);
  el('rect', { x: xRim + rimW + gap, y: yC - rimH / 2 - 8, width: 16, height: rimH + 16, class: 'stator-solid' }, svg);
  // hub level and rim centre level
  el('line', { x1: cx - 40, y1: yHub, x2: xRim + rimW + gap + 40, y2: yHub, class: 'refline' }, svg);
  text(svg, cx + 12, yHub - 6, 'hub, z = ' + fmtLen(num(gen.hub_z, 0)), 'dimlbl');
  if (l !== 0) {
    // rim centre level carried across to a dimension left of the shaft
    el('line', { x1: cx - 40, y1: yC, x2: xRim, y2: yC, class: 'refline' }, svg);
    dim(svg, cx - 30, yHub, cx - 30, yC, 'l = ' + fmtRimOffset(l), cx - 36, (yHub + yC) / 2 + 4, 'end');
  }
  // which way the rim sits, in words, so the sign cannot be misread
  text(svg, 10, 16, rimSide(l) + (l !== 0 ? ' (l > 0: below)' : ''), 'dimlbl rim-side');
  dim(svg, xRim + rimW + gap + 30, yC - rimH / 2, xRim + rimW + gap + 30, yC + rimH / 2,
      'h = ' + fmtLen(h), xRim + rimW + gap + 36, yC + 4);
  const yg = yC + rimH / 2 + 22;
  dim(svg, xRim + rimW, yg, xRim + rimW + gap, yg, '\u0394R = ' + (Number.isFinite(dR) ? fmtLen(dR) : '?'),
      xRim + rimW + gap / 2, yg + 16, 'middle');
  text(svg, xRim + rimW / 2, yC - rimH / 2 - 6, 'rim', 'tick', 'middle');
  text(svg, xRim + rimW + gap + 8, yC - rimH / 2 - 12, 'stator', 'tick', 'middle');
  text(svg, 10, H - 6, 'z \u2193 \u2014 air gap exaggerated', 'tick');
  return svg;
}

// Turbine: runner in its discharge ring (radius R, clearance delta exaggerated) and the
// constant lateral hydraulic force on the runner, drawn in the x-y plane.
export function drawTurbine(tur) {
  const W = 420, H = 230;
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, class: 'panel-drawing turbine-drawing', role: 'img' });
  el('title', null, svg).textContent = 'Turbine runner in the discharge ring, top view (schematic)';
  const cx = 165, cy = 115, r = 80, gap = 9;
  el('circle', { cx, cy, r: r + gap + 5, class: 'ring-solid' }, svg);
  el('circle', { cx, cy, r: r + gap, class: 'ring-gap' }, svg);
  el('circle', { cx, cy, r, class: 'runner' }, svg);
  el('circle', { cx, cy, r: 10, class: 'section' }, svg);
  for (let k = 0; k < 6; k++) {
    const a = k * Math.PI / 3;
    el('line', { x1: cx + 12 * Math.cos(a), y1: cy + 12 * Math.sin(a), x2: cx + (r - 4) * Math.cos(a), y2: cy + (r - 4) * Math.sin(a), class: 'blade' }, svg);
  }
  const R = num(tur.radius, NaN), d = num(tur.clearance, NaN);
  dim(svg, cx, cy, cx - r * Math.SQRT1_2, cy + r * Math.SQRT1_2, '', 0, 0);
  el('line', { x1: cx - r * Math.SQRT1_2, y1: cy + r * Math.SQRT1_2, x2: cx - r - 18, y2: cy + r + 4, class: 'leader' }, svg);
  text(svg, cx - r - 20, cy + r + 8, 'R = ' + (Number.isFinite(R) ? fmtLen(R) : '?'), 'dimlbl', 'end');
  dim(svg, cx + r, cy - 40, cx + r + gap, cy - 40, '', 0, 0);
  el('line', { x1: cx + r + gap, y1: cy - 40, x2: cx + r + 50, y2: cy - 62, class: 'leader' }, svg);
  text(svg, cx + r + 54, cy - 60, '\u03b4 = ' + (Number.isFinite(d) ? fmtLen(d) : '?'), 'dimlbl');
  const f = tur.lateral_force;
  if (f && (num(f.x, 0) !== 0 || num(f.y, 0) !== 0)) {
    const fx = num(f.x, 0), fy = num(f.y, 0), m = Math.hypot(fx, fy);
    // SVG y runs down: draw +y upwards (x to the right, y up, as in the plots)
    arrow(svg, cx, cy, cx + 70 * fx / m, cy - 70 * fy / m, 'force');
    text(svg, cx + r + 20, cy + 40, 'lateral force ' + fmtForce(m), 'dimlbl');
    text(svg, cx + r + 20, cy + 56, '(' + fmtForce(fx) + ', ' + fmtForce(fy) + ')', 'tick');
  }
  text(svg, 10, H - 6, 'top view, x \u2192, y \u2191 \u2014 clearance exaggerated', 'tick');
  return svg;
}

export function fmtForce(n) {
  const a = Math.abs(n);
  if (a >= 1e6) return (n / 1e6).toPrecision(4).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '') + ' MN';
  if (a >= 1e3) return (n / 1e3).toPrecision(4).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '') + ' kN';
  return n.toPrecision(4).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '') + ' N';
}

// Geometry bearing, top view: plain sleeve or tilting pads at their pivots (first_pivot_deg,
// equally spaced), the journal, and the static load direction.
export function drawBearing(b) {
  const g = b.geometry || {};
  const W = 240, H = 240, cx = 120, cy = 120, rj = 70, rp = 80;
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, class: 'panel-drawing bearing-drawing', role: 'img' });
  el('title', null, svg).textContent = (b.name || 'bearing') + ': ' + (g.type || '') + ' bearing, top view (schematic)';
  const P = (r, deg) => [cx + r * Math.cos(deg * Math.PI / 180), cy - r * Math.sin(deg * Math.PI / 180)];
  if (g.type === 'tilting_pad') {
    const n = Math.max(1, Math.round(num(g.pads, 1))), arc = num(g.pad_arc_deg, 360 / n * 0.7);
    const first = num(g.first_pivot_deg, 0), off = num(g.pivot_offset, 0.5);
    for (let k = 0; k < n; k++) {
      const piv = first + k * 360 / n;
      // the pivot sits at `off` of the arc from the leading edge (rotation +x -> +y)
      const a0 = piv - off * arc, a1 = a0 + arc;
      const p0 = P(rp, a0), p1 = P(rp, a1), q1 = P(rp + 10, a1), q0 = P(rp + 10, a0);
      const large = arc > 180 ? 1 : 0;
      el('path', { d: `M ${p0} A ${rp} ${rp} 0 ${large} 0 ${p1} L ${q1} A ${rp + 10} ${rp + 10} 0 ${large} 1 ${q0} Z`, class: 'pad' }, svg);
      const pv = P(rp + 13, piv);
      el('circle', { cx: pv[0], cy: pv[1], r: 2.5, class: 'pivot' }, svg);
    }
  } else {
    el('circle', { cx, cy, r: rp + 5, class: 'sleeve' }, svg);
  }
  el('circle', { cx, cy, r: rj, class: 'journal' }, svg);
  el('line', { x1: cx - rj - 20, y1: cy, x2: cx + rj + 20, y2: cy, class: 'centerline' }, svg);
  el('line', { x1: cx, y1: cy - rj - 20, x2: cx, y2: cy + rj + 20, class: 'centerline' }, svg);
  const ld = g.load || b.load;
  if (ld && num(ld.force, 0) > 0) {
    const a = num(ld.direction_deg, 0);
    const e = P(rj - 8, a);
    arrow(svg, cx, cy, e[0], e[1], 'force');
    const t = P(36, a + 25);
    text(svg, t[0], t[1], 'F', 'dimlbl', 'middle');
  }
  text(svg, W - 4, H - 6, 'x \u2192, y \u2191', 'tick', 'end');
  return svg;
}
