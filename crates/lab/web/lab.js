// The lab page: wires the controls to illum-lab's WebLab (WebAssembly) and draws its frames.
// All shading happens in Rust; this file only moves numbers between the DOM and WebLab.

import init, { WebLab } from './illum_lab.js';

const $ = (id) => document.getElementById(id);
const canvas = $('canvas');
const ctx = canvas.getContext('2d');

// The lab's limits, stated to the user before a file is read (crates/lab: MAX_FILE_BYTES).
const MAX_FILE_BYTES = 64 << 20;

// Presets: the files each one needs, fetched from this server (`illum lab` embeds them).
const PRESETS = {
  sphere: ['scenes/01_lecture_sphere.toml'],
  teapot: ['scenes/12_teapot.toml'],
  bunny: ['scenes/13_bunny.toml', 'assets/bunny/bunny.obj'],
  cornell: ['scenes/15_cornell_box.toml', 'scenes/15_cornell_box.obj', 'scenes/15_cornell_box.mtl'],
  whitted: ['scenes/16_whitted.toml', 'scenes/16_checker.obj', 'scenes/16_checker.mtl'],
};

const KEYS = { 0: 'scene', 1: 'wireframe', 2: 'ambient', 3: 'flat', 4: 'gouraud', 5: 'phong', 6: 'mixed' };
const METHOD_KEYS = { 7: 'raytrace', 8: 'path', 9: 'radiosity', h: 'hybrid' };
const METHOD_NAMES = { raytrace: 'ray tracing', path: 'path tracing', radiosity: 'radiosity', hybrid: 'radiosity + ray tracing' };

let lab;
let memory; // the module's memory, where the frame is viewed in place
let mode = 'gouraud';
// The global method shown instead of the rasterizer, if any, and the worker that runs it.
let method = null;
let worker = null;
let jobId = 0;
let split = { on: false, mode: 'phong', divider: 256 };
let dirty = true;
let cursor = null;
let readoutDirty = false;
const frameTimes = [];

function showError(message) {
  const e = $('error');
  e.textContent = message;
  e.hidden = !message;
}

// Runs `f`, showing a thrown error (WebLab's carry the loader's file:line message) and
// returning false; clears the error on success.
function attempt(f) {
  try {
    f();
    showError('');
    return true;
  } catch (err) {
    showError(String(err.message || err));
    return false;
  }
}

function invalidate() {
  dirty = true;
  readoutDirty = true;
  if (method) startJob();
}

function setStatus() {
  $('status').textContent = `${lab.name()} · ${lab.n_triangles().toLocaleString('en')} triangles · ${lab.width()}×${lab.height()}`;
}

// ---- scene loading -------------------------------------------------------------------------

async function fetchBytes(path) {
  const r = await fetch(path);
  if (!r.ok) throw new Error(`cannot fetch ${path}: HTTP ${r.status}`);
  return new Uint8Array(await r.arrayBuffer());
}

async function loadPreset(name) {
  const files = PRESETS[name];
  try {
    const bytes = await Promise.all(files.map(fetchBytes));
    lab.unstage();
    files.forEach((f, i) => lab.stage(f, bytes[i]));
    const warnings = lab.load(files[0]);
    afterLoad(warnings);
  } catch (err) {
    lab.unstage();
    showError(String(err.message || err));
  }
}

async function loadDropped(fileList) {
  const files = [...fileList];
  const big = files.find((f) => f.size > MAX_FILE_BYTES);
  if (big) {
    showError(`${big.name}: ${big.size} bytes, over the lab's limit of ${MAX_FILE_BYTES} bytes (64 MiB) per file`);
    return;
  }
  try {
    const bytes = await Promise.all(files.map((f) => f.arrayBuffer()));
    lab.unstage();
    files.forEach((f, i) => lab.stage(f.name, new Uint8Array(bytes[i])));
    const warnings = lab.load('');
    afterLoad(warnings);
  } catch (err) {
    lab.unstage();
    showError(String(err.message || err));
  }
}

function afterLoad(warnings) {
  showError(warnings ? `loaded with warnings:\n${warnings}` : '');
  applySize();
  $('model').value = lab.model();
  $('ambient').value = round(lab.global_ambient()[0]);
  fillLights();
  fillMaterials();
  setStatus();
  invalidate();
}

