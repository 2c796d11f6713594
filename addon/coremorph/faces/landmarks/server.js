// The face detector that coremorph runs in Node: face-api's SSD MobileNet v1 (faces) and its
// 68-point net (iBUG 68 landmarks) on TensorFlow.js's WASM backend, driven by
// coremorph/landmark_detect.py over stdin/stdout, one process for many images.
//
//   node server.js NODE_MODULES_DIR
//
// Requests are JSON lines; an "image" request is followed by width*height*3 RGB bytes.
//   {"op":"image","width":W,"height":H}         -> {"ok":true}
//   {"op":"faces","pad":P,"min_confidence":C}   -> {"faces":[{"box":[x,y,w,h],"score":s}]}
//        (the image padded by P * its longer side on every side, for faces that fill it)
//   {"op":"landmarks","boxes":[[cx,cy,size]],"flip":F} -> {"landmarks":[[[x,y] x68]]}
//        (flip: of the crop mirrored left to right, its points mirrored back but not renumbered)
//   {"op":"score","boxes":[[cx,cy,size]],"context":K} -> {"scores":[s]}
//        (the detector's score for a face of that box in a crop K times its size)
//   {"op":"quit"}
// Every answer is one JSON line; a failed request answers {"error":"..."}.
'use strict';

const path = require('path');

const modules = process.argv[2];
if (!modules) {
  process.stdout.write(JSON.stringify({ error: 'usage: node server.js NODE_MODULES_DIR' }) + '\n');
  process.exit(2);
}
const need = (name) => require(require.resolve(name, { paths: [modules] }));
// stdout carries the answers only: what the libraries print goes to stderr
for (const level of ['log', 'info', 'warn', 'debug']) console[level] = console.error;

const LANDMARK_INPUT = 112; // the 68-point net's input size
const SCORE_INPUT = 256; // the crop the score pass runs the detector on
const FILL = 128; // grey outside the image

let tf;
let faceapi;
let image = null; // the current image, a [H, W, 3] float32 tensor

async function start() {
  tf = need('@tensorflow/tfjs');
  const wasm = need('@tensorflow/tfjs-backend-wasm');
  faceapi = need('@vladmandic/face-api/dist/face-api.node-wasm.js');
  const wasmDir = path.join(path.dirname(require.resolve('@tensorflow/tfjs-backend-wasm', { paths: [modules] })), path.sep);
  wasm.setWasmPaths(wasmDir);
  await tf.setBackend('wasm');
  await tf.ready();
  const model = path.join(path.dirname(require.resolve('@vladmandic/face-api/package.json', { paths: [modules] })), 'model');
  await faceapi.nets.ssdMobilenetv1.loadFromDisk(model);
  await faceapi.nets.faceLandmark68Net.loadFromDisk(model);
  return { ready: true, faceapi: faceapi.version, tfjs: tf.version_core, backend: tf.getBackend() };
}

// Square crops [cx, cy, size] (pixels) of the current image, resized to n x n: [B, n, n, 3].
function crops(boxes, n) {
  const [h, w] = image.shape;
  const norm = boxes.map(([cx, cy, s]) => [(cy - s / 2) / h, (cx - s / 2) / w, (cy + s / 2) / h, (cx + s / 2) / w]);
  return tf.image.cropAndResize(image.expandDims(0), norm, boxes.map(() => 0), [n, n], 'bilinear', FILL);
}

async function faces(req) {
  const [h, w] = image.shape;
  const pad = Math.round((req.pad || 0) * Math.max(w, h));
  const input = pad > 0 ? tf.pad(image, [[pad, pad], [pad, pad], [0, 0]], FILL) : image;
  const options = new faceapi.SsdMobilenetv1Options({ minConfidence: req.min_confidence ?? 0.3, maxResults: 100 });
  const found = await faceapi.nets.ssdMobilenetv1.locateFaces(input, options);
  if (input !== image) input.dispose();
  return {
    faces: found.map((d) => ({ box: [d.box.x - pad, d.box.y - pad, d.box.width, d.box.height], score: d.score })),
  };
}

async function landmarks(req) {
  if (!req.boxes.length) return { landmarks: [] };
  const cropped = crops(req.boxes, LANDMARK_INPUT);
  // flip: the crops mirrored left to right (the caller renumbers the points)
  const batch = req.flip ? tf.reverse(cropped, 2) : cropped;
  if (req.flip) cropped.dispose();
  const out = [];
  try {
    for (let b = 0; b < req.boxes.length; b += 1) {
      const one = tf.slice(batch, [b, 0, 0, 0], [1, -1, -1, -1]);
      const marks = await faceapi.nets.faceLandmark68Net.detectLandmarks(one);
      one.dispose();
      const [cx, cy, s] = req.boxes[b];
      // relative positions in the crop back to the image's pixels (x right, y down)
      const x = (p) => (req.flip ? 1 - p.x : p.x);
      out.push(marks.relativePositions.map((p) => [cx - s / 2 + x(p) * s, cy - s / 2 + p.y * s]));
    }
  } finally {
    batch.dispose();
  }
  return { landmarks: out };
}

