// Drives the dashboard of a running `aerie demo --http ... --no-auto-start` in Debian's Chromium
// (headless, through playwright-core; no browser download): the page loads without console
// errors, the map shows three MAVs and the fleet table three rows that update, a fleet START
// without the token is refused (401) and changes nothing, the same START with the token is
// accepted and the MAVs take off and move. Screenshots go to OUT_DIR.
//
// usage: node dashboard_browser.mjs NODE_DIR URL TOKEN_FILE OUT_DIR
//   NODE_DIR: where `npm install --prefix NODE_DIR playwright-core` put it
import { mkdtempSync, readFileSync, mkdirSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

const [nodeDir, url, tokenFile, outDir] = process.argv.slice(2);
if (!nodeDir || !url || !tokenFile || !outDir) {
  console.error('usage: node dashboard_browser.mjs NODE_DIR URL TOKEN_FILE OUT_DIR');
  process.exit(2);
}
const { chromium } = createRequire(join(resolve(nodeDir), 'package.json'))('playwright-core');
mkdirSync(outDir, { recursive: true });
const profile = mkdtempSync(join(tmpdir(), 'aerie-chromium-'));
let failures = 0;
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
};

const context = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  viewport: { width: 1280, height: 1300 },
});
try {
  const page = context.pages()[0] || await context.newPage();
  const consoleErrors = [];
  let expect401 = false;
  page.on('console', (msg) => {
    if (msg.type() !== 'error') return;
    // The refused command's 401 is logged by Chromium as a failed resource; it is the point.
    if (expect401 && msg.text().includes('401')) return;
    consoleErrors.push(`${msg.text()} (${msg.location().url})`);
  });
  page.on('pageerror', (err) => consoleErrors.push(`page error: ${err.message}`));

  const response = await page.goto(url, { waitUntil: 'load' });
  check(response && response.status() === 200, `page loads (${response && response.status()})`);
  await page.waitForFunction(() => document.querySelectorAll('#fleet tbody tr').length === 3,
                             null, { timeout: 30000 });
  check(true, 'the fleet table has three rows');
  await page.waitForFunction(() => JSON.parse(document.querySelector('#map').dataset.mavs || '[]').length === 3,
                             null, { timeout: 30000 });
  const mavsAt = () => page.evaluate(() => JSON.parse(document.querySelector('#map').dataset.mavs));
  const rowsText = () => page.evaluate(() => [...document.querySelectorAll('#fleet tbody tr')].map((r) => r.textContent));
  const before = await mavsAt();
  check(before.length === 3 && new Set(before.map((m) => m.id)).size === 3, `the map shows three MAVs: ${JSON.stringify(before)}`);
  const rows0 = await rowsText();
  const states0 = await page.evaluate(() => window.aerieDashboard.states);
  await page.waitForFunction((n) => window.aerieDashboard.states >= n + 10, states0, { timeout: 30000 });
  check(true, 'at least 10 state pushes arrived over the WebSocket');
  await page.waitForFunction((r0) => {
    const now = [...document.querySelectorAll('#fleet tbody tr')].map((r) => r.textContent);
    return now.some((t, i) => t !== r0[i]);
  }, rows0, { timeout: 30000 });
  check(true, 'the fleet table rows update');
  await page.screenshot({ path: join(outDir, 'dashboard-before-start.png'), fullPage: true });

  const statesOf = () => page.evaluate(() => window.aerieDashboard.state.mavs.map((m) => m.mission_state));
  const idle0 = await statesOf();
  check(idle0.every((s) => s === 'IDLE'), `the mission has not started: ${idle0}`);

  // Fleet START without the token: from the page (with its confirmation step) and by fetch.
  expect401 = true;
  await page.fill('#token', '');
  await page.click('#fleet-controls button[data-command="start"]');
  check(await page.isVisible('#fleet-controls .confirm'), 'a fleet-wide command asks for confirmation');
  await page.click('#fleet-controls .confirm .yes');
  await page.waitForFunction(() => /401/.test(document.querySelector('#fleet-reply').textContent), null, { timeout: 15000 });
  check(true, `refused without the token: "${await page.textContent('#fleet-reply')}"`);
  const direct = await page.evaluate(async () => {
    const r = await fetch('/api/command', { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                            body: JSON.stringify({ target: 'fleet', command: 'start' }) });
    return r.status;
  });
  check(direct === 401, `the same request without a token by fetch: ${direct}`);
  // Nothing changed: a few seconds of pushes later every MAV still waits, no START was logged.
  const statesNow = await page.evaluate(() => window.aerieDashboard.states);
  await page.waitForFunction((n) => window.aerieDashboard.states >= n + 20, statesNow, { timeout: 30000 });
  const idle1 = await statesOf();
  check(idle1.every((s) => s === 'IDLE'), `nothing started without the token: ${idle1}`);
  const started0 = await page.evaluate(() => [...window.aerieDashboard.events.values()].some((e) => /START to FLEET/.test(e.text)));
  check(!started0, 'no START was logged by the ground station');
  expect401 = false;

  // With the token.
  const token = readFileSync(tokenFile, 'utf8').trim();
  await page.fill('#token', token);
  await page.dispatchEvent('#token', 'change');
  await page.click('#fleet-controls button[data-command="start"]');
  await page.click('#fleet-controls .confirm .yes');
  await page.waitForFunction(() => /accepted/.test(document.querySelector('#fleet-reply').textContent), null, { timeout: 15000 });
  check(true, `accepted with the token: "${await page.textContent('#fleet-reply')}"`);
  await page.waitForFunction(() => window.aerieDashboard.state.mavs.every((m) => m.mission_state && m.mission_state !== 'IDLE'),
                             null, { timeout: 60000 });
  check(true, `the mission started: ${await statesOf()}`);
  await page.waitForFunction((b) => {
    const now = JSON.parse(document.querySelector('#map').dataset.mavs);
    return now.length === 3 && now.every((m) => {
      const was = b.find((x) => x.id === m.id);
      return was && Math.hypot(m.x - was.x, m.y - was.y) > 5;
    });
  }, before, { timeout: 90000 });
  const after = await mavsAt();
  check(true, `every MAV moved on the map: ${JSON.stringify(after)}`);
  await page.screenshot({ path: join(outDir, 'dashboard-flying.png'), fullPage: true });
  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? ': ' + consoleErrors.join('; ') : ''}`);
} catch (err) {
  console.log(`FAIL ${err.message}`);
  failures += 1;
} finally {
  await context.close();
  rmSync(profile, { recursive: true, force: true });
}
console.log(failures === 0 ? 'PASS' : `${failures} check(s) failed`);
process.exit(failures === 0 ? 0 : 1);
