// web/api.js — thin client for the hydrorotor HTTP API (docs/API.md, base /api/v1).
// Every call resolves to { ok, status, body, headers }; problem documents (RFC 9457) come
// back as body with ok = false so the page can show errors[] next to the input. With access
// control on, the token of web/auth.js goes along, and a 401 asks for one.

import { withAuth, signIn } from './auth.js';

const BASE = '/api/v1';

async function call(method, path, body, contentType) {
  const init = { method, headers: withAuth({ Accept: 'application/json, application/problem+json' }) };
  if (body !== undefined) {
    init.headers['Content-Type'] = contentType || 'application/json';
    init.body = typeof body === 'string' ? body : JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(BASE + path, init);
  } catch (e) {
    return { ok: false, status: 0, headers: null,
             body: { title: 'Network error', detail: String(e && e.message ? e.message : e) } };
  }
  let parsed = null;
  const text = await res.text();
  if (text.length > 0) {
    try {
      parsed = JSON.parse(text);
    } catch (e) {
      parsed = { title: 'Unexpected response', detail: text.slice(0, 300) };
    }
  }
  if (res.status === 401) signIn(parsed && parsed.detail ? parsed.detail : 'This server needs an API token.');
  return { ok: res.ok, status: res.status, body: parsed, headers: res.headers };
}

// The list endpoints are documented by their fields, not their envelope: accept a bare
// array or an object holding the array under a conventional key.
export function listOf(body, key) {
  if (Array.isArray(body)) return body;
  if (body && typeof body === 'object') {
    for (const k of [key, 'items', 'data', 'results']) {
      if (Array.isArray(body[k])) return body[k];
    }
  }
  return [];
}

export const api = {
  units: () => call('GET', '/units?limit=200'),
  unit: (id) => call('GET', '/units/' + encodeURIComponent(id)),
  createUnit: (text) => call('POST', '/units', text),
  updateUnit: (id, text) => call('PUT', '/units/' + encodeURIComponent(id), text),
  deleteUnit: (id) => call('DELETE', '/units/' + encodeURIComponent(id)),
  startAnalysis: (id, req) => call('POST', '/units/' + encodeURIComponent(id) + '/analyses', req),
  jobs: (unitId) => call('GET', '/jobs?unit=' + encodeURIComponent(unitId)),
  job: (jid) => call('GET', '/jobs/' + encodeURIComponent(jid)),
  cancelJob: (jid) => call('DELETE', '/jobs/' + encodeURIComponent(jid)),
  result: (jid) => call('GET', '/jobs/' + encodeURIComponent(jid) + '/result'),
  // Measurements (issue 7, server/handlers_measurements.c): JSON, or CSV with an optional
  // "# {metadata}" first line, a header row of channel names and rows of numbers; scalar
  // metadata (title, sample_rate_hz, speed_rpm, ...) may come as query parameters.
  measurements: (unitId) => call('GET', '/units/' + encodeURIComponent(unitId) + '/measurements'),
  measurement: (mid) => call('GET', '/measurements/' + encodeURIComponent(mid)),
  deleteMeasurement: (mid) => call('DELETE', '/measurements/' + encodeURIComponent(mid)),
  uploadMeasurement: (unitId, text, isCsv, query) => {
    const q = new URLSearchParams();
    for (const [k, v] of Object.entries(query || {})) if (v !== '' && v !== undefined && v !== null) q.set(k, String(v));
    const qs = q.toString();
    return call('POST', '/units/' + encodeURIComponent(unitId) + '/measurements' + (qs ? '?' + qs : ''), text,
                isCsv ? 'text/csv' : 'application/json');
  },
};

export function measurementCsvUrl(mid) {
  return BASE + '/measurements/' + encodeURIComponent(mid) + '?format=csv';
}

export function jobUrl(jid, rest) {
  return BASE + '/jobs/' + encodeURIComponent(jid) + rest;
}

// The analyses the server offers and the plots of each, from GET /api/v1/analyses (the table
// of analyses, api/analysis.c, joined with the plot table): filled in place by loadCatalog(),
// so the dashboard keeps no copy of either list. mode-shape and mode-orbits take ?mode=N,
// campbell ?fmax_hz=, stability and root-locus ?damping=log_decrement.
export const PLOTS = {};
// Analysis types whose request takes "bearings" (computed | typed).
export const SOURCE_TYPES = new Set();
// Analysis types that read stored measurement records.
export const RECORD_TYPES = new Set();
let catalogLoaded = null;

// Resolves to true once the catalog is in (retried on the next call after a failure).
export function loadCatalog() {
  if (!catalogLoaded) {
    catalogLoaded = call('GET', '/analyses').then((res) => {
      const list = res.ok && res.body && Array.isArray(res.body.analyses) ? res.body.analyses : null;
      if (!list) { catalogLoaded = null; return false; }
      for (const a of list) {
        PLOTS[a.type] = Array.isArray(a.plots) ? a.plots.map((p) => p.name) : [];
        if (a.bearings) SOURCE_TYPES.add(a.type);
        if (a.records) RECORD_TYPES.add(a.type);
      }
      return true;
    });
  }
  return catalogLoaded;
}
