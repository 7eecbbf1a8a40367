// fabsynth web app: one tab per pipeline, each running jobs through the local server's JSON API.
import { escapeHtml, session } from './api.js';

const TABS = [
  ['slice', 'Slice', './tabs/slice.js'],
  ['mechanism', 'Mechanism', './tabs/mechanism.js'],
  ['furniture', 'Furniture', './tabs/furniture.js'],
  ['shelf', 'Shelf', './tabs/shelf.js'],
  ['topopt', 'Topopt', './tabs/topopt.js'],
];

async function main() {
  const status = document.getElementById('status');
  let s;
  try {
    s = await session();
  } catch (e) {
    status.textContent = 'cannot reach the server: ' + e.message;
    return;
  }
  document.getElementById('version').textContent = 'fabsynth ' + s.version;
  const available = new Map(s.available.map((p) => [p.name, p]));
  const nav = document.getElementById('tabs');
  const panels = document.getElementById('panels');
  const started = new Set();
  const select = async (name) => {
    for (const b of nav.children) b.setAttribute('aria-selected', b.dataset.tab === name);
    for (const p of panels.children) p.classList.toggle('active', p.dataset.tab === name);
    history.replaceState(null, '', '#' + name);
    if (started.has(name)) return;
    started.add(name);
    const panel = panels.querySelector(`[data-tab="${name}"]`);
    const [, , module] = TABS.find((t) => t[0] === name);
    if (!available.has(name)) return showMissing(panel, s.missing[name] || `'${name}' is not in this build`);
    try {
      const tab = await import(module);
      await tab.init(panel, available.get(name), s);
      panel.dataset.ready = '1';
    } catch (e) {
      panel.innerHTML = `<div class="notice">This tab failed to start: ${escapeHtml(e.message)}</div>`;
    }
  };
  for (const [name, title] of TABS) {
    const b = document.createElement('button');
    b.textContent = title;
    b.dataset.tab = name;
    b.setAttribute('role', 'tab');
    if (!available.has(name)) b.classList.add('missing');
    b.onclick = () => select(name);
    nav.appendChild(b);
    const panel = document.createElement('section');
    panel.className = 'panel';
    panel.dataset.tab = name;
    panels.appendChild(panel);
  }
  status.textContent = 'pipelines in this build: ' + (s.available.map((p) => p.name).join(', ') || 'none');
  const first = location.hash.slice(1);
  select(TABS.some((t) => t[0] === first) ? first : (TABS.find((t) => available.has(t[0])) || TABS[0])[0]);
}

// The server says why a tab is empty (GET /api/session "missing": "'slice' is not in this build").
function showMissing(panel, msg) {
  panel.classList.add('missing');
  panel.innerHTML = `<div class="notice missing-message"><strong>${escapeHtml(msg)}.</strong>
    This pipeline has not been merged into this build of fabsynth yet; the other tabs work.</div>`;
  panel.dataset.ready = 'missing';
}

main();
