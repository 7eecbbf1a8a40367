// The common part of every tab: a progress bar, the status line with a ticking elapsed time, a
// Cancel button, the figures, the pictures the job wrote and links to download every output file.
// Everything it shows after a run is of that run's job (data-job): a new run clears it first.
import { api, escapeHtml, fileUrl } from './api.js';

export class JobView {
  // words: [pattern, replacement] pairs that put the tab's error messages in the user's words
  // (the field they typed rather than a file the server wrote for them).
  constructor(container, { words = [] } = {}) {
    container.insertAdjacentHTML('beforeend', `
      <div class="jobview">
        <div class="progress"><div></div></div>
        <div class="job-line"><span class="job-status"></span><button class="cancel" disabled>Cancel</button></div>
        <table class="figures"></table>
        <div class="pictures"></div>
        <div class="files"></div>
      </div>`);
    const root = container.lastElementChild;
    this.bar = root.querySelector('.progress > div');
    this.status = root.querySelector('.job-status');
    this.cancelButton = root.querySelector('.cancel');
    this.figures = root.querySelector('.figures');
    this.pictures = root.querySelector('.pictures');
    this.files = root.querySelector('.files');
    this.root = root;
    this.words = words;
    this.timer = null;
    this.cancelButton.onclick = () => this.cancel();
  }

  // A new run: nothing of the previous job stays on screen.
  start() {
    this.stopClock();
    this.jobId = null;
    this.jobStatus = 'starting';
    this.note = '';
    this.root.dataset.state = 'running';
    this.root.dataset.job = '';
    this.status.classList.remove('failed', 'cancelled');
    this.bar.style.width = '0';
    this.figures.innerHTML = this.pictures.innerHTML = this.files.innerHTML = '';
    this.t0 = performance.now();
    this.showClock();
    this.timer = setInterval(() => this.showClock(), 1000);
  }

  // Back to an empty view with a message (no job), e.g. when an example is loaded.
  reset(message = '') {
    this.stopClock();
    this.jobId = null;
    this.root.dataset.state = '';
    this.root.dataset.job = '';
    this.status.classList.remove('failed', 'cancelled');
    this.bar.style.width = '0';
    this.figures.innerHTML = this.pictures.innerHTML = this.files.innerHTML = '';
    this.status.textContent = message;
  }

  started(id) {
    this.jobId = id;
    this.cancelButton.disabled = false;
  }

  update(job) {
    this.bar.style.width = Math.round(100 * (job.progress || 0)) + '%';
    this.jobStatus = this.cancelling && job.status === 'running' ? 'cancelling' : job.status;
    this.note = job.note || '';
    this.showClock();
  }

  elapsed() {
    return Math.floor((performance.now() - this.t0) / 1000);
  }

  // "running · 0:12 — note", redrawn every second whether or not the job reports progress.
  showClock() {
    const s = this.elapsed();
    this.status.dataset.elapsed = s;
    this.status.textContent = `${this.jobStatus} · ${clock(s)}${this.note ? ' — ' + this.note : ''}`;
  }

  stopClock() {
    clearInterval(this.timer);
    this.timer = null;
    this.cancelling = false;
    this.cancelButton.disabled = true;
  }

  async cancel() {
    if (!this.jobId) return;
    this.cancelling = true;
    this.cancelButton.disabled = true;
    this.jobStatus = 'cancelling';
    this.showClock();
    try {
      await api(`/api/jobs/${this.jobId}/cancel`, { method: 'POST' });
    } catch (e) {
      this.status.textContent = 'could not cancel: ' + e.message;
    }
  }

  // formats: figure name → function(value) → text, for figures better read otherwise (a percentage).
  // under: only the files directly in that folder of the job ('' the top folder), offered under
  // their names there (a shelf variation's shelf.json rather than variations/02/shelf.json).
  finish(job, { pictures = true, skipFigures = [], formats = {}, under = null } = {}) {
    this.update(job);
    const s = this.elapsed();
    this.stopClock();
    this.root.dataset.state = job.status;
    this.figures.innerHTML = this.pictures.innerHTML = this.files.innerHTML = '';
    if (job.status !== 'done') {
      this.bar.style.width = '0';
      if (job.status === 'cancelled') {
        this.status.classList.add('cancelled');
        this.status.textContent = `cancelled after ${clock(s)}`;
      } else {
        this.status.classList.add('failed');
        this.status.textContent = `failed: ${this.inUserWords(job.error || 'no result')}`;
      }
      return;
    }
    this.status.classList.remove('failed', 'cancelled');
    this.status.textContent = `done in ${clock(s)}${job.note ? ' — ' + job.note : ''}`;
    this.root.dataset.job = job.id;
    const rows = [];
    for (const [k, v] of Object.entries(job.figures || {})) {
      const isObject = (x) => typeof x === 'object' && x !== null;
      if (skipFigures.includes(k) || (isObject(v) && !Array.isArray(v)) || (Array.isArray(v) && v.some(isObject))) continue;
      const shown = formats[k] ? formats[k](v) : Array.isArray(v) ? (v.length > 8 ? `[${v.length} values]` : v.map(fmt).join(', ')) : fmt(v);
      rows.push(`<tr><td>${escapeHtml(k)}</td><td>${escapeHtml(shown)}</td></tr>`);
    }
    this.figures.innerHTML = rows.join('');
    const files = (job.files || []).map((f) => ({ ...f, shown: f.name }))
      .filter((f) => under === null || (f.name.startsWith(under) && !f.name.slice(under.length).includes('/')))
      .map((f) => (under === null ? f : { ...f, shown: f.name.slice(under.length) }));
    if (pictures)
      for (const f of files.filter((f) => /\.(png|svg)$/.test(f.shown) && !f.shown.includes('/')))
        this.pictures.insertAdjacentHTML('beforeend',
          `<figure><img src="${fileUrl(job, f.name)}" alt="${escapeHtml(f.shown)}"><figcaption>${escapeHtml(f.shown)}</figcaption></figure>`);
    this.files.innerHTML = files.length ? 'Download: ' + files.map((f) =>
      `<a href="${fileUrl(job, f.name)}?download=1" download="${escapeHtml(f.shown.split('/').pop())}" data-name="${escapeHtml(f.shown)}">${escapeHtml(f.shown)}</a>`).join('') : '';
  }

  inUserWords(message) {
    let m = String(message).replace(/^fabsynth: error: /, '').replace(/^params: /, '');
    for (const [pattern, replacement] of this.words) m = m.replace(pattern, replacement);
    return m;
  }

  // Runs one job of a tab: `clear` wipes the tab's own drawing of the last result, `body` starts
  // the job (runJob with view: this), shows its results and returns it. The button is disabled
  // meanwhile; `marker.dataset.state` follows the job (running, then done, failed or cancelled),
  // which is what the browser tests wait on.
  async run(button, marker, body, { clear = () => {} } = {}) {
    button.disabled = true;
    clear();
    this.start();
    marker.dataset.state = 'running';
    try {
      const job = await body();
      marker.dataset.state = job.status;
    } catch (e) {
      this.fail(e.message);
      marker.dataset.state = 'failed';
    } finally {
      button.disabled = false;
    }
  }

  fail(message) {
    this.stopClock();
    this.root.dataset.state = 'failed';
    this.bar.style.width = '0';
    this.status.classList.add('failed');
    this.status.textContent = this.inUserWords(message);
  }
}

function clock(s) {
  return `${Math.floor(s / 60)}:${String(s % 60).padStart(2, '0')}`;
}

function fmt(v) {
  if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(5);
  return String(v);
}
