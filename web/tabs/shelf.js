// Shelf tab: items (blue) and avoid zones (red) as boxes in 3D — drag them to place them — then
// synthesise (with a strip of variations to browse); after that, drag an item or a plank
// (sideways or up/down; in "size" mode a drag resizes the item or changes the plank's length) and
// `shelf-edit` edits the shelf on screen with the rest following, topology and feasibility kept.
// Everything shown (figures, cut list, downloads) is of the shelf on screen; Undo goes back.
import { api, escapeHtml, fetchJson, fetchText, fileUrl, runJob } from '../api.js';
import { JobView } from '../jobview.js';
import { loadThree, View3D } from '../view3d.js';

const EXAMPLE = 'shelf/books_three_levels.json';

// A plank's length: its size along z (upright) or along the horizontal axis across its width.
const plankLength = (p) => (p.orientation === 'vertical' ? p.size[2] : p.size[p.width_axis === 'y' ? 0 : 1]);

// Shelf files are in mm with z up; the scene has y up: (x, y, z)_mm → (x, z, y).
const toScene = (v) => [v[0], v[2], v[1]];

export async function init(panel, pipeline) {
  panel.innerHTML = `
    <div class="controls">
      <div class="row"><button class="load-example">Load example</button>
        <label class="upload">spec <input type="file" accept=".json"></label></div>
      <label>variations <input type="number" name="variations" value="3" min="0" max="8"></label>
      <button class="primary run">Synthesise</button>
      <label>a drag <select name="drag"><option value="move">moves</option><option value="size">resizes items, lengthens planks</option></select></label>
      <p class="hint">Before synthesis drag items/zones to place them. After it, drag an item or a
        plank sideways or up/down: the shelf follows through <code>shelf-edit</code>. Drag empty space to turn the view.</p>
      <div class="edit-status job-status"></div>
      <button class="undo" disabled>Undo edit</button>
      <textarea name="spec" spellcheck="false"></textarea>
    </div>
    <div class="view">
      <canvas class="scene" width="900" height="560"></canvas>
      <div class="variations"></div>
      <div class="cutlist"></div>
    </div>`;
  const q = (s) => panel.querySelector(s);
  const canvas = q('canvas.scene');
  const view = new JobView(q('.view'), { words: [[/^spec\.json: /, 'spec: ']] });
  const THREE = await loadThree();
  if (!THREE) {
    canvas.replaceWith(Object.assign(document.createElement('div'), { className: 'notice', textContent: 'The 3D view needs three.js: run scripts/web-deps.sh (make web).' }));
    return;
  }
  const v3 = new View3D(THREE, canvas);
  let spec = null, shelf = null, edits = 0;
  // Undo: what was on screen before each edit or variation picked (shelf, the job and folder whose
  // figures and downloads were shown, cut list, status), restored whole so that downloads stay
  // those of the shelf shown.
  let shown = null;  // { job, under }: what view.finish shows
  const undoStack = [];
  const undoButton = q('.undo');
  const showJob = (s) => { shown = s; if (s) view.finish(s.job, { under: s.under }); };
  const snapshot = () => ({ shelf, shown, cutlist: q('.cutlist').innerHTML, status: q('.edit-status').textContent, edits,
    picked: q('.variations').dataset.picked });
  const editing = () => canvas.dataset.editState === 'running';  // Undo and picks wait for it
  undoButton.onclick = () => {
    if (editing()) return;
    const s = undoStack.pop();
    if (!s) return;
    ({ shelf, edits } = s);
    showJob(s.shown);
    markPicked(s.picked);
    q('.cutlist').innerHTML = s.cutlist;
    q('.edit-status').classList.remove('failed');
    q('.edit-status').textContent = s.status || 'edit undone: the synthesised shelf';
    canvas.dataset.edits = edits;
    canvas.dataset.undos = Number(canvas.dataset.undos || 0) + 1;
    undoButton.disabled = !undoStack.length;
    drawScene();
  };

  const specFromText = () => { spec = JSON.parse(q('[name=spec]').value); };
  const specToText = () => { q('[name=spec]').value = JSON.stringify(spec, null, 1); };

  function drawScene() {
    v3.clear();
    const items = shelf ? shelf.items : spec?.items || [];
    items.forEach((it, k) => v3.box(toScene(it.min), toScene(it.max), { color: 0x4a78c8, opacity: 0.55, userData: { draggable: true, kind: 'item', index: k } }));
    (shelf ? shelf.avoid || [] : spec?.avoid || []).forEach((z, k) =>
      v3.box(toScene(z.min), toScene(z.max), { color: 0xd04040, opacity: 0.3, userData: { draggable: !shelf, kind: 'avoid', index: k } }));
    if (shelf)
      for (const p of shelf.planks) {
        const half = p.size.map((s) => s / 2);
        const min = p.center.map((c, i) => c - half[i]), max = p.center.map((c, i) => c + half[i]);
        v3.box(toScene(min), toScene(max), { color: 0xc8a070, userData: { draggable: true, kind: 'plank', plank: p } });
      }
    drawRoom((shelf || spec)?.room);
    canvas.dataset.labels = items.map((it, k) => label(it, k)).join('|');
    canvas.dataset.planks = shelf ? shelf.planks.length : 0;
    canvas.dataset.meshes = v3.content.children.length;
    v3.render();
  }

  // Floor and back wall of the room (mm z = 0 and y = room min), faint, never picked.
  function drawRoom(room) {
    if (!room) return;
    const [x0, y0, z0] = room.min, [x1, y1] = room.max, t = 4;
    v3.box(toScene([x0, y0, z0 - t]), toScene([x1, y1, z0]), { color: 0xd8d2c4, opacity: 0.6, edges: false, userData: { kind: 'floor' } });
    v3.box(toScene([x0, y0 - t, z0]), toScene([x1, y0, room.max[2]]), { color: 0xe6e2da, opacity: 0.35, edges: false, userData: { kind: 'wall' } });
  }
  // Each item's name on a sprite above its box.
  function label(it, k) {
    const text = it.name || `item ${k + 1}`;
    const c = document.createElement('canvas');
    c.width = 256; c.height = 64;
    const g = c.getContext('2d');
    g.fillStyle = 'rgba(255,255,255,0.85)';
    g.fillRect(0, 0, c.width, c.height);
    g.fillStyle = '#1d3f7a';
    g.font = 'bold 34px sans-serif';
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    g.fillText(text, c.width / 2, c.height / 2, c.width - 8);
    const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c), depthTest: false }));
    const w = Math.max(120, Math.min(400, it.max[0] - it.min[0]));
    sprite.scale.set(w, w / 4, 1);
    sprite.position.set(...toScene([(it.min[0] + it.max[0]) / 2, (it.min[1] + it.max[1]) / 2, (it.min[2] + it.max[2]) / 2]));
    sprite.userData = { kind: 'label' };
    v3.content.add(sprite);
    return text;
  }
  function frameAll() {
    const room = (shelf || spec)?.room;
    const boxes = [...(shelf?.planks || []).map((p) => [p.center.map((c, i) => c - p.size[i] / 2), p.center.map((c, i) => c + p.size[i] / 2)]),
      ...((shelf || spec)?.items || []).map((i) => [i.min, i.max])];
    if (!boxes.length && room) boxes.push([room.min, room.max]);
    if (!boxes.length) return;
    const min = [0, 1, 2].map((a) => Math.min(...boxes.map((b) => b[0][a]))), max = [0, 1, 2].map((a) => Math.max(...boxes.map((b) => b[1][a])));
    const s0 = toScene(min), s1 = toScene(max);
    v3.fit(s0.map((v, i) => Math.min(v, s1[i])), s0.map((v, i) => Math.max(v, s1[i])));
  }

  // Dragging: items and zones move in x/z (mm) before synthesis; a plank moves along x or z
  // (whichever was dragged more) and is committed through shelf-edit on release.
  v3.onDragStart = (ev, hit) => {
    const ud = hit.object.userData;
    const start = v3.pointOnViewPlane(ev, hit.object.position.clone());
    const origin = hit.object.position.clone();
    if (!start) return null;
    const plank = ud.kind === 'plank' || (shelf && ud.kind === 'item');  // edits go along one axis: the one dragged most
    const axes = ['x', 'z'];
    const delta = { x: 0, z: 0 };
    return {
      move(e) {
        const p = v3.pointOnViewPlane(e, origin);
        if (!p) return;
        delta.x = Math.round(p.x - start.x);
        delta.z = Math.round(p.y - start.y);  // mm z is scene y
        if (plank) Math.abs(delta.x) > Math.abs(delta.z) ? (delta.z = 0) : (delta.x = 0);
        hit.object.position.set(origin.x + delta.x, origin.y + delta.z, origin.z);
      },
      async end() {
        if (!delta.x && !delta.z) return;
        const axis = delta.x ? 'x' : 'z', amount = axis === 'x' ? delta.x : delta.z;
        const size = q('[name=drag]').value === 'size';
        if (shelf && ud.kind === 'item') return editItem(ud.index, axis, amount, size);
        if (ud.kind !== 'plank') {
          const list = ud.kind === 'item' ? spec.items : spec.avoid;
          const b = list[ud.index];
          b.min[0] += delta.x; b.max[0] += delta.x; b.min[2] += delta.z; b.max[2] += delta.z;
          specToText();
          drawScene();
          return;
        }
        if (!size) return editPlank(ud.plank.id, axis, amount);
        // Lengthening: the drag along the plank's length (x for one along x or y, z for an upright).
        const p = ud.plank;
        const along = p.orientation === 'vertical' ? delta.z : delta.x;
        if (along) await editPlank(p.id, 'length', along);
      },
    };
  };

  // An edit is a shelf-edit job on the shelf on screen; once it is done, everything shown and
  // offered for download is of the edited shelf (its shelf.json, views.png, figures, cut list).
  let generation = 0;  // bumped when the shelf on screen is replaced: a late edit is dropped
  async function runEdit(params, running, describe) {
    if (editing()) {
      drawScene();  // one edit at a time: the dragged box goes back
      return;
    }
    const undo = snapshot();  // before this edit's status shows
    const gen = generation;
    const status = q('.edit-status');
    status.classList.remove('failed');
    status.textContent = running;
    canvas.dataset.editState = 'running';
    const before = shelf;
    try {
      const job = await runJob('shelf-edit', { shelf, ...params });
      if (job.status !== 'done') throw new Error(view.inUserWords(job.error || job.status));
      const [edited, csv] = await Promise.all([fetchJson(job, 'shelf.json'), fetchText(job, 'cutlist.csv')]);
      if (gen !== generation) return;  // synthesised again or another spec meanwhile
      shelf = edited;
      undoStack.push(undo);
      undoButton.disabled = false;
      edits += 1;
      showJob({ job, under: '' });
      showCutlist(csv);
      const f = job.figures;
      const moved = describe(before, shelf);
      status.textContent = `${moved.text}${f.reached ? '' : moved.amount === 0 ? ' (it cannot go that way without breaking the shelf)' : ' (stopped where the shelf would break)'}, ` +
        `${f.feasible ? 'feasible' : 'NOT feasible'} (${f.dynamic_constraints} dynamic constraints), ${f.stock_planks} stock planks`;
      canvas.dataset.moved = moved.amount;
      canvas.dataset.feasible = f.feasible;
      canvas.dataset.edits = edits;
      canvas.dataset.editState = 'done';
    } catch (e) {
      status.classList.add('failed');
      status.textContent = 'edit failed: ' + e.message;
      canvas.dataset.editState = 'failed';
    }
    drawScene();
  }

  function editPlank(id, axis, amount) {
    const k = { x: 0, y: 1, z: 2 }[axis];
    const value = (s) => { const p = s.planks.find((p) => p.id === id); return p ? (axis === 'length' ? plankLength(p) : p.center[k]) : 0; };
    const what = axis === 'length' ? 'length' : `along ${axis}`;
    return runEdit({ moves: [`${id}.${axis}=${amount}`] }, `moving plank ${id} by ${amount} mm ${what}…`, (a, b) => {
      const moved = Math.round(value(b) - value(a));
      return { amount: moved, text: axis === 'length' ? `plank ${id}: length changed ${moved} of ${amount} mm` : `plank ${id}: moved ${moved} of ${amount} mm along ${axis}` };
    });
  }

  function editItem(index, axis, amount, size) {
    const k = { x: 0, y: 1, z: 2 }[axis];
    const item = shelf.items[index], name = item.name || `item ${index + 1}`;
    const value = (s) => (size ? s.items[index].max[k] - s.items[index].min[k] : s.items[index].min[k]);
    return runEdit({ [size ? 'item_sizes' : 'item_moves']: [`#${index}.${axis}=${amount}`] },
      `${size ? 'resizing' : 'moving'} ${name} by ${amount} mm along ${axis}…`, (a, b) => {
        const moved = Math.round(value(b) - value(a));
        return { amount: moved, text: `${name}: ${size ? 'resized' : 'moved'} ${moved} of ${amount} mm along ${axis}` };
      });
  }

  // The strip: the synthesised shelf and each variation as its views.png; picking one shows it
  // (its shelf, figures, cut list and downloads) and can be undone.
  function showVariations(job) {
    const strip = q('.variations');
    const vars = (job.figures.variations || []).filter((v) => v && v.name);
    strip.dataset.count = vars.length;
    if (!vars.length) { strip.innerHTML = ''; return; }
    const entry = (under, label) => `<button class="variation" data-under="${escapeHtml(under)}">` +
      `<img src="${fileUrl(job, under + 'views.png')}" alt="${escapeHtml(label)}"><span>${escapeHtml(label)}</span></button>`;
    strip.innerHTML = '<h3>Variations</h3><div class="strip">' + entry('', 'synthesised') +
      vars.map((v) => entry(v.name + '/', `${v.name.split('/').pop()}: ${v.planks} planks, ${Math.round(v.wood_length_mm / 10) / 100} m`)).join('') + '</div>';
    markPicked('');
    for (const b of strip.querySelectorAll('.variation')) b.onclick = () => pickVariation(job, b.dataset.under, vars);
  }
  function markPicked(under) {
    const strip = q('.variations');
    if (under === undefined) delete strip.dataset.picked; else strip.dataset.picked = under;
    for (const b of strip.querySelectorAll('.variation')) b.classList.toggle('picked', b.dataset.under === under);
  }
  async function pickVariation(job, under, vars) {
    if (editing() || (q('.variations').dataset.picked === under && edits === 0)) return;
    const undo = snapshot();
    try {
      const [s, csv] = await Promise.all([fetchJson(job, under + 'shelf.json'), fetchText(job, under + 'cutlist.csv')]);
      const v = vars.find((x) => x.name + '/' === under);
      shelf = s;
      edits = 0;
      showJob({ job: v ? { ...job, figures: v } : job, under });
      showCutlist(csv);
      markPicked(under);
      undoStack.push(undo);
      undoButton.disabled = false;
      q('.edit-status').classList.remove('failed');
      q('.edit-status').textContent = under ? `showing variation ${under.slice(0, -1)}` : 'showing the synthesised shelf';
      canvas.dataset.feasible = (v || job.figures).stable;
      canvas.dataset.edits = edits;
      drawScene();
    } catch (e) {
      q('.edit-status').classList.add('failed');
      q('.edit-status').textContent = 'could not load the variation: ' + e.message;
    }
  }

  async function loadExample() {
    spec = await api('/api/examples/' + EXAMPLE);
    specToText();
    clear();
    frameAll();
    view.reset('example loaded: ' + EXAMPLE);
  }
  q('.load-example').onclick = loadExample;
  // A new spec: the shelf, cut list, variations and downloads of the last one go.
  q('[name=spec]').onchange = () => {
    try { specFromText(); clear(); frameAll(); view.reset('spec changed: synthesise again'); } catch (e) { view.fail('spec JSON: ' + e.message); }
  };
  q('input[type=file]').onchange = async (ev) => {
    const f = ev.target.files[0];
    if (!f) return;
    q('[name=spec]').value = await f.text();
    q('[name=spec]').onchange();
  };

  q('.run').onclick = async () => {
    try { specFromText(); } catch (e) { return view.fail('spec JSON: ' + e.message); }
    await view.run(q('.run'), canvas, async () => {
      const variations = Math.max(0, Math.min(8, Math.round(Number(q('[name=variations]').value) || 0)));
      const job = await runJob('shelf', { spec, variations }, { view });
      view.finish(job, { under: '' });
      if (job.status === 'done') {
        shelf = await fetchJson(job, 'shelf.json');
        shown = { job, under: '' };
        edits = 0;
        showVariations(job);
        canvas.dataset.feasible = job.figures.stable;
        drawScene();
        frameAll();
        showCutlist(await fetchText(job, 'cutlist.csv').catch(() => ''));
      }
      return job;
    }, { clear });
  };
  // Nothing of the last result stays once a new run starts: the spec's boxes only.
  function clear() {
    ++generation;
    shelf = null;
    shown = null;
    undoStack.length = 0;
    q('.variations').innerHTML = '';
    delete q('.variations').dataset.picked;
    undoButton.disabled = true;
    edits = 0;
    q('.cutlist').innerHTML = '';
    q('.edit-status').textContent = '';
    for (const k of ['feasible', 'edits', 'editState']) delete canvas.dataset[k];
    drawScene();
  }

  function showCutlist(csv) {
    const rows = csv.trim().split('\n').filter(Boolean).map((l) => l.split(','));
    if (!rows.length) { q('.cutlist').innerHTML = ''; return; }
    q('.cutlist').innerHTML = '<h3>Cut list</h3><table class="cutlist">' + rows.map((r, k) =>
      '<tr>' + r.map((c) => (k ? '<td>' : '<th>') + escapeHtml(c)).join('') + '</tr>').join('') + '</table>';
  }

  // Hooks for tests/web: the current shelf, and where a plank's centre is on screen.
  canvas.shelfState = () => shelf;
  canvas.itemOnScreen = (k) => {
    const m = v3.content.children.find((c) => c.userData.kind === 'item' && c.userData.index === k);
    if (!m) return null;
    const p = m.position.clone().project(v3.camera), r = canvas.getBoundingClientRect();
    return { x: r.left + (p.x + 1) / 2 * r.width, y: r.top + (1 - p.y) / 2 * r.height };
  };
  canvas.sceneKinds = () => v3.content.children.reduce((n, c) => ({ ...n, [c.userData.kind]: (n[c.userData.kind] || 0) + 1 }), {});
  canvas.plankOnScreen = (orientation) => {
    const meshes = v3.content.children.filter((m) => m.userData.kind === 'plank' && m.userData.plank.orientation === orientation);
    if (!meshes.length) return null;
    const m = meshes.reduce((a, b) => (b.position.y < a.position.y ? b : a));  // the lowest
    const pl = m.userData.plank;  // a point just inside its front face (away from the wall at mm y = 0), where no item is in front
    const p = m.position.clone().setZ(pl.center[1] + pl.size[1] / 2 - 2).project(v3.camera);
    const r = canvas.getBoundingClientRect();
    return { id: m.userData.plank.id, x: r.left + (p.x + 1) / 2 * r.width, y: r.top + (1 - p.y) / 2 * r.height };
  };
  await loadExample();
}
