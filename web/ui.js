// web/ui.js — small DOM and formatting helpers shared by the dashboard's modules. Every
// user string goes in through textContent (CSP: no innerHTML, no inline styles).

// ---- tiny DOM helpers -------------------------------------------------------------------
export function h(tag, props, ...kids) {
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
export const $ = (sel, root) => (root || document).querySelector(sel);
export function clear(node) { while (node.firstChild) node.removeChild(node.firstChild); }

export function fmtNum(v, digits) {
  if (v === null || v === undefined) return '—';
  if (typeof v !== 'number' || !Number.isFinite(v)) return String(v);
  const d = digits || 5;
  if (v !== 0 && (Math.abs(v) >= 1e6 || Math.abs(v) < 1e-3)) {
    return v.toExponential(d - 1).replace(/\.?0+e/, 'e').replace('e+', 'e');
  }
  return String(+v.toPrecision(d));
}
export function fmtTime(s) {
  if (!s) return '—';
  const d = new Date(s);
  if (Number.isNaN(d.getTime())) return String(s);
  return d.toISOString().replace('T', ' ').replace(/:\d\d(\.\d+)?Z$/, ' UTC');
}
export function unitOf(body) {
  // The stored unit comes back with id and revision; accept it wrapped as well.
  if (body && typeof body.unit === 'object' && body.unit) return body.unit;
  if (body && typeof body.definition === 'object' && body.definition) return body.definition;
  return body || {};
}
export function problemText(p) {
  if (!p) return 'no response body';
  const parts = [];
  if (p.title) parts.push(p.title);
  if (p.detail) parts.push(p.detail);
  return parts.join(': ') || JSON.stringify(p).slice(0, 200);
}
export function problemBox(status, p) {
  const box = h('div', { class: 'problem', role: 'alert' },
    h('strong', { text: (status ? status + ' ' : '') + (p && p.title ? p.title : 'Error') }));
  if (p && p.detail) box.appendChild(h('p', { text: p.detail }));
  if (p && Array.isArray(p.errors) && p.errors.length) {
    box.appendChild(h('ul', { class: 'errlist' }, p.errors.map((e) =>
      h('li', null, h('code', { class: 'pointer', text: e.pointer || '(document)' }), ' ', h('span', { text: e.message || '' })))));
  }
  return box;
}

export function table(id, caption, cols, rows) {
  const t = h('table', { class: 'grid', id });
  if (caption) t.appendChild(h('caption', { text: caption }));
  t.appendChild(h('thead', null, h('tr', null, cols.map((c) => h('th', { class: c.num ? 'num' : null, text: c.label })))));
  const tb = h('tbody');
  for (const row of rows) tb.appendChild(h('tr', null, cols.map((c) => h('td', { class: c.num ? 'num' : null, text: c.fmt ? c.fmt(row[c.key], row) : String(row[c.key] ?? '—') }))));
  t.appendChild(tb);
  return t;
}
