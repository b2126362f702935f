// Opens origami-sym's FOLD files in the field's JavaScript tools and reports what they make of
// them (docs/fold-interop.md):
//   * the FOLD reference library (npm "fold"): element counts and edge-assignment filters;
//   * Rabbit Ear (npm "rabbit-ear"): graph construction, its validate(), its counts, its reading
//     of the assignments and fold angles, planarity of crease patterns (edge-edge intersections,
//     vertices on edges, planar faces) and its folding of a crease pattern by edges_foldAngle;
//   * Origami Simulator (github amandaghassaei/OrigamiSimulator, not on npm): its FOLD import
//     (js/importer.js, js/pattern.js processFold/triangulatePolys/getFacesAndVerticesForEdges,
//     js/model.js sync) and its dihedral-angle formula (index.html thetaCalcShader, normalCalc)
//     re-implemented here step by step; the WebGL solver and the rendering are not run.
// Usage: node check.mjs DIR   (DIR from: python3 interop/write_files.py DIR)
import fs from "node:fs";
import path from "node:path";
import { createRequire } from "node:module";
import ear from "rabbit-ear";

const require = createRequire(import.meta.url);
const FOLD = require("fold");
const SMALL_EDGES = 500; // planarity checks are O(E^2) in Rabbit Ear
const RABBIT_EAR_VERTICES = 20000; // its graph build + validate() did not finish in 10 min at 66,049 vertices
const OS_WORK_LIMIT = 5e8; // Origami Simulator's crease search is O(E F); skipped above this
const DEG = 180 / Math.PI;

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => { const n = Math.hypot(...a); return [a[0] / n, a[1] / n, a[2] / n]; };
const maxAbs = (xs) => xs.reduce((m, x) => Math.max(m, Math.abs(x)), 0);
const fmt = (x) => (x === 0 ? "0" : x.toExponential(1));
const copy = (x) => JSON.parse(JSON.stringify(x));

// FOLD spec: frame 0 is the file minus file_ keys; frame_inherit copies the parent's properties.
function frames(fold) {
  const key = Object.fromEntries(Object.entries(fold).filter(([k]) => !k.startsWith("file_")));
  const out = [key];
  for (const f of fold.file_frames || []) {
    out.push(f.frame_inherit && f.frame_parent != null ? { ...out[f.frame_parent], ...f } : { ...f });
  }
  return out;
}

function expectedCounts(fold) {
  const p = fold["file_origamisym:pattern"];
  const v = (2 * p.M + 1) * (2 * p.N + 1);
  const f = 2 * (2 * p.M) * (2 * p.N);
  return { v, e: v + f - 1, f }; // a triangulated disk: V - E + F = 1
}

function assignmentCounts(frame) {
  const c = {};
  for (const a of frame.edges_assignment) c[a] = (c[a] || 0) + 1;
  return c;
}

// ---- Rabbit Ear ----
function rabbitEar(frame, exp) {
  const g = ear.graph(copy(frame));
  const v = ear.graph.validate(g);
  const counts = [ear.graph.count.vertices(g), ear.graph.count.edges(g), ear.graph.count.faces(g)];
  const names = new Set(frame.edges_assignment.map((a) => ear.graph.edgesAssignmentNames[a]));
  let signs = 0;
  frame.edges_assignment.forEach((a, e) => {
    const angle = frame.edges_foldAngle[e];
    if ((a === "M" || a === "V") && ear.graph.edgeFoldAngleToAssignment(angle) !== a) signs += 1;
    if ("BFU".includes(a) && !ear.graph.edgeFoldAngleIsFlat(angle)) signs += 1;
  });
  return {
    valid: v.summary,
    duplicateVertices: v.vertices.duplicate.length,
    countsOk: counts[0] === exp.v && counts[1] === exp.e && counts[2] === exp.f,
    counts,
    assignmentsKnown: ![...names].includes(undefined),
    angleAssignmentMismatches: signs,
    graph: g,
  };
}

