// The workbench page as an operator uses it, in Debian's Chromium driven by playwright-core:
// open the printed URL, see frames arrive, click a goal on the table and watch the delivery,
// stop with the HTML button and with the ImGui panel inside the view, and compare a screenshot
// of the page with its golden the way the snapshot tests do. Waits for states, never for times.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';

const pb = process.env.PUSHBENCH;
const here = path.dirname(new URL(import.meta.url).pathname);
const golden = path.join(here, 'golden', 'page.png');
const failures = process.env.SNAPSHOT_FAILURES || path.join(os.tmpdir(), 'pushbench-snapshot-failures');
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'pushbench-page-'));
let server, url, browser, page;
const pageErrors = [];

function waitFor(pred, what) {
  // Polls a condition; the test runner's own timeout bounds a state that never comes.
  return new Promise((resolve, reject) => {
    const tick = async () => {
      try {
        const v = await pred();
        if (v) return resolve(v);
      } catch (err) { return reject(err); }
      setTimeout(tick, 20);
    };
    tick();
  }).catch((e) => { throw new Error(`${what}: ${e.message}`); });
}

const state = (pg = page) => pg.evaluate(() => window.pushbench.state);

// Starts `pushbench serve` with `args` and resolves to it and the URL it prints.
async function startServe(args) {
  const proc = spawn(pb, ['serve', ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  proc.stderr.on('data', () => {});
  const address = await new Promise((resolve, reject) => {
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/open (https?:\/\/\S+)/);
      if (m) resolve(m[1]);
    });
    proc.on('exit', (code) => reject(new Error(`serve exited (${code}) before printing its URL: ${out}`)));
  });
  return { proc, address };
}

// Stops a server with SIGINT, as an operator's Ctrl-C, and asserts that it exits 0.
async function stopServe(proc) {
  const done = new Promise((r) => proc.on('exit', r));
  proc.kill('SIGINT');
  assert.equal(await done, 0, 'serve exits 0 on SIGINT');
}

before(async () => {
  assert.ok(pb && fs.existsSync(pb), 'PUSHBENCH must name the pushbench binary');
  // A strategy for the L-shape, collected at full speed before the server starts.
  execFileSync(pb, ['collect', '--object', 'L-shape', '--samples', '400', '--evaluate', '--no-sync',
    '--out', path.join(dir, 'L-shape.csv')], { stdio: 'ignore' });
  ({ proc: server, address: url } = await startServe(['--object', 'L-shape', '--strategies', dir,
    '--port', '0', '--speed', '8', '--token', 'page-test-token-42', '--no-sync']));
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  page = await browser.newPage({ viewport: { width: 1500, height: 960 }, deviceScaleFactor: 1 });
  page.on('pageerror', (e) => pageErrors.push(e.message));
  // An MJPEG or WebSocket page never finishes loading: wait for the DOM only.
  await page.goto(url, { waitUntil: 'domcontentloaded' });
});

after(async () => {
  if (browser) await browser.close();
  if (server) await stopServe(server);
  fs.rmSync(dir, { recursive: true, force: true });
});

test('the token URL logs in and frames arrive', async () => {
  assert.equal(new URL(page.url()).search, '', 'the token leaves the address bar');
  await waitFor(() => page.evaluate(() => window.pushbench.frames >= 5), 'five frames');
  const s = await state();
  assert.equal(s.object, 'L-shape');
  assert.ok(s.strategy.samples >= 400);
  // The page's method starts where the CLI's does: auto (planned among obstacles, else learned).
  assert.equal(await page.evaluate(() => document.getElementById('method').value), 'auto');
  const f0 = await page.evaluate(() => window.pushbench.frames);
  await waitFor(async () => (await page.evaluate(() => window.pushbench.frames)) > f0 + 10, 'frames keep coming');
});

test('on a slow machine the view still advances, and the count of frames is of frames shown', async () => {
  // The page's CPU 40 times slower: frames arrive faster than they decode. A view that set a new
  // src on every message cancelled each decode before it ended and stood still while its count rose.
  await page.evaluate(() => {
    window.framesLoaded = 0;
    document.getElementById('frame').addEventListener('load', () => window.framesLoaded++);
  });
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setCPUThrottlingRate', { rate: 40 });
  try {
    const [f0, l0] = await page.evaluate(() => [window.pushbench.frames, window.framesLoaded]);
    await waitFor(() => page.evaluate((l0) => window.framesLoaded >= l0 + 3, l0), 'three frames decoded while slow');
    const [f1, l1] = await page.evaluate(() => [window.pushbench.frames, window.framesLoaded]);
    assert.ok(Math.abs((f1 - f0) - (l1 - l0)) <= 1, `${f1 - f0} frames counted, ${l1 - l0} shown`);
  } finally {
    await cdp.send('Emulation.setCPUThrottlingRate', { rate: 1 });
    await cdp.detach();
  }
});

