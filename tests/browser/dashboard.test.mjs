// tests/browser/dashboard.test.mjs — real-browser test of the dashboard (issue 3): Debian
// chromium driven by playwright-core (no browser downloads). Expects the server at
// HYDROROTOR_URL (tests/browser/run.sh starts it on a free loopback port with a temporary
// database). Counts each assertion and ends with the line "N passed, N failed".
//
// Flow: open the dashboard (CSP header present), paste an invalid unit (bearing off the
// shaft) and see its JSON Pointer beside the JSON with the line marked, paste a valid
// Jeffcott rotor (benchmarks.md §3.1), see it drawn and listed, run a Campbell analysis
// from the form, wait for the progress bar, check the plots loaded and the critical-speed
// table, with no console errors and no CSP violations; screenshot to artifacts/.

import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const BASE = (process.env.HYDROROTOR_URL || 'http://127.0.0.1:8080').replace(/\/$/, '');
const ART = path.join(here, 'artifacts');
const TIMEOUT_JOB_MS = Number(process.env.HYDROROTOR_BROWSER_JOB_TIMEOUT_MS || 180000);

let passed = 0;
let failed = 0;
function check(name, cond, detail) {
  if (cond) { passed++; console.log('ok   - ' + name); }
  else { failed++; console.log('FAIL - ' + name + (detail !== undefined ? ': ' + detail : '')); }
}

// benchmarks.md §3.1: L = 0.6 m, d = 0.02 m, massless shaft (rho = 0, MODEL.md), 5 kg disk at
// midspan, stiff supports. k = 48EI/L^3 = 368 264.47 N/m, w_n = sqrt(k/m) -> 2591.59 rpm,
// independent of spin (disk at midspan does not tilt in mode 1). Bearings of 1e9 N/m lower
// it by 0.02 %, Timoshenko shear (12EI/(kappa G A L^2) = 0.24 %) by about 0.12 %.
const JEFFCOTT_RPM = 2591.59;
const unit = {
  name: 'Jeffcott rotor <browser test> & "quotes"',
  rated_speed_rpm: 1500,
  materials: { steel: { E: 2.11e11, G: 8.12e10, rho: 0 } },
  shaft: { theory: 'timoshenko',
           sections: [{ length: 0.6, outer_diameter: 0.02, inner_diameter: 0, material: 'steel', elements: 4 }] },
  rigid_bodies: [{ name: 'disk', z: 0.3, mass: 5, Jp: 0.0125, Jt: 0.00625 }],
  bearings: [
    { name: 'upper bearing', z: 0, k: [[1e9, 0], [0, 1e9]], c: [[0, 0], [0, 0]] },
    { name: 'lower bearing', z: 0.6, k: [[1e9, 0], [0, 1e9]], c: [[0, 0], [0, 0]] },
  ],
};
// Invalid: the second bearing lies 11.4 m below the end of a 0.6 m shaft (API.md: "a position
// off the shaft" -> 422 with a pointer to the field).
const bad = JSON.parse(JSON.stringify(unit));
bad.name = 'invalid unit';
bad.bearings[1].z = 12.0;
const BAD_POINTER = '/bearings/1/z';