function planarity(frame) {
  const coords = frame.vertices_coords;
  const inter = ear.graph.makeEdgesEdgesIntersection(frame);
  let crossings = 0;
  inter.forEach((row) => row.forEach((x) => { if (x !== undefined && x !== null) crossings += 1; }));
  const onEdges = ear.graph.getVerticesEdgesOverlap(frame).reduce((n, l) => n + l.length, 0);
  const faces = ear.graph.makePlanarFaces({ vertices_coords: coords, edges_vertices: frame.edges_vertices });
  return { crossings: crossings / 2, verticesOnEdges: onEdges, planarFaces: faces.length };
}

// Rabbit Ear folds the flat sheet by edges_foldAngle (root face 0 fixed); compare with a 3D
// state after the rigid motion that takes face 0 onto that state's face 0 (proper: no mirror).
function foldBack(cp, reference) {
  const g = { ...cp, faces_faces: ear.graph.makeFacesFaces(cp) };
  const folded = ear.graph.makeVerticesCoordsFolded(g);
  const frameOf = (p, q, r) => { const e1 = unit(sub(q, p)); const e3 = unit(cross(e1, sub(r, p))); return [e1, cross(e3, e1), e3]; };
  const [a, b, c] = cp.faces_vertices[0];
  const X = reference.vertices_coords;
  const A = frameOf(folded[a], folded[b], folded[c]);
  const B = frameOf(X[a], X[b], X[c]);
  let worst = 0;
  folded.forEach((p, i) => {
    const local = A.map((axis) => dot(axis, sub(p, folded[a])));
    const q = [0, 1, 2].map((k) => X[a][k] + local[0] * B[0][k] + local[1] * B[1][k] + local[2] * B[2][k]);
    worst = Math.max(worst, Math.hypot(...sub(q, X[i])));
  });
  const size = Math.max(...X.map((p) => Math.hypot(...sub(p, X[0]))));
  return worst / size;
}

// ---- Origami Simulator (re-implemented import steps) ----
// js/pattern.js getFacesAndVerticesForEdges, as written (for M, V, F edges with an angle).
function creaseParams(fold) {
  const all = [];
  const faces = fold.faces_vertices;
  for (let i = 0; i < fold.edges_vertices.length; i++) {
    const assignment = fold.edges_assignment[i];
    const angle = fold.edges_foldAngle[i];
    if (angle === null || (assignment !== "M" && assignment !== "V" && assignment !== "F")) continue;
    const [v1, v2] = fold.edges_vertices[i];
    let params = [];
    for (let j = 0; j < faces.length; j++) {
      const faceVerts = [faces[j][0], faces[j][1], faces[j][2]];
      const v1Index = faceVerts.indexOf(v1);
      if (v1Index < 0) continue;
      const v2Index = faceVerts.indexOf(v2);
      if (v2Index < 0) continue;
      params.push(j);
      if (v2Index > v1Index) { faceVerts.splice(v2Index, 1); faceVerts.splice(v1Index, 1); } else { faceVerts.splice(v1Index, 1); faceVerts.splice(v2Index, 1); }
      params.push(faceVerts[0]);
      if (params.length === 4) {
        if (v2Index - v1Index === 1 || v2Index - v1Index === -2) params = [params[2], params[3], params[0], params[1]];
        params.push(i, angle);
        all.push(params);
        break;
      }
    }
  }
  return all;
}

// index.html normalCalc + thetaCalcShader: n = normalize(cross(b - a, c - a)); crease vector from
// edge node 0 to node 1; theta = atan2(dot(cross(n1, d), n2), dot(n1, n2)) (in double here; the
// simulator runs it in float32 on the GPU).
function simulatorTheta(coords, faces, edges, params) {
  const normal = (f) => { const [a, b, c] = faces[f].map((v) => coords[v]); return unit(cross(sub(b, a), sub(c, a))); };
  return params.map(([f1, , f2, , e]) => {
    const n1 = normal(f1);
    const n2 = normal(f2);
    const d = unit(sub(coords[edges[e][1]], coords[edges[e][0]]));
    return Math.atan2(dot(cross(n1, d), n2), dot(n1, n2)) * DEG;
  });
}

