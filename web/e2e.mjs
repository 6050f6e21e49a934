// Browser end-to-end test of the web build, in Debian's chromium driven by playwright-core.
//
//   node e2e.mjs [DIST_DIR]      (the test command runs it after building dist/)
//
// For WebGL2 and for WebGPU: load the page from 127.0.0.1, wait for the first frame, check the
// console is clean, the canvas is not blank and the backend is the one asked for, drag a real
// slider and check the picture changed; visit every view at a laptop and a phone size; copy a
// permalink and open it in a fresh page (same state, same picture); upload a CSV and fit it;
// reload offline; plant corrupted saved state. Screenshots go to web/test-results/ (git-ignored); a
// summary of the measurements to web/test-results/summary.json.
import { chromium } from 'playwright-core';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const DIST = path.resolve(process.argv[2] ?? path.join(HERE, '..', 'dist'));
const OUT = path.join(HERE, 'test-results');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const BASE_FLAGS = ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--no-first-run', '--disable-dev-shm-usage'];
const WEBGPU_FLAGS = ['--enable-unsafe-webgpu', '--enable-unsafe-swiftshader', '--enable-features=Vulkan',
  '--use-vulkan=swiftshader', '--use-angle=swiftshader'];
const BACKENDS = [
  { name: 'webgl2', flags: ['--disable-features=WebGPU'], expect: 'Gl' },
  { name: 'webgpu', flags: WEBGPU_FLAGS, expect: 'BrowserWebGpu' },
];
const VIEWS = [
  { label: 'μ–s maps', file: 'maps' },
  { label: 'Time histories', file: 'time' },
  { label: 'Wheel (Fig. 6)', file: 'wheel', play: true },
  { label: 'Controller lab', file: 'controller' },
  { label: 'Fit to data', file: 'fit' },
];
const MIME = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm',
  '.json': 'application/json', '.png': 'image/png', '.ico': 'image/x-icon', '.css': 'text/css' };

let failures = 0;
const summary = {};
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
}

/** A static server for DIST on 127.0.0.1, on a free port. */
function serve() {
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    let file = path.normalize(path.join(DIST, decodeURIComponent(url.pathname)));
    if (!file.startsWith(DIST)) { res.writeHead(403).end(); return; }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    fs.readFile(file, (err, data) => {
      if (err) { res.writeHead(404).end('not found'); return; }
      res.writeHead(200, { 'Content-Type': MIME[path.extname(file)] ?? 'application/octet-stream',
        'Cache-Control': 'no-cache' });
      res.end(data);
    });
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

/** Pixel statistics of a PNG screenshot, computed in a blank page of the same browser. */
async function pixelStats(context, png, previous) {
  const page = await context.newPage();
  const result = await page.evaluate(async ([a, b]) => {
    const load = async (b64) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + b64;
      await img.decode();
      const c = new OffscreenCanvas(img.width, img.height);
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, img.width, img.height).data;
    };
    const px = await load(a);
    let sum = 0, sum2 = 0;
    const colors = new Set();
    for (let i = 0; i < px.length; i += 4) {
      const y = 0.299 * px[i] + 0.587 * px[i + 1] + 0.114 * px[i + 2];
      sum += y; sum2 += y * y;
      if (colors.size < 5000) colors.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
    }
    const n = px.length / 4;
    const mean = sum / n;
    const out = { mean, std: Math.sqrt(Math.max(0, sum2 / n - mean * mean)), colors: colors.size };
    if (b) {
      const q = await load(b);
      let changed = 0;
      for (let i = 0; i < Math.min(px.length, q.length); i += 4) {
        if (Math.abs(px[i] - q[i]) + Math.abs(px[i + 1] - q[i + 1]) + Math.abs(px[i + 2] - q[i + 2]) > 24) changed++;
      }
      out.changed = changed / n;
    }
    return out;
  }, [png.toString('base64'), previous ? previous.toString('base64') : null]);
  await page.close();
  return result;
}

async function stats(page) {
  return page.evaluate(() => window.tirelabStats ?? null);
}

/** Wait until the app stops repainting (it paints only on input or while animating). */
async function settle(page, quietMs = 400, timeoutMs = 20000) {
  const t0 = Date.now();
  let last = (await stats(page))?.frames ?? 0;
  let since = Date.now();
  while (Date.now() - t0 < timeoutMs) {
    await page.waitForTimeout(50);
    const now = (await stats(page))?.frames ?? 0;
    if (now !== last) { last = now; since = Date.now(); }
    else if (Date.now() - since >= quietMs) return;
  }
  throw new Error(`the app kept repainting for ${timeoutMs} ms`);
}

