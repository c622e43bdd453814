// web/api.js — thin client for the hydrorotor HTTP API (/work/shared/API.md, base /api/v1).
// Every call resolves to { ok, status, body, headers }; problem documents (RFC 9457) come
// back as body with ok = false so the page can show errors[] next to the input.

const BASE = '/api/v1';

async function call(method, path, body) {
  const init = { method, headers: { Accept: 'application/json, application/problem+json' } };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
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
};

export function jobUrl(jid, rest) {
  return BASE + '/jobs/' + encodeURIComponent(jid) + rest;
}

// Plots each analysis type offers (API.md + api/plot.h); mode-shape takes ?mode=N.
export const PLOTS = {
  modal: ['mode-shape', 'root-locus'],
  campbell: ['campbell', 'stability', 'root-locus'],
  unbalance_response: ['response', 'response-log', 'bearing-forces'],
};
