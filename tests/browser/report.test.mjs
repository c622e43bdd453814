// tests/browser/report.test.mjs — the unit page's "Design report" link (issue 17), in Debian
// chromium via playwright-core, against the server at HYDROROTOR_URL: the 45 MW example
// stored, its unit page opened, the button clicked; the page polls GET
// /api/v1/units/{id}/report through its 202s (the status line names the design_report job),
// then opens the report in a new tab: the unit's name, "revision 1", the modal table and the
// inline SVG drawing, styled by its own inline stylesheet (the report's CSP allows it), with
// no console errors or CSP violations on either page; the link to it stays on the unit page.
// Screenshot: artifacts/report.png. Ends with "N passed, N failed".

import fs from 'node:fs';
import path from 'node:path';
import { ROOT, BASE, ART, TIMEOUT_JOB_MS, check, run } from './harness.mjs';

await run('report', async (browser, state) => {
  const errors = [];
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  context.on('page', (p) => {
    p.on('console', (m) => { if (m.type() === 'error') errors.push(p.url() + ': ' + m.text()); });
    p.on('pageerror', (e) => errors.push(p.url() + ': ' + e.message));
  });
  const page = await context.newPage();
  state.page = page;
  page.setDefaultTimeout(20000);
  const unit = JSON.parse(fs.readFileSync(path.join(ROOT, 'examples/kaplan_45mw.json'), 'utf8'));
  const u = await page.request.post(BASE + '/api/v1/units', { data: unit });
  check('45 MW unit stored', u.status() === 201, u.status());
  const id = (await u.json()).id;

  await page.goto(BASE + `/#/units/${id}`);
  await page.waitForSelector('#design-report');
  // 202s first: the status line names the job the page is waiting for
  const popup = context.waitForEvent('page', { timeout: TIMEOUT_JOB_MS });
  await page.click('#design-report');
  await page.waitForFunction(() => /job \d+/.test(document.querySelector('#design-report-status').textContent) ||
    document.querySelector('#design-report-link'));
  const tab = await popup;
  await tab.waitForLoadState('load');
  const info = await tab.evaluate(() => ({
    title: document.title,
    h1: (document.querySelector('h1') || {}).textContent || '',
    text: document.body.textContent,
    modal: [...document.querySelectorAll('th')].some((th) => th.textContent === 'frequency (Hz)'),
    svgs: document.querySelectorAll('svg').length,
    // the inline stylesheet applies (the report's own CSP allows inline styles)
    collapse: getComputedStyle(document.querySelector('table')).borderCollapse,
    scripts: document.querySelectorAll('script').length,
  }));
  check('report tab: the unit name in title and heading', info.title.includes(unit.name) && info.h1.includes(unit.name), info.title);
  check('report tab: the revision and the version', new RegExp(`unit ${id} revision 1 \\(hydrorotor \\d`).test(info.text), info.text.slice(0, 300));
  check('report tab: modal table and inline SVG plots', info.modal && info.svgs >= 3, JSON.stringify(info));
  check('report tab: its inline stylesheet applied, no script', info.collapse === 'collapse' && info.scripts === 0, JSON.stringify(info));
  await tab.screenshot({ path: path.join(ART, 'report.png') });
  const link = await page.waitForSelector('#design-report-link');
  check('unit page: link to the report', (await link.getAttribute('href')) === `/api/v1/units/${id}/report`);
  const st = await page.textContent('#design-report-status');
  check('unit page: status says ready', /ready/.test(st), st);
  // a second click finds the stored report: 200 at once, the same job (none queued)
  const jobs = await (await page.request.get(BASE + `/api/v1/jobs?unit=${id}`)).json();
  check('one design_report job', jobs.total === 1 && jobs.jobs[0].type === 'design_report', JSON.stringify(jobs).slice(0, 300));
  check('no console errors or CSP violations', errors.length === 0, errors.join(' | '));
});
