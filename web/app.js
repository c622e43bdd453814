// web/app.js — the hydrorotor dashboard: units list, unit page with drawing and key data,
// unit creation with field errors beside the JSON, analyses with progress, plots, tables
// and downloads. Plain ES modules, no build step. Under the server's CSP
// (default-src 'self'): no inline code or styles; every user string goes in via textContent.

import { api, listOf, jobUrl, PLOTS } from './api.js';
import { drawUnit, massSummary, shaftSections, fmtLen, fmtMass } from './unit-drawing.js';
import { indexPointers, locate } from './json-locate.js';

// ---- tiny DOM helpers -------------------------------------------------------------------
function h(tag, props, ...kids) {
  const e = document.createElement(tag);
  if (props) {
    for (const [k, v] of Object.entries(props)) {
      if (v === undefined || v === null || v === false) continue;
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('on') && typeof v === 'function') e.addEventListener(k.slice(2), v);
      else if (k === 'value') e.value = v;
      else e.setAttribute(k, v === true ? '' : String(v));
    }
  }
  for (const kid of kids.flat()) {
    if (kid === null || kid === undefined || kid === false) continue;
    e.appendChild(typeof kid === 'string' || typeof kid === 'number' ? document.createTextNode(String(kid)) : kid);
  }
  return e;
}
const $ = (sel, root) => (root || document).querySelector(sel);
function clear(node) { while (node.firstChild) node.removeChild(node.firstChild); }

function fmtNum(v, digits) {
  if (v === null || v === undefined) return '—';
  if (typeof v !== 'number' || !Number.isFinite(v)) return String(v);
  const d = digits || 5;
  if (v !== 0 && (Math.abs(v) >= 1e6 || Math.abs(v) < 1e-3)) {
    return v.toExponential(d - 1).replace(/\.?0+e/, 'e').replace('e+', 'e');
  }
  return String(+v.toPrecision(d));
}
function fmtTime(s) {
  if (!s) return '—';
  const d = new Date(s);
  if (Number.isNaN(d.getTime())) return String(s);
  return d.toISOString().replace('T', ' ').replace(/:\d\d(\.\d+)?Z$/, ' UTC');
}
function unitOf(body) {
  // The stored unit comes back with id and revision; accept it wrapped as well.
  if (body && typeof body.unit === 'object' && body.unit) return body.unit;
  if (body && typeof body.definition === 'object' && body.definition) return body.definition;
  return body || {};
}
function problemText(p) {
  if (!p) return 'no response body';
  const parts = [];
  if (p.title) parts.push(p.title);
  if (p.detail) parts.push(p.detail);
  return parts.join(': ') || JSON.stringify(p).slice(0, 200);
}
function problemBox(status, p) {
  const box = h('div', { class: 'problem', role: 'alert' },
    h('strong', { text: (status ? status + ' ' : '') + (p && p.title ? p.title : 'Error') }));
  if (p && p.detail) box.appendChild(h('p', { text: p.detail }));
  if (p && Array.isArray(p.errors) && p.errors.length) {
    box.appendChild(h('ul', { class: 'errlist' }, p.errors.map((e) =>
      h('li', null, h('code', { class: 'pointer', text: e.pointer || '(document)' }), ' ', h('span', { text: e.message || '' })))));
  }
  return box;
}

// ---- example unit (benchmarks.md §3.1, Jeffcott rotor) -----------------------------------
const EXAMPLE_UNIT = {
  name: 'Jeffcott rotor (benchmark 3.1)',
  rated_speed_rpm: 1500,
  materials: { steel: { E: 2.11e11, G: 8.12e10, rho: 7810 } },
  shaft: { theory: 'timoshenko',
           sections: [{ length: 0.6, outer_diameter: 0.02, inner_diameter: 0, material: 'steel', elements: 4 }] },
  rigid_bodies: [{ name: 'disk', z: 0.3, mass: 5, Jp: 0.02, Jt: 0.01 }],
  bearings: [
    { name: 'upper bearing', z: 0.0, k: [[1e9, 0], [0, 1e9]], c: [[0, 0], [0, 0]] },
    { name: 'lower bearing', z: 0.6, k: [[1e9, 0], [0, 1e9]], c: [[0, 0], [0, 0]] },
  ],
};

