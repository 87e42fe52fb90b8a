// Drives the browser build in Debian's Chromium, headless, WebGL 2 on SwiftShader (--disable-gpu),
// through playwright-core, as a user would: load the page, drag a slider, click a pixel, switch
// the renderer, open the page in Korean, drop a scene file on it. Writes what it saw into OUTDIR
// for tests/web/web_test.cpp to check against the CPU renderer and `shadelab probe --json`:
//   console.json            every console message and page error
//   default.png, scene.json the view at first, and the scene it shows (the view's size)
//   slider.png, slider.json the view after the shininess slider was dragged, and its scene
//   probe.json, click.json  the probe panel's data for the pixel clicked, which pixel, and
//   probe-scene.json        the scene then
//   cpu.png, cpu.json       the view with the cpu backend (key 2)
//   pathtrace.png, pathtrace.json, pathtrace-state.json
//                           the view path-traced (key 4) at 2 samples per pixel, its scene, and
//                           the viewer's state then (its samples)
//   ko.png, dropped.json    the page in Korean; the scene after a file was dropped on it
//   en.png, view.json       the whole page at first, and where the view is on it
//   page-en.json, page-ko.json, page-ko-l.json
//                           the page's own words (title, header, html lang): at first, in
//                           Korean (?lang=ko), and in Korean after the L key switched to English
//   timing.json             the load time; frames/s while the camera is dragged and the pane's
//                           drawing time after, gl and cpu; the path tracer's 2 passes; the .wasm's size
// Usage: node drive.js URL OUTDIR DROP_FILE
const { chromium } = require('playwright-core');
const fs = require('fs'), os = require('os'), path = require('path');

