// tests/browser/dashboard.test.mjs — real-browser test of the dashboard (issue 3): Debian
// chromium driven by playwright-core (no browser downloads). Expects the server at
// HYDROROTOR_URL (tests/browser/run.sh starts it on a free loopback port with a temporary
// database). Counts each assertion and ends with the line "N passed, N failed".
//
// Flow: open the dashboard (CSP header present), paste an invalid unit (bearing off the
// shaft) and see its JSON Pointer beside the JSON with the line marked, paste a valid
// Jeffcott rotor (docs/benchmarks.md §3.1), see it drawn and listed, run a Campbell analysis
// from the form, wait for the progress bar, check the plots loaded and the critical-speed
// table, with no console errors and no CSP violations; screenshot to artifacts/. Then a small
// unit with generator, turbine and geometry bearing: its panels, a static analysis from the
// form (plot, force balance of the table); a CSV measurement dropped on the drop zone, listed,
// its channels, and a spectrum of it (issues 4-7); a 5 x 5 sweep from the form with its
// stability map. Screenshots panels/static/sweep/measurements.png. Then bearing coefficients
// computed | typed (issue 6): the computed-bearings 45 MW example chosen with the file input,
// a modal job with "typed" from the form (stored request, job list, frequencies equal to the
// typed-only 45 MW example), the bearing panel's typed-vs-computed Campbell comparison (two
// different SVGs, first critical speeds), and the 422 of "typed" once a new revision has lost
// the typed values (detail and pointer shown; nothing stored). The bearing panel's coefficient
// plots (one bearing_coefficients job, a plot per bearing item). Screenshots bearings.png,
// bearings-refused.png. Bearing supports (issue 6): the brackets example drawn with its
// brackets and listed with their k, c, m; static, unbalance and modal jobs from the form with
// support tables equal to the result JSON (and K_s u_s checked independently). Screenshots
// supports.png, supports-unbalance.png.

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

// docs/benchmarks.md §3.1: L = 0.6 m, d = 0.02 m, massless shaft (rho = 0, docs/MODEL.md), 5 kg disk at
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
// Invalid: the second bearing lies 11.4 m below the end of a 0.6 m shaft (docs/API.md: "a position
// off the shaft" -> 422 with a pointer to the field).
const bad = JSON.parse(JSON.stringify(unit));
bad.name = 'invalid unit';
bad.bearings[1].z = 12.0;
const BAD_POINTER = '/bearings/1/z';

