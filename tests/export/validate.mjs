// Runs Khronos's glTF-Validator over the given .glb/.gltf/.vrm files (or every such file in
// the given directories) and prints each report's counts and its errors and warnings.
// Exit: 0 when no file has an error or a warning, 1 when one does, 2 on bad usage or a
// missing install.
// Usage: node tests/export/validate.mjs [--json] PATH...
import { readFile, readdir, stat } from 'node:fs/promises';
import path from 'node:path';

let validator;
try {
  validator = await import('gltf-validator');
} catch (e) {
  console.error('validate.mjs: gltf-validator is not installed: run `npm ci --prefix tests/export` ' +
                '(scripts/deps test does it)');
  process.exit(2);
}

const args = process.argv.slice(2);
const json = args.includes('--json');
const inputs = args.filter((a) => a !== '--json');
if (inputs.length === 0) {
  console.error('usage: node validate.mjs [--json] FILE_OR_DIR...');
  process.exit(2);
}

async function expand(p) {
  const s = await stat(p);
  if (!s.isDirectory()) return [p];
  const names = (await readdir(p)).filter((n) => /\.(glb|gltf|vrm)$/i.test(n)).sort();
  return names.map((n) => path.join(p, n));
}

let files = [];
for (const input of inputs) {
  try {
    files = files.concat(await expand(input));
  } catch (e) {
    console.error(`validate.mjs: ${input}: ${e.message}`);
    process.exit(2);
  }
}
if (files.length === 0) {
  console.error(`validate.mjs: no .glb, .gltf or .vrm file in ${inputs.join(' ')}`);
  process.exit(2);
}

let failed = 0;
for (const file of files) {
  const data = new Uint8Array(await readFile(file));
  let report;
  try {
    report = await validator.validateBytes(data, {
      uri: path.basename(file),
      maxIssues: 0,
      writeTimestamp: false,
      // .gltf files name their .bin relative to themselves.
      externalResourceFunction: (uri) =>
        readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
    });
  } catch (e) {
    console.log(`${file}: validator refused the file: ${e}`);
    ++failed;
    continue;
  }
  const issues = report.issues;
  if (json) {
    console.log(JSON.stringify({ file, issues }, null, 1));
  } else {
    console.log(`${file}: errors ${issues.numErrors} warnings ${issues.numWarnings} ` +
                `infos ${issues.numInfos} hints ${issues.numHints}`);
    for (const m of issues.messages) {
      const severity = ['error', 'warning', 'info', 'hint'][m.severity] ?? `severity ${m.severity}`;
      if (m.severity <= 1 || process.env.MLOD_VALIDATE_VERBOSE)
        console.log(`  ${severity} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
    }
  }
  if (issues.numErrors > 0 || issues.numWarnings > 0) ++failed;
}
console.log(`validate.mjs: ${files.length} file(s), ${failed} with errors or warnings`);
process.exit(failed > 0 ? 1 : 0);
