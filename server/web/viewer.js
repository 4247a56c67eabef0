// The hbvp viewer: the map and ln q on a canvas that pans and zooms, starts and goals set with
// the mouse, obstacles painted and erased, anytime levels as the server pushes them. No
// libraries, no network beyond this server. Cells are the CLI's (x, y): x the column, y the row.
'use strict';

const state = {
  map: null,        // GET /api/map
  cells: null,      // Uint8Array: 0 free, 1 obstacle, 2 unknown
  field: null,      // Float32Array of ln q at `fieldScale` map cells per cell
  fieldW: 0, fieldH: 0, fieldScale: 1, fieldLevel: 0,
  goals: [], starts: [], paths: [], astar: [],
  levels: [],       // the "level" events of the last goal change, in arrival order
  replans: [],      // the "replan" events
  lastPlan: null, lastEdit: null, plans: 0, edits: 0, errors: [],
};
window.hbvpState = state;  // for tests and the console

const canvas = document.getElementById('canvas');
const ctx = canvas.getContext('2d');
const image = document.createElement('canvas');  // the map at one pixel per cell
const view = { s: 1, ox: 0, oy: 0 };              // screen = o + (cell + 0.5) * s
window.hbvpView = view;
const $ = (id) => document.getElementById(id);

// --- the server's API --------------------------------------------------------------------

async function api(path, body) {
  const init = body === undefined ? {} : {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
  };
  const res = await fetch(path, init);
  if (!res.ok) {
    const err = await res.json().catch(() => ({ error: res.statusText }));
    state.errors.push(err.error);
    showError(err.error);
    throw new Error(err.error);
  }
  return res;
}

function settings() {
  const a = Number($('angle').value) * Math.PI / 180;
  return {
    epsilon: Number($('epsilon').value),
    direction: [Math.round(Math.cos(a) * 1e6) / 1e6, Math.round(Math.sin(a) * 1e6) / 1e6],
    method: $('method').value,
    astar: $('astar').checked,
  };
}

let planInFlight = null, planAgain = false;
// One plan request at a time; a drag that moves faster sends its latest state when the
// previous answer is back.
async function plan(extra = {}) {
  if (planInFlight) { planAgain = true; return planInFlight; }
  planInFlight = (async () => {
    try {
      const res = await api('/api/plan', { starts: state.starts, ...settings(), ...extra });
      const out = await res.json();
      state.lastPlan = out;
      state.paths = out.paths;
      state.astar = out.astar || [];
      state.plans += 1;
      showSolve(out);
      draw();
    } catch (e) { /* shown */ }
    planInFlight = null;
    if (planAgain) { planAgain = false; await plan(); }
  })();
  return planInFlight;
}

async function edit(set, rects) {
  try {
    const res = await api('/api/edit', { set, rects });
    state.lastEdit = await res.json();
    state.edits += 1;
    await loadCells();
    await loadField();
    await plan();
  } catch (e) { /* shown */ }
}

async function loadCells() {
  const res = await api('/api/occupancy');
  state.cells = new Uint8Array(await res.arrayBuffer());
}

async function loadField(level) {
  const res = await api('/api/field' + (level === undefined ? '' : '?level=' + level));
  const w = Number(res.headers.get('X-Hbvp-Width')), h = Number(res.headers.get('X-Hbvp-Height'));
  const data = new Float32Array(await res.arrayBuffer());
  const lv = Number(res.headers.get('X-Hbvp-Level'));
  // A coarse level never replaces a finer field of the same goal change.
  if (level !== undefined && lv > 0 && state.field && state.fieldLevel < lv &&
      state.levelsVersion === Number(res.headers.get('X-Hbvp-Version'))) return;
  Object.assign(state, { field: data, fieldW: w, fieldH: h, fieldLevel: lv,
                         fieldScale: Number(res.headers.get('X-Hbvp-Scale')) });
  render();
}

// --- drawing -----------------------------------------------------------------------------

// viridis, five stops: dark far from the goal, bright near it (as the CLI's PNG).
const STOPS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
function colour(t) {
  const x = Math.min(Math.max(t, 0), 1) * (STOPS.length - 1), i = Math.min(Math.floor(x), 3);
  const f = x - i, a = STOPS[i], b = STOPS[i + 1];
  return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])];
}

