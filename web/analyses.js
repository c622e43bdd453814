// web/analyses.js — the analysis types the dashboard offers: form fields, the request each
// form builds (api/request.c, request_rub.c, request_meas.c, job_bearing.c), which request
// pointer marks which input, and the key table of each result (api/result*.c, job_*.c).

import { h, fmtNum, table } from './ui.js';
import { fmtLen } from './unit-drawing.js';
import { staticSupportTable } from './supports.js';

// ctx: { unit, rated, top, geomBearings: [names], bearings: [names] }
const num = (id, key, label, value, unitText, attrs) => ({ id, key, label, value, unitText, attrs, kind: 'number' });
const sel = (id, key, label, options, value, extra) => Object.assign({ id, key, label, options, value, kind: 'select' }, extra || {});

function range(prefix, from, to, steps, maxSteps) {
  return [num(prefix + '-from', '/speed_rpm/from', 'From', from, 'rpm', { min: 0 }),
          num(prefix + '-to', '/speed_rpm/to', 'To', to, 'rpm', { min: 0 }),
          num(prefix + '-steps', '/speed_rpm/steps', 'Steps', steps, 'points', { min: 2, max: maxSteps || 1001, step: 1 })];
}
const rangeOf = (v, p) => ({ from: v(p + '-from'), to: v(p + '-to'), steps: v(p + '-steps') });

// Measurement selectors: options filled by setMeasurementOptions (class meas-select).
const measSel = (id) => sel(id, '/measurement_id', 'Measurement', () => [], '', { cls: 'meas-select' });
const REF_TEXT = 'standstill record (pre-load)';
const refSel = (id) => sel(id, '/reference_measurement_id', 'Reference', () => [], '', { cls: 'meas-select', optional: true,
  ref: true, unitText: REF_TEXT });
function withMeas(req, v, id, refId) {
  const m = v(id, 'str');
  if (m !== '') req.measurement_id = Number(m);
  if (refId) {
    const r = v(refId, 'str');
    if (r !== '') req.reference_measurement_id = Number(r);
  }
  return req;
}

// What an frf request may excite or read: the unit's named rigid bodies and bearings, the
// generator and the turbine (api/request.c api_point_node resolves these names).
function namedComponents(unit) {
  const u = unit || {};
  const out = [];
  for (const b of u.rigid_bodies || []) if (b && b.name) out.push([b.name, b.name]);
  for (const b of u.bearings || []) if (b && b.name) out.push([b.name, b.name + ' (bearing)']);
  if (u.generator) out.push(['generator', 'generator']);
  if (u.turbine) out.push(['turbine', 'turbine']);
  return out;
}
const FRF_DIRS = [['x', 'x'], ['y', 'y'], ['rx', 'rx (tilt)'], ['ry', 'ry (tilt)']];