const consoleErrors = [];
const pageErrors = [];
let expectedRefusals = 0;

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
         '--disable-sync', '--no-first-run', '--disable-quic'],
});
let page;
try {
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 }, deviceScaleFactor: 1 });
  page = await context.newPage();
  page.setDefaultTimeout(20000);
  // CSP violations are recorded by the page itself; init scripts run outside the page's CSP.
  await page.addInitScript(() => {
    window.__csp = [];
    document.addEventListener('securitypolicyviolation', (e) => {
      window.__csp.push(e.violatedDirective + ' ' + e.blockedURI);
    });
  });
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    const loc = m.location() || {};
    // The deliberately invalid unit is refused with 400/422; Chromium logs that response.
    if (/status of (400|422)/.test(m.text()) && /\/api\/v1\/units$/.test(loc.url || '') && expectedRefusals > 0) {
      expectedRefusals--;
      return;
    }
    consoleErrors.push(m.text() + (loc.url ? ' @ ' + loc.url : ''));
  });
  page.on('pageerror', (e) => pageErrors.push(String(e && e.message ? e.message : e)));

  // 1. The dashboard loads, under the strict CSP.
  const resp = await page.goto(BASE + '/', { waitUntil: 'load' });
  check('GET / answers 200', resp && resp.status() === 200, resp && resp.status());
  const csp = resp ? (resp.headers()['content-security-policy'] || '') : '';
  check("GET / sends Content-Security-Policy default-src 'self'", /default-src 'self'/.test(csp), csp);
  await page.waitForSelector('#create-form');
  check('create form is shown', await page.isVisible('#unit-json'));

  // 2. An invalid unit: the error's pointer appears beside the JSON and its line is marked.
  const badText = JSON.stringify(bad, null, 2);
  await page.fill('#unit-json', badText);
  expectedRefusals++;
  await page.click('#create-unit');
  await page.waitForSelector('#unit-errlist li', { timeout: 20000 });
  const pointers = await page.$$eval('#unit-errors code.pointer', (els) => els.map((e) => e.textContent));
  check('invalid unit: error list shows the pointer ' + BAD_POINTER, pointers.includes(BAD_POINTER), JSON.stringify(pointers));
  const marked = await page.$$eval('#unit-gutter .ln.err', (els) => els.map((e) => Number(e.textContent)));
  const badLines = badText.split('\n');
  const zLine = badLines.findIndex((l, i) => /"z": 12/.test(l) && i > badLines.findIndex((x) => /lower bearing/.test(x))) + 1;
  check('invalid unit: the offending line ' + zLine + ' is marked in the gutter', marked.includes(zLine), JSON.stringify(marked));
  check('invalid unit: the page stays on the create form', /^(#\/?|#\/new)?$/.test(await page.evaluate(() => location.hash)));

  // 3. A valid unit: created, drawn, listed.
  await page.fill('#unit-json', JSON.stringify(unit, null, 2));
  await page.click('#create-unit');
  await page.waitForURL(/#\/units\/[^/]+$/);
  const unitId = decodeURIComponent((await page.evaluate(() => location.hash)).split('/')[2]);
  await page.waitForSelector('svg.unit-drawing');
  check('unit page shows the name as text', (await page.textContent('#unit-title')).includes(unit.name));
  const drawn = await page.evaluate(() => ({
    sections: document.querySelectorAll('svg.unit-drawing rect.section').length,
    bodies: document.querySelectorAll('svg.unit-drawing rect.body').length,
    pads: document.querySelectorAll('svg.unit-drawing rect.pad').length,
    labels: [...document.querySelectorAll('svg.unit-drawing text.lbl')].map((t) => t.textContent),
  }));
  check('drawing: one shaft section, one rigid body, two bearings (4 pads)',
        drawn.sections === 1 && drawn.bodies === 1 && drawn.pads === 4, JSON.stringify(drawn));
  check('drawing: component names as labels',
        drawn.labels.some((l) => l.startsWith('disk')) && drawn.labels.includes('upper bearing') && drawn.labels.includes('lower bearing'),
        JSON.stringify(drawn.labels));
  check('key data: rated speed shown', (await page.textContent('#key-data')).includes('1500 rpm'));

  await page.goto(BASE + '/#/');
  await page.waitForSelector('#units-table');
  const listed = await page.$$eval('#units-table tbody tr', (rows) => rows.map((r) => r.cells[0].textContent));
  check('units list shows the new unit (and not the refused one)',
        listed.includes(unit.name) && !listed.includes(bad.name), JSON.stringify(listed));
  await page.click(`#units-table a[href="#/units/${encodeURIComponent(unitId)}"]`);
  await page.waitForSelector('#analysis-form');

  // 4. Campbell analysis from the form; progress bar to 1; plots and critical speeds.
  await page.selectOption('#an-type', 'campbell');
  await page.fill('#cb-from', '0');
  await page.fill('#cb-to', '4000');
  await page.fill('#cb-steps', '81');
  await page.fill('#cb-modes', '4');
  await page.fill('#cb-orders', '1, 2');
  await page.click('#start-analysis');
  await page.waitForSelector('#job-progress');
  await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#job')?.dataset.status),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  const st = await page.textContent('#job-status');
  check('Campbell job succeeded', st === 'succeeded', st + ' ' + (await page.textContent('#job-output')));
  const prog = await page.$eval('#job-progress', (p) => ({ value: p.value, max: p.max }));
  check('progress bar finished (value = max = 1)', prog.value === 1 && prog.max === 1, JSON.stringify(prog));

  for (const name of ['campbell', 'stability', 'root-locus']) {
    const sel = `img[data-plot="${name}"]`;
    let w = 0;
    try {
      await page.waitForFunction((s) => { const i = document.querySelector(s); return i && i.complete && i.naturalWidth > 0; }, sel, { timeout: 20000 });
      w = await page.$eval(sel, (i) => i.naturalWidth);
    } catch (e) { /* w stays 0 */ }
    check(`${name} plot image loaded (naturalWidth ${w})`, w > 0);
  }
  const rows = await page.$$eval('#critical-speeds tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  check('critical-speed table has rows', rows.length > 0, JSON.stringify(rows));
  const first1x = rows.find((r) => r[0] === '1×');
  const rpm = first1x ? Number(first1x[3]) : NaN;
  check(`first 1× critical speed ≈ ${JEFFCOTT_RPM} rpm (benchmarks.md §3.1, 0.5 %)`,
        Math.abs(rpm - JEFFCOTT_RPM) <= 0.005 * JEFFCOTT_RPM, rpm);
  const jid = await page.evaluate(() => location.hash.split('/')[4]);
  const csv = await page.request.get(BASE + `/api/v1/jobs/${jid}/result?format=csv`);
  check('CSV download link answers 200', csv.status() === 200, csv.status());
  const links = await page.$$eval('#downloads a', (as) => as.map((a) => a.getAttribute('href')));
  check('download links for JSON, CSV and the three SVGs', links.length === 5, JSON.stringify(links));
  const jobsRows = await page.$$eval('#jobs-table tbody tr', (trs) => trs.length);
  check('jobs list shows the job', jobsRows >= 1, jobsRows);

  await page.waitForTimeout(300);
  fs.mkdirSync(ART, { recursive: true });
  await page.screenshot({ path: path.join(ART, 'dashboard.png'), fullPage: true });
  check('screenshot saved', fs.existsSync(path.join(ART, 'dashboard.png')));
} catch (e) {
  check('browser flow ran to the end', false, e && e.message ? e.message.split('\n')[0] : String(e));
  try {
    fs.mkdirSync(ART, { recursive: true });
    if (page) await page.screenshot({ path: path.join(ART, 'dashboard-failure.png'), fullPage: true });
  } catch (e2) { /* nothing more to save */ }
} finally {
  const csp = page ? await page.evaluate(() => window.__csp || []).catch(() => ['(page gone)']) : [];
  check('no CSP violations', csp.length === 0 && !consoleErrors.some((t) => /Content Security Policy/i.test(t)), JSON.stringify(csp));
  check('no console errors', consoleErrors.length === 0, JSON.stringify(consoleErrors));
  check('no uncaught page errors', pageErrors.length === 0, JSON.stringify(pageErrors));
  await browser.close();
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
