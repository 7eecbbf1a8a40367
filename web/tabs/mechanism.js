// Mechanism tab: the 2D scene (example or an uploaded .json/.phn/.phz), then the printable parts
// in 3D animated over the simulated frames (frames.json), with the chassis; downloads 3MF/STL.
import { api, fetchJson, fileUrl, runJob } from '../api.js';
import { JobView } from '../jobview.js';
import { parseStl } from '../stl.js';
import { loadThree, View3D } from '../view3d.js';

const PALETTE = [0x4e79a7, 0xf28e2b, 0x59a14f, 0xb07aa1, 0xedc948, 0x76b7b2, 0xff9da7, 0x9c755f];

export async function init(panel, pipeline) {
  panel.innerHTML = `
    <div class="controls">
      <div class="row"><select name="example">${(pipeline.examples || pipeline.example_files).filter((f) => f.endsWith('.json')).map((f) => `<option ${f === pipeline.example_files[0] ? 'selected' : ''}>${f}</option>`).join('')}</select>
        <button class="load-example">Load example</button></div>
      <label>scene <input type="file" accept=".json,.phn,.phz"></label>
      <label>fit to (mm) <input type="number" name="fit" value="150" min="10" max="1000"></label>
      <button class="primary run">Make parts</button>
      <label>frame <input type="range" name="frame" min="0" max="0" value="0"><output>–</output></label>
      <label>animate <input type="checkbox" name="play" checked></label>
    </div>
    <div class="view">
      <canvas class="scene2d" width="900" height="260"></canvas>
      <canvas class="scene" width="900" height="520"></canvas>
    </div>`;
  const q = (s) => panel.querySelector(s);
  const canvas = q('canvas.scene');
  const view = new JobView(q('.view'), { words: [[/^scene\.json: /, 'scene: ']] });
  // The figures in words above, every raw figure behind a fold.
  const summary = Object.assign(document.createElement('p'), { className: 'mechanism-summary' });
  const fold = document.createElement('details');
  fold.innerHTML = '<summary>details (every figure)</summary>';
  view.figures.replaceWith(summary);
  summary.after(fold);
  fold.appendChild(view.figures);
  let scene = null, upload = null;

  async function loadExample() {
    upload = null;
    const name = q('[name=example]').value;
    scene = await api('/api/examples/' + name);
    draw2d();
  }
  q('.load-example').onclick = loadExample;
  q('input[type=file]').onchange = async (ev) => {
    upload = ev.target.files[0] || null;
    scene = null;
    if (upload && upload.name.endsWith('.json')) { try { scene = JSON.parse(await upload.text()); } catch { scene = null; } }
    draw2d();
  };

  // The 2D design: bars (segment + width), polygons and circles of each part.
  function draw2d() {
    const c = q('canvas.scene2d'), g = c.getContext('2d');
    g.fillStyle = '#fafafa';
    g.fillRect(0, 0, c.width, c.height);
    const parts = Array.isArray(scene?.parts) ? scene.parts.filter((p) => p && typeof p === 'object') : [];
    const pts = [];
    for (const p of parts) {
      if (p.bar) pts.push(...p.bar);
      if (p.polygon) pts.push(...p.polygon);
      if (p.circle) pts.push([p.circle.center[0] - p.circle.radius, p.circle.center[1] - p.circle.radius], [p.circle.center[0] + p.circle.radius, p.circle.center[1] + p.circle.radius]);
    }
    if (!pts.length) { g.fillStyle = '#666'; g.fillText(upload ? upload.name : 'no scene', 10, 20); return; }
    const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
    const x0 = Math.min(...xs) - 10, x1 = Math.max(...xs) + 10, y0 = Math.min(...ys) - 10, y1 = Math.max(...ys) + 10;
    const s = Math.min(c.width / (x1 - x0), c.height / (y1 - y0));
    const X = (x) => (x - x0) * s, Y = (y) => c.height - (y - y0) * s;
    // Part k has colour k in 2D and in 3D (where the simulated frames list the parts in scene order).
    c.dataset.colors = JSON.stringify(parts.map((p, k) => [p.name ?? String(k), PALETTE[k % PALETTE.length]]));
    parts.forEach((p, k) => {
      g.strokeStyle = g.fillStyle = '#' + PALETTE[k % PALETTE.length].toString(16).padStart(6, '0');
      if (p.bar) {
        g.lineWidth = Math.max(2, (p.width || 6) * s);
        g.lineCap = 'round';
        g.globalAlpha = 0.7;
        g.beginPath(); g.moveTo(X(p.bar[0][0]), Y(p.bar[0][1])); g.lineTo(X(p.bar[1][0]), Y(p.bar[1][1])); g.stroke();
      }
      if (p.polygon) { g.globalAlpha = 0.6; g.beginPath(); p.polygon.forEach((q2, i) => (i ? g.lineTo(X(q2[0]), Y(q2[1])) : g.moveTo(X(q2[0]), Y(q2[1])))); g.fill(); }
      if (p.circle) { g.globalAlpha = 0.6; g.beginPath(); g.arc(X(p.circle.center[0]), Y(p.circle.center[1]), p.circle.radius * s, 0, 7); g.fill(); }
      g.globalAlpha = 1;
    });
    g.lineWidth = 1;
  }

  const THREE = await loadThree();
  const v3 = THREE ? new View3D(THREE, canvas) : null;
  if (!v3) canvas.replaceWith(Object.assign(document.createElement('div'), { className: 'notice', textContent: 'The 3D view needs three.js: run scripts/web-deps.sh (make web).' }));
  let frames = null, meshes = [], timer = null;
  const slider = q('[name=frame]');

  // frames.json: pose [x, y, angle°] of each moving part per frame; a part's mesh is written in
  // its pose at frame 0, so frame t moves it by pose(t)·pose(0)⁻¹ (in the xy plane, z up).
  function showFrame(k) {
    if (!frames || !v3) return;
    const f = frames.frames[k];
    slider.nextElementSibling.textContent = `${k + 1}/${frames.frames.length}  t ${f.t.toFixed(2)} s`;
    const first = frames.frames[0];
    meshes.forEach((m) => {
      if (m.userData.index < 0) return;
      const [x0, y0, a0] = first.pose[m.userData.index], [x, y, a] = f.pose[m.userData.index];
      const T = THREE, d = ((a - a0) * Math.PI) / 180;
      const toOrigin = new T.Matrix4().makeTranslation(-x0, -y0, 0);
      const rot = new T.Matrix4().makeRotationZ(d);
      const back = new T.Matrix4().makeTranslation(x, y, 0);
      m.matrix.copy(back.multiply(rot).multiply(toOrigin));
      m.matrixWorldNeedsUpdate = true;
    });
    v3.render();
    canvas.dataset.frame = k;
  }
  slider.oninput = () => showFrame(Number(slider.value));
  const play = () => {
    clearInterval(timer);
    if (!q('[name=play]').checked || !frames) return;
    timer = setInterval(() => {
      if (!panel.classList.contains('active')) return;
      slider.value = (Number(slider.value) + 2) % frames.frames.length;
      showFrame(Number(slider.value));
    }, 40);
  };
  q('[name=play]').onchange = play;

  // Nothing of the last result stays once a new run starts.
  function clear() {
    summary.textContent = '';
    clearInterval(timer);
    frames = null;
    meshes = [];
    slider.max = 0;
    slider.value = 0;
    slider.nextElementSibling.textContent = '–';
    if (v3) { v3.clear(); v3.render(); }
    for (const k of ['parts', 'frames', 'frame', 'colors']) delete canvas.dataset[k];
  }

  q('.run').onclick = async () => {
    await view.run(q('.run'), canvas, async () => {
      const params = { fit: Number(q('[name=fit]').value) };
      let job;
      if (upload) job = await runJob('mechanism', params, { files: [upload], view });
      else job = await runJob('mechanism', { ...params, scene }, { view });
      view.finish(job);
      summary.textContent = job.status === 'done' ? inWords(job.figures || {}) : '';
      if (job.status === 'done' && v3) {
        frames = await fetchJson(job, 'frames.json');
        v3.clear();
        meshes = [];
        const stls = job.files.filter((f) => f.name.startsWith('parts/') && f.name.endsWith('.stl'));
        const safe = (n) => n.replace(/[^A-Za-z0-9._-]/g, '_');
        for (const f of stls) {
          const buf = await (await fetch(fileUrl(job, f.name))).arrayBuffer();
          const geo = new THREE.BufferGeometry();
          geo.setAttribute('position', new THREE.BufferAttribute(parseStl(buf), 3));
          geo.computeVertexNormals();
          const stem = f.name.slice(6, -4);
          const index = frames.parts.findIndex((p) => safe(p) === stem || p === stem);
          const mesh = new THREE.Mesh(geo, new THREE.MeshStandardMaterial({
            color: index < 0 ? 0xcccccc : PALETTE[index % PALETTE.length], transparent: index < 0, opacity: index < 0 ? 0.45 : 1 }));
          mesh.matrixAutoUpdate = false;
          mesh.userData.index = index;
          v3.content.add(mesh);
          meshes.push(mesh);
        }
        // z up in the files → y up in the scene.
        v3.content.rotation.x = -Math.PI / 2;
        v3.content.updateMatrix();
        const box = new THREE.Box3().setFromObject(v3.content);
        v3.fit(box.min.toArray(), box.max.toArray());
        slider.max = frames.frames.length - 1;
        slider.value = 0;
        showFrame(0);
        canvas.dataset.parts = meshes.length;
        canvas.dataset.colors = JSON.stringify(meshes.filter((m) => m.userData.index >= 0).map((m) => [frames.parts[m.userData.index], m.material.color.getHex()]));
        canvas.dataset.frames = frames.frames.length;
        play();
      }
      return job;
    }, { clear });
  };
  await loadExample();
}

