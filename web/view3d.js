// A small three.js viewer: perspective camera orbiting a target (drag empty space to turn, wheel
// to zoom), picking of meshes for tabs that drag things, render on demand. three.js comes from
// web/vendor/ (copied from npm by scripts/web-deps.sh), never from the network.
let threePromise = null;

export function loadThree() {
  threePromise ||= import('./vendor/three.module.js').catch(() => null);
  return threePromise;
}

export class View3D {
  constructor(THREE, canvas) {
    this.THREE = THREE;
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setClearColor(0xf7f7f4);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, 1, 1e6);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x888877, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, 2, 3);
    this.scene.add(sun);
    this.content = new THREE.Group();
    this.scene.add(this.content);
    this.target = new THREE.Vector3();
    this.orbit = { theta: -0.5, phi: 1.2, radius: 1000 };
    this.onDragStart = null;  // (event, hit) → a drag handler {move(ev), end(ev)} or null
    this.raycaster = new THREE.Raycaster();
    this._bindPointer();
    this.render();
  }

  clear() {
    for (const c of [...this.content.children]) {
      this.content.remove(c);
      c.traverse?.((o) => { o.geometry?.dispose(); o.material?.map?.dispose(); });
    }
  }

  box(min, max, { color = 0x8899aa, opacity = 1, edges = true, userData = {} } = {}) {
    const T = this.THREE;
    const size = [max[0] - min[0], max[1] - min[1], max[2] - min[2]];
    const geo = new T.BoxGeometry(...size.map((v) => Math.max(v, 0.1)));
    const mat = new T.MeshStandardMaterial({ color, transparent: opacity < 1, opacity, roughness: 0.8 });
    const mesh = new T.Mesh(geo, mat);
    mesh.position.set((min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2);
    mesh.userData = userData;
    if (edges) mesh.add(new T.LineSegments(new T.EdgesGeometry(geo), new T.LineBasicMaterial({ color: 0x333333, transparent: true, opacity: 0.5 })));
    this.content.add(mesh);
    return mesh;
  }

  // Frames a box (min, max in scene units) and keeps the current viewing direction.
  fit(min, max) {
    const T = this.THREE;
    this.target.set((min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2);
    const r = new T.Vector3(max[0] - min[0], max[1] - min[1], max[2] - min[2]).length() / 2;
    this.orbit.radius = Math.max(1, r / Math.sin((this.camera.fov * Math.PI) / 360)) * 0.8;
    this.render();
  }

  render() {
    const { theta, phi, radius } = this.orbit;
    this.camera.position.set(
      this.target.x + radius * Math.sin(phi) * Math.sin(theta),
      this.target.y + radius * Math.cos(phi),
      this.target.z + radius * Math.sin(phi) * Math.cos(theta));
    this.camera.lookAt(this.target);
    this.camera.updateProjectionMatrix();
    this.renderer.render(this.scene, this.camera);
  }

  // Scene point under the pointer on the plane through `point` facing the camera.
  pointOnViewPlane(ev, point) {
    const T = this.THREE;
    this._setRay(ev);
    const normal = this.camera.getWorldDirection(new T.Vector3());
    const plane = new T.Plane().setFromNormalAndCoplanarPoint(normal, point);
    return this.raycaster.ray.intersectPlane(plane, new T.Vector3());
  }

  pick(ev) {
    this._setRay(ev);
    const hits = this.raycaster.intersectObjects(this.content.children, false);
    return hits.find((h) => h.object.userData.draggable) || null;
  }

  _setRay(ev) {
    const r = this.canvas.getBoundingClientRect();
    const ndc = new this.THREE.Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
  }

  _bindPointer() {
    let drag = null, last = null;
    this.canvas.addEventListener('pointerdown', (ev) => {
      const hit = this.pick(ev);
      drag = hit && this.onDragStart ? this.onDragStart(ev, hit) : null;
      last = { x: ev.clientX, y: ev.clientY };
      this.canvas.setPointerCapture(ev.pointerId);
    });
    this.canvas.addEventListener('pointermove', (ev) => {
      if (!last) return;
      if (drag) { drag.move(ev); this.render(); return; }
      this.orbit.theta -= (ev.clientX - last.x) * 0.008;
      this.orbit.phi = Math.min(3.0, Math.max(0.1, this.orbit.phi - (ev.clientY - last.y) * 0.008));
      last = { x: ev.clientX, y: ev.clientY };
      this.render();
    });
    const end = (ev) => {
      if (drag) drag.end(ev);
      drag = last = null;
    };
    this.canvas.addEventListener('pointerup', end);
    this.canvas.addEventListener('pointercancel', end);
    this.canvas.addEventListener('wheel', (ev) => {
      ev.preventDefault();
      this.orbit.radius *= Math.exp(ev.deltaY * 0.001);
      this.render();
    }, { passive: false });
  }
}

// Fraction of canvas pixels that differ from its corner colour (tests: "the canvas is not empty").
export function canvasCoverage(canvas) {
  const c = document.createElement('canvas');
  c.width = canvas.width; c.height = canvas.height;
  const g = c.getContext('2d');
  g.drawImage(canvas, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  let n = 0;
  for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - d[0]) + Math.abs(d[i + 1] - d[1]) + Math.abs(d[i + 2] - d[2]) > 24) ++n;
  return n / (d.length / 4);
}
