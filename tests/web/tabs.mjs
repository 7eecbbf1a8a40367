// One scenario per tab: load the example, run it, check what the page shows and what it offers
// for download against the CLI run on the same input.
import fs from 'node:fs';
import path from 'node:path';
import { cli, coverage, download, fetchBytes, picturesShown } from './run.mjs';

async function runAndWait(env, panel, button, canvas, timeout = 120000) {
  await env.page.click(`${panel} ${button}`);
  await env.page.waitForFunction((sel) => {
    const s = document.querySelector(sel)?.dataset.state;
    return s && s !== 'running';
  }, `${panel} ${canvas}`, { timeout });
  return env.page.getAttribute(`${panel} ${canvas}`, 'data-state');
}

async function figure(env, panel, name) {
  return env.page.evaluate(([sel, n]) => {
    for (const tr of document.querySelectorAll(`${sel} .figures tr`))
      if (tr.cells[0].textContent === n) return tr.cells[1].textContent;
    return null;
  }, [panel, name]);
}

async function checkPictures(env, panel, tab, expected) {
  const pics = await picturesShown(env, panel);
  for (const name of expected) {
    const p = pics.find((x) => x.name === name);
    env.check(`${tab}: picture ${name} shown`, !!p && p.ok);
  }
}

function sameBytes(env, tab, name, a, b) {
  env.check(`${tab}: download ${name} equals the CLI output`, Buffer.compare(a, b) === 0, `${a.length} vs ${b.length} bytes`);
}

export const tabTests = {
  async topopt(env, panel) {
    const { page, check } = env;
    await page.click(`${panel} .load-example`);
    const state = await runAndWait(env, panel, '.run', 'canvas.domain');
    check('topopt: job done', state === 'done', await page.textContent(`${panel} .job-status`));
    const cov = await coverage(env, `${panel} canvas.domain`);
    check('topopt: density drawn on the canvas', cov > 0.2, `coverage ${cov.toFixed(3)}`);
    const hist = await coverage(env, `${panel} canvas.history`);
    check('topopt: compliance history drawn', hist > 0.005, `coverage ${hist.toFixed(4)}`);
    const c = Number(await figure(env, panel, 'compliance'));
    check('topopt: compliance figure shown', c > 0, String(c));
    await checkPictures(env, panel, 'topopt', ['density.png', 'outline.svg']);
    const problem = await page.inputValue(`${panel} textarea[name=problem]`);
    const file = path.join(env.tmp, 'problem.json');
    fs.writeFileSync(file, problem);
    const out = path.join(env.tmp, 'topopt');
    cli(env, ['topopt', file, '-o', out, '--quiet']);
    for (const name of ['outline.svg', 'outline.dxf', 'density.png'])
      sameBytes(env, 'topopt', name, await download(env, panel, name), fs.readFileSync(path.join(out, name)));
  },

  async shelf(env, panel) {
    const { page, check } = env;
    await page.waitForFunction((sel) => Number(document.querySelector(sel).dataset.meshes) > 0, `${panel} canvas.scene`);
    const state = await runAndWait(env, panel, '.run', 'canvas.scene');
    check('shelf: synthesis done', state === 'done', await page.textContent(`${panel} .job-status`));
    const planks = Number(await page.getAttribute(`${panel} canvas.scene`, 'data-planks'));
    check('shelf: planks shown in 3D', planks > 0, `${planks} planks`);
    const cov = await coverage(env, `${panel} canvas.scene`);
    check('shelf: 3D canvas drawn', cov > 0.05, `coverage ${cov.toFixed(3)}`);
    check('shelf: stable', (await figure(env, panel, 'stable')) === 'true');
    check('shelf: cut list shown', (await page.$$(`${panel} table.cutlist tr`)).length > 1);
    await checkPictures(env, panel, 'shelf', ['views.png']);
    const out = path.join(env.tmp, 'shelf');
    cli(env, ['shelf', 'examples/shelf/books_three_levels.json', '-o', out]);
    for (const name of ['shelf.json', 'cutlist.csv', 'shelf.obj'])
      sameBytes(env, 'shelf', name, await download(env, panel, name), fs.readFileSync(path.join(out, name)));

    // Drag the lowest horizontal plank left by 25 px; the shelf must follow and stay feasible.
    const before = await page.evaluate((sel) => JSON.stringify(document.querySelector(sel).shelfState().planks), `${panel} canvas.scene`);
    await page.locator(`${panel} canvas.scene`).scrollIntoViewIfNeeded();
    const at = await page.evaluate((sel) => document.querySelector(sel).plankOnScreen('horizontal'), `${panel} canvas.scene`);
    check('shelf: found a plank to drag', !!at, JSON.stringify(at));
    if (!at) return;
    await page.mouse.move(at.x, at.y);
    await page.mouse.down();
    for (let k = 1; k <= 5; ++k) await page.mouse.move(at.x - 5 * k, at.y);
    await page.mouse.up();
    await page.waitForFunction((sel) => {
      const s = document.querySelector(sel).dataset.editState;
      return s === 'done' || s === 'failed';
    }, `${panel} canvas.scene`, { timeout: 30000 });
    const ds = await page.evaluate((sel) => ({ ...document.querySelector(sel).dataset }), `${panel} canvas.scene`);
    const status = await page.textContent(`${panel} .edit-status`);
    check('shelf: drag ran shelf-edit', ds.editState === 'done' && ds.edits === '1', status);
    check('shelf: shelf still feasible after the drag', ds.feasible === 'true');
    const after = await page.evaluate((sel) => JSON.stringify(document.querySelector(sel).shelfState().planks), `${panel} canvas.scene`);
    check('shelf: the drag changed the shelf', before !== after);
  },
};