// "4 parts in 17 layers (optimal), 16.4 mm tall; no collisions over 120 frames; chassis: one
// plate piece, connected; watertight."
export function inWords(f) {
  const n = (v, one, many = one + 's') => `${v} ${v === 1 ? one : many}`;
  const out = [];
  if (f.parts !== undefined)
    out.push(`${n(f.parts, 'part')}${f.layers_total !== undefined ? ` in ${n(f.layers_total, 'layer')}${f.csp_optimal ? ' (optimal)' : ''}` : ''}` +
      `${f.height_mm !== undefined ? `, ${Number(f.height_mm).toFixed(1)} mm tall` : ''}`);
  if (f.collisions !== undefined)
    out.push(`${f.collisions ? n(f.collisions, 'collision') : 'no collisions'}${f.frames ? ` over ${n(f.frames, 'frame')}` : ''}`);
  if (f.chassis !== undefined)
    out.push(f.chassis ? `chassis: ${n(f.chassis_pieces ?? 1, 'piece')} (${f.chassis_kind || 'plates'}), ${f.chassis_connected ? 'connected' : 'NOT connected'}` : 'no chassis');
  if (f.watertight !== undefined) out.push(f.watertight ? 'watertight' : 'not watertight');
  return out.join('; ') + '.';
}
