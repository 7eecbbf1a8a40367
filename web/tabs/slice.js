// Slice tab: meshes (example pair or dropped files) with an extruder each, the main settings,
// then the layers drawn from the G-code: colour by feature type (rampart and refill included),
// dashes by extruder, travels thin; figures include the ooze travel/print.
import { escapeHtml, fetchText, runJob } from '../api.js';
import { JobView } from '../jobview.js';
import { parseGcode } from '../gcode.js';

const COLORS = {
  'External perimeter': '#e8731c', Perimeter: '#f5b041', 'Internal infill': '#b03a2e', 'Solid infill': '#8e44ad',
  'Top solid infill': '#e74c3c', 'Bridge infill': '#5dade2', 'Skirt/Brim': '#16a085', 'Support material': '#27ae60',
  Rampart: '#2e86c1', Refill: '#17202a', Travel: 'rgba(60,60,60,0.25)', Unknown: '#999',
};
const TOOL_DASH = [[], [6, 3], [2, 2], [8, 2, 2, 2]];

export async function init(panel, pipeline) {
  panel.innerHTML = `
    <div class="controls">
      <div class="row"><button class="load-example">Load example (two-colour checker)</button></div>
      <label>meshes <input type="file" multiple accept=".stl,.obj,.3mf,.amf"></label>
      <div class="meshes"></div>
      <label>layer height (mm) <input type="number" name="layer_height" value="0.2" step="0.05" min="0.05" max="0.6"></label>
      <label>infill density <input name="fill_density" value="20%" size="5"></label>
      <label>perimeters <input type="number" name="perimeters" value="2" min="0" max="10"></label>
      <label>Clean Color (rampart + refill) <input type="checkbox" name="clean_color"></label>
      <button class="primary run">Slice</button>
      <label>layer <input type="range" name="layer" min="0" max="0" value="0"><output>–</output></label>
      <div class="legend hint"></div>
    </div>
    <div class="view"><canvas class="layers" width="900" height="640"></canvas></div>`;
  const q = (s) => panel.querySelector(s);
  const canvas = q('canvas.layers');
  const view = new JobView(q('.view'));
  let meshes = [];  // {name, file?: File, example?: true, extruder}
  let layers = [];
  q('.legend').innerHTML = Object.entries(COLORS).map(([k, c]) => `<span style="color:${c}">■</span> ${escapeHtml(k)}`).join(' &nbsp;');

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

  const slider = q('[name=layer]');
  slider.oninput = () => draw(Number(slider.value));

  function draw(k) {
    const g = canvas.getContext('2d');
    g.fillStyle = '#fafafa';
    g.fillRect(0, 0, canvas.width, canvas.height);
    const l = layers[k];
    if (!l) return;
    slider.nextElementSibling.textContent = `${k + 1}/${layers.length}  z ${l.z.toFixed(2)} mm`;
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (const L of layers) for (const s of L.segments) if (s.type !== 'Travel') {
      x0 = Math.min(x0, s.x0, s.x1); x1 = Math.max(x1, s.x0, s.x1); y0 = Math.min(y0, s.y0, s.y1); y1 = Math.max(y1, s.y0, s.y1);
    }
    const pad = 20, sc = Math.min((canvas.width - 2 * pad) / (x1 - x0 || 1), (canvas.height - 2 * pad) / (y1 - y0 || 1));
    const X = (x) => pad + (x - x0) * sc, Y = (y) => canvas.height - pad - (y - y0) * sc;
    for (const s of l.segments) {
      g.strokeStyle = COLORS[s.type] || COLORS.Unknown;
      g.lineWidth = s.type === 'Travel' ? 0.7 : Math.max(1, 0.4 * sc);
      g.setLineDash(s.type === 'Travel' ? [] : TOOL_DASH[s.tool % TOOL_DASH.length]);
      g.beginPath(); g.moveTo(X(s.x0), Y(s.y0)); g.lineTo(X(s.x1), Y(s.y1)); g.stroke();
    }
    g.setLineDash([]);
  }

  q('.run').onclick = async () => {
    if (!meshes.length) return view.fail('load the example or choose mesh files first');
    const settings = {
      layer_height: Number(q('[name=layer_height]').value),
      fill_density: q('[name=fill_density]').value,
      perimeters: Number(q('[name=perimeters]').value),
    };
    const params = { settings, clean_color: q('[name=clean_color]').checked, extruders: meshes.map((m) => m.extruder) };
    await view.run(q('.run'), canvas, async () => {
      const files = meshes.filter((m) => m.file).map((m) => m.file);
      const job = await runJob('slice', params, { files, example: !files.length, view });
      view.finish(job);
      if (job.status === 'done') {
        layers = parseGcode(await fetchText(job, 'out.gcode'));
        slider.max = Math.max(0, layers.length - 1);
        slider.value = Math.min(layers.length - 1, Math.floor(layers.length / 2));
        draw(Number(slider.value));
        canvas.dataset.layers = layers.length;
        canvas.dataset.types = [...new Set(layers.flatMap((l) => l.segments.map((s) => s.type)))].join(',');
        canvas.dataset.tools = [...new Set(layers.flatMap((l) => l.segments.map((s) => s.tool)))].join(',');
      }
      return job;
    }, { clear });
  };
  // Nothing of the last result stays once a new run starts.
  function clear() {
    layers = [];
    slider.max = 0;
    slider.value = 0;
    slider.nextElementSibling.textContent = '–';
    draw(0);
    for (const k of ['layers', 'types', 'tools']) delete canvas.dataset[k];
  }
  q('.load-example').onclick();
}
