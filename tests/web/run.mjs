// Browser tests of the web app: starts `fabsynth serve` on a free loopback port, drives Debian's
// chromium with playwright-core through every tab of this build, checks that results appear
// (canvas drawn, figures and pictures shown), that dragging a shelf plank keeps the shelf
// feasible, and that downloads equal what the CLI writes for the same input. Screenshots go to
// OUTDIR (default out/web). Usage: node tests/web/run.mjs path/to/fabsynth [OUTDIR]
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { layoutChecks, tabTests } from './tabs.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const bin = path.resolve(process.argv[2] || path.join(root, 'build/fabsynth'));
const outDir = path.resolve(process.argv[3] || path.join(root, 'out/web'));
fs.mkdirSync(outDir, { recursive: true });

function startServer() {
  const workdir = fs.mkdtempSync(path.join(os.tmpdir(), 'fabsynth-webtest-'));
  const web = process.env.FABSYNTH_WEB ? ['--web', process.env.FABSYNTH_WEB] : [];  // another copy of web/
  const proc = spawn(bin, ['serve', '--port', '0', '--workdir', workdir, '--quiet', ...web], { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    let text = '';
    const timer = setTimeout(() => reject(new Error('server did not start: ' + text)), 15000);
    proc.stdout.on('data', (d) => {
      text += d;
      const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(text);
      if (m) { clearTimeout(timer); resolve({ proc, workdir, base: `http://127.0.0.1:${m[1]}` }); }
    });
    proc.on('exit', (code) => reject(new Error(`server exited (${code}): ${text}`)));
  });
}

const results = [];
export function check(name, ok, detail = '') {
  results.push({ name, ok, detail });
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}${detail ? ' — ' + detail : ''}`);
  return ok;
}

async function main() {
  const server = await startServer();
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'fabsynth-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1280, height: 860 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = context.pages()[0] || await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  // No network at run time: every request must go to the local server.
  const foreign = [];
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith(server.base + '/')) return route.continue();
    foreign.push(url);
    return route.abort();
  });
  const env = { page, base: server.base, bin, root, outDir, check, tmp: fs.mkdtempSync(path.join(os.tmpdir(), 'fabsynth-cli-')) };
  try {
    await page.goto(server.base + '/');
    await page.waitForSelector('nav button');
    const session = await page.evaluate(() => fetch('/api/session').then((r) => r.json()));
    const available = new Set(session.available.map((p) => p.name));
    // FABSYNTH_WEB_TABS=shelf,slice: only those tabs (while working on one); all by default.
    const only = process.env.FABSYNTH_WEB_TABS ? new Set(process.env.FABSYNTH_WEB_TABS.split(',')) : null;
    const tabs = session.known.filter((n) => !only || only.has(n));
    for (const name of tabs) {
      await page.click(`nav button[data-tab="${name}"]`);
      const panel = `section.panel[data-tab="${name}"]`;
      await page.waitForSelector(`${panel}[data-ready]`, { timeout: 30000 });
      if (!available.has(name)) {
        const msg = await page.textContent(`${panel} .missing-message`);
        check(`${name}: tab says it is not in this build`, /not in this build/.test(msg), msg.trim().slice(0, 80));
      } else if (tabTests[name]) {
        try {
          await tabTests[name](env, panel);
        } catch (e) {
          check(`${name}: tab test ran`, false, e.message.split('\n')[0]);
        }
      } else {
        check(`${name}: has a browser test`, false);
      }
      await page.screenshot({ path: path.join(outDir, `${name}.png`), fullPage: true });
    }
    await layoutChecks(env, tabs.filter((n) => available.has(n)));
    check('no JavaScript errors', errors.length === 0, errors.slice(0, 3).join(' | '));
    check('no requests outside the local server', foreign.length === 0, foreign.slice(0, 3).join(' '));
  } finally {
    await context.close();
    server.proc.kill('SIGTERM');
    fs.rmSync(profile, { recursive: true, force: true });
    fs.rmSync(server.workdir, { recursive: true, force: true });
    fs.rmSync(env.tmp, { recursive: true, force: true });
  }
  const failed = results.filter((r) => !r.ok);
  console.log(`screenshots in ${outDir}`);
  // The plain closing line CI reads: 'N passed, N failed'.
  console.log(`web: ${results.length - failed.length} passed, ${failed.length} failed`);
  process.exit(failed.length ? 1 : 0);
}

// Runs `fabsynth ARGS` and returns stdout (throws on a non-zero exit).
export function cli(env, args) {
  return execFileSync(env.bin, args, { cwd: env.root, stdio: ['ignore', 'pipe', 'pipe'] }).toString();
}

// Clicks a download link of the finished job and returns the file's bytes.
export async function download(env, panel, name) {
  const [dl] = await Promise.all([
    env.page.waitForEvent('download'),
    env.page.click(`${panel} .files a[data-name="${name}"]`),
  ]);
  const file = path.join(env.tmp, 'dl-' + name.replace(/\//g, '_'));
  await dl.saveAs(file);
  return fs.readFileSync(file);
}

export async function fetchBytes(env, url) {
  const r = await fetch(env.base + url);
  return Buffer.from(await r.arrayBuffer());
}

// Fraction of a canvas's pixels that differ from its corner colour.
export async function coverage(env, selector) {
  return env.page.evaluate(async (sel) => {
    const { canvasCoverage } = await import('/view3d.js');
    return canvasCoverage(document.querySelector(sel));
  }, selector);
}

// Every <img> of the panel's pictures has loaded with a non-zero size.
export async function picturesShown(env, panel) {
  return env.page.evaluate(async (sel) => {
    const imgs = [...document.querySelectorAll(`${sel} .pictures img`)];
    await Promise.all(imgs.map((i) => (i.complete ? null : new Promise((r) => { i.onload = i.onerror = r; }))));
    return imgs.map((i) => ({ name: i.alt, ok: i.naturalWidth > 0 }));
  }, panel);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) main().catch((e) => { console.error(e); process.exit(1); });