export const ANALYSES = [
  { type: 'campbell', label: 'Campbell diagram', group: 'Linear',
    fields: (c) => [...range('cb', 0, c.top, 41), num('cb-modes', '/modes', 'Modes', 6, '', { min: 1, max: 100, step: 1 }),
      { id: 'cb-orders', key: '/orders', label: 'Orders', value: '1', unitText: '× speed, comma-separated', kind: 'text' }],
    build: (v) => ({ type: 'campbell', speed_rpm: rangeOf(v, 'cb'), modes: v('cb-modes'),
      orders: v('cb-orders', 'str').split(/[,\s]+/).filter((s) => s !== '').map(Number) }) },
  { type: 'modal', label: 'Modal analysis at one speed', group: 'Linear',
    fields: (c) => [num('md-speed', '/speed_rpm', 'Speed', c.rated, 'rpm', { min: 0 }),
      num('md-modes', '/modes', 'Modes', 8, '', { min: 1, max: 100, step: 1 })],
    build: (v) => ({ type: 'modal', speed_rpm: v('md-speed'), modes: v('md-modes') }) },
  { type: 'unbalance_response', label: 'Unbalance response', group: 'Linear',
    fields: (c) => range('ur', 0, c.top, 101),
    build: (v) => ({ type: 'unbalance_response', speed_rpm: rangeOf(v, 'ur') }) },
  { type: 'static', label: 'Static equilibrium (magnetic pull, lateral force)', group: 'Generator and turbine',
    fields: (c) => [num('st-speed', '/speed_rpm', 'Speed', c.rated, 'rpm', { min: 0 }),
      num('st-modes', '/modes', 'Modes', 8, 'of the linearization', { min: 1, max: 100, step: 1 })],
    build: (v) => ({ type: 'static', speed_rpm: v('st-speed'), modes: v('st-modes') }) },
  { type: 'reduction', label: 'Model reduction (full vs reduced)', group: 'Generator and turbine',
    fields: (c) => [...range('rd', 0, c.top, 11, 201),
      sel('rd-method', '/method', 'Method', [['iterated_irs', 'iterated IRS'], ['irs', 'IRS'], ['guyan', 'Guyan']], 'iterated_irs'),
      num('rd-iter', '/iterations', 'Iterations', 5, 'IRS passes', { min: 1, max: 50, step: 1 })],
    when: { 'rd-iter': (v) => v('rd-method', 'str') !== 'guyan' },
    build: (v) => {
      const r = { type: 'reduction', speed_rpm: rangeOf(v, 'rd'), method: v('rd-method', 'str') };
      if (r.method === 'iterated_irs') r.iterations = v('rd-iter');
      return r;
    } },
  { type: 'transient', label: 'Transient (rub on the discharge ring)', group: 'Generator and turbine',
    fields: (c) => [num('tr-speed', '/speed_rpm', 'Speed', c.rated, 'rpm', { min: 0 }),
      num('tr-revs', '/revolutions', 'Duration', 100, 'revolutions', { min: 1 }),
      num('tr-speed-end', '/speed_end_rpm', 'Speed end', '', 'rpm: run-up/-down ramp from Speed (blank = constant)', { min: 0, placeholder: 'constant' }),
      num('tr-summary', '/summary_revolutions', 'Summary', 20, 'last revolutions', { min: 1, step: 1 }),
      sel('tr-initial', '/initial', 'Initial state', [['rest', 'rest'], ['static', 'static equilibrium']], 'rest'),
      sel('tr-model', '/model', 'Model', [['reduced', 'reduced (iterated IRS)'], ['full', 'full FE model']], 'reduced')],
    build: (v) => {
      const r = { type: 'transient', speed_rpm: v('tr-speed'), revolutions: v('tr-revs'),
        summary_revolutions: Math.min(v('tr-summary'), v('tr-revs')), initial: v('tr-initial', 'str'), model: v('tr-model', 'str') };
      // blank: constant speed; anything else goes to the server as typed (it checks > 0)
      if (v('tr-speed-end', 'str').trim() !== '') r.speed_end_rpm = v('tr-speed-end');
      return r;
    } },
  { type: 'bifurcation', label: 'Bifurcation diagram', group: 'Generator and turbine',
    fields: (c) => [...range('bf', Math.round(c.rated / 2), c.top, 21, 1001),
      num('bf-trans', '/transient_revolutions', 'Transient', 100, 'revolutions discarded', { min: 0 }),
      num('bf-sections', '/sections', 'Sections', 50, 'Poincaré points per speed', { min: 1, step: 1 }),
      sel('bf-model', '/model', 'Model', [['reduced', 'reduced (iterated IRS)'], ['full', 'full FE model']], 'reduced')],
    build: (v) => ({ type: 'bifurcation', speed_rpm: rangeOf(v, 'bf'), transient_revolutions: v('bf-trans'),
      sections: v('bf-sections'), model: v('bf-model', 'str') }) },
  { type: 'bearing_coefficients', label: 'Bearing coefficients (from geometry)', group: 'Bearings',
    fields: (c) => [sel('bc-bearing', '/bearing', 'Bearing', () => [['', 'every geometry bearing']].concat(c.geomBearings.map((n) => [n, n])), ''),
      sel('bc-mode', '', 'Speeds', [['range', 'range'], ['single', 'one speed']], 'range'),
      num('bc-speed', '/speed_rpm', 'Speed', c.rated, 'rpm', { min: 0 }),
      ...range('bc', Math.max(1, Math.round(c.rated / 10)), c.top, 21, 1001)],
    when: { 'bc-speed': (v) => v('bc-mode', 'str') === 'single', 'bc-from': (v) => v('bc-mode', 'str') === 'range',
            'bc-to': (v) => v('bc-mode', 'str') === 'range', 'bc-steps': (v) => v('bc-mode', 'str') === 'range' },
    build: (v) => {
      const r = { type: 'bearing_coefficients', speed_rpm: v('bc-mode', 'str') === 'single' ? v('bc-speed') : rangeOf(v, 'bc') };
      if (v('bc-bearing', 'str') !== '') r.bearing = v('bc-bearing', 'str');
      return r;
    } },
  { type: 'sweep', label: 'Parameter sweep / stability map', group: 'Generator and turbine',
    fields: (c) => [
      { id: 'sw-p1', key: '/parameters/0/pointer', label: 'Parameter 1', value: c.unit.generator ? '/generator/rim_offset' : '', kind: 'text',
        unitText: 'JSON Pointer into the unit', list: numericPointers(c.unit), wide: true },
      num('sw-p1-from', '/parameters/0/from', 'From', c.unit.generator ? +(-0.2 * (c.unit.generator.rim_height || 1)).toPrecision(3) : 0, ''),
      num('sw-p1-to', '/parameters/0/to', 'To', c.unit.generator ? +(0.2 * (c.unit.generator.rim_height || 1)).toPrecision(3) : 1, ''),
      num('sw-p1-steps', '/parameters/0/steps', 'Steps', 21, 'values', { min: 2, max: 1001, step: 1 }),
      sel('sw-n', '', 'Parameters', [['1', 'one (line plots)'], ['2', 'two (stability map)']], '1'),
      { id: 'sw-p2', key: '/parameters/1/pointer', label: 'Parameter 2', value: c.unit.generator ? '/generator/stator_eccentricity/x' : '', kind: 'text',
        unitText: 'JSON Pointer into the unit', list: numericPointers(c.unit), wide: true },
      num('sw-p2-from', '/parameters/1/from', 'From', 0, ''),
      num('sw-p2-to', '/parameters/1/to', 'To', c.unit.generator && c.unit.generator.air_gap ? +(0.07 * c.unit.generator.air_gap).toPrecision(3) : 1, ''),
      num('sw-p2-steps', '/parameters/1/steps', 'Steps', 11, 'values', { min: 2, max: 1001, step: 1 }),
      sel('sw-an', '/analysis/type', 'Per point', [['static', 'static (stationary point + stability)'], ['modal', 'modal (stability)']], 'static'),
      num('sw-speed', '/analysis/speed_rpm', 'Speed', c.rated, 'rpm', { min: 0 }),
      num('sw-modes', '/analysis/modes', 'Modes', 4, 'frequencies kept', { min: 1, max: 16, step: 1 })],
    when: Object.fromEntries(['sw-p2', 'sw-p2-from', 'sw-p2-to', 'sw-p2-steps'].map((id) => [id, (v) => v('sw-n', 'str') === '2'])),
    build: (v) => {
      const par = (k) => ({ pointer: v('sw-p' + k, 'str').trim(), from: v('sw-p' + k + '-from'), to: v('sw-p' + k + '-to'), steps: v('sw-p' + k + '-steps') });
      const parameters = [par(1)];
      if (v('sw-n', 'str') === '2') parameters.push(par(2));
      return { type: 'sweep', parameters, analysis: { type: v('sw-an', 'str'), speed_rpm: v('sw-speed'), modes: v('sw-modes') } };
    } },
  { type: 'bearing_load', label: 'Bearing loads from spoke strains', group: 'Measurements',
    fields: () => [measSel('bl-meas'), refSel('bl-ref'), num('bl-lowpass', '/lowpass_hz', 'Low-pass', 30, 'Hz (0 = off)', { min: 0 })],
    build: (v) => withMeas({ type: 'bearing_load', lowpass_hz: v('bl-lowpass') }, v, 'bl-meas', 'bl-ref') },
  { type: 'spectrum', label: 'Spectrum with labelled peaks', group: 'Measurements',
    fields: () => [measSel('sp-meas'), num('sp-peaks', '/max_peaks', 'Peaks', 10, 'at most', { min: 1, step: 1 }),
      num('sp-mains', '/mains_hz', 'Mains', 50, 'Hz', { min: 1 })],
    build: (v) => withMeas({ type: 'spectrum', max_peaks: v('sp-peaks'), mains_hz: v('sp-mains') }, v, 'sp-meas') },
  { type: 'shaft_loads', label: 'Shaft loads from telemetry', group: 'Measurements',
    fields: () => [measSel('sl-meas')],
    build: (v) => withMeas({ type: 'shaft_loads' }, v, 'sl-meas') },
  { type: 'bearing_identification', label: 'Bearing k, c identification', group: 'Measurements',
    fields: (c) => [measSel('bi-meas'), refSel('bi-ref'), sel('bi-bearing', '/bearing', 'Bearing', () => c.bearings.map((n) => [n, n]), c.bearings[0] || ''),
      num('bi-lowpass', '/lowpass_hz', 'Low-pass', 8, 'Hz', { min: 0 })],
    build: (v) => withMeas({ type: 'bearing_identification', bearing: v('bi-bearing', 'str'), lowpass_hz: v('bi-lowpass') }, v, 'bi-meas', 'bi-ref') },
  { type: 'model_comparison', label: 'Model vs measured bearing loads', group: 'Measurements',
    fields: () => [measSel('mc-meas'), refSel('mc-ref'), num('mc-lowpass', '/lowpass_hz', 'Low-pass', 30, 'Hz (0 = off)', { min: 0 })],
    build: (v) => withMeas({ type: 'model_comparison', lowpass_hz: v('mc-lowpass') }, v, 'mc-meas', 'mc-ref') },
  { type: 'calibrate', label: 'Calibrate the model to a measurement', group: 'Measurements',
    fields: (c) => [measSel('ca-meas'), refSel('ca-ref'),
      { id: 'ca-params', key: '/parameters', label: 'Fit', kind: 'checks',
        options: [['stator_eccentricity', 'stator eccentricity (x, y)'], ['unbalance', 'unbalance of a body'], ['bearing_stiffness_scale', 'bearing stiffness scale']]
          .filter(([p]) => p !== 'stator_eccentricity' || c.unit.generator),
        value: [c.unit.generator ? 'stator_eccentricity' : 'unbalance'] },
      sel('ca-body', '/body', 'Body', () => (c.unit.rigid_bodies || []).map((b) => [b.name, b.name]), ((c.unit.rigid_bodies || [])[0] || {}).name || '',
        { unitText: 'carries the fitted unbalance' }),
      num('ca-iter', '/max_iter', 'Max iterations', 50, 'Levenberg–Marquardt', { min: 1, max: 1000, step: 1 }),
      num('ca-lowpass', '/lowpass_hz', 'Low-pass', 30, 'Hz (0 = off)', { min: 0 })],
    when: { 'ca-body': (v) => v('ca-params', 'list').includes('unbalance') },
    build: (v) => {
      const r = withMeas({ type: 'calibrate', parameters: v('ca-params', 'list'), max_iter: v('ca-iter'), lowpass_hz: v('ca-lowpass') }, v, 'ca-meas', 'ca-ref');
      if (r.parameters.includes('unbalance')) r.body = v('ca-body', 'str');
      return r;
    } },
  { type: 'mass_properties', label: 'Mass properties (mass, weight, centre of gravity, inertias)', group: 'Design',
    fields: () => [], hint: 'No parameters: from the unit\'s shaft sections and rigid bodies.',
    build: () => ({ type: 'mass_properties' }) },
  { type: 'frf', label: 'Frequency response (FRF) at one spin', group: 'Design',
    fields: (c) => {
      const comps = namedComponents(c.unit);
      return [num('frf-speed', '/speed_rpm', 'Spin', c.rated, 'rpm', { min: 0 }),
        num('frf-from', '/frequency_hz/from', 'Frequency from', 0.1, 'Hz', { min: 0 }),
        num('frf-to', '/frequency_hz/to', 'Frequency to', 20, 'Hz', { min: 0 }),
        num('frf-steps', '/frequency_hz/steps', 'Steps', 400, 'points', { min: 2, max: 10001, step: 1 }),
        sel('frf-in', '/input/at', 'Force at', comps, comps.length ? comps[comps.length - 1][0] : ''),
        sel('frf-in-dir', '/input/direction', 'Force direction', FRF_DIRS, 'x'),
        sel('frf-out', '/outputs/0/at', 'Response at', comps, comps.length ? comps[0][0] : ''),
        sel('frf-out-dir', '/outputs/0/direction', 'Response direction', FRF_DIRS, 'x')];
    },
    build: (v) => ({ type: 'frf', speed_rpm: v('frf-speed'),
      frequency_hz: { from: v('frf-from'), to: v('frf-to'), steps: v('frf-steps') },
      input: { at: v('frf-in', 'str'), direction: v('frf-in-dir', 'str') },
      outputs: [{ at: v('frf-out', 'str'), direction: v('frf-out-dir', 'str') }] }) },
  { type: 'ucs', label: 'Undamped critical speed map', group: 'Design',
    fields: () => [num('ucs-from', '/stiffness/from', 'Stiffness from', 1e7, 'N/m', { min: 0 }),
      num('ucs-to', '/stiffness/to', 'Stiffness to', 1e11, 'N/m', { min: 0 }),
      num('ucs-steps', '/stiffness/steps', 'Steps', 61, 'points', { min: 2, max: 1001, step: 1 }),
      num('ucs-modes', '/modes', 'Modes', 4, '', { min: 1, max: 100, step: 1 })],
    build: (v) => ({ type: 'ucs', stiffness: { from: v('ucs-from'), to: v('ucs-to'), steps: v('ucs-steps') }, modes: v('ucs-modes') }) },
  { type: 'pull_separation', label: 'Magnetic pull separation (excitation series)', group: 'Measurements',
    fields: () => [{ id: 'ps-meas', key: '/measurement_ids', label: 'Measurements', kind: 'multi', cls: 'meas-select', size: 5,
      unitText: 'two or more records at different excitation (Ctrl/Shift-click)' },
      refSel('ps-ref'),
      sel('ps-quantity', '/quantity', 'Quantity', [['1x', '1× orbit major semi-axis'], ['static', 'static load magnitude']], '1x'),
      num('ps-lowpass', '/lowpass_hz', 'Low-pass', 30, 'Hz (0 = off)', { min: 0 })],
    build: (v) => {
      const r = { type: 'pull_separation', measurement_ids: v('ps-meas', 'list').map(Number), quantity: v('ps-quantity', 'str'), lowpass_hz: v('ps-lowpass') };
      if (v('ps-ref', 'str') !== '') r.reference_measurement_id = Number(v('ps-ref', 'str'));
      return r;
    } },
];

