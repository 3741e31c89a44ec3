// End to end in a real browser: vibrobed serve on a run folder, Debian's headless Chromium driven by
// playwright-core. Clicks ImGui controls in the streamed frame, checks that the next frame shows the change,
// saves the view and checks that `vibrobed render --view` replays it to the exported image, then stops the
// server with SIGINT. Before that: a plain `chromium --headless --screenshot` and a page without scripts show
// the view (the server inlines its newest frame), and the address follows the view and sets it when shared.
//   node viewer.test.mjs VIBROBED VIEWER_FIXTURE WORKDIR
// Exit 77 (CTest: skipped) with the reason when Chromium or playwright-core is not installed.
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, rmSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const [vibrobed, fixture, work] = process.argv.slice(2);
const chromium = process.env.VB_CHROMIUM || '/usr/bin/chromium';
function skip(why) {
  console.log(`SKIPPED: ${why}`);
  process.exit(77);
}
if (!vibrobed || !fixture || !work) {
  console.error('usage: node viewer.test.mjs VIBROBED VIEWER_FIXTURE WORKDIR');
  process.exit(2);
}
if (!existsSync(chromium)) skip(`no Chromium at ${chromium} (scripts/setup installs Debian's chromium)`);
let playwright;
try {
  playwright = createRequire(import.meta.url)('playwright-core');
} catch {
  skip('playwright-core is not installed (scripts/setup runs npm ci in tests/browser)');
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const run = path.join(work, 'run');
if (spawnSync(fixture, [run], { stdio: 'inherit' }).status !== 0) throw new Error('viewer_fixture failed');

// The server: port 0 picks a free one; the URL is on its first lines.
const server = spawn(vibrobed, ['serve', run, '--port', '0', '--size', '960x640'],
                     { env: { ...process.env, GALLIUM_DRIVER: 'llvmpipe' }, stdio: ['ignore', 'pipe', 'inherit'] });
let out = '';
server.stdout.on('data', (d) => { out += d; });
const exited = new Promise((r) => server.on('exit', (code, signal) => r({ code, signal })));
let url = null;
for (let i = 0; i < 200 && !url; i++) {
  const m = out.match(/open (http:\/\/127\.0\.0\.1:\d+\/)/);
  if (m) url = m[1];
  else await sleep(50);
}
if (!url) {
  server.kill('SIGKILL');
  throw new Error(`the server printed no URL:\n${out}`);
}
console.log(`server at ${url}`);
const state = async () => (await fetch(url + 'api/state')).json();

const browser = await playwright.chromium.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
});
try {
  // 0. A page that runs no script shows the view, not "connecting…": the server inlines its newest frame.
  // Once as the issue has it (a plain `chromium --headless --screenshot`), once in a page with scripts off.
  const shot = path.join(work, 'headless.png');
  const hs = spawnSync(chromium, ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run',
                                  '--window-size=1200,800', `--screenshot=${shot}`, url],
                       { encoding: 'utf8', timeout: 60000 });
  check(hs.status === 0 && existsSync(shot), `chromium --headless --screenshot ran (${hs.status})`);
  if (existsSync(shot)) {
    const blank = await browser.newPage();
    // The frame's white background: the page itself is dark grey (#2b2b2b), so white means the view is there.
    const white = await blank.evaluate(async (b64) => {
      const im = new Image();
      im.src = 'data:image/png;base64,' + b64;
      await im.decode();
      const cv = document.createElement('canvas');
      cv.width = im.width;
      cv.height = im.height;
      const cx = cv.getContext('2d');
      cx.drawImage(im, 0, 0);
      const d = cx.getImageData(0, 0, im.width, im.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] > 245 && d[i + 1] > 245 && d[i + 2] > 245) n++;
      return n / (d.length / 4);
    }, readFileSync(shot).toString('base64'));
    check(white > 0.2, `the headless screenshot shows the view (${(100 * white).toFixed(0)} % frame white)`);
    await blank.close();
  }
  const bare = await browser.newPage({ viewport: { width: 1200, height: 800 }, javaScriptEnabled: false });
  await bare.goto(url);
  const bareImg = await bare.locator('#view').evaluate((e) => ({ w: e.naturalWidth, src: e.src.slice(0, 22) }));
  const bareStatus = await bare.locator('#status').textContent();
  check(bareImg.w === 960 && bareImg.src === 'data:image/png;base64,' && /^frame \d+$/.test(bareStatus),
        `without scripts the page shows a 960 px frame (${JSON.stringify(bareImg)}, "${bareStatus}")`);
  await bare.close();

  const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
  page.on('console', (m) => { if (m.type() === 'error') console.log('page error:', m.text()); });
  await page.goto(url);
  const img = page.locator('#view');
  await page.waitForFunction(() => Number(document.getElementById('view').dataset.seq || 0) >= 1, null, { timeout: 20000 });
  check(true, 'the page shows the first frame');
  const seqNow = async () => Number(await img.getAttribute('data-seq'));
  // Frame pixels → page pixels (the page scales the frame to fit).
  const box = await img.boundingBox();
  const s0 = await state();
  console.log(`GL renderer: ${s0.renderer}`);
  const toPage = (r) => ({ x: box.x + (r[0] + r[2] / 2) * box.width / s0.view.width,
                           y: box.y + (r[1] + r[3] / 2) * box.height / s0.view.height });

  // 1. Click the ΔK radio button: the view's field changes and the next frame shows it.
  const before = await img.screenshot();
  const seq1 = await seqNow();
  const dk = toPage(s0.widgets.quantity_dk);
  await page.mouse.move(dk.x, dk.y);
  await page.mouse.click(dk.x, dk.y);
  let s1 = s0;
  for (let i = 0; i < 100 && s1.view.quantity !== 'dk'; i++) { await sleep(50); s1 = await state(); }
  check(s1.view.quantity === 'dk', `clicking ΔK selects it (quantity ${s1.view.quantity})`);
  await page.waitForFunction((n) => Number(document.getElementById('view').dataset.seq) > n, s1.frame - 1, { timeout: 10000 });
  await page.waitForFunction((n) => Number(document.getElementById('view').dataset.seq) >= n, s1.frame, { timeout: 10000 });
  const after = await img.screenshot();
  check(!before.equals(after) && (await seqNow()) > seq1, 'the next frame shows the change');
  const dkLimits = (await state()).limits;  // those of a frame that shows ΔK at the first slice
  // The address follows the view (each frame's X-View-Query), so that it can be shared.
  let search = new URL(page.url()).search;
  for (let i = 0; i < 100 && !search.startsWith('?field=dk1&'); i++) { await sleep(50); search = new URL(page.url()).search; }
  check(search === '?' + (await state()).query, `the address holds the view (${search})`);

  // 2. The arrow key steps the phase slice (keyboard forwarded to ImGui).
  const mid = { x: box.x + box.width * 0.75, y: box.y + box.height * 0.5 };
  await page.mouse.click(mid.x, mid.y);
  await page.keyboard.press('ArrowRight');
  let s2 = s1;
  for (let i = 0; i < 100 && s2.view.slice === s1.view.slice; i++) { await sleep(50); s2 = await state(); }
  check(s2.view.slice === (s1.view.slice + 1) % s1.available.slices, `→ steps the slice to ${s2.view.slice}`);

  // The value probe: hovering the map shows value ± error, x and z (mm) and the slice next to the cursor. It
  // reads the newest rendered frame, which may still be the previous slice's for a moment after the view
  // changed (a loaded machine): the pointer moves a pixel at a time until the probe names the new slice.
  const probeText = () => page.evaluate(() => {
    const p = document.getElementById('probe');
    return !p.hidden && p.textContent.includes('±') ? p.textContent : null;
  });
  let probed = null;
  for (let i = 0; i < 50 && !(probed && probed.includes(`k = ${s2.view.slice} of`)); i++) {
    await page.mouse.move(mid.x + 6 + (i % 2), mid.y + 4);
    await sleep(200);
    probed = await probeText();
  }
  check(probed !== null && /x = -?[\d.]+ mm, z = -?[\d.]+ mm/.test(probed) && probed.includes(`k = ${s2.view.slice} of`),
        `hovering the map shows the probe (${JSON.stringify(probed)})`);
  // Issue 28 §4: the automatic colour limits are the figures' rule over every slice, so they stay put while the
  // slice changes (they once went ±5, ±10, ±15 µJ from slice to slice). The probe has just named the new
  // slice, so the newest frame is that slice's.
  const nextLimits = (await state()).limits;
  check(s2.view.auto_limits !== false && JSON.stringify(nextLimits) === JSON.stringify(dkLimits) && dkLimits[1] > dkLimits[0],
        `automatic colour limits stay fixed across slices (${JSON.stringify(dkLimits)} → ${JSON.stringify(nextLimits)})`);
  const pr = await page.locator('#probe').boundingBox();
  check(pr && Math.abs(pr.x - (mid.x + 6)) < 60 && Math.abs(pr.y - (mid.y + 4)) < 60, 'the probe sits next to the cursor');

  // And far from the first slice: the fixture's ΔK at k = 6 peaks at 0.4 of its k = 0 peak, yet the automatic
  // limits are the same.
  const tab6 = await browser.newPage({ viewport: { width: 800, height: 600 } });
  await tab6.goto(`${url}?field=dk1&slice=6`);
  const s6 = await state();
  check(s6.view.slice === 6 && JSON.stringify(s6.limits) === JSON.stringify(dkLimits),
        `the automatic limits at slice 6 are those of slice 0 (${JSON.stringify(s6.limits)})`);
  await tab6.close();

  // A second tab opened from a shared address shows that view (the query applied before the page's frame);
  // closing it while its frame request waits leaves the first one working.
  const tab2 = await browser.newPage({ viewport: { width: 800, height: 600 } });
  const shared = `${url}?field=dk1&slice=${s2.view.slice}&x=10&z=15&w=80&lo=-0.5&hi=0.5&plot=1`;
  await tab2.goto(shared);
  const sShared = await state();
  check(sShared.view.field === 'dk1' && sShared.view.slice === s2.view.slice &&
        Math.abs(sShared.view.camera_width - 0.08) < 1e-9 && Math.abs(sShared.view.camera_x - 0.01) < 1e-9 &&
        sShared.view.auto_limits === false && sShared.limits[0] === -0.5 && sShared.plot_on === true,
        `a shared address sets the view (${sShared.query})`);
  const tab2Seq = Number(await tab2.locator('#view').getAttribute('data-seq'));
  check(tab2Seq >= sShared.frame - 1, `its page opens on that view's frame (${tab2Seq}, state ${sShared.frame})`);
  await tab2.waitForFunction(() => Number(document.getElementById('view').dataset.seq || 0) >= 1, null, { timeout: 20000 });
  check(true, 'a second tab shows frames too');
  await tab2.close();
  // Each key's effect is awaited on its own: the two presses may reach the server in separate frames.
  const slices = s2.available.slices;
  const waitSlice = async (want) => {
    let st = await state();
    for (let i = 0; i < 100 && st.view.slice !== want; i++) { await sleep(50); st = await state(); }
    return st.view.slice === want;
  };
  await page.keyboard.press('ArrowLeft');
  const left = await waitSlice((s2.view.slice + slices - 1) % slices);
  await page.keyboard.press('ArrowRight');
  const right = await waitSlice(s2.view.slice);
  check(left && right, 'the first tab still drives the view after the second closed');

  // 3. Save view and Export figure through their buttons; the saved view replays in batch to the export.
  // The buttons' places now (the shared address's fixed limits added the low/high inputs above them).
  const sNow = await state();
  for (const b of ['save_view', 'export_figure']) {
    const p = toPage(sNow.widgets[b]);
    await page.mouse.click(p.x, p.y);
    await sleep(300);
  }
  for (let i = 0; i < 100 && !existsSync(path.join(run, 'exports', 'view_001.png')); i++) await sleep(50);
  let s3 = await state();
  for (let i = 0; i < 100 && !s3.message.startsWith('exported'); i++) { await sleep(50); s3 = await state(); }
  check(existsSync(path.join(run, 'view.toml')), 'Save view wrote view.toml');
  check(existsSync(path.join(run, 'exports', 'view_001.png')), 'Export figure wrote exports/view_001.png');
  const replay = path.join(work, 'replay.png');
  const r = spawnSync(vibrobed, ['render', run, '--view', path.join(run, 'view.toml'), '-o', replay],
                      { env: { ...process.env, GALLIUM_DRIVER: 'llvmpipe' }, encoding: 'utf8' });
  check(r.status === 0, `vibrobed render --view ran (${(r.stderr || '').trim()})`);
  const cmp = spawnSync(vibrobed, ['compare', replay, path.join(run, 'exports', 'view_001.png')], { encoding: 'utf8' });
  check(cmp.status === 0, `the batch replay equals the exported view (${cmp.stdout.trim()})`);
  check(readFileSync(path.join(run, 'view.toml'), 'utf8').includes('quantity = "dk"'), 'the saved view holds ΔK');
  check(s3.message.startsWith('exported'), `the panel reports the export (${s3.message})`);
} catch (err) {
  // A step that throws still ends in the SIGINT below, so that the server never outlives the test.
  check(false, `the browser steps ran through (${err && err.stack ? err.stack : err})`);
} finally {
  await browser.close();
}

// Ctrl-C: a clean stop, exit 130 (as vibrobed run).
server.kill('SIGINT');
const how = await Promise.race([exited, sleep(10000).then(() => null)]);
if (!how) server.kill('SIGKILL');
check(how && how.code === 130, `SIGINT stops the server cleanly, exit 130 as vibrobed run (${JSON.stringify(how)})`);
console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
process.exit(failures ? 1 : 0);
