// STL (binary or ASCII) → Float32Array of triangle vertex positions (x, y, z per vertex).
export function parseStl(buffer) {
  const bytes = new Uint8Array(buffer);
  const view = new DataView(buffer);
  if (bytes.length >= 84) {
    const n = view.getUint32(80, true);
    if (84 + n * 50 === bytes.length) {
      const out = new Float32Array(n * 9);
      for (let t = 0; t < n; ++t)
        for (let k = 0; k < 9; ++k) out[t * 9 + k] = view.getFloat32(84 + t * 50 + 12 + k * 4, true);
      return out;
    }
  }
  const text = new TextDecoder().decode(bytes);
  const v = [];
  for (const m of text.matchAll(/vertex\s+(\S+)\s+(\S+)\s+(\S+)/g)) v.push(Number(m[1]), Number(m[2]), Number(m[3]));
  return new Float32Array(v);
}
