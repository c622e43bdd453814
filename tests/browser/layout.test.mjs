// tests/browser/layout.test.mjs — the dashboard on a phone and with assistive technology
// (issue 15), in Debian chromium via playwright-core, against the server at HYDROROTOR_URL:
//   * at 1280 and 390 px wide, the home page, the unit page and a job page have no horizontal
//     scroll (scrollWidth <= the viewport) and every plot image fits the viewport;
//   * axe-core (pinned in package.json, injected into the page) reports no violation of impact
//     "serious" or "critical" on those pages at both widths, nor a missing h1 or an empty
//     table header;
//   * keyboard focus is visible on every element Tab reaches (an outline or a box shadow),
//     the JSON editor included;
//   * the measurement forms: bearing loads and identification preset the unit's standstill
//     (0 rpm) record as the reference and say so; the upload form marks title and sample rate
//     required, as the server requires them (server/handlers_measurements.c);
//   * the plot query options over HTTP: ?fmax_hz= narrows the Campbell diagram, a bad value is
//     a 400 naming the parameter, the s-plane and mode-orbits plots are served.
// Screenshots: artifacts/layout-{home,unit,job}-{1280,390}.png. Ends with "N passed, N failed".

import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '..', '..');
const BASE = (process.env.HYDROROTOR_URL || 'http://127.0.0.1:8080').replace(/\/$/, '');
const ART = path.join(here, 'artifacts');
const AXE = fs.readFileSync(path.join(here, 'node_modules', 'axe-core', 'axe.min.js'), 'utf8');
const TIMEOUT_JOB_MS = Number(process.env.HYDROROTOR_BROWSER_JOB_TIMEOUT_MS || 180000);

let passed = 0;
let failed = 0;
function check(name, cond, detail) {
  if (cond) { passed++; console.log('ok   - ' + name); }
  else { failed++; console.log('FAIL - ' + name + (detail !== undefined ? ': ' + detail : '')); }
}
const readJson = (rel) => JSON.parse(fs.readFileSync(path.join(root, rel), 'utf8'));

async function waitJob(request, jid) {
  const t0 = Date.now();
  for (;;) {
    const r = await request.get(BASE + '/api/v1/jobs/' + jid);
    const j = await r.json();
    if (['succeeded', 'failed', 'cancelled'].includes(j.status)) return j.status;
    if (Date.now() - t0 > TIMEOUT_JOB_MS) return 'timeout';
    await new Promise((res) => setTimeout(res, 300));
  }
}

// axe-core on the page as it is: the violations of impact serious or critical.
async function axeSerious(page) {
  await page.evaluate(AXE);
  return page.evaluate(async () => {
    // eslint-disable-next-line no-undef
    const r = await axe.run(document, { resultTypes: ['violations'] });
    // serious and critical, and the two the issue names whatever axe rates them
    const named = ['page-has-heading-one', 'empty-table-header'];
    return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical' || named.includes(v.id))
      .map((v) => v.id + ' (' + v.impact + '): ' + v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', '));
  });
}

