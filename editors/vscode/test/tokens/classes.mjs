// Token classes of the TextMate grammar and of the tree-sitter highlight
// queries, per character, and their comparison.
//
// Both sides are mapped to one small set of classes:
//   comment keyword operator punctuation number unit constant selector
//   function call relation frame module label property variable
// (tree-sitter's keyword.directive/keyword.type/keyword.operator are all
// "keyword"; "constant" is constant.builtin: components, PI, the world,
// TRACK's DOF; "selector" is variable.builtin: TX…RZ, DURATION, SPEED, t, T).

import { execFileSync } from 'node:child_process';
import * as fs from 'node:fs';
import * as os from 'node:os';
import * as path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const require = createRequire(import.meta.url);
const vsctm = require('vscode-textmate');
const oniguruma = require('vscode-oniguruma');

export const EXTENSION_DIR = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
export const REPO = path.resolve(EXTENSION_DIR, '..', '..');
export const GRAMMAR_DIR = path.join(REPO, 'tree-sitter-coplan');
export const GRAMMAR_JSON = path.join(EXTENSION_DIR, 'syntaxes', 'coplan.tmLanguage.json');

/** The files compared: every shipped task, the invalid ones, and the grammar's sample of all constructs. */
export function taskFiles() {
  const list = (dir) =>
    fs.existsSync(dir)
      ? fs.readdirSync(dir).filter((f) => f.endsWith('.coplan')).sort().map((f) => path.join(dir, f))
      : [];
  return [
    ...list(path.join(REPO, 'tasks')),
    ...list(path.join(REPO, 'tasks', 'invalid')),
    ...list(path.join(GRAMMAR_DIR, 'test', 'samples')),
  ];
}

// ------------------------------------------------------------ tree-sitter

const TS_CLASSES = [
  [/^comment/, 'comment'],
  [/^keyword/, 'keyword'],
  [/^operator/, 'operator'],
  [/^punctuation/, 'punctuation'],
  [/^number/, 'number'],
  [/^type\.builtin/, 'unit'],
  [/^constant\.builtin/, 'constant'],
  [/^variable\.builtin/, 'selector'],
  [/^function\.builtin/, 'function'],
  [/^function\.call/, 'call'],
  [/^function$/, 'relation'],
  [/^type$/, 'frame'],
  [/^module/, 'module'],
  [/^label/, 'label'],
  [/^property/, 'property'],
  [/^variable$/, 'variable'],
];

export function tsClass(capture) {
  for (const [re, cls] of TS_CLASSES) if (re.test(capture)) return cls;
  throw new Error(`highlights.scm capture @${capture} has no class: add it to TS_CLASSES`);
}

/** The tree-sitter CLI, or undefined. `TREE_SITTER` overrides the lookup. */
export function findTreeSitter() {
  const candidates = [process.env.TREE_SITTER, 'tree-sitter', path.join(os.homedir(), '.cargo', 'bin', 'tree-sitter')].filter(Boolean);
  for (const c of candidates) {
    try {
      const v = execFileSync(c, ['--version'], { encoding: 'utf8', timeout: 20_000, stdio: ['ignore', 'pipe', 'ignore'] });
      return { path: c, version: v.trim() };
    } catch {
      // next
    }
  }
  return undefined;
}

/**
 * Runs `tree-sitter query --captures highlights.scm FILES` from the grammar
 * directory, with a throw-away configuration directory and the compiled
 * parser cached under COPLAN_CACHE. Returns, per file, the captures with
 * row and byte columns.
 */
export function treeSitterCaptures(cli, files) {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'coplan-ts-'));
  const cache = path.join(process.env.COPLAN_CACHE || path.join(os.homedir(), '.cache', 'coplan'), 'tree-sitter-cache');
  fs.mkdirSync(cache, { recursive: true });
  const env = { ...process.env, TREE_SITTER_DIR: path.join(tmp, 'config'), XDG_CACHE_HOME: cache };
  try {
    fs.mkdirSync(env.TREE_SITTER_DIR, { recursive: true });
    execFileSync(cli, ['init-config'], { env, stdio: 'ignore', timeout: 30_000 });
    const out = execFileSync(
      cli,
      ['query', '-p', GRAMMAR_DIR, '--captures', path.join('queries', 'highlights.scm'), ...files],
      { cwd: GRAMMAR_DIR, env, encoding: 'utf8', maxBuffer: 256 * 1024 * 1024, timeout: 300_000 },
    );
    return parseCaptures(out, files);
  } finally {
    fs.rmSync(tmp, { recursive: true, force: true });
  }
}

/** Parses the CLI's output: a line with the file, then one indented line per capture. */
export function parseCaptures(out, files) {
  const byFile = new Map(files.map((f) => [f, []]));
  const resolved = new Map(files.map((f) => [path.resolve(GRAMMAR_DIR, f), f]));
  let current;
  const re = /capture: (?:\d+ - )?([\w.]+), start: \((\d+), (\d+)\), end: \((\d+), (\d+)\)/;
  for (const line of out.split('\n')) {
    if (line.trim() === '') continue;
    if (!/^\s/.test(line)) {
      // A file name; anything else at column 0 continues a multi-line capture text.
      const f = resolved.get(path.resolve(GRAMMAR_DIR, line.trim()));
      if (f) current = f;
      continue;
    }
    if (!current) throw new Error(`tree-sitter output does not start with a file name: ${line}`);
    const m = re.exec(line);
    if (!m) continue;
    byFile.get(current).push({
      capture: m[1],
      start: [Number(m[2]), Number(m[3])],
      end: [Number(m[4]), Number(m[5])],
    });
  }
  return byFile;
}

