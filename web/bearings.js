// web/bearings.js — where a unit's bearing coefficients come from (issue 6). A bearing with a
// geometry may also carry typed coefficients (k, c, m or speed_table); every analysis request
// on a unit chooses with "bearings": "computed" (the default: from the geometry at each
// speed) or "typed" (the typed values beside the geometry; 422 with pointer /bearings when a
// geometry bearing has none). Here: the source control of the analysis form, the source a
// job used (read from its stored request), and the bearing panel's "Campbell: typed vs
// computed" comparison (two Campbell jobs over one speed range, SVGs side by side).

import { api, jobUrl, SOURCE_TYPES } from './api.js';
import { h, clear, fmtNum, problemBox } from './ui.js';

// SOURCE_TYPES (from the server's catalog, web/api.js): the analysis types whose request
// takes "bearings".
export { SOURCE_TYPES };

const hasTyped = (b) => Array.isArray(b.k) || Array.isArray(b.speed_table);

// { hasGeometry, typedOk, missing: [names of geometry bearings without typed values] }
export function bearingInfo(unit) {
  const geo = [];
  (unit && Array.isArray(unit.bearings) ? unit.bearings : []).forEach((b, i) => {
    if (b && b.geometry) geo.push({ b, name: b.name || 'bearing ' + (i + 1) });
  });
  const missing = geo.filter((x) => !hasTyped(x.b)).map((x) => x.name);
  return { hasGeometry: geo.length > 0, typedOk: geo.length > 0 && missing.length === 0, missing, names: geo.map((x) => x.name) };
}

export function typedTooltip(info) {
  return info.typedOk ? 'Use the k, c (m) typed beside each geometry instead of computing them'
    : 'No typed coefficients (k or speed_table beside the geometry) for: ' + info.missing.join(', ');
}

// Two radio buttons "computed from geometry | typed" (ids an-bearings-computed/-typed in the
// group #an-bearings); typed is disabled, with the reason as tooltip, when values are missing.
export function sourceControl(info) {
  const opt = (v, text, disabled, title) => h('label', { class: 'check' + (disabled ? ' disabled' : ''), for: 'an-bearings-' + v, title },
    h('input', { type: 'radio', name: 'an-bearings', id: 'an-bearings-' + v, value: v, checked: v === 'computed', disabled }), ' ' + text);
  return h('div', { class: 'field checks bearing-source', id: 'an-bearings', role: 'radiogroup', 'aria-label': 'Bearing coefficients' },
    h('span', { class: 'flabel', text: 'Bearing coefficients' }),
    h('span', { class: 'check-list' },
      opt('computed', 'computed from geometry', false, 'Coefficients from the fluid film at every speed (request "bearings": "computed")'),
      opt('typed', 'typed', !info.typedOk, typedTooltip(info))),
    info.typedOk ? null : h('span', { class: 'funit', text: 'typed: not available, no typed k, c beside the geometry of ' + info.missing.join(', ') }));
}

export function selectedSource(root) {
  const r = root.querySelector('input[name="an-bearings"]:checked');
  return r ? r.value : 'computed';
}

// 'typed' | 'computed' | null: the source a job used, from its stored request (an absent
// member is the default, computed, when the unit has geometry bearings).
export function jobSource(job, info) {
  if (!job) return null;
  const rq = job.request || {};
  if (rq.bearings === 'typed' || rq.bearings === 'computed') return rq.bearings;
  return info && info.hasGeometry && SOURCE_TYPES.has(job.type) ? 'computed' : null;
}

// A 422 on /bearings although this page saw typed values everywhere: the stored unit has
// changed since (analyses run on its latest revision), so say so.
export function staleHint(p, info) {
  const onSource = p && Array.isArray(p.errors) && p.errors.some((e) => e.pointer === '/bearings');
  return onSource && info.typedOk
    ? h('p', { class: 'muted stale-hint', text: 'This page shows typed coefficients for every geometry bearing, so the unit has probably been revised since it was loaded (analyses run on the latest revision): reload the page.' })
    : null;
}

