// Opens origami-sym's FOLD files in the real Origami Simulator web app (Amanda Ghassaei's, three.js
// + WebGL GPU solver) in headless Debian Chromium, driven by playwright-core, and records what the
// app makes of them (docs/fold-interop.md, "Origami Simulator in the browser").
//
// Usage: node origami_simulator.mjs URL FOLD_DIR RESULTS_JSON [SCREENSHOT_DIR] [--only NAME]
//                                   [--app-version TEXT]
//   URL: a running Origami Simulator, served on loopback by you (this script downloads and builds
//        nothing), e.g. http://127.0.0.1:8715/index.html;
//   FOLD_DIR: from `python3 interop/write_files.py FOLD_DIR`;
//   --only NAME: run only the plan entries whose file contains NAME (e.g. big/); their results
//        replace those of the same files in an existing RESULTS_JSON, the others are kept;
//   --app-version: recorded as is in the JSON (e.g. the simulator's commit).
// Environment: CHROMIUM (default /usr/bin/chromium).
//
// Per file: a fresh browser; the page is loaded, the file is given to the app's own file input
// (#fileSelector -> js/importer.js openFile -> pattern.setFoldData), the app's animation loop is
// paused (globals.simulationRunning = false, what its pause button does) so that the solver runs
// only the steps asked for, through the app's own globals.model.step(n) (what the loop calls every
// frame); the fold percent is set as its slider does. What is read back: the app's model (nodes,
// beams, faces, creases and facets), its "Average vertex error", its fold percent, its warnings
// (#warningMessage), console errors and page errors after the import, its 16-bit index buffer
// against the file's faces, and the geometry of its solver state: dihedral angles by its own
// formula (index.html normalCalc / thetaCalcShader) against fold percent x target, and the shape
// against our reference state after the best rigid motion (Horn's quaternion method).
import fs from "node:fs";
import path from "node:path";
import { chromium } from "playwright-core";

const CHROMIUM_ARGS = [
  "--no-sandbox", // root on this machine
  "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist", // WebGL on the CPU
  // the machine's network is closed: no background connections
  "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update",
  "--disable-sync",
];
const STEP_BATCH = 100; // the app's globals.numSteps: steps per animation frame
const DEG = 180 / Math.PI;

// What is run on each file of write_files.py's set. stages: [fold percent, checkpoints] in turn:
// the percent is set (null keeps the app's own, 60 % after start-up), the solver runs until the
// total of steps at that percent reaches each checkpoint, and the state is read at each; shots:
// [stage index, file name, view] screenshots after the last checkpoint of that stage, the view
// set through the app's own View menu functions (camera along an axis, edges shown or hidden)
// and its camera zoom (7 after start-up); reference: our 3D state the crease pattern folds to at 100 %.
const CONVERGE = [1000, 3000, 10000, 20000];
const PLAN = [
  { file: "small/crease_pattern.fold", reference: "small/reference.fold", stages: [[0.5, [3000]], [1, CONVERGE]],
    shots: [[1, "small_crease_pattern_100.png", {}]] },
  { file: "miura/crease_pattern_3.fold", reference: "miura/reference_3.fold", stages: [[0.5, [3000]], [1, CONVERGE]],
    shots: [[1, "miura_crease_pattern_3_100.png", { zoom: 3 }]] },
  { file: "miura/frames_3.fold", reference: "miura/reference_3.fold", stages: [[1, [3000]]] },
  { file: "miura/reference_3.fold", stages: [[null, [1000, 3000]], [1, [1000, 5000]]] },
  { file: "miura/deformed_3.fold", stages: [[1, [1000, 5000]]] },
  { file: "eggbox/reference_3.fold", stages: [[1, [1000, 5000]]] },
  { file: "eggbox/deformed_3.fold", stages: [[1, [1000, 5000]]] },
  { file: "generic/bent.fold", stages: [[1, [1000, 5000]]] },
  { file: "big/reference.fold", stages: [[1, [200]]], importTimeout: 3600e3,
    shots: [[0, "big_reference_66049.png", {}]] },
];