/** Client coordinates of a table point (m), through the view transform the server reports. */
async function clientPoint(x, y, pg = page) {
  const s = await state(pg);
  const box = await pg.locator('#frame').boundingBox();
  const u = s.view.cx + x * s.view.scale, v = s.view.cy - y * s.view.scale;
  return { x: box.x + u * box.width / s.view.width, y: box.y + v * box.height / s.view.height };
}

async function clientOfPanel(id) {
  const s = await state();
  const r = s.panels.find((p) => p.id === id);
  assert.ok(r, `panel widget ${id} in /api/state`);
  const box = await page.locator('#frame').boundingBox();
  return {
    x: box.x + (r.x + r.w / 2) * box.width / s.view.width,
    y: box.y + (r.y + r.h / 2) * box.height / s.view.height,
  };
}

test('a click on the table sets the goal there and the object is delivered', async () => {
  const target = { x: 0.30, y: 0.20 };
  const p = await clientPoint(target.x, target.y);
  await page.mouse.click(p.x, p.y);
  // Drawn at once, before the engine confirms it.
  const drawn = await page.evaluate(() => window.pushbench.pendingGoal);
  assert.ok(drawn, 'the goal is drawn on click');
  assert.ok(Math.hypot(drawn.x - target.x, drawn.y - target.y) < 0.01, `drawn goal ${JSON.stringify(drawn)}`);
  const s = await waitFor(async () => {
    const st = await state();
    return st.goal && st.job.name === 'deliver' ? st : null;
  }, 'the delivery starts');
  assert.ok(Math.hypot(s.goal.x - target.x, s.goal.y - target.y) < 0.01, `engine goal ${JSON.stringify(s.goal)}`);
  const done = await waitFor(async () => {
    const st = await state();
    return st.job.name === 'idle' && st.results.length ? st : null;
  }, 'the delivery ends');
  const r = done.results[done.results.length - 1];
  assert.equal(r.kind, 'deliver');
  assert.equal(r.outcome, 'success', JSON.stringify(r));
  assert.ok(Math.hypot(done.object_pose.x - target.x, done.object_pose.y - target.y) < 0.03);
});

test('a drag from the goal gives it a heading, and the object arrives turned that way', async () => {
  // The object is where the last test left it; a goal 0.3 m across the table, heading 90 deg
  // (the drag goes up the view, which is +y on the table).
  const st0 = await state();
  const target = { x: st0.object_pose.x > 0 ? -0.1 : 0.1, y: -0.15 };
  const before = st0.results.length;
  const p = await clientPoint(target.x, target.y);
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  await page.mouse.move(p.x, p.y - 60, { steps: 5 });
  // The arrow is drawn while the button is held, before anything is sent.
  const dragging = await page.evaluate(() => window.pushbench.pendingGoal);
  assert.ok(dragging && dragging.dragging, `drawn while dragging: ${JSON.stringify(dragging)}`);
  assert.ok(Math.abs(dragging.theta - Math.PI / 2) < 0.05, `drawn heading ${dragging.theta}`);
  await page.mouse.up();
  const s = await waitFor(async () => {
    const st = await state();
    return st.goal && st.goal.theta !== undefined && st.job.name === 'deliver' ? st : null;
  }, 'the delivery with a heading starts');
  assert.ok(Math.hypot(s.goal.x - target.x, s.goal.y - target.y) < 0.01, `engine goal ${JSON.stringify(s.goal)}`);
  assert.ok(Math.abs(s.goal.theta - Math.PI / 2) < 0.05, `engine heading ${s.goal.theta}`);
  const done = await waitFor(async () => {
    const st = await state();
    return st.job.name === 'idle' && st.results.length > before ? st : null;
  }, 'the delivery ends');
  const r = done.results[done.results.length - 1];
  assert.equal(r.outcome, 'success', JSON.stringify(r));
  assert.ok(Math.abs(r.final_heading_error) <= 10 * Math.PI / 180, JSON.stringify(r));
  const off = Math.atan2(Math.sin(done.object_pose.theta - Math.PI / 2), Math.cos(done.object_pose.theta - Math.PI / 2));
  assert.ok(Math.abs(off) < 12 * Math.PI / 180, `object heading ${done.object_pose.theta}`);
  // The state table says it too.
  assert.match(await page.textContent('#state'), /goal\s*[-0-9.]+, [-0-9.]+ m, 90\.0 deg/);
  await page.locator('#view').screenshot({ path: path.join(os.tmpdir(), 'pushbench-heading-view.png') });
});

