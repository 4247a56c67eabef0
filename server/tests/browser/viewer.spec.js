// The viewer in a real browser: it loads, a click sets the goal and a start and a path
// appears, a painted wall reroutes the path, and anytime levels arrive coarsest first.
const { test, expect } = require('@playwright/test');
const { spawn } = require('child_process');
const path = require('path');

const CLI = process.env.HBVP_CLI || path.resolve(__dirname, '../../../build/test/apps/hbvp');
const DATA = process.env.HBVP_DATA_DIR || path.resolve(__dirname, '../../../data');
const OUT = process.env.HBVP_OUT_DIR || path.resolve(__dirname, '../../../build');

// `hbvp serve MAP --port 0` in the background; resolves to its URL once it prints it.
function serve(map, goal) {
  const proc = spawn(CLI, ['serve', path.join(DATA, 'maps', map), '--goal', goal, '--port', '0']);
  const url = new Promise((resolve, reject) => {
    let out = '';
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/[^ ]+\//);
      if (m) resolve(m[0]);
    });
    proc.on('exit', (code) => reject(new Error(`hbvp serve exited ${code}`)));
  });
  return { proc, url };
}

// Clicks cell (x, y) of the map in the page's current view.
async function clickCell(page, x, y) {
  const p = await page.evaluate(([cx, cy]) => {
    const r = document.getElementById('canvas').getBoundingClientRect();
    const v = window.hbvpView;
    return { x: r.left + v.ox + (cx + 0.5) * v.s, y: r.top + v.oy + (cy + 0.5) * v.s };
  }, [x, y]);
  await page.mouse.click(p.x, p.y);
}

async function dragCells(page, from, to) {
  const pts = await page.evaluate(([a, b]) => {
    const r = document.getElementById('canvas').getBoundingClientRect();
    const v = window.hbvpView;
    const at = ([cx, cy]) => ({ x: r.left + v.ox + (cx + 0.5) * v.s, y: r.top + v.oy + (cy + 0.5) * v.s });
    return [at(a), at(b)];
  }, [from, to]);
  await page.mouse.move(pts[0].x, pts[0].y);
  await page.mouse.down();
  await page.mouse.move(pts[1].x, pts[1].y, { steps: 12 });
  await page.mouse.up();
}

const planCount = (page) => page.evaluate(() => window.hbvpState.plans);

// Opens the page, sets the goal at cell (x, y) with the goal tool, and waits for the map's
// own level (level 0) of the anytime solve.
async function openAndSetGoal(page, url, x, y) {
  await page.goto(url);
  await page.waitForFunction(() => window.hbvpState.ready && window.hbvpState.listening);
  await page.check('input[value=goal]');
  await clickCell(page, x, y);
  await page.waitForFunction(() => window.hbvpState.levels.some((l) => l.level === 0));
}

test.describe('arena2', () => {
  let server;
  test.beforeAll(() => { server = serve('arena2.map', '1,112'); });
  test.afterAll(() => server.proc.kill('SIGINT'));

  test('the page loads with the map and its field', async ({ page }) => {
    await page.goto(await server.url);
    await page.waitForFunction(() => window.hbvpState && window.hbvpState.ready);
    await expect(page.locator('#mapinfo')).toHaveText('281 x 209 cells');
    const s = await page.evaluate(() => ({ w: window.hbvpState.fieldW, n: window.hbvpState.field.length }));
    expect(s).toEqual({ w: 281, n: 281 * 209 });
  });

  test('a click sets the goal, another a start, and a path appears', async ({ page }) => {
    await openAndSetGoal(page, await server.url, 60, 100);
    await page.check('input[value=start]');
    const before = await planCount(page);
    await clickCell(page, 268, 190);
    await page.waitForFunction((n) => window.hbvpState.plans > n, before);
    const p = await page.evaluate(() => window.hbvpState.paths[0]);
    expect(p.reached).toBe(true);
    expect(p.points.length).toBeGreaterThan(10);
    const end = p.points[p.points.length - 1];
    expect(Math.hypot(end[0] - 60, end[1] - 100)).toBeLessThanOrEqual(1.5);
    await expect(page.locator('#readout')).toContainText('path 1:');
    // With the A* overlay and a second start: the picture of docs/viewer.md.
    await page.check('#astar');
    await page.waitForFunction(() => window.hbvpState.astar.length === 1);
    const n = await planCount(page);
    await clickCell(page, 110, 160);
    await page.waitForFunction((k) => window.hbvpState.plans > k && window.hbvpState.paths.length === 2 &&
                                      window.hbvpState.astar.length === 2, n);
    await page.screenshot({ path: path.join(OUT, 'viewer-arena2.png') });
  });

  test('anytime levels arrive coarsest first, each with its ready time', async ({ page }) => {
    await openAndSetGoal(page, await server.url, 150, 60);
    const levels = await page.evaluate(() => window.hbvpState.levels);
    expect(levels.length).toBeGreaterThanOrEqual(3);
    expect(levels.map((l) => l.level)).toEqual([...levels.map((l) => l.level)].sort((a, b) => b - a));
    expect(levels[levels.length - 1].level).toBe(0);
    for (let k = 1; k < levels.length; ++k) expect(levels[k].ready_ms).toBeGreaterThanOrEqual(levels[k - 1].ready_ms);
    await expect(page.locator('#levels')).toContainText('level 0');
  });
});

test.describe('two_routes', () => {
  let server;
  test.beforeAll(() => { server = serve('two_routes.map', '3,3'); });
  test.afterAll(() => server.proc.kill('SIGINT'));

  test('a wall painted across the short corridor reroutes the path', async ({ page, request }) => {
    const url = await server.url;
    await page.goto(url);
    await page.waitForFunction(() => window.hbvpState.ready);
    await page.check('input[value=start]');
    let n = await planCount(page);
    await clickCell(page, 60, 3);
    await page.waitForFunction((k) => window.hbvpState.plans > k, n);
    const short = await page.evaluate(() => window.hbvpState.paths[0]);
    expect(short.reached).toBe(true);
    expect(Math.max(...short.points.map((q) => q[1]))).toBeLessThan(6);  // the upper corridor

    await page.check('input[value=wall]');
    n = await planCount(page);
    await dragCells(page, [30, 1], [30, 4]);
    await page.waitForFunction((k) => window.hbvpState.plans > k && window.hbvpState.edits > 0, n);
    const state = await page.evaluate(() => ({ p: window.hbvpState.paths[0], e: window.hbvpState.lastEdit }));
    expect(state.e.cells_changed).toBeGreaterThanOrEqual(4);
    expect(state.e.valid_fraction).toBe(1);
    expect(state.p.reached).toBe(true);
    expect(Math.max(...state.p.points.map((q) => q[1]))).toBeGreaterThan(35);  // the lower one
    expect(state.p.length_cells).toBeGreaterThan(short.length_cells + 20);

    // The API agrees: the server's map has the wall, and its plan takes the long way.
    const plan = await (await request.post(url + 'api/plan', { data: { starts: [[60, 3]] } })).json();
    expect(plan.paths[0].length_cells).toBeCloseTo(state.p.length_cells, 6);
    const cells = Buffer.from(await (await request.get(url + 'api/occupancy')).body());
    for (let y = 1; y <= 4; ++y) expect(cells[y * 64 + 30]).toBe(1);
    await page.screenshot({ path: path.join(OUT, 'viewer.png') });
  });
});
