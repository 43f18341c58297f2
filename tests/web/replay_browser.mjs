// Drives `aerie replay FLIGHT.db --paused` in Debian's Chromium (headless, through playwright-core;
// no browser download): the page loads without console errors and shows the replay bar and no
// controls; the slider, clicked in its middle, moves the replay there, and the map, its legend
// and the fleet table then show each MAV where the flight log's newest odometry row up to that
// time has it (rows read from the SQLite file by replay_browser.sh, decoded here); Play moves
// the time on, Pause stops it; a command is refused (403, read-only). Screenshots go to OUT_DIR.
//
// usage: node replay_browser.mjs NODE_DIR URL ODOMETRY_CSV OUT_DIR
import { readFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';

import { runBrowserTest } from './browser.mjs';

const [nodeDir, url, odometryCsv, outDir] = process.argv.slice(2);
if (!nodeDir || !url || !odometryCsv || !outDir) {
  console.error('usage: node replay_browser.mjs NODE_DIR URL ODOMETRY_CSV OUT_DIR');
  process.exit(2);
}
mkdirSync(outDir, { recursive: true });

// odometry_t as LCM encodes it: 8-byte fingerprint, header (int64 utime, int32 sender, int64
// seq), int32 agent_id, position (3 doubles), all big-endian.
const rows = readFileSync(odometryCsv, 'utf8').trim().split('\n').map((line) => {
  const [recv, hex] = line.split(',');
  const b = Buffer.from(hex, 'hex');
  return { t: Number(recv) * 1e-6, sender: b.readInt32BE(16), id: b.readInt32BE(28),
           position: [b.readDoubleBE(32), b.readDoubleBE(40), b.readDoubleBE(48)] };
}).filter((r) => r.sender === r.id);
const ids = [...new Set(rows.map((r) => r.id))].sort((a, b) => a - b);
// The newest row of MAV `id` at or before t [s].
const loggedAt = (id, t) => rows.filter((r) => r.id === id && r.t <= t + 1e-9).pop();

await runBrowserTest(nodeDir, async ({ page, check, allowStatus }) => {
  check(ids.length === 3 && rows.length > 100, `the log has odometry of three MAVs: ${ids} (${rows.length} rows)`);
  const response = await page.goto(url, { waitUntil: 'load' });
  check(response && response.status() === 200, `page loads (${response && response.status()})`);
  await page.waitForFunction(() => window.aerieDashboard.replay && document.querySelectorAll('#fleet tbody tr').length === 3,
                             null, { timeout: 30000 });
  check(await page.isVisible('#replay-bar'), 'the replay bar is shown');
  check(!(await page.isVisible('#fleet-controls')) && !(await page.isVisible('#setup-panel')) &&
        !(await page.isVisible('#token')), 'no mission control, set-up or token in a replay');
  const replay0 = await page.evaluate(() => window.aerieDashboard.replay);
  check(!replay0.playing && replay0.t === replay0.start, `paused at the start: ${JSON.stringify(replay0)}`);

  // The user's move: a click in the middle of the slider.
  const box = await page.locator('#replay-slider').boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await page.waitForFunction((s) => {
    const d = window.aerieDashboard;
    return d.replay.seeks > s && !d.sliding;
  }, replay0.seeks, { timeout: 15000 });
  const state = await page.evaluate(() => window.aerieDashboard.state);
  const t = state.replay.t;
  const middle = (replay0.start + replay0.end) / 2;
  const span = replay0.end - replay0.start;
  check(Math.abs(t - middle) < 0.05 * span, `the slider moved the replay to the middle: t ${t.toFixed(2)} s, middle ${middle.toFixed(2)} s of ${span.toFixed(1)} s`);
  check(state.t === t, `the state is of that time (${state.t})`);

  const legend = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#map-legend span')]
    .map((s) => [s.dataset.id, s.textContent])));
  const drawn = await page.evaluate(() => JSON.parse(document.querySelector('#map').dataset.mavs));
  check(drawn.length === 3, `the map draws three MAVs: ${JSON.stringify(drawn)}`);
  for (const id of ids) {
    const row = loggedAt(id, t);
    const m = state.mavs.find((v) => v.id === id);
    const shown = m && m.position;
    const d = row && shown ? Math.hypot(shown[0] - row.position[0], shown[1] - row.position[1], shown[2] - row.position[2]) : Infinity;
    check(d < 1e-6, `MAV ${id} at t ${t.toFixed(2)}: page (${shown && shown.map((x) => x.toFixed(3))}) vs log row of ${row && row.t.toFixed(2)} s (${row && row.position.map((x) => x.toFixed(3))}): ${d.toExponential(1)} m`);
    const text = legend[String(id)] || '';
    const [, e, n] = text.match(/\((-?[\d.]+), (-?[\d.]+)\)/) || [];
    check(row && Math.abs(Number(e) - row.position[0]) <= 0.051 && Math.abs(Number(n) - row.position[1]) <= 0.051,
          `MAV ${id}'s legend "${text}" agrees with the log`);
  }
  // The flight has moved them between the start and the middle: the page is not showing the start.
  const moved = ids.some((id) => {
    const a = loggedAt(id, replay0.start + 1), b = loggedAt(id, t);
    return a && b && Math.hypot(a.position[0] - b.position[0], a.position[1] - b.position[1]) > 2;
  });
  check(moved, 'the log has the MAVs elsewhere at the middle than at the start');
  await page.screenshot({ path: join(outDir, 'replay-middle.png'), fullPage: true });

  // Play, then pause: the time moves on and stops.
  await page.click('#replay-play');
  await page.waitForFunction((t0) => window.aerieDashboard.replay.playing && window.aerieDashboard.replay.t > t0 + 0.5,
                             t, { timeout: 15000 });
  check(true, 'Play moves the time on');
  await page.click('#replay-play');
  await page.waitForFunction(() => !window.aerieDashboard.replay.playing, null, { timeout: 15000 });
  const paused = await page.evaluate(() => window.aerieDashboard.replay.t);
  const later = await page.evaluate(() => new Promise((done) => setTimeout(() => done(window.aerieDashboard.replay.t), 600)));
  check(later === paused, `Pause stops it at ${paused.toFixed(2)} s`);

  allowStatus(403);  // the refused command's failed request is the point
  const refused = await page.evaluate(async () => {
    const r = await fetch('/api/command', { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                            body: JSON.stringify({ target: 'fleet', command: 'start' }) });
    return { status: r.status, doc: await r.json() };
  });
  check(refused.status === 403 && /read-only/.test(refused.doc.error), `a command is refused: ${refused.status} ${refused.doc.error}`);
  allowStatus(null);
});