// The frame's pixels in a square of `half` m round the table point t, read in the page.
async function framePixels(t, half) {
  return page.evaluate(({ t, half }) => {
    const s = window.pushbench.state, img = document.getElementById('frame');
    const c = document.createElement('canvas');
    c.width = s.view.width;
    c.height = s.view.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0, c.width, c.height);
    const r = Math.round(half * s.view.scale);
    const u = Math.round(s.view.cx + t.x * s.view.scale), v = Math.round(s.view.cy - t.y * s.view.scale);
    return { scale: s.view.scale, data: Array.from(g.getImageData(u - r, v - r, 2 * r, 2 * r).data) };
  }, { t, half });
}

test('a coverage goal shows the object\'s ghost at the goal pose and the coverage while it is placed', async () => {
  const st0 = await state();
  const before = st0.results.length;
  // A goal 0.3-0.6 m from where the object lies, heading 0 (a drag to the right).
  const target = { x: st0.object_pose.x > 0 ? -0.3 : 0.3, y: st0.object_pose.y > 0 ? -0.1 : 0.1 };
  const empty = await framePixels(target, 0.15);
  await page.fill('#coverage', '0.95');
  try {
    await placeWithCoverage(before, target, empty);
  } finally {
    // The tests after this one set goals without a coverage, whether or not this one passed.
    await page.fill('#coverage', '');
  }
});

// Sets a goal with heading 0 at `target` by a drag (the coverage field already filled) and checks
// the ghost, the coverage shown and the result; `empty` is the view round `target` before.
async function placeWithCoverage(before, target, empty) {
  const p = await clientPoint(target.x, target.y);
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  await page.mouse.move(p.x + 60, p.y, { steps: 5 });
  await page.mouse.up();
  const s = await waitFor(async () => {
    const st = await state();
    return st.job.name === 'deliver' && st.goal_tolerance && st.goal_tolerance.coverage === 0.95 &&
        typeof st.coverage === 'number' ? st : null;
  }, 'the delivery to a coverage starts, its coverage in the state');
  assert.ok(Math.abs(s.goal.theta) < 0.05, `engine heading ${s.goal.theta}`);
  // The ghost: the L-shape's outline (0.0259 m^2) drawn at the goal pose. The success circle, the
  // goal's marker and the arrows are a tenth of that; half of the ghost's area must have changed.
  const f0 = await page.evaluate(() => window.pushbench.frames);
  await waitFor(async () => (await page.evaluate(() => window.pushbench.frames)) > f0 + 2, 'frames with the goal');
  const ghost = await framePixels(target, 0.15);
  let changed = 0;
  for (let i = 0; i < ghost.data.length; i += 4) {
    const d = Math.max(Math.abs(ghost.data[i] - empty.data[i]), Math.abs(ghost.data[i + 1] - empty.data[i + 1]),
      Math.abs(ghost.data[i + 2] - empty.data[i + 2]));
    if (d > 12) changed++;
  }
  const area = 0.0259 * ghost.scale * ghost.scale;
  assert.ok(changed > 0.5 * area, `${changed} px changed round the goal, the ghost is ${area.toFixed(0)} px`);
  await page.locator('#view').screenshot({ path: path.join(os.tmpdir(), 'pushbench-coverage-ghost.png') });
  // The coverage, as the state table shows it while it is placed.
  assert.match(await page.textContent('#state'), /coverage\s*[0-9.]+ % \(asked 95\.0 %\)/);
  const done = await waitFor(async () => {
    const st = await state();
    return st.job.name === 'idle' && st.results.length > before ? st : null;
  }, 'the placement ends');
  const r = done.results[done.results.length - 1];
  assert.equal(r.outcome, 'success', JSON.stringify(r));
  assert.ok(r.coverage >= 0.95, JSON.stringify(r));
  assert.equal(r.asked_coverage, 0.95);
  assert.equal(r.final_pose.length, 3);
}

