// Shared by the browser tests and the benchmark: starts `illum lab` on a free loopback port,
// launches Debian's chromium through playwright-core, and decodes PNGs for comparisons.

import { spawn, execFileSync } from 'node:child_process';
import { inflateSync } from 'node:zlib';
import { chromium } from 'playwright-core';

// Paths from the environment (scripts/test-lab.sh sets them), failing loudly when absent.
export function env(name) {
  const v = process.env[name];
  if (!v) throw new Error(`${name} is not set (scripts/test-lab.sh sets it)`);
  return v;
}

export function chromiumPath() {
  try {
    return execFileSync('sh', ['-c', 'command -v chromium'], { encoding: 'utf8' }).trim();
  } catch {
    throw new Error('chromium not found: install Debian\'s chromium (apt-get install chromium), never a downloaded browser');
  }
}

// The folder of lab files to serve instead of the lab built into illum, if any
// (ILLUM_LAB_ROOT, as `illum lab --save DIR` writes it).
export function labRoot() {
  return process.env.ILLUM_LAB_ROOT || null;
}

// Starts `illum lab --port 0` (with `--root ROOT` if a root is given); resolves to
// { url, server, serving } once it prints its address, `serving` being what it says it serves.
export function startServer(illum, root = null) {
  return new Promise((resolve, reject) => {
    const args = ['lab', '--port', '0', ...(root ? ['--root', root] : [])];
    const server = spawn(illum, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    server.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/serving (.*) at (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) resolve({ url: m[2], server, serving: m[1] });
    });
    server.stderr.on('data', (d) => { err += d; });
    server.on('exit', (code) => reject(new Error(`illum lab exited with ${code}: ${err}${out}`)));
    setTimeout(() => reject(new Error(`illum lab printed no address in 10 s: ${err}${out}`)), 10000);
  });
}

export async function launch() {
  return chromium.launch({
    executablePath: chromiumPath(),
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-first-run'],
  });
}

// Opens the lab and waits until its module has started; page errors are collected in `errors`.
export async function openLab(browser, url, errors) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console error: ${m.text()}`); });
  await page.goto(url);
  try {
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  } catch (err) {
    const shown = await page.textContent('#error').catch(() => '');
    throw new Error(`the lab did not start: ${shown} ${errors.join('; ')} (${err.message})`);
  }
  return page;
}

// An 8-bit RGB or RGBA, non-interlaced PNG as { width, height, rgba }.
export function decodePng(buf) {
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error('not a PNG');
  let pos = 8;
  let width; let height; let channels;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('ascii', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) throw new Error('only 8-bit, non-interlaced PNGs');
      channels = { 2: 3, 6: 4 }[data[9]];
      if (!channels) throw new Error(`PNG colour type ${data[9]} not handled`);
    } else if (type === 'IDAT') idat.push(data);
    pos += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const px = Buffer.alloc(stride * height);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? px[y * stride + x - channels] : 0;
      const b = y > 0 ? px[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? px[(y - 1) * stride + x - channels] : 0;
      let v = line[x];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) {
        const p = a + b - c;
        const [pa, pb, pc] = [Math.abs(p - a), Math.abs(p - b), Math.abs(p - c)];
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      } else if (f !== 0) throw new Error(`PNG filter ${f}`);
      px[y * stride + x] = v & 255;
    }
  }
  const rgba = Buffer.alloc(width * height * 4);
  for (let i = 0; i < width * height; i++) {
    for (let k = 0; k < 3; k++) rgba[i * 4 + k] = px[i * channels + k];
    rgba[i * 4 + 3] = channels === 4 ? px[i * channels + 3] : 255;
  }
  return { width, height, rgba };
}
