// The common part of every tab: a progress bar, the status line, the figures, the pictures the
// job wrote and links to download every output file.
import { escapeHtml, fileUrl } from './api.js';

export class JobView {
  constructor(container) {
    container.insertAdjacentHTML('beforeend', `
      <div class="jobview">
        <div class="progress"><div></div></div>
        <div class="job-status"></div>
        <table class="figures"></table>
        <div class="pictures"></div>
        <div class="files"></div>
      </div>`);
    const root = container.lastElementChild;
    this.bar = root.querySelector('.progress > div');
    this.status = root.querySelector('.job-status');
    this.figures = root.querySelector('.figures');
    this.pictures = root.querySelector('.pictures');
    this.files = root.querySelector('.files');
    this.root = root;
  }

  start() {
    this.root.dataset.state = 'running';
    this.status.classList.remove('failed');
    this.status.textContent = 'starting…';
    this.bar.style.width = '0';
    this.figures.innerHTML = this.pictures.innerHTML = this.files.innerHTML = '';
  }

  update(job) {
    this.bar.style.width = Math.round(100 * (job.progress || 0)) + '%';
    const t = job.elapsed_s ? ` (${job.elapsed_s.toFixed(1)} s)` : '';
    this.status.textContent = `${job.status}${t}${job.note ? ' — ' + job.note : ''}`;
  }

  finish(job, { pictures = true, skipFigures = [] } = {}) {
    this.update(job);
    this.root.dataset.state = job.status;
    if (job.status !== 'done') {
      this.status.classList.add('failed');
      this.status.textContent = `${job.status}: ${job.error || 'no result'}`;
    }
    const rows = [];
    for (const [k, v] of Object.entries(job.figures || {})) {
      if (skipFigures.includes(k) || (typeof v === 'object' && v !== null && !Array.isArray(v))) continue;
      const shown = Array.isArray(v) ? (v.length > 8 ? `[${v.length} values]` : v.map(fmt).join(', ')) : fmt(v);
      rows.push(`<tr><td>${escapeHtml(k)}</td><td>${escapeHtml(shown)}</td></tr>`);
    }
    this.figures.innerHTML = rows.join('');
    const files = job.files || [];
    if (pictures)
      for (const f of files.filter((f) => /\.(png|svg)$/.test(f.name) && !f.name.includes('/')))
        this.pictures.insertAdjacentHTML('beforeend',
          `<figure><img src="${fileUrl(job, f.name)}" alt="${escapeHtml(f.name)}"><figcaption>${escapeHtml(f.name)}</figcaption></figure>`);
    this.files.innerHTML = files.length ? 'Download: ' + files.map((f) =>
      `<a href="${fileUrl(job, f.name)}?download=1" download="${escapeHtml(f.name.split('/').pop())}" data-name="${escapeHtml(f.name)}">${escapeHtml(f.name)}</a>`).join('') : '';
  }

  // Runs one job of a tab: `body` starts it, shows its results and returns it. The button is
  // disabled meanwhile; `marker.dataset.state` follows the job (running, then done or failed), which
  // is what the browser tests wait on.
  async run(button, marker, body) {
    button.disabled = true;
    this.start();
    marker.dataset.state = 'running';
    try {
      marker.dataset.state = (await body()).status;
    } catch (e) {
      this.fail(e.message);
      marker.dataset.state = 'failed';
    } finally {
      button.disabled = false;
    }
  }

  fail(message) {
    this.root.dataset.state = 'failed';
    this.status.classList.add('failed');
    this.status.textContent = message;
  }
}

function fmt(v) {
  if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(5);
  return String(v);
}