async function setSpeed(speed) {
  const status = await page.evaluate(async (v) => (await fetch('/api/params', {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ speed: v }),
  })).status, speed);
  assert.equal(status, 200);
}

// A delivery to the table's far side from the object, in real time (a minute or more), so that
// it is still running when the test stops it however slowly the click reaches the engine on a
// busy machine (at 8x, one finished first while the whole suite ran beside other work).
async function startDelivery() {
  await setSpeed(1);
  const st = await state();
  const before = st.results.length;
  const x = st.object_pose.x > 0 ? -0.45 : 0.45, y = st.object_pose.y > 0 ? -0.35 : 0.35;
  const p = await clientPoint(x, y);
  await page.mouse.click(p.x, p.y);
  await waitFor(async () => (await state()).job.name === 'deliver', 'a delivery runs');
  return before;
}

test('Stop on the HTML button stops the delivery', async () => {
  const before = await startDelivery();
  await page.click('#stop');
  const s = await waitFor(async () => {
    const st = await state();
    return st.job.name === 'idle' && st.results.length > before ? st : null;
  }, 'the job ends');
  assert.equal(s.results[s.results.length - 1].outcome, 'stopped');
  await setSpeed(8);
});

test('STOP on the ImGui panel, clicked through the image, stops the delivery', async () => {
  const before = await startDelivery();
  const p = await clientOfPanel('stop');
  await page.mouse.click(p.x, p.y);
  const s = await waitFor(async () => {
    const st = await state();
    return st.job.name === 'idle' && st.results.length > before ? st : null;
  }, 'the job ends');
  assert.equal(s.results[s.results.length - 1].outcome, 'stopped');
  await waitFor(() => page.evaluate(() => [...document.querySelectorAll('#log li')]
    .some((li) => li.textContent.includes('stop (panel)'))), 'the log names the panel');
  await setSpeed(8);
});

test('a goal the engine refuses is shown where the operator looks', async () => {
  const r = await page.evaluate(async () => {
    const res = await fetch('/api/goal', { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ x: 0.1 }) });
    return { status: res.status, body: await res.json() };
  });
  assert.equal(r.status, 400);
  assert.equal(r.body.field, 'y');
  // Through the page: off the table (in the grey border of the view).
  const s = await state();
  const box = await page.locator('#frame').boundingBox();
  await page.mouse.click(box.x + 4, box.y + 4);
  await waitFor(() => page.evaluate(() => !document.getElementById('error').hidden), 'an error banner');
  const text = await page.textContent('#error');
  assert.match(text, /off the table/);
  // Refused: the table is as it was, no job and the goal unchanged.
  const after = await state();
  assert.equal(after.job.name, 'idle');
  assert.deepEqual(after.goal, s.goal);
});

/** The snapshot rule: exact first, then at most 0.1 % of pixels off by more than 5/255. */
function compare(actualBuf, expectedBuf) {
  const a = PNG.sync.read(actualBuf), e = PNG.sync.read(expectedBuf);
  if (a.width !== e.width || a.height !== e.height) return { ok: false, why: `size ${a.width}x${a.height} vs ${e.width}x${e.height}` };
  let bad = 0;
  const diff = new PNG({ width: a.width, height: a.height });
  for (let i = 0; i < a.data.length; i += 4) {
    let d = 0;
    for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(a.data[i + c] - e.data[i + c]));
    const off = d > 5;
    bad += off;
    diff.data[i] = off ? 255 : e.data[i] * 0.3 + 178;
    diff.data[i + 1] = off ? 0 : e.data[i + 1] * 0.3 + 178;
    diff.data[i + 2] = off ? 0 : e.data[i + 2] * 0.3 + 178;
    diff.data[i + 3] = 255;
  }
  const fraction = bad / (a.width * a.height);
  return { ok: fraction <= 0.001, why: `${bad} pixels (${(fraction * 100).toFixed(3)} %) differ by more than 5/255`, diff };
}

