// web/supports.js — bearing supports (issue 6: flexible brackets, papers A and C): the
// support's k, c, m beside its bearing in the components list, and the support tables of the
// static, unbalance-response and modal results (api/result.c: "supports"). Every cell that
// shows a number carries it unrounded in data-value, so a reader (or the browser test) can
// compare with the result JSON. DOM via ui.js (textContent only, CSP).

import { h, fmtNum } from './ui.js';
import { supportOf, fmtMass } from './unit-drawing.js';

const mat = (a) => '[[' + fmtNum(a[0][0], 4) + ', ' + fmtNum(a[0][1], 4) + '], [' + fmtNum(a[1][0], 4) + ', ' + fmtNum(a[1][1], 4) + ']]';

// "k [[..],[..]] N/m, c [[..],[..]] N·s/m, m 5 t" for a bearing's support, or '' without one.
export function supportData(b) {
  const s = supportOf(b);
  if (!s) return '';
  return 'k ' + mat(s.k) + ' N/m, c ' + mat(s.c) + ' N·s/m, m ' + (s.m > 0 ? fmtMass(s.m) : '0 (massless)');
}

// How many of the unit's bearings sit on a support.
export function supportCount(unit) {
  return (unit && Array.isArray(unit.bearings) ? unit.bearings : []).filter((b) => supportOf(b)).length;
}

// A table whose columns are {label, num, get(row) -> number | string, fmt?}; numeric cells
// keep the raw value in data-value.
function vtable(id, caption, cols, rows, rowAttrs) {
  const t = h('table', { class: 'grid support-table', id });
  if (caption) t.appendChild(h('caption', { text: caption }));
  t.appendChild(h('thead', null, h('tr', null, cols.map((c) => h('th', { class: c.num ? 'num' : null, text: c.label })))));
  const tb = h('tbody');
  for (const r of rows) {
    tb.appendChild(h('tr', rowAttrs ? rowAttrs(r) : null, cols.map((c) => {
      const v = c.get(r);
      if (typeof v === 'number') {
        return h('td', { class: 'num', 'data-value': String(v), 'data-col': c.key, text: c.fmt ? c.fmt(v, r) : fmtNum(v, 5) });
      }
      return h('td', { class: c.num ? 'num' : null, 'data-col': c.key, text: v === undefined || v === null ? '—' : String(v) });
    })));
  }
  t.appendChild(tb);
  return t;
}

const rowOf = (s) => ({ 'data-support': s.bearing || '' });

// static: each support's displacement and the force it puts on ground, K_s u_s.
export function staticSupportTable(r) {
  const ss = Array.isArray(r && r.supports) ? r.supports : [];
  if (!ss.length) return null;
  return vtable('static-supports', 'Bearing supports: displacement (m) and force on ground K_s u_s (N)', [
    { key: 'bearing', label: 'Support of', get: (s) => s.bearing },
    { key: 'z', label: 'z (m)', num: true, get: (s) => s.z, fmt: (v) => fmtNum(v, 4) },
    { key: 'x', label: 'x', num: true, get: (s) => s.x },
    { key: 'y', label: 'y', num: true, get: (s) => s.y },
    { key: 'fx', label: 'Fx', num: true, get: (s) => s.fx },
    { key: 'fy', label: 'Fy', num: true, get: (s) => s.fy },
    { key: 'magnitude', label: '|F|', num: true, get: (s) => s.magnitude },
    { key: 'direction_deg', label: 'direction (°)', num: true, get: (s) => s.direction_deg, fmt: (v) => fmtNum(v, 4) },
  ], ss, rowOf);
}

// index and value of the largest |v| of a per-speed series
function peak(arr) {
  let best = -Infinity, at = -1;
  (Array.isArray(arr) ? arr : []).forEach((v, i) => { if (typeof v === 'number' && Math.abs(v) > best) { best = Math.abs(v); at = i; } });
  return at < 0 ? null : { i: at, v: arr[at] };
}

