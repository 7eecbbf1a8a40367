// Furniture tab: the design's parameters as sliders (value and bounds), the optimiser with live
// progress, the suggested designs as thumbnails (preview + cutting plan); pick one to see it big
// and download its SVG/DXF/OBJ.
import { api, escapeHtml, fetchText, fileUrl, runJob } from '../api.js';
import { JobView } from '../jobview.js';

export async function init(panel, pipeline) {
  panel.innerHTML = `
    <div class="controls">
      <div class="row"><select name="example">${(pipeline.examples || pipeline.example_files).filter((f) => f.endsWith('.json')).map((f) => `<option ${f === pipeline.example_files[0] ? 'selected' : ''}>${f}</option>`).join('')}</select>
        <button class="load-example">Load example</button></div>
      <label>design file <input type="file" name="design_file" accept=".json"></label>
      <div class="params"></div>
      <details class="design-json"><summary>design JSON (parameters with bounds, constraints, parts)</summary>
        <textarea name="design" spellcheck="false"></textarea></details>
      <label>board W×H (mm) <input name="board" value="${escapeHtml(pipeline.example_params.board || '2500x1250')}"></label>
      <label>kerf (mm) <input type="number" name="kerf" value="0" step="0.1" min="0" max="20"></label>
      <label>board thickness (mm) <input type="number" name="thickness" placeholder="design's" step="0.5" min="1" max="200"></label>
      <label>suggestions <input type="number" name="suggestions" value="${pipeline.example_params.suggestions || 4}" min="1" max="12"></label>
      <label>rounds <input type="number" name="rounds" value="${pipeline.example_params.rounds || 2}" min="1" max="20"></label>
      <label>explorations <input type="number" name="explorations" value="${pipeline.example_params.explorations || 2}" min="1" max="16"></label>
      <label>iterations <input type="number" name="iterations" value="${pipeline.example_params.iterations || 2}" min="1" max="100"></label>
      <label>raster (mm/px) <input type="number" name="resolution" value="${pipeline.example_params.resolution || 5}" step="0.5" min="0.5" max="50"></label>
      <p class="hint">A finer raster and more rounds find better designs but take longer.</p>
      <button class="primary run">Optimise</button>
    </div>
    <div class="view">
      <div class="thumbs"></div>
      <div class="choice"></div>
    </div>`;
  const q = (s) => panel.querySelector(s);
  const view = new JobView(q('.view'), { words: [[/^design\.json: /, 'design: ']] });
  let design = null;

  function showParams() {
    q('.params').innerHTML = (design.parameters || []).map((p, k) => `
      <fieldset data-k="${k}"><legend>${escapeHtml(p.name)} <output>${p.value}</output></legend>
        <input type="range" name="value" min="${p.min}" max="${p.max}" value="${p.value}" step="any">
        <label>min <input type="number" name="min" value="${p.min}"></label>
        <label>max <input type="number" name="max" value="${p.max}"></label></fieldset>`).join('');
    for (const fs of q('.params').querySelectorAll('fieldset')) {
      const p = design.parameters[fs.dataset.k];
      for (const input of fs.querySelectorAll('input')) input.oninput = () => {
        p[input.name] = Number(input.value);
        if (input.name !== 'value') { fs.querySelector('[name=value]').min = p.min; fs.querySelector('[name=value]').max = p.max; }
        fs.querySelector('output').textContent = Math.round(p.value);
        showText();
      };
    }
    showText();
  }
  const showText = () => { q('[name=design]').value = JSON.stringify(design, null, 1); };
  // The text is the design: Optimise sends what it says, or refuses a broken edit.
  const fromText = () => {
    try {
      const d = JSON.parse(q('[name=design]').value);
      if (!d || typeof d !== 'object' || !Array.isArray(d.parameters) || !Array.isArray(d.parts)) throw new Error('it needs "parameters" and "parts" lists');
      design = d;
      return true;
    } catch (e) {
      view.fail('design JSON: ' + e.message);
      return false;
    }
  };
  q('[name=design]').onchange = () => { if (fromText()) showParams(); };
  q('[name=design_file]').onchange = async (ev) => {
    const f = ev.target.files[0];
    if (!f) return;
    q('[name=design]').value = await f.text();
    if (fromText()) { showParams(); view.reset(`design ${f.name} loaded`); }
  };
  // Thesis 2.2.5: the designer restarts the optimisation from a suggestion (its parameter values,
  // the bounds and everything else as edited).
  function restartFrom(d) {
    for (const p of design.parameters) if (d.parameters && p.name in d.parameters) p.value = Math.min(p.max, Math.max(p.min, d.parameters[p.name]));
    showParams();
    q('.run').click();
  }
  async function loadExample() {
    design = await api('/api/examples/' + q('[name=example]').value);
    showParams();
  }
  q('.load-example').onclick = loadExample;

  async function pick(job, k, d) {
    for (const t of q('.thumbs').children) t.classList.toggle('picked', Number(t.dataset.k) === k);
    const names = job.files.map((f) => f.name).filter((n) => new RegExp(`_${k}\\.`).test(n));
    const params = d && d.parameters ? Object.entries(d.parameters).map(([n, v]) => `${escapeHtml(n)} = ${Number(v).toFixed(1)}`).join(', ') : '';
    q('.choice').innerHTML = `<h3>Suggestion ${k}${d && d.usage ? ` — usage ${percent(d.usage)}` : ''}</h3><p class="hint">${params}</p>
      ${d ? '<button class="restart">Restart from this suggestion</button>' : ''}
      ${d ? sheetFigures(job.figures, d) : ''}
      <div class="cutplan"></div>
      <div class="pictures">${names.filter((n) => /\.png$/.test(n)).map((n) => `<figure><img src="${fileUrl(job, n)}" alt="${n}"><figcaption>${n}</figcaption></figure>`).join('')}</div>
      <div class="files">Download: ${names.map((n) => `<a href="${fileUrl(job, n)}?download=1" download="${n}">${n}</a>`).join('')}</div>`;
    q('.choice').dataset.picked = k;
    if (d) q('.choice .restart').onclick = () => restartFrom(d);
    if (names.includes(`cut_${k}.svg`)) showCutPlan(q('.choice .cutplan'), await fetchText(job, `cut_${k}.svg`));
  }

  const clear = () => {
    q('.thumbs').innerHTML = q('.choice').innerHTML = '';
    delete q('.thumbs').dataset.count;
    delete q('.choice').dataset.picked;
  };
  q('.run').onclick = async () => {
    if (!fromText()) return;
    await view.run(q('.run'), q('.thumbs'), async () => {
      const params = { design, board: q('[name=board]').value, suggestions: Number(q('[name=suggestions]').value), rounds: Number(q('[name=rounds]').value),
        explorations: Number(q('[name=explorations]').value), iterations: Number(q('[name=iterations]').value),
        resolution: Number(q('[name=resolution]').value), kerf: Number(q('[name=kerf]').value) };
      if (q('[name=thickness]').value !== '') params.thickness = Number(q('[name=thickness]').value);
      const job = await runJob('furniture', params, { view });
      view.finish(job, { pictures: false, skipFigures: ['designs'], formats: { usage_before: percent, usage_after: percent, usage_before_same_effort: percent, gain: percent, gain_over_same_effort: percent } });
      if (job.status === 'done') {
        const designs = job.figures.designs || [];
        const previews = job.files.map((f) => f.name).filter((n) => /^preview_\d+\.png$/.test(n)).sort((a, b) => parseInt(a.slice(8)) - parseInt(b.slice(8)));
        q('.thumbs').innerHTML = previews.map((n) => {
          const k = parseInt(n.slice(8));
          const cut = job.files.some((f) => f.name === `cut_${k}.svg`) ? `<img src="${fileUrl(job, `cut_${k}.svg`)}" alt="cut_${k}.svg">` : '';
          return `<div class="thumb" data-k="${k}"><img src="${fileUrl(job, n)}" alt="${n}">${cut}<div class="hint">#${k}</div></div>`;
        }).join('');
        for (const t of q('.thumbs').children) {
          const k = Number(t.dataset.k);
          t.onclick = () => pick(job, k, designs.find((d) => d.suggestion === k));
        }
        q('.thumbs').dataset.count = previews.length;
        if (previews.length) q('.thumbs').firstElementChild.click();
      }
      return job;
    }, { clear });
  };
  await loadExample();
}

