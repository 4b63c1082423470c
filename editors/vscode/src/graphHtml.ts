// The HTML of the graph view: the `coplan/graph` SVG inline, under a strict
// Content-Security-Policy (no scripts at all, styles only with a nonce). Pure.

export interface GraphResult {
  task: string;
  svg: string;
  dot?: string;
  json?: unknown;
  cycles?: string[];
  version?: number | null;
}

export interface GraphPage {
  /** The graph to show (the last good one when the newest version has errors). */
  graph?: GraphResult;
  /** File name of the document, for the header. */
  fileName: string;
  /** A line above the graph (e.g. why it is out of date), if any. */
  notice?: string;
  /** A fresh random nonce for the style element. */
  nonce: string;
  /** `webview.cspSource` (allowed for images only). */
  cspSource: string;
}

export function panelTitle(task: string | undefined): string {
  return `Coplan graph: ${task && task.trim() !== '' ? task : '(no task)'}`;
}

export function escapeHtml(s: string): string {
  return s
    .replace(/&/g, '&amp;')
    .replace(/</g, '&lt;')
    .replace(/>/g, '&gt;')
    .replace(/"/g, '&quot;')
    .replace(/'/g, '&#39;');
}

/**
 * The SVG as an element for inline HTML: without the XML declaration, the
 * DOCTYPE and comments; scripts, event-handler attributes and `javascript:`
 * links removed (the CSP forbids them anyway: this keeps the markup honest).
 */
export function inlineSvg(svg: string): string {
  let s = svg
    .replace(/<\?xml[\s\S]*?\?>/g, '')
    .replace(/<!DOCTYPE[\s\S]*?>/gi, '')
    .replace(/<!--[\s\S]*?-->/g, '')
    .replace(/<script\b[\s\S]*?<\/script\s*>/gi, '')
    .replace(/<script\b[^>]*\/>/gi, '')
    .replace(/\son[a-z]+\s*=\s*("[^"]*"|'[^']*'|[^\s>]+)/gi, '')
    .replace(/(href\s*=\s*["'])\s*javascript:[^"']*/gi, '$1#');
  s = s.trim();
  const start = s.search(/<svg\b/i);
  return start > 0 ? s.slice(start) : s;
}

/** The policy: nothing but a nonce'd style element and images from the webview or data: URIs. */
export function contentSecurityPolicy(nonce: string, cspSource: string): string {
  return [
    "default-src 'none'",
    `style-src 'nonce-${nonce}'`,
    `img-src ${cspSource} data:`,
    "script-src 'none'",
    "frame-src 'none'",
    "form-action 'none'",
    "base-uri 'none'",
  ].join('; ');
}

const STYLE = `
  body { font-family: var(--vscode-font-family); font-size: var(--vscode-font-size);
         color: var(--vscode-foreground); background: var(--vscode-editor-background); padding: 0 1em 1em; }
  header { display: flex; gap: 1em; align-items: baseline; }
  header h1 { font-size: 1.2em; margin: 0.6em 0; }
  header .meta { opacity: 0.7; }
  .notice { padding: 0.4em 0.8em; margin: 0.4em 0; border-left: 3px solid var(--vscode-editorWarning-foreground, #cca700);
            background: var(--vscode-textBlockQuote-background); }
  .graph { background: #ffffff; color: #000000; border-radius: 4px; padding: 0.5em; overflow: auto; }
  .graph svg { max-width: 100%; height: auto; display: block; margin: auto; }
  .cycles h2 { font-size: 1em; }
  .empty { opacity: 0.8; }
`;

export function graphHtml(page: GraphPage): string {
  const csp = contentSecurityPolicy(page.nonce, page.cspSource);
  const g = page.graph;
  const title = escapeHtml(panelTitle(g?.task));
  const meta = escapeHtml(
    g && g.version !== undefined && g.version !== null ? `${page.fileName} · version ${g.version}` : page.fileName,
  );
  const notice = page.notice ? `<div class="notice" role="status">${escapeHtml(page.notice)}</div>` : '';
  let body: string;
  if (g) {
    const cycles = g.cycles ?? [];
    const list =
      cycles.length === 0
        ? '<p>No closed chains.</p>'
        : `<ul>${cycles.map((c) => `<li>${escapeHtml(c)}</li>`).join('')}</ul>`;
    body =
      `<main class="graph" aria-label="task graph">${inlineSvg(g.svg)}</main>\n` +
      `<section class="cycles"><h2>Closed chains (${cycles.length})</h2>${list}</section>`;
  } else {
    body = '<p class="empty">No graph yet: the task has not been checked without syntax errors.</p>';
  }
  return `<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="UTF-8">
<meta http-equiv="Content-Security-Policy" content="${escapeHtml(csp)}">
<meta name="viewport" content="width=device-width, initial-scale=1.0">
<title>${title}</title>
<style nonce="${escapeHtml(page.nonce)}">${STYLE}</style>
</head>
<body>
<header><h1>${escapeHtml(g?.task ?? '')}</h1><span class="meta">${meta}</span></header>
${notice}
${body}
</body>
</html>
`;
}

/** A nonce: 32 characters of [A-Za-z0-9] from the given random source. */
export function makeNonce(random: () => number = Math.random): string {
  const chars = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789';
  let s = '';
  for (let i = 0; i < 32; i++) s += chars.charAt(Math.floor(random() * chars.length));
  return s;
}