function parseArgs(argv) {
  const pos = [];
  const opt = {};
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === "--only" || argv[i] === "--app-version") opt[argv[i].slice(2)] = argv[++i];
    else pos.push(argv[i]);
  }
  if (pos.length < 3 || opt.only === "" || Object.values(opt).some((v) => v === undefined)) {
    console.error("usage: node origami_simulator.mjs URL FOLD_DIR RESULTS_JSON [SCREENSHOT_DIR] [--only NAME] [--app-version TEXT]");
    process.exit(2);
  }
  const [url, foldDir, results, shots] = pos;
  if (!/^https?:\/\/(127\.\d+\.\d+\.\d+|localhost|\[::1\])(:\d+)?\//.test(url)) {
    console.error(`URL must be a loopback address (the app served here), not ${url}`);
    process.exit(2);
  }
  if (!fs.existsSync(foldDir)) {
    console.error(`FOLD_DIR ${foldDir} does not exist (write it with python3 interop/write_files.py ${foldDir})`);
    process.exit(2);
  }
  return { url, foldDir, results, shots, only: opt.only, appVersion: opt["app-version"] ?? null };
}

// ---- geometry ----
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => { const n = Math.hypot(...a); return [a[0] / n, a[1] / n, a[2] / n]; };
const rms = (xs) => (xs.length ? Math.sqrt(xs.reduce((s, x) => s + x * x, 0) / xs.length) : 0);
const maxAbs = (xs) => xs.reduce((m, x) => Math.max(m, Math.abs(x)), 0);

function points(flat) {
  const p = [];
  for (let i = 0; i < flat.length; i += 3) p.push([flat[i], flat[i + 1], flat[i + 2]]);
  return p;
}

function centroid(p) {
  const c = [0, 0, 0];
  for (const q of p) { c[0] += q[0]; c[1] += q[1]; c[2] += q[2]; }
  return c.map((x) => x / p.length);
}

function diameter(p) { // bounding-box diagonal: the "size" residuals are divided by
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const q of p) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], q[k]); hi[k] = Math.max(hi[k], q[k]); }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

// Smallest extent of the point cloud across its best-fit plane (0 for a flat sheet), over its size.
function thickness(p) {
  const c = centroid(p);
  const m = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  for (const q of p) { const d = sub(q, c); for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) m[i][j] += d[i] * d[j]; }
  const { values, vectors } = jacobiEigen(m);
  const n = vectors[values.indexOf(Math.min(...values))];
  let lo = Infinity, hi = -Infinity;
  for (const q of p) { const h = dot(sub(q, c), n); lo = Math.min(lo, h); hi = Math.max(hi, h); }
  return (hi - lo) / diameter(p);
}

// Eigen-decomposition of a small symmetric matrix (cyclic Jacobi); vectors[k] goes with values[k].
function jacobiEigen(a0) {
  const n = a0.length;
  const a = a0.map((r) => r.slice());
  const v = a.map((_, i) => a.map((__, j) => (i === j ? 1 : 0)));
  for (let sweep = 0; sweep < 100; sweep++) {
    let off = 0;
    for (let i = 0; i < n; i++) for (let j = i + 1; j < n; j++) off += a[i][j] * a[i][j];
    if (off < 1e-30) break;
    for (let p = 0; p < n; p++) for (let q = p + 1; q < n; q++) {
      if (Math.abs(a[p][q]) < 1e-300) continue;
      const th = (a[q][q] - a[p][p]) / (2 * a[p][q]);
      const t = Math.sign(th || 1) / (Math.abs(th) + Math.sqrt(th * th + 1));
      const c = 1 / Math.sqrt(t * t + 1), s = t * c;
      for (let k = 0; k < n; k++) { const akp = a[k][p], akq = a[k][q]; a[k][p] = c * akp - s * akq; a[k][q] = s * akp + c * akq; }
      for (let k = 0; k < n; k++) { const apk = a[p][k], aqk = a[q][k]; a[p][k] = c * apk - s * aqk; a[q][k] = s * apk + c * aqk; }
      for (let k = 0; k < n; k++) { const vkp = v[k][p], vkq = v[k][q]; v[k][p] = c * vkp - s * vkq; v[k][q] = s * vkp + c * vkq; }
    }
  }
  return { values: a.map((r, i) => r[i]), vectors: a.map((_, k) => v.map((r) => r[k])) };
}

