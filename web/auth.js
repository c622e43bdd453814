// web/auth.js — signing in to a server with access control (issue 11; server/auth.h). The
// API token is kept in sessionStorage (gone with the tab, never in a cookie), sent as
// `Authorization: Bearer …` by api.js, and also for what the page loads by URL: plots
// (<img src>) are fetched with the header and shown from blob: URLs (the CSP allows img-src
// blob:), downloads and "open full size" links likewise. The role from /api/v1/whoami marks
// <html data-role>, and controls the role cannot use are hidden.

import { h } from './ui.js';

const KEY = 'hydrorotor.token';
const API = '/api/v1/';

export function token() {
  try { return sessionStorage.getItem(KEY); } catch (e) { return null; }
}

// Add the Authorization header to a headers object (returned).
export function withAuth(headers) {
  const t = token();
  if (t) headers.Authorization = 'Bearer ' + t;
  return headers;
}

// What each role may not do: the ids and classes of app.js, measurements.js, bearings.js.
const HIDE = {
  viewer: ['.topnav a[href="#/new"]', '#create-unit', '#start-analysis', '#job-cancel', '#cmp-run',
           '#coef-run', '#meas-json-upload', '#meas-drop', '#meas-file', '[data-analyse]', 'button.danger',
           '.danger-link', '#save-revision', '#delete-unit'],
  engineer: ['#delete-unit', '.danger-link'],
};

function hideForRole(role) {
  document.documentElement.dataset.role = role || '';
  const sel = HIDE[role];
  if (!sel || !('adoptedStyleSheets' in document)) return;
  // a constructed sheet: no inline <style>, which the CSP forbids
  const sheet = new CSSStyleSheet();
  sheet.replaceSync(sel.join(',\n') + ' { display: none !important; }');
  document.adoptedStyleSheets = [...document.adoptedStyleSheets, sheet];
}

let dialog = null;

// Ask for a token (after a 401). message: why, shown above the field.
export function signIn(message) {
  if (!dialog) {
    const input = h('input', { id: 'signin-token', type: 'password', autocomplete: 'off', spellcheck: 'false',
                               placeholder: 'hr_…', size: 40, required: true });
    const err = h('p', { class: 'why', id: 'signin-error' });
    const form = h('form', { method: 'dialog', id: 'signin-form' },
      h('h2', { text: 'Sign in' }),
      h('p', { id: 'signin-why', text: '' }),
      h('label', { for: 'signin-token', text: 'API token ' }), input, ' ',
      h('button', { type: 'submit', class: 'primary', id: 'signin-submit', text: 'Sign in' }),
      err,
      h('p', { class: 'muted', text: 'An administrator makes tokens with `hydrorotor token create`. ' +
                                        'The token stays in this tab only.' }));
    form.addEventListener('submit', async (ev) => {
      ev.preventDefault();
      const t = input.value.trim();
      const res = await fetch(API + 'whoami', { headers: { Accept: 'application/json', Authorization: 'Bearer ' + t } });
      if (!res.ok) {
        let detail = 'status ' + res.status;
        try { detail = (await res.json()).detail || detail; } catch (e) { /* keep the status */ }
        err.textContent = 'Not accepted: ' + detail;
        return;
      }
      try { sessionStorage.setItem(KEY, t); } catch (e) { err.textContent = 'This browser keeps no session storage.'; return; }
      location.reload();
    });
    dialog = h('dialog', { id: 'signin', class: 'signin' }, form);
    document.body.appendChild(dialog);
  }
  dialog.querySelector('#signin-why').textContent = message || 'This server needs an API token.';
  if (!dialog.open) dialog.showModal();
}

export function signOut() {
  try { sessionStorage.removeItem(KEY); } catch (e) { /* nothing kept */ }
  location.reload();
}

// ---- URLs the page loads without fetch(): plots and download links ----------------------------

function isApi(url) {
  return typeof url === 'string' && (url.startsWith(API) || url === '/metrics');
}

async function blobOf(url) {
  const res = await fetch(url, { headers: withAuth({}) });
  if (res.status === 401) signIn('Your token was not accepted (expired or revoked?).');
  return { ok: res.ok, url: URL.createObjectURL(await res.blob()) };
}

function authImage(img) {
  const src = img.getAttribute('src');
  if (!isApi(src)) return;
  img.removeAttribute('src'); // before the browser asks without the header
  blobOf(src).then(({ url }) => {
    img.addEventListener('load', () => {
      const fig = img.closest('figure');
      if (fig) { fig.classList.remove('broken'); const why = fig.querySelector('.why'); if (why) why.remove(); }
    }, { once: true });
    img.dataset.authSrc = src;
    img.src = url;
  });
}

function watchImages() {
  const scan = (node) => {
    if (node.nodeType !== 1) return;
    if (node.tagName === 'IMG') authImage(node);
    node.querySelectorAll && node.querySelectorAll('img[src^="/api/v1/"]').forEach(authImage);
  };
  new MutationObserver((records) => {
    for (const r of records) {
      if (r.type === 'attributes') scan(r.target);
      else r.addedNodes.forEach(scan);
    }
  }).observe(document.body, { subtree: true, childList: true, attributes: true, attributeFilter: ['src'] });
  scan(document.body);
}

function watchLinks() {
  document.addEventListener('click', async (ev) => {
    const a = ev.target.closest && ev.target.closest('a[href]');
    if (!a || !isApi(a.getAttribute('href')) || ev.button !== 0) return;
    ev.preventDefault();
    const { url } = await blobOf(a.getAttribute('href'));
    const tmp = h('a', { href: url });
    if (a.hasAttribute('download')) tmp.setAttribute('download', a.getAttribute('download') || '');
    else tmp.setAttribute('target', '_blank');
    document.body.appendChild(tmp);
    tmp.click();
    tmp.remove();
    setTimeout(() => URL.revokeObjectURL(url), 60000);
  }, true);
}

// ---- start: who am I? ------------------------------------------------------------------------------

async function start() {
  let res;
  try {
    res = await fetch(API + 'whoami', { headers: withAuth({ Accept: 'application/json' }) });
  } catch (e) {
    return; // the health badge says the server is unreachable
  }
  if (res.status === 401) {
    signIn(token() ? 'Your token was not accepted (expired or revoked?).' : 'This server needs an API token.');
    return;
  }
  if (!res.ok) return;
  const me = await res.json();
  if (!me.authenticated) return; // no token exists yet: no access control, nothing to show
  hideForRole(me.role);
  const nav = document.querySelector('header.top');
  if (nav) {
    nav.appendChild(h('span', { id: 'auth-status', class: 'health', text: me.name + ' (' + me.role + ')' }));
    nav.appendChild(h('button', { type: 'button', id: 'signout', class: 'secondary', text: 'Sign out', onclick: signOut }));
  }
}

// with a token, plots and links go through fetch from the first one app.js draws
if (token()) {
  watchImages();
  watchLinks();
}
start();
