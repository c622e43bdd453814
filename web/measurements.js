// web/measurements.js — the unit page's Measurements card (issue 7): upload a record by
// dropping a CSV (or JSON) file on the drop zone, choosing it with the file input, or pasting
// JSON; list the unit's records; show a record's channels with a preview trace each; start an
// analysis on a record. CSV form (server/handlers_measurements.c): optional first line
// "# {metadata JSON}", a header row of channel names, rows of numbers; scalar metadata
// (title, sample_rate_hz, speed_rpm) may come as query parameters.

import { api, listOf, measurementCsvUrl } from './api.js';
import { h, $, clear, fmtNum, fmtTime, problemBox, problemText, table } from './ui.js';

const NS = 'http://www.w3.org/2000/svg';

function sparkline(samples) {
  const W = 180, H = 30;
  const svg = document.createElementNS(NS, 'svg');
  svg.setAttribute('viewBox', `0 0 ${W} ${H}`);
  svg.setAttribute('class', 'spark');
  const v = (samples || []).filter((x) => typeof x === 'number' && Number.isFinite(x));
  if (v.length < 2) return svg;
  let lo = Math.min(...v), hi = Math.max(...v);
  if (hi - lo < 1e-300) { lo -= 1; hi += 1; }
  const pts = v.map((x, i) => (i * (W - 2) / (v.length - 1) + 1).toFixed(1) + ',' + (H - 2 - (x - lo) / (hi - lo) * (H - 4)).toFixed(1));
  const pl = document.createElementNS(NS, 'polyline');
  pl.setAttribute('points', pts.join(' '));
  svg.appendChild(pl);
  return svg;
}

