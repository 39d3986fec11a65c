// The lab's Web Worker: runs the global methods (ray tracing, path tracing, radiosity, the hybrid) on its own
// WebAssembly instance, so that the page never freezes, and posts every step's image. A new job
// supersedes the running one between steps.

import init, { WebJob } from './illum_lab.js';

const ready = init();
let current = 0;

self.onmessage = async (e) => {
  await ready;
  const m = e.data;
  current = m.id;
  const job = new WebJob();
  try {
    for (const [name, bytes] of m.files) job.stage(name, bytes);
    job.start(m.main, m.method, m.spp);
  } catch (err) {
    job.free();
    self.postMessage({ id: m.id, error: String(err.message || err) });
    return;
  }
  const loop = () => {
    if (current !== m.id) {
      job.free();
      return;
    }
    let done;
    const t0 = performance.now();
    try {
      done = job.step();
    } catch (err) {
      job.free();
      self.postMessage({ id: m.id, error: String(err.message || err) });
      return;
    }
    const rgba = job.rgba();
    self.postMessage({ id: m.id, rgba, width: job.width(), height: job.height(), samples: job.samples(), done, ms: performance.now() - t0 }, [rgba.buffer]);
    if (done) job.free();
    else setTimeout(loop, 0);
  };
  loop();
};