/** Drag from one point to another with intermediate moves, like a hand. */
async function drag(page, from, to, steps = 12) {
  await page.mouse.move(from[0], from[1]);
  await page.mouse.down();
  for (let i = 1; i <= steps; i++) {
    await page.mouse.move(from[0] + (to[0] - from[0]) * i / steps, from[1] + (to[1] - from[1]) * i / steps);
    await page.waitForTimeout(16);
  }
  await page.mouse.up();
}

/** Click the centre of a widget the app published. */
async function clickWidget(page, name) {
  await settle(page);
  const r = (await stats(page)).widgets?.[name];
  if (!Array.isArray(r)) throw new Error(`the widget '${name}' is not on screen`);
  await page.mouse.click(r[0] + r[2] / 2, r[1] + r[3] / 2);
  await page.waitForTimeout(100);
  await settle(page);
}

async function runBackend(backend, url, serverOrigin) {
  console.log(`\n# ${backend.name}`);
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'tirelab-e2e-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: [...BASE_FLAGS, ...backend.flags],
    viewport: { width: 1280, height: 720 },
  });
  const page = context.pages()[0] ?? await context.newPage();
  const errors = [];
  const foreign = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  context.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith(serverOrigin) && !u.startsWith('data:') && !u.startsWith('blob:')) foreign.push(u);
  });
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => (window.tirelabStats?.frames ?? 0) > 0, null, { timeout: 90000, polling: 'raf' });
  const firstFrameMs = Date.now() - t0;
  const s0 = await stats(page);
  check(true, `first frame after ${firstFrameMs} ms`);
  check(s0.backend === backend.expect, `renderer backend is ${s0.backend} (expected ${backend.expect})`);
  const loadingGone = await page.evaluate(() => document.getElementById('loading') === null);
  check(loadingGone, 'the loading text is gone');
  await settle(page);
  const shot1 = await page.screenshot();
  fs.writeFileSync(path.join(OUT, `${backend.name}-maps-1280x720.png`), shot1);
  const p1 = await pixelStats(context, shot1);
  check(p1.std > 20 && p1.colors > 100, `canvas is not blank (luma σ = ${p1.std.toFixed(1)}, ${p1.colors} colours)`);

  const slider = s0.widgets?.['slider:B'];
  check(Array.isArray(slider), 'the B slider is on screen');
  if (Array.isArray(slider)) {
    const [x, y, w, h] = slider;
    const frames0 = (await stats(page)).frames;
    await drag(page, [x + 12, y + h / 2], [x + 70, y + h / 2]);
    await settle(page);
    const s1 = await stats(page);
    const shot2 = await page.screenshot();
    fs.writeFileSync(path.join(OUT, `${backend.name}-maps-after-drag.png`), shot2);
    const p2 = await pixelStats(context, shot2, shot1);
    check(p2.changed > 0.003, `dragging B changed ${(100 * p2.changed).toFixed(2)} % of the pixels`);
    summary[backend.name] = { firstFrameMs, frameMsWhileDragging: s1.frameMs, framesDuringDrag: s1.frames - frames0 };
  }
  // idle: no repaints without input
  await settle(page);
  const idle0 = (await stats(page)).frames;
  await page.waitForTimeout(2000);
  const idleFps = ((await stats(page)).frames - idle0) / 2;
  check(idleFps <= 1, `idle frame rate ${idleFps} fps`);
  summary[backend.name] = { ...summary[backend.name], idleFps };

  // every view at a laptop and a phone size
  for (const [w, h] of [[1280, 720], [390, 844]]) {
    await page.setViewportSize({ width: w, height: h });
    await settle(page);
    for (const view of VIEWS) {
      const tab = (await stats(page)).widgets?.[`tab:${view.label}`];
      check(Array.isArray(tab), `${w}×${h}: the '${view.label}' tab is on screen`);
      if (!Array.isArray(tab)) continue;
      await page.mouse.click(tab[0] + tab[2] / 2, tab[1] + tab[3] / 2);
      await settle(page);
      if (view.play) {
        const play = (await stats(page)).widgets?.['button:play'];
        check(Array.isArray(play), `${w}×${h}: the play button is on screen`);
        if (Array.isArray(play)) {
          await page.mouse.click(play[0] + play[2] / 2, play[1] + play[3] / 2);
          const f0 = (await stats(page)).frames;
          await page.waitForTimeout(1000);
          const s1 = await stats(page);
          const fps = s1.frames - f0;
          check(fps >= 2, `${w}×${h}: playing repaints (${fps} fps, ${s1.frameMs.toFixed(2)} ms per frame)`);
          summary[backend.name][`playFps${w}`] = fps;
          summary[backend.name][`playFrameMs${w}`] = s1.frameMs;
          await page.mouse.click(play[0] + play[2] / 2, play[1] + play[3] / 2);
          await settle(page);
        }
      }
      const shot = await page.screenshot();
      fs.writeFileSync(path.join(OUT, `${backend.name}-${view.file}-${w}x${h}.png`), shot);
      const p = await pixelStats(context, shot);
      check(p.std > 15 && p.colors > 60, `${w}×${h}: ${view.label} is drawn (luma σ = ${p.std.toFixed(1)}, ${p.colors} colours)`);
    }
  }
  await page.setViewportSize({ width: 1280, height: 720 });

  // permalink round trip: change θ's neighbour B (done above), copy the link, open it in a page
  // with no saved state, and compare the state and the picture
  await clickWidget(page, 'tab:μ–s maps');
  await clickWidget(page, 'button:link');
  await clickWidget(page, 'button:copy-link');
  const linked = await stats(page);
  const hash = await page.evaluate(() => window.location.hash);
  check(hash === '#' + linked.link && linked.link.length > 6, `Copy link put the setup in the URL (${hash.length} characters)`);
  await page.keyboard.press('Escape');
  await settle(page);
  // the notice line differs; compare the plots below it
  const clip = { x: 340, y: 120, width: 900, height: 540 };
  const a = await page.screenshot({ clip });
  const page2 = await context.newPage();
  page2.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page2.addInitScript(() => localStorage.clear());
  await page2.goto(page.url());
  await page2.waitForFunction(() => (window.tirelabStats?.frames ?? 0) > 0, null, { timeout: 90000, polling: 'raf' });
  await settle(page2);
  const s2 = await stats(page2);
  check(s2.link === linked.link, 'the link reopens the same state');
  check((s2.notice ?? '').includes('from the link'), `the page says it opened the link (${s2.notice})`);
  await page2.keyboard.press('Escape');
  await settle(page2);
  const b = await page2.screenshot({ clip });
  const same = await pixelStats(context, a, b);
  check(same.changed < 0.01, `the linked page draws the same plots (${(100 * same.changed).toFixed(2)} % of pixels differ)`);
  await page2.goto('about:blank');
  await page2.goto(page.url().split('#')[0] + '#1.not-base64!');
  await page2.waitForFunction(() => (window.tirelabStats?.frames ?? 0) > 0, null, { timeout: 90000, polling: 'raf' });
  const s3 = await stats(page2);
  check((s3.notice ?? '').includes('could not be opened'), `a malformed link → defaults with a message (${s3.notice})`);
  await page2.close();
  await page.bringToFront();

  // CSV upload through the file picker, then a fit
  await clickWidget(page, 'tab:Fit to data');
  const rows = ['s,mu'];
  for (let i = 1; i <= 40; i++) {
    const s = i / 40;
    rows.push(`${s},${(0.9 * Math.sin(1.6 * Math.atan(12 * s - 0.3 * (12 * s - Math.atan(12 * s))))).toFixed(5)}`);
  }
  const csvPath = path.join(OUT, 'upload.csv');
  fs.writeFileSync(csvPath, rows.join('\n') + '\n');
  const chooser = page.waitForEvent('filechooser', { timeout: 15000 });
  await clickWidget(page, 'button:open-csv');
  try {
    await (await chooser).setFiles(csvPath);
    await page.waitForTimeout(300);
    await settle(page);
    await clickWidget(page, 'button:fit');
    await page.waitForFunction(() => window.tirelabStats?.fitRms !== undefined, null, { timeout: 15000, polling: 100 });
    const sf = await stats(page);
    check(sf.fitRms < 0.5 * sf.fitInitialRms, `the uploaded CSV was fitted (rms ${sf.fitRms.toExponential(2)}, before ${sf.fitInitialRms.toExponential(2)})`);
    const shot = await page.screenshot();
    fs.writeFileSync(path.join(OUT, `${backend.name}-fit-upload.png`), shot);
  } catch (e) {
    check(false, `CSV upload and fit: ${e.message}`);
  }

  // exports arrive as downloads: the setup (JSON for --params) and a PNG of the view
  for (const name of ['setup', 'png']) {
    try {
      await clickWidget(page, 'button:export');
      const download = page.waitForEvent('download', { timeout: 20000 });
      await clickWidget(page, `button:export-${name}`);
      const d = await download;
      const file = path.join(OUT, `${backend.name}-${d.suggestedFilename()}`);
      await d.saveAs(file);
      const bytes = fs.readFileSync(file);
      if (name === 'setup') {
        const setup = JSON.parse(bytes.toString('utf8'));
        check(typeof setup.lugre?.sigma0 === 'number' && typeof setup.wheel?.m === 'number',
          `Export → Setup downloads ${d.suggestedFilename()} with the parameters (σ0 = ${setup.lugre?.sigma0})`);
      } else {
        const png = bytes.subarray(0, 8).toString('hex') === '89504e470d0a1a0a';
        const w = bytes.readUInt32BE(16), h = bytes.readUInt32BE(20);
        check(png && w > 300 && h > 200, `Export → PNG downloads ${d.suggestedFilename()} (${w}×${h}, ${bytes.length} bytes)`);
      }
    } catch (e) {
      check(false, `Export → ${name}: ${e.message}`);
    }
  }

  // the rest starts from the saved state, not from the link
  await page.goto(page.url().split('#')[0]);
  await page.waitForFunction(() => (window.tirelabStats?.frames ?? 0) > 0, null, { timeout: 90000, polling: 'raf' });

  // offline once loaded: the service worker serves the app's own files
  await page.evaluate(async () => { await navigator.serviceWorker.ready; });
  await page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 15000 });
  await context.setOffline(true);
  await page.reload();
  try {
    await page.waitForFunction(() => (window.tirelabStats?.frames ?? 0) > 0, null, { timeout: 30000, polling: 'raf' });
    check(true, 'the page reloads and runs offline');
  } catch (e) {
    check(false, `the page does not run offline: ${e.message}`);
  }
  await context.setOffline(false);

  // corrupted saved state: defaults with a notice, never a crash
  for (const [bad, expected] of [['{"version": 1, "setup": garbage', 'could not be read'], ['{"version": 99}', 'newer tirelab']]) {
    await page.evaluate((b) => { sessionStorage.setItem('plant', b); }, bad);
    await page.addInitScript(() => {
      const b = sessionStorage.getItem('plant');
      if (b !== null) { localStorage.setItem('tirelab_state', b); sessionStorage.removeItem('plant'); }
    });
    await page.reload();
    await page.waitForFunction(() => (window.tirelabStats?.frames ?? 0) > 0, null, { timeout: 30000, polling: 'raf' });
    const s = await stats(page);
    check(typeof s.notice === 'string' && s.notice.includes(expected), `planted bad state → defaults with a notice (${s.notice})`);
  }

  check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(foreign.length === 0, `no request beyond the page's own files${foreign.length ? ': ' + foreign.join(', ') : ''}`);
  await context.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}

async function main() {
  if (!fs.existsSync(path.join(DIST, 'tirelab_bg.wasm'))) {
    console.error(`no web build in ${DIST}: run scripts/web.sh build first`);
    process.exit(2);
  }
  fs.mkdirSync(OUT, { recursive: true });
  const server = await serve();
  const origin = `http://127.0.0.1:${server.address().port}`;
  try {
    for (const b of BACKENDS) {
      try {
        await runBackend(b, `${origin}/index.html`, origin);
      } catch (e) {
        check(false, `${b.name}: ${e.message}`);
      }
    }
  } finally {
    server.close();
  }
  const wasm = fs.statSync(path.join(DIST, 'tirelab_bg.wasm')).size;
  summary.wasmBytes = wasm;
  fs.writeFileSync(path.join(OUT, 'summary.json'), JSON.stringify(summary, null, 2));
  console.log('\n' + JSON.stringify(summary));
  console.log(failures ? `\n${failures} check(s) failed` : '\nall browser checks passed');
  process.exit(failures ? 1 : 0);
}

main();
