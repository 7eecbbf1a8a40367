// Shelf tab: items (blue) and avoid zones (red) as boxes in 3D — drag them to place them — then
// synthesise; drag a plank (sideways or up/down) and `shelf-edit` moves it with
// the rest of the shelf following, topology and feasibility kept. Cut list below.
import { api, escapeHtml, fetchJson, fetchText, runJob } from '../api.js';
import { JobView } from '../jobview.js';
import { loadThree, View3D } from '../view3d.js';

const EXAMPLE = 'shelf/books_three_levels.json';

// Shelf files are in mm with z up; the scene has y up: (x, y, z)_mm → (x, z, y).
const toScene = (v) => [v[0], v[2], v[1]];

export async function init(panel, pipeline) {
  panel.innerHTML = `
    <div class="controls">
      <div class="row"><button class="load-example">Load example</button>
        <label class="upload">spec <input type="file" accept=".json"></label></div>
      <button class="primary run">Synthesise</button>
      <p class="hint">Before synthesis drag items/zones to place them. After it, drag a plank
        sideways or up/down: the shelf follows through <code>shelf-edit</code>. Drag empty space to turn the view.</p>
      <div class="edit-status job-status"></div>
      <button class="undo" disabled>Undo edit</button>
      <textarea name="spec" spellcheck="false"></textarea>
    </div>
    <div class="view">
      <canvas class="scene" width="900" height="560"></canvas>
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
  // Undo: what was on screen before each plank edit (shelf, the job whose figures and downloads
  // were shown, cut list, status), restored whole so that downloads stay those of the shelf shown.
  let shownJob = null;
  const undoStack = [];
  const undoButton = q('.undo');
  const snapshot = () => ({ shelf, job: shownJob, cutlist: q('.cutlist').innerHTML, status: q('.edit-status').textContent, edits });
  undoButton.onclick = () => {
    const s = undoStack.pop();
    if (!s) return;
    ({ shelf, edits } = s);
    shownJob = s.job;
    if (shownJob) view.finish(shownJob);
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
    items.forEach((it, k) => v3.box(toScene(it.min), toScene(it.max), { color: 0x4a78c8, opacity: 0.55, userData: { draggable: !shelf, kind: 'item', index: k } }));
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
    const plank = ud.kind === 'plank';  // a plank moves along one axis: the one dragged most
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
        if (ud.kind !== 'plank') {
          const list = ud.kind === 'item' ? spec.items : spec.avoid;
          const b = list[ud.index];
          b.min[0] += delta.x; b.max[0] += delta.x; b.min[2] += delta.z; b.max[2] += delta.z;
          specToText();
          drawScene();
          return;
        }
        const axis = delta.x ? 'x' : 'z';
        await editPlank(ud.plank.id, axis, axis === 'x' ? delta.x : delta.z);
      },
    };
  };

  // A plank drag is a shelf-edit job; once it is done, everything shown and offered for download
  // is of the edited shelf (its shelf.json, views.png, figures), and the cut list of the
  // synthesis is withdrawn (shelf-edit does not cut the stock again).
  async function editPlank(id, axis, amount) {
    const undo = snapshot();  // before this edit's status shows
    const status = q('.edit-status');
    status.classList.remove('failed');
    status.textContent = `moving plank ${id} by ${amount} mm along ${axis}…`;
    canvas.dataset.editState = 'running';
    const before = shelf.planks.find((p) => p.id === id);
    const k = { x: 0, y: 1, z: 2 }[axis];
    try {
      const job = await runJob('shelf-edit', { shelf, moves: [`${id}.${axis}=${amount}`] });
      if (job.status !== 'done') throw new Error(view.inUserWords(job.error || job.status));
      shelf = await fetchJson(job, 'shelf.json');
      undoStack.push(undo);
      undoButton.disabled = false;
      shownJob = job;
      edits += 1;
      view.finish(job);
      const after = shelf.planks.find((p) => p.id === id);
      const moved = before && after ? Math.round(after.center[k] - before.center[k]) : 0;
      const f = job.figures;
      status.textContent = `plank ${id}: moved ${moved} of ${amount} mm along ${axis}` +
        `${f.reached ? '' : moved === 0 ? ' (it cannot move that way without breaking the shelf)' : ' (stopped where the shelf would break)'}, ` +
        `${f.feasible ? 'feasible' : 'NOT feasible'} (${f.dynamic_constraints} dynamic constraints)`;
      q('.cutlist').innerHTML = '<p class="hint">The cut list is of the synthesised shelf: synthesise again for the edited one.</p>';
      canvas.dataset.moved = moved;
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

  async function loadExample() {
    spec = await api('/api/examples/' + EXAMPLE);
    shelf = null;
    specToText();
    drawScene();
    frameAll();
    view.reset('example loaded: ' + EXAMPLE);
  }
  q('.load-example').onclick = loadExample;
  q('[name=spec]').onchange = () => {
    try { specFromText(); shelf = null; drawScene(); frameAll(); } catch (e) { view.fail('spec JSON: ' + e.message); }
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
      const job = await runJob('shelf', { spec }, { view });
      view.finish(job);
      if (job.status === 'done') {
        shelf = await fetchJson(job, 'shelf.json');
        shownJob = job;
        edits = 0;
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
    shelf = null;
    shownJob = null;
    undoStack.length = 0;
    undoButton.disabled = true;
    edits = 0;
    q('.cutlist').innerHTML = '';
    q('.edit-status').textContent = '';
    for (const k of ['feasible', 'edits', 'editState']) delete canvas.dataset[k];
    drawScene();
  }

  function showCutlist(csv) {
    const rows = csv.trim().split('\n').filter(Boolean).map((l) => l.split(','));
    if (!rows.length) return;
    q('.cutlist').innerHTML = '<h3>Cut list</h3><table class="cutlist">' + rows.map((r, k) =>
      '<tr>' + r.map((c) => (k ? '<td>' : '<th>') + escapeHtml(c)).join('') + '</tr>').join('') + '</table>';
  }

  // Hooks for tests/web: the current shelf, and where a plank's centre is on screen.
  canvas.shelfState = () => shelf;
  canvas.sceneKinds = () => v3.content.children.reduce((n, c) => ({ ...n, [c.userData.kind]: (n[c.userData.kind] || 0) + 1 }), {});
  canvas.plankOnScreen = (orientation) => {
    const meshes = v3.content.children.filter((m) => m.userData.kind === 'plank' && m.userData.plank.orientation === orientation);
    if (!meshes.length) return null;
    const m = meshes.reduce((a, b) => (b.position.y < a.position.y ? b : a));  // the lowest
    const p = m.position.clone().project(v3.camera);
    const r = canvas.getBoundingClientRect();
    return { id: m.userData.plank.id, x: r.left + (p.x + 1) / 2 * r.width, y: r.top + (1 - p.y) / 2 * r.height };
  };
  await loadExample();
}
