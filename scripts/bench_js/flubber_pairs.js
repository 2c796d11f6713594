// Times flubber (npm) on the pairs that scripts/bench.py fronts and regions write: per pair, one
// interpolator and FRAMES frames (30 by default), best of `repeat`. Prints one JSON list of
// milliseconds.
// Usage: node flubber_pairs.js PAIRS.json REPEAT [OPTIONS_JSON [FRAMES]]   (NODE_PATH must hold flubber)
// OPTIONS_JSON is passed to interpolate; by default arrays of points and no added points.
const fs = require("fs");
const { interpolate } = require("flubber");

const [, , file, repeatArg, optionsArg, framesArg] = process.argv;
const options = optionsArg ? JSON.parse(optionsArg) : { string: false, maxSegmentLength: Infinity };
const pairs = JSON.parse(fs.readFileSync(file, "utf8"));
const repeat = Number(repeatArg || 3);
const frames = Number(framesArg || 30);
const out = [];
for (const [a, b] of pairs) {
  let best = Infinity;
  for (let r = 0; r < repeat; ++r) {
    const start = process.hrtime.bigint();
    const f = interpolate(a, b, options);
    for (let k = 0; k < frames; ++k) f(k / (frames - 1));
    best = Math.min(best, Number(process.hrtime.bigint() - start) / 1e6);
  }
  out.push(best);
}
console.log(JSON.stringify(out));
