// Runs the Khronos glTF validator (npm package gltf-validator) on glTF
// files and prints one line per file: its counts of errors, warnings, infos
// and hints, and the messages of every error and warning. Exits 0 when no
// file has an error or a warning, 1 otherwise, and 77 (ctest's skip) when
// the package is not installed (.ci/run installs it with
// `npm ci --prefix tests/gltf`).
//
//   node validate.mjs FILE...
//   node validate.mjs --emit TEST_GLTF DIR [DRAGON.obj.gz]
//     runs `TEST_GLTF --emit DIR [DIR/dragon.obj]` (the bundled meshes, a
//     one-triangle mesh, an empty decomposition, a mesh past 65,535
//     vertices, and the dragon when its file is there, gunzipped first),
//     then validates every .glb and .gltf in DIR.
import { readFile, readdir, mkdir, writeFile, rm } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { gunzipSync } from 'node:zlib';
import { createRequire } from 'node:module';
import path from 'node:path';

const require = createRequire(import.meta.url);
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.log('skip: the npm package gltf-validator is not installed (npm ci --prefix tests/gltf)');
  process.exit(77);
}

let files = process.argv.slice(2);
if (files[0] === '--emit') {
  const [, bin, dir, gz] = files;
  await rm(dir, { recursive: true, force: true });
  await mkdir(dir, { recursive: true });
  const args = ['--emit', dir];
  if (gz && existsSync(gz)) {
    const obj = path.join(dir, 'dragon.obj');
    await writeFile(obj, gunzipSync(await readFile(gz)));
    args.push(obj);
  } else if (gz) {
    console.log(`(no ${gz}: the dragon is left out)`);
  }
  execFileSync(bin, args, { stdio: 'inherit' });
  files = (await readdir(dir)).filter((f) => /\.(glb|gltf)$/.test(f)).sort().map((f) => path.join(dir, f));
}
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.glb|FILE.gltf ...');
  process.exit(2);
}
let bad = 0;
for (const file of files) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: () => Promise.reject(new Error('no external resources')),
  });
  const i = report.issues;
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
              `${i.numHints} hints (${bytes.length} bytes, validator ${report.validatorVersion})`);
  for (const m of i.messages) {
    if (m.severity <= 1 || process.env.MDC_GLTF_VERBOSE)
      console.log(`  ${['error', 'warning', 'info', 'hint'][m.severity]} ${m.code} at ${m.pointer ?? m.offset ?? ''}: ${m.message}`);
  }
  if (i.numErrors || i.numWarnings) ++bad;
}
console.log(bad ? `${bad} of ${files.length} files have errors or warnings` : `${files.length} files valid`);
process.exit(bad ? 1 : 0);
