// Bundles the extension with esbuild into dist/extension.js; with --tests also
// the unit tests (each with the pure modules it imports, without `vscode`)
// into out/test/unit/*.test.js for `node --test`.
import * as esbuild from 'esbuild';
import * as fs from 'node:fs';
import * as path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const production = process.argv.includes('--production');
const tests = process.argv.includes('--tests');

await esbuild.build({
  absWorkingDir: root,
  entryPoints: ['src/extension.ts'],
  outfile: 'dist/extension.js',
  bundle: true,
  platform: 'node',
  format: 'cjs',
  target: 'node18',
  external: ['vscode'],
  sourcemap: production ? false : 'linked',
  minify: production,
  logLevel: 'warning',
});

if (tests) {
  const dir = path.join(root, 'test', 'unit');
  const entryPoints = fs
    .readdirSync(dir)
    .filter((f) => f.endsWith('.test.ts'))
    .map((f) => path.join('test', 'unit', f));
  fs.rmSync(path.join(root, 'out'), { recursive: true, force: true });
  await esbuild.build({
    absWorkingDir: root,
    entryPoints,
    outdir: 'out/test/unit',
    bundle: true,
    platform: 'node',
    format: 'cjs',
    target: 'node18',
    // A pure module that imported vscode would fail here: `vscode` is not external.
    sourcemap: 'inline',
    logLevel: 'warning',
  });
}
