// web/app.js — the hydrorotor dashboard: units list, unit page with drawing and key data,
// unit creation with field errors beside the JSON, analyses with progress, plots, tables
// and downloads. Plain ES modules, no build step. Under the server's CSP
// (default-src 'self'): no inline code or styles; every user string goes in via textContent.

import { api, listOf, jobUrl, PLOTS, RECORD_TYPES, loadCatalog } from './api.js';
import { drawUnit, massSummary, shaftSections, fmtLen, fmtMass, drawGenerator, drawTurbine, drawBearing, fmtForce } from './unit-drawing.js';
import { measurementsCard } from './measurements.js';
import { reportControl } from './report.js';
import { indexPointers, locate } from './json-locate.js';
import { h, $, clear, fmtNum, fmtTime, unitOf, problemText, problemBox, table } from './ui.js';
import { ANALYSES, resultTables, PLOT_LABELS_MORE, setMeasurementOptions } from './analyses.js';
import { supportData, supportCount, unbalanceSupportTables, modeSupportTable } from './supports.js';
import { SOURCE_TYPES, SOURCE_TEXT, bearingInfo, sourceControl, selectedSource, jobSource, staleHint, campbellComparison, coefficientPlots } from './bearings.js';

// ---- example unit (docs/benchmarks.md §3.1, Jeffcott rotor) -----------------------------------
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
  await loadCatalog(); // the analyses and their plots (GET /api/v1/analyses)
  if (r.name === 'unit') await renderUnitPage(main, r.id, r.job, seq);
  else await renderHome(main, r.name === 'new', seq);
}

// ---- home: units list + create -----------------------------------------------------------
async function renderHome(main, focusNew, seq) {
  state.unitId = null;
  const listSec = h('section', { class: 'card', id: 'units' }, h('h2', { text: 'Stored units' }));
  const body = h('div', { class: 'units-body' }, h('p', { class: 'muted', text: 'Loading units…' }));
  listSec.appendChild(body);
  const createSec = renderCreate();
  main.appendChild(h('h1', { text: 'Units' }));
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
    h('p', { class: 'muted', text: 'Paste a unit definition (docs/API.md “Unit definition”, SI units) or upload a .json file. Field errors from the server appear beside the JSON, with the lines marked.' }),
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
  dataCard.appendChild(reportControl(id));

  const formCard = h('section', { class: 'card', id: 'analysis' }, h('h2', { text: 'New analysis' }), analysisForm(id, unit));
  const jobsCard = h('section', { class: 'card', id: 'jobs' }, h('h2', { text: 'Jobs' }), h('div', { id: 'jobs-body', tabindex: '0', role: 'region', 'aria-label': 'Jobs' }));
  const jobCard = h('section', { class: 'card', id: 'job' });

  main.appendChild(h('div', { class: 'unit-grid' }, drawCard, h('div', { class: 'side' }, dataCard)));
  const panels = componentPanels(unit, id);
  if (panels) main.appendChild(panels);
  main.appendChild(h('div', { class: 'unit-grid2' }, formCard, jobsCard));
  main.appendChild(jobCard);
  const form = $('#analysis-form', formCard);
  main.appendChild(measurementsCard(id, unit, {
    onList: (list) => setMeasurementOptions(form, list),
    onAnalyse: (type, mid) => {
      const t = $('#an-type', form);
      t.value = type;
      t.dispatchEvent(new Event('change'));
      const fs = form.querySelector(`fieldset[data-type="${type}"]`);
      const s = fs && fs.querySelector('select.meas-select');
      if (s) s.value = String(mid);
      formCard.scrollIntoView({ block: 'start' });
    },
  }));
  refreshJobs();
  showJob(jobId);
}

// ---- component panels: generator, turbine, geometry bearings (issues 4-6) -----------------
function kvTable(id, rows) {
  return h('table', { class: 'kv', id }, h('tbody', null,
    rows.filter(Boolean).map(([k, v]) => h('tr', null, h('th', { text: k }), h('td', { text: v })))));
}
const lenOr = (v) => (typeof v === 'number' ? fmtLen(v) : '—');

