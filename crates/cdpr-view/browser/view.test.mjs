// Browser test of `cdpr view` pages in headless Debian Chromium (run by run.sh, which makes
// the pages and passes their paths in the environment). Fails on any console error.
//
//   VIEW_POSE   a one-pose page           VIEW_TRAJ  a page from a trajectory file
//   VIEW_BIG    a 10,000-node page        VIEW_SHOT  where to write the screenshot (PNG)
//   VIEW_REPORT the report.html of `cdpr experiment large16-circle` (embeds a view)
//   VIEW_PULLEYS      a one-pose page of tho8-pulleys (guide pulleys, tilted swivel axes)
//   VIEW_PULLEYS_IK   `cdpr ik --format json` of that pose     VIEW_PULLEYS_TRAJ  a circle of it
//   VIEW_PULLEYS_SHOT where to write the screenshot of a pulley (PNG)

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

const env = (name) => {
  const v = process.env[name];
  assert.ok(v, `${name} is not set (run crates/cdpr-view/browser/run.sh)`);
  return v;
};
const VIEWPORT = { width: 1280, height: 760 };
const BACKGROUND = [255, 255, 255];
let browser, profile; // browser: the persistent context

before(async () => {
  profile = mkdtempSync(join(tmpdir(), 'cdpr-view-chromium-'));
  // A fresh, empty profile (Playwright passes it as --user-data-dir).
  browser = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    viewport: VIEWPORT,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
});
after(async () => {
  await browser?.close();
  rmSync(profile, { recursive: true, force: true });
});

// A new page and the list that its console errors, uncaught exceptions and requests other than
// local files, blobs, data and iframe srcdocs go to (there must be no network at all).
async function watchedPage() {
  const page = await browser.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`exception: ${e.message}`));
  page.on('request', (r) => {
    const u = r.url();
    if (!/^(file|blob|data):/.test(u) && u !== 'about:srcdoc') errors.push(`network: ${u}`);
  });
  return { page, errors };
}

// Opens `file`, waits for the first rendered frame.
async function open(file) {
  const { page, errors } = await watchedPage();
  const t0 = Date.now();
  await page.goto(`file://${file}`);
  await page.waitForFunction(() => window.cdprView && window.cdprView.ready, null, { timeout: 60_000 });
  return { page, errors, loadMs: Date.now() - t0 };
}

// RGB of the screenshot `png` at CSS pixels `points`, read back through a canvas.
async function pixels(png, points) {
  const page = await browser.newPage();
  const rgb = await page.evaluate(async ({ b64, points }) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return points.map(([x, y]) => {
      // The most non-background pixel of the 5 × 5 block around (x, y).
      const d = g.getImageData(Math.round(x) - 2, Math.round(y) - 2, 5, 5).data;
      let best = [255, 255, 255], far = -1;
      for (let k = 0; k < d.length; k += 4) {
        const dist = Math.abs(255 - d[k]) + Math.abs(255 - d[k + 1]) + Math.abs(255 - d[k + 2]);
        if (dist > far) { far = dist; best = [d[k], d[k + 1], d[k + 2]]; }
      }
      return best;
    });
  }, { b64: png.toString('base64'), points });
  await page.close();
  return rgb;
}
const differs = (rgb) => rgb.reduce((s, c, k) => s + Math.abs(c - BACKGROUND[k]), 0) > 60;

// Points in CSS pixels where the platform centre and each cable's middle are drawn, and
// whether each is on the canvas (not under the panel or the legend).
async function drawnPoints(page) {
  return page.evaluate((width) => {
    const v = window.cdprView, K = v.meta.curve_points;
    const onCanvas = ([x, y]) => document.elementFromPoint(x, y)?.tagName === 'CANVAS';
    const at = (p) => { const q = v.project(p); return { q, visible: onCanvas(q) }; };
    return {
      platform: at(v.platformCentre()),
      cables: v.meta.cables.map((_, i) => at(v.cablePoint(i, (K - 1) >> 1))),
      empty: { q: [width - 8, 8], visible: onCanvas([width - 8, 8]) },
    };
  }, VIEWPORT.width);
}