export const SOURCE_TEXT = { typed: 'typed bearing coefficients', computed: 'bearings computed from geometry' };

// ---- Campbell: typed vs computed ----------------------------------------------------------
const TERMINAL = new Set(['succeeded', 'failed', 'cancelled']);
const SIDES = [
  { key: 'typed', title: 'Typed coefficients', sub: 'k, c beside each geometry ("bearings": "typed")' },
  { key: 'computed', title: 'Computed from geometry', sub: 'fluid film at every speed ("bearings": "computed")' },
];

function field(id, label, value, unitText, attrs, type) {
  const t = type || 'number';
  return h('label', { class: 'field', for: id }, h('span', { class: 'flabel', text: label }),
    h('input', Object.assign({ id, name: id, type: t, value: String(value), step: t === 'number' ? 'any' : null }, attrs || {})),
    unitText ? h('span', { class: 'funit', text: unitText }) : null);
}

// Critical speeds by speed (a forward/backward pair at one speed by mode).
function sortedCriticals(r) {
  const cs = Array.isArray(r && r.critical_speeds) ? r.critical_speeds.filter((c) => typeof c.speed_rpm === 'number') : [];
  return cs.sort((a, b) => (a.speed_rpm - b.speed_rpm) || ((a.mode ?? 0) - (b.mode ?? 0)));
}