// ---- JSON editor with line gutter and error marks ----------------------------------------
function makeEditor(idPrefix, initial) {
  const gutter = h('div', { class: 'gutter', 'aria-hidden': 'true', id: idPrefix + '-gutter' });
  const ta = h('textarea', { id: idPrefix + '-json', class: 'json', spellcheck: 'false', wrap: 'off',
                             'aria-label': 'Unit definition JSON', autocomplete: 'off' });
  ta.value = initial || '';
  const errs = h('div', { class: 'json-errors', id: idPrefix + '-errors', 'aria-live': 'polite' });
  const wrap = h('div', { class: 'editor' }, h('div', { class: 'editor-box' }, gutter, ta), errs);
  let marked = new Map(); // line -> message
  function renderGutter() {
    const lines = ta.value.split('\n').length;
    clear(gutter);
    for (let i = 1; i <= lines; i++) {
      const ln = h('div', { class: marked.has(i) ? 'ln err' : 'ln', text: String(i) });
      if (marked.has(i)) ln.title = marked.get(i);
      gutter.appendChild(ln);
    }
    gutter.scrollTop = ta.scrollTop;
  }
  ta.addEventListener('input', () => { renderGutter(); });
  ta.addEventListener('scroll', () => { gutter.scrollTop = ta.scrollTop; });
  renderGutter();

  function select(loc) {
    ta.focus();
    ta.setSelectionRange(loc.start, loc.end);
    // Bring the line into view: textarea scrolls to the caret only for some engines.
    const lh = parseFloat(getComputedStyle(ta).lineHeight) || 18;
    ta.scrollTop = Math.max(0, (loc.firstLine - 3) * lh);
  }

  return {
    root: wrap, textarea: ta,
    get text() { return ta.value; },
    set text(v) { ta.value = v; marked = new Map(); clear(errs); renderGutter(); },
    clearErrors() { marked = new Map(); clear(errs); wrap.classList.remove('has-errors'); renderGutter(); },
    showProblem(status, p) {
      marked = new Map();
      clear(errs);
      wrap.classList.add('has-errors');
      const src = ta.value;
      const idx = indexPointers(src);
      errs.appendChild(h('div', { class: 'errhead' },
        h('strong', { text: (status ? status + ' ' : '') + ((p && p.title) || 'Error') }),
        p && p.detail ? h('p', { text: p.detail }) : null));
      const list = h('ul', { class: 'errlist', id: idPrefix + '-errlist' });
      const items = p && Array.isArray(p.errors) ? p.errors : [];
      for (const e of items) {
        const loc = locate(idx, src, e.pointer);
        const li = h('li', { class: 'err-item' },
          h('code', { class: 'pointer', text: e.pointer ? e.pointer : '(document)' }),
          h('span', { class: 'msg', text: ' ' + (e.message || '') }));
        if (loc) {
          const last = loc.lastLine - loc.firstLine > 5 ? loc.firstLine : loc.lastLine;
          for (let l = loc.firstLine; l <= last; l++) marked.set(l, (e.pointer || '') + ': ' + (e.message || ''));
          li.appendChild(h('button', { type: 'button', class: 'linkish', text: 'line ' + loc.firstLine + (loc.exact ? '' : ' (parent)'),
                                       onclick: () => select(loc) }));
        }
        list.appendChild(li);
      }
      // Not valid JSON: mark where our own parser stopped (the server names the byte offset).
      if (idx.errorOffset >= 0) {
        const line = src.slice(0, idx.errorOffset).split('\n').length;
        marked.set(line, 'JSON syntax error');
        const loc = { start: idx.errorOffset, end: Math.min(src.length, idx.errorOffset + 1), firstLine: line };
        list.appendChild(h('li', { class: 'err-item' }, h('span', { class: 'msg', text: 'JSON syntax error near ' }),
          h('button', { type: 'button', class: 'linkish', text: 'line ' + line, onclick: () => select(loc) })));
      }
      errs.appendChild(list);
      renderGutter();
      // Show the first marked line without taking the focus.
      if (marked.size) {
        const first = Math.min(...marked.keys());
        const lh = parseFloat(getComputedStyle(ta).lineHeight) || 18;
        ta.scrollTop = Math.max(0, (first - 3) * lh);
        gutter.scrollTop = ta.scrollTop;
      }
    },
  };
}

// ---- app state and routing ---------------------------------------------------------------
const state = { unitId: null, unit: null, unitBody: null, poll: null, jobId: null, view: null, seq: 0, scrollToJob: false };

function stopPolling() {
  if (state.poll) { clearTimeout(state.poll.timer); state.poll.stopped = true; state.poll = null; }
}