// Distance of p from q after the proper rigid motion that best takes p onto q (Horn 1987, unit
// quaternions: no mirror), as rms and max over the vertices, divided by q's size.
function rigidResidual(p, q) {
  const cp = centroid(p), cq = centroid(q);
  const s = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  for (let i = 0; i < p.length; i++) {
    const a = sub(p[i], cp), b = sub(q[i], cq);
    for (let j = 0; j < 3; j++) for (let k = 0; k < 3; k++) s[j][k] += a[j] * b[k];
  }
  const [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]] = s;
  const n = [
    [xx + yy + zz, yz - zy, zx - xz, xy - yx],
    [yz - zy, xx - yy - zz, xy + yx, zx + xz],
    [zx - xz, xy + yx, -xx + yy - zz, yz + zy],
    [xy - yx, zx + xz, yz + zy, -xx - yy + zz],
  ];
  const { values, vectors } = jacobiEigen(n);
  const [w, x, y, z] = vectors[values.indexOf(Math.max(...values))];
  const r = [
    [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
    [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
    [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
  ];
  const d = p.map((pi, i) => {
    const a = sub(pi, cp);
    const ra = [dot(r[0], a), dot(r[1], a), dot(r[2], a)];
    return Math.hypot(...sub(ra, sub(q[i], cq)));
  });
  const size = diameter(q);
  return { rms: rms(d) / size, max: maxAbs(d) / size };
}

// The app's dihedral angle of each crease (index.html normalCalc: n = normalize((b-a) x (c-a));
// thetaCalcShader: atan2((n1 x d) . n2, n1 . n2), d from the edge's first node to its second),
// against fold percent x target, in degrees, for creases (type 1: M / V) and facets (type 0: F).
function angleDeviation(p, faces, creases, percent) {
  const normal = (f) => { const [a, b, c] = faces[f].map((i) => p[i]); return unit(cross(sub(b, a), sub(c, a))); };
  const dev = { 1: [], 0: [] };
  for (const [n0, n1, f1, f2, target, type] of creases) {
    const m1 = normal(f1), m2 = normal(f2);
    const d = unit(sub(p[n1], p[n0]));
    const theta = Math.atan2(dot(cross(m1, d), m2), Math.max(-1, Math.min(1, dot(m1, m2))));
    dev[type].push((theta - percent * target) * DEG);
  }
  const stats = (xs) => ({ count: xs.length, rms_deg: rms(xs), max_deg: maxAbs(xs) });
  return { creases: stats(dev[1]), facets: stats(dev[0]) };
}

// ---- the app ----
async function openApp(url, timeout) {
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium", headless: true, args: CHROMIUM_ARGS,
  });
  const context = await browser.newContext({ viewport: { width: 800, height: 600 } });
  // the app shows a "Load more origami patterns here!" hint on a first visit (js/main.js cookie)
  await context.addCookies([{ name: "firsttime", value: "true", url }]);
  const page = await context.newPage();
  page.setDefaultTimeout(timeout);
  const log = { phase: "load", console: [], blocked: [] };
  page.on("console", (m) => {
    if (m.type() === "error" || m.type() === "warning") log.console.push({ phase: log.phase, type: m.type(), text: m.text().slice(0, 300) });
  });
  page.on("pageerror", (e) => log.console.push({ phase: log.phase, type: "pageerror", text: String(e.message).slice(0, 300) }));
  // only the served app is reached: anything else (its analytics script) is refused here
  const host = new URL(url).host;
  await page.route("**/*", (route) => {
    const u = new URL(route.request().url());
    if (u.protocol === "data:" || u.protocol === "blob:" || u.host === host) return route.continue();
    log.blocked.push(u.origin + u.pathname);
    return route.abort();
  });
  await page.goto(url);
  await page.waitForFunction(() => window.globals && globals.model && globals.model.getNodes().length > 0 && !globals.needsSync);
  return { browser, page, log };
}

