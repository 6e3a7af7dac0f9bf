// Browser test of terrainfo tilesets (docs/tiles.md): each folder is served on 127.0.0.1 and its
// index.html opened in Debian's Chromium, headless (playwright-core from src/report/web). The page
// must draw the tileset, refine (deeper tiles drawn) when the camera moves closer, and, where the
// tileset carries measures, switch the shading to them. Usage: node browser_test.mjs DIR...
// Exit 0 pass, 1 fail, 77 skipped (no Chromium or playwright-core; under
// TERRAINFO_REQUIRE_TEST_DEPS=1 that is a failure: bash setup.sh test installs them).
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { loadChromium } from '../browser_driver.mjs';

const { chromium, chromiumPath } = loadChromium();
const dirs = process.argv.slice(2);
if (!dirs.length) { console.error('usage: node browser_test.mjs TILESET_DIR...'); process.exit(2); }

const failures = [];
const check = (ok, what) => { console.log((ok ? 'ok   ' : 'FAIL ') + what); if (!ok) failures.push(what); };
const types = { '.html': 'text/html', '.js': 'text/javascript', '.json': 'application/json',
                '.glb': 'model/gltf-binary' };

// A static file server of `root` on 127.0.0.1 (what python3 -m http.server does for users).
function serve(root) {
  const server = http.createServer((req, res) => {
    // The request's path as given (3d-tiles-renderer asks for //tiles/... when the tileset lies at
    // the server's root; python3 -m http.server serves that too).
    const rel = decodeURIComponent(req.url.split('?')[0]).replace(/\/+/g, '/');
    const file = path.join(root, rel === '/' ? 'index.html' : rel);
    if (!file.startsWith(path.resolve(root)) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
      res.writeHead(404); res.end(); return;
    }
    res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

// Share of the canvas's pixels that are not the background, and a colour signature (of a frame
// drawn now).
const pixels = (page) => page.evaluate(() => {
  window.terrainfoTiles.tick();
  const src = document.querySelector('canvas');
  const c = document.createElement('canvas');
  c.width = 240; c.height = 180;
  const g = c.getContext('2d');
  g.drawImage(src, 0, 0, c.width, c.height);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  let drawn = 0, r = 0, gr = 0, b = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - 0x20) + Math.abs(d[i + 1] - 0x24) + Math.abs(d[i + 2] - 0x2a) > 12) {
      drawn++; r += d[i]; gr += d[i + 1]; b += d[i + 2];
    }
  }
  const n = Math.max(drawn, 1);
  return { drawn: drawn / (d.length / 4), mean: [r / n, gr / n, b / n] };
});

// Waits until no tile has loaded for 20 polls (2 s), or 90 s at most (a large tileset in software
// WebGL may still be loading then: the checks below go on with what is drawn).
// Each poll draws a frame itself (state.tick): headless Chromium's requestAnimationFrame can stall
// for seconds, and a tileset only refines on frames.
const settle = (page) => page.waitForFunction(() => {
  const s = window.terrainfoTiles;
  s.tick();
  if (s.loading() > 0) { s.idle = 0; return false; }
  s.idle = (s.idle || 0) + 1;
  return s.idle > 20;
}, null, { timeout: 90000, polling: 100 }).catch(() => console.log('     (still loading after 90 s)'));

