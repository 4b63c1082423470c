// The extension's settings mapped to the server's configuration
// (initializationOptions and workspace/didChangeConfiguration). Pure.

export interface ServerSettings {
  planOnSave: boolean;
  planTimeBudgetMs: number;
  planSeed: number;
  debounceMs: number;
}

export const DEFAULTS: ServerSettings = {
  planOnSave: true,
  planTimeBudgetMs: 10000,
  planSeed: 0,
  debounceMs: 50,
};

/** Bounds the server accepts (docs/lsp.md): budget 1 ms … 1 h, debounce ≤ 10 s. */
const LIMITS = {
  planTimeBudgetMs: [1, 3_600_000],
  planSeed: [0, Number.MAX_SAFE_INTEGER],
  debounceMs: [0, 10_000],
} as const;

/** Reads a `coplan.*` value: `get('planOnSave')` is `coplan.planOnSave`. */
export type Getter = (key: string) => unknown;

function int(v: unknown, fallback: number, [lo, hi]: readonly [number, number]): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) return fallback;
  return Math.min(hi, Math.max(lo, Math.round(v)));
}

/** The four server settings from the `coplan` configuration section, with defaults and bounds. */
export function serverSettings(get: Getter): ServerSettings {
  const planOnSave = get('planOnSave');
  return {
    planOnSave: typeof planOnSave === 'boolean' ? planOnSave : DEFAULTS.planOnSave,
    planTimeBudgetMs: int(get('planTimeBudgetMs'), DEFAULTS.planTimeBudgetMs, LIMITS.planTimeBudgetMs),
    planSeed: int(get('planSeed'), DEFAULTS.planSeed, LIMITS.planSeed),
    debounceMs: int(get('debounceMs'), DEFAULTS.debounceMs, LIMITS.debounceMs),
  };
}

/** `initializationOptions` of the initialize request (flat, as docs/lsp.md allows). */
export function initializationOptions(get: Getter): ServerSettings {
  return serverSettings(get);
}

/** `params` of workspace/didChangeConfiguration: the settings under a `coplan` key. */
export function didChangeConfigurationParams(get: Getter): { settings: { coplan: ServerSettings } } {
  return { settings: { coplan: serverSettings(get) } };
}

/** Settings whose change needs a restart of the server rather than a notification. */
export const RESTART_KEYS = ['coplan.server.path'];
