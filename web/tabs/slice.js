// Slice tab: meshes (example pair or dropped files) with an extruder each, the main settings,
// then the G-code in 3D (layers stacked, a layer range) and one layer in 2D, coloured by extruder
// or by feature type (rampart and refill included), travels thin. Above them: print time as h:mm
// and filament per extruder in metres and grams (diameter and density from the settings).
import { api, escapeHtml, fetchText, runJob } from '../api.js';
import { JobView } from '../jobview.js';
import { parseGcode } from '../gcode.js';
import { loadThree, View3D } from '../view3d.js';
import { GcodeView3D } from '../gcodeview3d.js';

const ROLE_COLORS = {
  'External perimeter': '#e8731c', Perimeter: '#f5b041', 'Internal infill': '#b03a2e', 'Solid infill': '#8e44ad',
  'Top solid infill': '#e74c3c', 'Bridge infill': '#5dade2', 'Skirt/Brim': '#16a085', 'Support material': '#27ae60',
  Rampart: '#2e86c1', Refill: '#17202a', Unknown: '#999',
};
export const TOOL_COLORS = ['#1f5fbf', '#e03a1e', '#2ca02c', '#9b59b6', '#d4a000', '#17becf', '#8c564b', '#e377c2'];
const TRAVEL = 'rgba(60,60,60,0.25)';
const SKIP_FIGURES = ['print_time_s', 'filament_mm'];