function origamiSimulator(fold, reference) {
  const key = copy(fold); // the simulator reads the top level (key frame) only
  const required = ["vertices_coords", "edges_assignment", "edges_vertices", "faces_vertices"].every((k) => key[k]);
  const is2d = key.vertices_coords.every((v) => v.length === 2);
  key.vertices_coords = key.vertices_coords.map((v) => (v.length === 2 ? [v[0], 0, v[1]] : v)); // (x, y) -> (x, 0, y)
  const out = {
    required, usesFoldAngles: Boolean(key.edges_foldAngle), is2d,
    cuts: FOLD.filter.cutEdges(key).length,
    nonTriangles: key.faces_vertices.filter((f) => f.length !== 3).length,
    filters: { M: FOLD.filter.mountainEdges(key).length, V: FOLD.filter.valleyEdges(key).length, F: FOLD.filter.flatEdges(key).length,
      B: FOLD.filter.boundaryEdges(key).length, U: FOLD.filter.unassignedEdges(key).length },
    lineKeysOk: key.edges_assignment.every((a) => "UVMBFC".includes(a)),
  };
  const flat = new Uint16Array(key.faces_vertices.length * 3);
  key.faces_vertices.forEach((f, i) => { flat[3 * i] = f[0]; flat[3 * i + 1] = f[1]; flat[3 * i + 2] = f[2]; });
  out.uint16Wrapped = key.faces_vertices.flat().filter((v, i) => flat[i] !== v).length;
  const work = key.edges_vertices.length * key.faces_vertices.length / 2;
  if (work > OS_WORK_LIMIT) { out.skipped = `crease search not run (about ${fmt(work)} face visits)`; return out; }
  const t0 = performance.now();
  const params = creaseParams(key);
  out.creaseSearchSeconds = (performance.now() - t0) / 1000;
  out.creases = params.length;
  out.facets = params.filter((p) => p[5] === 0).length; // type 0 (panel) creases
  const geometry = is2d ? reference && rotateYUp(reference.vertices_coords) : key.vertices_coords;
  if (!geometry) return out;
  const theta = simulatorTheta(geometry, key.faces_vertices, key.edges_vertices, params);
  const bend = (reference || fold)["edges_origamisym:bendAngle"];
  const source = is2d ? reference : fold;
  // the dihedral angles of the geometry in the simulator's reading against ours (fold + bend)
  out.thetaVsOurs = maxAbs(params.map((p, k) => theta[k] - source.edges_foldAngle[p[4]] - (bend && key.edges_assignment[p[4]] === "F" ? bend[p[4]] : 0)));
  // the targets the simulator drives M/V creases to against the angle they have in that geometry
  out.targetVsTheta = maxAbs(params.filter((p) => p[5] !== 0).map((p) => theta[params.indexOf(p)] - p[5]));
  return out;
}

// The simulator maps a 2D sheet (x, y) to (x, 0, y); the same map on the plane z = 0 is the
// rotation (x, y, z) -> (x, -z, y), which takes our 3D reference to what the sheet folds into.
const rotateYUp = (coords) => coords.map(([x, y, z]) => [x, -z, y]);