// The map and field into `image`, one pixel per map cell: done once per new field, so that
// panning and zooming only redraw an image.
function render() {
  const { width: W, height: H } = state.map;
  image.width = W; image.height = H;
  const ictx = image.getContext('2d');
  const img = ictx.createImageData(W, H);
  let lo = 0;
  if (state.field) for (const v of state.field) if (v > -Infinity && v < lo) lo = v;
  const px = img.data;
  for (let y = 0; y < H; ++y) {
    for (let x = 0; x < W; ++x) {
      const i = y * W + x, c = state.cells ? state.cells[i] : 0;
      let rgb;
      if (c === 1) rgb = [18, 18, 22];
      else if (c === 2) rgb = [110, 110, 110];
      else if (!state.field) rgb = [60, 60, 66];
      else {
        const s = state.fieldScale;
        const fx = Math.min(Math.floor(x / s), state.fieldW - 1), fy = Math.min(Math.floor(y / s), state.fieldH - 1);
        const v = state.field[fy * state.fieldW + fx];
        rgb = v === -Infinity ? [55, 55, 60] : colour(lo < 0 ? 1 - v / lo : 1);
      }
      px[4 * i] = rgb[0]; px[4 * i + 1] = rgb[1]; px[4 * i + 2] = rgb[2]; px[4 * i + 3] = 255;
    }
  }
  ictx.putImageData(img, 0, 0);
  draw();
}

const sx = (x) => view.ox + (x + 0.5) * view.s, sy = (y) => view.oy + (y + 0.5) * view.s;

function polyline(points, style, width, dash) {
  if (!points || points.length < 2) return;
  ctx.strokeStyle = style; ctx.lineWidth = width; ctx.setLineDash(dash || []);
  ctx.beginPath();
  points.forEach(([x, y], k) => (k ? ctx.lineTo(sx(x), sy(y)) : ctx.moveTo(sx(x), sy(y))));
  ctx.stroke();
  ctx.setLineDash([]);
}

function draw() {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * dpr)) { canvas.width = Math.round(w * dpr); canvas.height = Math.round(h * dpr); }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = '#1b1b1f'; ctx.fillRect(0, 0, w, h);
  if (!state.map) return;
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(image, view.ox, view.oy, state.map.width * view.s, state.map.height * view.s);
  state.astar.forEach((a) => a && polyline(a.points, '#ff4040', 1.5, [6, 4]));
  state.paths.forEach((p) => polyline(p.points, p.reached ? '#ffffff' : '#ff9a5a', 2));
  ctx.fillStyle = '#ff30ff';
  for (const [x, y] of state.goals) ctx.fillRect(sx(x) - 4, sy(y) - 4, 8, 8);
  ctx.fillStyle = '#30ff30';
  for (const [x, y] of state.starts) { ctx.beginPath(); ctx.arc(sx(x), sy(y), 4, 0, 2 * Math.PI); ctx.fill(); }
  if (stroke) {
    ctx.fillStyle = stroke.set === 'obstacle' ? 'rgba(0,0,0,0.7)' : 'rgba(255,255,255,0.5)';
    for (const [x0, y0, x1, y1] of stroke.rects) {
      ctx.fillRect(sx(x0) - view.s / 2, sy(y0) - view.s / 2, (x1 - x0 + 1) * view.s, (y1 - y0 + 1) * view.s);
    }
  }
}

function fitView() {
  const w = canvas.clientWidth, h = canvas.clientHeight, { width: W, height: H } = state.map;
  view.s = Math.min(w / W, h / H);
  view.ox = (w - W * view.s) / 2; view.oy = (h - H * view.s) / 2;
}

// --- readouts ----------------------------------------------------------------------------

function showError(msg) { $('readout').innerHTML = '<span class="warn"></span>'; $('readout').firstChild.textContent = msg; }

function showSolve(out) {
  const s = out.solve;
  const lines = [`${s.method}: ${s.reason}, ${s.path}, ${s.iterations} ${s.method === 'hbvp' ? 'cycles' : 'sweeps'}`,
                 `solve ${s.time_ms.toFixed(1)} ms, residual ${s.max_relative_residual.toExponential(1)}`];
  if (out.warning) lines.push('! ' + out.warning);
  out.paths.forEach((p, k) => lines.push(p.reached
    ? `path ${k + 1}: ${p.length_cells.toFixed(1)} cells, clearance ${p.min_clearance_cells.toFixed(2)}`
    : `path ${k + 1}: not reached (${p.reason})`));
  (out.astar || []).forEach((a, k) => a && lines.push(`A* ${k + 1}: ${a.found ? a.length_cells.toFixed(1) + ' cells' : 'no path'}`));
  if (state.lastEdit) {
    const e = state.lastEdit;
    lines.push(`replan: ${e.cells_changed} cells, ${e.warm ? 'warm' : 'cold'}, ${e.time_ms.toFixed(1)} ms, valid ${(100 * e.valid_fraction).toFixed(2)}%`);
  }
  $('readout').textContent = lines.join('\n');
}

function showLevels() {
  $('levels').textContent = state.levels.map((l) => `level ${l.level} (${l.width}x${l.height}) at ${l.ready_ms.toFixed(1)} ms`).join('\n');
}

// --- the mouse ---------------------------------------------------------------------------