const browser = await chromium.launch({ executablePath: chromiumPath, headless: true,
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox'] });
try {
  for (const dir of dirs) {
    const name = path.basename(dir);
    const server = await serve(path.resolve(dir));
    const url = `http://127.0.0.1:${server.address().port}/`;
    const page = await browser.newPage({ viewport: { width: 1000, height: 750 } });
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('requestfailed', (r) => errors.push('request failed: ' + r.url()));
    const t0 = Date.now();
    await page.goto(url, { waitUntil: 'load' });
    try {
      await page.waitForFunction(() => window.terrainfoTiles && window.terrainfoTiles.firstFrameMs !== null,
                                 null, { timeout: 90000 });
    } catch (e) {
      check(false, `${name}: the page draws tiles within 90 s (${errors.slice(0, 5).join(' | ')})`);
      await page.close();
      server.close();
      continue;
    }
    const first = await page.evaluate(() => window.terrainfoTiles.firstFrameMs);
    console.log(`${name}: first frame with tiles ${(first / 1000).toFixed(2)} s after navigation ` +
                `(${((Date.now() - t0) / 1000).toFixed(2)} s wall)`);
    await settle(page);
    const far = await page.evaluate(() => window.terrainfoTiles.visible());
    const farPixels = await pixels(page);
    console.log(`${name}: from afar ${far.tiles} tiles, depth <= ${far.maxDepth}, ${far.triangles} triangles, ` +
                `${(100 * farPixels.drawn).toFixed(1)} % of the canvas drawn`);
    check(farPixels.drawn > 0.05, `${name}: the tileset is drawn (${(100 * farPixels.drawn).toFixed(1)} % of the canvas)`);
    if (process.env.TERRAINFO_TILES_SCREENSHOTS) {
      await page.screenshot({ path: path.join(process.env.TERRAINFO_TILES_SCREENSHOTS, `${name}_far.png`) });
    }
    // The measures, where the tileset carries them: the shading switches (seen from afar).
    const measures = await page.evaluate(async () => (await (await fetch('tileset.json')).json()).asset.extras.measures);
    if (measures.length) {
      const before = farPixels;
      await page.evaluate((m) => window.terrainfoTiles.setMode(m), measures[1] || measures[0]);
      await page.waitForTimeout(1000);
      const after = await pixels(page);
      const diff = after.mean.reduce((s, v, k) => s + Math.abs(v - before.mean[k]), 0);
      check(diff > 10, `${name}: shading switches to ${measures[1] || measures[0]} (mean colour moved by ${diff.toFixed(1)})`);
      if (process.env.TERRAINFO_TILES_SCREENSHOTS) {
        await page.screenshot({ path: path.join(process.env.TERRAINFO_TILES_SCREENSHOTS, `${name}_measure.png`) });
      }
      await page.evaluate(() => window.terrainfoTiles.setMode('texture'));
    }
    // Closer: the camera halves its distance to the target, step by step (at most 12 steps, down
    // to 1/4096 of the distance), until deeper tiles are drawn.
    let near = far, steps = 0;
    while (near.maxDepth <= far.maxDepth && steps < 12) {
      await page.evaluate(() => window.terrainfoTiles.zoom(0.5));
      await settle(page);
      near = await page.evaluate(() => window.terrainfoTiles.visible());
      steps++;
    }
    console.log(`${name}: at 1/${2 ** steps} of the distance ${near.tiles} tiles, depth <= ${near.maxDepth}, ` +
                `${near.triangles} triangles`);
    const nearPixels = await pixels(page);
    check(nearPixels.drawn > 0.05, `${name}: drawn close up (${(100 * nearPixels.drawn).toFixed(1)} % of the canvas)`);
    check(near.maxDepth > far.maxDepth, `${name}: refines when the camera moves closer (depth ${far.maxDepth} -> ${near.maxDepth})`);
    if (process.env.TERRAINFO_TILES_SCREENSHOTS) {
      await page.screenshot({ path: path.join(process.env.TERRAINFO_TILES_SCREENSHOTS, `${name}_near.png`) });
    }
    check(await page.evaluate(() => window.terrainfoTiles.failed()) === 0, `${name}: no tile failed to load`);
    check(errors.length === 0, `${name}: no console errors` + (errors.length ? ': ' + errors.slice(0, 5).join(' | ') : ''));
    await page.close();
    server.close();
  }
} finally {
  await browser.close();
}
if (failures.length) { console.log(`${failures.length} failure(s)`); process.exit(1); }
console.log('all passed');