function checkFile(file, siblings) {
  const text = fs.readFileSync(file, "utf8");
  const fold = JSON.parse(text);
  const exp = expectedCounts(fold);
  const fr = frames(fold);
  const lines = [`${path.relative(process.cwd(), file)}: ${(text.length / 1e6).toFixed(2)} MB, ${fr.length} frame(s), expected V/E/F ${exp.v}/${exp.e}/${exp.f}`];
  const reference = fr.find((f) => /reference/.test(f.frame_title || "") && f.vertices_coords[0].length === 3) || siblings.reference;
  fr.forEach((frame, n) => {
    const fold_counts = [FOLD.filter.numVertices(frame), FOLD.filter.numEdges(frame), FOLD.filter.numFaces(frame)];
    const parts = [`FOLD lib counts ${fold_counts.join("/")} ${fold_counts[0] === exp.v && fold_counts[1] === exp.e && fold_counts[2] === exp.f ? "ok" : "MISMATCH"}`];
    if (exp.v > RABBIT_EAR_VERTICES) {
      parts.push(`assignments ${JSON.stringify(assignmentCounts(frame))}; Rabbit Ear not run (over ${RABBIT_EAR_VERTICES} vertices)`);
      lines.push(`  frame ${n}: ${parts.join("; ")}`);
      return;
    }
    const re = rabbitEar(frame, exp);
    parts.push(`Rabbit Ear validate=${re.valid} duplicate-vertices=${re.duplicateVertices} counts ${re.counts.join("/")} ${re.countsOk ? "ok" : "MISMATCH"}`,
      `assignments ${JSON.stringify(assignmentCounts(frame))} known=${re.assignmentsKnown} angle/assignment disagreements=${re.angleAssignmentMismatches}`);
    const classes = frame.frame_classes || [];
    if (classes.includes("creasePattern")) {
      if (frame.edges_vertices.length <= SMALL_EDGES) {
        const p = planarity(frame);
        parts.push(`planar: crossings=${p.crossings} vertices-on-edges=${p.verticesOnEdges} planar faces=${p.planarFaces} (ours ${exp.f})`);
      }
      if (reference) parts.push(`Rabbit Ear folds it to the reference state: max distance / size ${fmt(foldBack(frame, reference))}`);
    }
    lines.push(`  frame ${n} (${classes.join(",")}${frame.frame_title ? `: ${frame.frame_title}` : ""}): ${parts.join("; ")}`);
  });
  const os = origamiSimulator(fold, reference);
  const osParts = [`required keys ${os.required ? "present" : "MISSING"}`, `edges_foldAngle used=${os.usesFoldAngles}`,
    `2D->(x,0,y)=${os.is2d}`, `cuts=${os.cuts}`, `non-triangles=${os.nonTriangles}`, `filters ${JSON.stringify(os.filters)}`,
    `line keys ok=${os.lineKeysOk}`, `16-bit face indices wrapped=${os.uint16Wrapped}`];
  if (os.skipped) osParts.push(os.skipped);
  else {
    osParts.push(`creases ${os.creases} (facets ${os.facets}) found in ${os.creaseSearchSeconds.toFixed(2)} s`);
    if (os.thetaVsOurs !== undefined) {
      osParts.push(`its theta vs our fold(+bend) angle: max ${fmt(os.thetaVsOurs)} deg`);
      osParts.push(`M/V targets vs theta: max ${fmt(os.targetVsTheta)} deg`);
    }
  }
  lines.push(`  Origami Simulator import (key frame): ${osParts.join("; ")}`);
  return lines;
}

const dir = process.argv[2] || "out";
const files = [];
const walk = (d) => fs.readdirSync(d, { withFileTypes: true }).sort((a, b) => a.name.localeCompare(b.name))
  .forEach((x) => (x.isDirectory() ? walk(path.join(d, x.name)) : x.name.endsWith(".fold") && files.push(path.join(d, x.name))));
walk(dir);
const version = (name) => JSON.parse(fs.readFileSync(new URL(`./node_modules/${name}/package.json`, import.meta.url))).version;
console.log(`node ${process.version}, rabbit-ear ${version("rabbit-ear")}, fold ${version("fold")}`);
for (const file of files) {
  const sibling = path.join(path.dirname(file), path.basename(file).replace(/^crease_pattern/, "reference"));
  const siblings = {};
  if (sibling !== file && fs.existsSync(sibling)) siblings.reference = frames(JSON.parse(fs.readFileSync(sibling, "utf8")))[0];
  try {
    console.log(checkFile(file, siblings).join("\n"));
  } catch (err) {
    console.log(`${file}: FAILED ${err.stack}`);
    process.exitCode = 1;
  }
}