async function importFold(page, log, file) {
  log.phase = "import";
  const name = path.basename(file).split(".")[0]; // js/importer.js: file.name.split(".")[0]
  await page.evaluate(() => { globals.simulationRunning = false; }); // the pause button: the loop only renders
  const t0 = Date.now();
  await page.setInputFiles("#fileSelector", file);
  await page.waitForFunction((n) => globals.filename === n && !globals.needsSync && !globals.simNeedsSync, name, { polling: 500 });
  const seconds = (Date.now() - t0) / 1000;
  log.phase = "solve";
  const app = await page.evaluate(() => {
    const m = globals.model;
    const creases = m.getCreases();
    return {
      nodes: m.getNodes().length,
      beams: m.getEdges().length,
      faces: m.getFaces().length,
      creases: creases.filter((c) => c.type === 1).length,
      facets: creases.filter((c) => c.type === 0).length,
      edge_filters: Object.fromEntries(["numMtns", "numValleys", "numFacets", "numBoundary", "numPassive"].map(
        (id) => [id, document.getElementById(id).textContent])),
      fold_percent: globals.creasePercent,
      warnings: document.getElementById("warningMessage").innerHTML,
      index_buffer: m.getGeometry().index.array.constructor.name,
    };
  });
  return { seconds, app };
}

async function readState(page) {
  return page.evaluate(() => {
    const m = globals.model;
    return {
      positions: Array.from(m.getPositionsArray()),
      scale: globals.scale,
      error: document.getElementById("globalError").textContent,
      fold_percent: globals.creasePercent,
    };
  });
}

async function readTopology(page) {
  return page.evaluate(() => {
    const m = globals.model;
    const faces = m.getFaces().map((f) => [f[0], f[1], f[2]]);
    const creases = m.getCreases().map((c) => [c.edge.nodes[0].getIndex(), c.edge.nodes[1].getIndex(),
      c.face1Index, c.face2Index, c.targetTheta, c.type]);
    return { faces, creases, index: Array.from(m.getGeometry().index.array) };
  });
}

// The app's View menu (js/controls.js #cameraX ... #cameraIso, #edgesVisible, colorMode) and camera zoom.
async function setView(page, view) {
  await page.evaluate(async ({ camera, edges, zoom, colorMode }) => {
    const axis = { x: () => globals.threeView.setCameraX(1), y: () => globals.threeView.setCameraY(1),
      z: () => globals.threeView.setCameraZ(1), iso: () => globals.threeView.setCameraIso() };
    if (camera) axis[camera]();
    if (edges !== undefined) { globals.edgesVisible = edges; globals.model.updateEdgeVisibility(); }
    if (colorMode) { globals.colorMode = colorMode; globals.model.setMeshMaterial(); } // View > Mesh Material
    if (zoom) { globals.threeView.camera.zoom = 7 * zoom; globals.threeView.camera.updateProjectionMatrix(); }
    for (let i = 0; i < 3; i++) await new Promise((r) => requestAnimationFrame(r)); // drawn
  }, view);
}

async function setPercentAndStep(page, percent, steps) {
  return page.evaluate(async ([p, n, batch]) => {
    if (p !== null && p !== undefined) { // what its fold-percent slider does (js/controls.js); null: keep the app's
      globals.setCreasePercent(p);
      globals.shouldChangeCreasePercent = true;
      globals.controls.updateCreasePercent();
    }
    const t0 = performance.now();
    for (let done = 0; done < n; done += batch) {
      globals.model.step(batch); // the loop's call, js/threeView.js _loop
      await new Promise((r) => requestAnimationFrame(r)); // let the loop render the new state
    }
    return (performance.now() - t0) / 1000;
  }, [percent, steps, STEP_BATCH]);
}

// state.positions in the file's units (divided by the app's scale); angles against anglePercent x target.
function summarize(state, topo, base, ref, anglePercent) {
  const p = points(state.positions);
  const out = {
    fold_percent: state.fold_percent,
    average_vertex_error: state.error,
    finite: state.positions.every(Number.isFinite),
    thickness_over_size: thickness(p),
    angles_against_percent: anglePercent,
    angles: angleDeviation(p, topo.faces, topo.creases, anglePercent),
    from_imported_geometry: rigidResidual(p, base),
  };
  if (ref) out.from_reference_state = rigidResidual(p, ref);
  return out;
}

