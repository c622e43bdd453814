// tests/browser/auth.test.mjs — the dashboard on a server with access control (issue 11),
// in Debian's chromium via playwright-core. Starts its own server (HYDROROTOR_BIN, a temporary
// database, a free loopback port) with tokens made by the real CLI, then: the page asks for a
// token, refuses a wrong one, signs a viewer in (name and role shown, the controls a viewer
// cannot use hidden), shows a plot fetched with the token (a blob: image), signs out (the
// token leaves sessionStorage), and an engineer sees "Start analysis" but not "Delete unit".
// No CSP violations. Ends with the line "N passed, N failed".

import { chromium } from 'playwright-core';
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const bin = path.resolve(root, process.env.HYDROROTOR_BIN || 'build/asan/hydrorotor');

let passed = 0;
let failed = 0;
function check(name, cond, detail) {
  if (cond) { passed++; console.log('ok   - ' + name); }
  else { failed++; console.log('FAIL - ' + name + (detail !== undefined ? ': ' + detail : '')); }
}

const tmp = fs.mkdtempSync(path.join(process.env.TMPDIR || os.tmpdir(), 'hydrorotor-auth-'));
const db = path.join(tmp, 'db');
function token(role, name) {
  const r = spawnSync(bin, ['token', 'create', '--db', db, '--role', role, '--name', name], { encoding: 'utf8' });
  return r.status === 0 ? r.stdout.trim().split('\n').pop() : '';
}
const viewer = token('viewer', 'browser-viewer');
const engineer = token('engineer', 'browser-engineer');
check('tokens made by the CLI', viewer.startsWith('hr_') && engineer.startsWith('hr_'));

const server = spawn(bin, ['serve', '--db', db, '--listen', '127.0.0.1:0', '--port-file', path.join(tmp, 'port'),
                           '--web', path.join(root, 'web'), '--workers', '1'],
                     { stdio: ['ignore', 'ignore', fs.openSync(path.join(tmp, 'server.log'), 'w')],
                       env: Object.assign({}, process.env, { OPENBLAS_NUM_THREADS: '1', OMP_NUM_THREADS: '1' }) });
let port = '';
for (let i = 0; i < 600 && !port; i++) {
  await new Promise((r) => setTimeout(r, 100));
  try { port = fs.readFileSync(path.join(tmp, 'port'), 'utf8').trim(); } catch (e) { /* not yet */ }
}
const BASE = 'http://127.0.0.1:' + port;