// JSON Pointers (RFC 6901) of the unit's numbers, for the sweep's parameter suggestions.
export function numericPointers(unit) {
  const out = [];
  const esc = (k) => String(k).replace(/~/g, '~0').replace(/\//g, '~1');
  const walk = (v, p) => {
    if (out.length >= 300) return;
    if (typeof v === 'number') out.push(p);
    else if (Array.isArray(v)) v.forEach((x, i) => walk(x, p + '/' + i));
    else if (v && typeof v === 'object') for (const [k, x] of Object.entries(v)) {
      if (['id', 'revision', 'latest_revision'].includes(k) && p === '') continue;
      walk(x, p + '/' + esc(k));
    }
  };
  walk(unit || {}, '');
  return out;
}


// Fill every measurement selector of root with the unit's records (newest first).
export function setMeasurementOptions(root, list) {
  for (const s of root.querySelectorAll('select.meas-select')) {
    const keep = s.value;
    const keepMany = new Set([...s.selectedOptions].map((o) => o.value));
    while (s.firstChild) s.removeChild(s.firstChild);
    if (s.multiple) {
      // excitation series: only records with an excitation can take part
      for (const m of list) {
        const o = h('option', { value: String(m.id), text: '#' + m.id + ' ' + (m.title || '') +
          (typeof m.excitation === 'number' ? ', excitation ' + fmtNum(m.excitation, 3) : '') +
          (m.speed_rpm !== undefined ? ', ' + fmtNum(m.speed_rpm) + ' rpm' : '') });
        o.selected = keepMany.has(o.value);
        s.appendChild(o);
      }
      continue;
    }
    if (s.dataset.optional === '1') s.appendChild(h('option', { value: '', text: '(none)' }));
    else if (!list.length) s.appendChild(h('option', { value: '', text: '(upload a measurement first)' }));
    for (const m of list.slice().reverse()) {
      s.appendChild(h('option', { value: String(m.id), text: '#' + m.id + ' ' + (m.title || '') + (m.speed_rpm !== undefined ? ', ' + fmtNum(m.speed_rpm) + ' rpm' : '') }));
    }
    if ([...s.options].some((o) => o.value === keep) && keep !== '') s.value = keep;
    if (s.dataset.ref === '1') presetReference(s, list);
  }
}

// A reference selector defaults to the unit's standstill record (the newest at 0 rpm): without
// it the spokes' pre-load reads as hundreds of kN of "static" load (paper A). The note beside
// the selector says which record was preset, or that the unit has none; a choice of the user's
// (a change event) is kept.
function presetReference(s, list) {
  if (!s.dataset.wired) {
    s.dataset.wired = '1';
    s.addEventListener('change', () => { s.dataset.userSet = '1'; });
  }
  const still = list.filter((m) => m.speed_rpm === 0).pop();
  const note = s.closest('label') && s.closest('label').querySelector('.funit');
  if (s.dataset.userSet !== '1') s.value = still ? String(still.id) : '';
  if (!note) return;
  if (still) note.textContent = REF_TEXT + ': preset to #' + still.id + ', the unit\'s standstill record (0 rpm)';
  else note.textContent = REF_TEXT + ': this unit has no standstill (0 rpm) record — without one the pre-load reads as load';
}

// ---- key tables of the results --------------------------------------------------------------
const pct = (v) => (typeof v === 'number' ? fmtNum(100 * v, 4) + ' %' : '—');
const yesNo = (v) => (v === true ? 'yes' : v === false ? 'no' : '—');

function kv(id, caption, rows) {
  const t = h('table', { class: 'kv result-kv', id });
  if (caption) t.appendChild(h('caption', { text: caption }));
  t.appendChild(h('tbody', null, rows.filter(Boolean).map(([k, v]) => h('tr', null, h('th', { text: k }), h('td', { text: v })))));
  return t;
}

function staticTables(r) {
  const e = r.eccentricity || {};
  const mf = r.magnetic_force || {};
  const wrap = h('div', { class: 'result-set' });
  wrap.appendChild(kv('static-summary', 'Stationary point at ' + fmtNum(r.speed_rpm) + ' rpm', [
    ['Found', r.found ? 'yes' : 'NO — no stationary point (rotor pulled onto the stator)'],
    ['Stable', r.stable === true ? 'yes' : r.stable === false ? 'UNSTABLE' : '—'],
    ['Load level reached', typeof r.load_factor === 'number' ? pct(r.load_factor) : '—'],
    ['Stator contact', yesNo(r.stator_contact)],
    ['Eccentricity e′ (of ΔR)', 'hub ' + pct(e.hub) + ', rim top ' + pct(e.rim_top) + ', rim bottom ' + pct(e.rim_bottom)],
    ['Magnetic force', 'Fx ' + fmtNum(mf.fx, 4) + ' N, Fy ' + fmtNum(mf.fy, 4) + ' N; Mx ' + fmtNum(mf.mx, 4) + ', My ' + fmtNum(mf.my, 4) + ' N·m'],
    ['Max Re λ', typeof r.max_real === 'number' ? fmtNum(r.max_real, 4) + ' 1/s' : '—'],
    r.turbine ? ['Turbine', 'displacement ' + fmtLen(r.turbine.displacement) + ' of clearance ' + fmtLen(r.turbine.clearance) + (r.turbine.contact ? ' — CONTACT' : '')] : null,
  ]));
  const bl = Array.isArray(r.bearing_loads) ? r.bearing_loads : [];
  if (bl.length) {
    wrap.appendChild(table('static-bearing-loads', 'Bearing loads (N)', [
      { key: 'name', label: 'Bearing' },
      { key: 'z', label: 'z (m)', num: true, fmt: (v) => fmtNum(v, 4) },
      { key: 'fx', label: 'Fx', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'fy', label: 'Fy', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'magnitude', label: '|F|', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'direction_deg', label: 'direction (°)', num: true, fmt: (v) => fmtNum(v, 4) },
    ], bl));
  }
  // bearing supports: the bearing loads above act on the journal relative to its support
  const st = staticSupportTable(r);
  if (st) wrap.appendChild(st);
  return wrap;
}

function reductionTables(r) {
  const wrap = h('div', { class: 'result-set' });
  const me = r.max_abs_error || {};
  wrap.appendChild(kv('reduction-summary', 'Reduction: ' + (r.method || '') + (r.iterations ? ', ' + r.iterations + ' iterations' : ''), [
    ['DOFs', (r.n_dof_full ?? '?') + ' → ' + (r.n_dof_reduced ?? '?')],
    ['Masters', (Array.isArray(r.masters) ? r.masters : []).map((m) => 'node ' + m.node + ' ' + m.coordinate).join(', ')],
    ['Max |error|', 'ωn ' + pct(me.natural_freq) + ', ωd ' + pct(me.damped_freq) + ', ζ ' + pct(me.damping_ratio)],
  ]));
  const rows = [];
  for (const s of Array.isArray(r.speeds) ? r.speeds : []) {
    for (const m of (s.modes || []).slice(0, 6)) {
      rows.push({ speed: s.speed_rpm, index: m.index, whirl: m.whirl, full: m.full && m.full.freq_hz,
                  red: m.reduced ? m.reduced.freq_hz : null, e: m.error || {} });
    }
  }
  const det = h('details', { class: 'long-table', open: rows.length <= 24 },
    h('summary', { text: 'Full vs reduced, first 6 modes at each of ' + (r.speeds || []).length + ' speeds (' + rows.length + ' rows)' }));
  wrap.appendChild(det);
  det.appendChild(table('reduction-table', null, [
    { key: 'speed', label: 'Speed (rpm)', num: true, fmt: (v) => fmtNum(v, 5) },
    { key: 'index', label: 'Mode', num: true }, { key: 'whirl', label: 'Whirl' },
    { key: 'full', label: 'f full (Hz)', num: true, fmt: (v) => fmtNum(v, 5) },
    { key: 'red', label: 'f reduced (Hz)', num: true, fmt: (v) => (v === null ? 'unmatched' : fmtNum(v, 5)) },
    { key: 'e', label: 'err ωn', num: true, fmt: (v) => pct(v.natural_freq) },
    { key: 'e', label: 'err ωd', num: true, fmt: (v) => pct(v.damped_freq) },
    { key: 'e', label: 'err ζ', num: true, fmt: (v) => pct(v.damping_ratio) },
  ], rows));
  return wrap;
}

function transientTables(r) {
  const s = r.summary || {}, run = r.run || {}, it = r.integrator || {};
  const cl = r.turbine && r.turbine.clearance;
  const rel = (v) => (typeof v === 'number' && cl ? ' (' + fmtNum(v / cl, 3) + ' δ)' : '');
  const ramp = typeof r.speed_end_rpm === 'number' && r.speed_end_rpm > 0 ? ' → ' + fmtNum(r.speed_end_rpm) : '';
  return h('div', { class: 'result-set' }, kv('transient-summary', 'Transient at ' + fmtNum(r.speed_rpm) + ramp + ' rpm, ' +
    fmtNum(r.revolutions) + ' revolutions from ' + (r.initial || '?') + ', ' + (r.model || '') + ' model — summary of the last ' + (s.revolutions ?? '?'), [
    ['Max contact force', fmtNum(s.max_contact_force, 4) + ' N'],
    ['Orbit radius (turbine)', (typeof s.radius_min === 'number' ? fmtLen(s.radius_min) : '—') + ' … ' + (typeof s.radius_max === 'number' ? fmtLen(s.radius_max) : '—') + rel(s.radius_max)],
    ['Contact fraction', pct(s.contact_fraction)],
    ['Backward whirl fraction', pct(s.backward_whirl_fraction)],
    s.min_slip_speed !== undefined ? ['Min slip speed', fmtNum(s.min_slip_speed, 4) + ' m/s'] : null,
    ['Whole run', fmtNum(run.duration, 4) + ' s, max contact ' + fmtNum(run.max_contact_force, 4) + ' N, in contact ' +
      fmtNum(run.time_in_contact, 4) + ' s, ' + (run.impacts ?? 0) + ' impacts'],
    ['Integrator', (it.steps ?? '?') + ' steps, ' + (it.rejected ?? '?') + ' rejected, ' + (it.events ?? 0) + ' events, ' + (r.n_dof_integrated ?? '?') + ' DOFs'],
  ]));
}

function bifurcationTables(r) {
  const sp = Array.isArray(r.speeds) ? r.speeds : [];
  // consecutive speeds with the same classification form one band
  const bands = [];
  for (const s of sp) {
    const last = bands[bands.length - 1];
    if (last && last.classification === s.classification) {
      last.to = s.speed_rpm; last.n++;
      last.fmax = Math.max(last.fmax, s.max_contact_force || 0);
      last.bw = last.bw || !!s.backward_whirl;
    } else {
      bands.push({ from: s.speed_rpm, to: s.speed_rpm, n: 1, classification: s.classification, fmax: s.max_contact_force || 0, bw: !!s.backward_whirl });
    }
  }
  return h('div', { class: 'result-set' },
    kv('bifurcation-summary', 'Bifurcation over ' + sp.length + ' speeds (' + (r.model || '') + ' model)', [
      ['First contact', r.first_contact_speed_rpm === null || r.first_contact_speed_rpm === undefined ? 'no contact in the range' : fmtNum(r.first_contact_speed_rpm, 5) + ' rpm'],
      ['Clearance δ', typeof r.clearance === 'number' ? fmtLen(r.clearance) : '—'],
      ['Per speed', fmtNum(r.transient_revolutions) + ' revolutions discarded, ' + fmtNum(r.sections) + ' sections'],
    ]),
    table('bifurcation-bands', 'Classification per speed band', [
      { key: 'from', label: 'From (rpm)', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'to', label: 'To (rpm)', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'n', label: 'Speeds', num: true },
      { key: 'classification', label: 'Motion' },
      { key: 'fmax', label: 'Max contact force (N)', num: true, fmt: (v) => fmtNum(v, 4) },
      { key: 'bw', label: 'Backward whirl', fmt: yesNo },
    ], bands));
}

function bearingCoefTables(r) {
  const wrap = h('div', { class: 'result-set' });
  (Array.isArray(r.bearings) ? r.bearings : []).forEach((b, bi) => {
    const n = Array.isArray(b.speed_rpm) ? b.speed_rpm.length : 0;
    const rows = [];
    for (let i = 0; i < n; i++) {
      rows.push({ speed: b.speed_rpm[i], ecc: (b.eccentricity_ratio || [])[i], att: (b.attitude_deg || [])[i],
                  k: (b.k || [])[i], c: (b.c || [])[i], hmin: (b.min_film_thickness || [])[i] });
    }
    const m2 = (v, i, j) => (Array.isArray(v) && Array.isArray(v[i]) ? fmtNum(v[i][j], 4) : '—');
    wrap.appendChild(table('bearing-coef-' + bi, b.name + ' (' + (b.type || '') + (b.model ? ', ' + b.model : '') + '): coefficients per speed (N/m, N·s/m)', [
      { key: 'speed', label: 'Speed (rpm)', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'ecc', label: 'ε', num: true, fmt: (v) => fmtNum(v, 4) },
      { key: 'att', label: 'attitude (°)', num: true, fmt: (v) => fmtNum(v, 4) },
      { key: 'hmin', label: 'h_min (m)', num: true, fmt: (v) => fmtNum(v, 4) },
      { key: 'k', label: 'kxx', num: true, fmt: (v) => m2(v, 0, 0) }, { key: 'k', label: 'kxy', num: true, fmt: (v) => m2(v, 0, 1) },
      { key: 'k', label: 'kyx', num: true, fmt: (v) => m2(v, 1, 0) }, { key: 'k', label: 'kyy', num: true, fmt: (v) => m2(v, 1, 1) },
      { key: 'c', label: 'cxx', num: true, fmt: (v) => m2(v, 0, 0) }, { key: 'c', label: 'cxy', num: true, fmt: (v) => m2(v, 0, 1) },
      { key: 'c', label: 'cyx', num: true, fmt: (v) => m2(v, 1, 0) }, { key: 'c', label: 'cyy', num: true, fmt: (v) => m2(v, 1, 1) },
    ], rows));
  });
  return wrap;
}

function notes(r) {
  const n = Array.isArray(r.notes) ? r.notes : [];
  return n.length ? h('ul', { class: 'notes muted' }, n.map((t) => h('li', { text: String(t) }))) : null;
}

function bearingLoadTables(r) {
  const bs = Array.isArray(r.bearings) ? r.bearings : [];
  const dyn = [];
  for (const b of bs) for (const d of b.dynamic || []) dyn.push(Object.assign({ bearing: b.name }, d));
  return h('div', { class: 'result-set' },
    table('bearing-load-means', 'Static (mean) bearing loads from ' + (r.measurement || 'the measurement') +
      (r.lowpass_hz ? ', low-pass ' + fmtNum(r.lowpass_hz) + ' Hz' : ''), [
      { key: 'name', label: 'Bearing' }, { key: 'gauges', label: 'Gauges', num: true },
      { key: 'mean', label: 'mean Fx (N)', num: true, fmt: (v) => fmtNum(v && v.x, 5) },
      { key: 'mean', label: 'mean Fy (N)', num: true, fmt: (v) => fmtNum(v && v.y, 5) },
      { key: 'mean_magnitude', label: '|F| (N)', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'mean_direction_deg', label: 'direction (°)', num: true, fmt: (v) => fmtNum(v, 4) },
      { key: 'std', label: 'std x / y (N)', num: true, fmt: (v) => (v ? fmtNum(v.x, 4) + ' / ' + fmtNum(v.y, 4) : '—') },
      { key: 'preload_compensated', label: 'pre-load comp.', fmt: yesNo },
    ], bs),
    dyn.length ? table('bearing-load-dynamic', 'Dynamic load per labelled frequency', [
      { key: 'bearing', label: 'Bearing' }, { key: 'label', label: 'Source' },
      { key: 'freq_hz', label: 'f (Hz)', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'x', label: 'amp x (N)', num: true, fmt: (v) => fmtNum(v && v.amp, 4) },
      { key: 'y', label: 'amp y (N)', num: true, fmt: (v) => fmtNum(v && v.amp, 4) },
    ], dyn) : null,
    notes(r));
}

function spectrumTables(r) {
  const rows = [];
  for (const s of Array.isArray(r.spectra) ? r.spectra : []) for (const p of s.peaks || []) rows.push(Object.assign({ name: s.name, unit: s.unit }, p));
  return h('div', { class: 'result-set' }, table('spectrum-peaks', 'Peaks (running speed ' + fmtNum(r.running_hz, 4) + ' Hz, Δf ' + fmtNum(r.df_hz, 4) + ' Hz)', [
    { key: 'name', label: 'Channel' }, { key: 'label', label: 'Label' },
    { key: 'freq_hz', label: 'f (Hz)', num: true, fmt: (v) => fmtNum(v, 5) },
    { key: 'amp', label: 'Amplitude', num: true, fmt: (v, row) => fmtNum(v, 4) + ' ' + (row.unit || '') },
  ], rows), notes(r));
}

function shaftLoadTables(r) {
  const q = ['axial_force', 'torque', 'bending_moment_x', 'bending_moment_y', 'bending_stress', 'power'];
  const units = { axial_force: 'N', torque: 'N·m', bending_moment_x: 'N·m', bending_moment_y: 'N·m', bending_stress: 'Pa', power: 'W' };
  const rows = q.filter((k) => r[k]).map((k) => Object.assign({ q: k.replace(/_/g, ' ') + ' (' + units[k] + ')' }, r[k]));
  return h('div', { class: 'result-set' }, table('shaft-loads', 'Shaft loads', [
    { key: 'q', label: 'Quantity' },
    { key: 'mean', label: 'Mean', num: true, fmt: (v) => fmtNum(v, 5) }, { key: 'std', label: 'Std', num: true, fmt: (v) => fmtNum(v, 4) },
    { key: 'min', label: 'Min', num: true, fmt: (v) => fmtNum(v, 5) }, { key: 'max', label: 'Max', num: true, fmt: (v) => fmtNum(v, 5) },
  ], rows), notes(r));
}

function identTables(r) {
  return h('div', { class: 'result-set' }, kv('identification-summary', 'Identified ' + (r.bearing || 'bearing') + ' (medians over accepted sets)', [
    ['k', fmtNum(r.k, 5) + ' N/m (IQR ' + fmtNum(r.k_iqr, 3) + ')'],
    ['c', fmtNum(r.c, 5) + ' N·s/m (IQR ' + fmtNum(r.c_iqr, 3) + ')'],
    ['Accepted sets', (r.n_accepted ?? '?') + ' of ' + (r.n_sets ?? '?') + ' (' + pct(r.accepted_fraction) + ', cond ≤ ' + fmtNum(r.cond_max) + ')'],
    ['Samples per revolution', fmtNum(r.samples_per_rev)],
  ]), notes(r));
}

function sweepTables(r) {
  const ps = Array.isArray(r.parameters) ? r.parameters : [];
  const name = (p) => (p.pointer || (p.pointers || []).join(' + ') || '?');
  const c = r.counts || {};
  const pts = Array.isArray(r.points) ? r.points : [];
  const isStatic = r.analysis === 'static';
  const wrap = h('div', { class: 'result-set' }, kv('sweep-summary', 'Sweep: ' + (r.analysis || '') + ' at ' + fmtNum(r.speed_rpm) + ' rpm over ' +
    (Array.isArray(r.shape) ? r.shape.join(' × ') : pts.length) + ' points', [
    ...ps.map((p, i) => ['Parameter ' + (i + 1), name(p) + ': ' + fmtNum((p.values || [])[0]) + ' … ' + fmtNum((p.values || [])[(p.values || []).length - 1]) +
      ' (' + (p.values || []).length + ' values)']),
    ['Stable / unstable', (c.stable ?? 0) + ' / ' + (c.unstable ?? 0)],
    ['No stationary point', String(c.no_stationary_point ?? 0)],
    ['Invalid points', String(c.invalid ?? 0)],
  ]));
  const cols = ps.map((p, i) => ({ key: 'values', label: name(p), num: true, fmt: (v) => fmtNum(v && v[i], 4) })).concat([
    { key: 'valid', label: 'Result', fmt: (v, row) => (v === false ? 'invalid: ' + (row.reason || '') : row.found === false ? 'no stationary point' : row.stable ? 'stable' : 'UNSTABLE') },
    { key: 'max_real', label: 'max Re λ (1/s)', num: true, fmt: (v) => fmtNum(v, 4) },
    { key: 'min_damping_ratio', label: 'min ζ', num: true, fmt: (v) => fmtNum(v, 4) },
    { key: 'frequencies_hz', label: 'f1 (Hz)', num: true, fmt: (v) => fmtNum(Array.isArray(v) ? v[0] : null, 5) },
  ], isStatic ? [{ key: 'rotor_displacement', label: 'e′ (of ΔR)', num: true, fmt: (v) => pct(v) },
    { key: 'bearing_loads', label: 'max bearing load (N)', num: true, fmt: (v) => (Array.isArray(v) && v.length ? fmtNum(Math.max(...v.map(Math.abs)), 4) : '—') }] : []);
  // Two parameters: the map as a table too, rows the second parameter, columns the first,
  // each cell the margin max Re λ (classes colour it; the exact numbers are in the points).
  const sh = Array.isArray(r.shape) ? r.shape : [];
  if (ps.length === 2 && sh.length === 2 && sh[0] * sh[1] === pts.length && sh[0] <= 25 && sh[1] <= 40) {
    const v0 = ps[0].values || [], v1 = ps[1].values || [];
    const tb = h('tbody');
    for (let j = sh[1] - 1; j >= 0; j--) {
      const tr = h('tr', null, h('th', { class: 'num', text: fmtNum(v1[j], 4) }));
      for (let i = 0; i < sh[0]; i++) {
        const p = pts[i + sh[0] * j] || {};
        const cls = p.valid === false ? 'invalid-pt' : p.found === false ? 'nostat' : p.stable ? 'stable' : 'unstable';
        const txt = p.valid === false ? 'invalid' : p.found === false ? 'none' : fmtNum(p.max_real, 3);
        tr.appendChild(h('td', { class: 'num ' + cls, text: txt, title: p.reason || null }));
      }
      tb.appendChild(tr);
    }
    wrap.appendChild(h('table', { class: 'grid sweep-grid', id: 'sweep-grid' },
      h('caption', { text: 'max Re λ (1/s): rows ' + name(ps[1]) + ', columns ' + name(ps[0]) + ' (blue stable, red unstable, grey no stationary point)' }),
      h('thead', null, h('tr', null, h('td', { class: 'corner' }), v0.map((x) => h('th', { class: 'num', text: fmtNum(x, 4) })))), tb));
  }
  const shown = pts.slice(0, 400);
  const det = h('details', { class: 'long-table', open: pts.length <= 30 },
    h('summary', { text: 'Points' + (pts.length > shown.length ? ' (first ' + shown.length + ' of ' + pts.length + '; all in the downloads)' : ' (' + pts.length + ')') }),
    table('sweep-points', null, cols, shown));
  wrap.appendChild(det);
  return wrap;
}

// model_comparison / calibrate: measured and model loads of each measured bearing side by
// side, one row per bearing and quantity.
function comparisonTable(id, caption, bs) {
  const rows = [];
  const st = (o, k) => (o && o.static ? o.static[k] : undefined);
  const x1 = (o, k, m) => (o && o['1x'] ? (m ? (o['1x'][k] || {})[m] : o['1x'][k]) : undefined);
  for (const b of bs) {
    const me = b.measured || {}, mo = b.model || {};
    const q = [['static Fx (N)', st(me, 'x'), st(mo, 'x')], ['static Fy (N)', st(me, 'y'), st(mo, 'y')],
               ['static |F| (N)', me.magnitude, mo.magnitude], ['direction (°)', me.direction_deg, mo.direction_deg]];
    if (me['1x']) q.push(['1× amplitude x (N)', x1(me, 'x', 'amp'), x1(mo, 'x', 'amp')], ['1× amplitude y (N)', x1(me, 'y', 'amp'), x1(mo, 'y', 'amp')],
                         ['1× major semi-axis (N)', x1(me, 'major'), x1(mo, 'major')]);
    q.forEach(([label, m, p], i) => rows.push({ bearing: i === 0 ? b.name : '', label, m, p,
      d: label.startsWith('direction') || typeof m !== 'number' || typeof p !== 'number' ? null : p - m }));
  }
  return table(id, caption, [
    { key: 'bearing', label: 'Bearing' }, { key: 'label', label: 'Quantity' },
    { key: 'm', label: 'Measured', num: true, fmt: (v) => fmtNum(v, 5) },
    { key: 'p', label: 'Model', num: true, fmt: (v) => fmtNum(v, 5) },
    { key: 'd', label: 'Model − measured', num: true, fmt: (v) => (v === null ? '' : fmtNum(v, 4)) },
  ], rows);
}

function modelComparisonTables(r) {
  const mo = r.model || {}, se = mo.stator_eccentricity || {}, lf = mo.lateral_force || {};
  return h('div', { class: 'result-set' },
    kv('comparison-summary', 'Model vs ' + (r.measurement || 'measurement') + ' at ' + fmtNum(r.speed_rpm) + ' rpm', [
      ['Model stator eccentricity', 'x ' + fmtLen(se.x ?? 0) + ', y ' + fmtLen(se.y ?? 0)],
      ['Model lateral force', 'x ' + fmtNum(lf.x ?? 0, 4) + ' N, y ' + fmtNum(lf.y ?? 0, 4) + ' N'],
    ]),
    comparisonTable('comparison-bearings', 'Bearing loads: measured | predicted', Array.isArray(r.bearings) ? r.bearings : []), notes(r));
}

const PARAM_LABELS = { stator_eccentricity_x: 'stator eccentricity x', stator_eccentricity_y: 'stator eccentricity y',
                       unbalance_x: 'unbalance eccentricity x', unbalance_y: 'unbalance eccentricity y', bearing_stiffness_scale: 'bearing stiffness scale' };
function calibrateTables(r) {
  const ps = Array.isArray(r.parameters) ? r.parameters : [];
  const val = (v, p) => (p.unit === 'm' ? fmtLen(v) : fmtNum(v, 5));
  const res = r.residual || {}, ub = r.unbalance;
  return h('div', { class: 'result-set' },
    table('calibrate-parameters', 'Fitted parameters to ' + (r.measurement || 'the measurement') + ' at ' + fmtNum(r.speed_rpm) + ' rpm', [
      { key: 'name', label: 'Parameter', fmt: (v) => PARAM_LABELS[v] || String(v) },
      { key: 'initial', label: 'Initial', num: true, fmt: (v, p) => val(v, p) },
      { key: 'value', label: 'Fitted', num: true, fmt: (v, p) => val(v, p) },
      { key: 'std', label: '± std', num: true, fmt: (v, p) => (typeof v === 'number' ? '± ' + val(v, p) : '— (no redundancy)') },
    ], ps),
    kv('calibrate-summary', 'Fit', [
      ['Residual RMS', fmtNum(res.initial_rms, 4) + ' N → ' + fmtNum(res.rms, 4) + ' N' +
        (typeof res.initial_rms === 'number' && res.initial_rms > 0 && typeof res.rms === 'number' ? ' (' + pct(res.rms / res.initial_rms) + ' of initial)' : '')],
      ['Residuals', (res.count ?? '?') + ' values, ' + (res.dof ?? '?') + ' degrees of freedom, |r| = ' + fmtNum(res.norm, 4) + ' N'],
      ['Iterations', (r.iterations ?? '?') + (r.converged === true ? ', converged' : r.converged === false ? ', NOT converged' : '')],
      ub ? ['Unbalance of ' + (ub.body || 'body'), fmtLen(ub.eccentricity) + (typeof ub.eccentricity_std === 'number' ? ' ± ' + fmtLen(ub.eccentricity_std) : '') +
        ' at ' + fmtNum(ub.phase_deg, 4) + '°' + (typeof ub.phase_std_deg === 'number' ? ' ± ' + fmtNum(ub.phase_std_deg, 3) + '°' : '') +
        ', m·e ' + fmtNum(ub.m_e, 4) + ' kg·m'] : null,
    ]),
    comparisonTable('calibrate-bearings', 'Bearing loads: measured | fitted model', Array.isArray(r.bearings) ? r.bearings : []), notes(r));
}

function pullSeparationTables(r) {
  const bs = Array.isArray(r.bearings) ? r.bearings : [];
  const unitQ = r.quantity === 'static' ? 'static |F|' : '1× major semi-axis';
  const pm = (v, s, d) => fmtNum(v, d || 5) + (typeof s === 'number' ? ' ± ' + fmtNum(s, 3) : '');
  const pts = [];
  for (const b of bs) for (const p of b.points || []) pts.push(Object.assign({ bearing: b.name, mechanical: b.mechanical }, p));
  const maxE = (b) => Math.max(...(b.points || []).map((p) => p.excitation || 0), 0);
  return h('div', { class: 'result-set' },
    table('pull-bearings', 'Mechanical vs magnetic parts of the ' + unitQ + ' (N), q = a + b·E²', [
      { key: 'name', label: 'Bearing' },
      { key: 'mechanical', label: 'mechanical a (N)', num: true, fmt: (v, b) => pm(v, b.mechanical_std) },
      { key: 'magnetic_coefficient', label: 'magnetic b (N per E²)', num: true, fmt: (v, b) => pm(v, b.magnetic_coefficient_std) },
      { key: 'magnetic_coefficient', label: 'magnetic at max E (N)', num: true, fmt: (v, b) => fmtNum(typeof v === 'number' ? v * maxE(b) ** 2 : null, 5) + ' (E ' + fmtNum(maxE(b), 3) + ')' },
      { key: 'r2', label: 'R²', num: true, fmt: (v) => fmtNum(v, 4) },
    ], bs),
    h('details', { class: 'long-table', open: pts.length <= 24 }, h('summary', { text: 'Per record (' + pts.length + ' rows)' }),
      table('pull-points', null, [
        { key: 'bearing', label: 'Bearing' }, { key: 'measurement', label: 'Record' },
        { key: 'excitation', label: 'Excitation E', num: true, fmt: (v) => fmtNum(v, 4) },
        { key: 'value', label: 'q measured (N)', num: true, fmt: (v) => fmtNum(v, 5) },
        { key: 'mechanical', label: 'mechanical (N)', num: true, fmt: (v) => fmtNum(v, 5) },
        { key: 'magnetic', label: 'magnetic (N)', num: true, fmt: (v) => fmtNum(v, 5) },
      ], pts)),
    r.model ? h('p', { class: 'muted', text: 'Model: ' + r.model }) : null, notes(r));
}

function massTables(r) {
  const wrap = h('div', { class: 'result-set' });
  wrap.appendChild(kv('mass-summary', 'Mass properties', [
    ['Mass', fmtNum(r.mass / 1e3, 5) + ' t (shaft ' + fmtNum(r.shaft_mass / 1e3, 4) + ' t, rigid bodies ' + fmtNum(r.body_mass / 1e3, 4) + ' t)'],
    ['Weight (on the thrust bearing)', fmtNum(r.weight / 1e3, 5) + ' kN'],
    ['Centre of gravity', 'z = ' + fmtNum(r.center_of_gravity_z, 4) + ' m from the shaft top'],
    ['Polar moment Jp', fmtNum(r.polar_moment, 5) + ' kg·m²'],
    ['Transverse moment about the CG', fmtNum(r.transverse_moment_cg, 5) + ' kg·m²'],
  ]));
  const b = Array.isArray(r.rigid_bodies) ? r.rigid_bodies : [];
  if (b.length) {
    wrap.appendChild(table('mass-bodies', 'Rigid bodies', [
      { key: 'name', label: 'Body' },
      { key: 'z', label: 'z (m)', num: true, fmt: (v) => fmtNum(v, 4) },
      { key: 'mass', label: 'mass (kg)', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'polar_moment', label: 'Jp (kg·m²)', num: true, fmt: (v) => fmtNum(v, 5) },
      { key: 'transverse_moment', label: 'Jt (kg·m²)', num: true, fmt: (v) => fmtNum(v, 5) },
    ], b));
  }
  return wrap;
}

const TABLES = { mass_properties: massTables, model_comparison: modelComparisonTables, calibrate: calibrateTables, pull_separation: pullSeparationTables, sweep: sweepTables, static: staticTables, reduction: reductionTables, transient: transientTables, bifurcation: bifurcationTables,
                 bearing_coefficients: bearingCoefTables, bearing_load: bearingLoadTables, spectrum: spectrumTables,
                 shaft_loads: shaftLoadTables, bearing_identification: identTables };

// The key table(s) of a result of `type`, or null when app.js renders that type itself.
export function resultTables(type, r) {
  const f = TABLES[type];
  return f ? f(r || {}) : null;
}

export const PLOT_LABELS_MORE = {
  'static-deflection': 'Static deflection', frequencies: 'Full vs reduced frequencies', orbit: 'Turbine orbit',
  'time-series': 'Time series', poincare: 'Poincaré map', phase: 'Phase portrait', bifurcation: 'Bifurcation diagram',
  'contact-force': 'Max contact force vs speed', 'bearing-coefficients': 'Bearing coefficients vs speed', pressure: 'Film pressure', 'bearing-layout': 'Bearing layout',
  'mass-distribution': 'Mass along the shaft', ucs: 'Undamped critical speed map', frf: 'Frequency response (Bode)', 'frf-nyquist': 'Frequency response (Nyquist)',
  'stability-map': 'Stability map', 'sweep-lines': 'Sweep (margin, frequencies, e′)', 'model-comparison': 'Measured vs model bearing loads', 'pull-separation': 'Pull separation (q vs E²)', 'load-orbit': 'Bearing load orbit', 'load-time': 'Bearing loads vs time', spectrum: 'Spectrum', identification: 'k, c vs angle (polar)',
};
