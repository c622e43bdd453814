// tests/browser/design.test.mjs — the design analyses on the dashboard, in Debian chromium via
// playwright-core against the server at HYDROROTOR_URL: the analysis form offers what
// GET /api/v1/analyses lists (every request-type analysis with a form; no copy of the list in
// web/), the 45 MW example's mass properties run from the form (its summary table shows the
// mass the result document states, its mass-distribution plot loads), and the undamped critical
// speed map and the FRF run from the form and show their plots — at desktop and phone width,
// with no console errors.
// Screenshots: artifacts/design.png, artifacts/design-phone.png. Ends with "N passed, N failed".

import fs from 'node:fs';
import path from 'node:path';
import { ROOT, BASE, ART, TIMEOUT_JOB_MS, check, run } from './harness.mjs';

async function plotLoaded(page, name) {
  try {
    await page.waitForFunction((n) => { const i = document.querySelector(`img[data-plot="${n}"]`); return i && i.complete && i.naturalWidth > 0; },
                               name, { timeout: 30000 });
    return true;
  } catch (e) {
    return false;
  }
}

async function runFromForm(page, type) {
  await page.selectOption('#an-type', type);
  const prev = await page.evaluate(() => location.hash);
  await page.click('#start-analysis');
  await page.waitForFunction((p) => location.hash !== p && /\/jobs\//.test(location.hash), prev);
  await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#job')?.dataset.status),
                             null, { timeout: TIMEOUT_JOB_MS, polling: 200 });
  return page.evaluate(() => location.hash.split('/')[4]);
}

await run('design', async (browser, state) => {
  const errors = [];
  for (const [vw, shot] of [[1280, 'design.png'], [390, 'design-phone.png']]) {
    const context = await browser.newContext({ viewport: { width: vw, height: 900 } });
    const page = await context.newPage();
    state.page = page;
    page.setDefaultTimeout(20000);
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(e.message));
    const unit = JSON.parse(fs.readFileSync(path.join(ROOT, 'examples/kaplan_45mw.json'), 'utf8'));
    const u = await page.request.post(BASE + '/api/v1/units', { data: unit });
    check(`${vw} px: 45 MW unit stored`, u.status() === 201, u.status());
    const id = (await u.json()).id;
    await page.goto(BASE + `/#/units/${id}`);
    await page.waitForSelector('#an-type');

    // the form's types are the server's: every listed analysis the form has is offered
    const catalog = await (await page.request.get(BASE + '/api/v1/analyses')).json();
    const offered = await page.$$eval('#an-type option', (os) => os.map((o) => o.value));
    const listed = new Set(catalog.analyses.map((a) => a.type));
    check(`${vw} px: every offered type is one GET /api/v1/analyses lists`, offered.every((t) => listed.has(t)), JSON.stringify(offered));
    check(`${vw} px: mass_properties and ucs are offered`, offered.includes('mass_properties') && offered.includes('ucs'));

    const jid = await runFromForm(page, 'mass_properties');
    const st = await page.textContent('#job-status');
    check(`${vw} px: mass_properties job succeeded`, st === 'succeeded', st);
    const res = await (await page.request.get(BASE + `/api/v1/jobs/${jid}/result`)).json();
    const summary = await page.textContent('#mass-summary');
    const tonnes = (res.mass / 1e3).toPrecision(5).replace(/\.?0+$/, '');
    check(`${vw} px: the summary shows the result's mass (${tonnes} t)`, summary.includes(tonnes + ' t'), summary.slice(0, 200));
    check(`${vw} px: the rigid bodies table lists the unit's ${unit.rigid_bodies.length} bodies`,
          (await page.$$('#mass-bodies tbody tr')).length === unit.rigid_bodies.length);
    check(`${vw} px: mass-distribution plot loaded`, await plotLoaded(page, 'mass-distribution'));
    await page.waitForTimeout(200);
    await page.screenshot({ path: path.join(ART, shot), fullPage: true });

    if (vw === 1280) {
      await runFromForm(page, 'ucs');
      const su = await page.textContent('#job-status');
      check('ucs job from the form succeeded', su === 'succeeded', su);
      check('ucs plot loaded', await plotLoaded(page, 'ucs'));
      // the FRF from the form: force at the runner, response at a guide bearing
      await page.selectOption('#an-type', 'frf');
      const comps = await page.$$eval('#frf-in option', (os) => os.map((o) => o.value));
      const names = [...unit.rigid_bodies.map((b) => b.name), ...unit.bearings.map((b) => b.name), 'turbine'];
      check('frf form offers the unit\'s named components', names.every((n) => comps.includes(n)), JSON.stringify(comps));
      const fjid = await runFromForm(page, 'frf');
      const sf = await page.textContent('#job-status');
      check('frf job from the form succeeded', sf === 'succeeded', sf);
      const fr = await (await page.request.get(BASE + `/api/v1/jobs/${fjid}/result`)).json();
      check('frf result has one output over 400 frequencies', fr.outputs && fr.outputs.length === 1 && fr.frequency_hz.length === 400);
      check('frf plots loaded', (await plotLoaded(page, 'frf')) && (await plotLoaded(page, 'frf-nyquist')));
    }
    // no horizontal scroll at phone width (the page, not its scroll regions)
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    check(`${vw} px: no horizontal page overflow (${overflow} px)`, overflow <= 1);
    await context.close();
  }
  check('no console or page errors', errors.length === 0, errors.slice(0, 3).join(' | '));
});
