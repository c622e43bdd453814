// web/report.js — the unit page's "Design report" link (issue 17). GET
// /api/v1/units/{id}/report answers 202 with the design_report job while a worker renders the
// page (docs/API.md "HTTP API"), then 200 with the HTML: the link polls, honouring
// Retry-After, shows the job's state, and opens the report in a new tab once it is ready
// (without a token the server's own URL, so the report keeps its CSP; with one, web/auth.js
// has no way to add the header to a new tab, so a blob: of the page already fetched).

import { withAuth, token, signIn } from './auth.js';
import { h, clear, problemBox } from './ui.js';

const POLL_MAX_S = 5; // wait between polls at most this long, whatever Retry-After says
const POLL_LIMIT_S = 900; // give up after this long (a stuck queue is shown, not hidden)

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function open(url, html) {
  const href = token() ? URL.createObjectURL(new Blob([html], { type: 'text/html' })) : url;
  window.open(href, '_blank', 'noopener');
}

// The control: a button, a status line and, once rendered, a link to the report.
export function reportControl(unitId) {
  const url = '/api/v1/units/' + encodeURIComponent(unitId) + '/report';
  const status = h('span', { id: 'design-report-status', class: 'muted', role: 'status' });
  const out = h('div', { id: 'design-report-out' });
  const btn = h('button', { type: 'button', id: 'design-report', class: 'secondary', text: 'Design report' });
  btn.addEventListener('click', async () => {
    btn.disabled = true;
    clear(out);
    const t0 = Date.now();
    try {
      for (;;) {
        let res;
        try {
          res = await fetch(url, { headers: withAuth({ Accept: 'text/html, application/json, application/problem+json' }) });
        } catch (e) {
          status.textContent = 'Network error: ' + (e && e.message ? e.message : e);
          return;
        }
        const text = await res.text();
        if (res.status === 200) {
          status.textContent = 'Design report ready.';
          out.appendChild(h('a', { id: 'design-report-link', href: url, target: '_blank', rel: 'noopener', text: 'Open the design report' }));
          open(url, text);
          return;
        }
        let body = null;
        try { body = JSON.parse(text); } catch (e) { body = { title: 'Unexpected response', detail: text.slice(0, 300) }; }
        if (res.status !== 202) {
          if (res.status === 401) signIn(body && body.detail ? body.detail : 'This server needs an API token.');
          status.textContent = 'The design report failed.';
          out.appendChild(problemBox(res.status, body));
          return;
        }
        const pct = body && typeof body.progress === 'number' ? ' ' + Math.round(100 * body.progress) + ' %' : '';
        status.textContent = 'Rendering the design report: job ' + (body && body.id) + ' ' + (body && body.status) + pct + '…';
        if ((Date.now() - t0) / 1000 > POLL_LIMIT_S) {
          status.textContent += ' (still not ready; try again later)';
          return;
        }
        const ra = Number(res.headers.get('Retry-After'));
        await sleep(1000 * Math.min(POLL_MAX_S, Number.isFinite(ra) && ra > 0 ? ra : 1));
      }
    } finally {
      btn.disabled = false;
    }
  });
  return h('div', { class: 'design-report' }, btn, ' ', status, out);
}