// ---- modes, split, view ------------------------------------------------------------------

function setMode(m) {
  if (!attempt(() => lab.set_mode(m))) return;
  mode = m;
  method = null;
  jobId++; // the worker drops a superseded job between steps
  $('progress').textContent = '';
  for (const b of document.querySelectorAll('#modes button')) {
    b.classList.toggle('active', b.dataset.mode === m);
  }
  invalidate();
}

// ---- global methods in the worker ------------------------------------------------------

function setMethod(m) {
  method = m;
  for (const b of document.querySelectorAll('#modes button')) b.classList.toggle('active', b.dataset.method === m);
  startJob();
}

// Sends the exported scene and its files to the worker; its frames replace the canvas.
function startJob() {
  if (!worker) {
    worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    worker.onmessage = onJobMessage;
    worker.onerror = (e) => showError(`the worker failed: ${e.message}`);
  }
  const main = lab.export_path();
  const files = lab.source_names().split('\n').filter((n) => n && n !== main).map((n) => [n, lab.source_file(n)]);
  files.push([main, new TextEncoder().encode(lab.export_scene())]);
  const spp = Number($('spp').value);
  jobId++;
  canvas.dataset.jobDone = 'false';
  canvas.dataset.jobFrames = '0'; // frames shown of this job (the browser suite counts them)
  $('progress').textContent = `${METHOD_NAMES[method]}: working…`;
  worker.postMessage({ id: jobId, files, main, method, spp });
}

function onJobMessage(e) {
  const m = e.data;
  if (m.id !== jobId || !method) return;
  if (m.error) {
    showError(m.error);
    $('progress').textContent = `${METHOD_NAMES[method]}: failed`;
    canvas.dataset.jobDone = 'error';
    return;
  }
  ctx.putImageData(new ImageData(new Uint8ClampedArray(m.rgba.buffer), m.width, m.height), 0, 0);
  canvas.dataset.jobFrames = String(Number(canvas.dataset.jobFrames) + 1);
  const spp = Number($('spp').value);
  let what = 'done';
  if (method === 'path') what = `${m.samples}/${spp} samples per pixel`;
  else if (method === 'raytrace' && !m.done) what = `${m.samples}/${m.height} rows`;
  else if (method === 'radiosity' || method === 'hybrid') {
    const last = method === 'hybrid' ? ', refined, ray traced, done' : ', refined, done';
    what = `${m.samples} shots${m.done ? last : ' (progressive refinement)'}`;
  }
  let flags = method === 'path' ? ` --spp ${m.samples}` : '';
  if (method === 'radiosity' || method === 'hybrid') flags = ' --solver progressive';
  $('progress').textContent = `${METHOD_NAMES[method]}: ${what} (${m.ms.toFixed(0)} ms a step; as illum render --shading ${method}${flags} --srgb)`;
  if (m.done) canvas.dataset.jobDone = 'true';
}

function applySplit() {
  const d = $('divider');
  d.hidden = !split.on;
  d.style.left = `${(split.divider / lab.width()) * canvas.clientWidth}px`;
  attempt(() => lab.set_split(split.on ? split.mode : '', split.divider));
  invalidate();
}

function applySize() {
  const side = Number($('size').value);
  if (lab.width() !== side || lab.height() !== side) attempt(() => lab.set_size(side, side));
  canvas.width = lab.width();
  canvas.height = lab.height();
  split.divider = Math.min(split.divider, lab.width());
  applySplit();
}

// ---- lights and materials ----------------------------------------------------------------

function fillLights(selected = 0) {
  const sel = $('light-idx');
  sel.innerHTML = '';
  for (let i = 0; i < lab.n_lights(); i++) {
    const kind = ['point', 'spot', 'distant'][lab.light(i)[0]];
    sel.add(new Option(`light ${i + 1} (${kind})`, String(i)));
  }
  sel.value = String(Math.min(selected, lab.n_lights() - 1));
  showLight();
}

function showLight() {
  const i = Number($('light-idx').value);
  const v = lab.light(i);
  const inputs = document.querySelectorAll('#lights [data-light]');
  for (const input of inputs) input.disabled = v.length === 0;
  $('light-kind').disabled = v.length === 0;
  if (v.length === 0) return;
  $('light-kind').value = String(v[0]);
  for (const input of inputs) input.value = round(v[Number(input.dataset.light)]);
  $('light-xyz-label').textContent = v[0] === 2 ? 'direction (travel)' : 'position';
}