test('Collect with active ticked goes on with active pushes, and the strategy says so', async () => {
  const s0 = await state();
  assert.equal(s0.strategy.collection, 'random');
  const results = s0.results.length;
  await page.fill('#samples', String(s0.strategy.initial + 6));
  await page.uncheck('#evaluate');
  await page.check('#active');
  await page.click('#collect');
  const s = await waitFor(async () => {
    const st = await state();
    return st.job.name === 'idle' && st.results.length > results ? st : null;
  }, 'the collection ends');
  assert.equal(s.results[s.results.length - 1].outcome, 'done');
  assert.equal(s.strategy.initial, s0.strategy.initial + 6);
  // Random samples and active ones in one strategy: the page and the file say so.
  assert.equal(s.strategy.collection, 'mixed');
  await waitFor(async () => (await page.textContent('#strategy')).includes('mixed'), 'the panel');
  await page.uncheck('#active');
  await page.check('#evaluate');
  await page.fill('#samples', '400');
  await page.locator('#samples').blur();
});

test('the page looks like its golden', async () => {
  await page.evaluate(() => { document.getElementById('error').hidden = true; });
  // What changes from run to run (the live view, numbers, paths, the log) is masked.
  const masked = ['#view', '#state', '#log', '#clock', '#job', '#progress', '#strategy', '#link', '#error'];
  const shot = await page.screenshot({ fullPage: false, mask: masked.map((m) => page.locator(m)),
    maskColor: '#808080', animations: 'disabled', caret: 'hide' });
  if (process.env.PUSHBENCH_UPDATE_SNAPSHOTS === '1' || !fs.existsSync(golden)) {
    assert.ok(process.env.PUSHBENCH_UPDATE_SNAPSHOTS === '1', `no golden at ${golden}: run with PUSHBENCH_UPDATE_SNAPSHOTS=1 and look at it`);
    fs.mkdirSync(path.dirname(golden), { recursive: true });
    fs.writeFileSync(golden, shot);
    return;
  }
  const r = compare(shot, fs.readFileSync(golden));
  if (!r.ok) {
    fs.mkdirSync(failures, { recursive: true });
    fs.writeFileSync(path.join(failures, 'page.actual.png'), shot);
    fs.copyFileSync(golden, path.join(failures, 'page.expected.png'));
    if (r.diff) fs.writeFileSync(path.join(failures, 'page.diff.png'), PNG.sync.write(r.diff));
  }
  assert.ok(r.ok, `page screenshot: ${r.why}; see ${failures}/page.{actual,expected,diff}.png`);
});

/** Pixels of the PNG `img` in [x0,x1) x [y0,y1) darker than `level` in every channel. */
function darkPixels(img, x0, y0, x1, y1, level = 100) {
  let n = 0;
  for (let y = Math.max(0, y0); y < Math.min(img.height, y1); y++)
    for (let x = Math.max(0, x0); x < Math.min(img.width, x1); x++) {
      const i = 4 * (y * img.width + x);
      n += img.data[i] < level && img.data[i + 1] < level && img.data[i + 2] < level;
    }
  return n;
}

test('the live view keeps its legend off the table, under it', async () => {
  // On the empty table, nothing dark lies in the table's top-right corner, where the legend
  // used to sit; the legend's labels are in the band under the table.
  const s = await state();
  // The empty table's goal room: none in the band along its edge, room in the middle.
  const room = s.goal_room;
  assert.equal(room.cells[0], '0', 'no room at the corner');
  assert.equal(room.cells[Math.floor(room.rows / 2) * room.columns + Math.floor(room.columns / 2)], '1',
    'room in the middle');
  const frame = await page.evaluate(async () => {
    const b = new Uint8Array(await (await fetch('/api/frame.png')).arrayBuffer());
    return Array.from(b);
  });
  const img = PNG.sync.read(Buffer.from(frame));
  const v = s.view, w = s.table.width / 2, h = s.table.height / 2;
  const right = Math.round(v.cx + w * v.scale), top = Math.round(v.cy - h * v.scale);
  const left = Math.round(v.cx - w * v.scale), bottom = Math.round(v.cy + h * v.scale);
  assert.ok(s.object_pose.x < w - 0.5 && s.robot.x < w - 0.5, 'the object and robot are away from the corner');
  assert.equal(darkPixels(img, right - 260, top + 4, right - 4, top + 160), 0, 'the corner is clear');
  assert.ok(darkPixels(img, left, bottom + 3, right, bottom + 45) > 200, 'labels under the table');
});