function overlap(a, b) {
  const x0 = Math.max(a[0], b[0]);
  const y0 = Math.max(a[1], b[1]);
  const x1 = Math.min(a[0] + a[2], b[0] + b[2]);
  const y1 = Math.min(a[1] + a[3], b[1] + b[3]);
  const inter = Math.max(0, x1 - x0) * Math.max(0, y1 - y0);
  return inter / (a[2] * a[3] + b[2] * b[3] - inter);
}

async function score(req) {
  const k = req.context || 2;
  const scores = [];
  const options = new faceapi.SsdMobilenetv1Options({ minConfidence: 0.01, maxResults: 20 });
  for (const [cx, cy, s] of req.boxes) {
    const crop = crops([[cx, cy, s * k]], SCORE_INPUT);
    const one = crop.squeeze([0]);
    crop.dispose();
    const found = await faceapi.nets.ssdMobilenetv1.locateFaces(one, options);
    one.dispose();
    // the face expected in the middle: the box, in the crop's pixels
    const side = SCORE_INPUT / k;
    const expected = [(SCORE_INPUT - side) / 2, (SCORE_INPUT - side) / 2, side, side];
    let best = 0;
    for (const d of found) {
      if (overlap([d.box.x, d.box.y, d.box.width, d.box.height], expected) > 0.3) best = Math.max(best, d.score);
    }
    scores.push(best);
  }
  return { scores };
}

async function handle(req, bytes) {
  if (req.op === 'image') {
    if (image) image.dispose();
    // float32 from bytes in one pass: tfjs converts a Uint8Array element by element otherwise
    image = tf.tensor3d(Float32Array.from(bytes), [req.height, req.width, 3], 'float32');
    return { ok: true };
  }
  if (!image) throw new Error(`${req.op}: no image sent yet`);
  if (req.op === 'faces') return faces(req);
  if (req.op === 'landmarks') return landmarks(req);
  if (req.op === 'score') return score(req);
  throw new Error(`unknown request ${JSON.stringify(req.op)}`);
}

// Reads JSON lines from stdin; an image request's header is followed by its pixel bytes.
async function serve() {
  let chunks = []; // unread input, kept as a list so that a large image is copied once
  let length = 0;
  let pending = null; // [request, bytes expected]
  let queue = Promise.resolve();
  const answer = (obj) => process.stdout.write(JSON.stringify(obj) + '\n');
  const run = (req, bytes) => {
    queue = queue.then(async () => {
      if (req.op === 'quit') process.exit(0);
      try {
        answer(await handle(req, bytes));
      } catch (err) {
        answer({ error: String(err && err.message ? err.message : err) });
      }
    });
  };
  const take = (n) => {
    const all = chunks.length === 1 ? chunks[0] : Buffer.concat(chunks, length);
    chunks = [all.subarray(n)];
    length -= n;
    return all.subarray(0, n);
  };
  process.stdin.on('data', (chunk) => {
    chunks.push(chunk);
    length += chunk.length;
    for (;;) {
      if (pending) {
        if (length < pending[1]) return;
        const [req, n] = pending;
        pending = null;
        run(req, new Uint8Array(take(n)));
        continue;
      }
      const all = chunks.length === 1 ? chunks[0] : Buffer.concat(chunks, length);
      chunks = [all];
      const nl = all.indexOf(10);
      if (nl < 0) return;
      const line = take(nl + 1).subarray(0, nl).toString('utf8');
      let req;
      try {
        req = JSON.parse(line);
      } catch (err) {
        answer({ error: `not a JSON request: ${line.slice(0, 80)}` });
        continue;
      }
      if (req.op === 'image') pending = [req, req.width * req.height * 3];
      else run(req, null);
    }
  });
  process.stdin.on('end', () => queue.then(() => process.exit(0)));
}

start().then((info) => {
  process.stdout.write(JSON.stringify(info) + '\n');
  return serve();
}).catch((err) => {
  process.stdout.write(JSON.stringify({ error: `could not start the detector: ${err && err.message ? err.message : err}` }) + '\n');
  process.exit(3);
});
