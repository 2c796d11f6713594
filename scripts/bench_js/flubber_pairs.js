// Times flubber (npm) on the pairs that scripts/bench.py fronts writes: per pair, one
// interpolator and 30 frames, best of `repeat`. Prints one JSON list of milliseconds.
// Usage: node flubber_pairs.js PAIRS.json REPEAT   (NODE_PATH must hold flubber)
const fs = require("fs");
const { interpolate } = require("flubber");

const [, , file, repeatArg] = process.argv;
const pairs = JSON.parse(fs.readFileSync(file, "utf8"));
const repeat = Number(repeatArg || 3);
const out = [];
for (const [a, b] of pairs) {
  let best = Infinity;
  for (let r = 0; r < repeat; ++r) {
    const start = process.hrtime.bigint();
    const f = interpolate(a, b, { string: false, maxSegmentLength: Infinity });
    for (let k = 0; k < 30; ++k) f(k / 29);
    best = Math.min(best, Number(process.hrtime.bigint() - start) / 1e6);
  }
  out.push(best);
}
console.log(JSON.stringify(out));
