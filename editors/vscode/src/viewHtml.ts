// The HTML of the 3D view: the page of `coplan/view` (what `coplanc view`
// writes) as the webview shows it. The page runs its own inline script
// (three.js), so it gets a Content-Security-Policy that allows exactly its
// elements (a nonce on every <script> and <style>) and nothing from the
// network. Pure.

import { escapeHtml } from './graphHtml';

export interface ViewResult {
  html: string;
  version?: number | null;
}

export function viewPanelTitle(fileName: string | undefined): string {
  return `Coplan 3D: ${fileName && fileName.trim() !== '' ? fileName : '(no task)'}`;
}

/**
 * The policy of the 3D view: scripts only with the nonce, inline styles
 * (the page's information panel colours its lines with style attributes),
 * images from the webview and data URLs, nothing else.
 */
export function viewContentSecurityPolicy(nonce: string, cspSource: string): string {
  return [
    "default-src 'none'",
    `script-src 'nonce-${nonce}'`,
    `style-src 'nonce-${nonce}' 'unsafe-inline'`,
    `img-src ${cspSource} data:`,
    "frame-src 'none'",
    "form-action 'none'",
    "base-uri 'none'",
  ].join('; ');
}

/** The page with the policy in its <head> and the nonce on its <script> and <style> elements. */
export function viewHtml(page: string, nonce: string, cspSource: string): string {
  const csp = escapeHtml(viewContentSecurityPolicy(nonce, cspSource));
  const meta = `<meta http-equiv="Content-Security-Policy" content="${csp}">`;
  const withNonce = page.replace(/<(script|style)(?=[\s>])/gi, `<$1 nonce="${nonce}"`);
  return /<head>/i.test(withNonce) ? withNonce.replace(/<head>/i, `<head>\n${meta}`) : `${meta}\n${withNonce}`;
}

/** What the panel shows when there is no page (the reason, escaped). */
export function noViewHtml(fileName: string, reason: string, nonce: string, cspSource: string): string {
  return viewHtml(
    `<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><style>body{font:13px system-ui,sans-serif;padding:1em}</style></head>` +
      `<body><p>No 3D view of ${escapeHtml(fileName)}: ${escapeHtml(reason)}</p></body></html>`,
    nonce,
    cspSource,
  );
}
