// The TextMate grammar against tree-sitter's highlight queries on every
// shipped task: the same token class on every character tree-sitter
// classifies. Needs the tree-sitter CLI (TREE_SITTER, PATH or
// ~/.cargo/bin); skipped with a message when it is absent.
import assert from 'node:assert/strict';
import * as fs from 'node:fs';
import { before, describe, it } from 'node:test';
import {
  compare,
  findTreeSitter,
  formatDisagreement,
  loadGrammar,
  readGrammarJson,
  taskFiles,
  textMateClasses,
  treeSitterCaptures,
  treeSitterClasses,
} from './classes.mjs';

const cli = findTreeSitter();
const skip = cli ? false : 'tree-sitter CLI not found (install tree-sitter-cli 0.27.1: cargo install tree-sitter-cli --locked --version 0.27.1, or set TREE_SITTER)';
if (!cli) console.log(`# SKIP token classes: ${skip}`);

describe('TextMate token classes agree with tree-sitter highlights', { skip }, () => {
  const files = taskFiles();
  let captures;
  let tsByFile;
  before(() => {
    console.log(`${cli.version}; ${files.length} files`);
    captures = treeSitterCaptures(cli.path, files);
    tsByFile = new Map(files.map((f) => {
      const text = fs.readFileSync(f, 'utf8');
      return [f, { text, classes: treeSitterClasses(text, captures.get(f)) }];
    }));
  });

  async function disagreements(grammarJson) {
    const grammar = await loadGrammar(grammarJson);
    const all = [];
    let checked = 0;
    for (const f of files) {
      const { text, classes } = tsByFile.get(f);
      const r = compare(f, text, classes, textMateClasses(grammar, text));
      all.push(...r.disagreements);
      checked += r.checked;
    }
    return { all, checked };
  }

  it('covers the shipped tasks, the invalid ones and the sample', () => {
    assert.ok(files.some((f) => f.endsWith('/tasks/transport.coplan')));
    assert.ok(files.filter((f) => f.includes('/tasks/invalid/')).length >= 10);
    let n = 0;
    for (const f of files) n += captures.get(f).length;
    assert.ok(n > 1000, `tree-sitter gave ${n} captures`);
  });

  it('every character tree-sitter classifies has the same class in TextMate', async () => {
    const { all, checked } = await disagreements(readGrammarJson());
    console.log(`${checked} characters compared, ${all.length} disagreement(s)`);
    assert.ok(checked > 10_000, `only ${checked} characters compared`);
    assert.deepEqual(all.map(formatDisagreement), []);
  });

  // The comparison must notice a grammar that lost a keyword or a class.
  const removeKeyword = (rule, field, keyword) => (g) => {
    const r = g.repository[rule];
    const before = r[field];
    r[field] = before.replace(new RegExp(`\\b${keyword}\\b`), `${keyword}_REMOVED`);
    assert.notEqual(r[field], before, `${keyword} is not in ${rule}.${field}`);
  };
  const mentions = (keyword) => (d) => d.ts === 'keyword' && d.text.trim() === keyword;
  const mutations = [
    ...[
      ['constraint-keyword', 'match', 'GOAL'],
      ['constraint-keyword', 'match', 'START'],
      ['constraint-keyword', 'match', 'FIXED'],
      ['logical', 'match', 'AND'],
      ['frame-kind', 'match', 'EFFECTOR'],
      ['interpolation', 'match', 'LINEAR'],
      ['relations-section', 'begin', 'RELATIONS'],
      ['termination-clause', 'begin', 'TERMINATION'],
    ].map(([rule, field, kw]) => [`${kw} removed from ${rule}`, removeKeyword(rule, field, kw), mentions(kw === 'LINEAR' ? 'LINEAR_INTERPOLATED' : kw)]),
    ['units not recognised after numbers', (g) => {
      delete g.repository.number.captures['2'];
    }, (d) => d.ts === 'unit'],
    ['frames in member expressions not recognised', (g) => {
      g.repository.member.captures['1'] = {};
    }, (d) => d.ts === 'frame'],
  ];
  for (const [name, mutate, expected] of mutations) {
    it(`fails when the grammar is changed: ${name}`, async () => {
      const g = readGrammarJson();
      mutate(g);
      const { all } = await disagreements(g);
      assert.ok(all.some(expected), `no disagreement noticed (${all.length} others)`);
    });
  }
});