const unit = {
  name: 'auth browser unit',
  materials: { s: { E: 2.06e11, nu: 0.29, rho: 7850 } },
  shaft: { sections: [{ length: 2.0, outer_diameter: 0.4, material: 's', elements: 2 }] },
  bearings: [{ name: 'upper', z: 0, k: [[1e9, 0], [0, 1e9]], c: [[0, 0], [0, 0]] },
             { name: 'lower', z: 2, k: [[1e9, 0], [0, 1e9]], c: [[0, 0], [0, 0]] }],
};

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
         '--disable-sync', '--no-first-run', '--disable-quic'],
});
const pageErrors = [];
try {
  check('server started', port !== '', fs.readFileSync(path.join(tmp, 'server.log'), 'utf8').slice(-400));
  const context = await browser.newContext({ viewport: { width: 1200, height: 900 } });
  const page = await context.newPage();
  page.setDefaultTimeout(20000);
  await page.addInitScript(() => {
    document.addEventListener('securitypolicyviolation', (e) => {
      (window.__csp = window.__csp || []).push(e.violatedDirective + ' ' + e.blockedURI);
    });
  });
  page.on('pageerror', (e) => pageErrors.push(String(e && e.message ? e.message : e)));

  // a unit and a finished modal job, made by the engineer through the API
  const auth = (t) => ({ Authorization: 'Bearer ' + t });
  const post = await page.request.post(BASE + '/api/v1/units', { data: unit, headers: auth(engineer) });
  check('engineer stores a unit', post.status() === 201, post.status());
  const id = (await post.json()).id;
  const jobRes = await page.request.post(BASE + '/api/v1/units/' + id + '/analyses',
                                         { data: { type: 'modal', speed_rpm: 0, modes: 2 }, headers: auth(engineer) });
  check('engineer starts a job', jobRes.status() === 202, jobRes.status());
  const jid = (await jobRes.json()).id;
  let status = '';
  for (let i = 0; i < 300 && status !== 'succeeded'; i++) {
    await new Promise((r) => setTimeout(r, 100));
    status = (await (await page.request.get(BASE + '/api/v1/jobs/' + jid, { headers: auth(engineer) })).json()).status;
  }
  check('the job succeeded', status === 'succeeded', status);

  // 1. no token: the page asks for one
  await page.goto(BASE + '/');
  await page.waitForSelector('#signin[open]');
  check('sign-in dialog shown without a token', await page.isVisible('#signin-token'));
  // 2. a wrong token is refused in place
  await page.fill('#signin-token', 'hr_0000');
  await page.click('#signin-submit');
  await page.waitForFunction(() => document.querySelector('#signin-error')?.textContent.length > 0);
  check('a wrong token is refused', /Not accepted/.test(await page.textContent('#signin-error')));
  // 3. the viewer signs in
  await page.fill('#signin-token', viewer);
  await Promise.all([page.waitForNavigation(), page.click('#signin-submit')]);
  await page.waitForSelector('#auth-status');
  check('signed in as the viewer', (await page.textContent('#auth-status')) === 'browser-viewer (viewer)');
  check('token kept in sessionStorage', (await page.evaluate(() => sessionStorage.getItem('hydrorotor.token'))) === viewer);
  await page.waitForFunction((n) => document.body.textContent.includes(n), unit.name);
  check('units listed for the viewer', true);
  check('"New unit" hidden from a viewer', !(await page.isVisible('.topnav a[href="#/new"]')));
  await page.goto(BASE + '/#/units/' + id);
  await page.waitForSelector('svg.unit-drawing');
  check('"Delete unit" hidden from a viewer', (await page.$('#delete-unit')) !== null && !(await page.isVisible('#delete-unit')));
  check('"Start analysis" hidden from a viewer', !(await page.isVisible('#start-analysis')));
  // 4. a plot: fetched with the token, shown from a blob: URL
  await page.goto(BASE + '/#/units/' + id + '/jobs/' + jid);
  await page.waitForFunction(() => {
    const img = document.querySelector('img[data-plot]');
    return img && img.src.startsWith('blob:') && img.complete && img.naturalWidth > 0;
  }, null, { timeout: 60000 });
  check('plot loaded with the token (blob: image)', true);
  // 5. sign out: the token is gone and the page asks again
  await Promise.all([page.waitForNavigation(), page.click('#signout')]);
  await page.waitForSelector('#signin[open]');
  check('signed out', (await page.evaluate(() => sessionStorage.getItem('hydrorotor.token'))) === null);
  // 6. the engineer may analyse but not delete
  await page.fill('#signin-token', engineer);
  await Promise.all([page.waitForNavigation(), page.click('#signin-submit')]);
  await page.goto(BASE + '/#/units/' + id);
  await page.waitForSelector('svg.unit-drawing');
  await page.waitForSelector('#auth-status');
  check('"Start analysis" shown to an engineer', await page.isVisible('#start-analysis'));
  check('"Delete unit" hidden from an engineer', !(await page.isVisible('#delete-unit')));
  check('no CSP violations', (await page.evaluate(() => window.__csp || [])).length === 0,
        JSON.stringify(await page.evaluate(() => window.__csp || [])));
} catch (e) {
  check('auth browser flow ran to the end', false, e && e.message ? e.message.split('\n')[0] : String(e));
} finally {
  check('no uncaught page errors', pageErrors.length === 0, JSON.stringify(pageErrors));
  await browser.close();
  server.kill('SIGTERM');
  await new Promise((r) => { server.once('exit', r); setTimeout(r, 10000); });
  fs.rmSync(tmp, { recursive: true, force: true });
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