function parseRoute() {
  const hsh = location.hash.replace(/^#/, '') || '/';
  let m = /^\/units\/([^/]+)(?:\/jobs\/([^/]+))?$/.exec(hsh);
  if (m) return { name: 'unit', id: decodeURIComponent(m[1]), job: m[2] ? decodeURIComponent(m[2]) : null };
  if (hsh === '/new') return { name: 'new' };
  return { name: 'home' };
}

async function route() {
  const r = parseRoute();
  const main = $('#main');
  if (r.name === 'unit' && state.view === 'unit' && state.unitId === r.id) {
    // Same unit: keep the form and drawing, only switch the job panel.
    showJob(r.job);
    return;
  }
  stopPolling();
  clear(main);
  state.view = r.name;
  const seq = ++state.seq; // a later navigation makes this render stale
  if (r.name === 'unit') await renderUnitPage(main, r.id, r.job, seq);
  else await renderHome(main, r.name === 'new', seq);
}

// ---- home: units list + create -----------------------------------------------------------
async function renderHome(main, focusNew, seq) {
  state.unitId = null;
  const listSec = h('section', { class: 'card', id: 'units' }, h('h2', { text: 'Units' }));
  const body = h('div', { class: 'units-body' }, h('p', { class: 'muted', text: 'Loading units…' }));
  listSec.appendChild(body);
  const createSec = renderCreate();
  main.appendChild(h('div', { class: 'home-grid' }, listSec, createSec));
  if (focusNew) createSec.scrollIntoView();
  const res = await api.units();
  if (seq !== state.seq) return;
  clear(body);
  if (!res.ok) { body.appendChild(problemBox(res.status, res.body)); return; }
  const units = listOf(res.body, 'units');
  if (!units.length) {
    body.appendChild(h('p', { class: 'muted', text: 'No units stored yet. Create one from JSON on the right.' }));
    return;
  }
  const tb = h('tbody');
  for (const u of units) {
    tb.appendChild(h('tr', null,
      h('td', null, h('a', { href: '#/units/' + encodeURIComponent(u.id), text: u.name || '(unnamed)' })),
      h('td', { class: 'num', text: String(u.revision ?? '—') }),
      h('td', { text: fmtTime(u.updated_at || u.updated) }),
      h('td', { class: 'mono muted', text: String(u.id) })));
  }
  body.appendChild(h('table', { class: 'grid', id: 'units-table' },
    h('thead', null, h('tr', null, h('th', { text: 'Name' }), h('th', { class: 'num', text: 'Rev.' }),
      h('th', { text: 'Updated' }), h('th', { text: 'Id' }))), tb));
}

function renderCreate() {
  const ed = makeEditor('unit', '');
  const file = h('input', { type: 'file', id: 'unit-file', accept: '.json,application/json' });
  file.addEventListener('change', async () => {
    const f = file.files && file.files[0];
    if (!f) return;
    ed.text = await f.text();
    status.textContent = 'Loaded ' + f.name + ' (' + f.size + ' bytes).';
  });
  const status = h('span', { class: 'status-line', id: 'create-status', 'aria-live': 'polite' });
  const btn = h('button', { type: 'submit', id: 'create-unit', class: 'primary', text: 'Create unit' });
  const form = h('form', { id: 'create-form' },
    h('div', { class: 'row' },
      h('label', { for: 'unit-file', text: 'Upload .json ' }), file,
      h('button', { type: 'button', class: 'secondary', id: 'load-example', text: 'Insert example',
                    onclick: () => { ed.text = JSON.stringify(EXAMPLE_UNIT, null, 2); } }),
      h('button', { type: 'button', class: 'secondary', id: 'format-json', text: 'Format JSON',
                    onclick: () => {
                      try {
                        ed.text = JSON.stringify(JSON.parse(ed.text), null, 2);
                        status.textContent = '';
                      } catch (e) {
                        ed.showProblem(null, { title: 'Not valid JSON', detail: e.message });
                      }
                    } })),
    ed.root,
    h('div', { class: 'row' }, btn, status));
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    ed.clearErrors();
    if (!ed.text.trim()) { status.textContent = 'Paste a unit definition first.'; return; }
    btn.disabled = true;
    status.textContent = 'Sending…';
    const res = await api.createUnit(ed.text);
    btn.disabled = false;
    if (res.ok && res.body && res.body.id !== undefined) {
      status.textContent = 'Stored as unit ' + res.body.id + '.';
      location.hash = '#/units/' + encodeURIComponent(res.body.id);
      return;
    }
    status.textContent = 'Refused (' + res.status + ').';
    ed.showProblem(res.status, res.body);
  });
  return h('section', { class: 'card', id: 'create' },
    h('h2', { text: 'Create a unit' }),
    h('p', { class: 'muted', text: 'Paste a unit definition (API.md “Unit definition”, SI units) or upload a .json file. Field errors from the server appear beside the JSON, with the lines marked.' }),
    form);
}

// ---- unit page ---------------------------------------------------------------------------
async function renderUnitPage(main, id, jobId, seq) {
  state.unitId = id;
  const res = await api.unit(id);
  if (seq !== state.seq) return;
  if (!res.ok) {
    main.appendChild(h('section', { class: 'card' }, h('h2', { text: 'Unit ' + id }), problemBox(res.status, res.body),
      h('p', null, h('a', { href: '#/', text: '← all units' }))));
    state.view = 'error';
    return;
  }
  state.unitBody = res.body;
  const unit = unitOf(res.body);
  state.unit = unit;
  const rev = res.body.revision ?? unit.revision;

  main.appendChild(h('div', { class: 'crumbs' }, h('a', { href: '#/', text: 'Units' }), ' / ', h('span', { text: unit.name || String(id) })));
  main.appendChild(h('h1', { id: 'unit-title' }, h('span', { text: unit.name || '(unnamed unit)' }),
    h('span', { class: 'rev', text: ' revision ' + (rev ?? '?') })));

  const drawCard = h('section', { class: 'card drawing-card' }, h('h2', { text: 'Unit' }));
  try {
    drawCard.appendChild(drawUnit(unit));
  } catch (e) {
    drawCard.appendChild(h('p', { class: 'problem', text: 'Could not draw the unit: ' + e.message }));
  }
  const dataCard = h('section', { class: 'card' }, h('h2', { text: 'Key data' }), keyData(unit, res.body));
  dataCard.appendChild(componentsTable(unit));
  dataCard.appendChild(revisionEditor(id, unit));

  const formCard = h('section', { class: 'card', id: 'analysis' }, h('h2', { text: 'New analysis' }), analysisForm(id, unit));
  const jobsCard = h('section', { class: 'card', id: 'jobs' }, h('h2', { text: 'Jobs' }), h('div', { id: 'jobs-body' }));
  const jobCard = h('section', { class: 'card', id: 'job' });

  main.appendChild(h('div', { class: 'unit-grid' }, drawCard, h('div', { class: 'side' }, dataCard)));
  main.appendChild(h('div', { class: 'unit-grid2' }, formCard, jobsCard));
  main.appendChild(jobCard);
  refreshJobs();
  showJob(jobId);
}

