// Drives the dashboard of a running `aerie demo --http ... --no-auto-start` in Debian's Chromium
// (headless, through playwright-core; no browser download): the page loads without console
// errors, the map shows three MAVs and the fleet table three rows that update; the arena set-up:
// the MBZIRC arena loaded from its file, one keep-out corner dragged on the map, planned again
// (the figures and regions change) and sent (every MAV takes its new mission); a fleet START
// without the token is refused (401) and changes nothing, the same START with the token is
// accepted and the MAVs take off and move. Screenshots go to OUT_DIR.
//
// usage: node dashboard_browser.mjs NODE_DIR URL TOKEN_FILE OUT_DIR ARENA_FILE
//   NODE_DIR: where `npm install --prefix NODE_DIR playwright-core` put it
//   ARENA_FILE: the MBZIRC arena (deploy/arenas/mbzirc_ch3.yaml)
import { readFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';

import { runBrowserTest } from './browser.mjs';

const [nodeDir, url, tokenFile, outDir, arenaFile] = process.argv.slice(2);
if (!nodeDir || !url || !tokenFile || !outDir || !arenaFile) {
  console.error('usage: node dashboard_browser.mjs NODE_DIR URL TOKEN_FILE OUT_DIR ARENA_FILE');
  process.exit(2);
}
mkdirSync(outDir, { recursive: true });

await runBrowserTest(nodeDir, async ({ page, check, allowStatus }) => {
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

  // Arena set-up, with the token: load the arena file, plan, drag a keep-out corner, plan, send.
  const token = readFileSync(tokenFile, 'utf8').trim();
  await page.fill('#token', token);
  await page.dispatchEvent('#token', 'change');
  const setupReply = () => page.textContent('#setup-reply');
  await page.setInputFiles('#arena-file', arenaFile);
  await page.waitForFunction(() => /arena set/.test(document.querySelector('#setup-reply').textContent), null, { timeout: 15000 });
  check(true, `the arena file loads: "${await setupReply()}"`);
  const setupOf = () => page.evaluate(() => window.aerieDashboard.setup);
  check((await setupOf()).arena.keepouts.length === 2, 'the set-up shows the arena\'s two keep-outs');
  await page.click('#setup-plan');
  await page.waitForFunction(() => /plan: makespan/.test(document.querySelector('#setup-reply').textContent), null, { timeout: 60000 });
  const planA = (await setupOf()).plan;
  check(planA.missions.length === 3, `planned among three MAVs: "${await setupReply()}"`);
  await page.screenshot({ path: join(outDir, 'setup-planned.png'), fullPage: true });

  // The dropping zone's north-east corner, dragged 50 px east and 40 px north on the canvas.
  const handles = JSON.parse(await page.getAttribute('#map', 'data-handles'));
  const dz = handles.filter((h) => h.kind === 'keepout' && h.name === 'DZ');
  check(dz.length === 4, `the DZ keep-out has four draggable corners: ${JSON.stringify(dz)}`);
  const corner = dz.reduce((a, b) => (b.x - b.y > a.x - a.y ? b : a));
  const box = await page.evaluate(() => {
    const c = document.querySelector('#map');
    const r = c.getBoundingClientRect();
    return { left: r.left, top: r.top, sx: r.width / c.width, sy: r.height / c.height };
  });
  const client = (x, y) => [box.left + x * box.sx, box.top + y * box.sy];
  const [x0, y0] = client(corner.x, corner.y);
  const [x1, y1] = client(corner.x + 50, corner.y - 40);
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  await page.mouse.move(x1, y1, { steps: 8 });
  await page.mouse.up();
  await page.waitForFunction(() => /corner moved: arena set/.test(document.querySelector('#setup-reply').textContent), null, { timeout: 15000 });
  const movedArena = (await setupOf()).arena;
  const ringA = (await page.evaluate(() => window.aerieDashboard.plan.arena.keepouts.find((k) => k.name === 'DZ').ring));
  const ringB = movedArena.keepouts.find((k) => k.name === 'DZ').ring;
  check(JSON.stringify(ringA) !== JSON.stringify(ringB), `the DZ corner moved: ${JSON.stringify(ringA)} -> ${JSON.stringify(ringB)}`);
  await page.click('#setup-plan');
  await page.waitForFunction(() => /plan: makespan/.test(document.querySelector('#setup-reply').textContent), null, { timeout: 60000 });
  const planB = (await setupOf()).plan;
  const fa = planA.figures, fb = planB.figures;
  check(fb.area_m2 < fa.area_m2 - 1 && fb.makespan_s !== fa.makespan_s,
        `the figures change: area ${fa.area_m2.toFixed(1)} -> ${fb.area_m2.toFixed(1)} m², makespan ${fa.makespan_s.toFixed(1)} -> ${fb.makespan_s.toFixed(1)} s`);
  check(JSON.stringify(planA.missions.map((m) => m.regions)) !== JSON.stringify(planB.missions.map((m) => m.regions)),
        'the regions change');
  await page.screenshot({ path: join(outDir, 'setup-moved.png'), fullPage: true });
  const sentBefore = await page.evaluate(() => window.aerieDashboard.plan.missions.map((m) => m.mission_id));
  await page.click('#setup-send');
  await page.waitForFunction(() => /send: missions/.test(document.querySelector('#setup-reply').textContent), null, { timeout: 15000 });
  check(true, `sent: "${await setupReply()}"`);
  await page.waitForFunction((m) => {
    const d = window.aerieDashboard;
    return d.plan.figures && Math.abs(d.plan.figures.makespan_s - m) < 1e-9 &&
      d.plan.missions.every((p) => d.state.mavs.some((v) => v.id === p.id && v.mission_id === p.mission_id && v.mission_acked));
  }, fb.makespan_s, { timeout: 30000 });
  const sentAfter = await page.evaluate(() => window.aerieDashboard.plan.missions.map((m) => m.mission_id));
  check(sentAfter.every((id, i) => id > sentBefore[i]), `every MAV took its new mission: ${sentBefore} -> ${sentAfter}`);
  await page.screenshot({ path: join(outDir, 'setup-sent.png'), fullPage: true });

  const idle0 = await statesOf();
  check(idle0.every((s) => s === 'IDLE'), `the mission has not started: ${idle0}`);

  // Fleet START without the token: from the page (with its confirmation step) and by fetch.
  allowStatus(401);  // the refused command's failed request is the point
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
  allowStatus(null);

  // With the token.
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
});
