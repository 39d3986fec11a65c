// The lab in a real browser (Debian's chromium via playwright-core): the page and wasm served
// are those built into illum, every mode, the controls, the per-pixel readout, split view,
// orbit, presets, dropped files good and bad, exports, and the canvas against `illum render` of
// the exported scene (same code: within 1/255).
//
//   ILLUM=target/debug/illum ILLUM_LAB_WASM=target/lab-wasm/wasm32-unknown-unknown/release/illum_lab.wasm \
//     node lab.test.mjs
//
// (scripts/test-lab.sh sets both: ILLUM_LAB_WASM is the wasm the binary's build script built and
// embedded. With ILLUM_LAB_ROOT=DIR the suite serves that folder instead, `illum lab --root DIR`,
// and checks the page against the folder's files.)
//
// Exits 1 on any failure; nothing is skipped.

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import net from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { decodePng, env, labRoot, launch, openLab, startServer } from './harness.mjs';

const illum = env('ILLUM');
const root = labRoot();
const work = mkdtempSync(join(tmpdir(), 'illum-lab-test-'));
const { url, server, serving } = await startServer(illum, root);
// The presets' files as the server serves them, for `illum render` of scenes exported beside
// them (their meshes are named relative to the scene file).
const site = join(work, 'site');
for (const path of ['scenes/13_bunny.toml', 'assets/bunny/bunny.obj', 'scenes/15_cornell_box.toml', 'scenes/15_cornell_box.obj',
  'scenes/15_cornell_box.mtl', 'scenes/16_whitted.toml', 'scenes/16_checker.obj', 'scenes/16_checker.mtl']) {
  const r = await fetch(`${url}${path}`);
  if (!r.ok) throw new Error(`the lab's server does not serve ${path}: HTTP ${r.status}`);
  mkdirSync(dirname(join(site, path)), { recursive: true });
  writeFileSync(join(site, path), Buffer.from(await r.arrayBuffer()));
}
const browser = await launch();
const errors = [];
const page = await openLab(browser, url, errors);
const results = [];

async function test(name, f) {
  const t0 = Date.now();
  try {
    await f();
    results.push({ name, ok: true });
    console.log(`ok   ${name} (${Date.now() - t0} ms)`);
  } catch (err) {
    results.push({ name, ok: false });
    console.log(`FAIL ${name}\n     ${String(err.stack || err).split('\n').join('\n     ')}`);
  }
}

const frame = () => page.evaluate(() => window.illumLab.nextFrame());
// The canvas as RGBA bytes, through a PNG (lossless, and far faster to carry than an array).
const canvasPixels = async () => {
  const url = await page.evaluate(() => document.getElementById('canvas').toDataURL('image/png'));
  return decodePng(Buffer.from(url.slice(url.indexOf(',') + 1), 'base64')).rgba;
};
const errorText = () => page.evaluate(() => (document.getElementById('error').hidden ? '' : document.getElementById('error').textContent));

// Renders the page's exported scene with the CLI (written into `dir`, the mirror of the served files, when it
// names files relative to its own folder) and returns the largest channel difference.
async function compareWithCli(label, dir = work, args = [], stats = null) {
  if (stats === null) await frame();
  const text = await page.evaluate(() => window.illumLab.lab.export_scene());
  const toml = join(dir, `export-${label}.toml`);
  const png = join(work, `cli-${label}.png`);
  writeFileSync(toml, text);
  try {
    execFileSync(illum, ['render', toml, '-o', png, '-q', ...args], { stdio: ['ignore', 'ignore', 'pipe'] });
  } finally {
    if (dir !== work) rmSync(toml);
  }
  const cli = decodePng(readFileSync(png));
  const lab = await canvasPixels();
  assert.equal(cli.rgba.length, lab.length, `${label}: sizes differ`);
  let worst = 0;
  let differing = 0;
  for (let i = 0; i < lab.length; i++) {
    const d = Math.abs(lab[i] - cli.rgba[i]);
    if (d > 0) differing++;
    worst = Math.max(worst, d);
  }
  let over1 = 0;
  for (let i = 0; i < lab.length; i++) if (Math.abs(lab[i] - cli.rgba[i]) > 1) over1++;
  if (stats !== null) {
    // Monte Carlo: a last-bit difference (wasm's libm against glibc's) can send one path
    // elsewhere, so single pixels may differ; the share of channels off by more than 1/255
    // is bounded instead (STYLE.md: noisy images are not compared pixel by pixel).
    const share = over1 / lab.length;
    console.log(`     ${label}: ${(100 * share).toFixed(3)} % of channels differ from illum render by more than 1/255 (worst ${worst}/255)`);
    assert.ok(share <= stats, `${label}: ${(100 * share).toFixed(3)} % of channels differ by more than 1/255`);
    return lab;
  }
  assert.ok(worst <= 1, `${label}: canvas and illum render differ by up to ${worst}/255 (${differing} channels differ)`);
  console.log(`     ${label}: canvas = illum render within ${worst}/255 (${differing} channels differ)`);
  return lab;
}