function keyData(unit, body) {
  const secs = shaftSections(unit);
  const L = secs.length ? secs[secs.length - 1].z1 : 0;
  const m = massSummary(unit);
  let elements = 0;
  for (const s of secs) elements += typeof s.elements === 'number' ? s.elements : 1;
  const rows = [
    ['Rated speed', unit.rated_speed_rpm !== undefined ? fmtNum(unit.rated_speed_rpm) + ' rpm (' + fmtNum(unit.rated_speed_rpm / 60, 4) + ' Hz)' : '—'],
    ['Shaft', fmtLen(L) + ', ' + secs.length + ' section' + (secs.length === 1 ? '' : 's') + ', ' + elements + ' elements, ' + ((unit.shaft && unit.shaft.theory) || 'timoshenko')],
    ['Shaft mass', fmtMass(m.shaft) + (m.shaft === 0 ? ' (massless shaft)' : '')],
    ['Rigid bodies', (unit.rigid_bodies || []).length + ', ' + fmtMass(m.bodies)],
    ['Total rotating mass', fmtMass(m.total)],
    ['Bearings', String((unit.bearings || []).length)],
  ];
  if (unit.generator) {
    const g = unit.generator;
    const mp = g.magnetic_pull;
    rows.push(['Generator', 'hub z ' + fmtLen(g.hub_z ?? 0) + ', rim ' + fmtLen(g.rim_height ?? 0) +
      (g.air_gap !== undefined ? ', air gap ' + fmtLen(g.air_gap) : '') +
      (mp && mp.k_radial !== undefined ? ', k_radial ' + fmtNum(mp.k_radial) + ' N/m' : '')]);
  }
  if (unit.turbine) {
    const t = unit.turbine;
    rows.push(['Turbine', 'z ' + fmtLen(t.z ?? 0) + (t.radius !== undefined ? ', R ' + fmtLen(t.radius) : '') +
      (t.clearance !== undefined ? ', clearance ' + fmtLen(t.clearance) : '')]);
  }
  if (body && (body.updated_at || body.created_at)) rows.push(['Updated', fmtTime(body.updated_at || body.created_at)]);
  return h('table', { class: 'kv', id: 'key-data' }, h('tbody', null,
    rows.map(([k, v]) => h('tr', null, h('th', { text: k }), h('td', { text: v })))));
}

function componentsTable(unit) {
  const tb = h('tbody');
  (unit.rigid_bodies || []).forEach((b, i) => tb.appendChild(h('tr', null,
    h('td', { text: b.name || 'rigid body ' + (i + 1) }), h('td', { text: 'rigid body' }),
    h('td', { class: 'num', text: fmtNum(b.z) }), h('td', { text: fmtMass(b.mass || 0) + ', Jp ' + fmtNum(b.Jp) + ', Jt ' + fmtNum(b.Jt) + ' kg·m²' }))));
  (unit.bearings || []).forEach((b, i) => {
    let d = '';
    if (Array.isArray(b.k)) d = 'kxx ' + fmtNum(b.k[0] && b.k[0][0]) + ', kyy ' + fmtNum(b.k[1] && b.k[1][1]) + ' N/m';
    else if (Array.isArray(b.speed_table)) d = 'speed table, ' + b.speed_table.length + ' rows';
    else if (b.geometry) d = (b.geometry.type || 'fluid-film') + ' geometry';
    tb.appendChild(h('tr', null, h('td', { text: b.name || 'bearing ' + (i + 1) }), h('td', { text: 'bearing' }),
      h('td', { class: 'num', text: fmtNum(b.z) }), h('td', { text: d })));
  });
  return h('details', { class: 'components' }, h('summary', { text: 'Components' }),
    h('table', { class: 'grid' }, h('thead', null, h('tr', null, h('th', { text: 'Name' }), h('th', { text: 'Kind' }),
      h('th', { class: 'num', text: 'z (m)' }), h('th', { text: 'Data' }))), tb));
}

function revisionEditor(id, unit) {
  const clean = Object.assign({}, unit);
  for (const k of ['id', 'revision', 'latest_revision', 'created_at', 'updated_at']) delete clean[k];
  const ed = makeEditor('rev', JSON.stringify(clean, null, 2));
  const status = h('span', { class: 'status-line', 'aria-live': 'polite' });
  const save = h('button', { type: 'button', class: 'secondary', text: 'Store as new revision' });
  save.addEventListener('click', async () => {
    ed.clearErrors();
    save.disabled = true;
    const res = await api.updateUnit(id, ed.text);
    save.disabled = false;
    if (res.ok) { state.view = null; route(); return; }
    status.textContent = 'Refused (' + res.status + ').';
    ed.showProblem(res.status, res.body);
  });
  const del = h('button', { type: 'button', class: 'danger', text: 'Delete unit' });
  del.addEventListener('click', async () => {
    if (!window.confirm('Delete this unit with all its jobs and results?')) return;
    const res = await api.deleteUnit(id);
    if (res.ok) location.hash = '#/';
    else status.textContent = 'Delete failed: ' + problemText(res.body);
  });
  return h('details', { class: 'revise' }, h('summary', { text: 'Edit (new revision) / delete' }),
    ed.root, h('div', { class: 'row' }, save, del, status));
}

// ---- analysis form -----------------------------------------------------------------------
function numField(id, label, value, unitText, attrs) {
  return h('label', { class: 'field', for: id }, h('span', { class: 'flabel', text: label }),
    h('input', Object.assign({ id, name: id, type: 'number', value: String(value), step: 'any' }, attrs || {})),
    unitText ? h('span', { class: 'funit', text: unitText }) : null);
}