const looksJson = (name, text) => /\.json$/i.test(name || '') || /^\s*\{/.test(text);

// opts: { onList(list), onAnalyse(type, measurementId) }
export function measurementsCard(unitId, unit, opts) {
  const status = h('span', { class: 'status-line', id: 'meas-status', 'aria-live': 'polite' });
  const errs = h('div', { id: 'meas-errors', 'aria-live': 'polite' });
  const listBody = h('div', { id: 'meas-list', tabindex: '0', role: 'region', 'aria-label': 'Stored measurements' }, h('p', { class: 'muted', text: 'Loading measurements…' }));
  const detail = h('div', { id: 'meas-detail', tabindex: '0', role: 'region', 'aria-label': 'Channels of the record' });
  // The server requires a title and a sample rate (from these or the CSV's first line); the
  // speed is optional (server/handlers_measurements.c, api/measurement.c).
  const title = h('input', { id: 'meas-title', type: 'text', required: true });
  const rate = h('input', { id: 'meas-rate', type: 'number', step: 'any', min: '0', required: true });
  const speed = h('input', { id: 'meas-speed', type: 'number', step: 'any', min: '0' });
  const query = () => ({ title: title.value.trim(), sample_rate_hz: rate.value, speed_rpm: speed.value });

  async function upload(text, name) {
    clear(errs);
    const csv = !looksJson(name, text);
    status.textContent = 'Uploading ' + (name || 'measurement') + ' (' + (csv ? 'CSV' : 'JSON') + ', ' + text.length + ' bytes)…';
    // JSON carries its metadata itself; the query parameters are for CSV files.
    const res = await api.uploadMeasurement(unitId, text, csv, csv ? query() : {});
    if (res.ok && res.body && res.body.id !== undefined) {
      status.textContent = 'Stored as measurement #' + res.body.id + ' (' + (res.body.channels || []).length + ' channels, ' +
        fmtNum(res.body.n_samples) + ' samples).';
      await refresh();
      showDetail(res.body.id);
      return;
    }
    status.textContent = 'Refused (' + res.status + ').';
    errs.appendChild(problemBox(res.status, res.body));
  }

  const file = h('input', { type: 'file', id: 'meas-file', accept: '.csv,.json,.txt,text/csv,application/json' });
  file.addEventListener('change', async () => {
    const f = file.files && file.files[0];
    if (f) await upload(await f.text(), f.name);
    file.value = '';
  });
  // The zone is a drop target only; the keyboard reaches the file chooser as a real button.
  const choose = h('button', { type: 'button', class: 'filebtn', id: 'meas-choose', text: 'choose a file', onclick: () => file.click() });
  const drop = h('div', { class: 'dropzone', id: 'meas-drop' },
    h('strong', { text: 'Drop a CSV measurement here' }),
    h('span', { class: 'muted', text: ' — first line "# {metadata JSON}" (optional), a header row of channel names, rows of numbers — or ' }),
    choose, file);
  drop.addEventListener('dragenter', (e) => { e.preventDefault(); drop.classList.add('over'); });
  drop.addEventListener('dragover', (e) => { e.preventDefault(); if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy'; drop.classList.add('over'); });
  drop.addEventListener('dragleave', () => drop.classList.remove('over'));
  drop.addEventListener('drop', async (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    const f = e.dataTransfer && e.dataTransfer.files && e.dataTransfer.files[0];
    if (!f) { status.textContent = 'Nothing to upload: drop a file.'; return; }
    await upload(await f.text(), f.name);
  });

  const paste = h('textarea', { id: 'meas-json', class: 'json small', spellcheck: 'false', wrap: 'off', 'aria-label': 'Measurement JSON',
                                placeholder: '{"title": "...", "sample_rate_hz": 200, "speed_rpm": 125, "channels": [{"name": "s0", "kind": "spoke_strain", "bearing": "...", "angle_deg": 0, "E": 2.06e11, "area": 0.025, "samples": [...]}]}' });
  const pasteBtn = h('button', { type: 'button', class: 'secondary', id: 'meas-json-upload', text: 'Upload JSON' });
  pasteBtn.addEventListener('click', async () => {
    if (!paste.value.trim()) { status.textContent = 'Paste a measurement first.'; return; }
    try { JSON.parse(paste.value); } catch (e) { clear(errs); errs.appendChild(problemBox(null, { title: 'Not valid JSON', detail: e.message })); return; }
    await upload(paste.value, 'pasted.json');
  });

  async function refresh() {
    const res = await api.measurements(unitId);
    clear(listBody);
    if (!res.ok) { listBody.appendChild(problemBox(res.status, res.body)); return []; }
    const list = listOf(res.body, 'measurements');
    if (opts && opts.onList) opts.onList(list);
    if (!list.length) { listBody.appendChild(h('p', { class: 'muted', text: 'No measurements stored for this unit yet.' })); return list; }
    const tb = h('tbody');
    for (const m of list.slice().reverse()) {
      const show = h('button', { type: 'button', class: 'linkish', text: 'channels', 'data-mid': String(m.id), onclick: () => showDetail(m.id) });
      const del = h('button', { type: 'button', class: 'linkish danger-link', text: 'delete', onclick: async () => {
        if (!window.confirm('Delete measurement #' + m.id + '?')) return;
        const r = await api.deleteMeasurement(m.id);
        if (!r.ok) { status.textContent = 'Delete failed: ' + problemText(r.body); return; }
        if (detail.dataset.mid === String(m.id)) { clear(detail); delete detail.dataset.mid; }
        refresh();
      } });
      tb.appendChild(h('tr', { 'data-mid': String(m.id) },
        h('td', { class: 'num', text: '#' + m.id }), h('td', { text: m.title || '' }),
        h('td', { class: 'num', text: m.speed_rpm !== undefined ? fmtNum(m.speed_rpm) : '—' }),
        h('td', { class: 'num', text: fmtNum(m.sample_rate_hz) }), h('td', { class: 'num', text: String(m.n_channels ?? '') }),
        h('td', { class: 'num', text: String(m.n_samples ?? '') }),
        h('td', { class: 'num', text: m.sample_rate_hz ? fmtNum(m.n_samples / m.sample_rate_hz, 4) : '—' }),
        h('td', { text: fmtTime(m.created_at) }),
        h('td', null, show, ' ', h('a', { href: measurementCsvUrl(m.id), download: 'measurement-' + m.id + '.csv', text: 'CSV' }), ' ', del)));
    }
    listBody.appendChild(h('table', { class: 'grid', id: 'meas-table' }, h('thead', null, h('tr', null,
      h('th', { class: 'num', text: 'Id' }), h('th', { text: 'Title' }), h('th', { class: 'num', text: 'Speed (rpm)' }),
      h('th', { class: 'num', text: 'Rate (Hz)' }), h('th', { class: 'num', text: 'Channels' }), h('th', { class: 'num', text: 'Samples' }),
      h('th', { class: 'num', text: 'Duration (s)' }), h('th', { text: 'Stored' }), h('th', { text: 'Actions' }))), tb));
    return list;
  }

  async function showDetail(mid) {
    detail.dataset.mid = String(mid);
    clear(detail);
    detail.appendChild(h('p', { class: 'muted', text: 'Loading measurement #' + mid + '…' }));
    for (const tr of listBody.querySelectorAll('tbody tr')) tr.classList.toggle('current', tr.dataset.mid === String(mid));
    const res = await api.measurement(mid);
    if (detail.dataset.mid !== String(mid)) return;
    clear(detail);
    if (!res.ok) { detail.appendChild(problemBox(res.status, res.body)); return; }
    const m = res.body || {};
    const pv = m.preview || {};
    const pvc = new Map((pv.channels || []).map((c) => [c.name, c]));
    const rows = (m.channels || []).map((c) => Object.assign({}, c, { pv: pvc.get(c.name) || {} }));
    const t = table('meas-channels', 'Measurement #' + mid + ' “' + (m.title || '') + '”: ' + rows.length + ' channels at ' +
      fmtNum(m.sample_rate_hz) + ' Hz' + (m.speed_rpm !== undefined ? ', ' + fmtNum(m.speed_rpm) + ' rpm' : '') +
      (m.power_mw !== undefined ? ', ' + fmtNum(m.power_mw) + ' MW' : ''), [
      { key: 'name', label: 'Channel' }, { key: 'kind', label: 'Kind' }, { key: 'bearing', label: 'Bearing' },
      { key: 'angle_deg', label: 'Angle (°)', num: true, fmt: (v) => (v === undefined ? '—' : fmtNum(v)) },
      { key: 'pv', label: 'Mean', num: true, fmt: (v) => fmtNum(v.mean, 4) },
      { key: 'pv', label: 'Min … max', num: true, fmt: (v) => fmtNum(v.min, 3) + ' … ' + fmtNum(v.max, 3) },
      { key: 'pv', label: 'Preview' },
    ], rows);
    // preview traces in the last column (DOM SVG, no strings)
    t.querySelectorAll('tbody tr').forEach((tr, i) => {
      const td = tr.lastElementChild;
      clear(td);
      td.appendChild(sparkline(rows[i].pv.samples));
    });
    const actions = h('div', { class: 'row meas-actions' }, h('span', { class: 'muted', text: 'Analyse this record: ' }),
      [['bearing_load', 'bearing loads'], ['spectrum', 'spectrum'], ['shaft_loads', 'shaft loads'], ['bearing_identification', 'k, c identification'],
       ['model_comparison', 'model vs measured'], ['calibrate', 'calibrate model']]
        .map(([type, label]) => h('button', { type: 'button', class: 'secondary', 'data-analyse': type, text: label,
          onclick: () => opts && opts.onAnalyse && opts.onAnalyse(type, mid) })));
    detail.append(t, actions);
  }

  const card = h('section', { class: 'card', id: 'measurements' }, h('h2', { text: 'Measurements' }),
    drop,
    h('div', { class: 'row meas-meta' }, h('span', { class: 'muted', text: 'For CSV without these in its first line:' }),
      h('label', { class: 'inline', for: 'meas-title', text: 'title (required) ' }), title,
      h('label', { class: 'inline', for: 'meas-rate', text: 'sample rate (Hz, required) ' }), rate,
      h('label', { class: 'inline', for: 'meas-speed', text: 'speed (rpm, optional) ' }), speed),
    h('details', { class: 'paste' }, h('summary', { text: 'Paste a measurement as JSON' }), paste, h('div', { class: 'row' }, pasteBtn)),
    h('div', { class: 'row' }, status), errs, listBody, detail);
  card.refresh = refresh;
  refresh();
  return card;
}