async function clickMode(mode) {
  await page.click(`#modes button[data-mode="${mode}"]`);
  await frame();
}

await test('the page and the wasm served are the ones built into illum', async () => {
  const served = async (path) => Buffer.from(await (await fetch(`${url}${path}`)).arrayBuffer());
  const wasm = await served('illum_lab.wasm');
  if (root) {
    assert.equal(serving, root);
    for (const f of ['illum_lab.wasm', 'index.html', 'lab.js', 'illum_lab.js', 'worker.js', 'lab.css']) {
      assert.ok(readFileSync(join(root, f)).equals(await served(f)), `${f} differs from ${join(root, f)}`);
    }
  } else {
    assert.equal(serving, 'the lab built into illum');
    const built = env('ILLUM_LAB_WASM');
    assert.ok(readFileSync(built).equals(wasm), `the served wasm (${wasm.length} bytes) is not ${built}`);
    for (const f of ['index.html', 'lab.js', 'illum_lab.js', 'worker.js', 'lab.css']) {
      const source = new URL(`../web/${f}`, import.meta.url);
      assert.ok(readFileSync(source).equals(await served(f)), `the served ${f} is not crates/lab/web/${f}`);
    }
  }
  // The hand-written ABI: one import (the clock), none of wasm-bindgen's.
  const imports = WebAssembly.Module.imports(new WebAssembly.Module(wasm));
  assert.deepEqual(imports, [{ module: 'illum', name: 'now_ms', kind: 'function' }]);
});

await test('the page starts with the lecture sphere and no errors', async () => {
  const status = await page.textContent('#status');
  assert.match(status, /01_lecture_sphere\.toml · 1,024 triangles · 512×512/);
  assert.equal(await page.inputValue('#model'), 'opengl', 'the scene file says model = "opengl"');
  assert.equal(await errorText(), '');
});

const byMode = {};
await test('every shading mode renders the CLI\'s pixels', async () => {
  for (const mode of ['wireframe', 'ambient', 'flat', 'gouraud', 'phong', 'mixed', 'scene']) {
    await clickMode(mode);
    assert.equal(await page.getAttribute(`#modes button[data-mode="${mode}"]`, 'class'), 'active');
    byMode[mode] = await compareWithCli(mode);
  }
  for (const [a, b] of [['wireframe', 'flat'], ['flat', 'gouraud'], ['gouraud', 'phong'], ['ambient', 'gouraud']]) {
    assert.notDeepEqual(byMode[a], byMode[b], `${a} and ${b} look the same`);
  }
  assert.deepEqual(byMode.scene, byMode.gouraud, 'the lecture sphere file says gouraud');
});

await test('keyboard shortcuts switch modes', async () => {
  await page.focus('#canvas');
  await page.keyboard.press('3');
  await frame();
  assert.deepEqual(await canvasPixels(), byMode.flat);
  await page.keyboard.press('5');
  await frame();
  assert.deepEqual(await canvasPixels(), byMode.phong);
});