function analysisForm(unitId, unit) {
  const rated = typeof unit.rated_speed_rpm === 'number' && unit.rated_speed_rpm > 0 ? unit.rated_speed_rpm : 1000;
  const top = Math.ceil(2 * rated / 10) * 10;
  const type = h('select', { id: 'an-type', name: 'type' },
    h('option', { value: 'campbell', text: 'Campbell diagram' }),
    h('option', { value: 'modal', text: 'Modal analysis at one speed' }),
    h('option', { value: 'unbalance_response', text: 'Unbalance response' }));
  const fsModal = h('fieldset', { class: 'params', 'data-type': 'modal' }, h('legend', { text: 'Modal' }),
    numField('md-speed', 'Speed', rated, 'rpm', { min: 0 }),
    numField('md-modes', 'Modes', 8, '', { min: 1, max: 100, step: 1 }));
  const fsCamp = h('fieldset', { class: 'params', 'data-type': 'campbell' }, h('legend', { text: 'Campbell' }),
    numField('cb-from', 'From', 0, 'rpm', { min: 0 }),
    numField('cb-to', 'To', top, 'rpm', { min: 0 }),
    numField('cb-steps', 'Steps', 41, 'points', { min: 2, max: 1001, step: 1 }),
    numField('cb-modes', 'Modes', 6, '', { min: 1, max: 100, step: 1 }),
    h('label', { class: 'field', for: 'cb-orders' }, h('span', { class: 'flabel', text: 'Orders' }),
      h('input', { id: 'cb-orders', type: 'text', value: '1', inputmode: 'decimal' }),
      h('span', { class: 'funit', text: '× speed, comma-separated' })));
  const fsUnb = h('fieldset', { class: 'params', 'data-type': 'unbalance_response' }, h('legend', { text: 'Unbalance response' }),
    numField('ur-from', 'From', 0, 'rpm', { min: 0 }),
    numField('ur-to', 'To', top, 'rpm', { min: 0 }),
    numField('ur-steps', 'Steps', 101, 'points', { min: 2, max: 1001, step: 1 }));
  const sets = [fsModal, fsCamp, fsUnb];
  const sync = () => { for (const f of sets) f.hidden = f.dataset.type !== type.value; };
  type.addEventListener('change', sync);
  sync();
  const msg = h('div', { id: 'analysis-errors', 'aria-live': 'polite' });
  const btn = h('button', { type: 'submit', class: 'primary', id: 'start-analysis', text: 'Start analysis' });
  const form = h('form', { id: 'analysis-form', novalidate: true },
    h('label', { class: 'field', for: 'an-type' }, h('span', { class: 'flabel', text: 'Type' }), type),
    fsModal, fsCamp, fsUnb, h('div', { class: 'row' }, btn), msg);
  const val = (id) => Number($('#' + id, form).value);
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    clear(msg);
    for (const i of form.querySelectorAll('.invalid')) i.classList.remove('invalid');
    let req;
    if (type.value === 'modal') {
      req = { type: 'modal', speed_rpm: val('md-speed'), modes: val('md-modes') };
    } else if (type.value === 'campbell') {
      const orders = $('#cb-orders', form).value.split(/[,\s]+/).filter((s) => s !== '').map(Number);
      req = { type: 'campbell', speed_rpm: { from: val('cb-from'), to: val('cb-to'), steps: val('cb-steps') },
              modes: val('cb-modes'), orders };
    } else {
      req = { type: 'unbalance_response', speed_rpm: { from: val('ur-from'), to: val('ur-to'), steps: val('ur-steps') } };
    }
    btn.disabled = true;
    const res = await api.startAnalysis(unitId, req);
    btn.disabled = false;
    if (res.ok && res.body && res.body.id !== undefined) {
      state.scrollToJob = true;
      location.hash = '#/units/' + encodeURIComponent(unitId) + '/jobs/' + encodeURIComponent(res.body.id);
      refreshJobs();
      return;
    }
    markRequestErrors(form, type.value, res.body);
    msg.appendChild(problemBox(res.status, res.body));
  });
  return form;
}

// Mark the input a request error pointer names (/speed_rpm/to -> cb-to, ...).
function markRequestErrors(form, type, p) {
  if (!p || !Array.isArray(p.errors)) return;
  const map = {
    modal: { '/speed_rpm': 'md-speed', '/modes': 'md-modes' },
    campbell: { '/speed_rpm/from': 'cb-from', '/speed_rpm/to': 'cb-to', '/speed_rpm/steps': 'cb-steps',
                '/modes': 'cb-modes', '/orders': 'cb-orders' },
    unbalance_response: { '/speed_rpm/from': 'ur-from', '/speed_rpm/to': 'ur-to', '/speed_rpm/steps': 'ur-steps' },
  }[type] || {};
  for (const e of p.errors) {
    let ptr = e.pointer || '';
    while (ptr && !map[ptr]) ptr = ptr.slice(0, ptr.lastIndexOf('/'));
    if (map[ptr]) { const i = $('#' + map[ptr], form); if (i) { i.classList.add('invalid'); i.title = e.message || ''; } }
  }
}

