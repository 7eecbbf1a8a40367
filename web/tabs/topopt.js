// Topopt tab: place supports and loads on the design domain, run SIMP, watch compliance fall and
// see the density field (drawn from result.json) with its outline and drawings.
import { fetchJson, runJob } from '../api.js';
import { JobView } from '../jobview.js';

export async function init(panel, pipeline) {
  panel.innerHTML = `
    <div class="controls">
      <div class="row"><button class="load-example">Load example (MBB beam)</button></div>
      <label>width (mm) <input type="number" name="width" value="60" min="4" max="400"></label>
      <label>height (mm) <input type="number" name="height" value="20" min="4" max="400"></label>
      <label>volume fraction <input type="range" name="volfrac" min="0.05" max="1" step="0.05" value="0.5"><output>0.5</output></label>
      <label>penalty <input type="number" name="penal" value="3" step="0.5" min="1" max="6"></label>
      <label>filter radius (el.) <input type="number" name="rmin" value="1.5" step="0.1" min="1" max="6"></label>
      <label>max iterations <input type="number" name="max_iter" value="200" min="1" max="1000"></label>
      <div class="row">Click the domain to add:
        <select name="tool">
          <option value="x">roller (fix x)</option><option value="y">roller (fix y)</option>
          <option value="xy">pin (fix x and y)</option><option value="load">load (down)</option>
          <option value="solid">solid region (drag)</option><option value="void">void region (drag)</option>
        </select>
        <button class="clear">clear</button></div>
      <div class="items"></div>
      <button class="primary run">Run</button>
      <p class="hint">Supports are green, loads red arrows, solid regions blue, void orange. Problem JSON as the CLI reads it:</p>
      <textarea name="problem" spellcheck="false"></textarea>
    </div>
    <div class="view">
      <canvas class="domain" width="900" height="340"></canvas>
      <canvas class="history" width="900" height="120"></canvas>
    </div>`;
  const q = (s) => panel.querySelector(s);
  const canvas = q('canvas.domain');
  const history = q('canvas.history');
  const view = new JobView(q('.view'), { words: [[/^problem\.json: /, '']] });
  const vol = q('[name=volfrac]');
  vol.oninput = () => { vol.nextElementSibling.textContent = vol.value; sync(); };
  let problem = structuredClone(pipeline.example_params.problem);
  let densities = null;
  let compliance = [];

  const fromInputs = () => {
    for (const k of ['volfrac', 'penal', 'rmin', 'max_iter']) problem[k] = Number(q(`[name=${k}]`).value);
    const old = problem.domain || {};
    problem.domain = { width: Number(q('[name=width]').value), height: Number(q('[name=height]').value) };
    if (old.width > 0 && old.height > 0) rescale(old.width, old.height);
  };
  // A new width or height keeps supports and loads where the user put them relative to the
  // domain (a load at the right end stays at the right end), on the element grid.
  const rescale = (w0, h0) => {
    const { width: w1, height: h1 } = problem.domain;
    if (w1 === w0 && h1 === h0) return;
    const e = problem.element_size || 1;
    const snap = (v, max) => Math.min(max, Math.max(0, Math.round(v / e) * e));
    const move = (p) => [snap(p[0] * w1 / w0, w1), snap(p[1] * h1 / h0, h1)];
    for (const sp of problem.supports || []) {
      if (sp.point) sp.point = move(sp.point);
      if (sp.segment) sp.segment = sp.segment.map(move);
    }
    for (const r of problem.passive || []) if (r.rect) r.rect = r.rect.map(move);
    for (const l of problem.loads || []) {
      if (l.point) l.point = move(l.point);
      if (l.segment) l.segment = l.segment.map(move);
    }
  };
  const toInputs = () => {
    q('[name=width]').value = problem.domain.width;
    q('[name=height]').value = problem.domain.height;
    for (const k of ['volfrac', 'penal', 'rmin', 'max_iter']) if (k in problem) q(`[name=${k}]`).value = problem[k];
    vol.nextElementSibling.textContent = problem.volfrac ?? vol.value;  // as typed, even off the slider
  };
  const sync = () => { fromInputs(); q('[name=problem]').value = JSON.stringify(problem, null, 1); showItems(); draw(); };
  // One row per support (where, what it fixes) and per load (where, direction in degrees from +x
  // counter-clockwise, magnitude in N), each with its own delete button.
  const where = (x) => {
    if (x.point) return `(${x.point.join(', ')})`;
    for (const k of ['segment', 'rect']) if (x[k]) return `${k} (${x[k].map((p) => p.join(', ')).join(') – (')})`;
    if (x.circle) return `circle (${x.circle.center.join(', ')}) r ${x.circle.radius}`;
    return '?';
  };
  const FIX = { x: 'roller x', y: 'roller y', xy: 'pin' };
  function showItems() {
    const sp = (problem.supports || []).map((x, k) => `<div class="item support" data-k="${k}"><span>support ${where(x)}</span>
      <select name="fix">${Object.entries(FIX).map(([v, t]) => `<option value="${v}" ${x.fix === v ? 'selected' : ''}>${t}</option>`).join('')}</select>
      <button class="delete" title="delete this support">×</button></div>`);
    const ld = (problem.loads || []).map((l, k) => {
      const [fx, fy] = l.force || [0, 0];
      const deg = Math.round((Math.atan2(fy, fx) * 180) / Math.PI * 10) / 10, mag = Math.round(Math.hypot(fx, fy) * 1000) / 1000;
      return `<div class="item load" data-k="${k}"><span>load ${where(l)}</span>
        <label>° <input type="number" name="angle" value="${deg}" step="15" title="direction (degrees from +x, −90 = down)"></label>
        <label>N <input type="number" name="magnitude" value="${mag}" min="0" step="any" title="magnitude"></label>
        <button class="delete" title="delete this load">×</button></div>`;
    });
    const pv = (problem.passive || []).map((r, k) => `<div class="item passive" data-k="${k}"><span>${r.type === 'solid' ? 'solid' : 'void'} ${where(r)}</span>
      <button class="delete" title="delete this region">×</button></div>`);
    q('.items').innerHTML = sp.concat(ld, pv).join('');
    for (const row of q('.items').children) {
      // looked up when used: Run and text edits replace `problem`
      const k = Number(row.dataset.k), list = () => problem[row.classList.contains('load') ? 'loads' : row.classList.contains('passive') ? 'passive' : 'supports'];
      row.querySelector('.delete').onclick = () => { list().splice(k, 1); densities = null; sync(); };
      if (row.classList.contains('support')) row.querySelector('[name=fix]').onchange = (ev) => { list()[k].fix = ev.target.value; densities = null; sync(); };
      else for (const input of row.querySelectorAll('input')) input.onchange = () => {
        const a = (Number(row.querySelector('[name=angle]').value) * Math.PI) / 180, m = Number(row.querySelector('[name=magnitude]').value);
        const r = (v) => Math.round(v * 1e6) / 1e6;  // cos 90° is 6e-17, not 0
        list()[k].force = [r(m * Math.cos(a)), r(m * Math.sin(a))];
        densities = null;
        sync();
      };
    }
  }
  for (const k of ['width', 'height', 'penal', 'rmin', 'max_iter']) q(`[name=${k}]`).onchange = () => { densities = null; sync(); };
  // The text is the problem: Run sends exactly what it says (or refuses a broken edit).
  const fromText = () => {
    try {
      const p = JSON.parse(q('[name=problem]').value);
      if (!p || typeof p !== 'object' || !p.domain) throw new Error('it needs a "domain" with width and height');
      problem = p;
      return true;
    } catch (e) {
      view.fail('problem JSON: ' + e.message);
      return false;
    }
  };
  q('[name=problem]').onchange = () => {
    if (fromText()) { toInputs(); densities = null; showItems(); draw(); }
  };
  q('.load-example').onclick = () => { problem = structuredClone(pipeline.example_params.problem); densities = null; toInputs(); sync(); };
  q('.clear').onclick = () => { problem.supports = []; problem.loads = []; problem.passive = []; densities = null; sync(); };

  // mm → canvas pixels, y up.
  const frame = () => {
    const w = problem.domain.width, h = problem.domain.height, pad = 24;
    const s = Math.min((canvas.width - 2 * pad) / w, (canvas.height - 2 * pad) / h);
    return { s, x: (x) => pad + x * s, y: (y) => pad + (h - y) * s, w, h, pad };
  };
  // Pointer → domain mm on the element grid, inside the domain.
  const toDomain = (ev) => {
    const f = frame();
    const r = canvas.getBoundingClientRect();
    const px = (ev.clientX - r.left) * canvas.width / r.width, py = (ev.clientY - r.top) * canvas.height / r.height;
    const e = problem.element_size || 1;
    return [Math.round(Math.min(f.w, Math.max(0, (px - f.pad) / f.s)) / e) * e,
      Math.round(Math.min(f.h, Math.max(0, f.h - (py - f.pad) / f.s)) / e) * e];
  };
  const regionTool = () => ['solid', 'void'].includes(q('[name=tool]').value);
  canvas.onclick = (ev) => {
    if (regionTool()) return;
    const [x, y] = toDomain(ev);
    const tool = q('[name=tool]').value;
    if (tool === 'load') (problem.loads ||= []).push({ case: 0, point: [x, y], force: [0, -1] });
    else (problem.supports ||= []).push({ point: [x, y], fix: tool });
    densities = null;
    sync();
  };
  // Solid and void regions (the problem's "passive" rectangles): drag one corner to the other.
  let corner = null;
  canvas.onpointerdown = (ev) => { if (regionTool()) { corner = toDomain(ev); canvas.setPointerCapture(ev.pointerId); } };
  canvas.onpointermove = (ev) => { if (corner) { draw(); outline(corner, toDomain(ev)); } };
  canvas.onpointerup = (ev) => {
    if (!corner) return;
    const a = corner, b = toDomain(ev);
    corner = null;
    if (a[0] !== b[0] && a[1] !== b[1])
      (problem.passive ||= []).push({ type: q('[name=tool]').value, rect: [[Math.min(a[0], b[0]), Math.min(a[1], b[1])], [Math.max(a[0], b[0]), Math.max(a[1], b[1])]] });
    densities = null;
    sync();
  };
  function outline(a, b) {
    const g = canvas.getContext('2d'), f = frame();
    g.setLineDash([4, 3]);
    g.strokeStyle = '#333';
    g.strokeRect(f.x(Math.min(a[0], b[0])), f.y(Math.max(a[1], b[1])), Math.abs(b[0] - a[0]) * f.s, Math.abs(b[1] - a[1]) * f.s);
    g.setLineDash([]);
  }
  function drawPassive(g, f) {
    for (const r of problem.passive || []) {
      g.fillStyle = r.type === 'solid' ? 'rgba(40,80,200,0.35)' : 'rgba(230,120,40,0.3)';
      g.strokeStyle = r.type === 'solid' ? '#2850c8' : '#e67828';
      g.lineWidth = 2;
      if (r.rect) {
        const [[x0, y0], [x1, y1]] = r.rect;
        g.fillRect(f.x(x0), f.y(y1), (x1 - x0) * f.s, (y1 - y0) * f.s);
        g.strokeRect(f.x(x0), f.y(y1), (x1 - x0) * f.s, (y1 - y0) * f.s);
      } else if (r.circle) {
        g.beginPath(); g.arc(f.x(r.circle.center[0]), f.y(r.circle.center[1]), r.circle.radius * f.s, 0, 7); g.fill(); g.stroke();
      }
    }
    g.lineWidth = 1;
  }

  function draw() {
    const g = canvas.getContext('2d');
    const f = frame();
    g.fillStyle = '#fafafa';
    g.fillRect(0, 0, canvas.width, canvas.height);
    const e = problem.element_size || 1;
    if (densities) {
      const nx = densities.nelx, ny = densities.nely;
      for (let j = 0; j < ny; ++j)
        for (let i = 0; i < nx; ++i) {
          const v = Math.round(255 * (1 - densities.values[j * nx + i]));
          g.fillStyle = `rgb(${v},${v},${v})`;
          g.fillRect(f.x(i * e) - 0.5, f.y((j + 1) * e) - 0.5, e * f.s + 1, e * f.s + 1);
        }
    }
    g.strokeStyle = '#888';
    g.strokeRect(f.x(0), f.y(f.h), f.w * f.s, f.h * f.s);
    drawPassive(g, f);
    g.lineWidth = 4;
    g.strokeStyle = '#2a2';
    g.fillStyle = '#2a2';
    for (const sp of problem.supports || []) {
      if (sp.segment) {
        g.beginPath(); g.moveTo(f.x(sp.segment[0][0]), f.y(sp.segment[0][1])); g.lineTo(f.x(sp.segment[1][0]), f.y(sp.segment[1][1])); g.stroke();
      } else if (sp.point) {
        g.beginPath(); g.arc(f.x(sp.point[0]), f.y(sp.point[1]), 6, 0, 7); g.fill();
      }
    }
    g.strokeStyle = '#d22';
    g.lineWidth = 3;
    for (const l of problem.loads || []) {
      if (!l.point) continue;
      const x = f.x(l.point[0]), y = f.y(l.point[1]);
      const n = Math.hypot(...(l.force || [0, 0])) || 1, dx = 30 * (l.force?.[0] || 0) / n, dy = -30 * (l.force?.[1] || 0) / n;
      g.beginPath(); g.moveTo(x - dx, y - dy); g.lineTo(x, y); g.stroke();
      g.beginPath(); g.arc(x, y, 4, 0, 7); g.stroke();
    }
    g.lineWidth = 1;
  }

  function drawHistory() {
    const g = history.getContext('2d');
    g.fillStyle = '#fff';
    g.fillRect(0, 0, history.width, history.height);
    g.fillStyle = '#555';
    g.fillText(compliance.length ? `compliance ${compliance[compliance.length - 1].toPrecision(5)} after ${compliance.length} iterations` : 'compliance', 8, 14);
    if (compliance.length < 2) return;
    const max = Math.max(...compliance), min = Math.min(...compliance);
    g.strokeStyle = '#36c';
    g.beginPath();
    compliance.forEach((c, k) => {
      const x = 8 + (history.width - 16) * k / (compliance.length - 1);
      // the highest compliance at the top, falling as the design converges
      const y = 20 + (history.height - 28) * (max === min ? 0.5 : (max - c) / (max - min));
      k ? g.lineTo(x, y) : g.moveTo(x, y);
    });
    g.stroke();
  }

  // While the job runs, the command sends its densities every few iterations as the job's
  // preview (on the event stream only when new): draw them, so the user watches it converge.
  let liveIteration = 0;
  function showLive(job) {
    const r = job.preview;
    if (!r || job.status !== 'running' || !(r.iteration > liveIteration) || canvas.dataset.state !== 'running') return;
    liveIteration = r.iteration;
    densities = { nelx: r.nelx, nely: r.nely, values: r.densities };
    canvas.dataset.live = String(r.iteration);
    if (Array.isArray(r.compliance_history)) { compliance = r.compliance_history; drawHistory(); }
    draw();
  }

  // Nothing of the last result stays once a new run starts.
  function clear() {
    liveIteration = 0;
    compliance = [];
    densities = null;
    delete canvas.dataset.live;
    draw();
    drawHistory();
  }

  q('.run').onclick = async () => {
    if (!fromText()) return;
    toInputs();
    await view.run(q('.run'), canvas, async () => {
      const job = await runJob('topopt', { problem }, {
        view,
        onUpdate: (j) => showLive(j),
      });
      view.finish(job);
      if (job.status === 'done') {
        const r = await fetchJson(job, 'result.json');
        densities = { nelx: r.nelx, nely: r.nely, values: r.densities };
        if (r.compliance_history) compliance = r.compliance_history;
        drawHistory();
        draw();
      }
      return job;
    }, { clear });
  };
  toInputs();
  sync();
  drawHistory();
}