function round(x) {
  return Math.round(x * 10000) / 10000;
}

function lightFromInputs() {
  const i = Number($('light-idx').value);
  const v = Array.from(lab.light(i));
  const kind = Number($('light-kind').value);
  for (const input of document.querySelectorAll('#lights [data-light]')) v[Number(input.dataset.light)] = Number(input.value);
  // Made a spot just now: it needs a cone, so give it one of 45°.
  if (kind === 1 && v[0] !== 1 && v[19] === 180) v[19] = 45;
  v[0] = kind;
  return [i, v];
}

function editLight() {
  const [i, v] = lightFromInputs();
  if (attempt(() => lab.set_light(i, new Float32Array(v)))) {
    fillLights(i);
    invalidate();
  }
}

function fillMaterials() {
  const sel = $('material-idx');
  sel.innerHTML = '';
  lab.material_names().split('\n').forEach((name, i) => sel.add(new Option(name, String(i))));
  showMaterial();
  showMtlEdits();
}

// Edited MTL materials go into the exported scene under new names, mapped onto their meshes.
function showMtlEdits() {
  const edits = lab.edited_mtl_materials();
  $('mtl-note').textContent = edits
    ? `Edited MTL materials, exported as: ${edits.split('\n').map((l) => l.replace('\t', ' → ')).join(', ')}`
    : '';
}

function showMaterial() {
  const v = lab.material(Number($('material-idx').value));
  for (const input of document.querySelectorAll('#material [data-mat]')) input.value = round(v[Number(input.dataset.mat)]);
  $('shininess-out').textContent = round(v[9]);
}

function editMaterial() {
  const i = Number($('material-idx').value);
  const v = Array.from(lab.material(i));
  for (const input of document.querySelectorAll('#material [data-mat]')) v[Number(input.dataset.mat)] = Number(input.value);
  if (attempt(() => lab.set_material(i, new Float32Array(v)))) {
    $('shininess-out').textContent = round(v[9]);
    showMtlEdits();
    invalidate();
  }
}

// ---- the readout -------------------------------------------------------------------------

const fmt = (x) => (x === null ? '  —   ' : x.toFixed(4).padStart(8));
const rgb = (c) => c.map(fmt).join('');

function showReadout() {
  readoutDirty = false;
  if (!cursor) return;
  if (method) {
    $('readout').textContent = `the readout explains the local illumination model; ${METHOD_NAMES[method]} is shown now (choose a shading mode to read the equation)`;
    return;
  }
  const json = lab.readout(cursor.x, cursor.y);
  const out = $('readout');
  if (!json) {
    out.textContent = `pixel (${cursor.x}, ${cursor.y}): background or lines (no surface lit here)`;
    out.dataset.total = '';
    return;
  }
  const r = JSON.parse(json);
  const lines = [];
  lines.push(`pixel (${cursor.x}, ${cursor.y}): ${r.object}, material ${r.material}, ${r.back ? 'back' : 'front'} face, ${r.mode} shading`);
  lines.push(`lit at ${r.lit_at}`);
  if (r.weights) lines.push(`barycentric weights ${r.weights.map((w) => w.toFixed(4)).join(' ')}`);
  lines.push(`p = (${r.position.map((x) => x.toFixed(4)).join(', ')})   n = (${r.normal.map((x) => x.toFixed(4)).join(', ')})`);
  lines.push('');
  lines.push(`${'term'.padEnd(40)}${'R'.padStart(8)}${'G'.padStart(8)}${'B'.padStart(8)}`);
  lines.push(`${'emission'.padEnd(40)}${rgb(r.emission)}`);
  lines.push(`${'global ambient k_a·L_a'.padEnd(40)}${rgb(r.global_ambient)}`);
  r.lights.forEach((l, i) => {
    const n = i + 1;
    lines.push(`light ${n} (${l.kind}): attenuation ${fmt(l.attenuation).trim()}, spot ${fmt(l.spot).trim()}, l·n ${fmt(l.l_dot_n).trim()}`);
    lines.push(`${`  ambient  k_a·L_a,${n}`.padEnd(40)}${rgb(l.ambient)}`);
    lines.push(`${`  diffuse  k_d·L_d,${n}·(l·n)·att·spot`.padEnd(40)}${rgb(l.diffuse)}`);
    lines.push(`${`  specular k_s·L_s,${n}·${r.specular_form}·att·spot`.padEnd(40)}${rgb(l.specular)}`);
  });
  lines.push(`${(r.clamped ? 'total (clamped to [0, 1])' : 'total').padEnd(40)}${rgb(r.total)}`);
  lines.push(`α = ${r.shininess}; 8-bit: total → (${r.total_rgb8.join(', ')}), canvas shows (${r.displayed.join(', ')})`);
  out.textContent = lines.join('\n');
  out.dataset.total = r.total_rgb8.join(',');
  out.dataset.displayed = r.displayed.join(',');
}