test('pose page: first frame, platform and cables drawn, no console error', async () => {
  const { page, errors } = await open(env('VIEW_POSE'));
  const pts = await drawnPoints(page);
  const png = await page.screenshot();
  const targets = [pts.platform, ...pts.cables].filter((p) => p.visible);
  assert.ok(pts.platform.visible, 'platform centre under an overlay');
  assert.ok(targets.length >= pts.cables.length, `only ${targets.length - 1} cable midpoints visible`);
  const rgb = await pixels(png, [...targets.map((p) => p.q), pts.empty.q]);
  const empty = rgb.pop();
  assert.ok(!differs(empty), `the empty corner is not background: ${empty}`);
  rgb.forEach((c, k) => assert.ok(differs(c), `${k === 0 ? 'platform' : `cable ${k - 1}`} not drawn at ${targets[k].q}: ${c}`));
  // Cable ends sit on the anchors and on the platform's attachment points (the pose's
  // R = Rz·Ry·Rx as three.js applies it), within f32.
  const ends = await page.evaluate(() => {
    const v = window.cdprView, K = v.meta.curve_points;
    return v.meta.cables.map((c, i) => ({
      a: c.anchor_m, first: v.cablePoint(i, 0), att: v.attachmentWorld(i), last: v.cablePoint(i, K - 1),
    }));
  });
  for (const [i, e] of ends.entries()) {
    for (let d = 0; d < 3; d++) {
      assert.ok(Math.abs(e.first[d] - e.a[d]) < 1e-5, `cable ${i} start`);
      assert.ok(Math.abs(e.last[d] - e.att[d]) < 1e-5, `cable ${i} end ${e.last} vs attachment ${e.att}`);
    }
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('pose page: drawn sag equals the library deflection, scaled by the exaggeration', async () => {
  const { page, errors } = await open(env('VIEW_POSE'));
  const r = await page.evaluate(() => {
    const v = window.cdprView, K = v.meta.curve_points, out = [];
    const sub = (a, b) => a.map((x, d) => x - b[d]);
    const dev = (p, a, m) => {
      // Distance of p from the line a–m.
      const c = sub(m, a), q = sub(p, a), cc = c.reduce((s, x) => s + x * x, 0);
      const t = q.reduce((s, x, d) => s + x * c[d], 0) / cc;
      return Math.hypot(...q.map((x, d) => x - t * c[d]));
    };
    for (let i = 0; i < v.meta.cables.length; i++) {
      let d1 = 0, d10 = 0;
      const a = v.curvePoint(0, i, 0, 1), m = v.curvePoint(0, i, K - 1, 1);
      for (let k = 1; k < K - 1; k++) {
        d1 = Math.max(d1, dev(v.curvePoint(0, i, k, 1), a, m));
        d10 = Math.max(d10, dev(v.curvePoint(0, i, k, 10), a, m));
      }
      const text = v.cableText(0, i);
      const lib = Number(/max deflection\s+([0-9.]+) mm/.exec(text)[1]) / 1000;
      out.push({ d1, d10, lib });
    }
    return out;
  });
  for (const [i, c] of r.entries()) {
    assert.ok(c.lib > 0, `cable ${i}: library deflection`);
    assert.ok(Math.abs(c.d1 - c.lib) <= 0.01 * c.lib + 2e-5, `cable ${i}: drawn ${c.d1} vs library ${c.lib}`);
    assert.ok(Math.abs(c.d10 - 10 * c.d1) <= 1e-3 * c.d10, `cable ${i}: ×10 gives ${c.d10}, expected ${10 * c.d1}`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

// The colour of the legend's bar at fraction r (0 = τ_min, 1 = τ_max), read from the bar's
// CSS gradient as the browser computed it (sRGB stops, interpolated between them).
async function legendColour(page, rs) {
  return page.evaluate((rs) => {
    const css = getComputedStyle(document.querySelector('#legend .bar')).backgroundImage;
    const stops = [...css.matchAll(/rgb\((\d+), (\d+), (\d+)\) ([0-9.]+)%/g)]
      .map((m) => ({ rgb: [Number(m[1]), Number(m[2]), Number(m[3])], at: Number(m[4]) / 100 }));
    return rs.map((r) => {
      let k = 1;
      while (k < stops.length - 1 && stops[k].at < r) k++;
      const a = stops[k - 1], b = stops[k], u = Math.min(1, Math.max(0, (r - a.at) / (b.at - a.at)));
      return a.rgb.map((x, d) => x + u * (b.rgb[d] - x));
    });
  }, rs);
}

test('pose page: sag slider spans 1× to 1000×; tension colours relative to the bounds, as the legend reads', async () => {
  const { page, errors } = await open(env('VIEW_POSE'));
  const K = await page.evaluate(() => window.cdprView.meta.curve_points);
  // Drawn deflection of each cable's middle point from its chord, at the current slider.
  const drawn = () => page.evaluate(() => {
    const v = window.cdprView, K = v.meta.curve_points;
    return v.meta.cables.map((_, i) => {
      const a = v.cablePoint(i, 0), b = v.cablePoint(i, K - 1), p = v.cablePoint(i, (K - 1) >> 1);
      const c = b.map((x, d) => x - a[d]), q = p.map((x, d) => x - a[d]);
      const t = q.reduce((s, x, d) => s + x * c[d], 0) / c.reduce((s, x) => s + x * x, 0);
      return Math.hypot(...q.map((x, d) => x - t * c[d]));
    });
  });
  const slide = async (key) => {
    const f = await page.evaluate(() => window.cdprView.frames);
    await page.focus('#exag');
    await page.keyboard.press(key);
    await page.waitForFunction((f) => window.cdprView.frames > f, f);
    return { s: await page.evaluate(() => window.cdprView.exaggeration), label: await page.textContent('#exag-label'), d: await drawn() };
  };
  const lo = await slide('Home'), hi = await slide('End');
  assert.equal(lo.s, 1);
  assert.equal(lo.label, '×1');
  assert.ok(Math.abs(hi.s - 1000) < 1e-9, `slider end ${hi.s}`);
  assert.equal(hi.label, '×1000');
  for (const [i, d1] of lo.d.entries()) {
    assert.ok(d1 > 0, `cable ${i} drawn straight at ×1`);
    assert.ok(Math.abs(hi.d[i] - 1000 * d1) <= 2e-3 * hi.d[i], `cable ${i}: ×1000 draws ${hi.d[i]}, ×1 ${d1}`);
  }
  // Colour at each end: the legend's colour at (τ − τ_min)/(τ_max − τ_min), with τ the
  // tension the tooltip reports at that end (anchor: first point, platform: last point); the
  // sRGB interpolation of the bar is within 1/255 of the ramp here, so 3/255 tells r apart
  // to ~0.02 (the tensions span r = 0.08…0.14).
  const ends = await page.evaluate((K) => {
    const v = window.cdprView;
    return v.meta.cables.map((c, i) => {
      const text = v.cableText(0, i);
      const at = (key) => Number(new RegExp(`${key}\\s+([0-9.]+) N`).exec(text)[1]);
      return {
        lo: c.tension_min_n, hi: c.tension_max_n, anchor: at('tension anchor'), platform: at('tension platform'),
        anchorColour: v.cableColour(i, 0), platformColour: v.cableColour(i, K - 1),
      };
    });
  }, K);
  const rs = ends.flatMap((e) => [e.anchor, e.platform].map((t) => (t - e.lo) / (e.hi - e.lo)));
  for (const r of rs) assert.ok(r >= -1e-6 && r <= 1 + 1e-6, `tension outside its bounds: r = ${r}`);
  assert.ok(Math.max(...rs) - Math.min(...rs) > 0.05, `tensions too alike to test the colours: ${rs}`);
  const want = await legendColour(page, rs);
  ends.flatMap((e) => [e.anchorColour, e.platformColour]).forEach((got, k) => {
    const diff = Math.max(...got.map((x, d) => Math.abs(x - want[k][d])));
    assert.ok(diff <= 3, `cable ${k >> 1} ${k & 1 ? 'platform' : 'anchor'} end: colour ${got}, legend at r = ${rs[k].toFixed(3)}: ${want[k].map(Math.round)}`);
  });
  // The legend names what the colours mean, and is on the page.
  const legend = await page.evaluate(() => {
    const el = document.getElementById('legend'), r = el.getBoundingClientRect();
    return { text: el.textContent, inside: r.width > 0 && r.right <= innerWidth && r.bottom <= innerHeight };
  });
  assert.ok(legend.inside, 'legend off the page');
  for (const key of ['relative to its bounds', 'τmin', 'τmax', 'below τmin', 'above τmax']) {
    assert.ok(legend.text.includes(key), `legend lacks ${key}: ${legend.text}`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('trajectory page: time slider, play/pause, path drawn, hover tooltip, screenshot', async () => {
  const { page, errors } = await open(env('VIEW_TRAJ'));
  const n = await page.evaluate(() => window.cdprView.meta.nodes);
  assert.ok(n > 10);
  const before = await page.evaluate(() => ({ c: window.cdprView.platformCentre(), f: window.cdprView.frames }));
  // Step the time slider with the keyboard, as a user would.
  await page.focus('#time');
  for (let k = 0; k < 10; k++) await page.keyboard.press('ArrowRight');
  await page.waitForFunction((f) => window.cdprView.frames > f, before.f);
  const stepped = await page.evaluate(() => ({
    node: window.cdprView.node, c: window.cdprView.platformCentre(), label: document.getElementById('node').textContent,
  }));
  assert.equal(stepped.node, 10);
  assert.match(stepped.label, new RegExp(`node 11 / ${n}`));
  assert.ok(Math.hypot(...stepped.c.map((x, d) => x - before.c[d])) > 1e-3, 'platform did not move');
  // Play, then pause.
  await page.click('#play');
  await page.waitForFunction(() => window.cdprView.node > 12, null, { timeout: 10_000 });
  await page.click('#play');
  const paused = await page.evaluate(() => window.cdprView.node);
  await page.waitForTimeout(300);
  assert.equal(await page.evaluate(() => window.cdprView.node), paused, 'still moving after pause');
  assert.equal(await page.evaluate(() => window.cdprView.playing), false);
  // Hover a cable a quarter of the way from its anchor: the tooltip names it with its
  // length, sag and tensions.
  await page.evaluate(() => window.cdprView.setNode(0));
  await page.waitForTimeout(100);
  // The path is drawn: the platform origin's positions at later nodes are not background.
  await page.waitForFunction(() => window.cdprView.sharp, null, { timeout: 10_000 });
  const path = await page.evaluate((n) => {
    const v = window.cdprView;
    return [0.25, 0.5, 0.75].map((u) => v.project(v.pathPoint(Math.round(u * (n - 1)))))
      .filter(([x, y]) => document.elementFromPoint(x, y)?.tagName === 'CANVAS');
  }, n);
  assert.ok(path.length >= 2, `only ${path.length} path points on the canvas`);
  (await pixels(await page.screenshot(), path)).forEach((c, k) => assert.ok(differs(c), `path not drawn at ${path[k]}: ${c}`));
  const mid = await page.evaluate(() => {
    const v = window.cdprView;
    return v.meta.cables.map((_, i) => v.project(v.cablePoint(i, (v.meta.curve_points - 1) >> 2)));
  });
  let shown = null;
  for (const [i, [x, y]] of mid.entries()) {
    await page.mouse.move(x, y);
    const t = await page.evaluate(() => { const el = document.getElementById('tooltip'); return el.hidden ? null : el.textContent; });
    if (t && t.startsWith(`cable ${i} `)) { shown = t; break; }
  }
  assert.ok(shown, 'no tooltip on any cable');
  for (const key of ['unstrained length', 'sag (arc − chord)', 'tension platform', 'tension anchor']) {
    assert.ok(shown.includes(key), `tooltip lacks ${key}: ${shown}`);
  }
  assert.match(shown, /tension anchor\s+[0-9.]+ N/);
  // The screenshot for the docs, with the tooltip, once the still view is redrawn sharp.
  await page.waitForFunction(() => window.cdprView.sharp, null, { timeout: 10_000 });
  await page.screenshot({ path: env('VIEW_SHOT') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('10,000-node trajectory plays at ≥ 30 frames/s', async () => {
  const { page, errors, loadMs } = await open(env('VIEW_BIG'));
  assert.equal(await page.evaluate(() => window.cdprView.meta.nodes), 10_000);
  // Compact per-node data: the file holds the nodes as base64 f32/u8 arrays only (time, pose,
  // cable ends, interior curve points as (t, δ), 7 numbers and a status per cable, a node
  // status), besides a fixed ~0.7 MB (three.js, the page's code, the robot).
  const { m, K } = await page.evaluate(() => ({ m: window.cdprView.meta.cables.length, K: window.cdprView.meta.curve_points }));
  const packed = 4 * (1 + 6 + m * (3 + 2 * (K - 2) + 7)) + m + 1;
  const bytes = statSync(env('VIEW_BIG')).size;
  console.log(`# 10,000 nodes: ${(bytes / 1e6).toFixed(1)} MB page, ${(bytes / 1e4).toFixed(0)} bytes per node all told; ` +
    `the node arrays ${packed} bytes per node, ${Math.ceil(packed * 4 / 3)} in base64`);
  assert.ok(bytes <= 1e6 + 10_000 * Math.ceil(packed * 4 / 3) * 1.01, `${bytes} bytes for 10,000 nodes`);
  await page.selectOption('#speed', '10');
  await page.click('#play');
  await page.waitForTimeout(500);
  // Frames drawn per second while playing, over 3-s windows: the best of up to five (the
  // 2-core machine is shared; a load spike in one window is not the page's frame rate).
  const windows = [];
  for (let k = 0; k < 5 && !(windows.length && windows.at(-1).fps >= 30); k++) {
    windows.push(await page.evaluate(() => new Promise((resolve) => {
      const v = window.cdprView, f0 = v.frames, n0 = v.node, t0 = performance.now();
      setTimeout(() => {
        const s = (performance.now() - t0) / 1000;
        resolve({ fps: (v.frames - f0) / s, frames: v.frames - f0, s, n0, n1: v.node, res: v.resolution });
      }, 3000);
    })));
  }
  const best = windows.reduce((a, b) => (b.fps > a.fps ? b : a));
  const load = loadavg().map((x) => x.toFixed(1)).join(' ');
  console.log(`# 10,000 nodes: ${best.fps.toFixed(1)} frames/s while playing (${best.frames} frames in ` +
    `${best.s.toFixed(2)} s, node ${best.n0} → ${best.n1}, drawn at ${(100 * best.res).toFixed(0)} % resolution; ` +
    `windows ${windows.map((w) => w.fps.toFixed(1)).join(', ')}); ` +
    `page ready ${loadMs} ms after navigation; load average ${load}`);
  assert.ok(best.n1 !== best.n0, 'not playing');
  assert.ok(best.fps >= 30, `${best.fps.toFixed(1)} frames/s < 30`);
  assert.deepEqual(errors, []);
  await page.close();
});

// Per cable over a pulley at the current node, in world coordinates: the entry point A, the
// pulley centre c = A + r û, the tangent point C = c + r (cos φ û + sin φ e), the pulley plane's
// normal û × e, the circle's tangent at C (sin φ û − cos φ e), and the drawn cable and arc.
async function pulleyGeometry(page) {
  return page.evaluate(() => {
    const v = window.cdprView, K = v.meta.curve_points;
    const add = (a, b, s = 1) => a.map((x, d) => x + s * b[d]);
    return v.meta.cables.map((c, i) => {
      const p = v.pulley(i);
      if (!p) return null;
      const { swivel: u, phi, radius: r, axis: e } = p;
      const centre = add(c.anchor_m, u, r);
      return {
        a: c.anchor_m, centre, r, phi, u, e,
        C: add(add(centre, u, r * Math.cos(phi)), e, r * Math.sin(phi)),
        normal: [u[1] * e[2] - u[2] * e[1], u[2] * e[0] - u[0] * e[2], u[0] * e[1] - u[1] * e[0]],
        tangent: u.map((x, d) => Math.sin(phi) * x - Math.cos(phi) * e[d]),
        // Drawn ends; the first segment at 1× (the sag exaggeration turns it off the tangent).
        first: v.cablePoint(i, 0), second: v.curvePoint(v.node, i, 1, 1), drawn: v.cablePoint(i, 1),
        last: v.cablePoint(i, K - 1), att: v.attachmentWorld(i),
        arc: Array.from({ length: v.arcPoints }, (_, k) => v.arcPoint(i, k)),
        text: v.cableText(v.node, i),
      };
    });
  });
}
const dist = (a, b) => Math.hypot(...a.map((x, d) => x - b[d]));
const dot = (a, b) => a.reduce((s, x, d) => s + x * b[d], 0);

// The drawn cable i over its pulley: it starts at C, on the circle through A in the pulley
// plane, leaves it along the circle's tangent, and its wrapped arc runs on the circle from A to C.
function checkPulley(g, i) {
  assert.ok(g, `cable ${i}: no pulley`);
  assert.ok(Math.abs(Math.hypot(...g.u) - 1) < 1e-5 && Math.abs(dot(g.u, g.e)) < 1e-5, `cable ${i}: swivel`);
  assert.ok(dist(g.first, g.C) < 1e-5, `cable ${i}: starts at ${g.first}, not at C ${g.C}`);
  assert.ok(dist(g.first, g.a) > 1e-4 || g.phi > Math.PI - 1e-3, `cable ${i}: starts at the anchor`);
  assert.ok(Math.abs(dist(g.C, g.centre) - g.r) < 1e-6 && Math.abs(dot(g.C.map((x, d) => x - g.centre[d]), g.normal)) < 1e-6,
    `cable ${i}: C off the pulley circle`);
  assert.ok(dist(g.last, g.att) < 1e-5, `cable ${i}: ends at ${g.last}, not at its attachment ${g.att}`);
  const s = g.second.map((x, d) => x - g.first[d]), sn = Math.hypot(...s);
  const angle = Math.acos(Math.min(1, dot(s, g.tangent) / sn));
  assert.ok(angle < 0.01, `cable ${i}: leaves C at ${angle} rad from the pulley's tangent`);
  assert.ok(dist(g.arc[0], g.a) < 1e-6 && dist(g.arc.at(-1), g.C) < 1e-6, `cable ${i}: the arc runs A → C`);
  for (const p of g.arc) {
    const q = p.map((x, d) => x - g.centre[d]);
    assert.ok(Math.abs(Math.hypot(...q) - g.r) < 1e-6 && Math.abs(dot(q, g.normal)) < 1e-6, `cable ${i}: arc off the circle`);
  }
}

test('pulley page: first frame, cables start at their pulleys, tooltip has the wraps, pulley drawn', async () => {
  const { page, errors } = await open(env('VIEW_PULLEYS'));
  const geo = await pulleyGeometry(page);
  assert.equal(geo.length, 8);
  geo.forEach(checkPulley);
  // The tooltip's numbers are the IK's (`cdpr ik` of the same pose): unstrained length from the
  // entry point, wrap on the pulley, free span as the chord.
  const ik = JSON.parse(readFileSync(env('VIEW_PULLEYS_IK'), 'utf8'));
  for (const [i, g] of geo.entries()) {
    const c = ik.cables[i];
    const num = (key) => Number(new RegExp(`${key}\\s+([0-9.]+)`).exec(g.text)?.[1]);
    assert.ok(Math.abs(num('wrap on pulley') / 1000 - c.wrap_m) < 1e-6, `cable ${i}: wrap ${num('wrap on pulley')} mm vs ik ${c.wrap_m} m`);
    assert.ok(Math.abs(num('free span \\(chord\\)') - c.chord_m) < 1e-4, `cable ${i}: chord in ${g.text} vs ik ${c.chord_m}`);
    assert.ok(Math.abs(num('unstrained length') - c.length_m) < 1e-4, `cable ${i}: length vs ik ${c.length_m}`);
    assert.ok(c.wrap_m > 1e-3, `cable ${i}: the wraps are there (${c.wrap_m} m)`);
  }
  // The whole robot drawn: the platform and each cable's middle.
  const pts = await drawnPoints(page);
  const targets = [pts.platform, ...pts.cables].filter((p) => p.visible);
  assert.ok(targets.length >= 7, `only ${targets.length} of the platform and cable middles on the canvas`);
  (await pixels(await page.screenshot(), targets.map((p) => p.q))).forEach((c, k) => assert.ok(differs(c), `not drawn at ${targets[k].q}: ${c}`));
  // Zoomed onto cable 0's pulley: the disc, the wrapped arc and the span leaving it are drawn.
  const g = geo[0];
  const f = await page.evaluate(() => window.cdprView.frames);
  await page.evaluate(({ centre, r }) => window.cdprView.lookAt(centre, 10 * r), g);
  await page.waitForFunction((f) => window.cdprView.frames > f, f);
  await page.waitForFunction(() => window.cdprView.sharp, null, { timeout: 10_000 });
  // 3 r along the drawn span's first segment.
  const spanPoint = g.C.map((x, d) => x + (3 * g.r * (g.drawn[d] - x)) / dist(g.drawn, g.C));
  // The disc's face, a point of it off the cable's side: c − 0.5 r (cos θ û + sin θ e) at θ = φ/2 + π/2.
  const th = 0.5 * (g.phi + Math.PI);
  const face = g.centre.map((x, d) => x - 0.5 * g.r * (Math.cos(th) * g.u[d] + Math.sin(th) * g.e[d]));
  const probe = await page.evaluate(({ pts }) => pts.map((p) => window.cdprView.project(p)),
    { pts: [g.centre, face, g.arc[g.arc.length >> 1], spanPoint] });
  const shot = await page.screenshot();
  writeFileSync(env('VIEW_PULLEYS_SHOT'), shot);
  const rgb = await pixels(shot, [...probe, [VIEWPORT.width - 8, 8]]);
  assert.ok(!differs(rgb.pop()), 'the empty corner is not background');
  ['pulley centre', 'pulley face', 'wrapped arc', 'span at C'].forEach((what, k) => assert.ok(differs(rgb[k]), `${what} not drawn at ${probe[k]}: ${rgb[k]}`));
  // The disc is grey; the arc has the cable's colour (a tension colour, not grey).
  const grey = (c) => Math.max(...c) - Math.min(...c) < 12;
  assert.ok(grey(rgb[1]), `pulley face not grey: ${rgb[1]}`);
  assert.ok(!grey(rgb[2]), `wrapped arc grey: ${rgb[2]}`);
  const legend = await page.textContent('#legend');
  assert.ok(legend.includes('guide pulley'), legend);
  assert.deepEqual(errors, []);
  await page.close();
});

test('pulley circle: the pulleys swivel per node and the cables follow, no console error', async () => {
  const { page, errors } = await open(env('VIEW_PULLEYS_TRAJ'));
  const g0 = await pulleyGeometry(page);
  g0.forEach(checkPulley);
  const f = await page.evaluate(() => window.cdprView.frames);
  await page.evaluate(() => window.cdprView.setNode(Math.round(window.cdprView.meta.nodes / 3)));
  await page.waitForFunction((f) => window.cdprView.frames > f, f);
  const g1 = await pulleyGeometry(page);
  g1.forEach(checkPulley);
  const turned = g0.map((g, i) => Math.acos(Math.min(1, dot(g.u, g1[i].u))));
  assert.ok(Math.max(...turned) > 0.1, `the swivels hardly turned: ${turned}`);
  // Plays without error.
  await page.click('#play');
  await page.waitForFunction(() => window.cdprView.node > Math.round(window.cdprView.meta.nodes / 3) + 5, null, { timeout: 10_000 });
  await page.click('#play');
  (await pulleyGeometry(page)).forEach(checkPulley);
  assert.deepEqual(errors, []);
  await page.close();
});

test('report.html: the embedded large16 circle view draws, no console error', async () => {
  const { page, errors } = await watchedPage();
  await page.goto(`file://${env('VIEW_REPORT')}`);
  const iframe = page.locator('iframe[srcdoc]');
  assert.equal(await iframe.count(), 1, 'one embedded view');
  await iframe.scrollIntoViewIfNeeded();
  const view = await (await iframe.elementHandle()).contentFrame();
  await view.waitForFunction(() => window.cdprView && window.cdprView.ready, null, { timeout: 60_000 });
  const meta = await view.evaluate(() => ({ robot: window.cdprView.meta.robot, nodes: window.cdprView.meta.nodes }));
  assert.deepEqual(meta, { robot: 'large16', nodes: 126 });
  // Platform and cable middles drawn inside the iframe (its own coordinates; 1 px border).
  const pts = await view.evaluate(() => {
    const v = window.cdprView, K = v.meta.curve_points;
    const onCanvas = ([x, y]) => document.elementFromPoint(x, y)?.tagName === 'CANVAS';
    return [v.project(v.platformCentre()), ...v.meta.cables.map((_, i) => v.project(v.cablePoint(i, (K - 1) >> 1)))]
      .filter(onCanvas);
  });
  assert.ok(pts.length >= 9, `only ${pts.length} of the platform and 16 cable middles on the canvas`);
  await view.waitForFunction(() => window.cdprView.sharp, null, { timeout: 10_000 });
  const shot = await iframe.screenshot();
  (await pixels(shot, pts.map(([x, y]) => [x + 1, y + 1]))).forEach((c, k) =>
    assert.ok(differs(c), `${k === 0 ? 'platform' : 'a cable'} not drawn at ${pts[k]}: ${c}`));
  // Its time slider steps the platform along the circle.
  const c0 = await view.evaluate(() => window.cdprView.platformCentre());
  await view.focus('#time');
  for (let k = 0; k < 20; k++) await page.keyboard.press('ArrowRight');
  assert.equal(await view.evaluate(() => window.cdprView.node), 20);
  const c1 = await view.evaluate(() => window.cdprView.platformCentre());
  assert.ok(Math.hypot(...c1.map((x, d) => x - c0[d])) > 1e-2, 'platform did not move');
  assert.deepEqual(errors, []);
  await page.close();
});