test('among obstacles the page shades where goals are impossible and says why one is refused', async () => {
  await setSpeed(50);
  await page.selectOption('#scene', 'clutter');
  const s = await waitFor(async () => {
    const st = await state();
    return st.scene === 'clutter' && st.job.name === 'idle' && st.goal_room ? st : null;
  }, 'the clutter scene with its goal room');
  const room = s.goal_room;
  assert.equal(room.cells.length, room.rows * room.columns);
  assert.ok(room.cells.includes('0') && room.cells.includes('1'));
  const cellPoint = (i, j) => ({
    x: -s.table.width / 2 + (i + 0.5) * room.step, y: -s.table.height / 2 + (j + 0.5) * room.step,
  });
  const alphaAt = async (x, y) => {
    const p = await clientPoint(x, y);
    return page.evaluate(([cx, cy]) => {
      const o = document.getElementById('overlay'), r = o.getBoundingClientRect();
      const px = Math.round((cx - r.left) * o.width / r.width), py = Math.round((cy - r.top) * o.height / r.height);
      return o.getContext('2d').getImageData(px, py, 1, 1).data[3];
    }, [p.x, p.y]);
  };
  // Beside the box at x 0.74-0.86, y -0.06-0.06: in the cell 1.5 cm from its face no heading of
  // the L-shape has 2 cm; two cells farther it has.
  const column = (x) => Math.round((x + s.table.width / 2) / room.step - 0.5);
  const row = (y) => Math.round((y + s.table.height / 2) / room.step - 0.5);
  const tight = cellPoint(column(0.725), row(0.025)), open = cellPoint(column(0.625), row(0.025));
  assert.ok(Math.abs(tight.x - 0.725) < 1e-9 && Math.abs(open.y - 0.025) < 1e-9);
  assert.equal(room.cells[row(0.025) * room.columns + column(0.725)], '0');
  assert.equal(room.cells[row(0.025) * room.columns + column(0.625)], '1');
  // At auto the overlay is shaded over the cell with no room and clear over the one with room.
  await waitFor(async () => (await alphaAt(tight.x, tight.y)) > 0, 'shaded where there is no room');
  assert.equal(await alphaAt(open.x, open.y), 0, 'clear where there is room');
  // One rule for every method: the learned delivery's goals are shaded the same.
  await page.selectOption('#method', 'learned');
  assert.ok((await alphaAt(tight.x, tight.y)) > 0, 'shaded for the learned method too');
  await page.selectOption('#method', 'auto');
  // A click where there is no room is refused at once, in words, and no job starts.
  const before = (await state()).results.length;
  let p = await clientPoint(tight.x, tight.y);
  await page.mouse.click(p.x, p.y);
  await waitFor(() => page.evaluate(() => !document.getElementById('error').hidden), 'an error banner');
  assert.match(await page.textContent('#error'), /leaves no room for 'L-shape'/);
  assert.equal((await state()).job.name, 'idle');
  // A goal beside the box, without the robot's 12 cm of clearance but with the goal's 2 cm, is
  // accepted and the object delivered there; the time limit follows the way.
  p = await clientPoint(open.x, open.y);
  await page.mouse.click(p.x, p.y);
  const done = await waitFor(async () => {
    const st = await state();
    return st.job.name === 'idle' && st.results.length > before ? st : null;
  }, 'the delivery beside the box ends');
  const r = done.results[done.results.length - 1];
  assert.equal(r.kind, 'deliver');
  assert.equal(r.outcome, 'success', JSON.stringify(r));
  assert.ok(r.way > 1.0 && r.time_limit > 480, JSON.stringify(r));
  assert.ok(Math.hypot(done.object_pose.x - open.x, done.object_pose.y - open.y) < 0.03);
  await page.locator('#view').screenshot({ path: path.join(os.tmpdir(), 'pushbench-room-view.png') });
});

