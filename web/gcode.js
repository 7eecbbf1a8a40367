// Reads the G-code fabsynth (and PrusaSlicer) writes into layers of segments tagged with the
// feature type (;TYPE:), the extruder (T<n>) and whether it extrudes or travels.
export function parseGcode(text) {
  const layers = [];
  let layer = null, type = 'Unknown', tool = 0, x = 0, y = 0, e = 0, relE = false, z = 0;
  const newLayer = (zz) => { layer = { z: zz, segments: [] }; layers.push(layer); };
  for (const raw of text.split('\n')) {
    const line = raw.trim();
    if (line.startsWith(';')) {
      if (line === ';LAYER_CHANGE') newLayer(z);
      else if (line.startsWith(';Z:')) { z = Number(line.slice(3)); if (layer) layer.z = z; }
      else if (line.startsWith(';TYPE:')) type = line.slice(6);
      continue;
    }
    const code = line.split(';')[0].trim();
    if (!code) continue;
    const words = code.split(/\s+/);
    const cmd = words[0];
    if (/^T\d+$/.test(cmd)) { tool = Number(cmd.slice(1)); continue; }
    if (cmd === 'M83') relE = true;
    if (cmd === 'M82') relE = false;
    if (cmd === 'G92') for (const w of words.slice(1)) if (w[0] === 'E') e = Number(w.slice(1));
    if (cmd !== 'G0' && cmd !== 'G1') continue;
    let nx = x, ny = y, ne = e, hasE = false;
    for (const w of words.slice(1)) {
      const v = Number(w.slice(1));
      if (w[0] === 'X') nx = v;
      else if (w[0] === 'Y') ny = v;
      else if (w[0] === 'Z') z = v;
      else if (w[0] === 'E') { ne = relE ? e + v : v; hasE = true; }
    }
    if (!layer) newLayer(z);
    if (nx !== x || ny !== y) {
      const extruding = hasE && ne > e + 1e-9;
      layer.segments.push({ x0: x, y0: y, x1: nx, y1: ny, type: extruding ? type : 'Travel', tool });
    }
    x = nx; y = ny; e = ne;
  }
  return layers.filter((l) => l.segments.length);
}
