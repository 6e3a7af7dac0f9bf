// Browser test of a terrainfo report (docs/report.md): Debian's Chromium, headless, driven by
// playwright-core. Usage: node browser_test.mjs REPORT_DIR [SCREENSHOT.png]
// Exit 0 pass, 1 fail, 77 skipped (no Chromium or no playwright-core; CTest SKIP_RETURN_CODE).
// With TERRAINFO_REQUIRE_TEST_DEPS=1 (bash setup.sh test) a missing Chromium or playwright-core is a
// failure: the set-up installs them.
import fs from 'node:fs';
import path from 'node:path';
import { loadChromium } from '../browser_driver.mjs';
import { pathToFileURL } from 'node:url';

const { chromium, chromiumPath } = loadChromium();
const [reportDir, shotArg] = process.argv.slice(2);
if (!reportDir) { console.error('usage: node browser_test.mjs REPORT_DIR [SCREENSHOT.png]'); process.exit(2); }

const failures = [];
const check = (ok, what) => { console.log((ok ? 'ok   ' : 'FAIL ') + what); if (!ok) failures.push(what); };

const browser = await chromium.launch({ executablePath: chromiumPath, headless: true,
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox', '--allow-file-access-from-files'] });
try {
  const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('requestfailed', (r) => errors.push('request failed: ' + r.url()));
  const t0 = Date.now();
  await page.goto(pathToFileURL(path.resolve(reportDir, 'index.html')).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.terrainfoViewer && window.terrainfoViewer.ready, null, { timeout: 60000 });
  const loadS = (Date.now() - t0) / 1000;
  const timings = await page.evaluate(() => window.terrainfoViewer.timings);
  console.log(`page ready after ${loadS.toFixed(2)} s; first frame drawn ${((timings.first_frame || 0) / 1000).toFixed(2)} s ` +
              `after navigation; timings (ms since navigation): ${JSON.stringify(timings)}`);
  await page.waitForFunction(() => window.terrainfoViewer.galleryReady, null, { timeout: 60000 });
  // Texture images (data: URLs) decode asynchronously.
  await page.waitForFunction(() => !window.terrainfoViewer.setMode || window.terrainfoViewer.texturesReady, null, { timeout: 60000 });
  check(await page.evaluate(() => document.querySelectorAll('#gallery img').length ===
        window.terrainfoViewer.frustumCount()), 'gallery holds one render per best view');
  check(errors.length === 0, 'no console errors' + (errors.length ? ': ' + errors.join(' | ') : ''));
  check(await page.evaluate(() => window.terrainfoViewer.missingLibraries.length === 0), 'three.js and Chart.js loaded from lib/');
  check(await page.evaluate(() => typeof window.terrainfoViewer.setMode === 'function'), 'viewer started (WebGL)');
  const charts = await page.evaluate(() => window.terrainfoViewer.chartCount);
  check(charts > 1, `charts drawn (${charts}: gain/coverage and the histograms)`);

  // Pixel statistics of the WebGL canvas (preserveDrawingBuffer keeps the last frame readable).
  const pixels = () => page.evaluate(() => {
    const c = document.getElementById('canvas');
    const g = document.createElement('canvas'); g.width = c.width; g.height = c.height;
    const x = g.getContext('2d'); x.drawImage(c, 0, 0);
    const d = x.getImageData(0, 0, g.width, g.height).data;
    let nonBg = 0, sum = 0;
    for (let i = 0; i < d.length; i += 4) {
      const bg = Math.abs(d[i] - 0xee) < 3 && Math.abs(d[i + 1] - 0xf2) < 3 && Math.abs(d[i + 2] - 0xf5) < 3;
      if (!bg && d[i + 3] > 0) nonBg++;
      sum = (sum * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) % 1000000007;
    }
    return { nonBg, total: d.length / 4, hash: sum };
  });
  await page.evaluate(() => window.terrainfoViewer.setMode('original'));
  const a = await pixels();
  check(a.nonBg > 0.05 * a.total, `canvas draws the model (${a.nonBg} of ${a.total} pixels not background)`);
  await page.evaluate(() => window.terrainfoViewer.setMode('i2'));
  const b = await pixels();
  check(b.hash !== a.hash, 'switching the measure to I2 changes the pixels');
  // Obscurance and the model's own texture, when the report has them (the sample's does).
  if (await page.evaluate(() => window.terrainfoViewer.hasObscurance())) {
    await page.evaluate(() => window.terrainfoViewer.setMode('obscurance'));
    const o = await pixels();
    check(o.hash !== a.hash && o.hash !== b.hash, 'switching to obscurance changes the pixels');
  } else {
    console.log('note: this report has no obscurance (terrainfo report --obscurance-rays 0)');
  }
  if (await page.evaluate(() => window.terrainfoViewer.hasTexture())) {
    await page.evaluate(() => { window.terrainfoViewer.setMode('original'); window.terrainfoViewer.setTexture(false); });
    const tint = await pixels();
    await page.evaluate(() => window.terrainfoViewer.setTexture(true));
    const tex = await pixels();
    check(tex.hash === a.hash && tint.hash !== a.hash, 'the original mode draws the model\'s own texture (not the height tint)');
  } else {
    console.log('note: this model has no texture of its own (height tint)');
  }

  const n = await page.evaluate(() => window.terrainfoViewer.frustumCount());
  const hasBest = await page.evaluate(() => !!window.TERRAINFO_DATA.meta.bestviews);
  if (hasBest) check(n > 0, `best views shown as frusta (${n})`);
  else console.log('note: this report has no best views (terrainfo report without --bestviews)');
  if (n > 0) {
    await page.click('#overview');
    const before = await page.evaluate(() => window.terrainfoViewer.cameraPosition());
    const p = await page.evaluate(() => window.terrainfoViewer.frustumScreenPoint(0));
    await page.mouse.click(p.x, p.y);
    const after = await page.evaluate(() => window.terrainfoViewer.cameraPosition());
    const target = await page.evaluate(() => window.terrainfoViewer.viewPosition(0));
    const moved = Math.hypot(...after.map((v, k) => v - before[k]));
    const off = Math.hypot(...after.map((v, k) => v - target[k]));
    check(moved > 0 && off < 1e-3 * Math.hypot(...target) + 1e-3,
          `clicking frustum 0 moves the camera to its view (moved ${moved.toFixed(1)}, ${off.toFixed(3)} from the view)`);
  }
  const shot = shotArg || path.join(reportDir, '..', path.basename(reportDir) + '_screenshot.png');
  await page.evaluate(() => window.terrainfoViewer.setMode('enhanced'));
  await page.locator('#viewer').screenshot({ path: shot });
  console.log('screenshot: ' + path.resolve(shot));
  check(errors.length === 0, 'still no console errors' + (errors.length ? ': ' + errors.join(' | ') : ''));

  // The same report without three.js: the gallery (bestviews' own renders, or placeholders) and the
  // charts must still be there, with the viewer's warning.
  const bare = fs.mkdtempSync(path.join(path.dirname(path.resolve(reportDir)), 'no-three-'));
  fs.cpSync(reportDir, bare, { recursive: true });
  fs.rmSync(path.join(bare, 'lib', 'three.min.js'));
  const page2 = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  const jsErrors = [];
  page2.on('pageerror', (e) => jsErrors.push(String(e)));
  await page2.goto(pathToFileURL(path.join(bare, 'index.html')).href, { waitUntil: 'load' });
  await page2.waitForFunction(() => window.terrainfoViewer && window.terrainfoViewer.ready &&
                              window.terrainfoViewer.galleryReady, null, { timeout: 60000 });
  const w = await page2.evaluate(() => ({ missing: window.terrainfoViewer.missingLibraries,
    charts: window.terrainfoViewer.chartCount, figures: window.terrainfoViewer.galleryCount(),
    best: window.terrainfoViewer.bestCount(), note: document.getElementById('mesh-note').textContent }));
  check(JSON.stringify(w.missing) === '["three.js"]' && /no 3-D viewer/.test(w.note),
        `without three.js the page says so (${JSON.stringify(w.missing)}: "${w.note}")`);
  check(w.charts === charts, `without three.js the charts are still drawn (${w.charts})`);
  check((w.best > 0 || !hasBest) && w.figures === w.best, `without three.js the gallery still lists the best views (${w.figures} of ${w.best})`);
  check(jsErrors.length === 0, 'without three.js no script errors' + (jsErrors.length ? ': ' + jsErrors.join(' | ') : ''));
  fs.rmSync(bare, { recursive: true, force: true });
} finally {
  await browser.close();
}
process.exit(failures.length ? 1 : 0);
