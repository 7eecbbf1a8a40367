// The G-code in 3D: every extruding segment of every layer as a line at its layer's height, in one
// buffer ordered by layer so that a layer range is a draw range. Colours by feature type or by
// extruder; travels are left out. G-code (x, y, z) is scene (x, z, -y): the scene's y is up.
export class GcodeView3D {
  constructor(view, layers) {
    const T = view.THREE;
    this.view = view;
    this.layerStart = [];  // first vertex of each layer
    const pos = [], segs = [];
    for (const l of layers) {
      this.layerStart.push(pos.length / 3);
      for (const s of l.segments) {
        if (s.type === 'Travel') continue;
        pos.push(s.x0, l.z, -s.y0, s.x1, l.z, -s.y1);
        segs.push(s);
      }
    }
    this.layerStart.push(pos.length / 3);
    this.segments = segs;
    this.geometry = new T.BufferGeometry();
    this.geometry.setAttribute('position', new T.Float32BufferAttribute(pos, 3));
    this.geometry.setAttribute('color', new T.Float32BufferAttribute(new Float32Array(pos.length), 3));
    const lines = new T.LineSegments(this.geometry, new T.LineBasicMaterial({ vertexColors: true }));
    view.clear();
    view.content.add(lines);
    this.geometry.computeBoundingBox();
    const b = this.geometry.boundingBox;
    if (segs.length) view.fit(b.min.toArray(), b.max.toArray());
  }

  // colorOf(segment) → CSS colour; vertex colours are in three's linear working space.
  colour(colorOf) {
    const T = this.view.THREE;
    const c = new T.Color(), cache = new Map();
    const a = this.geometry.getAttribute('color');
    this.segments.forEach((s, k) => {
      const css = colorOf(s);
      if (!cache.has(css)) cache.set(css, c.set(css).toArray());
      const [r, g, b] = cache.get(css);
      a.setXYZ(2 * k, r, g, b);
      a.setXYZ(2 * k + 1, r, g, b);
    });
    a.needsUpdate = true;
    this.view.render();
  }

  // Layers from..to (0-based, inclusive) only.
  range(from, to) {
    const s = this.layerStart;
    const a = s[Math.max(0, Math.min(from, s.length - 1))], b = s[Math.max(0, Math.min(to + 1, s.length - 1))];
    this.geometry.setDrawRange(a, Math.max(0, b - a));
    this.view.render();
  }
}
