// The JavaScript half of the lab's WebAssembly ABI (crates/lab/src/abi.rs, whose comment has the
// design): loads illum_lab.wasm and gives lab.js and worker.js the classes WebLab and WebJob,
// one method per Rust method of crates/lab/src/web.rs, under the same names.
//
// Every exported function returns a number: the value, or -1 when the call failed, whose
// message (the loader's file:line text, for instance) is then thrown as an Error. Strings, bytes
// and f32 arrays cross in byte buffers that Rust allocates and owns; a function given a buffer
// takes it over, and a buffer that comes back is copied out and freed here.

let wasm = null; // the instance's exports
let stopped = ''; // why the module stopped (a Rust panic traps the instance for good)
const encoder = new TextEncoder();
const decoder = new TextDecoder('utf-8', { fatal: true });

// Loads and starts the module; resolves to { memory }, the module's memory, whose buffer is
// replaced when it grows (take a fresh view after each call).
export default async function init(url = new URL('./illum_lab.wasm', import.meta.url)) {
  if (wasm) return { memory: wasm.memory };
  const response = await fetch(url);
  if (!response.ok) throw new Error(`cannot fetch ${url}: HTTP ${response.status}`);
  const imports = { illum: { now_ms: () => performance.now() } };
  const { instance } = await WebAssembly.instantiate(await response.arrayBuffer(), imports);
  wasm = instance.exports;
  return { memory: wasm.memory };
}

function bytesAt(ptr, len) {
  return new Uint8Array(wasm.memory.buffer, ptr, len);
}

// Calls export `name`; throws an Error with Rust's message when it returns -1, and a clear one
// when the module has stopped.
function call(name, ...args) {
  if (!wasm) throw new Error('the lab\'s WebAssembly module is not loaded yet (await init() first)');
  if (stopped) throw new Error(`the lab's WebAssembly module stopped after an internal error (${stopped}); reload the page`);
  let r;
  try {
    r = wasm[name](...args);
  } catch (err) {
    if (!(err instanceof WebAssembly.RuntimeError)) throw err;
    try {
      stopped = takeString(wasm.illum_panic()) || err.message;
    } catch {
      stopped = err.message;
    }
    throw new Error(`the lab's WebAssembly module stopped: ${stopped}`);
  }
  if (r === -1) throw new Error(takeString(wasm.illum_error()));
  return r;
}

// A new buffer holding `bytes`; its id.
function give(bytes) {
  const id = call('illum_buf_new', bytes.length);
  if (bytes.length) bytesAt(call('illum_buf_ptr', id), bytes.length).set(bytes);
  return id;
}
const giveString = (s) => give(encoder.encode(s));
const giveF32s = (v) => {
  const f = v instanceof Float32Array ? v : Float32Array.from(v);
  return give(new Uint8Array(f.buffer, f.byteOffset, f.byteLength));
};

// A copy of buffer `id`'s bytes; the buffer is freed.
function take(id) {
  const bytes = bytesAt(wasm.illum_buf_ptr(id), wasm.illum_buf_len(id)).slice();
  wasm.illum_buf_free(id);
  return bytes;
}
const takeString = (id) => decoder.decode(take(id));
const takeF32s = (id) => {
  const bytes = take(id);
  return new Float32Array(bytes.buffer, 0, bytes.length / 4);
};

// The lab as the page sees it (crates/lab/src/web.rs, WebLab).
export class WebLab {
  constructor() { this.h = call('illum_lab_new'); }
  free() { call('illum_lab_free', this.h); }
  stage(name, bytes) { call('illum_lab_stage', this.h, giveString(name), give(bytes)); }
  unstage() { call('illum_lab_unstage', this.h); }
  load(main) { return takeString(call('illum_lab_load', this.h, giveString(main))); }
  name() { return takeString(call('illum_lab_name', this.h)); }
  n_triangles() { return call('illum_lab_n_triangles', this.h); }
  set_mode(name) { call('illum_lab_set_mode', this.h, giveString(name)); }
  set_split(right, divider) { call('illum_lab_set_split', this.h, giveString(right), divider); }
  set_model(name) { call('illum_lab_set_model', this.h, giveString(name)); }
  model() { return takeString(call('illum_lab_model', this.h)); }
  global_ambient() { return takeF32s(call('illum_lab_global_ambient', this.h)); }
  set_global_ambient(r, g, b) { call('illum_lab_set_global_ambient', this.h, r, g, b); }
  n_lights() { return call('illum_lab_n_lights', this.h); }
  light(idx) { return takeF32s(call('illum_lab_light', this.h, idx)); }
  set_light(idx, numbers) { call('illum_lab_set_light', this.h, idx, giveF32s(numbers)); }
  remove_light(idx) { call('illum_lab_remove_light', this.h, idx); }
  material_names() { return takeString(call('illum_lab_material_names', this.h)); }
  material(idx) { return takeF32s(call('illum_lab_material', this.h, idx)); }
  set_material(idx, numbers) { call('illum_lab_set_material', this.h, idx, giveF32s(numbers)); }
  set_level(level) { call('illum_lab_set_level', this.h, level); }
  set_size(width, height) { call('illum_lab_set_size', this.h, width, height); }
  orbit(yaw, pitch, zoom) { call('illum_lab_orbit', this.h, yaw, pitch, zoom); }
  reset_view() { call('illum_lab_reset_view', this.h); }
  render() { call('illum_lab_render', this.h); }
  width() { return call('illum_lab_width', this.h); }
  height() { return call('illum_lab_height', this.h); }
  // The frame as RGBA bytes, top row first: a copy (rgba_ptr views it in place).
  rgba() { return bytesAt(this.rgba_ptr(), call('illum_lab_rgba_len', this.h)).slice(); }
  // Where the frame starts in the module's memory (width · height · 4 bytes, valid until the
  // next call into the lab).
  rgba_ptr() { return call('illum_lab_rgba_ptr', this.h); }
  readout(x, y) { return takeString(call('illum_lab_readout', this.h, x, y)); }
  export_scene() { return takeString(call('illum_lab_export_scene', this.h)); }
  edited_mtl_materials() { return takeString(call('illum_lab_edited_mtl_materials', this.h)); }
  export_name() { return takeString(call('illum_lab_export_name', this.h)); }
  export_path() { return takeString(call('illum_lab_export_path', this.h)); }
  source_names() { return takeString(call('illum_lab_source_names', this.h)); }
  source_file(name) { return take(call('illum_lab_source_file', this.h, giveString(name))); }
}

// A global-method job for the worker (crates/lab/src/web.rs, WebJob).
export class WebJob {
  constructor() { this.h = call('illum_job_new'); }
  free() { call('illum_job_free', this.h); }
  stage(name, bytes) { call('illum_job_stage', this.h, giveString(name), give(bytes)); }
  start(main, method, spp) { call('illum_job_start', this.h, giveString(main), giveString(method), spp); }
  // One step; true when the image is final.
  step() { return call('illum_job_step', this.h) === 1; }
  // The image so far, RGBA, sRGB-encoded: a copy.
  rgba() { return bytesAt(call('illum_job_rgba_ptr', this.h), call('illum_job_rgba_len', this.h)).slice(); }
  width() { return call('illum_job_width', this.h); }
  height() { return call('illum_job_height', this.h); }
  samples() { return call('illum_job_samples', this.h); }
}
