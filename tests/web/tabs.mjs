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

// What the tab's job view shows: status text, elapsed seconds, progress bar width, how many
// figures, pictures and download links, and the id of the job whose results they are.
async function shown(env, panel) {
  return env.page.evaluate((sel) => {
    const v = document.querySelector(`${sel} .jobview`);
    return {
      status: v.querySelector('.job-status').textContent,
      elapsed: Number(v.querySelector('.job-status').dataset.elapsed),
      bar: v.querySelector('.progress > div').style.width,
      figures: v.querySelectorAll('.figures tr').length,
      pictures: v.querySelectorAll('.pictures img').length,
      files: v.querySelectorAll('.files a').length,
      job: v.dataset.job,
      cancel: v.querySelector('.cancel')?.disabled === false,
    };
  }, panel);
}

async function setProblem(env, panel, problem) {
  await env.page.fill(`${panel} textarea[name=problem]`, typeof problem === 'string' ? problem : JSON.stringify(problem));
  await env.page.dispatchEvent(`${panel} textarea[name=problem]`, 'change');
}

function sameBytes(env, tab, name, a, b) {
  env.check(`${tab}: download ${name} equals the CLI output`, Buffer.compare(a, b) === 0, `${a.length} vs ${b.length} bytes`);
}

// The G-code without its first line (generation date) and with the job's input paths reduced to
// file names, so the server's and the CLI's files compare.
function normaliseGcode(buf) {
  return buf.toString().split('\n').slice(1).join('\n').replace(/[^\s;:"']*\/(dual_[a-z_]+\.stl)/g, '$1');
}

export const tabTests = {
  async slice(env, panel) {
    const { page, check } = env;
    const state = await runAndWait(env, panel, '.run', 'canvas.layers', 240000);
    check('slice: job done', state === 'done', await page.textContent(`${panel} .job-status`));
    const ds = await page.evaluate((sel) => ({ ...document.querySelector(sel).dataset }), `${panel} canvas.layers`);
    check('slice: layers drawn from the G-code', Number(ds.layers) > 10, `${ds.layers} layers`);
    check('slice: paths typed (perimeters, infill)', /External perimeter/.test(ds.types) && /infill/.test(ds.types), ds.types);
    check('slice: both extruders used', ds.tools === '0,1' || ds.tools === '1,0', ds.tools);
    const cov = await coverage(env, `${panel} canvas.layers`);
    check('slice: layer canvas drawn', cov > 0.01, `coverage ${cov.toFixed(3)}`);
    check('slice: layers figure shown', Number(await figure(env, panel, 'layers')) === Number(ds.layers), await figure(env, panel, 'layers'));
    const out = path.join(env.tmp, 'out.gcode'), report = path.join(env.tmp, 'report.json');
    cli(env, ['slice', 'examples/slice/dual_checker_a.stl:1', 'examples/slice/dual_checker_b.stl:2', '-o', out, '--report', report,
      '--set', 'layer_height=0.2', '--set', 'fill_density=20%', '--set', 'perimeters=2',
      '--set', 'filament_diameter=1.75', '--set', 'filament_density=1.24', '--quiet']);
    const a = normaliseGcode(await download(env, panel, 'out.gcode')), b = normaliseGcode(fs.readFileSync(out));
    check('slice: download out.gcode equals the CLI output (but for the date line)', a === b, `${a.length} vs ${b.length} chars`);
    await sliceReadable(env, panel, JSON.parse(fs.readFileSync(report)));
    await slicePreview(env, panel);
    await page.check(`${panel} [name=clean_color]`);  // ~1 s on the example
    const cc = await runAndWait(env, panel, '.run', 'canvas.layers', 120000);
    check('slice: Clean Color job done', cc === 'done', await page.textContent(`${panel} .job-status`));
    const types = await page.getAttribute(`${panel} canvas.layers`, 'data-types');
    check('slice: rampart and refill drawn', /Rampart/.test(types) && /Refill/.test(types), types);
    check('slice: ooze figures shown', (await figure(env, panel, 'ooze_travel_mm')) !== null);
    await page.uncheck(`${panel} [name=clean_color]`);
    await sliceProfile(env, panel);
    await sliceBundledProfile(env, panel);
  },

  async mechanism(env, panel) {
    const { page, check } = env;
    const state = await runAndWait(env, panel, '.run', 'canvas.scene', 240000);
    check('mechanism: job done', state === 'done', await page.textContent(`${panel} .job-status`));
    const ds = await page.evaluate((sel) => ({ ...document.querySelector(sel).dataset }), `${panel} canvas.scene`);
    check('mechanism: parts shown in 3D', Number(ds.parts) > 1, `${ds.parts} parts`);
    check('mechanism: simulated frames loaded', Number(ds.frames) > 1, `${ds.frames} frames`);
    const cov = await coverage(env, `${panel} canvas.scene`);
    check('mechanism: 3D canvas drawn', cov > 0.02, `coverage ${cov.toFixed(3)}`);
    const f0 = ds.frame;
    await page.waitForTimeout(600);
    const f1 = await page.getAttribute(`${panel} canvas.scene`, 'data-frame');
    check('mechanism: parts animate over the frames', f0 !== f1, `frame ${f0} → ${f1}`);
    check('mechanism: 2D design drawn', (await coverage(env, `${panel} canvas.scene2d`)) > 0.01);
    const c2 = new Map(JSON.parse(await page.getAttribute(`${panel} canvas.scene2d`, 'data-colors') || '[]'));
    const c3 = JSON.parse(await page.getAttribute(`${panel} canvas.scene`, 'data-colors') || '[]');
    check('mechanism: every part has the same colour in 2D and 3D', c3.length >= 2 && c3.every(([n, hex]) => c2.get(n) === hex) && new Set(c3.map((x) => x[1])).size === c3.length,
      c3.map(([n, hex]) => `${n} ${hex.toString(16)}/${(c2.get(n) ?? -1).toString(16)}`).join(', '));
    const words = await page.textContent(`${panel} .mechanism-summary`);
    const folded = await page.evaluate((sel) => !!document.querySelector(`${sel} details:not([open]) .figures tr`), panel);
    check('mechanism: figures in words, the rest behind a fold', /^4 parts in \d+ layers.*no collisions over \d+ frames; chassis: .*connected.*watertight\.$/.test(words) && folded, words);
    check('mechanism: collisions figure is 0', (await figure(env, panel, 'collisions')) === '0', await figure(env, panel, 'collisions'));
    await checkPictures(env, panel, 'mechanism', ['layout.svg']);
    const out = path.join(env.tmp, 'mechanism');
    cli(env, ['mechanism', 'examples/mechanism/fourbar.json', '-o', out, '--fit', '150', '--quiet']);
    for (const name of ['frames.json', 'mechanism.3mf'])
      if (fs.existsSync(path.join(out, name)))
        sameBytes(env, 'mechanism', name, await download(env, panel, name), fs.readFileSync(path.join(out, name)));
    // layout.json records stage timings: equal but for "seconds".
    const strip = (buf) => JSON.stringify(JSON.parse(buf.toString()), (k, v) => (k === 'seconds' ? undefined : v));
    const layout = strip(await download(env, panel, 'layout.json')), cliLayout = strip(fs.readFileSync(path.join(out, 'layout.json')));
    check('mechanism: download layout.json equals the CLI output (but for timings)', layout === cliLayout);
    const stls = fs.readdirSync(path.join(out, 'parts')).filter((f) => f.endsWith('.stl'));
    const links = await page.$$eval(`${panel} .files a`, (as) => as.map((a) => a.dataset.name));
    for (const f of stls)
      sameBytes(env, 'mechanism', 'parts/' + f, await download(env, panel, 'parts/' + f), fs.readFileSync(path.join(out, 'parts', f)));
    check('mechanism: every part STL offered', stls.every((f) => links.includes('parts/' + f)), `${stls.length} parts`);
    check('mechanism: the figures never show the server\'s job folder', !/\/jobs\/[0-9a-f]{16}/.test(await page.textContent(`${panel} .figures`)));
    // A scene the server refuses after a good run: no JS error, no stale 3D parts or downloads.
    await page.setInputFiles(`${panel} input[type=file]`, { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{"parts":5}') });
    const bad = await runAndWait(env, panel, '.run', 'canvas.scene', 60000);
    const v = await shown(env, panel);
    const parts = await page.getAttribute(`${panel} canvas.scene`, 'data-parts');
    check('mechanism: a refused scene after a good run shows no stale result', bad === 'failed' && parts === null && v.files === 0 && v.figures === 0,
      `${bad}: ${v.status}`);
    await mechanismPreview(env, panel);
  },

  async furniture(env, panel) {
    const { page, check } = env;
    const state = await runAndWait(env, panel, '.run', '.thumbs', 240000);
    check('furniture: job done', state === 'done', await page.textContent(`${panel} .job-status`));
    const n = Number(await page.getAttribute(`${panel} .thumbs`, 'data-count'));
    check('furniture: suggestions shown as thumbnails', n > 0, `${n} thumbnails`);
    const thumbs = await page.evaluate(async (sel) => {
      const imgs = [...document.querySelectorAll(`${sel} .thumbs img`)];
      await Promise.all(imgs.map((i) => (i.complete ? null : new Promise((r) => { i.onload = i.onerror = r; }))));
      return imgs.filter((i) => i.naturalWidth > 0).length;
    }, panel);
    check('furniture: thumbnails loaded', thumbs >= n, `${thumbs} images`);
    await page.click(`${panel} .thumbs .thumb:last-child`);
    const picked = await page.getAttribute(`${panel} .choice`, 'data-picked');
    check('furniture: picking a suggestion shows it', picked !== null, `picked ${picked}`);
    const still = (await page.$$(`${panel} .thumbs .thumb`)).length;
    check('furniture: thumbnails stay after picking', still === n, `${still} thumbnails`);
    const pct = (t) => (/^\d+\.\d %$/.test(t || '') ? parseFloat(t) / 100 : NaN);
    const before = pct(await figure(env, panel, 'usage_before')), after = pct(await figure(env, panel, 'usage_after'));
    check('furniture: usage figures shown as percentages', before > 0 && after >= before, `${before} → ${after}`);
    const out = path.join(env.tmp, 'furniture');
    cli(env, ['furniture', 'examples/furniture/bookshelf.json', '-o', out, '--board', '2500x1250', '--suggestions', '4', '--rounds', '2',
      '--explorations', '2', '--iterations', '2', '--resolution', '5', '--quiet']);
    const name = `cut_${picked}.svg`;
    const href = await page.getAttribute(`${panel} .choice .files a[download="${name}"]`, 'href');
    if (href && fs.existsSync(path.join(out, name)))
      sameBytes(env, 'furniture', name, await fetchBytes(env, href.replace('?download=1', '')), fs.readFileSync(path.join(out, name)));
    else check(`furniture: ${name} offered for download`, false, href || 'no link');
    await furnitureKerfThickness(env, panel);
    await furnitureRestart(env, panel);
  },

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
    await topoptLoadTurned(env, panel);
    await page.click(`${panel} .load-example`);
    await topoptHonestState(env, panel, JSON.parse(problem));
    await topoptVoidRegion(env, panel);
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
    const spec = JSON.parse(fs.readFileSync(path.join(env.root, 'examples/shelf/books_three_levels.json')));
    const labels = await page.getAttribute(`${panel} canvas.scene`, 'data-labels');
    const kinds = await page.evaluate((sel) => document.querySelector(sel).sceneKinds(), `${panel} canvas.scene`);
    check('shelf: items labelled by name, floor and wall drawn', labels === spec.items.map((i) => i.name).join('|') &&
      kinds.label === spec.items.length && kinds.floor === 1 && kinds.wall === 1, `${labels}; ${JSON.stringify(kinds)}`);
    check('shelf: cut list shown', (await page.$$(`${panel} table.cutlist tr`)).length > 1);
    await checkPictures(env, panel, 'shelf', ['views.png']);
    const out = path.join(env.tmp, 'shelf');
    cli(env, ['shelf', 'examples/shelf/books_three_levels.json', '-o', out, '--variations', '3']);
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
    // What is downloaded after the drag is the dragged shelf, and the page says how far it moved.
    const dragged = JSON.parse((await download(env, panel, 'shelf.json')).toString());
    check('shelf: after a drag, the shelf.json download is the dragged shelf', JSON.stringify(dragged.planks) === after && after !== before);
    const job = await page.getAttribute(`${panel} .jobview`, 'data-job');
    const views = await page.getAttribute(`${panel} .pictures img[alt="views.png"]`, 'src');
    check('shelf: after a drag, views.png is the edit job\'s', !!job && !!views && views.includes(job), `${views} of ${job}`);
    check('shelf: the edit says how far the plank moved', new RegExp(`moved ${ds.moved} of -?\\d+ mm`).test(status), status);
    // Undo puts the synthesised shelf back, with its job's downloads and its cut list.
    await page.click(`${panel} .undo`);
    const undone = await page.evaluate((sel) => JSON.stringify(document.querySelector(sel).shelfState().planks), `${panel} canvas.scene`);
    const back = await download(env, panel, 'shelf.json');
    const rows = (await page.$$(`${panel} table.cutlist tr`)).length;
    const undoDisabled = await page.evaluate((sel) => document.querySelector(`${sel} .undo`).disabled, panel);
    const undoneStatus = await page.textContent(`${panel} .edit-status`);
    check('shelf: after Undo the status no longer tells of the undone move', !/moving|moved/.test(undoneStatus), undoneStatus);
    check('shelf: Undo restores the synthesised shelf, its shelf.json download and cut list',
      undone === before && Buffer.compare(back, fs.readFileSync(path.join(out, 'shelf.json'))) === 0 && rows > 1 && undoDisabled,
      `planks ${undone === before ? 'restored' : 'differ'}, ${back.length} bytes, ${rows} cut list rows, undo ${undoDisabled ? 'disabled' : 'enabled'}`);
    await shelfVariations(env, panel, out);
    await shelfItemAndLength(env, panel, out);
  },
};

// The cut list table as CSV text (what the page shows).
async function cutlistShown(env, panel) {
  return env.page.$$eval(`${panel} table.cutlist tr`, (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent).join(',')).join('\n'));
}

// The variations strip: variation 01 picked shows its shelf, cut list and downloads (those the
// CLI's `shelf --variations 3` wrote into variations/01/); Undo goes back to the synthesised one.
async function shelfVariations(env, panel, out) {
  const { page, check } = env;
  const n = Number(await page.getAttribute(`${panel} .variations`, 'data-count'));
  const thumbs = await page.evaluate(async (sel) => {
    const imgs = [...document.querySelectorAll(`${sel} .variations img`)];
    await Promise.all(imgs.map((i) => (i.complete ? null : new Promise((r) => { i.onload = i.onerror = r; }))));
    return imgs.filter((i) => i.naturalWidth > 0).length;
  }, panel);
  check('shelf: a strip of 3 variations (and the synthesised shelf) shown', n === 3 && thumbs === 4, `${n} variations, ${thumbs} pictures`);
  if (n < 1) return;
  await page.click(`${panel} .variations .variation[data-under="variations/01/"]`);
  await page.waitForFunction((sel) => document.querySelector(sel).dataset.picked === 'variations/01/', `${panel} .variations`);
  const dir = path.join(out, 'variations', '01');
  const planks = await page.evaluate((sel) => JSON.stringify(document.querySelector(sel).shelfState().planks), `${panel} canvas.scene`);
  const cliShelf = JSON.parse(fs.readFileSync(path.join(dir, 'shelf.json')));
  const dl = await download(env, panel, 'shelf.json'), csv = await download(env, panel, 'cutlist.csv');
  const table = await cutlistShown(env, panel);
  check('shelf: a picked variation is the one on screen: its shelf, cut list and downloads are the CLI\'s variations/01',
    planks === JSON.stringify(cliShelf.planks) && Buffer.compare(dl, fs.readFileSync(path.join(dir, 'shelf.json'))) === 0 &&
    Buffer.compare(csv, fs.readFileSync(path.join(dir, 'cutlist.csv'))) === 0 && table === fs.readFileSync(path.join(dir, 'cutlist.csv')).toString().trim(),
    `${cliShelf.planks.length} planks, cut list ${table.split('\n').length} rows`);
  const links = await page.$$eval(`${panel} .jobview .files a`, (as) => as.map((a) => a.dataset.name));
  check('shelf: downloads of a variation are only its files', links.includes('views.png') && links.every((l) => !l.includes('/')), links.join(' '));
  await page.click(`${panel} .undo`);
  const back = await download(env, panel, 'shelf.json');
  check('shelf: Undo after picking a variation shows the synthesised shelf again',
    Buffer.compare(back, fs.readFileSync(path.join(out, 'shelf.json'))) === 0 && (await cutlistShown(env, panel)) === fs.readFileSync(path.join(out, 'cutlist.csv')).toString().trim());
}

// Drags on the synthesised shelf: an item moved sideways (its plank carries it), then a plank
// lengthened (drag mode "size"); the page's cut list and downloads equal `fabsynth shelf-edit`
// run on the same edits, and Undo brings back the cut list of the shelf after the item move.
async function shelfItemAndLength(env, panel, out) {
  const { page, check } = env;
  const canvas = `${panel} canvas.scene`;
  const state = () => page.evaluate((sel) => document.querySelector(sel).shelfState(), canvas);
  const dragBy = async (at, dx) => {
    await page.evaluate((sel) => { delete document.querySelector(sel).dataset.editState; }, canvas);
    await page.mouse.move(at.x, at.y);
    await page.mouse.down();
    for (let k = 1; k <= 5; ++k) await page.mouse.move(at.x + (dx * k) / 5, at.y);
    await page.mouse.up();
    const ended = await page.waitForFunction((sel) => ['done', 'failed'].includes(document.querySelector(sel).dataset.editState), canvas, { timeout: 30000 })
      .then(() => true, () => false);
    if (!ended) {
      await page.screenshot({ path: path.join(env.outDir, 'shelf-drag-stuck.png') });
      check('shelf: a drag at ' + JSON.stringify(at) + ' starts an edit', false, await page.textContent(`${panel} .edit-status`));
      return null;
    }
    const id = await page.getAttribute(`${panel} .jobview`, 'data-job');
    return id ? (await (await fetch(`${env.base}/api/jobs/${id}`)).json()) : null;
  };
  await page.evaluate((sel) => document.querySelector(sel).scrollIntoView({ block: 'center' }), canvas);
  const s0 = await state();
  const item = s0.items.findIndex((it) => it.name === 'vase') >= 0 ? s0.items.findIndex((it) => it.name === 'vase') : 0;
  await page.selectOption(`${panel} [name=drag]`, 'move');
  const at = await page.evaluate(([sel, k]) => document.querySelector(sel).itemOnScreen(k), [canvas, item]);
  const job1 = await dragBy(at, -30);
  const s1 = await state();
  const moved = s1.items[item].min[0] - s0.items[item].min[0];
  const status1 = await page.textContent(`${panel} .edit-status`);
  check('shelf: an item dragged after synthesis moves with its plank, shelf feasible',
    job1?.status === 'done' && job1.params.item_moves?.length === 1 && Math.abs(moved) >= 1 && job1.figures.feasible === true &&
    new RegExp(`${s0.items[item].name}: moved ${Math.round(moved)} of -?\\d+ mm along x`).test(status1), `${status1}; moved ${moved.toFixed(1)} mm`);
  const csv1 = (await download(env, panel, 'cutlist.csv')).toString();
  await page.selectOption(`${panel} [name=drag]`, 'size');
  const plank = await page.evaluate((sel) => {
    document.querySelector(sel).scrollIntoView({ block: 'center' });
    return document.querySelector(sel).plankOnScreen('horizontal');
  }, canvas);
  const job2 = await dragBy(plank, 30);
  const s2 = await state();
  const len = (s) => { const p = s.planks.find((q) => q.id === plank.id); return p.size[p.width_axis === 'y' ? 0 : 1]; };
  const before = { length: len(s1) }, after = { length: len(s2) };
  check('shelf: a plank dragged in "size" mode is lengthened, shelf feasible',
    job2?.status === 'done' && job2.params.moves?.[0]?.startsWith(`${plank.id}.length=`) && after.length > before.length + 1 && job2.figures.feasible === true,
    `${job2?.params?.moves}: ${before.length.toFixed(1)} → ${after.length.toFixed(1)} mm`);
  await page.selectOption(`${panel} [name=drag]`, 'move');
  if (!job1?.params?.item_moves || !job2?.params?.moves) return;
  // The same two edits by the CLI, one after the other on the synthesised shelf.json.
  const a = path.join(env.tmp, 'edit-a'), b = path.join(env.tmp, 'edit-b');
  cli(env, ['shelf-edit', path.join(out, 'shelf.json'), ...job1.params.item_moves.flatMap((m) => ['--move-item', m]), '-o', a + '.json', '--cutlist-csv', a + '.csv']);
  cli(env, ['shelf-edit', a + '.json', ...job2.params.moves.flatMap((m) => ['--move', m]), '-o', b + '.json', '--cutlist-csv', b + '.csv', '--cutlist-svg', b + '.svg']);
  const page2 = { json: await download(env, panel, 'shelf.json'), csv: await download(env, panel, 'cutlist.csv'), svg: await download(env, panel, 'cutlist.svg') };
  const table = await cutlistShown(env, panel);
  const cliCsv = fs.readFileSync(b + '.csv');
  check('shelf: after the item move and the lengthening, the cut list shown and downloaded equals the CLI\'s shelf-edit',
    table === cliCsv.toString().trim() && Buffer.compare(page2.csv, cliCsv) === 0 && Buffer.compare(page2.svg, fs.readFileSync(b + '.svg')) === 0 &&
    Buffer.compare(page2.json, fs.readFileSync(b + '.json')) === 0, `${table.split('\n').length} rows, csv ${page2.csv.length} vs ${cliCsv.length} bytes`);
  check('shelf: the cut list follows the edits (differs from the synthesised shelf\'s)', table !== fs.readFileSync(path.join(out, 'cutlist.csv')).toString().trim() &&
    csv1 === fs.readFileSync(a + '.csv').toString());
  await page.click(`${panel} .undo`);
  const undone = await cutlistShown(env, panel);
  const dl = (await download(env, panel, 'cutlist.csv')).toString();
  check('shelf: Undo of the lengthening shows the cut list of the shelf after the item move', undone === csv1.trim() && dl === csv1);
  // An item resized in "size" mode: the photo albums made wider, their plank under them.
  await page.selectOption(`${panel} [name=drag]`, 'size');
  const sa = await state();
  const albums = sa.items.findIndex((it) => it.name === 'photo albums');
  const where = await page.evaluate(([sel, k]) => { document.querySelector(sel).scrollIntoView({ block: 'center' }); return document.querySelector(sel).itemOnScreen(k); }, [canvas, albums]);
  const job3 = await dragBy(where, 30);
  const sb = await state();
  const wider = sb.items[albums].max[0] - sa.items[albums].max[0];
  const holder = sb.planks.find((p) => p.id === sb.items[albums].plank);
  check('shelf: an item dragged in "size" mode is resized, its plank still under it, shelf feasible',
    job3?.params?.item_sizes?.[0]?.startsWith(`#${albums}.x=`) && wider >= 1 && sb.items[albums].min[0] === sa.items[albums].min[0] &&
    holder.center[0] + holder.size[0] / 2 >= sb.items[albums].max[0] - 1e-6 && job3.figures.feasible === true,
    `${job3?.params?.item_sizes}: ${wider.toFixed(1)} mm wider; ${await page.textContent(`${panel} .edit-status`)}`);
  await page.selectOption(`${panel} [name=drag]`, 'move');
  // A spec edited after all this: no shelf, cut list, variations or downloads of the old one.
  const spec = JSON.parse(await page.inputValue(`${panel} textarea[name=spec]`));
  spec.items[0].max[2] += 20;
  await page.fill(`${panel} textarea[name=spec]`, JSON.stringify(spec));
  await page.dispatchEvent(`${panel} textarea[name=spec]`, 'change');
  const v = await shown(env, panel);
  const left = await page.evaluate((sel) => ({ rows: document.querySelectorAll(`${sel} table.cutlist tr`).length, strip: document.querySelectorAll(`${sel} .variations img`).length,
    planks: document.querySelector(`${sel} canvas.scene`).dataset.planks }), panel);
  check('shelf: an edited spec clears the last shelf, its cut list, variations and downloads',
    left.rows === 0 && left.strip === 0 && left.planks === '0' && v.files === 0 && v.figures === 0 && v.job === '', `${JSON.stringify(left)}, ${v.files} downloads: ${v.status}`);
  // Synthesised again, so that the layout checks see the strip, the cut list and the downloads.
  await page.click(`${panel} .load-example`);
  await runAndWait(env, panel, '.run', 'canvas.scene');
}

// An Algodoo .phn uploaded: before "Make parts" the 2D canvas shows it moving, from a short
// simulation whose frames are those `fabsynth mechanism` simulates for the same scene.
async function mechanismPreview(env, panel) {
  const { page, check } = env;
  const c2 = `${panel} canvas.scene2d`;
  // Make parts of the example, and a .phn uploaded while it runs: its parts are never shown.
  await page.click(`${panel} .load-example`);
  await page.click(`${panel} .run`);
  await page.setInputFiles(`${panel} input[type=file]`, path.join(env.root, 'examples/mechanism/fourbar.phn'));
  const late = await page.waitForFunction((sel) => document.querySelector(sel).dataset.state !== 'running', `${panel} canvas.scene`, { timeout: 240000 })
    .then(() => page.getAttribute(`${panel} canvas.scene`, 'data-state'));
  const lv = await shown(env, panel);
  check('mechanism: parts of a scene replaced while they were made are not shown', late === 'stale' &&
    (await page.getAttribute(`${panel} canvas.scene`, 'data-parts')) === null && lv.files === 0 && lv.figures === 0, `${late}: ${lv.status}`);
  await page.waitForFunction((sel) => ['done', 'failed'].includes(document.querySelector(sel).dataset.previewState), c2, { timeout: 60000 });
  const ds = await page.evaluate((sel) => ({ ...document.querySelector(sel).dataset }), c2);
  const status = await page.textContent(`${panel} .preview-status`);
  const noParts = await page.getAttribute(`${panel} canvas.scene`, 'data-parts');
  const v = await shown(env, panel);
  check('mechanism: a new scene clears the last run\'s status, figures and downloads', v.figures === 0 && v.files === 0 && v.job === '' && !/bad\.json/.test(v.status), v.status);
  check('mechanism: an uploaded .phn is previewed before Make parts (a few seconds simulated)',
    ds.previewState === 'done' && Number(ds.previewParts) >= 3 && Number(ds.previewFrames) >= 60 && Number(ds.previewSeconds) >= 1 && Number(ds.previewSeconds) <= 3.05 && noParts === null,
    `${status}; ${ds.previewFrames} frames`);
  const cov = await coverage(env, c2);
  const hash = () => page.evaluate((sel) => { const c = document.querySelector(sel); return [c.dataset.previewFrame, c.toDataURL().length + ':' + c.toDataURL().slice(-200)]; }, c2);
  const [f0, h0] = await hash();
  await page.waitForTimeout(500);
  const [f1, h1] = await hash();
  check('mechanism: the preview is drawn and moves', cov > 0.01 && f0 !== f1 && h0 !== h1, `coverage ${cov.toFixed(3)}, frame ${f0} → ${f1}`);
  // The same motion as the pipeline's: frames.json of `fabsynth mechanism fourbar.phn`.
  const out = path.join(env.tmp, 'mechanism-phn');
  cli(env, ['mechanism', 'examples/mechanism/fourbar.phn', '-o', out, '--fit', '150', '--quiet', '--no-verify']);
  const frames = JSON.parse(fs.readFileSync(path.join(out, 'frames.json')));
  const id = await page.evaluate(() => fetch('/api/jobs').then((r) => r.json()).then((j) => j.jobs.filter((x) => x.pipeline === 'mechanism-preview').pop()?.id));
  const prev = id ? await (await fetch(`${env.base}/api/jobs/${id}/files/preview.json`)).json() : { parts: [], frames: [] };
  const names = prev.parts.map((p) => p.name);
  let worst = 0, compared = 0;
  for (let k = 0; k < Math.min(prev.frames.length, frames.frames.length); k += 10)
    frames.parts.forEach((n, j) => {
      const i = names.indexOf(n);
      if (i < 0) { worst = Infinity; return; }
      const [x, y] = prev.frames[k].pose[i], [x2, y2] = frames.frames[k].pose[j];
      worst = Math.max(worst, Math.hypot(x - x2, y - y2));
      ++compared;
    });
  check('mechanism: the preview moves as Make parts simulates (poses equal the CLI\'s frames.json)', compared > 20 && worst < 0.01,
    `${compared} poses compared, largest difference ${worst.toFixed(4)} mm`);
}

// A bundled printer profile picked from the menu: its values fill the fields, the G-code equals
// the CLI's with --config of the same .ini, and both extruders show in their colours in 3D.
async function sliceBundledProfile(env, panel) {
  const { page, check } = env;
  const options = await page.$$eval(`${panel} [name=bundled] option`, (os) => os.map((o) => o.value).filter(Boolean));
  check('slice: bundled printer profiles offered (a generic 0.4 mm and a two-extruder one)',
    options.includes('slice/generic_0.4mm.ini') && options.includes('slice/dual_extruder_0.4mm.ini'), options.join(' '));
  await page.selectOption(`${panel} [name=bundled]`, 'slice/dual_extruder_0.4mm.ini');
  await page.waitForFunction((sel) => document.querySelector(sel).textContent.includes('dual_extruder_0.4mm.ini'), `${panel} .profile-name`);
  const fields = await page.evaluate((sel) => ['layer_height', 'perimeters', 'fill_density', 'filament_density'].map((k) => document.querySelector(`${sel} [name=${k}]`).value), panel);
  check('slice: a bundled profile fills the fields', fields.join() === '0.2,2,20%,1.24', fields.join());
  const state = await runAndWait(env, panel, '.run', 'canvas.layers', 120000);
  const out = path.join(env.tmp, 'bundled.gcode');
  cli(env, ['slice', 'examples/slice/dual_checker_a.stl:1', 'examples/slice/dual_checker_b.stl:2', '-o', out, '--config', 'examples/slice/dual_extruder_0.4mm.ini',
    '--set', 'layer_height=0.2', '--set', 'fill_density=20%', '--set', 'perimeters=2',
    '--set', 'filament_diameter=1.75', '--set', 'filament_density=1.24', '--quiet']);
  const a = normaliseGcode(await download(env, panel, 'out.gcode')), b = normaliseGcode(fs.readFileSync(out));
  check('slice: the bundled profile reaches the slicer (G-code equals the CLI\'s with --config)', state === 'done' && a === b && /extruder_offset = 0x0,35x0/.test(b),
    `${state}, ${a.length} vs ${b.length} chars`);
  const { TOOL_COLORS } = await page.evaluate(() => import('/tabs/slice.js').then((m) => ({ TOOL_COLORS: m.TOOL_COLORS })));
  const [t1, t2] = await colourCounts(env, `${panel} canvas.preview`, TOOL_COLORS.slice(0, 2));
  check('slice: with the two-extruder profile, the 3D preview shows both extruders\' colours', t1 > 300 && t2 > 300, `${t1} px, ${t2} px`);
  await page.selectOption(`${panel} [name=bundled]`, '');
  for (const [k, v] of [['layer_height', '0.2'], ['fill_density', '20%'], ['perimeters', '2'], ['filament_density', '1.24']]) await page.fill(`${panel} [name=${k}]`, v);
  // The settings changed after that run: its G-code, summary and downloads are gone.
  const v = await shown(env, panel);
  const segs = await page.getAttribute(`${panel} canvas.preview`, 'data-segments');
  const summary = await page.textContent(`${panel} .slice-summary`);
  check('slice: a changed setting clears the last G-code, its preview, summary and downloads', v.files === 0 && v.figures === 0 && v.job === '' && segs === null && summary === '',
    `${v.files} downloads, ${segs} segments: ${v.status}`);
}

// Job state that tells the truth (issue 24), on the topopt tab whose jobs take a second.
async function topoptHonestState(env, panel, good) {
  const { page, check } = env;
  // The compliance curve falls from the top left (the first iteration has the highest).
  const firstY = await page.evaluate((sel) => {
    const c = document.querySelector(sel), d = c.getContext('2d').getImageData(8, 0, 3, c.height).data;
    for (let y = 0; y < c.height; ++y) { const i = 4 * 3 * y; if (d[i + 2] > 150 && d[i] < 120) return y; }
    return -1;
  }, `${panel} canvas.history`);
  check('topopt: compliance curve starts at the top (not upside down)', firstY >= 0 && firstY < 40, `first point at y ${firstY}`);

  // A failed run after a good one: nothing of the good one stays on screen.
  const good0 = await shown(env, panel);
  await setProblem(env, panel, { ...good, volfrac: 1.5 });
  const state = await runAndWait(env, panel, '.run', 'canvas.domain');
  const after = await shown(env, panel);
  check('topopt: volfrac 1.5 is refused, not run as 0.9', state === 'failed', after.status);
  check('topopt: the error is in the user\'s words', /volume fraction must be in \(0, 1\], got 1\.5/.test(after.status) && !/problem\.json|--/.test(after.status), after.status);
  check('topopt: a failed run shows no figures, pictures or downloads of the last one',
    good0.figures > 0 && good0.files > 0 && after.figures === 0 && after.pictures === 0 && after.files === 0 && after.job === '',
    `before ${good0.figures}/${good0.pictures}/${good0.files}, after ${after.figures}/${after.pictures}/${after.files}`);
  const cov = await coverage(env, `${panel} canvas.domain`);
  check('topopt: a failed run leaves no density drawn', cov < 0.05, `coverage ${cov.toFixed(3)}`);
  check('topopt: progress bar reset after the failure', after.bar === '0px' || after.bar === '0%' || after.bar === '0', after.bar);

  // A broken JSON edit is refused, not replaced by the last valid problem.
  const jobsBefore = (await (await fetch(env.base + '/api/jobs')).json()).jobs.length;
  await setProblem(env, panel, '{"domain": {"width": 60,');
  await page.click(`${panel} .run`);
  await page.waitForTimeout(300);
  const jobsAfter = (await (await fetch(env.base + '/api/jobs')).json()).jobs.length;
  const broken = await shown(env, panel);
  check('topopt: Run with broken problem JSON starts no job and says why', jobsAfter === jobsBefore && /problem JSON/.test(broken.status), broken.status);

  // Resizing keeps supports and loads where they were relative to the domain.
  await setProblem(env, panel, good);
  const rel = (p) => [...(p.loads || []), ...(p.supports || [])].filter((x) => x.point).map((x) => [x.point[0] / p.domain.width, x.point[1] / p.domain.height]);
  const before = rel(good);
  await page.fill(`${panel} [name=width]`, String(good.domain.width * 2));
  await page.dispatchEvent(`${panel} [name=width]`, 'change');
  await page.fill(`${panel} [name=height]`, String(good.domain.height * 2));
  await page.dispatchEvent(`${panel} [name=height]`, 'change');
  const resized = JSON.parse(await page.inputValue(`${panel} textarea[name=problem]`));
  const now = rel(resized);
  const same = before.length > 0 && before.length === now.length && before.every((b, k) => Math.abs(b[0] - now[k][0]) < 0.02 && Math.abs(b[1] - now[k][1]) < 0.05);
  check('topopt: resizing the domain keeps loads and supports where the user put them', same && resized.domain.width === good.domain.width * 2,
    `${JSON.stringify(before)} → ${JSON.stringify(now)}`);

  // Cancel stops a long job (1000 iterations on 240x80 elements) and the tab says so.
  await setProblem(env, panel, { ...good, domain: { width: 240, height: 80 }, max_iter: 1000, tol: 1e-9 });
  await page.click(`${panel} .run`);
  await page.waitForFunction((sel) => /\bit \d+/.test(document.querySelector(`${sel} .job-status`).textContent), panel, { timeout: 30000 });
  const live = await page.waitForFunction((sel) => Number(document.querySelector(sel).dataset.live) >= 5, `${panel} canvas.domain`, { timeout: 20000 })
    .then(() => page.getAttribute(`${panel} canvas.domain`, 'data-live'), () => null);
  const liveCov = await coverage(env, `${panel} canvas.domain`);
  check('topopt: the densities are drawn live from the job\'s preview while it runs', Number(live) >= 5 && liveCov > 0.2, `iteration ${live}, coverage ${liveCov.toFixed(3)}`);
  const liveHist = await coverage(env, `${panel} canvas.history`);
  check('topopt: the compliance curve is drawn while the job runs', liveHist > 0.005, `coverage ${liveHist.toFixed(4)}`);
  const running = await shown(env, panel);
  const t0 = Date.now();
  if (running.cancel) await page.click(`${panel} .jobview .cancel`);
  // (without a Cancel button the long job runs on: the checks below fail, the scenarios go on)
  await page.waitForFunction((sel) => document.querySelector(sel).dataset.state !== 'running', `${panel} canvas.domain`, { timeout: 10000 })
    .catch(() => fetch(env.base + `/api/jobs/${running.job || ''}`).catch(() => null));
  const cancelled = await shown(env, panel);
  const jobs = (await (await fetch(env.base + '/api/jobs')).json()).jobs;
  check('topopt: Cancel stops a long job within 2 s', running.cancel && Date.now() - t0 < 2000 && jobs[jobs.length - 1].status === 'cancelled',
    `${Date.now() - t0} ms, server says ${jobs[jobs.length - 1].status}`);
  if (jobs[jobs.length - 1].status === 'running') {  // stop it for the next scenario
    const session = await (await fetch(env.base + '/api/session')).json();
    await fetch(env.base + `/api/jobs/${jobs[jobs.length - 1].id}/cancel`, { method: 'POST', headers: { 'X-CSRF-Token': session.csrf } });
    await page.waitForFunction((sel) => document.querySelector(sel).dataset.state !== 'running', `${panel} canvas.domain`, { timeout: 10000 });
  }
  check('topopt: the tab says the job was cancelled', /^cancelled after \d+:\d\d$/.test(cancelled.status) && cancelled.figures === 0 && !cancelled.cancel, cancelled.status);

  // The elapsed time ticks while the job reports nothing for 10 s (its updates held back).
  await setProblem(env, panel, good);
  let holdUntil = 0;
  const hold = async (route) => {
    const wait = holdUntil - Date.now();
    if (wait > 0) await new Promise((r) => setTimeout(r, wait));
    route.continue().catch(() => {});
  };
  await page.route('**/api/jobs/**', hold);
  holdUntil = Date.now() + 10000;
  await page.click(`${panel} .run`);
  await page.waitForTimeout(1500);
  const early = await shown(env, panel);
  await page.waitForTimeout(7000);
  const late = await shown(env, panel);
  check('topopt: elapsed time moves while the job reports no progress for 10 s', late.elapsed - early.elapsed >= 6 && late.status !== early.status,
    `${early.status} → ${late.status}`);
  const done = await page.waitForFunction((sel) => document.querySelector(sel).dataset.state !== 'running', `${panel} canvas.domain`, { timeout: 30000 })
    .then(() => page.getAttribute(`${panel} canvas.domain`, 'data-state'));
  await page.unroute('**/api/jobs/**', hold);
  check('topopt: the held job still ends done', done === 'done', done);
}

// Time as h:mm and filament per extruder in m and g (1.75 mm, 1.24 g/cm³), from the CLI's report.
async function sliceReadable(env, panel, fig) {
  const { page, check } = env;
  const time = (await page.textContent(`${panel} .slice-summary .print-time`)).trim();
  const m = Math.round(fig.print_time_s / 60);
  const want = `${Math.floor(m / 60)}:${String(m % 60).padStart(2, '0')}`;
  check('slice: print time shown as h:mm', time === want, `${time} for ${fig.print_time_s} s`);
  check('slice: raw print_time_s not shown', !/print_time_s/.test(await page.textContent(panel)));
  const rows = await page.$$eval(`${panel} .slice-summary tr[data-extruder]`, (trs) => trs.map((tr) => ({
    t: Number(tr.dataset.extruder), m: parseFloat(tr.querySelector('.metres').textContent), g: parseFloat(tr.querySelector('.grams').textContent) })));
  const used = fig.filament_mm.map((mm, t) => [t + 1, mm]).filter(([, mm]) => mm > 0);
  const ok = used.length === 2 && rows.length === used.length && used.every(([t, mm], k) => rows[k].t === t &&
    Math.abs(rows[k].m - mm / 1000) < 0.006 && Math.abs(rows[k].g - (mm * Math.PI * 0.875 ** 2 * 1.24) / 1000) < 0.06);
  check('slice: filament per extruder in m and g', ok, JSON.stringify(rows) + ' vs mm ' + JSON.stringify(fig.filament_mm));
}

// Pixels of a canvas within a small distance of each colour (hex), counted in the page.
async function colourCounts(env, selector, colours) {
  return env.page.evaluate(([sel, cols]) => {
    const src = document.querySelector(sel);
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const rgb = cols.map((h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16)));
    const n = rgb.map(() => 0);
    for (let i = 0; i < d.length; i += 4)
      rgb.forEach((c, k) => { if (Math.abs(d[i] - c[0]) + Math.abs(d[i + 1] - c[1]) + Math.abs(d[i + 2] - c[2]) < 30) ++n[k]; });
    return n;
  }, [selector, colours]);
}

// The 3D G-code preview: both extruders in their own colours, a layer range, colour by role.
async function slicePreview(env, panel) {
  const { page, check } = env;
  const { TOOL_COLORS } = await page.evaluate(() => import('/tabs/slice.js').then((m) => ({ TOOL_COLORS: m.TOOL_COLORS })));
  const two = TOOL_COLORS.slice(0, 2);
  const segs = Number(await page.getAttribute(`${panel} canvas.preview`, 'data-segments'));
  check('slice: 3D preview built from the G-code', segs > 1000, `${segs} segments`);
  const [a, b] = await colourCounts(env, `${panel} canvas.preview`, two);
  check('slice: 3D preview shows both extruders\' colours', a > 300 && b > 300, `extruder 1: ${a} px, extruder 2: ${b} px of ${two}`);
  const [a2, b2] = await colourCounts(env, `${panel} canvas.layers`, two);
  check('slice: 2D layer shows the second extruder in its own colour', a2 > 300 && b2 > 300, `${a2} px, ${b2} px`);
  const all = await coverage(env, `${panel} canvas.preview`);
  await page.fill(`${panel} [name=layer]`, '0');
  await page.dispatchEvent(`${panel} [name=layer]`, 'input');
  const one = await coverage(env, `${panel} canvas.preview`);
  const range = await page.getAttribute(`${panel} canvas.preview`, 'data-range');
  check('slice: layer range 1..1 draws less than all layers', range === '0-0' && one > 0.001 && one < all * 0.8, `${range}: coverage ${one.toFixed(3)} vs ${all.toFixed(3)}`);
  const last = await page.getAttribute(`${panel} [name=layer]`, 'max');
  await page.fill(`${panel} [name=layer]`, last);
  await page.dispatchEvent(`${panel} [name=layer]`, 'input');
  await page.selectOption(`${panel} [name=color_by]`, 'role');
  const [ext] = await colourCounts(env, `${panel} canvas.preview`, ['#e8731c']);
  const [a3, b3] = await colourCounts(env, `${panel} canvas.preview`, two);
  check('slice: colour by feature type shows the external perimeter colour', ext > 300 && a3 + b3 < (a + b) / 4, `${ext} px; extruder colours ${a3 + b3} px`);
  await page.selectOption(`${panel} [name=color_by]`, 'extruder');
}

// Every tab at a phone's width and a wide screen: each visible control inside the window and
// the topmost element at its centre (usable), no sideways scrolling, results wide enough.
export async function layoutChecks(env, tabs) {
  const { page, check, outDir } = env;
  for (const [width, minView] of [[390, 300], [1440, 700]]) {
    await page.setViewportSize({ width, height: width < 500 ? 844 : 900 });
    for (const name of tabs) {
      await page.click(`nav button[data-tab="${name}"]`);
      const panel = `section.panel[data-tab="${name}"]`;
      const r = await page.evaluate(async (sel) => {
        const W = document.documentElement.clientWidth, bad = [];
        const controls = [...document.querySelectorAll(`nav button, ${sel} .controls :is(input, select, button, textarea), ${sel} .view :is(input, select, button, a)`)]
          .filter((e) => e.offsetParent !== null);
        for (const e of controls) {
          e.scrollIntoView({ block: 'center', inline: 'nearest' });
          const b = e.getBoundingClientRect();
          const top = document.elementFromPoint(b.left + b.width / 2, b.top + b.height / 2);
          const what = e.name || e.className || e.textContent.trim().slice(0, 20) || e.tagName;
          const x0 = b.left + window.scrollX, x1 = b.right + window.scrollX;  // in the page, not the scrolled window
          if (x0 < -0.5 || x1 > W + 0.5 || b.width < 8) bad.push(`${what} at ${Math.round(x0)}..${Math.round(x1)}`);
          else if (!(top === e || e.contains(top) || top?.control === e || top?.contains?.(e) && top.tagName === 'LABEL')) bad.push(`${what} covered by ${top?.tagName}`);
        }
        window.scrollTo(0, 0);
        const view = document.querySelector(`${sel} .view`);
        return { W, n: controls.length, bad, scroll: document.documentElement.scrollWidth, view: view ? view.getBoundingClientRect().width : 0 };
      }, panel);
      check(`layout ${width}px: ${name}: every control inside the window and usable`, r.n > 3 && r.bad.length === 0,
        `${r.n} controls${r.bad.length ? '; ' + r.bad.slice(0, 4).join(', ') : ''}`);
      check(`layout ${width}px: ${name}: no sideways scrolling, results ${Math.round(r.view)} px wide`, r.scroll <= r.W + 1 && r.view >= minView,
        `page ${r.scroll} px in ${r.W} px`);
      await page.screenshot({ path: path.join(outDir, `layout-${width}-${name}.png`), fullPage: true });
    }
  }
  await page.setViewportSize({ width: 1280, height: 860 });
}

// Single supports and loads edited in the list: the left roller deleted, a pin clicked in at
// (0, 0), then the load turned 90° (down → +x): the problem sent and the densities change.
async function topoptLoadTurned(env, panel) {
  const { page, check } = env;
  await page.click(`${panel} .load-example`);
  const problem = async () => JSON.parse(await page.inputValue(`${panel} textarea[name=problem]`));
  const p0 = await problem();
  await page.click(`${panel} .items .support[data-k="0"] .delete`);
  const p1 = await problem();
  check('topopt: one support deleted on its own', p1.supports.length === p0.supports.length - 1 && JSON.stringify(p1.supports[0]) === JSON.stringify(p0.supports[1]),
    JSON.stringify(p1.supports));
  await page.selectOption(`${panel} [name=tool]`, 'xy');
  const at = await page.evaluate((sel) => {  // domain (0, 0): 24 px padding, 60 x 20 mm on 900 x 340 px
    const c = document.querySelector(sel), r = c.getBoundingClientRect(), s = Math.min(852 / 60, 292 / 20);
    return { x: r.left + (24 * r.width) / c.width, y: r.top + ((24 + 20 * s) * r.height) / c.height };
  }, `${panel} canvas.domain`);
  await page.mouse.click(at.x, at.y);
  const p2 = await problem();
  check('topopt: a pin added where clicked', p2.supports.length === 2 && p2.supports[1].fix === 'xy' && p2.supports[1].point.join() === '0,0', JSON.stringify(p2.supports));
  const run = async () => {
    const state = await runAndWait(env, panel, '.run', 'canvas.domain');
    const id = await page.getAttribute(`${panel} .jobview`, 'data-job');
    const job = await (await fetch(`${env.base}/api/jobs/${id}`)).json();
    const result = await (await fetch(`${env.base}/api/jobs/${id}/files/result.json`)).json();
    return { state, job, result };
  };
  const a = await run();
  const angle = `${panel} .items .load[data-k="0"] [name=angle]`;
  const before = await page.inputValue(angle);
  await page.fill(angle, String(Number(before) + 90));
  await page.dispatchEvent(angle, 'change');
  const b = await run();
  const fa = a.job.params?.problem?.loads?.[0]?.force, fb = b.job.params?.problem?.loads?.[0]?.force;
  check('topopt: a load turned 90° changes the problem sent', before === '-90' && JSON.stringify(fa) === '[0,-1]' && JSON.stringify(fb) === '[1,0]',
    `${before}°: ${JSON.stringify(fa)} → ${JSON.stringify(fb)}`);
  const da = a.result.densities || [], db = b.result.densities || [];
  const diff = da.length === db.length && da.length ? da.reduce((s, v, k) => s + Math.abs(v - db[k]), 0) / da.length : 0;
  check('topopt: the turned load changes the result', a.state === 'done' && b.state === 'done' && diff > 0.05,
    `${a.state}/${b.state}, mean density change ${diff.toFixed(3)}, compliance ${a.job.figures?.compliance} → ${b.job.figures?.compliance}`);
}

// Kerf and thickness reach the command (the cut plan equals the CLI's with --kerf 3 --thickness 12);
// boards needed, usage and waste of the picked suggestion agree with the CLI's report; the cut
// plan is drawn with lines in screen pixels, the board outline and every part's name.
async function furnitureKerfThickness(env, panel) {
  const { page, check } = env;
  await page.fill(`${panel} [name=kerf]`, '3');
  await page.fill(`${panel} [name=thickness]`, '12');
  const state = await runAndWait(env, panel, '.run', '.thumbs', 240000);
  check('furniture: job with kerf 3 mm, thickness 12 mm done', state === 'done', await page.textContent(`${panel} .job-status`));
  await page.click(`${panel} .thumbs .thumb[data-k="2"]`);
  await page.waitForSelector(`${panel} .choice .cutplan svg`);
  const out = path.join(env.tmp, 'furniture-kerf');
  cli(env, ['furniture', 'examples/furniture/bookshelf.json', '-o', out, '--board', '2500x1250', '--suggestions', '4', '--rounds', '2',
    '--explorations', '2', '--iterations', '2', '--resolution', '5', '--kerf', '3', '--thickness', '12', '--quiet']);
  const href = await page.getAttribute(`${panel} .choice .files a[download="cut_2.svg"]`, 'href');
  const a = href ? await fetchBytes(env, href.replace('?download=1', '')) : Buffer.alloc(0), b = fs.readFileSync(path.join(out, 'cut_2.svg'));
  const plain = fs.readFileSync(path.join(env.tmp, 'furniture', 'cut_2.svg'));
  check('furniture: kerf and thickness reach the command (cut_2.svg equals the CLI\'s, differs from the plain run)', Buffer.compare(a, b) === 0 && Buffer.compare(b, plain) !== 0,
    `${a.length} vs ${b.length} bytes, plain ${plain.length}`);
  const report = JSON.parse(fs.readFileSync(path.join(out, 'report.json')));
  const d = report.designs.find((x) => x.suggestion === 2);
  const shownFig = await page.evaluate((sel) => ({
    boards: document.querySelector(`${sel} .choice .boards-needed`)?.textContent,
    usage: document.querySelector(`${sel} .choice .usage`)?.textContent,
    waste: document.querySelector(`${sel} .choice .waste`)?.textContent,
  }), panel);
  const boards = new Set(d.parts.map((p) => p.board)).size;
  check('furniture: boards needed, usage and waste of suggestion 2 agree with the CLI',
    shownFig.boards === String(boards) && shownFig.usage === `${(100 * d.usage).toFixed(1)} %` && shownFig.waste === `${(100 * (1 - d.usage)).toFixed(1)} %`,
    `${JSON.stringify(shownFig)} vs ${boards} boards, usage ${d.usage}`);
  const plan = await page.evaluate((sel) => {
    const svg = document.querySelector(`${sel} .choice .cutplan svg`);
    const path = svg.querySelector('path[id]'), rect = svg.querySelector('rect');
    const scale = svg.getBoundingClientRect().width / svg.viewBox.baseVal.width;  // px per mm
    const px = (e) => parseFloat(getComputedStyle(e).strokeWidth) * (getComputedStyle(e).vectorEffect === 'non-scaling-stroke' ? 1 : scale);
    return { width: svg.getBoundingClientRect().width, path: px(path), rect: rect ? px(rect) : 0,
      names: [...svg.querySelectorAll('text')].filter((t) => t.getBoundingClientRect().height >= 7).map((t) => t.textContent) };
  }, panel);
  const names = d.parts.map((p) => p.name);
  check('furniture: cut plan readable (cut lines >= 1 screen px, board outline, every part named)',
    plan.width > 300 && plan.path >= 1 && plan.rect >= 1 && names.every((n) => plan.names.includes(n)),
    `${Math.round(plan.width)} px wide, lines ${plan.path} px, outline ${plan.rect} px, names ${plan.names.join(',')}`);
  await page.fill(`${panel} [name=kerf]`, '0');
  await page.fill(`${panel} [name=thickness]`, '');
}

// The design edited in the page (width's upper bound 1000 → 1100 in the JSON), optimised, then
// restarted from suggestion 2: the restarted job gets the edited design with suggestion 2's values.
async function furnitureRestart(env, panel) {
  const { page, check } = env;
  await page.click(`${panel} .design-json summary`);
  const design = JSON.parse(await page.inputValue(`${panel} textarea[name=design]`));
  design.parameters.find((p) => p.name === 'width').max = 1100;
  await page.fill(`${panel} textarea[name=design]`, JSON.stringify(design));
  await page.dispatchEvent(`${panel} textarea[name=design]`, 'change');
  const slider = await page.getAttribute(`${panel} .params fieldset[data-k="0"] [name=value]`, 'max');
  check('furniture: a bound edited in the design JSON shows on its slider', slider === '1100', `max ${slider}`);
  const state = await runAndWait(env, panel, '.run', '.thumbs', 240000);
  const id1 = await page.getAttribute(`${panel} .jobview`, 'data-job');
  const job1 = await (await fetch(`${env.base}/api/jobs/${id1}`)).json();
  const d2 = (job1.figures.designs || []).find((d) => d.suggestion === 2);
  check('furniture: edited design optimised', state === 'done' && job1.params?.design?.parameters?.[0]?.max === 1100 && !!d2, state);
  if (!d2) return;
  await page.click(`${panel} .thumbs .thumb[data-k="2"]`);
  await page.click(`${panel} .choice .restart`);
  await page.waitForFunction(([sel, old]) => {
    const v = document.querySelector(`${sel} .jobview`), t = document.querySelector(`${sel} .thumbs`);
    return v.dataset.job && v.dataset.job !== old && t.dataset.state !== 'running';
  }, [panel, id1], { timeout: 240000 });
  const id2 = await page.getAttribute(`${panel} .jobview`, 'data-job');
  const job2 = await (await fetch(`${env.base}/api/jobs/${id2}`)).json();
  const sent = Object.fromEntries((job2.params?.design?.parameters || []).map((p) => [p.name, p]));
  const same = Object.entries(d2.parameters).every(([n, v]) => sent[n] && Math.abs(sent[n].value - Math.min(sent[n].max, Math.max(sent[n].min, v))) < 1e-6);
  check('furniture: restarted from suggestion 2 (its values, the edited bounds)', job2.status === 'done' && same && sent.width?.max === 1100,
    `${job2.status}: sent ${JSON.stringify(Object.fromEntries(Object.entries(sent).map(([n, p]) => [n, p.value])))} vs ${JSON.stringify(d2.parameters)}`);
  const start = Number(await page.inputValue(`${panel} .params fieldset[data-k="0"] [name=value]`));
  check('furniture: the sliders show the suggestion restarted from', Math.abs(start - sent.width.value) < 1, `width ${start}`);
}

// A void region dragged across the MBB beam's middle: sent as "passive", and the result has no
// material there (where the plain example had some).
async function topoptVoidRegion(env, panel) {
  const { page, check } = env;
  const plainId = await page.getAttribute(`${panel} .jobview`, 'data-job');
  const plain = await (await fetch(`${env.base}/api/jobs/${plainId}/files/result.json`)).json();
  await page.click(`${panel} .load-example`);
  await page.selectOption(`${panel} [name=tool]`, 'void');
  const at = (X, Y) => page.evaluate(([sel, X, Y]) => {  // domain mm → client px, 60 x 20 mm on 900 x 340 px, 24 px padding
    const c = document.querySelector(sel), r = c.getBoundingClientRect(), s = Math.min(852 / 60, 292 / 20);
    return { x: r.left + ((24 + X * s) * r.width) / c.width, y: r.top + ((24 + (20 - Y) * s) * r.height) / c.height };
  }, [`${panel} canvas.domain`, X, Y]);
  const a = await at(24, 14), b = await at(36, 6);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  for (let k = 1; k <= 4; ++k) await page.mouse.move(a.x + ((b.x - a.x) * k) / 4, a.y + ((b.y - a.y) * k) / 4);
  await page.mouse.up();
  const sent = JSON.parse(await page.inputValue(`${panel} textarea[name=problem]`)).passive;
  check('topopt: a dragged void region goes into the problem', JSON.stringify(sent) === '[{"type":"void","rect":[[24,6],[36,14]]}]', JSON.stringify(sent));
  const state = await runAndWait(env, panel, '.run', 'canvas.domain');
  const id = await page.getAttribute(`${panel} .jobview`, 'data-job');
  const r = await (await fetch(`${env.base}/api/jobs/${id}/files/result.json`)).json();
  const inside = (res) => {
    let max = 0;
    for (let j = 6; j < 14; ++j) for (let i = 24; i < 36; ++i) max = Math.max(max, res.densities[j * res.nelx + i]);
    return max;
  };
  check('topopt: no material in the void region (the plain beam had some)', state === 'done' && inside(r) < 0.05 && inside(plain) > 0.5,
    `${state}: max density inside ${inside(r).toFixed(3)}, plain ${inside(plain).toFixed(3)}`);
  await page.selectOption(`${panel} [name=tool]`, 'x');
}

// A PrusaSlicer .ini uploaded: its values show in the fields, and the G-code equals the CLI's
// with --config and the same --set overrides.
async function sliceProfile(env, panel) {
  const { page, check } = env;
  const ini = path.join(env.tmp, 'profile.ini');
  fs.writeFileSync(ini, '# generated by PrusaSlicer 2.5.0\nlayer_height = 0.3\nperimeters = 3\nfill_density = 15%\nfill_pattern = rectilinear\nfilament_density = 1.27,1.27\n');
  await page.setInputFiles(`${panel} [name=profile]`, ini);
  await page.waitForFunction((sel) => document.querySelector(sel).textContent.includes('profile.ini'), `${panel} .profile-name`);
  const fields = await page.evaluate((sel) => ['layer_height', 'perimeters', 'fill_density', 'filament_density'].map((k) => document.querySelector(`${sel} [name=${k}]`).value), panel);
  check('slice: an uploaded .ini profile fills the fields', fields.join() === '0.3,3,15%,1.27', fields.join());
  const state = await runAndWait(env, panel, '.run', 'canvas.layers', 120000);
  const out = path.join(env.tmp, 'profile.gcode');
  cli(env, ['slice', 'examples/slice/dual_checker_a.stl:1', 'examples/slice/dual_checker_b.stl:2', '-o', out, '--config', ini,
    '--set', 'layer_height=0.3', '--set', 'fill_density=15%', '--set', 'perimeters=3',
    '--set', 'filament_diameter=1.75', '--set', 'filament_density=1.27', '--quiet']);
  const a = normaliseGcode(await download(env, panel, 'out.gcode')), b = normaliseGcode(fs.readFileSync(out));
  const rect = /fill_pattern = rectilinear/.test(b);
  check('slice: the profile reaches the slicer (G-code equals the CLI\'s with --config)', state === 'done' && a === b && rect,
    `${state}, ${a.length} vs ${b.length} chars, fill_pattern rectilinear in the G-code: ${rect}`);
  await page.setInputFiles(`${panel} [name=profile]`, []);
  await page.click(`${panel} .load-example`);
  for (const [k, v] of [['filament_density', '1.24']]) await page.fill(`${panel} [name=${k}]`, v);
}
