// The dashboard page's frame rate in Debian's Chromium (headless, --disable-gpu;
// headless_chromium.mjs): opens URL, waits until the map draws MAVS MAVs, then counts the
// page's requestAnimationFrame callbacks over WINDOWS windows of 2 s while the states stream in
// (10 Hz) and prints "frames_per_s median F of W windows (min A, max B)", then what Chromium's
// main thread spent per second of those windows (CDP Performance metrics): "main_thread
// task_ms_per_s T script_ms_per_s S layout_ms_per_s L layouts_per_s N style_ms_per_s R"; exit 1
// when the map never shows the fleet or the page logs an error. Run by bench/dashboard_bench.cpp.
//
// usage: node dashboard_frame_rate.mjs NODE_DIR URL MAVS WINDOWS
import { openPage } from './headless_chromium.mjs';

const [nodeDir, url, mavsText, windowsText] = process.argv.slice(2);
const mavs = Number(mavsText), windows = Number(windowsText);
if (!nodeDir || !url || !(mavs > 0) || !(windows > 0)) {
  console.error('usage: node dashboard_frame_rate.mjs NODE_DIR URL MAVS WINDOWS');
  process.exit(2);
}
const browser = await openPage(nodeDir);
let status = 0;
try {
  const { page } = browser;
  // The fleet here runs no missions (the planner takes at most 64 MAVs): GET /api/setup is 503.
  browser.allowStatus(503);
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction((n) => JSON.parse(document.querySelector('#map').dataset.mavs || '[]').length === n,
                             mavs, { timeout: 30000 });
  // The trails fill up for a while: measured once they hold some history.
  await page.waitForTimeout(3000);
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable');
  const metrics = async () => Object.fromEntries(
    (await cdp.send('Performance.getMetrics')).metrics.map((m) => [m.name, m.value]));
  const m0 = await metrics();
  const rates = [];
  for (let i = 0; i < windows; ++i) {
    rates.push(await page.evaluate(() => new Promise((done) => {
      let frames = 0;
      const t0 = performance.now();
      const tick = (now) => {
        if (now - t0 >= 2000) return done(frames / ((now - t0) / 1000));
        frames += 1;
        requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    })));
  }
  const m1 = await metrics();
  const per = (name, scale = 1) => ((m1[name] - m0[name]) * scale / (m1.Timestamp - m0.Timestamp)).toFixed(1);
  rates.sort((a, b) => a - b);
  const median = rates[Math.floor(rates.length / 2)];
  if (browser.consoleErrors.length) throw new Error(`console errors: ${browser.consoleErrors.join('; ')}`);
  console.log(`frames_per_s median ${median.toFixed(1)} of ${rates.length} windows ` +
              `(min ${rates[0].toFixed(1)}, max ${rates[rates.length - 1].toFixed(1)})`);
  console.log(`main_thread task_ms_per_s ${per('TaskDuration', 1000)} script_ms_per_s ${per('ScriptDuration', 1000)} ` +
              `layout_ms_per_s ${per('LayoutDuration', 1000)} layouts_per_s ${per('LayoutCount')} ` +
              `style_ms_per_s ${per('RecalcStyleDuration', 1000)}`);
} catch (err) {
  console.log(`failed: ${err.message}`);
  status = 1;
} finally {
  await browser.close();
}
process.exit(status);