function generatorPanel(g) {
  const mp = g.magnetic_pull || {};
  const se = g.stator_eccentricity || {};
  const h0 = g.rim_height, l = g.rim_offset ?? 0;
  const pctGap = (v) => (typeof v === 'number' && g.air_gap > 0 ? ' (' + fmtNum(100 * v / g.air_gap, 3) + ' % of ΔR)' : '');
  const sem = Math.hypot(se.x || 0, se.y || 0);
  return h('section', { class: 'card panel', id: 'generator-panel' }, h('h2', { text: 'Generator' }), h('div', { class: 'panel-split' }, drawGenerator(g),
    kvTable('generator-data', [
      ['Hub z', lenOr(g.hub_z)],
      ['Rim height h', lenOr(h0)],
      ['Rim offset l', lenOr(l) + (h0 > 0 ? ' (l/h = ' + fmtNum(l / h0, 3) + ')' : '') + ', below the hub when > 0'],
      ['Air gap ΔR', lenOr(g.air_gap)],
      ['Magnetic pull', (mp.model || 'none') + (mp.law ? ', ' + mp.law + ' law' : '')],
      mp.k_radial !== undefined ? ['k radial / tangential', fmtNum(mp.k_radial) + ' / ' + fmtNum(mp.k_tangential ?? 0) + ' N/m'] : null,
      mp.stator_bore_radius !== undefined ? ['Machine data', 'bore ' + lenOr(mp.stator_bore_radius) + ', A ' + fmtNum(mp.linear_current_density) + ' A/m, ' + (mp.pole_pairs ?? '?') + ' pole pairs'] : null,
      ['Stator eccentricity', 'x ' + lenOr(se.x ?? 0) + ', y ' + lenOr(se.y ?? 0) + pctGap(sem)],
    ])));
}

function turbinePanel(t) {
  const f = t.lateral_force || {};
  const fm = Math.hypot(f.x || 0, f.y || 0);
  return h('section', { class: 'card panel', id: 'turbine-panel' }, h('h2', { text: 'Turbine' }), h('div', { class: 'panel-split' }, drawTurbine(t),
    kvTable('turbine-data', [
      ['z', lenOr(t.z)],
      ['Runner radius R', lenOr(t.radius)],
      ['Clearance δ', lenOr(t.clearance)],
      ['Contact stiffness kC', t.contact_stiffness !== undefined ? fmtNum(t.contact_stiffness) + ' N/m' : '—'],
      ['Friction μ', t.friction !== undefined ? fmtNum(t.friction) : '—'],
      ['Lateral force', fm > 0 ? fmtForce(fm) + ' (x ' + fmtForce(f.x || 0) + ', y ' + fmtForce(f.y || 0) + ')' : 'none'],
      t.blades !== undefined ? ['Blades', String(t.blades)] : null,
    ])));
}

// The typed coefficients beside a geometry (used with "bearings": "typed").
function typedText(b) {
  const d = (m) => (Array.isArray(m) && Array.isArray(m[0]) && Array.isArray(m[1]) ? fmtNum(m[0][0], 3) + ' / ' + fmtNum(m[1][1], 3) : '?');
  if (Array.isArray(b.k)) return 'kxx / kyy ' + d(b.k) + ' N/m' + (Array.isArray(b.c) ? ', cxx / cyy ' + d(b.c) + ' N·s/m' : '');
  if (Array.isArray(b.speed_table)) return 'speed table, ' + b.speed_table.length + ' rows';
  return 'none (computed only)';
}