await test('moving the material and light controls changes the image, still equal to the CLI', async () => {
  await clickMode('phong');
  const before = await canvasPixels();
  await page.$eval('#shininess', (el) => { el.value = '8'; el.dispatchEvent(new Event('input')); });
  await frame();
  assert.equal(await page.textContent('#shininess-out'), '8');
  const afterShininess = await compareWithCli('shininess-8');
  assert.notDeepEqual(afterShininess, before);
  await page.fill('#material [data-mat="7"]', '0.9'); // k_s green
  await page.dispatchEvent('#material [data-mat="7"]', 'change');
  await page.fill('#lights [data-light="7"]', '0.5'); // L_d red of light 1
  await page.dispatchEvent('#lights [data-light="7"]', 'change');
  await page.selectOption('#model', 'blinn');
  const edited = await compareWithCli('edited');
  assert.notDeepEqual(edited, afterShininess);
});

await test('lights can be added (up to 8), retyped and removed', async () => {
  await page.click('#light-add');
  assert.equal(await page.evaluate(() => window.illumLab.lab.n_lights()), 2);
  await page.selectOption('#light-kind', '1'); // a spot light
  await page.fill('#lights [data-light="19"]', '30');
  await page.dispatchEvent('#lights [data-light="19"]', 'change');
  assert.equal(await errorText(), '');
  await compareWithCli('with-spot');
  await page.fill('#lights [data-light="19"]', '120');
  await page.dispatchEvent('#lights [data-light="19"]', 'change');
  assert.match(await errorText(), /cutoff must be in \[0°, 90°\]/);
  for (let i = 2; i < 8; i++) await page.click('#light-add');
  await page.click('#light-add');
  assert.match(await errorText(), /at most 8 lights/);
  for (let i = 0; i < 7; i++) await page.click('#light-remove');
  assert.equal(await page.evaluate(() => window.illumLab.lab.n_lights()), 1);
});

await test('shift-dragging in the view turns the selected distant light', async () => {
  await page.selectOption('#light-idx', '0');
  const before = await page.inputValue('#lights [data-light="1"]');
  const image = await canvasPixels();
  const box = await page.locator('#canvas').boundingBox();
  await page.keyboard.down('Shift');
  await page.mouse.move(box.x + 100, box.y + 100);
  await page.mouse.down();
  await page.mouse.move(box.x + 160, box.y + 120, { steps: 4 });
  await page.mouse.up();
  await page.keyboard.up('Shift');
  assert.notEqual(await page.inputValue('#lights [data-light="1"]'), before);
  assert.notDeepEqual(await compareWithCli('light-dragged'), image);
});

await test('the readout under the cursor is the equation at that pixel, term by term', async () => {
  await clickMode('phong');
  const box = await page.locator('#canvas').boundingBox();
  await page.mouse.move(box.x + 300.5, box.y + 200.5);
  await frame();
  const text = await page.textContent('#readout');
  for (const term of ['emission', 'global ambient k_a·L_a', 'ambient  k_a·L_a,1', 'diffuse  k_d·L_d,1', 'specular k_s·L_s,1', 'attenuation', 'spot', 'l·n', 'total']) {
    assert.ok(text.includes(term), `readout lacks "${term}":\n${text}`);
  }
  assert.match(text, /pixel \(300, 200\): sphere, material plastic, front face, phong shading/);
  const total = await page.getAttribute('#readout', 'data-total');
  const shown = await page.getAttribute('#readout', 'data-displayed');
  assert.equal(total, shown, 'Phong: the evaluated total is the pixel exactly');
  const px = await canvasPixels();
  const o = (200 * 512 + 300) * 4;
  assert.equal(shown, `${px[o]},${px[o + 1]},${px[o + 2]}`, 'the readout names the canvas value');
  await clickMode('gouraud');
  await page.mouse.move(box.x + 250.5, box.y + 260.5);
  await frame();
  assert.match(await page.textContent('#readout'), /three vertices, interpolated[\s\S]*barycentric weights/);
  await page.mouse.move(box.x + 3, box.y + 3);
  await frame();
  assert.match(await page.textContent('#readout'), /background/);
});