// ---- jobs list ---------------------------------------------------------------------------
async function refreshJobs() {
  const body = $('#jobs-body');
  if (!body || !state.unitId) return;
  const unitId = state.unitId;
  const res = await api.jobs(unitId);
  if (state.unitId !== unitId || !document.body.contains(body)) return;
  clear(body);
  if (!res.ok) { body.appendChild(problemBox(res.status, res.body)); return; }
  const jobs = listOf(res.body, 'jobs');
  if (!jobs.length) { body.appendChild(h('p', { class: 'muted', text: 'No analyses yet.' })); return; }
  jobs.sort((a, b) => String(b.created_at || '').localeCompare(String(a.created_at || '')) || (Number(b.id) - Number(a.id)));
  const tb = h('tbody');
  for (const j of jobs) {
    const tr = h('tr', { class: String(j.id) === String(state.jobId) ? 'current' : null },
      h('td', null, h('a', { href: '#/units/' + encodeURIComponent(unitId) + '/jobs/' + encodeURIComponent(j.id), text: String(j.id) })),
      h('td', { text: j.type || '' }),
      h('td', null, h('span', { class: 'badge s-' + (j.status || 'unknown'), text: j.status || '' })),
      h('td', { class: 'num', text: typeof j.progress === 'number' ? Math.round(j.progress * 100) + ' %' : '' }),
      h('td', { class: 'num', text: j.unit_revision !== undefined ? String(j.unit_revision) : '' }),
      h('td', { text: fmtTime(j.created_at) }));
    tb.appendChild(tr);
  }
  body.appendChild(h('table', { class: 'grid', id: 'jobs-table' }, h('thead', null, h('tr', null,
    h('th', { text: 'Job' }), h('th', { text: 'Type' }), h('th', { text: 'Status' }), h('th', { class: 'num', text: 'Progress' }),
    h('th', { class: 'num', text: 'Rev.' }), h('th', { text: 'Created' }))), tb));
}

// ---- one job: progress, cancel, plots, tables, downloads ----------------------------------
const TERMINAL = new Set(['succeeded', 'failed', 'cancelled']);

function showJob(jid) {
  stopPolling();
  state.jobId = jid;
  for (const tr of document.querySelectorAll('#jobs-table tbody tr')) {
    const a = tr.querySelector('a');
    tr.classList.toggle('current', !!a && a.textContent === String(jid));
  }
  const card = $('#job');
  if (!card) return;
  clear(card);
  if (!jid) { card.hidden = true; return; }
  card.hidden = false;
  const title = h('h2', { id: 'job-title', text: 'Job ' + jid });
  const prog = h('progress', { id: 'job-progress', max: '1', value: '0', 'aria-label': 'Job progress' });
  const pct = h('span', { id: 'job-percent', class: 'num', text: '0 %' });
  const status = h('span', { id: 'job-status', class: 'badge', text: '…' });
  const cancel = h('button', { type: 'button', id: 'job-cancel', class: 'danger', text: 'Cancel', disabled: true });
  const meta = h('div', { class: 'job-meta muted', id: 'job-meta' });
  const out = h('div', { id: 'job-output' });
  card.append(title, h('div', { class: 'row progress-row' }, status, prog, pct, cancel), meta, out);
  if (state.scrollToJob) {
    state.scrollToJob = false;
    card.scrollIntoView({ block: 'start' });
  }
  const poll = { stopped: false, timer: null, last: null };
  state.poll = poll;

  cancel.addEventListener('click', async () => {
    cancel.disabled = true;
    const res = await api.cancelJob(jid);
    if (!res.ok) out.prepend(problemBox(res.status, res.body));
    if (!poll.stopped) { clearTimeout(poll.timer); tick(); }
  });

  async function tick() {
    if (poll.stopped) return;
    const res = await api.job(jid);
    if (poll.stopped) return;
    if (!res.ok) {
      clear(out);
      out.appendChild(problemBox(res.status, res.body));
      return;
    }
    const j = res.body;
    title.textContent = 'Job ' + jid + ' — ' + (j.type || 'analysis');
    const p = typeof j.progress === 'number' ? Math.min(1, Math.max(0, j.progress)) : 0;
    prog.value = j.status === 'succeeded' ? 1 : p;
    pct.textContent = Math.round(prog.value * 100) + ' %';
    status.textContent = j.status || '?';
    status.className = 'badge s-' + (j.status || 'unknown');
    cancel.disabled = !(j.status === 'queued' || j.status === 'running');
    meta.textContent = 'unit revision ' + (j.unit_revision ?? '?') + ' · created ' + fmtTime(j.created_at) +
      (j.started_at ? ' · started ' + fmtTime(j.started_at) : '') + (j.finished_at ? ' · finished ' + fmtTime(j.finished_at) : '');
    if (poll.last !== j.status) { poll.last = j.status; refreshJobs(); }
    if (!TERMINAL.has(j.status)) { poll.timer = setTimeout(tick, 300); return; }
    card.dataset.status = j.status;
    if (j.status === 'succeeded') await showResult(out, j);
    else if (j.status === 'failed') { clear(out); out.appendChild(problemBox(null, j.error || { title: 'Job failed' })); }
    else { clear(out); out.appendChild(h('p', { class: 'muted', text: 'The job was cancelled.' })); }
  }
  tick();
}

function plotFigure(jid, name, label) {
  const src = jobUrl(jid, '/plots/' + name + '.svg');
  const img = h('img', { src, alt: label + ' (job ' + jid + ')', 'data-plot': name, class: 'plot', decoding: 'async' });
  const dl = h('a', { href: src, download: 'job-' + jid + '-' + name + '.svg', text: 'SVG' });
  const zoom = h('a', { href: src, target: '_blank', rel: 'noopener', class: 'zoom', title: 'Open full size' }, img);
  const fig = h('figure', { class: 'plot-fig', id: 'plot-' + name }, zoom, h('figcaption', null, h('span', { text: label + ' ' }), dl));
  img.addEventListener('error', async () => {
    fig.classList.add('broken');
    // Say why: the plot route answers with a problem document.
    const why = fig.querySelector('.why') || fig.appendChild(h('p', { class: 'why muted' }));
    try {
      const res = await fetch(img.src, { headers: { Accept: 'application/problem+json' } });
      const p = await res.json();
      why.textContent = res.status + ' ' + problemText(p);
    } catch (e) {
      why.textContent = 'the plot could not be loaded';
    }
  });
  return { fig, img, dl, zoom };
}

