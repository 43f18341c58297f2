// Opens a run folder's report.html in Debian's Chromium (headless, through playwright-core; no
// browser download) from its file: the page loads without console errors and without any
// request but the file itself (self-contained), and shows its figures: the map with MAVS
// flown trajectories, regions and one square per delivered disc of summary.json; altitude,
// mission-state, RTK fix and correction-age figures with a line or row per MAV; the separation
// figure with a line. Saves a full-page screenshot to OUT_DIR/report.png. The browser and the
// verdict are the browser tests' (tests/web/browser.mjs).
//
// usage: node demo_artefacts.mjs NODE_DIR REPORT_HTML SUMMARY_JSON MAVS OUT_DIR
import { readFileSync, mkdirSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

import { runBrowserTest } from '../web/browser.mjs';

const [nodeDir, report, summaryFile, mavsArg, outDir] = process.argv.slice(2);
if (!nodeDir || !report || !summaryFile || !mavsArg || !outDir) {
  console.error('usage: node demo_artefacts.mjs NODE_DIR REPORT_HTML SUMMARY_JSON MAVS OUT_DIR');
  process.exit(2);
}
const mavs = Number(mavsArg);
const summary = JSON.parse(readFileSync(summaryFile, 'utf8'));
mkdirSync(outDir, { recursive: true });

await runBrowserTest(nodeDir, async ({ page, check }) => {
  const requests = [];
  const url = pathToFileURL(resolve(report)).href;
  page.on('request', (r) => { if (r.url() !== url) requests.push(r.url()); });

  const response = await page.goto(url, { waitUntil: 'load' });
  check(response !== null, 'report.html loads');
  const figures = await page.$$eval('svg.figure', (els) => els.map((e) => {
    const b = e.getBoundingClientRect();
    return { name: e.dataset.figure, width: b.width, height: b.height };
  }));
  for (const name of ['map', 'altitude', 'states', 'rtk-fix', 'rtk-age', 'separation']) {
    const f = figures.find((x) => x.name === name);
    check(f && f.width > 300 && f.height > 50,
          `figure ${name} shown${f ? ` (${Math.round(f.width)}x${Math.round(f.height)} px)` : ''}`);
  }
  const count = async (selector) => page.$$eval(selector, (els) => els.length);
  const mavsOf = async (selector, minPoints = 0) => page.$$eval(selector, (els, min) =>
    [...new Set(els.filter((e) => (e.points ? e.points.numberOfItems
                                            : (e.getAttribute('d') || '').split('L').length) > min)
                   .map((e) => e.dataset.mav))], minPoints);
  const tracks = await mavsOf('svg[data-figure=map] polyline.track', 20);
  check(tracks.length === mavs, `map: ${tracks.length} flown trajectories of > 20 points (${mavs} MAVs)`);
  const regions = await page.$$eval('svg[data-figure=map] polygon.region',
                                    (els) => new Set(els.map((e) => e.dataset.region)).size);
  check(regions === mavs, `map: regions of ${regions} MAVs`);
  check(await count('svg[data-figure=map] polygon.arena') === 1, 'map: the arena');
  const delivered = await count('svg[data-figure=map] rect.delivery.in-box') +
                    await count('svg[data-figure=map] rect.delivery.in-zone');
  check(delivered === summary.discs_delivered && delivered > 0,
        `map: ${delivered} deliveries drawn, summary.json says ${summary.discs_delivered}`);
  check(await count('svg[data-figure=map] circle.pickup') >= summary.discs_delivered,
        'map: a pickup for every delivery');
  check((await mavsOf('svg[data-figure=altitude] path', 20)).length === mavs,
        `altitude: a line per MAV`);
  check((await mavsOf('svg[data-figure=rtk-age] path', 20)).length === mavs,
        `RTK correction age: a line per MAV`);
  for (const name of ['states', 'rtk-fix']) {
    const rows = await page.$$eval(`svg[data-figure=${name}] g[data-mav]`,
                                   (els) => els.filter((g) => g.querySelector('rect')).length);
    check(rows === mavs, `${name}: ${rows} rows with spans`);
  }
  const explore = await count('svg[data-figure=states] rect title');
  check(explore >= 3 * mavs, `states: ${explore} spans`);
  check((await mavsOf('svg[data-figure=separation] path', 20)).length === 1,
        'separation: a line');
  check(await count('table tr') === mavs + 1, 'the per-MAV table has a row per MAV');
  await page.screenshot({ path: join(outDir, 'report.png'), fullPage: true });
  check(requests.length === 0, `no request beyond the file${requests.length ? ': ' + requests.join(' ') : ''}`);
}, { width: 1100, height: 1000 });