await test('split view shows two modes side by side with a draggable divider', async () => {
  await clickMode('gouraud');
  const gouraud = await canvasPixels();
  await clickMode('phong');
  const phong = await canvasPixels();
  await clickMode('gouraud');
  await page.check('#split');
  await page.selectOption('#split-mode', 'phong');
  await frame();
  const box = await page.locator('#divider').boundingBox();
  const canvasBox = await page.locator('#canvas').boundingBox();
  await page.mouse.move(box.x + 1, box.y + 100);
  await page.mouse.down();
  await page.mouse.move(canvasBox.x + 300, box.y + 100, { steps: 4 });
  await page.mouse.up();
  await frame();
  const split = await canvasPixels();
  let fromLeft = 0;
  let fromRight = 0;
  for (let i = 0; i < split.length; i += 4) {
    const x = (i / 4) % 512;
    const want = x < 300 ? gouraud : phong;
    for (let k = 0; k < 4; k++) assert.equal(split[i + k], want[i + k], `pixel ${(i / 4) % 512},${Math.floor(i / 2048)}`);
    if (x < 300) fromLeft++; else fromRight++;
  }
  assert.ok(fromLeft > 0 && fromRight > 0);
  await page.uncheck('#split');
  await frame();
});

await test('orbiting with the mouse turns the camera; the export still matches', async () => {
  await clickMode('phong');
  await page.selectOption('#scene', 'teapot');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('12_teapot'));
  await frame();
  const before = await canvasPixels();
  const box = await page.locator('#canvas').boundingBox();
  await page.mouse.move(box.x + 200, box.y + 200);
  await page.mouse.down();
  await page.mouse.move(box.x + 260, box.y + 230, { steps: 5 });
  await page.mouse.up();
  await page.mouse.wheel(0, 200);
  const after = await compareWithCli('teapot-orbit');
  assert.notDeepEqual(after, before);
  await page.click('#reset-view');
  await frame();
  assert.deepEqual(await canvasPixels(), before);
});

await test('the bunny, the Cornell box, Whitted\'s spheres and the sphere levels load and match the CLI', async () => {
  await page.selectOption('#scene', 'bunny');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('13_bunny'));
  await compareWithCli('bunny', join(site, 'scenes'));
  await page.selectOption('#scene', 'cornell');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('15_cornell_box'));
  const cornell = await compareWithCli('cornell', join(site, 'scenes'));
  // An MTL material edited on the page is exported under a new name and mapped onto the mesh.
  const red = await page.$eval('#material-idx', (el) => [...el.options].find((o) => o.text === 'red').value);
  await page.selectOption('#material-idx', red);
  await page.fill('#material [data-mat="3"]', '0.1'); // k_d red
  await page.dispatchEvent('#material [data-mat="3"]', 'change');
  await page.fill('#material [data-mat="5"]', '0.8'); // k_d blue
  await page.dispatchEvent('#material [data-mat="5"]', 'change');
  assert.match(await page.textContent('#mtl-note'), /red → red_lab/);
  const text = await page.evaluate(() => window.illumLab.lab.export_scene());
  assert.match(text, /\[material\."red_lab"\]/);
  assert.notDeepEqual(await compareWithCli('cornell-red-edited', join(site, 'scenes')), cornell);
  // Whitted's scene: its checkerboard is an OBJ beside it; the rasterizer shows the spheres' meshes.
  await page.selectOption('#scene', 'whitted');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('16_whitted'));
  await compareWithCli('whitted', join(site, 'scenes'));
  await page.selectOption('#scene', 'sphere');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('01_lecture_sphere'));
  await page.$eval('#level', (el) => { el.value = '6'; el.dispatchEvent(new Event('change')); });
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('16,384 triangles'));
  await compareWithCli('sphere-level-6');
  const err = await page.evaluate(() => { try { window.illumLab.lab.set_level(12); return ''; } catch (e) { return e.message; } });
  assert.equal(err, "sphere level 12 is over the lab's limit of 9 (4·4^9 triangles)");
});