const [url, out, dropFile] = process.argv.slice(2);
const write = (name, data) => fs.writeFileSync(path.join(out, name), typeof data === 'string' ? data : JSON.stringify(data, null, 2));
const sleep = ms => new Promise(r => setTimeout(r, ms));

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'shadelab-chromium-'));
  const messages = [];
  const ctx = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true,
    viewport: { width: 1500, height: 700 }, deviceScaleFactor: 1, locale: 'en-US',  // the page's language without ?lang=
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--force-color-profile=srgb'] });
  try {
    const page = ctx.pages()[0] || await ctx.newPage();
    page.on('console', m => messages.push({ type: m.type(), text: m.text() }));
    page.on('pageerror', e => messages.push({ type: 'pageerror', text: e.message }));

    const state = () => page.evaluate(() => window.shadelab.state());
    // Waits until the viewer has drawn at least `n` frames in all and then none for 0.4 s: it
    // draws only while something changes, and stops when the frame it shows is final.
    const settle = async (n = 1) => {
      await page.waitForFunction(f => window.shadelab && window.Module && window.Module._shadelab_state &&
                                      window.shadelab.state().frames >= f, n, { timeout: 60000 });
      const until = Date.now() + 30000;
      for (let last = -1, same = 0; same < 4;) {
        if (Date.now() > until) throw new Error('the viewer kept drawing for 30 s: ' + JSON.stringify(await state()));
        await sleep(100);
        const f = (await state()).frames;
        same = f === last ? same + 1 : 0;
        last = f;
      }
      return state();
    };
    // A key or a click held for two of the viewer's frames: its panels poll the input once a
    // frame, and a press and release between two frames (a loaded machine) would be missed.
    const frames = async () => (await state()).frames;
    const held = async (down, up) => {
      const f = await frames();
      await down();
      await page.waitForFunction(n => window.shadelab.state().frames >= n, f + 2, { timeout: 30000 });
      await up();
    };
    const press = key => held(() => page.keyboard.down(key), () => page.keyboard.up(key));
    const click = async (x, y) => {
      await page.mouse.move(x, y);
      await held(() => page.mouse.down(), () => page.mouse.up());
    };
    const canvasBox = async () => page.locator('#canvas').boundingBox();
    const shotView = async (name) => {
      const b = await canvasBox(), v = (await state()).view;
      await page.screenshot({ path: path.join(out, name), clip: { x: b.x + v.x, y: b.y + v.y, width: v.w, height: v.h } });
    };

    const pageText = () => page.evaluate(() => ({ title: document.title, lang: document.documentElement.lang,
                                                  header: document.querySelector('header').innerText }));
    const t0 = Date.now();
    await page.goto(url);
    await page.waitForFunction(() => (window.__logs || []).some(l => l.startsWith('shadelab: ready')), null, { timeout: 60000 });
    const loadMs = Date.now() - t0;
    let s = await settle(2);
    await shotView('default.png');
    await page.screenshot({ path: path.join(out, 'en.png') });
    write('page-en.json', await pageText());
    const box0 = await canvasBox();
    write('view.json', { x: box0.x + s.view.x, y: box0.y + s.view.y, w: s.view.w, h: s.view.h });
    write('scene.json', await page.evaluate(() => window.shadelab.scene()));

    // The shininess slider (scrolled into view on the panel with the wheel), dragged to the left.
    const b = await canvasBox();
    for (let k = 0; k < 20 && s.items.shininess && s.items.shininess.y + s.items.shininess.h > s.view.h - 20; ++k) {
      await page.mouse.move(b.x + 200, b.y + 300);
      await page.mouse.wheel(0, 300);  // down, as a mouse wheel turned towards the user
      s = await settle();
    }
    const r = s.items.shininess;
    if (!r || r.y + r.h > s.view.h) throw new Error('the shininess slider is not on the panel: ' + JSON.stringify(r));
    const y = b.y + r.y + r.h / 2;
    await page.mouse.move(b.x + r.x + r.w * 0.7, y);
    await page.mouse.down();
    for (let k = 1; k <= 8; ++k) await page.mouse.move(b.x + r.x + r.w * (0.7 - 0.06 * k), y);
    await page.mouse.up();
    s = await settle();
    await shotView('slider.png');
    write('slider.json', await page.evaluate(() => window.shadelab.scene()));

    // Frames while the camera is dragged (orbit) for two seconds, and the pane's drawing time.
    const dragFps = async () => {
      const v = (await state()).view, f0 = (await state()).frames, t = Date.now();
      await page.mouse.move(b.x + v.x + v.w * 0.3, b.y + v.y + v.h * 0.8);
      await page.mouse.down();
      for (let k = 0; Date.now() - t < 2000; ++k) {
        await page.mouse.move(b.x + v.x + v.w * (0.3 + 0.4 * (k % 50) / 50), b.y + v.y + v.h * 0.8);
        await sleep(10);
      }
      const fps = ((await state()).frames - f0) * 1000 / (Date.now() - t);
      await page.mouse.up();
      const settled = await settle();
      return { fps, ms: settled.pane_ms };
    };
    // (After each, R puts the camera back where it was.)
    const glDrag = await dragFps();
    await press('r');
    s = await settle();

    // The cpu backend (key 2): the same scene, drawn by the reference renderer in WebAssembly.
    await press('2');
    s = await settle();
    await shotView('cpu.png');
    write('cpu.json', await page.evaluate(() => window.shadelab.scene()));
    const cpuDrag = await dragFps();
    await press('r');

    // The path tracer (key 4), in the page: traced on the UI thread in steps through the page's
    // BVH, 2 samples a pixel; the view settles when the second pass is shown.
    await page.evaluate(() => window.Module._shadelab_samples(2));
    await press('4');
    const traceStart = Date.now();
    s = await settle();
    const traceSeconds = (Date.now() - traceStart) / 1000;
    write('pathtrace-state.json', s);
    await shotView('pathtrace.png');
    write('pathtrace.json', await page.evaluate(() => window.shadelab.scene()));

    // A click on the middle of the view: the probe.
    const px = Math.floor(s.view.w / 2), py = Math.floor(s.view.h / 2);
    await press('1');  // back to gl
    s = await settle();
    await click(b.x + s.view.x + px + 0.5, b.y + s.view.y + py + 0.5);
    s = await settle();
    await page.waitForFunction(() => window.shadelab.probe() !== null, null, { timeout: 10000 });
    write('probe.json', await page.evaluate(() => window.shadelab.probe()));
    write('click.json', { x: px, y: py });
    write('probe-scene.json', await page.evaluate(() => window.shadelab.scene()));

    // A scene file dropped on the canvas.
    const text = fs.readFileSync(dropFile, 'utf8');
    await page.evaluate(([name, content]) => {
      const dt = new DataTransfer();
      dt.items.add(new File([content], name, { type: 'application/json' }));
      const canvas = document.getElementById('canvas');
      for (const type of ['dragenter', 'dragover', 'drop'])
        canvas.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, [path.basename(dropFile), text]);
    // The scene was changed (the slider): the viewer asks first; discard the change.
    await page.waitForFunction(() => window.shadelab.state().items.discard !== null, null, { timeout: 10000 });
    // (It draws while it waits for the answer: a few frames, and its window has found its place.)
    const f1 = await frames();
    await page.waitForFunction(n => window.shadelab.state().frames >= n, f1 + 4, { timeout: 30000 });
    const d = (await state()).items.discard;
    await click(b.x + d.x + d.w / 2, b.y + d.y + d.h / 2);
    s = await settle();
    write('dropped.json', await page.evaluate(() => window.shadelab.scene()));

    // A figure number no gallery figure has: the page opens with its default scene, and its
    // status line says why.
    await page.goto(url + (url.includes('?') ? '&' : '?') + 'figure=99-99');
    await page.waitForFunction(() => (window.__logs || []).some(l => l.startsWith('shadelab: ready')), null, { timeout: 60000 });
    await settle(2);
    write('bad-figure.json', await state());

    // In Korean.
    await page.goto(url + (url.includes('?') ? '&' : '?') + 'lang=ko');
    await page.waitForFunction(() => (window.__logs || []).some(l => l.startsWith('shadelab: ready')), null, { timeout: 60000 });
    await settle(2);
    await page.screenshot({ path: path.join(out, 'ko.png') });
    write('page-ko.json', await pageText());
    await press('l');  // the viewer's language, and the page's words with it
    await settle();
    write('page-ko-l.json', await pageText());

    const wasm = await page.evaluate(async () => (await (await fetch('shadelab.wasm')).arrayBuffer()).byteLength);
    write('timing.json', { load_ms: loadMs, gl_ms: glDrag.ms, cpu_ms: cpuDrag.ms, drag_fps: glDrag.fps, cpu_drag_fps: cpuDrag.fps,
                           pathtrace_seconds: traceSeconds, wasm_bytes: wasm });
  } catch (e) {
    messages.push({ type: 'driver', text: String(e && e.stack || e) });
    process.exitCode = 1;
  } finally {
    write('console.json', messages);
    await ctx.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
})();
