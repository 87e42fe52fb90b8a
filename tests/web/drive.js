// Drives the browser build in Debian's Chromium, headless, WebGL 2 on SwiftShader (--disable-gpu),
// through playwright-core, as a user would: load the page, drag a slider, click a pixel, switch
// the renderer, open the page in Korean, drop a scene file on it. Writes what it saw into OUTDIR
// for tests/web/web_test.cpp to check against the CPU renderer and `shadelab probe --json`:
//   console.json            every console message and page error
//   default.png, scene.json the view at first, and the scene it shows (the view's size); code.c its GL code (GLSL)
//   slider.png, slider.json the view after the shininess slider was dragged, and its scene
//   probe.json, click.json  the probe panel's data for the pixel clicked, which pixel, and
//   probe-scene.json        the scene then
//   cpu.png, cpu.json       the view with the cpu backend (key 2)
//   pathtrace.png, pathtrace.json, pathtrace-state.json
//                           the view path-traced (key 4) at 2 samples per pixel, its scene, and
//                           the viewer's state then (its samples)
//   ko.png, dropped.json    the page in Korean; the scene after a file was dropped on it
//   hostile.json            three hostile files dropped then (200 MB, nested 100,000 deep, a malformed
//                           glTF): the status line after each, whether the scene stayed, whether it drew
//   en.png, view.json       the whole page at first, and where the view is on it
//   page-en.json, page-ko.json, page-ko-l.json
//                           the page's own words (title, header, html lang): at first, in
//                           Korean (?lang=ko), and in Korean after the L key switched to English
//   timing.json             the load time; frames/s while the camera is dragged and the pane's
//                           drawing time after, gl and cpu; the path tracer's 2 passes; the .wasm's size
//   tourN.png, tourN.json, tourN-view.json, tourN-scene.json, tourN-done.json, tourN-page.png
//                           ?tour=chapter10 in Korean, three steps (one a section): the view, the
//                           tour's state, the scene, after Show me; tour-resumed.json: reopened
//   touch.json              the camera before and after a finger's drag and a pinch; the probe after a tap
//   sizes.json, phone.png, tablet.png, projector.png, phone-panel.png
//                           the canvas, view and scroll sizes at three window sizes
// Usage: node drive.js URL OUTDIR DROP_FILE TOUR_STEPS (e.g. 4,13,24)
const { chromium } = require('playwright-core');
const fs = require('fs'), os = require('os'), path = require('path');