// The comparison block of the bearing panel. hooks.onJobs() refreshes the page's job list;
// hooks.jobHref(jid) links a job.
export function campbellComparison(unitId, unit, info, hooks) {
  const rated = typeof unit.rated_speed_rpm === 'number' && unit.rated_speed_rpm > 0 ? unit.rated_speed_rpm : 1000;
  const top = Math.ceil(2.4 * rated / 10) * 10;
  const inputs = {
    '/speed_rpm/from': field('cmp-from', 'From', 0, 'rpm', { min: 0 }),
    '/speed_rpm/to': field('cmp-to', 'To', top, 'rpm', { min: 0 }),
    '/speed_rpm/steps': field('cmp-steps', 'Steps', 41, 'points', { min: 2, max: 1001, step: 1 }),
    '/modes': field('cmp-modes', 'Modes', 6, '', { min: 1, max: 100, step: 1 }),
    '/orders': field('cmp-orders', 'Orders', '1', '× speed, comma-separated', { inputmode: 'decimal', spellcheck: 'false' }, 'text'),
  };
  const val = (id) => form.querySelector('#' + id);
  const btn = h('button', { type: 'submit', class: 'primary', id: 'cmp-run', text: 'Compare', disabled: !info.typedOk,
                            title: info.typedOk ? 'Submit both Campbell jobs' : typedTooltip(info) });
  const status = h('span', { class: 'status-line', id: 'cmp-status', 'aria-live': 'polite',
                             text: info.typedOk ? '' : 'Needs typed coefficients beside every geometry (missing: ' + info.missing.join(', ') + ').' });
  const progress = h('div', { class: 'cmp-progress', id: 'cmp-progress' });
  const errors = h('div', { id: 'cmp-errors', 'aria-live': 'polite' });
  const summary = h('div', { id: 'cmp-summary' });
  const plots = h('div', { class: 'compare-plots', id: 'cmp-plots' });
  const form = h('form', { id: 'cmp-form', class: 'cmp-form', novalidate: true },
    h('div', { class: 'cmp-fields' }, Object.values(inputs)), h('div', { class: 'row' }, btn, status));
  const root = h('div', { class: 'compare', id: 'bearing-compare' },
    h('h3', { text: 'Campbell: typed vs computed coefficients' }),
    h('p', { class: 'muted', text: 'Two Campbell jobs over the same speed range: one with the coefficients typed beside each geometry, one with the coefficients computed from the geometry at every speed.' }),
    form, progress, errors, summary, plots);

  let run = 0; // a newer comparison makes an older one's polling stop
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    const my = ++run;
    clear(progress); clear(errors); clear(summary); clear(plots);
    for (const i of form.querySelectorAll('.invalid')) { i.classList.remove('invalid'); i.removeAttribute('title'); }
    const base = { type: 'campbell',
      speed_rpm: { from: Number(val('cmp-from').value), to: Number(val('cmp-to').value), steps: Number(val('cmp-steps').value) },
      modes: Number(val('cmp-modes').value),
      orders: val('cmp-orders').value.split(/[,\s]+/).filter((s) => s !== '').map(Number) };
    btn.disabled = true;
    root.dataset.state = 'submitting';
    status.textContent = 'Submitting…';
    const jobs = [];
    for (const side of SIDES) {
      const res = await api.startAnalysis(unitId, Object.assign({}, base, { bearings: side.key }));
      if (my !== run) return;
      if (!(res.ok && res.body && res.body.id !== undefined)) {
        showRefusal(side, res);
        break; // typed goes first: its usual refusal (no typed values) leaves no job behind
      }
      jobs.push({ side, id: res.body.id, job: res.body });
    }
    if (jobs.length && hooks && hooks.onJobs) hooks.onJobs();
    if (jobs.length < SIDES.length) {
      status.textContent = jobs.length ? 'Only the ' + jobs[0].side.key + ' job was accepted.' : 'Refused.';
      btn.disabled = false;
      if (!jobs.length) return;
    }
    const bars = jobs.map((j) => {
      const prog = h('progress', { max: '1', value: '0', id: 'cmp-progress-' + j.side.key, 'aria-label': j.side.title + ' progress' });
      const pct = h('span', { class: 'num', text: '0 %' });
      const badge = h('span', { class: 'badge s-queued', text: 'queued' });
      progress.appendChild(h('div', { class: 'row progress-row' }, h('span', { class: 'cmp-side', text: j.side.title }), badge, prog, pct,
        h('a', { href: hooks && hooks.jobHref ? hooks.jobHref(j.id) : '#', text: 'job ' + j.id })));
      return { prog, pct, badge };
    });
    root.dataset.state = 'running';
    status.textContent = 'Running ' + jobs.length + ' Campbell job' + (jobs.length === 1 ? '' : 's') + '…';
    // poll until both are terminal (or the page moved on)
    for (;;) {
      if (my !== run || !document.body.contains(root)) return;
      let done = 0;
      for (let k = 0; k < jobs.length; k++) {
        const j = jobs[k];
        if (!TERMINAL.has(j.job.status)) {
          const res = await api.job(j.id);
          if (res.ok && res.body) j.job = res.body;
        }
        const p = j.job.status === 'succeeded' ? 1 : Math.min(1, Math.max(0, Number(j.job.progress) || 0));
        bars[k].prog.value = p;
        bars[k].pct.textContent = Math.round(p * 100) + ' %';
        bars[k].badge.textContent = j.job.status || '?';
        bars[k].badge.className = 'badge s-' + (j.job.status || 'unknown');
        if (TERMINAL.has(j.job.status)) done++;
      }
      if (done === jobs.length) break;
      await new Promise((r) => setTimeout(r, 300));
    }
    if (hooks && hooks.onJobs) hooks.onJobs();
    const results = [];
    for (const j of jobs) {
      let r = null;
      if (j.job.status === 'succeeded') {
        const res = await api.result(j.id);
        if (res.ok) r = res.body || {};
        else errors.appendChild(sideProblem(j.side, res.status, res.body));
      } else if (j.job.status === 'failed') {
        errors.appendChild(sideProblem(j.side, null, j.job.error || { title: 'Job failed' }));
      } else {
        errors.appendChild(h('p', { class: 'muted', text: j.side.title + ': job ' + j.id + ' was cancelled.' }));
      }
      results.push({ j, r });
      if (r) plots.appendChild(figure(j, r));
    }
    if (my !== run) return;
    const both = results.filter((x) => x.r);
    if (both.length === 2) summary.appendChild(compareTable(both));
    root.dataset.state = both.length === jobs.length && jobs.length === 2 ? 'done' : 'failed';
    status.textContent = both.length === 2 ? 'Done.' : 'Finished with errors.';
    btn.disabled = false;

    function showRefusal(side, res) {
      root.dataset.state = 'refused';
      errors.appendChild(sideProblem(side, res.status, res.body));
      // mark the comparison's own inputs a pointer names (/speed_rpm/to, /modes, ...)
      for (const e of (res.body && Array.isArray(res.body.errors) ? res.body.errors : [])) {
        let ptr = e.pointer || '';
        while (ptr && !inputs[ptr]) ptr = ptr.slice(0, ptr.lastIndexOf('/'));
        const inp = inputs[ptr] && inputs[ptr].querySelector('input');
        if (inp) { inp.classList.add('invalid'); inp.title = e.message || ''; }
      }
    }
  });

  function sideProblem(side, st, p) {
    const box = problemBox(st, p);
    const hint = staleHint(p, info);
    if (hint) box.appendChild(hint);
    box.classList.add('cmp-problem');
    box.dataset.side = side.key;
    box.prepend(h('div', { class: 'cmp-side', text: side.title + ' (' + side.key + ')' }));
    return box;
  }

  function figure(j, r) {
    const src = jobUrl(j.id, '/plots/campbell.svg');
    const img = h('img', { src, alt: 'Campbell diagram, ' + j.side.title.toLowerCase() + ' (job ' + j.id + ')', class: 'plot',
                           'data-plot': 'campbell', 'data-source': j.side.key, decoding: 'async' });
    const cs = sortedCriticals(r).slice(0, 4);
    const crit = cs.length
      ? h('ol', { class: 'crit-list', id: 'cmp-crit-' + j.side.key }, cs.map((c) => h('li', { text: fmtNum(c.speed_rpm, 5) + ' rpm — ' +
          fmtNum(c.order, 3) + '×, mode ' + (c.mode ?? '?') + (c.whirl ? ', ' + c.whirl : '') + (typeof c.freq_hz === 'number' ? ', ' + fmtNum(c.freq_hz, 4) + ' Hz' : '') })))
      : h('p', { class: 'muted crit-list', id: 'cmp-crit-' + j.side.key, text: 'No critical speed in the range.' });
    return h('figure', { class: 'plot-fig', id: 'cmp-' + j.side.key },
      h('a', { href: src, target: '_blank', rel: 'noopener', class: 'zoom', title: 'Open full size' }, img),
      h('figcaption', null,
        h('strong', { text: j.side.title }), h('span', { text: ' — ' + j.side.sub + ', job ' + j.id + ' · ' }),
        h('a', { href: src, download: 'job-' + j.id + '-campbell-' + j.side.key + '.svg', text: 'SVG' }),
        h('div', { class: 'crit-head', text: cs.length ? 'First critical speeds:' : '' }), crit));
  }

  // The lowest critical speeds of each side, rank by rank, with the computed one's deviation.
  function compareTable(both) {
    const t = both.find((x) => x.j.side.key === 'typed'), c = both.find((x) => x.j.side.key === 'computed');
    const a = sortedCriticals(t.r), b = sortedCriticals(c.r);
    const n = Math.min(4, Math.max(a.length, b.length));
    const cell = (x) => (x ? fmtNum(x.speed_rpm, 5) + ' rpm (' + fmtNum(x.order, 3) + '×, ' + (x.whirl || 'mode ' + x.mode) + ')' : '—');
    const tb = h('tbody');
    for (let i = 0; i < n; i++) {
      const d = a[i] && b[i] && a[i].speed_rpm ? 100 * (b[i].speed_rpm - a[i].speed_rpm) / a[i].speed_rpm : null;
      tb.appendChild(h('tr', null, h('td', { class: 'num', text: String(i + 1) }), h('td', { class: 'num', text: cell(a[i]) }),
        h('td', { class: 'num', text: cell(b[i]) }), h('td', { class: 'num', text: d === null ? '' : (d >= 0 ? '+' : '') + fmtNum(d, 3) + ' %' })));
    }
    if (!n) return h('p', { class: 'muted', text: 'Neither diagram has a critical speed in the range.' });
    return h('table', { class: 'grid cmp-table', id: 'cmp-critical' },
      h('caption', { text: 'First critical speeds: typed | computed' }),
      h('thead', null, h('tr', null, h('th', { class: 'num', text: '#' }), h('th', { class: 'num', text: 'Typed' }),
        h('th', { class: 'num', text: 'Computed' }), h('th', { class: 'num', text: 'Computed − typed' }))), tb);
  }

  return root;
}