export async function init(panel, pipeline) {
  panel.innerHTML = `
    <div class="controls">
      <div class="row"><button class="load-example">Load example (two-colour checker)</button></div>
      <label>meshes <input type="file" multiple accept=".stl,.obj,.3mf,.amf"></label>
      <div class="meshes"></div>
      <label>printer profile <select name="bundled"><option value="">none (the fields below)</option>${(pipeline.examples || []).filter((f) => f.endsWith('.ini')).map((f) => `<option value="${escapeHtml(f)}">${escapeHtml(f.split('/').pop())}</option>`).join('')}</select></label>
      <label>or upload one (.ini) <input type="file" name="profile" accept=".ini"></label>
      <div class="profile-name hint"></div>
      <label>layer height (mm) <input type="number" name="layer_height" value="0.2" step="0.05" min="0.05" max="0.6"></label>
      <label>infill density <input name="fill_density" value="20%" size="5"></label>
      <label>perimeters <input type="number" name="perimeters" value="2" min="0" max="10"></label>
      <label>filament diameter (mm) <input type="number" name="filament_diameter" value="1.75" step="0.05" min="0.5" max="5"></label>
      <label>filament density (g/cm³) <input type="number" name="filament_density" value="1.24" step="0.01" min="0.1" max="20"></label>
      <label>Clean Color (rampart + refill) <input type="checkbox" name="clean_color"></label>
      <button class="primary run">Slice</button>
      <label>colour by <select name="color_by"><option value="extruder">extruder</option><option value="role">feature type</option></select></label>
      <label>from layer <input type="range" name="layer_from" min="0" max="0" value="0"><output>–</output></label>
      <label>to layer <input type="range" name="layer" min="0" max="0" value="0"><output>–</output></label>
      <div class="legend hint"></div>
    </div>
    <div class="view">
      <div class="slice-summary"></div>
      <canvas class="preview" width="900" height="560"></canvas>
      <p class="hint">3D preview: drag to turn, wheel to zoom. Below: the top layer of the range.</p>
      <canvas class="layers" width="900" height="640"></canvas>
    </div>`;
  const q = (s) => panel.querySelector(s);
  const canvas = q('canvas.layers');
  const preview = q('canvas.preview');
  const view = new JobView(q('.view'));
  const THREE = await loadThree();
  const view3d = THREE ? new View3D(THREE, preview) : null;
  if (!view3d) preview.replaceWith(Object.assign(document.createElement('p'), { className: 'notice', textContent: 'three.js is missing (run scripts/web-deps.sh): no 3D preview' }));
  let gcode3d = null;
  let meshes = [];  // {name, file?: File, example?: true, extruder}
  let layers = [];
  const colorBy = q('[name=color_by]');
  const colorOf = (s) => (colorBy.value === 'role' ? ROLE_COLORS[s.type] || ROLE_COLORS.Unknown : TOOL_COLORS[s.tool % TOOL_COLORS.length]);

  const showMeshes = () => {
    q('.meshes').innerHTML = meshes.map((m, k) =>
      `<label>${escapeHtml(m.name)} <select data-k="${k}">${[1, 2, 3, 4].map((t) => `<option ${t === m.extruder ? 'selected' : ''}>${t}</option>`).join('')}</select></label>`).join('');
    for (const s of q('.meshes').querySelectorAll('select')) s.onchange = () => { meshes[s.dataset.k].extruder = Number(s.value); };
  };
  q('.load-example').onclick = () => {
    meshes = pipeline.example_files.map((f, k) => ({ name: f.split('/').pop(), example: true, extruder: k + 1 }));
    if (pipeline.example_params.settings) for (const [k, v] of Object.entries(pipeline.example_params.settings)) {
      const el = q(`[name=${k}]`);
      if (el) el.type === 'checkbox' ? (el.checked = !!v) : (el.value = v);
    }
    showMeshes();
  };
  q('input[type=file]').onchange = (ev) => {
    meshes = [...ev.target.files].map((f, k) => ({ name: f.name, file: f, extruder: k + 1 }));
    showMeshes();
  };

  // A PrusaSlicer .ini goes up with the meshes (--config); the fields it sets show its values,
  // and what the user then types in them overrides it (--set).
  let profile = null;
  q('[name=profile]').onchange = async (ev) => {
    q('[name=bundled]').value = '';
    await useProfile(ev.target.files[0] || null);
  };
  // A bundled profile goes up as if uploaded (the same --config path), under its own name.
  q('[name=bundled]').onchange = async () => {
    const name = q('[name=bundled]').value;
    q('[name=profile]').value = '';
    if (!name) return useProfile(null);
    const text = await api('/api/examples/' + name);
    await useProfile(new File([text], name.split('/').pop(), { type: 'text/plain' }));
  };
  async function useProfile(file) {
    profile = file;
    if (!profile) { q('.profile-name').textContent = ''; return; }
    const keys = new Map();
    for (const line of (await profile.text()).split(/\r?\n/)) {
      const m = /^\s*([a-z_0-9]+)\s*=\s*(.*?)\s*$/.exec(line);
      if (m) keys.set(m[1], m[2]);
    }
    const shown = [];
    for (const k of ['layer_height', 'fill_density', 'perimeters', 'filament_diameter', 'filament_density']) {
      if (!keys.has(k)) continue;
      const v = keys.get(k).split(/[;,]/)[0];  // per-extruder lists: the first extruder's
      q(`[name=${k}]`).value = v;
      shown.push(`${k} ${v}`);
    }
    q('.profile-name').textContent = `${profile.name}: ${keys.size} settings${shown.length ? ' (' + shown.join(', ') + ')' : ''}`;
  }

  const from = q('[name=layer_from]'), to = q('[name=layer]');
  const layerText = (k) => (layers[k] ? `${k + 1}/${layers.length}  z ${layers[k].z.toFixed(2)} mm` : '–');
  const showRange = (moved) => {
    if (Number(from.value) > Number(to.value)) (moved === from ? to : from).value = moved.value;
    from.nextElementSibling.textContent = layerText(Number(from.value));
    to.nextElementSibling.textContent = layerText(Number(to.value));
    preview.dataset.range = `${from.value}-${to.value}`;
    gcode3d?.range(Number(from.value), Number(to.value));
    draw(Number(to.value));
  };
  from.oninput = () => showRange(from);
  to.oninput = () => showRange(to);
  colorBy.onchange = () => { showLegend(); gcode3d?.colour(colorOf); preview.dataset.colorBy = colorBy.value; draw(Number(to.value)); };

  function showLegend() {
    const used = new Set(layers.flatMap((l) => l.segments.map((s) => (colorBy.value === 'role' ? s.type : s.tool))));
    const entries = colorBy.value === 'role'
      ? Object.entries(ROLE_COLORS).filter(([k]) => !layers.length || used.has(k))
      : (layers.length ? [...used].filter((t) => typeof t === 'number').sort() : [0, 1]).map((t) => [`extruder ${t + 1}`, TOOL_COLORS[t % TOOL_COLORS.length]]);
    q('.legend').innerHTML = entries.map(([k, c]) => `<span style="color:${c}">■</span> ${escapeHtml(k)}`).join(' &nbsp;');
  }

  function draw(k) {
    const g = canvas.getContext('2d');
    g.fillStyle = '#fafafa';
    g.fillRect(0, 0, canvas.width, canvas.height);
    const l = layers[k];
    if (!l) return;
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (const L of layers) for (const s of L.segments) if (s.type !== 'Travel') {
      x0 = Math.min(x0, s.x0, s.x1); x1 = Math.max(x1, s.x0, s.x1); y0 = Math.min(y0, s.y0, s.y1); y1 = Math.max(y1, s.y0, s.y1);
    }
    const pad = 20, sc = Math.min((canvas.width - 2 * pad) / (x1 - x0 || 1), (canvas.height - 2 * pad) / (y1 - y0 || 1));
    const X = (x) => pad + (x - x0) * sc, Y = (y) => canvas.height - pad - (y - y0) * sc;
    for (const s of l.segments) {
      g.strokeStyle = s.type === 'Travel' ? TRAVEL : colorOf(s);
      g.lineWidth = s.type === 'Travel' ? 0.7 : Math.max(1, 0.4 * sc);
      g.beginPath(); g.moveTo(X(s.x0), Y(s.y0)); g.lineTo(X(s.x1), Y(s.y1)); g.stroke();
    }
  }

  function showResult(job) {
    const f = job.figures || {};
    const d = Number(q('[name=filament_diameter]').value), rho = Number(q('[name=filament_density]').value);
    const rows = (f.filament_mm || []).map((mm, t) => [t, mm]).filter(([, mm]) => mm > 0).map(([t, mm]) => {
      const grams = (mm * Math.PI * (d / 2) ** 2 * rho) / 1000;  // mm³ → cm³
      return `<tr data-extruder="${t + 1}"><td><span style="color:${TOOL_COLORS[t % TOOL_COLORS.length]}">■</span> extruder ${t + 1}</td>
        <td class="metres">${(mm / 1000).toFixed(2)} m</td><td class="grams">${grams.toFixed(1)} g</td></tr>`;
    });
    q('.slice-summary').innerHTML = `<p>Print time <strong class="print-time">${hoursMinutes(f.print_time_s || 0)}</strong> (h:mm)
      · ${layers.length} layers</p><table class="figures filament"><tr><th></th><th>filament</th><th>${rho} g/cm³, ⌀ ${d} mm</th></tr>${rows.join('')}</table>`;
  }

  async function showGcode(text) {
    layers = parseGcode(text);
    for (const r of [from, to]) r.max = Math.max(0, layers.length - 1);
    from.value = 0;
    to.value = Math.max(0, layers.length - 1);
    if (view3d) {
      gcode3d = new GcodeView3D(view3d, layers);
      gcode3d.colour(colorOf);
      preview.dataset.segments = gcode3d.segments.length;
      preview.dataset.colorBy = colorBy.value;
    }
    showRange(to);
    showLegend();
    canvas.dataset.layers = layers.length;
    canvas.dataset.types = [...new Set(layers.flatMap((l) => l.segments.map((s) => s.type)))].join(',');
    canvas.dataset.tools = [...new Set(layers.flatMap((l) => l.segments.map((s) => s.tool)))].join(',');
  }

  q('.run').onclick = async () => {
    if (!meshes.length) return view.fail('load the example or choose mesh files first');
    const settings = {
      layer_height: Number(q('[name=layer_height]').value),
      fill_density: q('[name=fill_density]').value,
      perimeters: Number(q('[name=perimeters]').value),
      filament_diameter: Number(q('[name=filament_diameter]').value),
      filament_density: Number(q('[name=filament_density]').value),
    };
    const params = { settings, clean_color: q('[name=clean_color]').checked, extruders: meshes.map((m) => m.extruder) };
    await view.run(q('.run'), canvas, async () => {
      const files = meshes.filter((m) => m.file).map((m) => m.file);
      const started = version;
      const job = await runJob('slice', params, { files: profile ? [...files, profile] : files, example: !files.length, view });
      if (started !== version) {
        view.reset('the meshes or settings changed while slicing: slice again');
        return { ...job, status: 'stale' };
      }
      view.finish(job, { skipFigures: SKIP_FIGURES });
      if (job.status === 'done') {
        await showGcode(await fetchText(job, 'out.gcode'));
        showResult(job);
      }
      return job;
    }, { clear });
  };
  // Nothing of the last result stays once a new run starts.
  function clear() {
    layers = [];
    for (const r of [from, to]) { r.max = 0; r.value = 0; r.nextElementSibling.textContent = '–'; }
    q('.slice-summary').innerHTML = '';
    view3d?.clear();
    view3d?.render();
    gcode3d = null;
    draw(0);
    for (const k of ['layers', 'types', 'tools']) delete canvas.dataset[k];
    for (const k of ['segments', 'range']) delete preview.dataset[k];
  }
  // What the result was sliced from changed: the old G-code, figures and downloads go.
  let version = 0;  // a run whose inputs changed meanwhile shows nothing
  const stale = () => {
    ++version;
    if (!layers.length && !view.root.dataset.job) return;
    clear();
    view.reset('the meshes or settings changed: slice again');
  };
  for (const el of panel.querySelectorAll('.controls input:not([type=range]), .controls select:not([name=color_by])'))
    for (const ev of ['input', 'change']) el.addEventListener(ev, stale);
  q('.meshes').addEventListener('change', stale);
  q('.load-example').addEventListener('click', stale);
  showLegend();
  q('.load-example').onclick();
}

// 16939 s → "4:42" (rounded to the minute).
export function hoursMinutes(seconds) {
  const m = Math.round(seconds / 60);
  return `${Math.floor(m / 60)}:${String(m % 60).padStart(2, '0')}`;
}
