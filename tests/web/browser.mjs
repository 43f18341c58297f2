// The browser tests' frame: one page of Debian's Chromium (bench/headless_chromium.mjs), checks
// printed one a line, and the verdict.
import { openPage } from '../../bench/headless_chromium.mjs';

// A browser test: runs `body({page, check, consoleErrors, allowStatus})` on a page of openPage
// (of `viewport`, or openPage's default), where `check(ok, what)` prints "ok" or "FAIL" and the
// line; an exception is one failure. Ends the process: "PASS" and exit 0 when every check passed
// and no console error was seen, else 1.
export async function runBrowserTest(nodeDir, body, viewport = undefined) {
  let failures = 0;
  const check = (ok, what) => {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
    if (!ok) failures += 1;
  };
  const browser = await openPage(nodeDir, viewport);
  try {
    await body({ ...browser, check });
    const errors = browser.consoleErrors;
    check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join('; ') : ''}`);
  } catch (err) {
    console.log(`FAIL ${err.message}`);
    failures += 1;
  } finally {
    await browser.close();
  }
  console.log(failures === 0 ? 'PASS' : `${failures} check(s) failed`);
  process.exit(failures === 0 ? 0 : 1);
}
