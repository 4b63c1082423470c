// The planning outcome as a status bar text, and the bookkeeping that turns
// the server's messages into it. Pure: the VS Code side only renders the
// view and opens/closes the progress notifications this module asks for.
//
// Sources, in order of preference:
// - the `coplan/planStatus` notification (`{uri, version, state, ok, summary}`);
// - as a fallback for servers without it: `$/progress` begin (`Planning <file>`)
//   and end (message = the outcome), and the outcome diagnostics (`CP5100`
//   information, or a planner error `CP5002`…`CP5006`).

export type PlanState = 'planning' | 'done' | 'cancelled';

export interface PlanStatus {
  uri: string;
  version?: number | null;
  state: PlanState;
  ok: boolean | null;
  summary: string;
}

export type Outcome = 'planning' | 'planned' | 'not-planned' | 'failed' | 'cancelled' | 'idle';

export interface StatusView {
  text: string;
  tooltip: string;
  outcome: Outcome;
}

/** Longest reason shown in the status bar; the tooltip has all of it. */
export const MAX_REASON = 48;

/** The last path segment of a URI, decoded (`file:///a/b%20c.coplan` → `b c.coplan`). */
export function fileName(uri: string): string {
  const tail = uri.replace(/[?#].*$/, '').split('/').filter((s) => s !== '').pop() ?? uri;
  try {
    return decodeURIComponent(tail);
  } catch {
    return tail;
  }
}

/** Which outcome a one-line summary (as the server writes it) describes. */
export function classify(summary: string, ok: boolean | null, state: PlanState = 'done'): Outcome {
  if (state === 'planning') return 'planning';
  if (state === 'cancelled') return 'cancelled';
  const s = summary.trim();
  if (/^planned\b/.test(s)) return 'planned';
  if (/^not planned\b/.test(s)) return 'not-planned';
  if (/^planning failed\b/.test(s)) return 'failed';
  if (/^planning cancelled\b/.test(s)) return 'cancelled';
  if (ok === true) return 'planned';
  return 'failed';
}

function shorten(s: string, max: number): string {
  const one = s.replace(/\s+/g, ' ').trim();
  return one.length <= max ? one : `${one.slice(0, max - 1).trimEnd()}…`;
}

/** The part of `prefix: rest` after the prefix (`not planned: x` → `x`). */
function after(summary: string, prefix: RegExp): string {
  return summary.replace(prefix, '').replace(/^\s*:\s*/, '').trim();
}

/** The status bar text and tooltip for one planning status. */
export function statusView(status: PlanStatus): StatusView {
  const name = fileName(status.uri);
  const version = status.version === undefined || status.version === null ? '' : ` (version ${status.version})`;
  const summary = status.summary.trim();
  const outcome = classify(summary, status.ok, status.state);
  const tooltip = (body: string) => `${name}${version}: ${body}`;
  switch (outcome) {
    case 'planning':
      return { text: '$(sync~spin) coplan: planning…', tooltip: tooltip(`planning… ${summary}`.trim()), outcome };
    case 'planned': {
      // "planned in 0.12 s: 1 intermediate goal space(s), …" → "planned in 0.12 s"
      const head = summary.split(':')[0].trim() || 'planned';
      return { text: `$(check) coplan: ${shorten(head, MAX_REASON)}`, tooltip: tooltip(summary || 'planned'), outcome };
    }
    case 'not-planned': {
      const reason = after(summary, /^not planned/);
      const text = reason ? `coplan: not planned: ${shorten(reason, MAX_REASON)}` : 'coplan: not planned';
      return { text: `$(warning) ${text}`, tooltip: tooltip(summary), outcome };
    }
    case 'failed': {
      const reason = /^planning failed/.test(summary) ? after(summary, /^planning failed/) : summary;
      const text = reason ? `coplan: planning failed: ${shorten(reason, MAX_REASON)}` : 'coplan: planning failed';
      return { text: `$(error) ${text}`, tooltip: tooltip(summary || 'planning failed'), outcome };
    }
    case 'cancelled':
      return { text: '$(circle-slash) coplan: planning cancelled', tooltip: tooltip(summary || 'planning cancelled'), outcome };
    default:
      return idleView();
  }
}

export function idleView(detail = 'Save a task to plan it (coplan.planOnSave), or run "Coplan: Plan Now".'): StatusView {
  return { text: 'coplan: ready', tooltip: detail, outcome: 'idle' };
}

/** A diagnostic as far as the fallback needs it. */
export interface DiagnosticLike {
  code?: string | number | { value: string | number } | null;
  message: string;
}

function codeOf(d: DiagnosticLike): string {
  const c = d.code;
  if (c === undefined || c === null) return '';
  if (typeof c === 'object') return String(c.value);
  return String(c);
}

/** Planner diagnostics that report a failed run (docs/diagnostics.md). */
const FAILURE_CODES = new Set(['CP5002', 'CP5003', 'CP5004', 'CP5005', 'CP5006']);

/** The planning outcome the diagnostics of a document report, if any. */
export function outcomeFromDiagnostics(uri: string, diagnostics: DiagnosticLike[]): PlanStatus | undefined {
  const failure = diagnostics.find((d) => FAILURE_CODES.has(codeOf(d)));
  if (failure) {
    return { uri, state: 'done', ok: false, summary: `planning failed: ${failure.message.split('\n')[0]}` };
  }
  const info = diagnostics.find((d) => codeOf(d) === 'CP5100');
  if (info) {
    const summary = info.message.split('\n')[0];
    return { uri, state: 'done', ok: classify(summary, null) === 'planned', summary };
  }
  return undefined;
}

/** What the renderer must do after an event. */
export interface Update {
  view: StatusView;
  /** Open a progress notification with this key and title (if none with the key is open). */
  startProgress?: { key: string; title: string };
  /** Close the progress notification with this key. */
  endProgress?: string;
}

/**
 * Follows the planning runs. Keys of progress notifications are file names,
 * so a `coplan/planStatus` and a `$/progress` for the same run share one
 * notification.
 */
export class PlanTracker {
  private view: StatusView = idleView();
  private sawPlanStatus = false;
  private readonly progressTitles = new Map<string, string>();
  private lastDiagnosticSummary = new Map<string, string>();
  private readonly finished = new Map<string, PlanStatus>();

  current(): StatusView {
    return this.view;
  }

  /** True once the server sent `coplan/planStatus` (the fallbacks are then ignored). */
  get hasPlanStatus(): boolean {
    return this.sawPlanStatus;
  }

  /** The last finished run of a document (by URI; by file name for `$/progress`), if any. */
  lastOutcome(uri: string): PlanStatus | undefined {
    return this.finished.get(uri) ?? this.finished.get(fileName(uri));
  }

  onPlanStatus(status: PlanStatus): Update {
    this.sawPlanStatus = true;
    this.view = statusView(status);
    if (status.state === 'done') this.finished.set(status.uri, status);
    const key = fileName(status.uri);
    if (status.state === 'planning') {
      return { view: this.view, startProgress: { key, title: `Planning ${key}` } };
    }
    return { view: this.view, endProgress: key };
  }

  /** `$/progress` begin; `title` is `Planning <file name>`. */
  onProgressBegin(token: string | number, title: string | undefined): Update | undefined {
    const m = /^Planning\s+(.+)$/.exec(title ?? '');
    if (!m) return undefined;
    const key = m[1].trim();
    this.progressTitles.set(String(token), key);
    if (this.sawPlanStatus) return undefined;
    this.view = statusView({ uri: key, state: 'planning', ok: null, summary: '' });
    return { view: this.view, startProgress: { key, title: `Planning ${key}` } };
  }

  /** `$/progress` end; `message` is the outcome in one line. */
  onProgressEnd(token: string | number, message: string | undefined): Update | undefined {
    const key = this.progressTitles.get(String(token));
    if (key === undefined) return undefined;
    this.progressTitles.delete(String(token));
    if (this.sawPlanStatus) return undefined;
    const summary = message ?? '';
    if (summary.trim() !== '') {
      const status: PlanStatus = { uri: key, state: 'done', ok: classify(summary, null) === 'planned', summary };
      this.finished.set(key, status);
      this.view = statusView(status);
    } else if (this.view.outcome === 'planning') {
      this.view = idleView();
    }
    return { view: this.view, endProgress: key };
  }

  /** Published diagnostics of a document: an outcome diagnostic that is new updates the view. */
  onDiagnostics(uri: string, diagnostics: DiagnosticLike[]): Update | undefined {
    if (this.sawPlanStatus) return undefined;
    const status = outcomeFromDiagnostics(uri, diagnostics);
    if (!status) {
      this.lastDiagnosticSummary.delete(uri);
      return undefined;
    }
    if (this.lastDiagnosticSummary.get(uri) === status.summary) return undefined;
    this.lastDiagnosticSummary.set(uri, status.summary);
    this.finished.set(uri, status);
    this.view = statusView(status);
    return { view: this.view, endProgress: fileName(uri) };
  }
}