// What the app draws (its index buffer) against the file's triangles: how many differ, and the
// longest edge of a drawn triangle over the sheet's size (a wrapped index joins far vertices).
function drawnTriangles(index, fileFaces, p) {
  const longest = (f) => Math.max(...[[0, 1], [1, 2], [2, 0]].map(([a, b]) => Math.hypot(...sub(p[f[a]], p[f[b]]))));
  let differing = 0, drawnMax = 0, fileMax = 0;
  for (let i = 0; i < index.length; i += 3) {
    const d = [index[i], index[i + 1], index[i + 2]];
    const f = [fileFaces[i], fileFaces[i + 1], fileFaces[i + 2]];
    if (d.some((x, k) => x !== f[k])) differing++;
    drawnMax = Math.max(drawnMax, longest(d));
    fileMax = Math.max(fileMax, longest(f));
  }
  const size = diameter(p);
  return { triangles: index.length / 3, differing, longest_edge_over_size: drawnMax / size, file_longest_edge_over_size: fileMax / size };
}

function fileFacts(fold) {
  const counts = {};
  for (const a of fold.edges_assignment) counts[a] = (counts[a] || 0) + 1;
  return {
    frame_classes: fold.frame_classes ?? null,
    file_frames: (fold.file_frames || []).length,
    vertices: fold.vertices_coords.length,
    edges: fold.edges_vertices.length,
    faces: fold.faces_vertices.length,
    coordinates: fold.vertices_coords[0].length,
    assignments: counts,
  };
}

