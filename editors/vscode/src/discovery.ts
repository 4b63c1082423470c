// Where the language server and the command-line tool are found. Pure: the
// file system is reached only through the `isExecutable` function passed in,
// so the order can be tested without VS Code.

import * as nodePath from 'node:path';

function pathFor(platform: string): typeof nodePath.posix {
  return platform === 'win32' ? nodePath.win32 : nodePath.posix;
}

export interface DiscoveryEnv {
  /** The `PATH` environment variable (may be undefined). */
  pathVar: string | undefined;
  /** The user's home directory. */
  home: string;
  /** `process.platform`. */
  platform: string;
  /** Directory against which relative settings are resolved (first workspace folder), if any. */
  baseDir?: string;
  /** True when the path names an executable regular file. */
  isExecutable: (p: string) => boolean;
}

export interface Found {
  command: string;
  args: string[];
  /** Where it came from, for messages: `setting coplan.server.path`, `PATH`, … */
  source: string;
}

export interface NotFound {
  /** Every location that was tried, in order, for the error message. */
  tried: string[];
  /** Set when a configured path is wrong (then nothing else is tried). */
  badSetting?: { key: string; value: string };
}

export type Discovery = { ok: true; found: Found } | { ok: false; notFound: NotFound };

function exeNames(base: string, platform: string): string[] {
  return platform === 'win32' ? [`${base}.exe`, `${base}.cmd`, base] : [base];
}

/** `~` and `~/…` expanded, relative paths resolved against `baseDir`. */
export function expandPath(value: string, env: Pick<DiscoveryEnv, 'home' | 'baseDir' | 'platform'>): string {
  const path = pathFor(env.platform);
  let p = value.trim();
  if (p === '~') {
    p = env.home;
  } else if (p.startsWith('~/') || p.startsWith('~\\')) {
    p = path.join(env.home, p.slice(2));
  }
  if (!path.isAbsolute(p) && env.baseDir) {
    p = path.resolve(env.baseDir, p);
  }
  return p;
}

/** Finds `name` in the directories of `PATH`. */
export function whichOnPath(name: string, env: DiscoveryEnv): string | undefined {
  const path = pathFor(env.platform);
  const sep = env.platform === 'win32' ? ';' : ':';
  for (const dir of (env.pathVar ?? '').split(sep)) {
    if (!dir) continue;
    for (const exe of exeNames(name, env.platform)) {
      const candidate = path.join(dir, exe);
      if (env.isExecutable(candidate)) return candidate;
    }
  }
  return undefined;
}

/** True when the executable is `coplanc` (which serves LSP as `coplanc lsp`). */
export function isCoplanc(p: string): boolean {
  const base = (p.split(/[\\/]/).pop() ?? p).toLowerCase().replace(/\.(exe|cmd)$/, '');
  return base === 'coplanc';
}

function cargoBin(name: string, env: DiscoveryEnv): string {
  return pathFor(env.platform).join(env.home, '.cargo', 'bin', exeNames(name, env.platform)[0]);
}

/**
 * The language server: the setting `coplan.server.path` (a `coplanc` there is
 * started with `lsp`), else `coplan-lsp` on PATH, else `~/.cargo/bin/coplan-lsp`,
 * else `coplanc` on PATH (with `lsp`), else `~/.cargo/bin/coplanc` (with `lsp`).
 */
export function findServer(setting: string | undefined, env: DiscoveryEnv): Discovery {
  const tried: string[] = [];
  const withArgs = (command: string, source: string): Discovery => ({
    ok: true,
    found: { command, args: isCoplanc(command) ? ['lsp'] : [], source },
  });
  if (setting && setting.trim() !== '') {
    const p = expandPath(setting, env);
    if (env.isExecutable(p)) return withArgs(p, 'setting coplan.server.path');
    return { ok: false, notFound: { tried: [p], badSetting: { key: 'coplan.server.path', value: setting } } };
  }
  const onPath = whichOnPath('coplan-lsp', env);
  if (onPath) return withArgs(onPath, 'PATH');
  tried.push('coplan-lsp on PATH');
  const cargo = cargoBin('coplan-lsp', env);
  if (env.isExecutable(cargo)) return withArgs(cargo, '~/.cargo/bin');
  tried.push(cargo);
  const coplancOnPath = whichOnPath('coplanc', env);
  if (coplancOnPath) return withArgs(coplancOnPath, 'PATH');
  tried.push('coplanc on PATH');
  const coplancCargo = cargoBin('coplanc', env);
  if (env.isExecutable(coplancCargo)) return withArgs(coplancCargo, '~/.cargo/bin');
  tried.push(coplancCargo);
  return { ok: false, notFound: { tried } };
}

/**
 * The command-line tool for Check and Build: the setting `coplan.cli.path`,
 * else `coplanc` next to a configured server (a `target/debug/coplan-lsp`
 * has its `coplanc` beside it; a configured `coplanc` is itself), else
 * `coplanc` on PATH, else `~/.cargo/bin/coplanc`.
 */
export function findCli(setting: string | undefined, serverSetting: string | undefined, env: DiscoveryEnv): Discovery {
  const tried: string[] = [];
  const found = (command: string, source: string): Discovery => ({ ok: true, found: { command, args: [], source } });
  if (setting && setting.trim() !== '') {
    const p = expandPath(setting, env);
    if (env.isExecutable(p)) return found(p, 'setting coplan.cli.path');
    return { ok: false, notFound: { tried: [p], badSetting: { key: 'coplan.cli.path', value: setting } } };
  }
  if (serverSetting && serverSetting.trim() !== '') {
    const server = expandPath(serverSetting, env);
    const path = pathFor(env.platform);
    const sibling = isCoplanc(server) ? server : path.join(path.dirname(server), exeNames('coplanc', env.platform)[0]);
    if (env.isExecutable(sibling)) return found(sibling, 'beside coplan.server.path');
    tried.push(sibling);
  }
  const onPath = whichOnPath('coplanc', env);
  if (onPath) return found(onPath, 'PATH');
  tried.push('coplanc on PATH');
  const cargo = cargoBin('coplanc', env);
  if (env.isExecutable(cargo)) return found(cargo, '~/.cargo/bin');
  tried.push(cargo);
  return { ok: false, notFound: { tried } };
}

/** The error message for a missing server or CLI. */
export function notFoundMessage(what: 'server' | 'cli', nf: NotFound): string {
  if (nf.badSetting) {
    return `Coplan: ${nf.badSetting.key} is "${nf.badSetting.value}", which is not an executable file (${nf.tried[0]}).`;
  }
  const thing = what === 'server' ? 'the language server (coplan-lsp or coplanc)' : 'coplanc';
  const setting = what === 'server' ? 'coplan.server.path' : 'coplan.cli.path';
  return (
    `Coplan: cannot find ${thing}. Tried: ${nf.tried.join(', ')}. ` +
    `Install it (cargo install --path crates/${what === 'server' ? 'coplan-lsp' : 'coplanc'}) or set ${setting}.`
  );
}