// Submit the analysis form and wait until the page shows the NEW job (the page may already
// show an earlier one, so waiting for any /jobs/ URL is not enough).
async function startNewJob(page) {
  const prev = await page.evaluate(() => location.hash);
  await page.click('#start-analysis');
  await page.waitForFunction((p) => location.hash !== p && /\/jobs\//.test(location.hash), prev);
}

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
    if (/status of (400|422)/.test(m.text()) && /\/api\/v1\/units(\/[^/]+\/analyses)?$/.test(loc.url || '') && expectedRefusals > 0) {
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

  for (const name of ['campbell', 'stability', 'root-locus', 's-plane']) {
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
  check(`first 1× critical speed ≈ ${JEFFCOTT_RPM} rpm (docs/benchmarks.md §3.1, 0.5 %)`,
        Math.abs(rpm - JEFFCOTT_RPM) <= 0.005 * JEFFCOTT_RPM, rpm);
  // the undamped Jeffcott: zeta 0 at the crossing, no amplification factor (null), so the
  // API 684 separation margin applies (api/result.c)
  check('critical-speed table: undamped crossing has ζ 0, no AF, margin applies',
        first1x && Math.abs(Number(first1x[5])) < 1e-9 && first1x[6] === '—' && first1x[7] === 'margin applies', JSON.stringify(first1x));
  const jid = await page.evaluate(() => location.hash.split('/')[4]);
  const csv = await page.request.get(BASE + `/api/v1/jobs/${jid}/result?format=csv`);
  check('CSV download link answers 200', csv.status() === 200, csv.status());
  const links = await page.$$eval('#downloads a', (as) => as.map((a) => a.getAttribute('href')));
  check('download links for JSON, CSV and the four SVGs', links.length === 6, JSON.stringify(links));
  const jobsRows = await page.$$eval('#jobs-table tbody tr', (trs) => trs.length);
  check('jobs list shows the job', jobsRows >= 1, jobsRows);

  await page.waitForTimeout(300);
  fs.mkdirSync(ART, { recursive: true });
  await page.screenshot({ path: path.join(ART, 'dashboard.png'), fullPage: true });
  check('screenshot saved', fs.existsSync(path.join(ART, 'dashboard.png')));

  // 5. A small unit with a nonlinear-pull generator, a turbine and a geometry bearing: its
  //    component panels, then a static analysis from the form (issue 4).
  const small = {
    name: 'small rotor <panels> & static',
    rated_speed_rpm: 600,
    materials: { steel: { E: 2.11e11, G: 8.12e10, rho: 7810 } },
    shaft: { theory: 'timoshenko', sections: [{ length: 1.2, outer_diameter: 0.08, inner_diameter: 0, material: 'steel', elements: 6 }] },
    rigid_bodies: [{ name: 'rotor', z: 0.4, mass: 60, Jp: 1.2, Jt: 0.7 }, { name: 'runner', z: 1.1, mass: 20, Jp: 0.3, Jt: 0.2 }],
    bearings: [
      { name: 'upper', z: 0, k: [[5e7, 0], [0, 5e7]], c: [[2e3, 0], [0, 2e3]] },
      { name: 'lower', z: 0.8, geometry: { type: 'plain', model: 'short', diameter: 0.08, length: 0.03, radial_clearance: 1e-4,
                                           viscosity: 0.03, load: { force: 500, direction_deg: 0 } } },
    ],
    generator: { hub_z: 0.4, rim_height: 0.3, rim_offset: 0.05, air_gap: 0.005,
                 magnetic_pull: { model: 'nonlinear', k_radial: 2e6 }, stator_eccentricity: { x: 5e-4, y: 0 } },
    turbine: { z: 1.1, radius: 0.3, clearance: 5e-4, contact_stiffness: 1e9, friction: 0.2, lateral_force: { x: 137.5, y: 0 } },
  };
  const created = await page.request.post(BASE + '/api/v1/units', { data: small });
  check('small unit stored (201)', created.status() === 201, created.status());
  const smallId = (await created.json()).id;
  await page.goto(BASE + '/#/units/' + encodeURIComponent(smallId));
  await page.waitForSelector('#component-panels');
  const panelTexts = await page.evaluate(() => ({
    gen: [...document.querySelectorAll('#generator-panel svg text')].map((t) => t.textContent),
    genRim: document.querySelectorAll('#generator-panel svg rect.rim').length,
    tur: [...document.querySelectorAll('#turbine-panel svg text')].map((t) => t.textContent),
    brg: document.querySelector('#bearing-panel') ? document.querySelector('#bearing-panel').textContent : '',
  }));
  check('generator panel: rim drawn with l, h and ΔR',
        panelTexts.genRim === 1 && panelTexts.gen.includes('l = +0.05 m') &&
        panelTexts.gen.includes('rim centre 0.05 m below the hub (l > 0: below)') && panelTexts.gen.includes('h = 0.3 m') &&
        panelTexts.gen.includes('ΔR = 5 mm'), JSON.stringify(panelTexts.gen));
  check('turbine panel: radius, clearance and lateral force',
        panelTexts.tur.includes('R = 0.3 m') && panelTexts.tur.includes('δ = 0.5 mm') && panelTexts.tur.some((t) => t.startsWith('lateral force 137.5 N')),
        JSON.stringify(panelTexts.tur));
  check('bearing panel: geometry summary of the plain bearing',
        /lower — plain bearing/.test(panelTexts.brg) && /0\.1 mm/.test(panelTexts.brg) && /500 N at 0°/.test(panelTexts.brg), panelTexts.brg.slice(0, 200));
  await page.screenshot({ path: path.join(ART, 'panels.png'), fullPage: true });
  // Its geometry bearing has no typed k, c: the form offers "typed" disabled, saying why.
  await page.selectOption('#an-type', 'static');
  const srcSmall = await page.evaluate(() => {
    const t = document.querySelector('#an-bearings-typed');
    return { shown: !!t && !document.querySelector('#an-bearings').hidden, disabled: t ? t.disabled : null,
             tip: t ? t.closest('label').title : '', computed: document.querySelector('#an-bearings-computed')?.checked,
             cmp: document.querySelector('#cmp-run')?.disabled };
  });
  check('bearing source control: typed disabled with a tooltip naming the bearing without typed values, computed chosen',
        srcSmall.shown && srcSmall.disabled === true && /lower/.test(srcSmall.tip) && srcSmall.computed === true && srcSmall.cmp === true,
        JSON.stringify(srcSmall));

  await page.selectOption('#an-type', 'static');
  check('static form shown', await page.isVisible('#st-speed'));
  await page.fill('#st-speed', '450');
  await startNewJob(page);
  await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#job')?.dataset.status),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  const st2 = await page.textContent('#job-status');
  check('static job succeeded', st2 === 'succeeded', st2 + ' ' + (await page.textContent('#job-output')).slice(0, 300));
  let ws = 0;
  try {
    await page.waitForFunction(() => { const i = document.querySelector('img[data-plot="static-deflection"]'); return i && i.complete && i.naturalWidth > 0; }, null, { timeout: 20000 });
    ws = await page.$eval('img[data-plot="static-deflection"]', (i) => i.naturalWidth);
  } catch (e) { /* ws stays 0 */ }
  check(`static-deflection plot image loaded (naturalWidth ${ws})`, ws > 0);
  const summary = await page.textContent('#static-summary');
  check('static summary: stationary point found', /Found\s*yes/.test(summary), summary.slice(0, 200));
  // Lateral force balance of the stationary point: the bearings carry the magnetic pull and
  // the turbine's lateral force, sum Fx(bearings) = Fx(pull) + 137.5 N (no other lateral load).
  const loads = await page.$$eval('#static-bearing-loads tbody tr', (trs) => trs.map((tr) => Number(tr.cells[2].textContent)));
  const sjid = await page.evaluate(() => location.hash.split('/')[4]);
  const sres = await (await page.request.get(BASE + `/api/v1/jobs/${sjid}/result`)).json();
  const want = sres.magnetic_force.fx + 137.5;
  const got = loads.reduce((a, b) => a + b, 0);
  check(`static: bearing loads in the table balance pull + lateral force (${got} vs ${want} N)`,
        loads.length === 2 && Math.abs(got - want) <= 1e-3 * Math.abs(want), JSON.stringify(loads));
  await page.waitForTimeout(200);
  await page.screenshot({ path: path.join(ART, 'static.png'), fullPage: true });

  // Transient with rub from the form (issue 5), reduced model, short run: its four plots and
  // summary. Contact law (docs/MODEL.md §6): a contact force only where the orbit reaches the
  // clearance, so max contact force = 0 exactly when radius_max < clearance.
  await page.selectOption('#an-type', 'transient');
  await page.fill('#tr-speed', '450');
  await page.fill('#tr-revs', '40');
  await page.selectOption('#tr-model', 'reduced');
  await page.click('#start-analysis');
  await page.waitForFunction((prev) => location.hash.split('/')[4] !== prev, sjid);
  await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#job')?.dataset.status),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  check('transient job succeeded', (await page.textContent('#job-status')) === 'succeeded', (await page.textContent('#job-output')).slice(0, 300));
  const tw = [];
  for (const name of ['orbit', 'time-series', 'poincare', 'phase']) {
    try {
      await page.waitForFunction((n) => { const i = document.querySelector(`img[data-plot="${n}"]`); return i && i.complete && i.naturalWidth > 0; }, name, { timeout: 20000 });
      tw.push(await page.$eval(`img[data-plot="${name}"]`, (i) => i.naturalWidth));
    } catch (e) { tw.push(0); }
  }
  check('transient: orbit, time-series, Poincaré and phase plots loaded', tw.every((w) => w > 0), JSON.stringify(tw));
  const tsum = await page.textContent('#transient-summary');
  const tjid = await page.evaluate(() => location.hash.split('/')[4]);
  const tres = await (await page.request.get(BASE + `/api/v1/jobs/${tjid}/result`)).json();
  const ts = tres.summary || {};
  check('transient summary shown, contact force zero exactly when the orbit stays inside the clearance',
        /Max contact force/.test(tsum) && ((ts.max_contact_force === 0) === (ts.radius_max < small.turbine.clearance)), JSON.stringify(ts));

  // The transient form offers the run-up ramp (request member speed_end_rpm, api/analysis/time/rub_request.c).
  await page.selectOption('#an-type', 'transient');
  check('transient form has a speed-end field', await page.isVisible('#tr-speed-end'));

  // A two-parameter sweep from the form: 5 x 5 modal points over rim offset l and stator
  // eccentricity x (api/analysis/sweep/sweep_request.c); its stability map renders and the grid table has
  // one row per value of the second parameter, one cell per value of the first.
  await page.selectOption('#an-type', 'sweep');
  await page.selectOption('#sw-n', '2');
  check('sweep form shows the second parameter', await page.isVisible('#sw-p2'));
  await page.fill('#sw-p1', '/generator/rim_offset');
  await page.fill('#sw-p1-from', '-0.06');
  await page.fill('#sw-p1-to', '0.06');
  await page.fill('#sw-p1-steps', '5');
  await page.fill('#sw-p2', '/generator/stator_eccentricity/x');
  await page.fill('#sw-p2-from', '0');
  await page.fill('#sw-p2-to', '0.00035');
  await page.fill('#sw-p2-steps', '5');
  await page.selectOption('#sw-an', 'modal');
  await page.fill('#sw-speed', '450');
  await page.click('#start-analysis');
  await page.waitForFunction((prev) => location.hash.split('/')[4] !== prev, tjid);
  await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#job')?.dataset.status),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  check('sweep job succeeded', (await page.textContent('#job-status')) === 'succeeded', (await page.textContent('#job-output')).slice(0, 300));
  const sww = [];
  for (const name of ['stability-map', 'sweep-lines']) {
    try {
      await page.waitForFunction((n) => { const i = document.querySelector(`img[data-plot="${n}"]`); return i && i.complete && i.naturalWidth > 0; }, name, { timeout: 20000 });
      sww.push(await page.$eval(`img[data-plot="${name}"]`, (i) => i.naturalWidth));
    } catch (e) { sww.push(0); }
  }
  check(`sweep: stability-map image loaded (naturalWidth ${sww[0]})`, sww[0] > 0);
  check(`sweep: sweep-lines image loaded (naturalWidth ${sww[1]})`, sww[1] > 0);
  const grid = await page.$$eval('#sweep-grid tbody tr', (trs) => trs.map((tr) => tr.cells.length));
  check('sweep grid table: 5 rows of 1 + 5 cells', grid.length === 5 && grid.every((n) => n === 6), JSON.stringify(grid));
  const swsum = await page.textContent('#sweep-summary');
  check('sweep summary: 25 points counted', /5 × 5 points/.test(swsum), swsum.slice(0, 200));
  await page.waitForTimeout(200);
  await page.screenshot({ path: path.join(ART, 'sweep.png'), fullPage: true });

  // 6. A CSV measurement dropped on the drop zone (issue 7): listed, its channels shown, and a
  //    spectrum of it finds the 1x line. Spoke strains of a 10 Hz rotating load at 600 rpm.
  const fsr = 200, n = 400;
  const lines = ['# ' + JSON.stringify({ title: 'dropped <csv> run', channels: [
    { name: 's0', kind: 'spoke_strain', bearing: 'upper', angle_deg: 0, E: 2.06e11, area: 0.025 },
    { name: 's90', kind: 'spoke_strain', bearing: 'upper', angle_deg: 90, E: 2.06e11, area: 0.025 }] }), 't_s,s0,s90'];
  for (let i = 0; i < n; i++) {
    const t = i / fsr;
    lines.push(t.toFixed(4) + ',' + (1e-6 * (3 + Math.cos(2 * Math.PI * 10 * t))).toExponential(6) + ',' + (1e-6 * Math.sin(2 * Math.PI * 10 * t)).toExponential(6));
  }
  const csvText = lines.join('\n') + '\n';
  await page.fill('#meas-rate', String(fsr));
  await page.fill('#meas-speed', '600');
  await page.evaluate((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'run.csv', { type: 'text/csv' }));
    const zone = document.querySelector('#meas-drop');
    zone.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
    zone.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, csvText);
  await page.waitForSelector('#meas-table tbody tr');
  const mrows = await page.$$eval('#meas-table tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  check('dropped CSV measurement is listed (title, 200 Hz, 2 channels, 400 samples)',
        mrows.some((r) => r[1] === 'dropped <csv> run' && r[3] === '200' && r[4] === '2' && r[5] === '400'), JSON.stringify(mrows));
  await page.waitForSelector('#meas-channels tbody tr');
  const chans = await page.$$eval('#meas-channels tbody tr', (trs) => trs.map((tr) => tr.cells[0].textContent));
  check('measurement channels shown', chans.join(',') === 's0,s90', JSON.stringify(chans));
  await page.screenshot({ path: path.join(ART, 'measurements.png'), fullPage: true });
  // The same record as pasted JSON (docs/API.md "Measurements" shape) is stored and listed too.
  const jsonRec = { title: 'pasted json run', sample_rate_hz: 100, speed_rpm: 300, channels: [
    { name: 'lc', kind: 'load_cell', bearing: 'upper', angle_deg: 45, k: 2.5e8, samples: [1.2e-6, 1.3e-6, 1.25e-6, 1.22e-6] }] };
  await page.$eval('#measurements details.paste', (d) => { d.open = true; });
  await page.fill('#meas-json', JSON.stringify(jsonRec));
  await page.click('#meas-json-upload');
  await page.waitForFunction(() => [...document.querySelectorAll('#meas-table tbody tr')].some((tr) => tr.cells[1].textContent === 'pasted json run'));
  const mrows2 = await page.$$eval('#meas-table tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  check('pasted JSON measurement is listed with the dropped one', mrows2.length === 2 &&
        mrows2.some((r) => r[1] === 'pasted json run' && r[4] === '1' && r[5] === '4'), JSON.stringify(mrows2));
  // back to the dropped CSV record for the spectrum
  await page.click('#meas-table button[data-mid]:not([data-mid="' + mrows2.find((r) => r[1] === 'pasted json run')[0].slice(1) + '"])');
  await page.waitForFunction(() => document.querySelector('#meas-channels caption')?.textContent.includes('dropped'));
  await page.click('#meas-detail button[data-analyse="spectrum"]');
  check('spectrum form preselects the measurement', (await page.$eval('#sp-meas', (s) => s.value)) !== '');
  // the page may already show an earlier job: wait for the new job's view, not just /jobs/
  const prevHash = await page.evaluate(() => location.hash);
  await page.click('#start-analysis');
  await page.waitForFunction((prev) => location.hash !== prev && /\/jobs\//.test(location.hash), prevHash);
  await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#job')?.dataset.status),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  await page.waitForFunction(() => (document.querySelector('#job-status')?.textContent || '') !== '', null, { timeout: 10000 });
  check('spectrum job succeeded', (await page.textContent('#job-status')) === 'succeeded', await page.textContent('#job-output'));
  let wsp = 0;
  try {
    await page.waitForFunction(() => { const i = document.querySelector('img[data-plot="spectrum"]'); return i && i.complete && i.naturalWidth > 0; }, null, { timeout: 20000 });
    wsp = await page.$eval('img[data-plot="spectrum"]', (i) => i.naturalWidth);
  } catch (e) { /* wsp stays 0 */ }
  check(`spectrum plot image loaded (naturalWidth ${wsp})`, wsp > 0);
  const peaks = await page.$$eval('#spectrum-peaks tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  // 600 rpm = 10 Hz running speed; Welch bins of 200 Hz / 256 (or finer) put the peak within 1 Hz.
  check('spectrum: a 1x peak near 10 Hz', peaks.some((r) => r[1] === '1x' && Math.abs(Number(r[2]) - 10) < 1), JSON.stringify(peaks));

  // The measurement analyses' forms (api/analysis/calibration/calib_request.c): calibrate offers its three
  // parameters (the unit has a generator), pull_separation a multi-select of both records.
  await page.selectOption('#an-type', 'calibrate');
  const calBoxes = await page.$$eval('#ca-params input[type="checkbox"]', (bs) => bs.map((b) => b.value));
  check('calibrate form: parameter checkboxes', calBoxes.join(',') === 'stator_eccentricity,unbalance,bearing_stiffness_scale', JSON.stringify(calBoxes));
  await page.selectOption('#an-type', 'pull_separation');
  const psOpts = await page.$eval('#ps-meas', (s) => ({ multiple: s.multiple, n: s.options.length }));
  check('pull_separation form: multi-select of the unit\'s 2 measurements', psOpts.multiple && psOpts.n === 2, JSON.stringify(psOpts));

  // 7. Bearing coefficients computed | typed (issue 6) on the 45 MW example whose guide
  //    bearings have a geometry and paper F's typed k, c beside it (examples/README.md).
  const exDir = path.join(here, '..', '..', 'examples');
  const exPath = path.join(exDir, 'kaplan_45mw_computed_bearings.json');
  const exUnit = JSON.parse(fs.readFileSync(exPath, 'utf8'));
  await page.goto(BASE + '/#/new');
  await page.waitForSelector('#unit-file');
  await page.setInputFiles('#unit-file', exPath);
  await page.waitForFunction((n) => document.querySelector('#unit-json').value.includes(n), exUnit.name);
  await page.click('#create-unit');
  await page.waitForURL(/#\/units\/[^/]+$/);
  const kId = decodeURIComponent((await page.evaluate(() => location.hash)).split('/')[2]);
  await page.waitForSelector('#bearing-panel #bearing-compare');
  const typedRows = await page.$$eval('#bearing-panel table.kv tr', (trs) => trs.filter((tr) => tr.cells[0]?.textContent === 'Typed coefficients' || tr.querySelector('th')?.textContent === 'Typed coefficients')
    .map((tr) => tr.querySelector('td').textContent));
  // paper F's upper guide: kxx = kyy = 1.5e8 N/m (examples/kaplan_45mw.json)
  check('bearing panel: typed coefficients of the three geometry bearings shown', typedRows.length === 3 && /1\.5e8 \/ 1\.5e8 N\/m/.test(typedRows[0]),
        JSON.stringify(typedRows));
  await page.selectOption('#an-type', 'modal');
  const srcK = await page.evaluate(() => ({ shown: !document.querySelector('#an-bearings').hidden, typedDisabled: document.querySelector('#an-bearings-typed').disabled }));
  check('modal form: bearing source control shown, typed available', srcK.shown && srcK.typedDisabled === false, JSON.stringify(srcK));
  await page.check('#an-bearings-typed');
  await page.fill('#md-speed', '125');
  await page.fill('#md-modes', '6');
  await startNewJob(page);
  await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#job')?.dataset.status),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  check('typed modal job succeeded', (await page.textContent('#job-status')) === 'succeeded', (await page.textContent('#job-output')).slice(0, 300));
  const mjid = await page.evaluate(() => location.hash.split('/')[4]);
  const mjob = await (await page.request.get(BASE + `/api/v1/jobs/${mjid}`)).json();
  check('stored request of the job has "bearings": "typed"', mjob.request && mjob.request.bearings === 'typed', JSON.stringify(mjob.request));
  check('job view names the source', /typed bearing coefficients/.test(await page.textContent('#job-meta')), await page.textContent('#job-meta'));
  await page.waitForFunction((j) => !!document.querySelector(`#jobs-table a[href$="/jobs/${j}"]`), mjid);
  const mrow = await page.$eval(`#jobs-table a[href$="/jobs/${mjid}"]`, (a) => a.closest('tr').cells[1].textContent);
  check('jobs list names the source of the job', /typed bearings/.test(mrow), mrow);
  // "typed" means paper F's k, c: the same modes as the typed-only 45 MW example (the two files
  // differ only by the geometry beside the k, c), to round-off.
  const plain = await page.request.post(BASE + '/api/v1/units', { data: JSON.parse(fs.readFileSync(path.join(exDir, 'kaplan_45mw.json'), 'utf8')) });
  const plainId = (await plain.json()).id;
  const pjob = await (await page.request.post(BASE + `/api/v1/units/${plainId}/analyses`, { data: { type: 'modal', speed_rpm: 125, modes: 6 } })).json();
  let pj = pjob;
  for (let i = 0; i < 600 && !['succeeded', 'failed', 'cancelled'].includes(pj.status); i++) {
    await page.waitForTimeout(200);
    pj = await (await page.request.get(BASE + `/api/v1/jobs/${pjob.id}`)).json();
  }
  const fTyped = ((await (await page.request.get(BASE + `/api/v1/jobs/${mjid}/result`)).json()).modes || []).map((m) => m.freq_hz);
  const fPlain = pj.status === 'succeeded' ? ((await (await page.request.get(BASE + `/api/v1/jobs/${pjob.id}/result`)).json()).modes || []).map((m) => m.freq_hz) : [];
  check('typed modes equal those of examples/kaplan_45mw.json (1e-9)', fTyped.length === 6 && fPlain.length === 6 &&
        fTyped.every((f, i) => Math.abs(f - fPlain[i]) <= 1e-9 * Math.abs(fPlain[i])), JSON.stringify([fTyped, fPlain]));

  // Coefficients vs speed in the bearing panel: one bearing_coefficients job, each bearing's
  // plot (?mode=N, the N-th bearing of the result) in its own item; shown again after a reload.
  await page.fill('#coef-from', '10');
  await page.fill('#coef-to', '300');
  await page.fill('#coef-steps', '11');
  await page.click('#coef-run');
  await page.waitForFunction(() => ['done', 'failed', 'refused'].includes(document.querySelector('#bearing-coefficients')?.dataset.state),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  check('coefficients job done', (await page.$eval('#bearing-coefficients', (e) => e.dataset.state)) === 'done', await page.textContent('#bearing-coefficients'));
  const coefPlots = async () => {
    try {
      await page.waitForFunction(() => { const is = [...document.querySelectorAll('.coef-slot img[data-plot="bearing-coefficients"]')];
        return is.length === 3 && is.every((i) => i.complete && i.naturalWidth > 0); }, null, { timeout: 20000 });
    } catch (e) { /* checked below */ }
    return page.$$eval('.coef-slot', (ss) => ss.map((s) => ({ name: s.dataset.bearing, src: s.querySelector('img')?.getAttribute('src') || '', w: s.querySelector('img')?.naturalWidth || 0 })));
  };
  const coefs = await coefPlots();
  check('bearing panel: a loaded coefficient plot in each of the three bearing items', coefs.length === 3 && coefs.every((c) => c.w > 0 && /mode=\d/.test(c.src)), JSON.stringify(coefs));
  let namesOk = coefs.length === 3;
  for (const c of coefs) if (!(await (await page.request.get(BASE + c.src)).text()).includes(c.name)) namesOk = false;
  check("bearing panel: each item's plot is of that bearing (name in the SVG)", namesOk, JSON.stringify(coefs.map((c) => c.src)));
  await page.reload();
  await page.waitForSelector('#bearing-coefficients');
  const coefs2 = await coefPlots();
  check('after reload the latest coefficients are shown again', coefs2.length === 3 && coefs2.every((c, i) => c.w > 0 && c.src === coefs[i].src) &&
        /Showing job/.test(await page.textContent('#coef-status')), JSON.stringify(coefs2));

  // The same job in the job view: coefficients and layout plots with a bearing selector.
  const coefJid = await page.$eval('#bearing-coefficients', (e) => e.dataset.job);
  await page.goto(BASE + '/#/units/' + encodeURIComponent(kId) + '/jobs/' + encodeURIComponent(coefJid));
  await page.waitForFunction(() => document.querySelector('#job')?.dataset.status === 'succeeded' && document.querySelector('#bearing-select-bearing-layout'),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  await page.selectOption('#bearing-select-bearing-layout', '3');
  let lw = 0;
  try {
    await page.waitForFunction(() => { const i = document.querySelector('img[data-plot="bearing-layout"]'); return i && /mode=3$/.test(i.src) && i.complete && i.naturalWidth > 0; }, null, { timeout: 20000 });
    lw = await page.$eval('img[data-plot="bearing-layout"]', (i) => i.naturalWidth);
  } catch (e) { /* lw stays 0 */ }
  check('bearing_coefficients job view: layout plot of the third bearing chosen and loaded', lw > 0, lw);

  // The comparison: two Campbell jobs over one range, a progress state, two different SVGs.
  await page.fill('#cmp-from', '0');
  await page.fill('#cmp-to', '300');
  await page.fill('#cmp-steps', '21');
  await page.fill('#cmp-modes', '6');
  await page.fill('#cmp-orders', '1');
  await page.click('#cmp-run');
  await page.waitForSelector('#cmp-progress progress');
  const bars = await page.$$eval('#cmp-progress progress', (ps) => ps.length);
  check('comparison: a progress bar for each of the two jobs', bars === 2, bars);
  await page.waitForFunction(() => ['done', 'failed', 'refused'].includes(document.querySelector('#bearing-compare')?.dataset.state),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  check('comparison finished', (await page.$eval('#bearing-compare', (e) => e.dataset.state)) === 'done', await page.textContent('#bearing-compare'));
  for (const side of ['typed', 'computed']) {
    try {
      await page.waitForFunction((s) => { const i = document.querySelector(`#cmp-plots img[data-source="${s}"]`); return i && i.complete && i.naturalWidth > 0; }, side, { timeout: 20000 });
    } catch (e) { /* checked below */ }
  }
  const cmpImgs = await page.$$eval('#cmp-plots img[data-plot="campbell"]', (is) => is.map((i) => ({ src: i.getAttribute('src'), side: i.dataset.source, w: i.naturalWidth,
    caption: i.closest('figure').querySelector('figcaption').textContent })));
  check('comparison: two Campbell images, typed and computed, loaded', cmpImgs.length === 2 && cmpImgs[0].side === 'typed' && cmpImgs[1].side === 'computed' &&
        cmpImgs.every((i) => i.w > 0), JSON.stringify(cmpImgs));
  const svgs = [];
  for (const i of cmpImgs) svgs.push(await (await page.request.get(BASE + i.src)).text());
  check('comparison: the two SVGs differ', svgs.length === 2 && svgs.every((t) => t.includes('<svg')) && svgs[0] !== svgs[1], svgs.map((t) => t.length).join(' vs '));
  check('comparison: captions name the sources', cmpImgs.length === 2 && /^Typed coefficients/.test(cmpImgs[0].caption) && /^Computed from geometry/.test(cmpImgs[1].caption),
        JSON.stringify(cmpImgs.map((i) => i.caption)));
  // the stored requests: same range, bearings typed / computed; first critical speed in each caption
  const cjids = cmpImgs.map((i) => /\/jobs\/([^/]+)\//.exec(i.src)[1]);
  const cjobs = [];
  for (const j of cjids) cjobs.push(await (await page.request.get(BASE + `/api/v1/jobs/${j}`)).json());
  check('comparison: stored requests differ only by "bearings"', cjobs.length === 2 && cjobs[0].request.bearings === 'typed' && cjobs[1].request.bearings === 'computed' &&
        JSON.stringify(Object.assign({}, cjobs[0].request, { bearings: 0 })) === JSON.stringify(Object.assign({}, cjobs[1].request, { bearings: 0 })), JSON.stringify(cjobs.map((j) => j.request)));
  for (let k = 0; k < 2; k++) {
    const r = await (await page.request.get(BASE + `/api/v1/jobs/${cjids[k]}/result`)).json();
    const cs = (r.critical_speeds || []).map((c) => c.speed_rpm).filter((v) => typeof v === 'number').sort((a, b) => a - b);
    const shown = await page.$$eval(`#cmp-crit-${cmpImgs[k].side} li`, (lis) => lis.map((li) => parseFloat(li.textContent)));
    check(`comparison: ${cmpImgs[k].side} caption lists the first critical speed of its result`,
          cs.length ? shown.length > 0 && Math.abs(shown[0] - cs[0]) <= 1e-4 * cs[0] : shown.length === 0, JSON.stringify([shown, cs.slice(0, 4)]));
  }
  await page.waitForTimeout(200);
  await (await page.$('#bearing-panel')).scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(ART, 'bearings.png'), fullPage: true });

  // A new revision loses the typed values while this page still shows the old one: "typed" is
  // refused with 422 and pointer /bearings; the page shows the server's detail and the field,
  // and nothing is stored.
  const noTyped = JSON.parse(JSON.stringify(exUnit));
  for (const b of noTyped.bearings) if (b.geometry) { delete b.k; delete b.c; delete b.m; delete b.speed_table; }
  const put = await page.request.put(BASE + '/api/v1/units/' + encodeURIComponent(kId), { data: noTyped });
  check('revision without typed coefficients stored (200)', put.status() === 200, put.status());
  const jobsBefore = ((await (await page.request.get(BASE + '/api/v1/jobs?unit=' + encodeURIComponent(kId))).json()).jobs || []).length;
  const probe = await page.request.post(BASE + `/api/v1/units/${kId}/analyses`, { data: Object.assign({}, cjobs[0].request) });
  const prob = await probe.json();
  check('server refuses typed on that revision with 422, pointer /bearings', probe.status() === 422 && (prob.errors || []).some((e) => e.pointer === '/bearings'), JSON.stringify(prob));
  expectedRefusals++;
  await page.click('#cmp-run');
  await page.waitForFunction(() => ['done', 'failed', 'refused'].includes(document.querySelector('#bearing-compare')?.dataset.state) &&
                             document.querySelector('#cmp-errors .problem'), null, { timeout: 20000 });
  const cmpErr = await page.evaluate(() => ({ state: document.querySelector('#bearing-compare').dataset.state,
    text: document.querySelector('#cmp-errors').textContent, pointers: [...document.querySelectorAll('#cmp-errors code.pointer')].map((c) => c.textContent),
    imgs: document.querySelectorAll('#cmp-plots img').length }));
  check('comparison refused: the problem detail and the field /bearings are shown, no plots',
        cmpErr.state === 'refused' && cmpErr.text.includes(prob.detail) && cmpErr.text.includes('422') && cmpErr.pointers.includes('/bearings') && cmpErr.imgs === 0 &&
        /revised since it was loaded/.test(cmpErr.text),
        JSON.stringify(cmpErr));
  // the same from the analysis form, whose typed option is still offered (stale page)
  await page.selectOption('#an-type', 'campbell');
  await page.check('#an-bearings-typed');
  await page.fill('#cb-to', '300');
  await page.fill('#cb-steps', '21');
  expectedRefusals++;
  await page.click('#start-analysis');
  await page.waitForSelector('#analysis-errors .problem');
  const formErr = await page.evaluate(() => ({ text: document.querySelector('#analysis-errors').textContent,
    pointers: [...document.querySelectorAll('#analysis-errors code.pointer')].map((c) => c.textContent),
    marked: document.querySelector('#an-bearings').classList.contains('invalid') }));
  check('analysis form refused: detail and pointer /bearings shown, the source control marked',
        formErr.text.includes(prob.detail) && formErr.pointers.includes('/bearings') && formErr.marked, JSON.stringify(formErr));
  const jobsAfter = ((await (await page.request.get(BASE + '/api/v1/jobs?unit=' + encodeURIComponent(kId))).json()).jobs || []).length;
  check('refused requests stored no job', jobsAfter === jobsBefore, jobsBefore + ' -> ' + jobsAfter);
  await page.screenshot({ path: path.join(ART, 'bearings-refused.png'), fullPage: true });
  // reloaded, the page knows the new revision: typed disabled, the comparison too
  await page.reload();
  await page.waitForSelector('#an-bearings');
  const after = await page.evaluate(() => ({ typed: document.querySelector('#an-bearings-typed').disabled, cmp: document.querySelector('#cmp-run').disabled,
    tip: document.querySelector('#an-bearings-typed').closest('label').title }));
  check('after reload: typed and the comparison disabled, the tooltip names the bearings', after.typed && after.cmp && /upper generator guide/.test(after.tip), JSON.stringify(after));

  // 8. Bearing supports (issue 6, flexible brackets of papers A and C): the 45 MW example on
  //    spoked brackets, chosen with the file input. Its drawing shows each bracket (spring,
  //    damper, support mass to ground), the components list the support's k, c, m; a static,
  //    an unbalance-response and a modal job from the form show the support tables with the
  //    result JSON's values. Screenshots supports.png, supports-unbalance.png.
  const supPath = path.join(exDir, 'kaplan_45mw_brackets.json');
  const supUnit = JSON.parse(fs.readFileSync(supPath, 'utf8'));
  const supported = supUnit.bearings.filter((b) => b.support);
  await page.goto(BASE + '/#/new');
  await page.waitForSelector('#unit-file');
  await page.setInputFiles('#unit-file', supPath);
  await page.waitForFunction((n) => document.querySelector('#unit-json').value.includes(n), supUnit.name);
  await page.click('#create-unit');
  await page.waitForURL(/#\/units\/[^/]+$/);
  await page.waitForSelector('svg.unit-drawing');
  const supDraw = await page.evaluate(() => ({
    groups: [...document.querySelectorAll('svg.unit-drawing g.bearing-support')].map((g) => ({ name: g.dataset.support, kxx: Number(g.dataset.kxx),
      kyy: Number(g.dataset.kyy), m: Number(g.dataset.m), c: Number(g.dataset.c), springs: g.querySelectorAll('polyline.spring').length,
      masses: g.querySelectorAll('rect.support-mass').length, dashpots: g.querySelectorAll('g.dashpot').length, ground: g.querySelectorAll('rect.support').length })),
    rigidGround: [...document.querySelectorAll('svg.unit-drawing g.bearings > rect.support')].length,
    labels: [...document.querySelectorAll('svg.unit-drawing text.lbl')].map((t) => t.textContent),
  }));
  check('supports drawing: one bracket group per supported bearing, named, with k and m of the unit',
        supDraw.groups.length === supported.length && supported.every((b, i) => supDraw.groups[i].name === b.name &&
          supDraw.groups[i].kxx === b.support.k[0][0] && supDraw.groups[i].kyy === b.support.k[1][1] && supDraw.groups[i].m === b.support.m),
        JSON.stringify(supDraw.groups));
  check('supports drawing: each bracket has a spring, a damper and a support mass on both sides, then ground',
        supDraw.groups.length > 0 && supDraw.groups.every((g) => g.springs === 2 && g.masses === 2 && g.dashpots === 2 && g.ground === 2), JSON.stringify(supDraw.groups));
  check('supports drawing: the rigidly supported turbine guide keeps its hatched blocks (2)', supDraw.rigidGround === 2, supDraw.rigidGround);
  check('supports drawing: labels "support 1e9 N/m, 5 t" and "support 2e9 N/m, 8 t"',
        supDraw.labels.includes('support 1e9 N/m, 5 t') && supDraw.labels.includes('support 2e9 N/m, 8 t'), JSON.stringify(supDraw.labels));
  const supRows = await page.$$eval('#components-table tr.support-row', (trs) => trs.map((tr) => ({ name: tr.dataset.support, data: tr.cells[3].textContent })));
  check('components: a support row below each supported bearing with k, c and m',
        supRows.length === 2 && supRows[0].name === 'upper generator guide' && supRows[0].data === 'k [[1e9, 0], [0, 1e9]] N/m, c [[90000, 0], [0, 90000]] N·s/m, m 5 t' &&
        supRows[1].data === 'k [[2e9, 0], [0, 2e9]] N/m, c [[160000, 0], [0, 160000]] N·s/m, m 8 t', JSON.stringify(supRows));
  check('key data: bearings on flexible supports counted', /3, 2 on flexible supports/.test(await page.textContent('#key-data')));
  // no geometry bearing, so no bearing-source control: nothing stands in its place
  check('analysis form: no stray "null" where the source control would be', !/null/.test(await page.textContent('#analysis-form')),
        (await page.textContent('#analysis-form')).slice(0, 120));
  await (await page.$('.drawing-card')).scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(ART, 'supports.png'), fullPage: true });

  // Static from the form: the support table equals the result JSON; independent of it, the
  // force on ground is K_s u_s of the unit's support k (readme: "K_s u_s"), and with no lateral
  // load on a support mass it equals the load its bearing carries (statics of the mass).
  const jobDone = async (prev) => {
    await page.waitForFunction((p) => location.hash.split('/')[4] && location.hash.split('/')[4] !== p, prev);
    await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#job')?.dataset.status),
                               null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
    const jid = await page.evaluate(() => location.hash.split('/')[4]);
    const ok = (await page.textContent('#job-status')) === 'succeeded';
    return { jid, ok, res: ok ? await (await page.request.get(BASE + `/api/v1/jobs/${jid}/result`)).json() : {} };
  };
  const cells = (sel) => page.$$eval(sel + ' tbody tr', (trs) => trs.map((tr) => {
    const o = { name: tr.dataset.support };
    for (const td of tr.cells) if (td.dataset.value !== undefined) o[td.dataset.col] = { v: Number(td.dataset.value), text: td.textContent };
    return o;
  }));
  const rel = (a, b, t) => Math.abs(a - b) <= t * Math.max(Math.abs(a), Math.abs(b), 1e-300);
  const shown = (c, t) => rel(parseFloat(c.text), c.v, t || 5e-4); // the rounded text
  await page.selectOption('#an-type', 'static');
  await page.fill('#st-speed', '125');
  await page.fill('#st-modes', '4');
  await page.click('#start-analysis');
  const sj = await jobDone(undefined);
  check('supports: static job succeeded', sj.ok, (await page.textContent('#job-output')).slice(0, 300));
  await page.waitForSelector('#static-supports');
  const sRows = await cells('#static-supports');
  const sJson = sj.res.supports || [];
  check('static supports table: one row per support, values equal to the result JSON (and shown rounded)',
        sRows.length === 2 && sJson.length === 2 && sRows.every((r, j) => r.name === sJson[j].bearing &&
          ['x', 'y', 'fx', 'fy', 'magnitude', 'direction_deg'].every((k) => r[k] && r[k].v === sJson[j][k] && shown(r[k]))),
        JSON.stringify([sRows, sJson]));
  check('static supports: force on ground = K_s u_s of the unit (1e-9)', sRows.length === 2 && sRows.every((r, j) => {
    const k = supported[j].support.k;
    return rel(r.fx.v, k[0][0] * r.x.v + k[0][1] * r.y.v, 1e-9) && rel(r.fy.v, k[1][0] * r.x.v + k[1][1] * r.y.v, 1e-9);
  }), JSON.stringify(sRows.map((r) => [r.fx && r.fx.v, r.x && r.x.v])));
  const sBl = sj.res.bearing_loads || [];
  check('static supports: each carries its bearing\'s load to ground (1e-9)', sRows.length === 2 && sRows.every((r) => {
    const b = sBl.find((x) => x.name === r.name);
    return b && rel(r.fx.v, b.fx, 1e-9) && rel(r.fy.v, b.fy, 1e-9);
  }), JSON.stringify(sBl));

  // Unbalance response from the form: peaks over the sweep and the table at one chosen speed
  // equal the result JSON; independent of its fx: the ground force of a support with diagonal
  // k, c is |fx| = |x| sqrt(kxx^2 + (Omega cxx)^2) (K_s u_s + C_s u_s').
  await page.selectOption('#an-type', 'unbalance_response');
  await page.fill('#ur-from', '5');
  await page.fill('#ur-to', '250');
  await page.fill('#ur-steps', '50');
  await page.click('#start-analysis');
  const uj = await jobDone(sj.jid);
  check('supports: unbalance job succeeded', uj.ok, (await page.textContent('#job-output')).slice(0, 300));
  await page.waitForSelector('#unbalance-supports-peaks');
  const uJson = uj.res.supports || [];
  const sp = uj.res.speed_rpm || [];
  const maxAbs = (a) => Math.max(...a.map(Math.abs));
  const pRows = await cells('#unbalance-supports-peaks');
  check('unbalance supports peaks: per support the peak |x|, |y|, orbit major and ground force of the result JSON',
        pRows.length === 2 && uJson.length === 2 && pRows.every((r, j) => r.name === uJson[j].bearing && r.x.v === maxAbs(uJson[j].x.amplitude) &&
          r.y.v === maxAbs(uJson[j].y.amplitude) && r.major.v === maxAbs(uJson[j].major) && r.max.v === maxAbs(uJson[j].max) && shown(r.max, 1e-3)),
        JSON.stringify(pRows));
  const iAt = sp.findIndex((v) => Math.abs(v - 125) < 3); // 5 + 5 * 24 = 125 rpm
  await page.selectOption('#support-speed', String(iAt));
  await page.waitForFunction((s) => document.querySelector('#unbalance-supports-at caption')?.textContent.includes(s + ' rpm'), String(+sp[iAt].toPrecision(5)));
  const aRows = await cells('#unbalance-supports-at');
  check(`unbalance supports at ${sp[iAt]} rpm: amplitudes, phases and ground forces of the result JSON`,
        iAt >= 0 && aRows.length === 2 && aRows.every((r, j) => { const s = uJson[j]; return r.x.v === s.x.amplitude[iAt] && r.x_phase.v === s.x.phase_deg[iAt] &&
          r.y.v === s.y.amplitude[iAt] && r.y_phase.v === s.y.phase_deg[iAt] && r.major.v === s.major[iAt] && r.fx.v === s.fx.amplitude[iAt] &&
          r.fy.v === s.fy.amplitude[iAt] && r.max.v === s.max[iAt] && shown(r.x) && shown(r.fx); }), JSON.stringify(aRows));
  const Om = sp[iAt] * Math.PI / 30;
  check('unbalance supports: |Fx| = |x| sqrt(kxx² + (Ω cxx)²) of the unit (1e-9)', aRows.length === 2 && aRows.every((r, j) => {
    const s = supported[j].support;
    return rel(r.fx.v, r.x.v * Math.hypot(s.k[0][0], Om * s.c[0][0]), 1e-9) && rel(r.fy.v, r.y.v * Math.hypot(s.k[1][1], Om * s.c[1][1]), 1e-9);
  }), JSON.stringify(aRows.map((r) => [r.fx && r.fx.v, r.x && r.x.v])));
  check('unbalance: the supports get no generic "1, 2" table', !(await page.$('#response-supports')));
  // the two support plots (api/plot/unbalance.c) load for a unit with supports
  const spw = [];
  for (const name of ['support-response', 'support-forces']) {
    try {
      await page.waitForFunction((n) => { const i = document.querySelector(`img[data-plot="${n}"]`); return i && i.complete && i.naturalWidth > 0; }, name, { timeout: 20000 });
      spw.push(await page.$eval(`img[data-plot="${name}"]`, (i) => i.naturalWidth));
    } catch (e) { spw.push(0); }
  }
  check('unbalance with supports: support-response and support-forces plots loaded', spw.every((w) => w > 0), JSON.stringify(spw));
  await (await page.$('#unbalance-supports')).scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(ART, 'supports-unbalance.png'), fullPage: true });

  // Modal from the form: the selected mode's support motion (|x| of the shape's supports).
  await page.selectOption('#an-type', 'modal');
  await page.fill('#md-speed', '125');
  await page.fill('#md-modes', '3');
  await page.click('#start-analysis');
  const mj = await jobDone(uj.jid);
  check('supports: modal job succeeded', mj.ok, (await page.textContent('#job-output')).slice(0, 300));
  await page.waitForSelector('#mode-supports');
  await page.selectOption('#mode-select', '2');
  await page.waitForFunction(() => /mode 2\b/.test(document.querySelector('#mode-supports caption')?.textContent || ''));
  const mRows = await cells('#mode-supports');
  const m2 = ((mj.res.modes || [])[1] || {}).supports || [];
  check('modal: mode 2 support motion |x|, |y| of the shape\'s supports in the result JSON',
        mRows.length === 2 && m2.length === 2 && mRows.every((r, j) => r.name === m2[j].bearing &&
          rel(r.x.v, Math.hypot(m2[j].x.re, m2[j].x.im), 1e-12) && rel(r.y.v, Math.hypot(m2[j].y.re, m2[j].y.im), 1e-12)), JSON.stringify([mRows, m2]));

  // 9. Bearing loads from the rotor's statics ("load": {"from": "static"}): the bearing panel
  //    says where each load comes from instead of a typed force.
  const slPath = path.join(exDir, 'kaplan_45mw_static_loads.json');
  const slUnit = JSON.parse(fs.readFileSync(slPath, 'utf8'));
  const slPost = await page.request.post(BASE + '/api/v1/units', { data: slUnit });
  check('static-load example stored', slPost.status() === 201, slPost.status());
  const slId = (await slPost.json()).id;
  await page.goto(BASE + '/#/units/' + slId);
  await page.waitForSelector('svg.unit-drawing');
  const slText = await page.evaluate(() => document.body.textContent);
  const nStatic = slUnit.bearings.filter((b) => b.geometry && b.geometry.load && b.geometry.load.from === 'static').length;
  check('bearing panel: loads taken from the static solution are named as such',
        nStatic > 0 && (slText.match(/from the rotor's static solution at each speed/g) || []).length === nStatic, nStatic);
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
