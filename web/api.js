// The server's JSON API: session (CSRF token), jobs (start, poll until done), output files.
let csrf = null;

export async function session() {
  const s = await api('/api/session');
  csrf = s.csrf;
  return s;
}

export async function api(path, { method = 'GET', json, form } = {}) {
  const headers = {};
  let body;
  if (method !== 'GET') headers['X-CSRF-Token'] = csrf || '';
  if (json !== undefined) {
    headers['Content-Type'] = 'application/json';
    body = JSON.stringify(json);
  } else if (form) {
    body = form;
  }
  const res = await fetch(path, { method, headers, body, credentials: 'same-origin' });
  const type = res.headers.get('Content-Type') || '';
  const data = type.startsWith('application/json') ? await res.json() : await res.text();
  if (!res.ok) throw new Error((data && data.error) || `HTTP ${res.status}`);
  return data;
}

// Starts a job and follows it until it ends: the server's event stream, or polling once a second
// when the stream is refused (too many listeners) or breaks. `view` (a JobView) learns the job's
// id (for Cancel) and every update; onUpdate(job) too. Resolves with the final job (status done,
// failed or cancelled). `files` (File objects) go up as multipart.
export async function runJob(pipeline, params, { files = [], example = false, onUpdate = () => {}, view = null } = {}) {
  let started;
  if (files.length) {
    const form = new FormData();
    form.append('params', JSON.stringify(params));
    if (example) form.append('example', '1');
    for (const f of files) form.append('file', f, f.name);
    started = await api('/api/' + pipeline, { method: 'POST', form });
  } else {
    started = await api('/api/' + pipeline, { method: 'POST', json: { params, example } });
  }
  if (view) view.started(started.id);
  return follow(started.id, (job) => {
    if (view) view.update(job);
    onUpdate(job);
  });
}

const active = (job) => job.status === 'queued' || job.status === 'running';

function follow(id, onUpdate) {
  return new Promise((resolve, reject) => {
    let last = -1, ended = false;
    const seen = (job) => {
      if (ended) return true;
      if (job.version !== last) {
        last = job.version;
        onUpdate(job);
      }
      if (active(job)) return false;
      ended = true;
      resolve(job);
      return true;
    };
    const poll = async () => {
      while (!ended) {
        let job;
        try {
          job = await api('/api/jobs/' + id);
        } catch (e) {
          ended = true;
          return reject(e);
        }
        if (seen(job)) return;
        await new Promise((r) => setTimeout(r, 1000));
      }
    };
    if (typeof EventSource === 'undefined') return poll();
    const stream = new EventSource('/api/jobs/' + id + '/events');
    stream.onmessage = (ev) => {
      let job;
      try { job = JSON.parse(ev.data); } catch { return; }
      if (seen(job)) stream.close();
    };
    stream.onerror = () => {
      stream.close();
      poll();
    };
  });
}

export function fileUrl(job, name) {
  return `/api/jobs/${job.id}/files/${name.split('/').map(encodeURIComponent).join('/')}`;
}

export async function fetchText(job, name) {
  const r = await fetch(fileUrl(job, name));
  if (!r.ok) throw new Error(`cannot fetch ${name}`);
  return r.text();
}

export async function fetchJson(job, name) {
  return JSON.parse(await fetchText(job, name));
}

export function escapeHtml(s) {
  return String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]);
}