// ---- drawing -----------------------------------------------------------------------------

function frame() {
  if (dirty && method) dirty = false; // the worker draws
  if (dirty) {
    dirty = false;
    const t0 = performance.now();
    lab.render();
    const [w, h] = [lab.width(), lab.height()];
    // A fresh view each frame: the memory's buffer changes when it grows.
    ctx.putImageData(new ImageData(new Uint8ClampedArray(memory.buffer, lab.rgba_ptr(), w * h * 4), w, h), 0, 0);
    const ms = performance.now() - t0;
    frameTimes.push(ms);
    if (frameTimes.length > 20) frameTimes.shift();
    const mean = frameTimes.reduce((a, b) => a + b, 0) / frameTimes.length;
    $('timing').textContent = `${ms.toFixed(1)} ms/frame (mean of last ${frameTimes.length}: ${mean.toFixed(1)} ms)`;
    canvas.dataset.frames = String(Number(canvas.dataset.frames || 0) + 1);
  }
  if (readoutDirty) showReadout();
  requestAnimationFrame(frame);
}

// ---- export ------------------------------------------------------------------------------

function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// ---- events ------------------------------------------------------------------------------

function pixelAt(e) {
  const rect = canvas.getBoundingClientRect();
  const x = Math.floor(((e.clientX - rect.left) / rect.width) * canvas.width);
  const y = Math.floor(((e.clientY - rect.top) / rect.height) * canvas.height);
  return { x: Math.max(0, Math.min(canvas.width - 1, x)), y: Math.max(0, Math.min(canvas.height - 1, y)) };
}