const PLOT_LABELS = { campbell: 'Campbell diagram', stability: 'Stability (damping ratio vs speed)', 'root-locus': 'Root locus',
                      'mode-shape': 'Mode shape', response: 'Unbalance response', 'response-log': 'Unbalance response (log scale)',
                      'bearing-forces': 'Bearing forces' };

async function showResult(out, job) {
  clear(out);
  const jid = job.id;
  const type = job.type;
  const res = await api.result(jid);
  if (!res.ok) { out.appendChild(problemBox(res.status, res.body)); return; }
  const r = res.body || {};
  const plots = h('div', { class: 'plots', id: 'plots' });
  const tables = h('div', { class: 'results', id: 'results' });
  const downloads = h('p', { class: 'downloads', id: 'downloads' }, h('span', { text: 'Download: ' }),
    h('a', { href: jobUrl(jid, '/result'), download: 'job-' + jid + '.json', text: 'result JSON' }), ' · ',
    h('a', { href: jobUrl(jid, '/result?format=csv'), download: 'job-' + jid + '.csv', text: 'CSV' }));
  for (const name of PLOTS[type] || []) {
    const label = PLOT_LABELS[name] || name;
    if (name === 'mode-shape') {
      const modes = Array.isArray(r.modes) ? r.modes : [];
      const sel = h('select', { id: 'mode-select', 'aria-label': 'Mode' });
      (modes.length ? modes : [{ index: 1 }]).forEach((m, i) => {
        const idx = m.index || i + 1;
        sel.appendChild(h('option', { value: String(idx), text: 'mode ' + idx + (m.freq_hz !== undefined ? ' — ' + fmtNum(m.freq_hz, 4) + ' Hz' + (m.whirl ? ', ' + m.whirl : '') : '') }));
      });
      const f = plotFigure(jid, 'mode-shape', label);
      const setMode = () => {
        const src = jobUrl(jid, '/plots/mode-shape.svg?mode=' + encodeURIComponent(sel.value));
        f.fig.classList.remove('broken');
        f.img.src = src;
        f.dl.href = src;
        f.zoom.href = src;
        f.dl.setAttribute('download', 'job-' + jid + '-mode-' + sel.value + '.svg');
      };
      sel.addEventListener('change', setMode);
      setMode();
      f.fig.querySelector('figcaption').appendChild(h('label', { class: 'inline' }, ' ', sel));
      plots.appendChild(f.fig);
    } else {
      plots.appendChild(plotFigure(jid, name, label).fig);
    }
    downloads.append(' · ', h('a', { href: jobUrl(jid, '/plots/' + name + '.svg'), download: 'job-' + jid + '-' + name + '.svg', text: name + '.svg' }));
  }
  if (type === 'modal') tables.appendChild(modalTable(r));
  else if (type === 'campbell') tables.appendChild(criticalTable(r));
  else tables.appendChild(genericTable(r));
  out.append(plots, tables, downloads);
}

function table(id, caption, cols, rows) {
  const t = h('table', { class: 'grid', id });
  if (caption) t.appendChild(h('caption', { text: caption }));
  t.appendChild(h('thead', null, h('tr', null, cols.map((c) => h('th', { class: c.num ? 'num' : null, text: c.label })))));
  const tb = h('tbody');
  for (const row of rows) tb.appendChild(h('tr', null, cols.map((c) => h('td', { class: c.num ? 'num' : null, text: c.fmt ? c.fmt(row[c.key], row) : String(row[c.key] ?? '—') }))));
  t.appendChild(tb);
  return t;
}

// Damping of an undamped model comes out at round-off level (1e-14); show it as zero.
function fmtDamping(v) {
  return typeof v === 'number' && Math.abs(v) < 1e-9 ? '≈ 0' : fmtNum(v, 4);
}

function modalTable(r) {
  const modes = Array.isArray(r.modes) ? r.modes : [];
  const cap = 'Modes at ' + fmtNum(r.speed_rpm) + ' rpm — ' + (r.stable === false ? 'UNSTABLE' : 'stable');
  const wrap = h('div', null, table('modes-table', cap, [
    { key: 'index', label: 'Mode', num: true },
    { key: 'freq_hz', label: 'f (Hz)', num: true, fmt: (v) => fmtNum(v, 5) },
    { key: 'freq_rpm', label: 'f (rpm)', num: true, fmt: (v) => fmtNum(v, 5) },
    { key: 'natural_freq_hz', label: 'f_n (Hz)', num: true, fmt: (v) => fmtNum(v, 5) },
    { key: 'damping_ratio', label: 'ζ', num: true, fmt: fmtDamping },
    { key: 'log_decrement', label: 'log. dec.', num: true, fmt: fmtDamping },
    { key: 'whirl', label: 'Whirl' },
    { key: 'whirl_ratio', label: 'Whirl ratio', num: true, fmt: (v) => fmtNum(v, 3) },
  ], modes));
  if (Array.isArray(r.overdamped) && r.overdamped.length) {
    wrap.appendChild(table('overdamped-table', 'Overdamped roots', [
      { key: 'sigma', label: 'σ (1/s)', num: true, fmt: (v) => fmtNum(v) },
      { key: 'natural_freq_hz', label: 'f_n (Hz)', num: true, fmt: (v) => fmtNum(v) },
      { key: 'damping_ratio', label: 'ζ', num: true, fmt: (v) => fmtNum(v, 4) },
    ], r.overdamped));
  }
  return wrap;
}