// Tab through the page; every element that takes focus must show it.
async function focusVisible(page, max) {
  const bad = [];
  let seen = 0;
  await page.evaluate(() => { document.activeElement && document.activeElement.blur(); window.scrollTo(0, 0); });
  for (let i = 0; i < max; i++) {
    await page.keyboard.press('Tab');
    const r = await page.evaluate(() => {
      const e = document.activeElement;
      if (!e || e === document.body) return null;
      const ring = (x) => { const s = getComputedStyle(x); return (s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) > 0) || (s.boxShadow && s.boxShadow !== 'none'); };
      // the element's own ring, or its box's (:focus-within, e.g. the JSON editor)
      const shown = ring(e) || (e.parentElement && e.parentElement.matches(':focus-within') && ring(e.parentElement));
      return { shown, what: e.tagName.toLowerCase() + (e.id ? '#' + e.id : '') + (e.className && typeof e.className === 'string' ? '.' + e.className.split(' ')[0] : '') };
    });
    if (!r) continue;
    seen++;
    if (!r.shown && !bad.includes(r.what)) bad.push(r.what);
  }
  return { seen, bad };
}

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
         '--disable-sync', '--no-first-run', '--disable-quic'],
});
let page;
try {
  fs.mkdirSync(ART, { recursive: true });
  // axe-core is injected by evaluation; the dashboard's CSP stays on (no bypass).
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, deviceScaleFactor: 1 });
  page = await context.newPage();
  page.setDefaultTimeout(20000);
  const req = page.request;

  // A unit with measurements and a finished modal and Campbell job.
  const u = await req.post(BASE + '/api/v1/units', { data: readJson('examples/measurements/porsi_unit.json') });
  check('porsi unit stored', u.status() === 201, u.status());
  const unitId = (await u.json()).id;
  const ids = {};
  for (const name of ['porsi_standstill', 'porsi_operating']) {
    const m = await req.post(BASE + `/api/v1/units/${unitId}/measurements`, { data: readJson(`examples/measurements/${name}.json`) });
    check(`${name} uploaded`, m.status() === 201, m.status() + ' ' + (await m.text()).slice(0, 200));
    ids[name] = (await m.json()).id;
  }
  const k = await req.post(BASE + '/api/v1/units', { data: readJson('examples/kaplan_45mw.json') });
  const kId = (await k.json()).id;
  const cj = await req.post(BASE + `/api/v1/units/${kId}/analyses`, { data: readJson('examples/requests/kaplan_45mw_campbell.json') });
  const cjid = (await cj.json()).id;
  const mj = await req.post(BASE + `/api/v1/units/${kId}/analyses`, { data: readJson('examples/requests/kaplan_45mw_modal.json') });
  const mjid = (await mj.json()).id;
  check('Campbell job succeeded', (await waitJob(req, cjid)) === 'succeeded');
  check('modal job succeeded', (await waitJob(req, mjid)) === 'succeeded');

  // Plot options over HTTP.
  const svgOf = async (q) => { const r = await req.get(BASE + `/api/v1/jobs/${cjid}/plots/${q}`); return { s: r.status(), t: await r.text() }; };
  const def = await svgOf('campbell.svg');
  const narrow = await svgOf('campbell.svg?fmax_hz=5');
  check('campbell ?fmax_hz=5: 200, a different diagram ending at 300 rpm',
        narrow.s === 200 && narrow.t !== def.t && narrow.t.includes('>300<'), narrow.s);
  const badq = await svgOf('campbell.svg?fmax_hz=abc');
  check('campbell ?fmax_hz=abc: 400 naming fmax_hz', badq.s === 400 && /fmax_hz/.test(badq.t), badq.s + ' ' + badq.t.slice(0, 200));
  const wrong = await svgOf('stability.svg?fmax_hz=5');
  check('stability ?fmax_hz=5: 400, the option belongs to the campbell plot', wrong.s === 400 && /campbell plot/.test(wrong.t), wrong.s + ' ' + wrong.t.slice(0, 200));
  const logd = await svgOf('stability.svg?damping=log_decrement');
  check('stability ?damping=log_decrement: 200, δ axis', logd.s === 200 && logd.t.includes('logarithmic decrement'), logd.s);
  const sp = await svgOf('s-plane.svg');
  check('campbell s-plane plot served', sp.s === 200 && sp.t.includes('Root locus in the s-plane'), sp.s);
  const mo = await req.get(BASE + `/api/v1/jobs/${mjid}/plots/mode-orbits.svg?mode=2`);
  check('modal mode-orbits plot served', mo.status() === 200 && (await mo.text()).includes('Mode 2 orbits'), mo.status());

  const pages = [
    ['home', '/#/', '#units-table'],
    ['unit', `/#/units/${unitId}`, '#meas-list table, #meas-list p'],
    ['job', `/#/units/${kId}/jobs/${cjid}`, 'img[data-plot="campbell"]'],
  ];
  for (const width of [1280, 390]) {
    await page.setViewportSize({ width, height: 900 });
    for (const [name, url, ready] of pages) {
      await page.goto(BASE + url, { waitUntil: 'load' });
      await page.waitForSelector(ready);
      if (name === 'job') {
        await page.waitForFunction(() => [...document.querySelectorAll('.plots img')].every((i) => i.complete), null, { timeout: 20000 });
      }
      const geo = await page.evaluate(() => ({
        sw: document.documentElement.scrollWidth, vw: window.innerWidth,
        wide: [...document.querySelectorAll('body *')].filter((e) => e.getBoundingClientRect().right > window.innerWidth + 1)
          .slice(0, 5).map((e) => e.tagName.toLowerCase() + (e.id ? '#' + e.id : '') + ' ' + Math.round(e.getBoundingClientRect().right)),
        plots: [...document.querySelectorAll('.plots img')].map((i) => Math.round(i.getBoundingClientRect().right)),
      }));
      check(`${name} at ${width} px: no horizontal scroll (scrollWidth ${geo.sw})`, geo.sw <= geo.vw, JSON.stringify(geo.wide));
      if (name === 'job') {
        check(`job at ${width} px: the plots scale into the viewport`, geo.plots.length >= 3 && geo.plots.every((r) => r <= geo.vw), JSON.stringify(geo.plots));
      }
      const v = await axeSerious(page);
      check(`${name} at ${width} px: axe-core finds nothing serious or critical`, v.length === 0, JSON.stringify(v));
      await page.screenshot({ path: path.join(ART, `layout-${name}-${width}.png`), fullPage: true });
    }
  }

  // The plot controls of the job page: the Campbell frequency axis, zeta or delta, the mode
  // selector driving the mode shape and its orbits.
  await page.setViewportSize({ width: 1280, height: 900 });
  await page.goto(BASE + `/#/units/${kId}/jobs/${cjid}`);
  await page.waitForSelector('#fmax-campbell');
  await page.fill('#fmax-campbell', '5');
  await page.dispatchEvent('#fmax-campbell', 'change');
  const loaded = (sel) => page.waitForFunction((q) => { const i = document.querySelector(q); return i && i.complete && i.naturalWidth > 0; }, sel, { timeout: 20000 }).then(() => true, () => false);
  const cSrc = await page.$eval('img[data-plot="campbell"]', (i) => i.getAttribute('src'));
  check('Campbell "frequency axis up to" 5 Hz asks for ?fmax_hz=5 and loads', /\?fmax_hz=5$/.test(cSrc) && (await loaded('img[data-plot="campbell"]')), cSrc);
  await page.selectOption('#damping-stability', 'log_decrement');
  const sSrc = await page.$eval('img[data-plot="stability"]', (i) => i.getAttribute('src'));
  check('stability axis: log decrement asks for ?damping=log_decrement and loads', /damping=log_decrement/.test(sSrc) && (await loaded('img[data-plot="stability"]')), sSrc);
  check('Campbell job shows the s-plane root locus', await loaded('img[data-plot="s-plane"]'));
  await page.goto(BASE + `/#/units/${kId}/jobs/${mjid}`);
  await page.waitForSelector('#mode-select');
  await page.selectOption('#mode-select', '3');
  const oSrc = await page.$eval('img[data-plot="mode-orbits"]', (i) => i.getAttribute('src'));
  check('modal job: the mode selector drives the mode orbits (?mode=3)', /mode-orbits\.svg\?mode=3$/.test(oSrc) && (await loaded('img[data-plot="mode-orbits"]')), oSrc);

  // Visible focus: the unit page (forms, measurement card) and the new-unit JSON editor.
  await page.setViewportSize({ width: 1280, height: 900 });
  await page.goto(BASE + `/#/units/${unitId}`);
  await page.waitForSelector('#analysis-form');
  const f1 = await focusVisible(page, 60);
  check(`unit page: focus visible on every element Tab reaches (${f1.seen})`, f1.seen >= 20 && f1.bad.length === 0, JSON.stringify(f1.bad));
  await page.goto(BASE + '/#/new');
  await page.waitForSelector('#unit-json');
  await page.focus('#unit-json');
  await page.keyboard.press('Shift+Tab');
  await page.keyboard.press('Tab');
  const ed = await page.evaluate(() => {
    const e = document.activeElement;
    const s = getComputedStyle(e);
    const box = e.closest('.json-editor') || e.parentElement;
    const bs = box ? getComputedStyle(box) : s;
    return { id: e.id, own: (s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) > 0) || s.boxShadow !== 'none',
             box: (bs.outlineStyle !== 'none' && parseFloat(bs.outlineWidth) > 0) || bs.boxShadow !== 'none' };
  });
  check('JSON editor: keyboard focus is visible', ed.id === 'unit-json' && (ed.own || ed.box), JSON.stringify(ed));
  const f2 = await focusVisible(page, 30);
  check(`new-unit page: focus visible on every element Tab reaches (${f2.seen})`, f2.seen >= 5 && f2.bad.length === 0, JSON.stringify(f2.bad));

  // Measurement forms: the standstill record is the default reference, and the form says so.
  await page.goto(BASE + `/#/units/${unitId}`);
  await page.waitForSelector('#analysis-form');
  await page.waitForFunction((sid) => [...document.querySelectorAll('#bl-ref option')].some((o) => o.value === String(sid)), ids.porsi_standstill);
  for (const [type, sel] of [['bearing_load', '#bl-ref'], ['bearing_identification', '#bi-ref']]) {
    await page.selectOption('#an-type', type);
    const r = await page.evaluate((s) => {
      const e = document.querySelector(s);
      const u = e && e.closest('label') ? e.closest('label').querySelector('.funit') : null;
      const note = u ? u.textContent : '';
      return { value: e ? e.value : null, note };
    }, sel);
    check(`${type}: reference preset to the standstill record #${ids.porsi_standstill}`, r.value === String(ids.porsi_standstill), JSON.stringify(r));
    check(`${type}: the form says the reference is the 0 rpm standstill record`, /standstill/.test(r.note) && /0 rpm/.test(r.note), r.note);
  }
  // the preset reference gives the true static loads: examples/README.md, porsi_operating.json
  // carries upper (35 500, -16 700) N, lower (-17 950, 7 900) N: |F| = 39.23 and 19.61 kN
  // (paper A's 4 t upper / 2 t lower, scripts/make_synthetic_measurements.py)
  await page.selectOption('#an-type', 'bearing_load');
  await page.selectOption('#bl-meas', String(ids.porsi_operating));
  const prevHash = await page.evaluate(() => location.hash);
  await page.click('#start-analysis');
  await page.waitForFunction((h0) => location.hash !== h0 && /\/jobs\//.test(location.hash), prevHash);
  const bj = await page.evaluate(() => location.hash.split('/')[4]);
  check('bearing-load job from the form succeeded', (await waitJob(req, bj)) === 'succeeded');
  const bres = await (await req.get(BASE + `/api/v1/jobs/${bj}/result`)).json();
  const mags = (bres.bearings || []).map((b) => b.mean_magnitude);
  const stored = await (await req.get(BASE + `/api/v1/jobs/${bj}`)).json();
  check(`bearing loads with the preset reference: ${mags.map((m) => (m / 1e3).toFixed(2)).join(', ')} kN ≈ 39.23, 19.61 kN (1 %)`,
        mags.length === 2 && Math.abs(mags[0] / Math.hypot(35500, 16700) - 1) < 0.01 && Math.abs(mags[1] / Math.hypot(17950, 7900) - 1) < 0.01 &&
        (stored.request || {}).reference_measurement_id === ids.porsi_standstill, JSON.stringify([mags, stored.request]));
  await page.goto(BASE + `/#/units/${unitId}`);
  await page.waitForSelector('#analysis-form');
  const labels = await page.evaluate(() => [...document.querySelectorAll('label[for="meas-title"], label[for="meas-rate"], label[for="meas-speed"]')]
    .map((l) => l.textContent.trim()));
  check('upload form: title and sample rate marked required, speed optional',
        labels.length === 3 && /required/.test(labels[0]) && /required/.test(labels[1]) && /optional/.test(labels[2]), JSON.stringify(labels));
  const req1 = await page.evaluate(() => [document.querySelector('#meas-title').required, document.querySelector('#meas-rate').required]);
  check('upload form: title and sample rate inputs carry required', req1[0] && req1[1], JSON.stringify(req1));
} catch (e) {
  check('layout flow ran to the end', false, e && e.message ? e.message.split('\n')[0] : String(e));
  try { if (page) await page.screenshot({ path: path.join(ART, 'layout-failure.png'), fullPage: true }); } catch (e2) { /* nothing more */ }
} finally {
  await browser.close();
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