// unbalance_response: peaks over the sweep (orbit major semi-axis, ground force) and, for one
// chosen speed, the harmonics of each support (amplitude, phase) and its ground force.
export function unbalanceSupportTables(r) {
  const ss = Array.isArray(r && r.supports) ? r.supports : [];
  const sp = Array.isArray(r && r.speed_rpm) ? r.speed_rpm : [];
  if (!ss.length || !sp.length) return null;
  const wrap = h('div', { class: 'result-set', id: 'unbalance-supports' });
  const pk = (key, sub) => (s) => { const p = peak(sub ? s[key] && s[key][sub] : s[key]); return p ? p.v : null; };
  const pkAt = (key, sub) => (v, s) => { const p = peak(sub ? s[key] && s[key][sub] : s[key]); return fmtNum(v, 4) + ' @ ' + fmtNum(sp[p.i], 5) + ' rpm'; };
  wrap.appendChild(vtable('unbalance-supports-peaks', 'Bearing supports: peaks over ' + fmtNum(sp[0]) + '–' + fmtNum(sp[sp.length - 1]) + ' rpm (m, N)', [
    { key: 'bearing', label: 'Support of', get: (s) => s.bearing },
    { key: 'z', label: 'z (m)', num: true, get: (s) => s.z, fmt: (v) => fmtNum(v, 4) },
    { key: 'x', label: 'peak |x|', num: true, get: pk('x', 'amplitude'), fmt: pkAt('x', 'amplitude') },
    { key: 'y', label: 'peak |y|', num: true, get: pk('y', 'amplitude'), fmt: pkAt('y', 'amplitude') },
    { key: 'major', label: 'peak orbit major', num: true, get: pk('major'), fmt: pkAt('major') },
    { key: 'max', label: 'peak ground force', num: true, get: pk('max'), fmt: pkAt('max') },
  ], ss, rowOf));
  // one speed: that of the first support's peak ground force by default
  const p0 = peak(ss[0].max);
  const sel = h('select', { id: 'support-speed', 'aria-label': 'Speed for the support table' },
    sp.map((v, i) => h('option', { value: String(i), text: fmtNum(v, 5) + ' rpm' })));
  sel.value = String(p0 ? p0.i : 0);
  const slot = h('div', { class: 'support-at' });
  const at = (key, sub) => (s) => { const a = sub ? s[key] && s[key][sub] : s[key]; return Array.isArray(a) ? a[Number(sel.value)] : null; };
  const render = () => {
    while (slot.firstChild) slot.removeChild(slot.firstChild);
    slot.appendChild(vtable('unbalance-supports-at', 'Bearing supports at ' + fmtNum(sp[Number(sel.value)], 5) + ' rpm: displacement (m) and force on ground K_s u_s + C_s u̇_s (N), x(t) = A cos(Ωt + φ)', [
      { key: 'bearing', label: 'Support of', get: (s) => s.bearing },
      { key: 'x', label: '|x|', num: true, get: at('x', 'amplitude') },
      { key: 'x_phase', label: 'φx (°)', num: true, get: at('x', 'phase_deg'), fmt: (v) => fmtNum(v, 4) },
      { key: 'y', label: '|y|', num: true, get: at('y', 'amplitude') },
      { key: 'y_phase', label: 'φy (°)', num: true, get: at('y', 'phase_deg'), fmt: (v) => fmtNum(v, 4) },
      { key: 'major', label: 'orbit major', num: true, get: at('major') },
      { key: 'fx', label: '|Fx|', num: true, get: at('fx', 'amplitude') },
      { key: 'fy', label: '|Fy|', num: true, get: at('fy', 'amplitude') },
      { key: 'max', label: 'peak force', num: true, get: at('max') },
    ], ss, rowOf));
  };
  sel.addEventListener('change', render);
  render();
  wrap.append(h('label', { class: 'inline support-speed' }, h('span', { text: 'Support table at ' }), sel), slot);
  return wrap;
}

// modal: the support motion of one mode (the shape's supports, scaled with the shape).
export function modeSupportTable(r, modeIndex) {
  const modes = Array.isArray(r && r.modes) ? r.modes : [];
  const m = modes.find((x) => String(x.index) === String(modeIndex)) || modes[0];
  const ss = m && Array.isArray(m.supports) ? m.supports : [];
  if (!ss.length) return null;
  const abs = (c) => (c ? Math.hypot(c.re || 0, c.im || 0) : null);
  const ph = (c) => (c ? Math.atan2(c.im || 0, c.re || 0) * 180 / Math.PI : null);
  return vtable('mode-supports', 'Support motion in mode ' + m.index + (m.freq_hz !== undefined ? ' (' + fmtNum(m.freq_hz, 4) + ' Hz)' : '') +
    ' — scaled with the shape (largest shaft translation 1)', [
    { key: 'bearing', label: 'Support of', get: (s) => s.bearing },
    { key: 'z', label: 'z (m)', num: true, get: (s) => s.z, fmt: (v) => fmtNum(v, 4) },
    { key: 'x', label: '|x|', num: true, get: (s) => abs(s.x), fmt: (v) => fmtNum(v, 4) },
    { key: 'x_phase', label: 'φx (°)', num: true, get: (s) => ph(s.x), fmt: (v) => fmtNum(v, 4) },
    { key: 'y', label: '|y|', num: true, get: (s) => abs(s.y), fmt: (v) => fmtNum(v, 4) },
    { key: 'y_phase', label: 'φy (°)', num: true, get: (s) => ph(s.y), fmt: (v) => fmtNum(v, 4) },
  ], ss, rowOf);
}