export function percent(v) {
  return `${(100 * Number(v)).toFixed(1)} %`;
}

// Boards needed, usage and waste (thesis 2.2: part area over the bounding areas of the layout) and
// the area of board bought, of one suggestion.
function sheetFigures(figures, d) {
  const boards = [...new Set((d.parts || []).map((p) => p.board))].sort();
  const sizes = figures.boards || [];
  const bought = boards.reduce((s, b) => s + (sizes[b] ? sizes[b][0] * sizes[b][1] : 0), 0);
  const parts = (d.parts || []).reduce((s, p) => s + p.area_mm2, 0);
  const m2 = (a) => `${(a / 1e6).toFixed(2)} m²`;
  return `<table class="figures sheet">
    <tr><td>boards needed</td><td class="boards-needed">${boards.length}</td><td>${boards.map((b) => (sizes[b] || []).join(' × ')).join(', ')} mm, ${figures.thickness} mm thick</td></tr>
    <tr><td>usage</td><td class="usage">${percent(d.usage)}</td><td>with joints ${percent(d.usage_with_joints ?? d.usage)}</td></tr>
    <tr><td>waste</td><td class="waste">${percent(1 - d.usage)}</td><td>of the layout's area</td></tr>
    <tr><td>parts</td><td>${m2(parts)}</td><td>on ${m2(bought)} of board bought (${percent(parts / (bought || 1))})</td></tr></table>`;
}

// The cut plan as the CLI wrote it (mm, 0.2 mm cut lines), drawn in the page with lines a fixed
// number of screen pixels wide, the board outline and the part names readable at any size.
function showCutPlan(box, text) {
  const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
  const svg = doc.documentElement;
  if (svg.nodeName !== 'svg') return;
  for (const bad of svg.querySelectorAll('script, foreignObject')) bad.remove();
  for (const e of svg.querySelectorAll('*')) for (const a of [...e.attributes]) if (/^on/i.test(a.name)) e.removeAttribute(a.name);
  svg.removeAttribute('width');
  svg.removeAttribute('height');
  const vb = svg.viewBox.baseVal;
  for (const t of svg.querySelectorAll('text')) t.setAttribute('font-size', String(Math.max(vb.width, vb.height) / 45));
  box.replaceChildren(document.importNode(svg, true));
  box.dataset.parts = box.querySelectorAll('path[id]').length;
}
