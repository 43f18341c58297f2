// Debian's Chromium for the dashboard's browser scripts (the browser tests and bench/'s frame
// rate): headless, --no-sandbox --disable-gpu, a fresh profile, driven through playwright-core from
// NODE_DIR (where `npm install --prefix NODE_DIR playwright-core` put it; no browser download).
import { mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

// Opens one page. Returns {page, consoleErrors, allowStatus, close}: `consoleErrors` collects
// the page's console errors and uncaught exceptions; `allowStatus(code)` lets through the console
// error Chromium logs for a failed request of that HTTP status (one the script provokes on
// purpose; null: none); `close()` closes the browser and removes the profile.
export async function openPage(nodeDir, viewport = { width: 1280, height: 1300 }) {
  const { chromium } = createRequire(join(resolve(nodeDir), 'package.json'))('playwright-core');
  const profile = mkdtempSync(join(tmpdir(), 'aerie-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    viewport,
  });
  const page = context.pages()[0] || await context.newPage();
  const consoleErrors = [];
  let allowed = null;
  page.on('console', (msg) => {
    if (msg.type() !== 'error') return;
    if (allowed !== null && msg.text().includes(String(allowed))) return;
    consoleErrors.push(`${msg.text()} (${msg.location().url})`);
  });
  page.on('pageerror', (err) => consoleErrors.push(`page error: ${err.message}`));
  return {
    page,
    consoleErrors,
    allowStatus: (code) => { allowed = code; },
    close: async () => {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}
