import assert from 'node:assert/strict';
import { describe, it } from 'node:test';
import { contentSecurityPolicy, escapeHtml, graphHtml, inlineSvg, makeNonce, panelTitle } from '../../src/graphHtml';

const SVG = `<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">
<!-- generated -->
<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100"><g><text x="1" y="2">Block &amp; Welt</text></g></svg>`;

function metaCsp(html: string): string {
  const m = /<meta http-equiv="Content-Security-Policy" content="([^"]*)">/.exec(html);
  assert.ok(m, 'the page has a CSP meta element');
  return m[1].replace(/&#39;/g, "'");
}

describe('graph view HTML', () => {
  const page = graphHtml({
    graph: { task: 'Transport', svg: SVG, cycles: ['Welt → Block → Puma_1 → Welt'], version: 3 },
    fileName: 'transport.coplan',
    nonce: 'abc123',
    cspSource: 'https://webview.example',
  });

  it('has the SVG inline, without the XML declaration and DOCTYPE', () => {
    assert.match(page, /<main class="graph"[^>]*><svg xmlns="http:\/\/www.w3.org\/2000\/svg"/);
    assert.ok(!page.includes('<?xml'));
    assert.ok(!page.includes('DTD SVG'));
    assert.ok(page.includes('Block &amp; Welt'));
  });

  it('has a strict CSP: no scripts, styles only with the nonce', () => {
    const csp = metaCsp(page);
    assert.match(csp, /^default-src 'none'; /);
    assert.match(csp, /style-src 'nonce-abc123'/);
    assert.match(csp, /script-src 'none'/);
    assert.match(csp, /img-src https:\/\/webview.example data:/);
    assert.ok(!/unsafe-inline|unsafe-eval/.test(csp));
    assert.match(page, /<style nonce="abc123">/);
    assert.ok(!/<script/i.test(page));
    assert.equal(contentSecurityPolicy('n', 'c'), "default-src 'none'; style-src 'nonce-n'; img-src c data:; script-src 'none'; frame-src 'none'; form-action 'none'; base-uri 'none'");
  });

  it('has the title, the version and the closed chains', () => {
    assert.match(page, /<title>Coplan graph: Transport<\/title>/);
    assert.match(page, /transport\.coplan · version 3/);
    assert.match(page, /Closed chains \(1\)/);
    assert.match(page, /<li>Welt → Block → Puma_1 → Welt<\/li>/);
    assert.equal(panelTitle('Transport'), 'Coplan graph: Transport');
    assert.equal(panelTitle(undefined), 'Coplan graph: (no task)');
  });

  it('escapes names and notices', () => {
    const p = graphHtml({
      graph: { task: '<b>x</b>', svg: '<svg></svg>', cycles: ['a<b'] },
      fileName: 'f"o.coplan',
      notice: 'syntax <error>',
      nonce: 'n',
      cspSource: 'c',
    });
    assert.ok(p.includes('&lt;b&gt;x&lt;/b&gt;'));
    assert.ok(p.includes('<li>a&lt;b</li>'));
    assert.ok(p.includes('syntax &lt;error&gt;'));
    assert.ok(p.includes('f&quot;o.coplan'));
    assert.equal(escapeHtml(`<>&"'`), '&lt;&gt;&amp;&quot;&#39;');
  });

  it('removes scripts and event handlers from the SVG', () => {
    const s = inlineSvg('<svg onload="alert(1)"><script>alert(2)</script><a href="javascript:alert(3)"><rect onclick=\'x()\'/></a></svg>');
    assert.ok(!/script|onload|onclick|javascript:/i.test(s), s);
    assert.ok(s.startsWith('<svg'));
  });

  it('says when there is no graph', () => {
    const p = graphHtml({ fileName: 'a.coplan', nonce: 'n', cspSource: 'c', notice: 'The newest version has no graph.' });
    assert.match(p, /No graph yet/);
    assert.match(p, /<title>Coplan graph: \(no task\)<\/title>/);
    assert.ok(!p.includes('<svg'));
  });

  it('makes 32-character nonces from the random source', () => {
    let i = 0;
    const n = makeNonce(() => (i++ % 10) / 10);
    assert.equal(n.length, 32);
    assert.match(n, /^[A-Za-z0-9]+$/);
    assert.notEqual(makeNonce(), makeNonce());
  });
});
