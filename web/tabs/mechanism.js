// Mechanism tab: the 2D scene (example or an uploaded .json/.phn/.phz) previewed in motion (a
// `mechanism-preview` job simulates its first seconds as "Make parts" would), then the printable
// parts in 3D animated over the simulated frames (frames.json), with the chassis; downloads 3MF/STL.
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
      <div class="row"><button class="preview">Preview motion</button><span class="preview-status job-status"></span></div>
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

  // A new scene: nothing made from the last one stays (3D parts, figures, downloads).
  let sceneVersion = 0;  // a run whose scene was replaced meanwhile shows nothing
  const newScene = (what) => {
    ++sceneVersion;
    clear();
    view.reset(what);
  };
  async function loadExample() {
    upload = null;
    newScene('scene: ' + q('[name=example]').value);
    const name = q('[name=example]').value;
    scene = await api('/api/examples/' + name);
    draw2d();
    await preview();
  }
  q('.load-example').onclick = loadExample;
  q('input[type=file]').onchange = async (ev) => {
    upload = ev.target.files[0] || null;
    scene = null;
    newScene(upload ? 'scene: ' + upload.name : '');
    if (upload && upload.name.endsWith('.json')) { try { scene = JSON.parse(await upload.text()); } catch { scene = null; } }
    draw2d();
    await preview();
  };
  q('.preview').onclick = () => preview();
  // Another size: the parts made at the old one go, the preview is simulated again.
  q('[name=fit]').onchange = async () => {
    newScene('size changed: make parts again');
    await preview();
  };

  // The preview of the scene on screen: a short simulation drawn in 2D and animated. A preview
  // of an earlier scene (still running when the scene changed) is dropped, never drawn.
  let previewed = null, previewTimer = null, previewToken = 0;
  async function preview() {
    const token = ++previewToken;
    const c2 = q('canvas.scene2d'), status = q('.preview-status');
    clearInterval(previewTimer);
    previewed = null;
    for (const k of ['previewParts', 'previewFrames', 'previewFrame', 'previewSeconds']) delete c2.dataset[k];
    if (!upload && !scene) { c2.dataset.previewState = ''; status.textContent = ''; return; }
    c2.dataset.previewState = 'running';
    status.classList.remove('failed');
    status.textContent = 'simulating the first seconds…';
    const params = { fit: Number(q('[name=fit]').value), seconds: 3 };
    let job;
    try {
      job = upload ? await runJob('mechanism-preview', params, { files: [upload] }) : await runJob('mechanism-preview', { ...params, scene });
      if (job.status !== 'done') throw new Error(view.inUserWords(job.error || job.status));
      const data = await fetchJson(job, 'preview.json');
      if (token !== previewToken) return;
      previewed = data;
    } catch (e) {
      if (token !== previewToken) return;
      draw2d();
      c2.dataset.previewState = 'failed';
      status.classList.add('failed');
      status.textContent = 'no preview: ' + e.message;
      return;
    }
    const f = job.figures;
    c2.dataset.previewState = 'done';
    c2.dataset.previewParts = f.parts;
    c2.dataset.previewFrames = previewed.frames.length;
    c2.dataset.previewSeconds = f.simulated_s;
    status.textContent = `${f.parts} parts, ${f.joints} joints; ${Number(f.simulated_s).toFixed(1)} s simulated` +
      `${f.warnings?.length ? ' — ' + f.warnings.join('; ') : ''}`;
    let k = 0;
    drawPreview(0);
    previewTimer = setInterval(() => {
      if (!panel.classList.contains('active') || !previewed) return;
      k = (k + 2) % previewed.frames.length;
      drawPreview(k);
    }, 40);
  }

  // Frame k of the preview: each part's outline moved by pose(k)·pose(0)⁻¹, joints as dots.
  function drawPreview(k) {
    const c = q('canvas.scene2d'), g = c.getContext('2d'), P = previewed;
    g.fillStyle = '#fafafa';
    g.fillRect(0, 0, c.width, c.height);
    const pts = P.parts.flatMap((p) => (p.hidden ? [] : p.paths.flat()));
    if (!pts.length || !P.frames.length) return;
    const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
    const pad = 0.15 * Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys));
    const x0 = Math.min(...xs) - pad, x1 = Math.max(...xs) + pad, y0 = Math.min(...ys) - pad, y1 = Math.max(...ys) + pad;
    const s = Math.min(c.width / (x1 - x0), c.height / (y1 - y0));
    const X = (x) => (x - x0) * s + (c.width - (x1 - x0) * s) / 2, Y = (y) => c.height - (y - y0) * s - (c.height - (y1 - y0) * s) / 2;
    const f0 = P.frames[0].pose, f = P.frames[k].pose;
    const move = (i, [x, y]) => {
      const [ax, ay, a0] = f0[i], [bx, by, a1] = f[i], d = ((a1 - a0) * Math.PI) / 180;
      const dx = x - ax, dy = y - ay;
      return [bx + dx * Math.cos(d) - dy * Math.sin(d), by + dx * Math.sin(d) + dy * Math.cos(d)];
    };
    P.parts.forEach((p, i) => {
      if (p.hidden) return;
      g.fillStyle = '#' + PALETTE[i % PALETTE.length].toString(16).padStart(6, '0');
      g.globalAlpha = p.static ? 0.35 : 0.7;
      g.beginPath();
      for (const path of p.paths) path.forEach((q2, j) => { const [x, y] = move(i, q2); j ? g.lineTo(X(x), Y(y)) : g.moveTo(X(x), Y(y)); });
      g.fill('evenodd');
    });
    g.globalAlpha = 1;
    g.fillStyle = '#222';
    for (const j of P.joints) {
      const [x, y] = j.a >= 0 && f0[j.a] ? move(j.a, j.anchor) : j.anchor;
      g.beginPath(); g.arc(X(x), Y(y), 3, 0, 7); g.fill();
    }
    c.dataset.colors = JSON.stringify(P.parts.map((p, i) => [p.name, PALETTE[i % PALETTE.length]]));
    c.dataset.previewFrame = k;
  }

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
      const version = sceneVersion;
      let job;
      if (upload) job = await runJob('mechanism', params, { files: [upload], view });
      else job = await runJob('mechanism', { ...params, scene }, { view });
      if (version !== sceneVersion) {
        view.reset('the scene or its size changed while the parts were made: make parts again');
        return { ...job, status: 'stale' };
      }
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