function criticalTable(r) {
  const cs = Array.isArray(r.critical_speeds) ? r.critical_speeds.slice() : [];
  // By speed; crossings at the same speed (a forward/backward pair) by mode.
  cs.sort((a, b) => {
    const d = (a.speed_rpm ?? 0) - (b.speed_rpm ?? 0);
    return Math.abs(d) > 1e-9 * Math.max(1, Math.abs(a.speed_rpm ?? 0)) ? d : (a.mode ?? 0) - (b.mode ?? 0);
  });
  const sp = Array.isArray(r.speed_rpm) ? r.speed_rpm : [];
  const cap = 'Critical speeds' + (sp.length ? ' in ' + fmtNum(sp[0]) + '–' + fmtNum(sp[sp.length - 1]) + ' rpm' : '') +
    (cs.length ? '' : ': none in the range');
  return table('critical-speeds', cap, [
    { key: 'order', label: 'Order', num: true, fmt: (v) => fmtNum(v, 3) + '×' },
    { key: 'mode', label: 'Mode', num: true },
    { key: 'whirl', label: 'Whirl' },
    { key: 'speed_rpm', label: 'Speed (rpm)', num: true, fmt: (v) => fmtNum(v, 5) },
    { key: 'freq_hz', label: 'f (Hz)', num: true, fmt: (v) => fmtNum(v, 5) },
  ], cs);
}

// unbalance_response (its shape is set by the api layer, not by API.md): for every record
// of the result's lists (points, bearings, ...) tabulate the peak over the speed sweep of
// each per-speed series (amplitudes, forces; phases skipped). The full data is in the
// JSON/CSV downloads.
function genericTable(r) {
  const wrap = h('div');
  const speeds = Array.isArray(r && r.speed_rpm) ? r.speed_rpm : [];
  const n = speeds.length;
  const rows = [];
  const walk = (obj, pathStr, list, name) => {
    for (const [k, v] of Object.entries(obj)) {
      const p = pathStr ? pathStr + '.' + k : k;
      if (/phase/i.test(k)) continue;
      if (Array.isArray(v) && n > 1 && v.length === n && v.some((x) => typeof x === 'number')) {
        let best = -Infinity, at = null;
        v.forEach((x, i) => { if (typeof x === 'number' && Math.abs(x) > best) { best = Math.abs(x); at = speeds[i]; } });
        rows.push({ list, name, quantity: p, peak: best, at });
      } else if (v && typeof v === 'object' && !Array.isArray(v) && p.split('.').length < 3) {
        walk(v, p, list, name);
      }
    }
  };
  for (const [k, v] of Object.entries(r || {})) {
    if (!Array.isArray(v)) continue;
    v.forEach((o, i) => {
      if (o && typeof o === 'object' && !Array.isArray(o)) walk(o, '', k, o.name || o.label || o.component || String(i + 1));
    });
  }
  // One table per set, a row per component, a column per quantity: "peak @ speed".
  const sets = new Map();
  for (const r0 of rows) {
    if (!sets.has(r0.list)) sets.set(r0.list, { quantities: [], comps: new Map() });
    const st = sets.get(r0.list);
    if (!st.quantities.includes(r0.quantity)) st.quantities.push(r0.quantity);
    if (!st.comps.has(r0.name)) st.comps.set(r0.name, { name: r0.name });
    st.comps.get(r0.name)[r0.quantity] = r0;
  }
  for (const [list, st] of sets) {
    const cols = [{ key: 'name', label: 'Component' }].concat(st.quantities.map((q) => ({
      key: q, label: 'peak ' + q, num: true,
      fmt: (c) => (c ? fmtNum(c.peak, 4) + ' @ ' + fmtNum(c.at, 5) + ' rpm' : '—') })));
    wrap.appendChild(table('response-' + list, list.replace(/_/g, ' ') + ': peaks over ' + fmtNum(speeds[0]) + '–' +
      fmtNum(speeds[n - 1]) + ' rpm (SI: m, N)', cols, [...st.comps.values()]));
  }
  if (rows.length && rows.every((x) => x.peak === 0)) {
    wrap.appendChild(h('p', { class: 'muted', text: 'All amplitudes are zero: no rigid body of this unit carries an unbalance (rigid_bodies[].unbalance.eccentricity).' }));
  }
  if (!rows.length) {
    wrap.appendChild(h('p', { class: 'muted', text: 'See the plots and the JSON/CSV downloads for the full result.' }));
  }
  return wrap;
}

// ---- start -------------------------------------------------------------------------------
async function health() {
  const el = $('#health');
  try {
    const res = await fetch('/healthz');
    el.textContent = res.ok ? 'server ok' : 'server ' + res.status;
    el.className = 'health ' + (res.ok ? 'ok' : 'bad');
  } catch (e) {
    el.textContent = 'server unreachable';
    el.className = 'health bad';
  }
}

window.addEventListener('hashchange', route);
health();
route();