function bearingPanel(bs, unitId, unit) {
  const slots = new Map(); // bearing name -> where its coefficient plot goes
  const items = bs.map((b) => {
    const g = b.geometry || {};
    const ld = g.load || {};
    const tp = g.type === 'tilting_pad';
    const sub = h('div', { class: 'bearing-item' }, h('h3', { text: b.name + ' — ' + (tp ? 'tilting-pad' : 'plain') + ' bearing' }),
      h('div', { class: 'bearing-row' }, drawBearing(b), kvTable('bearing-data-' + String(b.name).replace(/[^A-Za-z0-9_-]/g, '_'), [
        ['Type', tp ? 'tilting pad' : 'plain' + (g.model ? ' (' + g.model + ')' : '')],
        ['z', lenOr(b.z)],
        ['Diameter × length', lenOr(g.diameter) + ' × ' + lenOr(g.length)],
        ['Radial clearance', lenOr(g.radial_clearance) + (g.diameter > 0 && g.radial_clearance > 0 ? ' (ψ = ' + fmtNum(2 * g.radial_clearance / g.diameter, 3) + ')' : '')],
        tp ? ['Pads', (g.pads ?? '?') + ' × ' + fmtNum(g.pad_arc_deg) + '°, pivot offset ' + fmtNum(g.pivot_offset) + ', first pivot ' + fmtNum(g.first_pivot_deg ?? 0) + '°'] : null,
        tp ? ['Preload', fmtNum(g.preload ?? 0)] : null,
        g.grooves ? ['Grooves', g.grooves.count + ' × ' + fmtNum(g.grooves.arc_deg) + '°'] : null,
        ['Viscosity', g.viscosity !== undefined ? fmtNum(g.viscosity) + ' Pa·s' : '—'],
        ['Load', ld.from === 'static'
          // "load": {"from": "static"}: the bearing's reaction in the rotor's stationary point
          ? 'from the rotor\'s static solution at each speed' + (ld.min_force !== undefined ? ', at least ' + fmtForce(ld.min_force) : '')
          : ld.force !== undefined ? fmtForce(ld.force) + ' at ' + fmtNum(ld.direction_deg ?? 0) + '°' +
          (ld.speed_exponent ? ', ∝ (Ω/' + fmtNum(ld.at_speed_rpm) + ' rpm)^' + fmtNum(ld.speed_exponent) : ', constant') : '—'],
        b.support ? ['Support', supportData(b)] : null,
        ['Typed coefficients', typedText(b)],
      ])));
    const slot = h('div', { class: 'coef-slot', 'data-bearing': b.name });
    slots.set(b.name, slot);
    sub.appendChild(slot);
    return sub;
  });
  const info = bearingInfo(unit);
  const hooks = {
    onJobs: () => refreshJobs(),
    jobHref: (jid) => '#/units/' + encodeURIComponent(unitId) + '/jobs/' + encodeURIComponent(jid),
    revision: state.unitBody ? state.unitBody.revision : undefined,
  };
  return h('section', { class: 'card panel', id: 'bearing-panel' }, h('h2', { text: 'Bearings with geometry' }),
    h('p', { class: 'muted', text: 'Analyses compute the coefficients from the geometry at every speed, or use the typed ones beside it when asked (“Bearing coefficients: typed” in the analysis form).' }),
    coefficientPlots(unitId, unit, slots, hooks),
    h('div', { class: items.length === 1 ? 'bearing-items single' : 'bearing-items' }, items),
    campbellComparison(unitId, unit, info, hooks));
}

function componentPanels(unit, unitId) {
  const parts = [];
  try {
    if (unit.generator && typeof unit.generator === 'object') parts.push(generatorPanel(unit.generator));
    if (unit.turbine && typeof unit.turbine === 'object') parts.push(turbinePanel(unit.turbine));
    const gb = (unit.bearings || []).filter((b) => b && b.geometry);
    if (gb.length) parts.push(bearingPanel(gb, unitId, unit));
  } catch (e) {
    parts.push(h('p', { class: 'problem', text: 'Could not draw the components: ' + e.message }));
  }
  return parts.length ? h('div', { class: 'panels', id: 'component-panels' }, parts) : null;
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
    ['Bearings', String((unit.bearings || []).length) + (supportCount(unit) ? ', ' + supportCount(unit) + ' on flexible supports' : '')],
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
    if (Array.isArray(b.c)) d += ', cxx ' + fmtNum(b.c[0] && b.c[0][0]) + ', cyy ' + fmtNum(b.c[1] && b.c[1][1]) + ' N·s/m';
    tb.appendChild(h('tr', null, h('td', { text: b.name || 'bearing ' + (i + 1) }), h('td', { text: 'bearing' }),
      h('td', { class: 'num', text: fmtNum(b.z) }), h('td', { text: d })));
    // its support (bracket) in the row below: between the bearing and ground
    const sd = supportData(b);
    if (sd) {
      tb.appendChild(h('tr', { class: 'support-row', 'data-support': b.name || 'bearing ' + (i + 1) },
        h('td', { class: 'sub', text: '↳ support' }), h('td', { text: 'bearing support' }),
        h('td', { class: 'num', text: fmtNum(b.z) }), h('td', { text: sd })));
    }
  });
  return h('details', { class: 'components', open: supportCount(unit) > 0 }, h('summary', { text: 'Components' }),
    h('table', { class: 'grid', id: 'components-table' }, h('thead', null, h('tr', null, h('th', { text: 'Name' }), h('th', { text: 'Kind' }),
      h('th', { class: 'num', text: 'z (m)' }), h('th', { text: 'Data' }))), tb));
}