const cellAt = (e) => {
  const r = canvas.getBoundingClientRect();
  return [Math.round((e.clientX - r.left - view.ox) / view.s - 0.5), Math.round((e.clientY - r.top - view.oy) / view.s - 0.5)];
};
const inside = ([x, y]) => state.map && x >= 0 && y >= 0 && x < state.map.width && y < state.map.height;
const tool = () => document.querySelector('input[name=tool]:checked').value;

let drag = null, stroke = null;

function stamp([x, y]) {
  const b = Number($('brush').value), h = Math.floor((b - 1) / 2), W = state.map.width, H = state.map.height;
  const r = [Math.max(0, x - h), Math.max(0, y - h), Math.min(W - 1, x - h + b - 1), Math.min(H - 1, y - h + b - 1)];
  const last = stroke.rects[stroke.rects.length - 1];
  if (!last || last.some((v, k) => v !== r[k])) stroke.rects.push(r);
}

canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('mousedown', (e) => {
  const c = cellAt(e);
  if (e.button !== 0 || e.shiftKey) { drag = { pan: true, x: e.clientX, y: e.clientY }; return; }
  if (!inside(c)) return;
  const t = tool();
  if (t === 'goal') {
    state.goals = [c];
    state.levels = [];
    plan({ goals: [c] });
  } else if (t === 'start') {
    state.starts.push(c);
    drag = { start: state.starts.length - 1 };
    plan();
  } else {
    stroke = { set: t === 'wall' ? 'obstacle' : 'free', rects: [] };
    stamp(c);
    draw();
  }
});
window.addEventListener('mousemove', (e) => {
  const c = cellAt(e);
  hover(c);
  if (drag && drag.pan) {
    view.ox += e.clientX - drag.x; view.oy += e.clientY - drag.y; drag.x = e.clientX; drag.y = e.clientY; draw();
  } else if (drag && drag.start !== undefined && inside(c)) {
    const s = state.starts[drag.start];
    if (s[0] !== c[0] || s[1] !== c[1]) { state.starts[drag.start] = c; draw(); plan(); }
  } else if (stroke && inside(c)) {
    stamp(c); draw();
  }
});
window.addEventListener('mouseup', () => {
  drag = null;
  if (stroke) {
    const s = stroke;
    stroke = null;
    if (s.rects.length) edit(s.set, s.rects);
  }
});
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  const r = canvas.getBoundingClientRect(), mx = e.clientX - r.left, my = e.clientY - r.top;
  const k = Math.exp(-e.deltaY * 0.0015);
  view.ox = mx - (mx - view.ox) * k; view.oy = my - (my - view.oy) * k; view.s *= k;
  draw();
}, { passive: false });

function hover(c) {
  if (!inside(c)) { $('hover').textContent = ''; return; }
  const [x, y] = c, m = state.map;
  let text = `cell (${x}, ${y})`;
  if (m.resolution) {
    const wx = m.origin[0] + (x + 0.5) * m.resolution, wy = m.origin[1] + (m.height - y - 0.5) * m.resolution;
    text += `\nworld (${wx.toFixed(2)}, ${wy.toFixed(2)}) m`;
  }
  if (state.field) {
    const s = state.fieldScale, v = state.field[Math.floor(y / s) * state.fieldW + Math.floor(x / s)];
    text += `\nln q ${v === -Infinity ? '-inf' : v.toFixed(3)}` + (s > 1 ? ` (level ${state.fieldLevel})` : '');
  }
  $('hover').textContent = text;
}

// --- controls and events -----------------------------------------------------------------

$('brush').addEventListener('input', () => { $('brushv').textContent = $('brush').value; });
$('epsilon').addEventListener('input', () => { $('epsv').textContent = $('epsilon').value; });
$('angle').addEventListener('input', () => { $('anglev').textContent = $('angle').value + '°'; });
for (const id of ['epsilon', 'angle', 'method']) $(id).addEventListener('change', () => { state.levels = []; plan(); });
$('astar').addEventListener('change', () => plan());
$('clear').addEventListener('click', () => { state.starts = []; state.paths = []; state.astar = []; draw(); });
window.addEventListener('resize', draw);

function listen() {
  const events = new EventSource('/api/events');
  events.addEventListener('level', (e) => {
    const d = JSON.parse(e.data);
    if (d.version !== state.levelsVersion) { state.levels = []; state.levelsVersion = d.version; }
    state.levels.push(d);
    showLevels();
    loadField(d.level);
  });
  events.addEventListener('replan', (e) => { state.replans.push(JSON.parse(e.data)); });
  events.addEventListener('open', () => { state.listening = true; });
}

(async function start() {
  state.map = await (await api('/api/map')).json();
  state.goals = state.map.goals;
  $('mapinfo').textContent = `${state.map.width} x ${state.map.height} cells` +
    (state.map.resolution ? `, ${state.map.resolution} m per cell` : '');
  fitView();
  await loadCells();
  await loadField();
  listen();
  state.ready = true;
})();