const [url, out, dropFile, tourArg] = process.argv.slice(2);
const tourSteps = (tourArg || '').split(',').filter(x => x).map(Number);  // the tour's steps to drive, 1 the first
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
    const shotView = async (name) => {  // the view's rectangle it took, returned
      const b = await canvasBox(), v = (await state()).view;
      await page.screenshot({ path: path.join(out, name), clip: { x: b.x + v.x, y: b.y + v.y, width: v.w, height: v.h } });
      return v;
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
    write('code.c', await page.evaluate(() => window.shadelab.glCode(true)));  // the GL code window's program of that view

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

    // Hostile files dropped on the page (made in the page: a 200 MB model, a scene nested 100,000
    // deep, a glTF whose value has the wrong type): each refused with its message in the status
    // line, the scene shown (the one dropped above) unchanged, the page still drawing.
    const shown = await page.evaluate(() => window.shadelab.scene());
    const hostile = [];
    for (const [name, expect] of [['huge.obj', 'more than the 100 MB'], ['deep.json', 'nested deeper than'],
                                  ['bad.gltf', 'materials/0/normalTexture/scale: expected a number']]) {
      await page.evaluate((name) => {
        const content = name === 'huge.obj' ? new Uint8Array(200 * 1024 * 1024)
                      : name === 'deep.json' ? '['.repeat(100000) + ']'.repeat(100000)
                      : '{"asset": {"version": "2.0"}, "materials": [{"normalTexture": {"index": 0, "scale": "not a number"}}]}';
        const dt = new DataTransfer();
        dt.items.add(new File([content], name));
        const canvas = document.getElementById('canvas');
        for (const type of ['dragenter', 'dragover', 'drop'])
          canvas.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
      }, name);
      let said = '';
      try {
        await page.waitForFunction(e => window.shadelab.state().status.includes(e), expect, { timeout: 30000 });
      } catch (e) { said = 'timed out: ' + e.message; }
      const f0 = await frames();
      await page.mouse.move(b.x + 200, b.y + 200);  // the page still answers: an input draws frames
      await page.mouse.move(b.x + 220, b.y + 210);
      await sleep(300);
      hostile.push({ name, expect, status: (await state()).status, said,
                     sameScene: (await page.evaluate(() => window.shadelab.scene())) === shown, drew: (await frames()) > f0 });
    }
    write('hostile.json', hostile);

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

    // The tour (?tour=chapter10), in Korean, through one step of each section: each step as it
    // opens (tourN.png, tourN.json: its state, tourN-scene.json), then its Show me clicked
    // (tourN-done.json); the second step is reached with the Next button from the one before.
    const go = async (query) => {
      await page.goto(url + (url.includes('?') ? '&' : '?') + query);
      await page.waitForFunction(() => (window.__logs || []).some(l => l.startsWith('shadelab: ready')), null, { timeout: 60000 });
      return settle(2);
    };
    const clickItem = async (name) => {
      const it = (await state()).items[name];
      if (!it) throw new Error('no ' + name + ' on the panel: ' + JSON.stringify((await state()).items));
      const c = await canvasBox();
      await click(c.x + it.x + it.w / 2, c.y + it.y + it.h / 2);
      return settle();
    };
    for (let k = 0; k < tourSteps.length; ++k) {
      const n = tourSteps[k];
      if (k === 1) {
        await go('lang=ko&tour=chapter10&step=' + (n - 1));
        await clickItem('tour.next');
      } else {
        await go('lang=ko&tour=chapter10&step=' + n);
      }
      write('tour' + (k + 1) + '.json', await page.evaluate(() => window.shadelab.tour()));
      write('tour' + (k + 1) + '-scene.json', await page.evaluate(() => window.shadelab.scene()));
      write('tour' + (k + 1) + '-view.json', await shotView('tour' + (k + 1) + '.png'));
      await page.screenshot({ path: path.join(out, 'tour' + (k + 1) + '-page.png') });
      await clickItem('tour.show-task');
      write('tour' + (k + 1) + '-done.json', await page.evaluate(() => window.shadelab.tour()));
    }
    // The tour resumes where it was left: the page opened again without ?step= (local storage).
    await go('lang=ko&tour=chapter10');
    write('tour-resumed.json', await page.evaluate(() => window.shadelab.tour()));

    // Touch (through the DevTools protocol, as a phone's finger): one finger dragged orbits, two
    // spread apart zoom, a tap probes.
    await go('tour=none-such&lang=en');  // (an unknown tour: the page opens with its default scene and says why)
    write('bad-tour.json', await state());
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 5 });
    const touch = async (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
    const cb = await canvasBox();
    let v = (await state()).view;
    const at = (fx, fy) => [cb.x + v.x + v.w * fx, cb.y + v.y + v.h * fy];
    const camera = async () => JSON.parse(await page.evaluate(() => window.shadelab.scene())).camera;
    const touches = { before: await camera() };
    await touch('touchStart', [at(0.3, 0.5)]);
    for (let k = 1; k <= 10; ++k) { await touch('touchMove', [at(0.3 + 0.03 * k, 0.5)]); await sleep(30); }
    await touch('touchEnd', []);
    await settle();
    touches.orbited = await camera();
    await touch('touchStart', [at(0.45, 0.5), at(0.55, 0.5)]);
    for (let k = 1; k <= 10; ++k) { await touch('touchMove', [at(0.45 - 0.02 * k, 0.5), at(0.55 + 0.02 * k, 0.5)]); await sleep(30); }
    await touch('touchEnd', []);
    await settle();
    touches.zoomed = await camera();
    touches.probeBefore = await page.evaluate(() => window.shadelab.probe());
    await touch('touchStart', [at(0.5, 0.5)]);
    await sleep(50);
    await touch('touchEnd', []);
    await sleep(300);
    await settle();
    touches.probe = await page.evaluate(() => window.shadelab.probe());
    write('touch.json', touches);

    // The window's size: a phone, a tablet, a projector. The canvas fills the window below the
    // header, with no scroll bar; on the phone the panel folds away to a button over the view.
    const sizes = {};
    for (const [name, w, h] of [['phone', 390, 844], ['tablet', 1024, 768], ['projector', 1920, 1080]]) {
      await page.setViewportSize({ width: w, height: h });
      await sleep(300);
      const st = await settle();
      const c = await canvasBox();
      sizes[name] = { window: [w, h], canvas: [c.width, c.height], top: c.y, view: st.view, panel: st.items.panel,
                      scroll: await page.evaluate(() => [document.documentElement.scrollWidth, document.documentElement.scrollHeight]) };
      await page.screenshot({ path: path.join(out, name + '.png') });
      if (name === 'phone') {  // the folded panel opens over the view
        await clickItem('panel');
        sizes.phoneOpened = (await state()).items;
        await page.screenshot({ path: path.join(out, 'phone-panel.png') });
      }
    }
    write('sizes.json', sizes);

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