function revisionEditor(id, unit) {
  const clean = Object.assign({}, unit);
  for (const k of ['id', 'revision', 'latest_revision', 'created_at', 'updated_at']) delete clean[k];
  const ed = makeEditor('rev', JSON.stringify(clean, null, 2));
  const status = h('span', { class: 'status-line', 'aria-live': 'polite' });
  const save = h('button', { type: 'button', class: 'secondary', id: 'save-revision', text: 'Store as new revision' });
  save.addEventListener('click', async () => {
    ed.clearErrors();
    save.disabled = true;
    const res = await api.updateUnit(id, ed.text);
    save.disabled = false;
    if (res.ok) { state.view = null; route(); return; }
    status.textContent = 'Refused (' + res.status + ').';
    ed.showProblem(res.status, res.body);
  });
  const del = h('button', { type: 'button', class: 'danger', id: 'delete-unit', text: 'Delete unit' });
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

function selectField(f) {
  const s = h('select', { id: f.id, name: f.id, class: f.cls || null, 'data-optional': f.optional ? '1' : null,
                          'data-ref': f.ref ? '1' : null });
  const opts = typeof f.options === 'function' ? f.options() : f.options;
  for (const [v, t] of opts) s.appendChild(h('option', { value: v, text: t }));
  if (f.value !== undefined && opts.some(([v]) => v === f.value)) s.value = f.value;
  return h('label', { class: 'field', for: f.id }, h('span', { class: 'flabel', text: f.label }), s,
    f.unitText ? h('span', { class: 'funit', text: f.unitText }) : null);
}

// A group of checkboxes (one per option, ids f.id + '-' + value) in one row.
function checksField(f) {
  const on = new Set(f.value || []);
  const boxes = f.options.map(([v, t]) => h('label', { class: 'check', for: f.id + '-' + v },
    h('input', { type: 'checkbox', id: f.id + '-' + v, name: f.id, value: v, checked: on.has(v) }), ' ' + t));
  return h('div', { class: 'field checks', id: f.id, role: 'group', 'aria-label': f.label },
    h('span', { class: 'flabel', text: f.label }), h('span', { class: 'check-list' }, boxes),
    f.unitText ? h('span', { class: 'funit', text: f.unitText }) : null);
}

// A multiple select (measurement sets): several rows tall.
function multiField(f) {
  const s = h('select', { id: f.id, name: f.id, class: f.cls || null, multiple: true, size: String(f.size || 5) });
  return h('label', { class: 'field', for: f.id }, h('span', { class: 'flabel', text: f.label }), s,
    f.unitText ? h('span', { class: 'funit', text: f.unitText }) : null);
}

function fieldOf(f) {
  if (f.kind === 'select') return selectField(f);
  if (f.kind === 'checks') return checksField(f);
  if (f.kind === 'multi') return multiField(f);
  if (f.kind === 'text') {
    const dl = f.list ? h('datalist', { id: f.id + '-list' }, f.list.map((v) => h('option', { value: v }))) : null;
    return h('label', { class: 'field', for: f.id }, h('span', { class: 'flabel', text: f.label }),
      h('input', { id: f.id, name: f.id, type: 'text', value: f.value, inputmode: f.list ? null : 'decimal', list: dl ? f.id + '-list' : null,
                   class: f.wide ? 'wide' : null, spellcheck: 'false', autocomplete: 'off' }),
      f.unitText ? h('span', { class: 'funit', text: f.unitText }) : null, dl);
  }
  return numField(f.id, f.label, f.value, f.unitText, f.attrs);
}

// The form offers every analysis of analyses.js, grouped; one fieldset per type, shown when
// that type is selected. Request error pointers mark the input they name.
function analysisForm(unitId, unit) {
  const rated = typeof unit.rated_speed_rpm === 'number' && unit.rated_speed_rpm > 0 ? unit.rated_speed_rpm : 1000;
  const top = Math.ceil(2 * rated / 10) * 10;
  const bearings = (unit.bearings || []).map((b, i) => b.name || 'bearing ' + (i + 1));
  const geomBearings = (unit.bearings || []).filter((b) => b.geometry).map((b) => b.name);
  const ctx = { unit, rated, top, bearings, geomBearings };
  const info = bearingInfo(unit);
  const type = h('select', { id: 'an-type', name: 'type' });
  const groups = new Map();
  for (const a of ANALYSES) {
    if (!groups.has(a.group)) { groups.set(a.group, h('optgroup', { label: a.group })); type.appendChild(groups.get(a.group)); }
    groups.get(a.group).appendChild(h('option', { value: a.type, text: a.label }));
  }
  const sets = [];
  const fieldMaps = {};
  for (const a of ANALYSES) {
    const fields = a.fields(ctx);
    fieldMaps[a.type] = {};
    for (const f of fields) if (f.key) fieldMaps[a.type][f.key] = f.id;
    if (info.hasGeometry && SOURCE_TYPES.has(a.type)) fieldMaps[a.type]['/bearings'] = 'an-bearings';
    const fs = h('fieldset', { class: 'params', 'data-type': a.type }, h('legend', { text: a.label }), fields.map(fieldOf));
    if (RECORD_TYPES.has(a.type)) fs.appendChild(h('p', { class: 'hint muted', text: 'Runs on a stored measurement of this unit (see Measurements below).' }));
    if (a.hint) fs.appendChild(h('p', { class: 'hint muted', text: a.hint }));
    sets.push({ a, fs });
  }
  const form = h('form', { id: 'analysis-form', novalidate: true });
  const get = (id, kind) => {
    const i = $('#' + id, form);
    if (!i) return kind === 'str' ? '' : kind === 'list' ? [] : NaN;
    // 'list': the checked boxes of a checks group, or the chosen options of a multiple select
    if (kind === 'list') {
      if (i.tagName === 'SELECT') return [...i.selectedOptions].map((o) => o.value);
      return [...i.querySelectorAll('input[type="checkbox"]')].filter((c) => c.checked).map((c) => c.value);
    }
    if (i.type === 'checkbox') return kind === 'str' ? (i.checked ? i.value : '') : (i.checked ? 1 : 0);
    return kind === 'str' ? i.value : Number(i.value);
  };
  // "Bearing coefficients: computed | typed" for the analyses that build the unit's model
  const srcCtl = info.hasGeometry ? sourceControl(info) : null;
  const sync = () => {
    if (srcCtl) srcCtl.hidden = !SOURCE_TYPES.has(type.value);
    for (const { a, fs } of sets) {
      fs.hidden = a.type !== type.value;
      for (const [id, cond] of Object.entries(a.when || {})) {
        const lab = $('#' + id, fs);
        const box = lab && (lab.closest('label') || lab.closest('.field'));
        if (box) box.hidden = !cond(get);
      }
    }
  };
  type.addEventListener('change', sync);
  form.addEventListener('change', sync);
  const msg = h('div', { id: 'analysis-errors', 'aria-live': 'polite' });
  const btn = h('button', { type: 'submit', class: 'primary', id: 'start-analysis', text: 'Start analysis' });
  form.append(h('label', { class: 'field', for: 'an-type' }, h('span', { class: 'flabel', text: 'Type' }), type), ...(srcCtl ? [srcCtl] : []),
    ...sets.map((x) => x.fs), h('div', { class: 'row' }, btn), msg);
  sync();
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    clear(msg);
    for (const i of form.querySelectorAll('.invalid')) i.classList.remove('invalid');
    const def = ANALYSES.find((a) => a.type === type.value);
    const req = def.build(get, ctx);
    if (srcCtl && !srcCtl.hidden) req.bearings = selectedSource(form);
    btn.disabled = true;
    const res = await api.startAnalysis(unitId, req);
    btn.disabled = false;
    if (res.ok && res.body && res.body.id !== undefined) {
      state.scrollToJob = true;
      location.hash = '#/units/' + encodeURIComponent(unitId) + '/jobs/' + encodeURIComponent(res.body.id);
      refreshJobs();
      return;
    }
    markRequestErrors(form, fieldMaps[type.value] || {}, res.body);
    const box = problemBox(res.status, res.body);
    const hint = srcCtl && !srcCtl.hidden ? staleHint(res.body, info) : null;
    if (hint) box.appendChild(hint);
    msg.appendChild(box);
  });
  return form;
}