async function drop(files) {
  await page.evaluate(async (list) => {
    const dt = new DataTransfer();
    for (const f of list) {
      const bytes = f.size ? new Uint8Array(f.size) : new TextEncoder().encode(f.text);
      dt.items.add(new File([bytes], f.name));
    }
    document.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, files);
  await page.waitForTimeout(300);
  await frame();
}

await test('dropped OBJ + MTL files load; a bad file shows the CLI\'s error and changes nothing', async () => {
  const obj = 'mtllib tri.mtl\nusemtl green\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n';
  const mtl = 'newmtl green\nKd 0 1 0\n';
  await drop([{ name: 'tri.obj', text: obj }, { name: 'tri.mtl', text: mtl }]);
  writeFileSync(join(work, 'tri.obj'), obj); // beside the export, for the CLI
  writeFileSync(join(work, 'tri.mtl'), mtl);
  assert.equal(await errorText(), '');
  assert.match(await page.textContent('#status'), /tri\.obj · 1 triangles/);
  await compareWithCli('dropped-tri');
  const before = await canvasPixels();
  const exported = await page.evaluate(() => window.illumLab.lab.export_scene());
  const bad = '[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\nfov = 400\n';
  writeFileSync(join(work, 'bad.toml'), bad);
  let cliError = '';
  try {
    execFileSync(illum, ['render', join(work, 'bad.toml'), '-o', join(work, 'bad.png')], { stdio: 'pipe' });
  } catch (e) {
    cliError = String(e.stderr);
  }
  await drop([{ name: 'bad.toml', text: bad }]);
  const shown = await errorText();
  assert.match(shown, /^bad\.toml:4:\d+: /);
  const cliMessage = cliError.replace(/^error: /, '').replace(join(work, 'bad.toml'), 'bad.toml').trim();
  assert.ok(cliMessage.endsWith(shown.replace(/^bad\.toml/, '')), `page: ${shown}\nCLI: ${cliMessage}`);
  assert.deepEqual(await canvasPixels(), before, 'a bad drop changes nothing');
  assert.equal(await page.evaluate(() => window.illumLab.lab.export_scene()), exported);
  await drop([{ name: 'broken.obj', text: 'v 0 0 0\nv 1 0 0\nf 1 2 7\n' }]);
  assert.match(await errorText(), /^broken\.obj:3/);
  await drop([{ name: 'notes.txt', text: 'hello' }]);
  assert.match(await errorText(), /no scene file \(\.toml\) or Wavefront model \(\.obj\) among the files: notes\.txt/);
  await drop([{ name: 'huge.obj', size: (64 << 20) + 1 }]);
  assert.match(await errorText(), /huge\.obj: 67108865 bytes, over the lab's limit of 67108864 bytes \(64 MiB\) per file/);
  assert.deepEqual(await canvasPixels(), before);
});

async function runMethod(m) {
  await page.click(`#modes button[data-method="${m}"]`);
  await page.waitForFunction(() => document.getElementById('canvas').dataset.jobDone !== 'false', null, { timeout: 120000 });
  assert.equal(await page.getAttribute('#canvas', 'data-job-done'), 'true', await errorText());
}

await test('ray tracing, path tracing, radiosity and the hybrid run in the worker and match the CLI', async () => {
  await page.selectOption('#scene', 'sphere');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('01_lecture_sphere'));
  await page.selectOption('#size', '256');
  await clickMode('phong');
  await runMethod('raytrace');
  await compareWithCli('raytrace', work, ['--shading', 'raytrace', '--srgb'], 0);
  await page.fill('#spp', '4');
  await runMethod('path');
  assert.match(await page.textContent('#progress'), /path tracing: 4\/4 samples per pixel/);
  await compareWithCli('path', work, ['--shading', 'path', '--spp', '4', '--srgb'], 0.01);
  // The page stays responsive while the worker traces many samples.
  await page.fill('#spp', '256');
  await page.dispatchEvent('#spp', 'change');
  const lag = await page.evaluate(() => new Promise((resolve) => {
    const t0 = performance.now();
    requestAnimationFrame(() => requestAnimationFrame(() => resolve(performance.now() - t0)));
  }));
  assert.ok(lag < 250, `two animation frames took ${lag} ms while path tracing`);
  await page.selectOption('#scene', 'cornell');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('15_cornell_box'));
  await runMethod('radiosity');
  // Progressive refinement shows the solution as it converges: frames before the last.
  const frames = Number(await page.getAttribute('#canvas', 'data-job-frames'));
  console.log(`     radiosity: ${frames} frames, ${await page.textContent('#progress')}`);
  assert.ok(frames >= 3, `radiosity showed ${frames} frames (at least two before the last)`);
  assert.match(await page.textContent('#progress'), /radiosity: \d+ shots, refined, done .*--shading radiosity --solver progressive --srgb/);
  await compareWithCli('radiosity', join(site, 'scenes'), ['--shading', 'radiosity', '--solver', 'progressive', '--srgb'], 0);
  await page.focus('#canvas');
  await page.keyboard.press('h');
  await page.waitForFunction(() => document.getElementById('canvas').dataset.jobDone !== 'false', null, { timeout: 120000 });
  assert.equal(await page.getAttribute('#canvas', 'data-job-done'), 'true', await errorText());
  assert.match(await page.textContent('#progress'), /radiosity \+ ray tracing: .*--shading hybrid --solver progressive --srgb/);
  await compareWithCli('hybrid', join(site, 'scenes'), ['--shading', 'hybrid', '--solver', 'progressive', '--srgb'], 0);
  await page.fill('#spp', '16');
  await clickMode('gouraud');
  await page.selectOption('#size', '512');
  assert.equal(await page.textContent('#progress'), '');
});

