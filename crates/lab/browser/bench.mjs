// The lab's frame rate in headless chromium: the level-5 lecture sphere (4,096 triangles) at
// 512×512 with two lights, in Gouraud and in Phong shading, the camera turning every frame so
// that each frame is a full render (WebLab.render) and upload to the canvas (putImageData), as
// the page draws its frames.
//
//   ILLUM=target/debug/illum node bench.mjs [FRAMES]    (ILLUM_LAB_ROOT=DIR: serve a folder instead)
//
// Prints frames per second per mode (the median of 5 runs of FRAMES frames) and fails if either
// is under 30.

import { env, labRoot, launch, openLab, startServer } from './harness.mjs';

const frames = Number(process.argv[2] || 60);
const { url, server } = await startServer(env('ILLUM'), labRoot());
const browser = await launch();
const errors = [];
const page = await openLab(browser, url, errors);
const version = browser.version();

const result = await page.evaluate(async (n) => {
  const { lab, memory } = window.illumLab;
  lab.set_size(512, 512);
  lab.set_level(5);
  // A second light: a white point light up and to the left, as the page's "add" makes it.
  lab.set_light(1, new Float32Array([0, -2, 2, 2, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, -1, 180, 0]));
  const ctx = document.getElementById('canvas').getContext('2d');
  const out = {};
  for (const mode of ['gouraud', 'phong']) {
    lab.set_mode(mode);
    const runs = [];
    for (let run = 0; run < 5; run++) {
      const t0 = performance.now();
      for (let i = 0; i < n; i++) {
        lab.orbit(0.01, 0, 1);
        lab.render();
        ctx.putImageData(new ImageData(new Uint8ClampedArray(memory.buffer, lab.rgba_ptr(), 512 * 512 * 4), 512, 512), 0, 0);
      }
      runs.push((n * 1000) / (performance.now() - t0));
    }
    runs.sort((a, b) => a - b);
    out[mode] = { median: runs[2], min: runs[0], max: runs[4], triangles: lab.n_triangles(), lights: lab.n_lights() };
  }
  return out;
}, frames);

await browser.close();
server.kill();
let ok = errors.length === 0;
for (const [mode, r] of Object.entries(result)) {
  console.log(`${mode}: ${r.median.toFixed(1)} frames/s (median of 5 × ${frames} frames; min ${r.min.toFixed(1)}, max ${r.max.toFixed(1)}), ${r.triangles} triangles, ${r.lights} lights, 512×512, chromium ${version}`);
  if (r.median < 30) ok = false;
}
if (errors.length) console.log(errors.join('\n'));
process.exit(ok ? 0 : 1);