// Mark the input a request error pointer names (/speed_rpm/to -> cb-to, ...), walking up the
// pointer to the nearest field.
function markRequestErrors(form, map, p) {
  if (!p || !Array.isArray(p.errors)) return;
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
  const binfo = bearingInfo(state.unit);
  for (const j of jobs) {
    const src = jobSource(j, binfo); // the bearing coefficients the job's stored request asked for
    const tr = h('tr', { class: String(j.id) === String(state.jobId) ? 'current' : null },
      h('td', null, h('a', { href: '#/units/' + encodeURIComponent(unitId) + '/jobs/' + encodeURIComponent(j.id), text: String(j.id) })),
      h('td', { text: (j.type || '') + (j.request && j.request.measurement_id !== undefined ? ' · measurement #' + j.request.measurement_id : '') +
        (j.request && Array.isArray(j.request.measurement_ids) ? ' · measurements ' + j.request.measurement_ids.map((m) => '#' + m).join(', ') : '') },
        src ? h('span', { class: 'bsrc bsrc-' + src, text: src === 'typed' ? 'typed bearings' : 'computed bearings', title: SOURCE_TEXT[src] }) : null),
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
  delete card.dataset.status; // set again when this job reaches a terminal state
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
      (j.started_at ? ' · started ' + fmtTime(j.started_at) : '') + (j.finished_at ? ' · finished ' + fmtTime(j.finished_at) : '') +
      (jobSource(j, bearingInfo(state.unit)) ? ' · ' + SOURCE_TEXT[jobSource(j, bearingInfo(state.unit))] : ''); // from the stored request
    if (poll.last !== j.status) { poll.last = j.status; refreshJobs(); }
    if (!TERMINAL.has(j.status)) { poll.timer = setTimeout(tick, 300); return; }
    card.dataset.status = j.status;
    if (j.status === 'succeeded') await showResult(out, j);
    else if (j.status === 'failed') { clear(out); out.appendChild(problemBox(null, j.error || { title: 'Job failed' })); }
    else { clear(out); out.appendChild(h('p', { class: 'muted', text: 'The job was cancelled.' })); }
  }
  tick();
}

// Point a plot figure at its SVG with query q ('' or '?fmax_hz=5&...'); the download follows.
function setPlotSrc(f, jid, name, q, suffix) {
  const src = jobUrl(jid, '/plots/' + name + '.svg' + q);
  f.fig.classList.remove('broken');
  f.img.src = src;
  f.dl.href = src;
  f.zoom.href = src;
  f.dl.setAttribute('download', 'job-' + jid + '-' + name + (suffix ? '-' + suffix : '') + '.svg');
}

// Campbell: the top of the frequency axis (?fmax_hz=); stability, damping map: zeta or delta.
function plotControls(f, jid, name) {
  const cap = f.fig.querySelector('figcaption');
  if (name === 'campbell') {
    const id = 'fmax-' + name;
    const inp = h('input', { id, type: 'number', min: '0', step: 'any', inputmode: 'decimal', class: 'fmax' });
    inp.addEventListener('change', () => {
      const v = Number(inp.value);
      setPlotSrc(f, jid, name, inp.value !== '' && v > 0 ? '?fmax_hz=' + encodeURIComponent(inp.value) : '', inp.value ? 'to-' + inp.value + 'hz' : '');
    });
    cap.append(' ', h('label', { class: 'inline', for: id, text: 'frequency axis up to (Hz) ' }), inp);
  } else if (name === 'stability' || name === 'root-locus') {
    const id = 'damping-' + name;
    const sel = h('select', { id }, h('option', { value: 'ratio', text: 'damping ratio ζ' }), h('option', { value: 'log_decrement', text: 'log decrement δ' }));
    sel.addEventListener('change', () => setPlotSrc(f, jid, name, sel.value === 'ratio' ? '' : '?damping=log_decrement', sel.value === 'ratio' ? '' : 'logdec'));
    cap.append(' ', h('label', { class: 'inline', for: id, text: 'axis ' }), sel);
  }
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

const PLOT_LABELS = { campbell: 'Campbell diagram', stability: 'Stability (damping vs speed)', 'root-locus': 'Damping vs natural frequency',
                      's-plane': 'Root locus (s-plane)', 'mode-orbits': 'Mode orbits (3-D view)',
                      'mode-shape': 'Mode shape', response: 'Unbalance response', 'response-log': 'Unbalance response (log scale)',
                      'bearing-forces': 'Bearing forces', 'support-response': 'Support response (brackets)',
                      'support-forces': 'Support forces to ground vs bearing forces' };

async function showResult(out, job) {
  clear(out);
  const jid = job.id;
  const type = job.type;
  const res = await api.result(jid);
  if (!res.ok) { out.appendChild(problemBox(res.status, res.body)); return; }
  const r = res.body || {};
  const plots = h('div', { class: 'plots', id: 'plots' });
  // a scroll container on a phone: focusable so the keyboard can scroll it (style.css)
  const tables = h('div', { class: 'results', id: 'results', tabindex: '0', role: 'region', 'aria-label': 'Result tables' });
  const downloads = h('p', { class: 'downloads', id: 'downloads' }, h('span', { text: 'Download: ' }),
    h('a', { href: jobUrl(jid, '/result'), download: 'job-' + jid + '.json', text: 'result JSON' }), ' · ',
    h('a', { href: jobUrl(jid, '/result?format=csv'), download: 'job-' + jid + '.csv', text: 'CSV' }));
  let names = PLOTS[type] || [];
  // a sweep of two parameters leads with the stability map
  // a one-parameter sweep has its lines only (no stability map: api/plot/sweep.c)
  if (type === 'sweep') names = Array.isArray(r.parameters) && r.parameters.length === 2 ? ['stability-map', 'sweep-lines'] : ['sweep-lines'];
  // the support plots exist only for a unit with bearing supports (422 otherwise)
  if (type === 'unbalance_response' && !(Array.isArray(r.supports) && r.supports.length)) names = names.filter((n) => !n.startsWith('support-'));
  const late = []; // tables that go below the type's main table
  const modeFigs = []; // mode-shape and mode-orbits follow one mode selector
  for (const name of names) {
    const label = PLOT_LABELS[name] || PLOT_LABELS_MORE[name] || name;
    if (name === 'mode-orbits' && modeFigs.length) {
      const f = plotFigure(jid, name, label);
      modeFigs.push([f, name]);
      const sel = $('#mode-select', plots);
      const set = () => setPlotSrc(f, jid, name, '?mode=' + encodeURIComponent(sel.value), 'mode-' + sel.value);
      sel.addEventListener('change', set);
      set();
      plots.appendChild(f.fig);
    } else if (name === 'mode-shape') {
      const modes = Array.isArray(r.modes) ? r.modes : [];
      const sel = h('select', { id: 'mode-select', 'aria-label': 'Mode' });
      (modes.length ? modes : [{ index: 1 }]).forEach((m, i) => {
        const idx = m.index || i + 1;
        sel.appendChild(h('option', { value: String(idx), text: 'mode ' + idx + (m.freq_hz !== undefined ? ' — ' + fmtNum(m.freq_hz, 4) + ' Hz' + (m.whirl ? ', ' + m.whirl : '') : '') }));
      });
      const f = plotFigure(jid, 'mode-shape', label);
      modeFigs.push([f, name]);
      const setMode = () => {
        const src = jobUrl(jid, '/plots/mode-shape.svg?mode=' + encodeURIComponent(sel.value));
        f.fig.classList.remove('broken');
        f.img.src = src;
        f.dl.href = src;
        f.zoom.href = src;
        f.dl.setAttribute('download', 'job-' + jid + '-mode-' + sel.value + '.svg');
      };
      // bearing supports: the selected mode's support motion below its shape
      const supSlot = h('div', { class: 'mode-supports-slot' });
      const setSupports = () => {
        clear(supSlot);
        const t = modeSupportTable(r, sel.value);
        if (t) supSlot.appendChild(t);
      };
      sel.addEventListener('change', setMode);
      sel.addEventListener('change', setSupports);
      setMode();
      setSupports();
      f.fig.querySelector('figcaption').appendChild(h('label', { class: 'inline' }, ' ', sel));
      plots.appendChild(f.fig);
      late.push(supSlot); // after the modes table
    } else if (type === 'bearing_coefficients' && (name === 'bearing-coefficients' || name === 'bearing-layout') &&
               Array.isArray(r.bearings) && r.bearings.length > 1) {
      // one bearing at a time: ?mode=N is the N-th bearing of the result
      const sel = h('select', { id: 'bearing-select-' + name, 'aria-label': 'Bearing' },
        r.bearings.map((b, i) => h('option', { value: String(i + 1), text: b.name || 'bearing ' + (i + 1) })));
      const f = plotFigure(jid, name, label);
      const setBearing = () => {
        const src = jobUrl(jid, '/plots/' + name + '.svg?mode=' + encodeURIComponent(sel.value));
        f.fig.classList.remove('broken');
        f.img.src = src;
        f.dl.href = src;
        f.zoom.href = src;
        f.dl.setAttribute('download', 'job-' + jid + '-' + name + '-' + sel.value + '.svg');
      };
      sel.addEventListener('change', setBearing);
      setBearing();
      f.fig.querySelector('figcaption').appendChild(h('label', { class: 'inline' }, ' ', sel));
      plots.appendChild(f.fig);
    } else {
      const f = plotFigure(jid, name, label);
      if (type === 'campbell') plotControls(f, jid, name);
      plots.appendChild(f.fig);
    }
    downloads.append(' · ', h('a', { href: jobUrl(jid, '/plots/' + name + '.svg'), download: 'job-' + jid + '-' + name + '.svg', text: name + '.svg' }));
  }
  // the run-up ramp is a request member; the transient table names it beside the speed
  const rq = job.request || {};
  const more = resultTables(type, type === 'transient' && r.speed_end_rpm === undefined && typeof rq.speed_end_rpm === 'number'
    ? Object.assign({}, r, { speed_end_rpm: rq.speed_end_rpm }) : r);
  if (type === 'modal') tables.appendChild(modalTable(r));
  else if (type === 'campbell') tables.appendChild(criticalTable(r));
  else if (more) {
    tables.appendChild(more);
    // static: the eigenvalues of the linearization at the stationary point
    if (type === 'static' && Array.isArray(r.modes) && r.modes.length) tables.appendChild(modalTable(r));
  } else tables.appendChild(genericTable(r));
  if (type === 'unbalance_response') {
    const st = unbalanceSupportTables(r);
    if (st) tables.appendChild(st);
  }
  for (const x of late) tables.appendChild(x);
  if (!names.length) plots.appendChild(h('p', { class: 'muted', text: 'This analysis has no plots: see the table and the downloads.' }));
  out.append(plots, tables, downloads);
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
    { key: 'damping_ratio', label: 'ζ', num: true, fmt: (v) => (typeof v === 'number' ? fmtNum(v, 3) : '—') },
    // API 684: amplification factor 1/(2ζ); below 2.5 the crossing is "critically damped"
    { key: 'amplification_factor', label: 'AF', num: true, fmt: (v) => (typeof v === 'number' ? fmtNum(v, 3) : '—') },
    { key: 'critically_damped', label: 'API 684', fmt: (v) => (v === true ? 'critically damped (AF < 2.5)' : v === false ? 'margin applies' : '—') },
  ], cs);
}

// unbalance_response (its shape is set by the api layer, not by docs/API.md): for every record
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
    if (!Array.isArray(v) || k === 'supports') continue; // bearing supports: their own tables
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