function wire() {
  for (const b of document.querySelectorAll('#modes button[data-mode]')) b.addEventListener('click', () => setMode(b.dataset.mode));
  for (const b of document.querySelectorAll('#modes button[data-method]')) b.addEventListener('click', () => setMethod(b.dataset.method));
  $('spp').addEventListener('change', () => { if (method) startJob(); });
  $('split').addEventListener('change', () => { split.on = $('split').checked; applySplit(); });
  $('split-mode').addEventListener('change', () => { split.mode = $('split-mode').value; applySplit(); });
  $('reset-view').addEventListener('click', () => { lab.reset_view(); invalidate(); });
  $('scene').addEventListener('change', () => loadPreset($('scene').value));
  $('level').addEventListener('input', () => { $('level-out').textContent = $('level').value; });
  $('level').addEventListener('change', () => {
    if (attempt(() => lab.set_level(Number($('level').value)))) { setStatus(); invalidate(); }
  });
  $('size').addEventListener('change', () => { applySize(); setStatus(); });
  $('files').addEventListener('change', () => loadDropped($('files').files));
  $('model').addEventListener('change', () => { if (attempt(() => lab.set_model($('model').value))) invalidate(); });
  $('ambient').addEventListener('change', () => {
    const a = Number($('ambient').value);
    if (attempt(() => lab.set_global_ambient(a, a, a))) invalidate();
  });
  $('light-idx').addEventListener('change', showLight);
  $('light-kind').addEventListener('change', editLight);
  for (const input of document.querySelectorAll('#lights [data-light]')) input.addEventListener('change', editLight);
  $('light-add').addEventListener('click', () => {
    const n = lab.n_lights();
    const v = new Float32Array([0, 2, 2, 2, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, -1, 180, 0]);
    if (attempt(() => lab.set_light(n, v))) { fillLights(n); invalidate(); }
  });
  $('light-remove').addEventListener('click', () => {
    if (attempt(() => lab.remove_light(Number($('light-idx').value)))) { fillLights(); invalidate(); }
  });
  $('material-idx').addEventListener('change', showMaterial);
  for (const input of document.querySelectorAll('#material [data-mat]')) {
    input.addEventListener(input.type === 'range' ? 'input' : 'change', editMaterial);
  }
  $('export-png').addEventListener('click', () => canvas.toBlob((b) => download(b, lab.export_name().replace(/\.toml$/, '.png')), 'image/png'));
  $('export-scene').addEventListener('click', () => download(new Blob([lab.export_scene()], { type: 'application/toml' }), lab.export_name()));

  // Orbit by dragging, zoom by the wheel, the selected light by shift-dragging, the divider by
  // dragging it.
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, light: e.shiftKey };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    cursor = pixelAt(e);
    readoutDirty = true;
    if (!drag) return;
    const dx = e.clientX - drag.x;
    const dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.light) moveLight(dx, dy);
    else { lab.orbit(-dx * 0.01, dy * 0.01, 1); invalidate(); }
  });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('wheel', (e) => { e.preventDefault(); lab.orbit(0, 0, Math.exp(e.deltaY * 0.001)); invalidate(); }, { passive: false });
  const divider = $('divider');
  divider.addEventListener('pointerdown', (e) => {
    divider.setPointerCapture(e.pointerId);
    const move = (ev) => {
      const rect = canvas.getBoundingClientRect();
      split.divider = Math.round(Math.max(0, Math.min(1, (ev.clientX - rect.left) / rect.width)) * lab.width());
      applySplit();
    };
    divider.addEventListener('pointermove', move);
    divider.addEventListener('pointerup', () => divider.removeEventListener('pointermove', move), { once: true });
  });

  document.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
    if (e.key in KEYS) setMode(KEYS[e.key]);
    else if (e.key in METHOD_KEYS) setMethod(METHOD_KEYS[e.key]);
    else if (e.key === 's') { $('split').checked = !$('split').checked; split.on = $('split').checked; applySplit(); }
    else if (e.key === 'r') { lab.reset_view(); invalidate(); }
  });

  document.addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dragging'); });
  document.addEventListener('dragleave', (e) => { if (!e.relatedTarget) document.body.classList.remove('dragging'); });
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    document.body.classList.remove('dragging');
    if (e.dataTransfer.files.length) loadDropped(e.dataTransfer.files);
  });
}

// Shift-drag: a point or spot light moves in x and y; a distant light's direction turns.
function moveLight(dx, dy) {
  const i = Number($('light-idx').value);
  const v = Array.from(lab.light(i));
  if (v.length === 0) return;
  if (v[0] === 2) {
    const [a, b] = [dx * 0.01, dy * 0.01];
    const [x, y, z] = [v[1], v[2], v[3]];
    const x1 = x * Math.cos(a) + z * Math.sin(a);
    const z1 = -x * Math.sin(a) + z * Math.cos(a);
    v[1] = x1;
    v[2] = y * Math.cos(b) - z1 * Math.sin(b);
    v[3] = y * Math.sin(b) + z1 * Math.cos(b);
  } else {
    v[1] += dx * 0.01;
    v[2] -= dy * 0.01;
  }
  if (attempt(() => lab.set_light(i, new Float32Array(v)))) { showLight(); invalidate(); }
}

async function main() {
  memory = (await init()).memory;
  lab = new WebLab();
  wire();
  afterLoad('');
  setMode('gouraud');
  requestAnimationFrame(frame);
  // For scripts (tests and the benchmark): the lab object and a promise of the next frame.
  window.illumLab = {
    lab,
    memory,
    invalidate,
    nextFrame: () => new Promise((resolve) => {
      const n = Number(canvas.dataset.frames || 0);
      const poll = () => (Number(canvas.dataset.frames || 0) > n && !dirty ? resolve() : requestAnimationFrame(poll));
      invalidate();
      requestAnimationFrame(poll);
    }),
  };
  document.body.dataset.ready = 'true';
}

main().catch((err) => {
  showError(`the lab failed to start: ${err.message || err}`);
  $('status').textContent = 'failed';
});