// ---- coefficients vs speed in the bearing panel ----------------------------------------------
// slots: Map bearing name -> element inside that bearing's item, filled with its
// "bearing-coefficients" plot (?mode=N: the N-th bearing of the result). Shows the latest
// succeeded bearing_coefficients job of this revision (all bearings) at once, if there is one.
export function coefficientPlots(unitId, unit, slots, hooks) {
  const rated = typeof unit.rated_speed_rpm === 'number' && unit.rated_speed_rpm > 0 ? unit.rated_speed_rpm : 1000;
  const top = Math.ceil(2.4 * rated / 10) * 10;
  const inputs = {
    '/speed_rpm/from': field('coef-from', 'From', Math.max(1, Math.round(rated / 10)), 'rpm', { min: 0 }),
    '/speed_rpm/to': field('coef-to', 'To', top, 'rpm', { min: 0 }),
    '/speed_rpm/steps': field('coef-steps', 'Steps', 21, 'points', { min: 1, max: 1001, step: 1 }),
  };
  const btn = h('button', { type: 'submit', class: 'secondary', id: 'coef-run', text: 'Compute coefficients' });
  const status = h('span', { class: 'status-line', id: 'coef-status', 'aria-live': 'polite' });
  const prog = h('progress', { max: '1', value: '0', id: 'coef-progress', hidden: true, 'aria-label': 'Bearing coefficients progress' });
  const errors = h('div', { id: 'coef-errors', 'aria-live': 'polite' });
  const form = h('form', { id: 'coef-form', novalidate: true }, h('div', { class: 'cmp-fields' }, Object.values(inputs)),
    h('div', { class: 'row' }, btn, prog, status));
  const root = h('div', { class: 'coef-block', id: 'bearing-coefficients' },
    h('h3', { text: 'Coefficients vs speed (computed from the geometry)' }), form, errors);
  let run = 0;

  function show(jid, r) {
    const bs = Array.isArray(r.bearings) ? r.bearings : [];
    bs.forEach((b, i) => {
      const slot = slots.get(b.name);
      if (!slot) return;
      clear(slot);
      const src = jobUrl(jid, '/plots/bearing-coefficients.svg?mode=' + (i + 1));
      const layout = jobUrl(jid, '/plots/bearing-layout.svg?mode=' + (i + 1));
      const sp = Array.isArray(b.speed_rpm) ? b.speed_rpm : [];
      const cl = Array.isArray(b.clamped_speeds_rpm) ? b.clamped_speeds_rpm : [];
      slot.appendChild(h('figure', { class: 'plot-fig coef-fig' },
        h('a', { href: src, target: '_blank', rel: 'noopener', class: 'zoom', title: 'Open full size' },
          h('img', { src, alt: 'Coefficients of ' + b.name + ' vs speed (job ' + jid + ')', class: 'plot', 'data-plot': 'bearing-coefficients', decoding: 'async' })),
        h('figcaption', null, h('span', { text: 'k, c vs speed' + (sp.length ? ', ' + fmtNum(sp[0]) + '–' + fmtNum(sp[sp.length - 1]) + ' rpm' : '') + ' (job ' + jid + ') · ' }),
          h('a', { href: src, download: 'job-' + jid + '-bearing-' + (i + 1) + '-coefficients.svg', text: 'SVG' }), ' · ',
          h('a', { href: layout, target: '_blank', rel: 'noopener', text: 'layout' }),
          cl.length ? h('div', { class: 'muted', text: 'below ' + fmtNum(b.min_speed_rpm) + ' rpm the coefficients at ' + fmtNum(b.min_speed_rpm) + ' rpm are used (' + cl.length + ' speed' + (cl.length === 1 ? '' : 's') + ')' }) : null)));
    });
    root.dataset.job = String(jid);
  }

  async function load(jid) {
    const res = await api.result(jid);
    if (!res.ok) { errors.appendChild(problemBox(res.status, res.body)); return false; }
    show(jid, res.body || {});
    return true;
  }

  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    const my = ++run;
    clear(errors);
    for (const i of form.querySelectorAll('.invalid')) { i.classList.remove('invalid'); i.removeAttribute('title'); }
    const v = (id) => Number(form.querySelector('#' + id).value);
    btn.disabled = true;
    root.dataset.state = 'running';
    status.textContent = 'Submitting…';
    const res = await api.startAnalysis(unitId, { type: 'bearing_coefficients', speed_rpm: { from: v('coef-from'), to: v('coef-to'), steps: v('coef-steps') } });
    if (my !== run) return;
    if (!(res.ok && res.body && res.body.id !== undefined)) {
      btn.disabled = false;
      root.dataset.state = 'refused';
      status.textContent = 'Refused.';
      errors.appendChild(problemBox(res.status, res.body));
      for (const e of (res.body && Array.isArray(res.body.errors) ? res.body.errors : [])) {
        let ptr = e.pointer || '';
        while (ptr && !inputs[ptr]) ptr = ptr.slice(0, ptr.lastIndexOf('/'));
        const inp = inputs[ptr] && inputs[ptr].querySelector('input');
        if (inp) { inp.classList.add('invalid'); inp.title = e.message || ''; }
      }
      return;
    }
    if (hooks && hooks.onJobs) hooks.onJobs();
    let j = res.body;
    prog.hidden = false;
    while (!TERMINAL.has(j.status)) {
      prog.value = Math.min(1, Math.max(0, Number(j.progress) || 0));
      status.textContent = 'Job ' + j.id + ' ' + j.status + ', ' + Math.round(prog.value * 100) + ' %';
      await new Promise((r) => setTimeout(r, 300));
      if (my !== run || !document.body.contains(root)) return;
      const jr = await api.job(j.id);
      if (jr.ok && jr.body) j = jr.body;
    }
    prog.value = 1;
    prog.hidden = true;
    btn.disabled = false;
    if (hooks && hooks.onJobs) hooks.onJobs();
    if (j.status === 'succeeded') {
      const ok = await load(j.id);
      status.textContent = ok ? 'Job ' + j.id + ' done.' : 'Job ' + j.id + ': no result.';
      root.dataset.state = ok ? 'done' : 'failed';
    } else {
      status.textContent = 'Job ' + j.id + ' ' + j.status + '.';
      if (j.error) errors.appendChild(problemBox(null, j.error));
      root.dataset.state = 'failed';
    }
  });

  // the latest coefficients of all bearings for this revision, if already computed
  (async () => {
    const res = await api.jobs(unitId);
    const jobs = res.ok && res.body && Array.isArray(res.body.jobs) ? res.body.jobs : Array.isArray(res.body) ? res.body : [];
    const last = jobs.filter((j) => j.type === 'bearing_coefficients' && j.status === 'succeeded' && !(j.request && j.request.bearing) &&
                                    (hooks.revision === undefined || j.unit_revision === hooks.revision))
      .sort((a, b) => Number(b.id) - Number(a.id))[0];
    if (!last || run || !document.body.contains(root)) {
      if (!last && !run) status.textContent = 'Not computed yet for this revision.';
      return;
    }
    if (await load(last.id)) status.textContent = 'Showing job ' + last.id + '.';
  })();
  return root;
}
