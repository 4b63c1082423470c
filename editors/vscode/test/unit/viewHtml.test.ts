import assert from 'node:assert/strict';
import { describe, it } from 'node:test';
import { noViewHtml, viewContentSecurityPolicy, viewHtml, viewPanelTitle } from '../../src/viewHtml';

const PAGE = `<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>Transport — coplan view</title>
<style>body{margin:0}</style>
</head>
<body>
<script type="application/json" id="coplan-view-data">{"task":"Transport"}</script>
<script>window.coplanView = { ready: true };</script>
</body>
</html>
`;

describe('3D view HTML', () => {
  const html = viewHtml(PAGE, 'n0nce', 'https://webview.example');

  it('puts the policy first in the head', () => {
    assert.match(html, /<head>\n<meta http-equiv="Content-Security-Policy" content="default-src &#39;none&#39;; script-src &#39;nonce-n0nce&#39;/);
  });

  it('gives every script and style the nonce and keeps the page', () => {
    assert.equal((html.match(/<script nonce="n0nce"/g) ?? []).length, 2);
    assert.equal((html.match(/<style nonce="n0nce">/g) ?? []).length, 1);
    assert.ok(!/<script(?! nonce)/.test(html));
    assert.ok(html.includes('{"task":"Transport"}'));
    assert.ok(html.includes('window.coplanView = { ready: true };'));
  });

  it('allows nothing from the network', () => {
    const csp = viewContentSecurityPolicy('n', 'c');
    assert.match(csp, /^default-src 'none'; /);
    assert.ok(!/unsafe-eval|https?:|\*/.test(csp));
    assert.match(csp, /frame-src 'none'/);
  });

  it('names the file in the title and explains a missing page', () => {
    assert.equal(viewPanelTitle('transport.coplan'), 'Coplan 3D: transport.coplan');
    assert.equal(viewPanelTitle(''), 'Coplan 3D: (no task)');
    const none = noViewHtml('a<b>.coplan', 'the task has errors', 'n', 'c');
    assert.ok(none.includes('a&lt;b&gt;.coplan'));
    assert.ok(none.includes('the task has errors'));
    assert.match(none, /<style nonce="n">/);
  });
});