/** UTF-16 index of a UTF-8 byte column in a line. */
function charIndex(line, byteCol) {
  return Buffer.from(line, 'utf8').subarray(0, byteCol).toString('utf8').length;
}

/** Per line, the class of every character (undefined where tree-sitter captures nothing). */
export function treeSitterClasses(text, captures) {
  const lines = text.split('\n');
  const classes = lines.map((l) => new Array(l.length).fill(undefined));
  // Outer captures first, so that an inner one (a smaller node) wins.
  const sized = captures.map((c) => {
    const size = (c.end[0] - c.start[0]) * 1e6 + (c.end[1] - c.start[1]);
    return { ...c, size };
  });
  sized.sort((a, b) => b.size - a.size);
  for (const c of sized) {
    const cls = tsClass(c.capture);
    for (let row = c.start[0]; row <= c.end[0] && row < lines.length; row++) {
      const line = lines[row];
      const from = row === c.start[0] ? charIndex(line, c.start[1]) : 0;
      const to = row === c.end[0] ? charIndex(line, c.end[1]) : line.length;
      for (let i = from; i < to; i++) classes[row][i] = cls;
    }
  }
  return classes;
}

// --------------------------------------------------------------- TextMate

const TM_CLASSES = [
  [/^comment\.|^punctuation\.definition\.comment\./, 'comment'],
  [/^keyword\.operator\.word\./, 'keyword'],
  [/^keyword\.operator\./, 'operator'],
  [/^keyword\.other\.unit\./, 'unit'],
  [/^keyword\.|^storage\.type\./, 'keyword'],
  [/^constant\.numeric\./, 'number'],
  [/^constant\.language\./, 'constant'],
  [/^variable\.language\./, 'selector'],
  [/^support\.function\./, 'function'],
  [/^entity\.name\.function\.call\./, 'call'],
  [/^entity\.name\.function\./, 'relation'],
  [/^entity\.name\.type\./, 'frame'],
  [/^entity\.name\.namespace\./, 'module'],
  [/^entity\.name\.label\./, 'label'],
  [/^variable\.other\.property\./, 'property'],
  [/^variable\.other\./, 'variable'],
  [/^punctuation\./, 'punctuation'],
];

export function tmClass(scopes) {
  for (let i = scopes.length - 1; i >= 0; i--) {
    for (const [re, cls] of TM_CLASSES) if (re.test(scopes[i])) return cls;
  }
  return undefined;
}

let onigLib;
async function onig() {
  if (!onigLib) {
    const wasm = fs.readFileSync(require.resolve('vscode-oniguruma/release/onig.wasm'));
    await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
    onigLib = {
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (s) => new oniguruma.OnigString(s),
    };
  }
  return onigLib;
}

/** Loads a grammar given as a JSON object (so tests can load a changed copy). */
export async function loadGrammar(rawJson) {
  const registry = new vsctm.Registry({
    onigLib: onig(),
    loadGrammar: async (scopeName) =>
      scopeName === 'source.coplan' ? vsctm.parseRawGrammar(JSON.stringify(rawJson), 'coplan.tmLanguage.json') : null,
  });
  const grammar = await registry.loadGrammar('source.coplan');
  if (!grammar) throw new Error('the TextMate grammar did not load');
  return grammar;
}

export function readGrammarJson() {
  return JSON.parse(fs.readFileSync(GRAMMAR_JSON, 'utf8'));
}

/** Per line, the class of every character after the TextMate grammar. */
export function textMateClasses(grammar, text) {
  const lines = text.split('\n');
  let stack = vsctm.INITIAL;
  return lines.map((line) => {
    const r = grammar.tokenizeLine(line, stack, 10_000);
    if (r.stoppedEarly) throw new Error(`tokenizing stopped early at: ${line}`);
    stack = r.ruleStack;
    const classes = new Array(line.length).fill(undefined);
    for (const t of r.tokens) {
      const cls = tmClass(t.scopes);
      for (let i = t.startIndex; i < Math.min(t.endIndex, line.length); i++) classes[i] = cls;
    }
    return classes;
  });
}

/**
 * Disagreements: every character tree-sitter classifies (whitespace aside)
 * must have the same class in TextMate. Runs of characters are reported as
 * one entry: `file:line:col  text  tree-sitter=X textmate=Y`.
 */
export function compare(file, text, tsClasses, tmClasses) {
  const lines = text.split('\n');
  const out = [];
  let checked = 0;
  lines.forEach((line, row) => {
    let run;
    const flush = () => {
      if (run) out.push(run);
      run = undefined;
    };
    for (let i = 0; i < line.length; i++) {
      const ts = tsClasses[row]?.[i];
      if (ts === undefined || /\s/.test(line[i])) {
        flush();
        continue;
      }
      checked++;
      const tm = tmClasses[row]?.[i] ?? 'none';
      if (tm === ts) {
        flush();
        continue;
      }
      if (run && run.ts === ts && run.tm === tm && run.end === i) {
        run.text += line[i];
        run.end = i + 1;
      } else {
        flush();
        run = { file, line: row + 1, col: i + 1, end: i + 1, text: line[i], ts, tm };
      }
    }
    flush();
  });
  return { disagreements: out, checked };
}

export function formatDisagreement(d) {
  return `${path.relative(REPO, d.file)}:${d.line}:${d.col}  ${JSON.stringify(d.text)}  tree-sitter=${d.ts} textmate=${d.tm}`;
}