async function runOne(entry, opts) {
  const file = path.join(opts.foldDir, entry.file);
  const fold = JSON.parse(fs.readFileSync(file, "utf8"));
  const facts = fileFacts(fold);
  const ref = entry.reference ? points(JSON.parse(fs.readFileSync(path.join(opts.foldDir, entry.reference), "utf8")).vertices_coords.flat()) : null;
  const timeout = entry.importTimeout ?? 600e3;
  const { browser, page, log } = await openApp(opts.url, timeout);
  try {
    const imported = await importFold(page, log, file);
    const topo = await readTopology(page);
    const fileFaces = fold.faces_vertices.flat();
    const wrapped = topo.index.reduce((n, x, i) => n + (x !== fileFaces[i] ? 1 : 0), 0);
    const drawn = drawnTriangles(topo.index, fileFaces, points(fold.vertices_coords.map((v) => (v.length === 2 ? [v[0], 0, v[1]] : v)).flat()));
    // the app's positions are the file's, centred and scaled by globals.scale (js/model.js sync)
    const state0 = await readState(page);
    state0.positions = state0.positions.map((x) => x / state0.scale);
    const base = points(state0.positions);
    const coords = fold.vertices_coords.map((v) => (v.length === 2 ? [v[0], 0, v[1]] : v)); // processFold's 2D rule
    // as imported: angles against the full targets (a 3D file is at rest there; a flat sheet is not)
    const phases = [{ stage: null, steps_at_percent: 0, seconds: 0, ...summarize(state0, topo, base, ref, 1), imported_vs_file: rigidResidual(base, coords) }];
    for (const [k, [percent, checkpoints]] of entry.stages.entries()) {
      let done = 0;
      for (const [j, total] of checkpoints.entries()) {
        const seconds = await setPercentAndStep(page, j === 0 ? percent : undefined, total - done);
        done = total;
        const state = await readState(page);
        state.positions = state.positions.map((x) => x / state.scale);
        phases.push({ stage: k, steps_at_percent: total, seconds, ...summarize(state, topo, base, ref, state.fold_percent) });
      }
      for (const [stage, name, view] of entry.shots || []) {
        if (stage !== k || !opts.shots) continue;
        await setView(page, view);
        await page.screenshot({ path: path.join(opts.shots, name) });
        (phases.at(-1).screenshots ??= []).push({ name, view });
      }
    }
    return {
      file: entry.file, run_at: new Date().toISOString().slice(0, 16) + "Z", bytes: fs.statSync(file).size, reference: entry.reference ?? null, file_facts: facts,
      import_seconds: imported.seconds, app: imported.app,
      index_entries_differing_from_file_faces: wrapped,
      drawn_triangles: drawn,
      console_after_import: log.console.filter((c) => c.phase !== "load"),
      console_during_page_load: log.console.filter((c) => c.phase === "load").length,
      blocked_requests: [...new Set(log.blocked)],
      phases,
    };
  } finally {
    await browser.close();
  }
}

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  const served = await fetch(opts.url).then((r) => r.ok && r.text()).catch(() => false);
  if (!served || !served.includes("fileSelector")) { // the app's file input, which the driver uses
    console.error(`no Origami Simulator answers at ${opts.url} (serve a checkout of it there first)`);
    process.exit(2);
  }
  if (opts.shots) fs.mkdirSync(opts.shots, { recursive: true });
  const plan = PLAN.filter((e) => !opts.only || e.file.includes(opts.only));
  const probe = await chromium.launch({ executablePath: process.env.CHROMIUM || "/usr/bin/chromium", headless: true, args: CHROMIUM_ARGS });
  const browserVersion = probe.version();
  const webgl = await (await probe.newPage()).evaluate(() => { // what WebGL the solver gets here
    const gl = document.createElement("canvas").getContext("webgl");
    if (!gl) return null;
    const info = gl.getExtension("WEBGL_debug_renderer_info");
    const medium = gl.getShaderPrecisionFormat(gl.FRAGMENT_SHADER, gl.MEDIUM_FLOAT);
    // What a mediump float (the app's shaders' precision) really keeps: (1 + u) - 1 with u = 2^-12
    // from a uniform (not folded at compile time) is u in float32 and 0 in float16; drawn * 4096.
    const keeps = (precision) => {
      const shader = (type, text) => { const sh = gl.createShader(type); gl.shaderSource(sh, text); gl.compileShader(sh); return sh; };
      const prog = gl.createProgram();
      gl.attachShader(prog, shader(gl.VERTEX_SHADER, "attribute vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }"));
      gl.attachShader(prog, shader(gl.FRAGMENT_SHADER, `precision ${precision} float; uniform float u;
        void main() { gl_FragColor = vec4(((1.0 + u) - 1.0) * 4096.0, 0.0, 0.0, 1.0); }`));
      gl.linkProgram(prog);
      gl.useProgram(prog);
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 3, -1, -1, 3]), gl.STATIC_DRAW);
      const p = gl.getAttribLocation(prog, "p");
      gl.enableVertexAttribArray(p);
      gl.vertexAttribPointer(p, 2, gl.FLOAT, false, 0, 0);
      gl.uniform1f(gl.getUniformLocation(prog, "u"), 1 / 4096);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      const px = new Uint8Array(4);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
      return px[0] === 255;
    };
    return {
      renderer: info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER),
      OES_texture_float: !!gl.getExtension("OES_texture_float"),
      fragment_mediump_float_precision_bits_reported: medium.precision, // 23: float32, 10: float16
      mediump_keeps_2_to_minus_12: keeps("mediump"),
      highp_keeps_2_to_minus_12: keeps("highp"),
      max_texture_size: gl.getParameter(gl.MAX_TEXTURE_SIZE),
    };
  });
  await probe.close();
  const pkg = JSON.parse(fs.readFileSync(new URL("./node_modules/playwright-core/package.json", import.meta.url), "utf8"));
  const results = {
    date: new Date().toISOString().slice(0, 10), app_url: opts.url, app_version: opts.appVersion,
    chromium: browserVersion, webgl, playwright_core: pkg.version, node: process.version, chromium_args: CHROMIUM_ARGS,
    step_batch: STEP_BATCH, files: [],
  };
  const kept = opts.only && fs.existsSync(opts.results) ? JSON.parse(fs.readFileSync(opts.results, "utf8")).files : [];
  const order = (f) => PLAN.findIndex((e) => e.file === f.file);
  for (const entry of plan) {
    const t0 = Date.now();
    try {
      results.files.push(await runOne(entry, opts));
    } catch (e) {
      results.files.push({ file: entry.file, failed: String(e.message).split("\n")[0] });
    }
    console.error(`${entry.file}: ${((Date.now() - t0) / 1000).toFixed(1)} s`);
    const tmp = `${opts.results}.tmp`; // written after each file, atomically: a killed run keeps what it did
    const files = [...kept.filter((f) => !results.files.some((g) => g.file === f.file)), ...results.files];
    fs.writeFileSync(tmp, JSON.stringify({ ...results, files: files.sort((a, b) => order(a) - order(b)) }, null, 1) + "\n");
    fs.renameSync(tmp, opts.results);
  }
}

await main();
