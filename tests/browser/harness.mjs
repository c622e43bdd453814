// tests/browser/harness.mjs — what a *.test.mjs here shares (run.sh runs only *.test.mjs, so
// this is no test): the server's URL, the artifacts dir, counted checks, Debian chromium
// launched headless, and the run wrapped so that an exception is one failed check with a
// screenshot and the last line is always "N passed, N failed".

import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const ROOT = path.resolve(here, '..', '..');
export const BASE = (process.env.HYDROROTOR_URL || 'http://127.0.0.1:8080').replace(/\/$/, '');
export const ART = path.join(here, 'artifacts');
export const TIMEOUT_JOB_MS = Number(process.env.HYDROROTOR_BROWSER_JOB_TIMEOUT_MS || 180000);

let passed = 0;
let failed = 0;
export function check(name, cond, detail) {
  if (cond) { passed++; console.log('ok   - ' + name); }
  else { failed++; console.log('FAIL - ' + name + (detail !== undefined ? ': ' + detail : '')); }
}

// Run flow(browser, state) — state.page is screenshotted as artifacts/NAME-failure.png when
// flow throws — then close the browser, print the counts and exit.
export async function run(name, flow) {
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
           '--disable-sync', '--no-first-run', '--disable-quic'],
  });
  const state = { page: null };
  try {
    fs.mkdirSync(ART, { recursive: true });
    await flow(browser, state);
  } catch (e) {
    check(name + ' flow ran to the end', false, e && e.message ? e.message.split('\n')[0] : String(e));
    try { if (state.page) await state.page.screenshot({ path: path.join(ART, name + '-failure.png'), fullPage: true }); } catch (e2) { /* nothing more */ }
  } finally {
    await browser.close();
  }
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}
