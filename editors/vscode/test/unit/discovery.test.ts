import assert from 'node:assert/strict';
import { describe, it } from 'node:test';
import { findCli, findServer, isCoplanc, notFoundMessage, type DiscoveryEnv } from '../../src/discovery';

function env(executables: string[], extra: Partial<DiscoveryEnv> = {}): DiscoveryEnv {
  const set = new Set(executables);
  return {
    pathVar: '/usr/local/bin:/opt/coplan/bin',
    home: '/home/u',
    platform: 'linux',
    isExecutable: (p) => set.has(p),
    ...extra,
  };
}

describe('findServer', () => {
  it('uses the setting first, and starts coplanc there with lsp', () => {
    const e = env(['/x/coplan-lsp', '/usr/local/bin/coplan-lsp', '/x/coplanc']);
    assert.deepEqual(findServer('/x/coplan-lsp', e), {
      ok: true,
      found: { command: '/x/coplan-lsp', args: [], source: 'setting coplan.server.path' },
    });
    assert.deepEqual(findServer('/x/coplanc', e), {
      ok: true,
      found: { command: '/x/coplanc', args: ['lsp'], source: 'setting coplan.server.path' },
    });
  });

  it('expands ~ and resolves a relative setting against the workspace folder', () => {
    const e = env(['/home/u/bin/coplan-lsp', '/ws/target/debug/coplan-lsp'], { baseDir: '/ws' });
    assert.equal(findServer('~/bin/coplan-lsp', e).ok && (findServer('~/bin/coplan-lsp', e) as any).found.command, '/home/u/bin/coplan-lsp');
    const r = findServer('target/debug/coplan-lsp', e);
    assert.ok(r.ok);
    assert.equal(r.found.command, '/ws/target/debug/coplan-lsp');
  });

  it('reports a wrong setting instead of falling back silently', () => {
    const r = findServer('/nope/coplan-lsp', env(['/usr/local/bin/coplan-lsp']));
    assert.equal(r.ok, false);
    assert.ok(!r.ok);
    assert.deepEqual(r.notFound.badSetting, { key: 'coplan.server.path', value: '/nope/coplan-lsp' });
    assert.match(notFoundMessage('server', r.notFound), /coplan\.server\.path is "\/nope\/coplan-lsp", which is not an executable file/);
  });

  it('falls back: coplan-lsp on PATH, ~/.cargo/bin/coplan-lsp, coplanc on PATH, ~/.cargo/bin/coplanc', () => {
    const all = ['/opt/coplan/bin/coplan-lsp', '/home/u/.cargo/bin/coplan-lsp', '/usr/local/bin/coplanc', '/home/u/.cargo/bin/coplanc'];
    const expected = [
      { command: '/opt/coplan/bin/coplan-lsp', args: [], source: 'PATH' },
      { command: '/home/u/.cargo/bin/coplan-lsp', args: [], source: '~/.cargo/bin' },
      { command: '/usr/local/bin/coplanc', args: ['lsp'], source: 'PATH' },
      { command: '/home/u/.cargo/bin/coplanc', args: ['lsp'], source: '~/.cargo/bin' },
    ];
    for (let i = 0; i < all.length; i++) {
      const r = findServer('', env(all.slice(i)));
      assert.ok(r.ok, `step ${i}`);
      assert.deepEqual(r.found, expected[i]);
    }
  });

  it('an empty or blank setting means discovery', () => {
    const r = findServer('   ', env(['/usr/local/bin/coplan-lsp']));
    assert.ok(r.ok);
    assert.equal(r.found.source, 'PATH');
  });

  it('lists every place it tried when nothing is found', () => {
    const r = findServer(undefined, env([]));
    assert.ok(!r.ok);
    assert.deepEqual(r.notFound.tried, [
      'coplan-lsp on PATH',
      '/home/u/.cargo/bin/coplan-lsp',
      'coplanc on PATH',
      '/home/u/.cargo/bin/coplanc',
    ]);
    const msg = notFoundMessage('server', r.notFound);
    assert.match(msg, /cannot find the language server/);
    assert.match(msg, /coplan\.server\.path/);
  });

  it('uses the PATH separator and the .exe suffix on Windows', () => {
    const r = findServer('', env(['C:\\tools\\coplan-lsp.exe'], { platform: 'win32', pathVar: 'C:\\nothing;C:\\tools' }));
    assert.ok(r.ok);
    assert.match(r.found.command, /coplan-lsp\.exe$/);
    assert.equal(isCoplanc('C:\\bin\\coplanc.exe'), true);
    assert.equal(isCoplanc('/bin/coplan-lsp'), false);
  });
});

describe('findCli', () => {
  it('uses coplan.cli.path, then coplanc beside the configured server, then PATH, then ~/.cargo/bin', () => {
    const e = env(['/c/coplanc', '/ws/target/debug/coplanc', '/usr/local/bin/coplanc', '/home/u/.cargo/bin/coplanc']);
    assert.deepEqual(findCli('/c/coplanc', '/ws/target/debug/coplan-lsp', e), {
      ok: true,
      found: { command: '/c/coplanc', args: [], source: 'setting coplan.cli.path' },
    });
    const beside = findCli('', '/ws/target/debug/coplan-lsp', e);
    assert.ok(beside.ok);
    assert.equal(beside.found.command, '/ws/target/debug/coplanc');
    const onPath = findCli('', '', e);
    assert.ok(onPath.ok);
    assert.equal(onPath.found.command, '/usr/local/bin/coplanc');
    const cargo = findCli('', '', env(['/home/u/.cargo/bin/coplanc']));
    assert.ok(cargo.ok);
    assert.equal(cargo.found.command, '/home/u/.cargo/bin/coplanc');
  });

  it('a configured coplanc server is the CLI too', () => {
    const r = findCli('', '/x/coplanc', env(['/x/coplanc']));
    assert.ok(r.ok);
    assert.equal(r.found.command, '/x/coplanc');
  });

  it('reports a missing CLI with its setting', () => {
    const r = findCli('', '', env([]));
    assert.ok(!r.ok);
    assert.match(notFoundMessage('cli', r.notFound), /cannot find coplanc.*coplan\.cli\.path/);
    const bad = findCli('/missing', '', env(['/usr/local/bin/coplanc']));
    assert.ok(!bad.ok);
    assert.equal(bad.notFound.badSetting?.key, 'coplan.cli.path');
  });
});