await test('export PNG and export scene download what the canvas and the lab hold', async () => {
  await page.selectOption('#scene', 'sphere');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('01_lecture_sphere'));
  await frame();
  const [png] = await Promise.all([page.waitForEvent('download'), page.click('#export-png')]);
  const pngPath = join(work, 'export.png');
  await png.saveAs(pngPath);
  assert.deepEqual(decodePng(readFileSync(pngPath)).rgba, await canvasPixels());
  const [scene] = await Promise.all([page.waitForEvent('download'), page.click('#export-scene')]);
  assert.equal(scene.suggestedFilename(), '01_lecture_sphere-lab.toml');
  const scenePath = join(work, 'export-download.toml');
  await scene.saveAs(scenePath);
  assert.equal(readFileSync(scenePath, 'utf8'), await page.evaluate(() => window.illumLab.lab.export_scene()));
});

// Raw HTTP, so that nothing normalises the path before the server sees it.
function rawRequest(text) {
  const { hostname, port } = new URL(url);
  return new Promise((resolve, reject) => {
    const s = net.connect(Number(port), hostname, () => s.end(text));
    let data = '';
    s.on('data', (d) => { data += d; });
    s.on('end', () => resolve(data.split('\r\n')[0]));
    s.on('error', reject);
  });
}

await test('the server is on loopback, answers only its own Host, serves only its files and caps requests', async () => {
  assert.match(url, /^http:\/\/127\.0\.0\.1:/);
  assert.equal(await rawRequest('GET /index.html HTTP/1.1\r\nHost: localhost\r\n\r\n'), 'HTTP/1.1 200 OK');
  for (const path of ['/../Cargo.toml', '/%2e%2e/%2e%2e/etc/passwd', '/scenes/..%2f..%2fCargo.toml', '/.hidden']) {
    assert.equal(await rawRequest(`GET ${path} HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n`), 'HTTP/1.1 403 Forbidden', path);
  }
  assert.equal(await rawRequest('GET /nothing.js HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n'), 'HTTP/1.1 404 Not Found');
  assert.equal(await rawRequest('POST / HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 3\r\n\r\nabc'), 'HTTP/1.1 405 Method Not Allowed');
  assert.equal(await rawRequest('GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 3\r\n\r\nabc'), 'HTTP/1.1 413 Content Too Large');
  assert.equal(await rawRequest(`GET / HTTP/1.1\r\nX: ${'a'.repeat(9000)}\r\n\r\n`), 'HTTP/1.1 431 Request Header Fields Too Large');
  // DNS rebinding: another site's name pointed at 127.0.0.1 comes as its own Host.
  assert.equal(await rawRequest('GET / HTTP/1.1\r\nHost: evil.example\r\n\r\n'), 'HTTP/1.1 403 Forbidden');
  const wasm = await fetch(`${url}illum_lab.wasm`);
  assert.equal(wasm.headers.get('content-type'), 'application/wasm');
});

await test('no page errors along the way', async () => {
  assert.deepEqual(errors, []);
});

await browser.close();
server.kill();
rmSync(work, { recursive: true, force: true });
const failed = results.filter((r) => !r.ok);
console.log(`\n${results.length - failed.length} passed, ${failed.length} failed`);
process.exit(failed.length ? 1 : 0);