test('a goal with room that no way reaches is refused at once, in words, and not shaded', async () => {
  // The corridor with its gap walled up: the goal beyond the wall has room for the L-shape,
  // and no way leads there from the starts.
  const scene = JSON.parse(fs.readFileSync(path.join(here, '..', '..', 'assets', 'scenes', 'corridor.json')));
  scene.name = 'walled-corridor';
  scene.obstacles = [[[-0.02, -0.65], [0.02, -0.65], [0.02, 0.65], [-0.02, 0.65]]];
  const file = path.join(dir, 'walled-corridor.json');
  fs.writeFileSync(file, JSON.stringify(scene));
  const { proc, address } = await startServe(['--scene', file, '--object', 'L-shape', '--strategies', dir,
    '--port', '0', '--speed', '50', '--token', 'page-test-token-43', '--no-sync']);
  const pg = await browser.newPage({ viewport: { width: 1500, height: 960 }, deviceScaleFactor: 1 });
  pg.on('pageerror', (e) => pageErrors.push(e.message));
  try {
    await pg.goto(address, { waitUntil: 'domcontentloaded' });
    const s = await waitFor(async () => {
      const st = await state(pg);
      return st && st.scene === 'walled-corridor' && st.job.name === 'idle' && st.goal_room ? st : null;
    }, 'the walled corridor with its goal room');
    assert.ok(s.object_pose.x < -0.1, 'the object starts before the wall');
    assert.equal(await pg.inputValue('#scene'), 'walled-corridor', 'the selector shows the scene from the file');
    // The goal cell has room: the overlay leaves it clear.
    const room = s.goal_room;
    const i = Math.round((0.5 + s.table.width / 2) / room.step - 0.5);
    const j = Math.round((0.1 + s.table.height / 2) / room.step - 0.5);
    assert.equal(room.cells[j * room.columns + i], '1', 'room at the goal');
    const p = await clientPoint(0.5, 0.1, pg);
    await pg.mouse.click(p.x, p.y);
    await waitFor(() => pg.evaluate(() => !document.getElementById('error').hidden), 'an error banner');
    const words = await pg.textContent('#error');
    assert.match(words, /no way for 'L-shape'/);
    assert.match(words, /closed off from where the object lies/);
    const after = await state(pg);
    assert.equal(after.job.name, 'idle', 'no job started');
    assert.equal(after.results.length, s.results.length, 'no result added');
    await pg.screenshot({ path: path.join(os.tmpdir(), 'pushbench-no-way.png') });
  } finally {
    await pg.close();
    await stopServe(proc);
  }
});

test('over https (a self-signed certificate) the page logs in with a Secure cookie, streams and delivers', async () => {
  const cert = path.join(dir, 'cert.pem'), key = path.join(dir, 'key.pem');
  execFileSync('openssl', ['req', '-x509', '-newkey', 'rsa:2048', '-nodes', '-keyout', key, '-out', cert,
    '-days', '2', '-subj', '/CN=127.0.0.1', '-addext', 'subjectAltName=IP:127.0.0.1,DNS:localhost'],
  { stdio: 'ignore' });
  fs.chmodSync(key, 0o600);
  const { proc, address } = await startServe(['--object', 'L-shape', '--strategies', dir, '--port', '0',
    '--speed', '8', '--token', 'page-test-token-44', '--no-sync', '--tls-cert', cert, '--tls-key', key]);
  assert.match(address, /^https:\/\/127\.0\.0\.1:\d+\/\?token=/);
  // The test's own certificate: the browser is told to take it (a user would add it once).
  const context = await browser.newContext({ ignoreHTTPSErrors: true, viewport: { width: 1500, height: 960 } });
  const pg = await context.newPage();
  pg.on('pageerror', (e) => pageErrors.push(e.message));
  try {
    await pg.goto(address, { waitUntil: 'domcontentloaded' });
    assert.equal(new URL(pg.url()).protocol, 'https:');
    assert.equal(new URL(pg.url()).search, '', 'the token leaves the address bar');
    const cookies = await context.cookies();
    const login = cookies.find((c) => c.name.startsWith('pushbench_token_'));
    assert.ok(login, 'the login cookie');
    assert.equal(login.secure, true, 'the cookie is Secure over TLS');
    assert.equal(login.httpOnly, true);
    await waitFor(() => pg.evaluate(() => window.pushbench.frames >= 5), 'five frames over wss');
    const p = await clientPoint(0.25, 0.1, pg);
    await pg.mouse.click(p.x, p.y);
    await waitFor(async () => (await state(pg)).job.name === 'deliver', 'a delivery started from the https page');
    await pg.screenshot({ path: path.join(os.tmpdir(), 'pushbench-https.png') });
  } finally {
    await context.close();
    await stopServe(proc);
  }
});

test('the page raised no script errors', () => {
  assert.deepEqual(pageErrors, []);
});
