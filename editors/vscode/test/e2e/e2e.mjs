// Drives code-server in headless Chromium (playwright-core, Debian's
// /usr/bin/chromium) and checks what a user sees of the coplan extension:
//  1. the Problems panel lists the broken task's diagnostic with its code,
//  2. "Coplan: Show Graph" opens a webview whose frame contains an <svg>,
//     "Coplan: Show 3D View" one whose page runs (window.coplanView.ready),
//  3. after saving the plannable task the status bar shows "coplan: planned …".
//  4. "Coplan: Plan Now" and "Coplan: Check" report their outcome,
//  5. typing a relation into an empty task indents it in the canonical layout
//     (language-configuration.json: on-enter and indentation rules),
//  6. a server path that is wrong (changed while running) restarts the client
//     into an error with an "Open Settings" button.
// Every wait has a timeout; a failure takes a screenshot.
//
//   node e2e.mjs --url URL --workspace DIR --screenshots DIR --profile DIR --machine-settings FILE
import * as fs from 'node:fs';
import * as path from 'node:path';
import { chromium } from 'playwright-core';

const args = Object.fromEntries(
  process.argv
    .slice(2)
    .reduce((acc, a, i, all) => (a.startsWith('--') ? [...acc, [a.slice(2), all[i + 1]]] : acc), []),
);
for (const k of ['url', 'workspace', 'screenshots', 'profile', 'machine-settings']) {
  if (!args[k]) {
    console.error(`e2e.mjs: --${k} is required`);
    process.exit(2);
  }
}

const BROKEN = 'unknown_function.coplan';
const BROKEN_CODE = 'CP2010';
const PLANNABLE = 'stange.coplan';
const PLANNABLE_TASK = 'Stange';
const SCRATCH = 'scratch.coplan';
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

const results = [];
let page;
let shot = 0;

function log(msg) {
  console.log(`[e2e] ${msg}`);
}

async function screenshot(name) {
  if (!page) return;
  const file = path.join(args.screenshots, `${String(++shot).padStart(2, '0')}-${name.replace(/[^\w-]+/g, '_')}.png`);
  try {
    await page.screenshot({ path: file, timeout: 15_000 });
    log(`screenshot: ${file}`);
  } catch (e) {
    log(`screenshot failed: ${e.message}`);
  }
}

async function step(name, fn) {
  const t0 = Date.now();
  try {
    await fn();
    results.push({ name, ok: true });
    log(`ok   ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  } catch (e) {
    results.push({ name, ok: false });
    log(`FAIL ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s): ${e.message.split('\n').slice(0, 6).join('\n     ')}`);
    await screenshot(`fail-${name}`);
    throw e;
  }
}

/** Polls `fn` until it returns a truthy value or `ms` pass. */
async function until(what, ms, fn, every = 250) {
  const deadline = Date.now() + ms;
  let last;
  while (Date.now() < deadline) {
    try {
      const v = await fn();
      if (v) return v;
    } catch (e) {
      last = e;
    }
    await new Promise((r) => setTimeout(r, every));
  }
  throw new Error(`timed out after ${ms / 1000} s waiting for ${what}${last ? ` (last error: ${last.message})` : ''}`);
}

async function waitForServer(url, ms) {
  await until(`code-server at ${url}`, ms, async () => {
    const r = await fetch(new URL('/healthz', url), { signal: AbortSignal.timeout(2000) });
    return r.ok;
  }, 500);
}

/** Runs a command from the command palette (F1) by its label. */
async function runCommand(label) {
  await until('the command palette', 20_000, async () => {
    await page.keyboard.press('Escape');
    await page.keyboard.press('F1');
    await page.locator('.quick-input-widget .quick-input-box input').waitFor({ state: 'visible', timeout: 2000 });
    return true;
  });
  const input = page.locator('.quick-input-widget .quick-input-box input');
  await input.fill(`>${label}`);
  const row = page.locator('.quick-input-widget .quick-input-list .monaco-list-row', { hasText: label }).first();
  await row.waitFor({ state: 'visible', timeout: 20_000 });
  await row.click({ timeout: 10_000 });
}

async function openFromExplorer(name) {
  const row = page.locator('.explorer-folders-view .monaco-list-row', { hasText: name }).first();
  await row.waitFor({ state: 'visible', timeout: 60_000 });
  await row.click({ timeout: 10_000 });
  await page
    .locator('.tabs-container .tab.active', { hasText: name })
    .first()
    .waitFor({ state: 'visible', timeout: 30_000 });
}

/** The frame (of any depth) whose document has an <svg> inside the graph view's <main>. */
async function graphFrame() {
  for (const frame of page.frames()) {
    if (frame === page.mainFrame()) continue;
    try {
      const n = await frame.locator('main.graph svg').count();
      if (n > 0) return frame;
    } catch {
      // a frame that navigated away
    }
  }
  return undefined;
}

/** The frame (of any depth) holding the 3D view's page (its data element). */
async function viewFrame() {
  for (const frame of page.frames()) {
    if (frame === page.mainFrame()) continue;
    try {
      if ((await frame.locator('#coplan-view-data').count()) > 0) return frame;
    } catch {
      // a frame that navigated away
    }
  }
  return undefined;
}

async function main() {
  fs.mkdirSync(args.screenshots, { recursive: true });
  fs.rmSync(args.profile, { recursive: true, force: true });
  await waitForServer(args.url, 120_000);
  log('code-server is up');

  const context = await chromium.launchPersistentContext(args.profile, {
    executablePath: CHROMIUM,
    headless: true,
    args: [
      '--no-sandbox',
      '--disable-gpu',
      // WebGL on the CPU for the 3D view.
      '--use-angle=swiftshader',
      '--enable-unsafe-swiftshader',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
    viewport: { width: 1600, height: 1000 },
    timeout: 60_000,
  });
  try {
    page = context.pages()[0] ?? (await context.newPage());
    page.setDefaultTimeout(30_000);
    page.on('pageerror', (e) => log(`page error: ${e.message.split('\n')[0]}`));

    await step('workbench loads the workspace', async () => {
      await page.goto(args.url, { waitUntil: 'domcontentloaded', timeout: 60_000 });
      await page.locator('.monaco-workbench').waitFor({ state: 'visible', timeout: 90_000 });
      await page
        .locator('.explorer-folders-view .monaco-list-row', { hasText: PLANNABLE })
        .first()
        .waitFor({ state: 'visible', timeout: 90_000 });
    });

    await step(`Problems panel lists ${BROKEN_CODE} of ${BROKEN}`, async () => {
      await openFromExplorer(BROKEN);
      // The language mode shows the extension's language id took the file.
      await page.locator('.statusbar-item', { hasText: 'Coplan' }).first().waitFor({ state: 'visible', timeout: 60_000 });
      await runCommand('Problems: Focus on Problems View');
      const row = page.locator('.markers-panel .monaco-list-row', { hasText: BROKEN_CODE }).first();
      await row.waitFor({ state: 'visible', timeout: 90_000 });
      const text = (await row.textContent()) ?? '';
      if (!/unknown function/.test(text)) throw new Error(`the problem row says: ${text}`);
      log(`problem: ${text.trim()}`);
    });

    await step('"Coplan: Show Graph" opens a webview with the SVG', async () => {
      await openFromExplorer(PLANNABLE);
      await runCommand('Coplan: Show Graph');
      await page
        .locator('.tabs-container .tab', { hasText: `Coplan graph: ${PLANNABLE_TASK}` })
        .first()
        .waitFor({ state: 'visible', timeout: 60_000 });
      const frame = await until('a webview frame with an <svg>', 60_000, graphFrame, 500);
      const svgText = (await frame.locator('main.graph svg').first().textContent()) ?? '';
      if (!svgText.includes(PLANNABLE_TASK)) throw new Error(`the SVG does not name the task: ${svgText.slice(0, 200)}`);
      const title = await frame.title();
      if (title !== `Coplan graph: ${PLANNABLE_TASK}`) throw new Error(`webview document title: ${title}`);
      log(`webview frame ${frame.url().slice(0, 80)}… has the SVG (title "${title}")`);
    });

    await step('"Coplan: Show 3D View" opens a webview whose page runs (START of the task)', async () => {
      await page.locator('.tabs-container .tab', { hasText: PLANNABLE }).first().click({ timeout: 10_000 });
      await runCommand('Coplan: Show 3D View');
      await page
        .locator('.tabs-container .tab', { hasText: `Coplan 3D: ${PLANNABLE}` })
        .first()
        .waitFor({ state: 'visible', timeout: 60_000 });
      const frame = await until('a webview frame with the 3D page', 60_000, viewFrame, 500);
      // The page's script sets coplanView once it has drawn: the CSP let it run.
      const view = await until('the page to be ready', 60_000, () =>
        frame.evaluate(() => window.coplanView && window.coplanView.ready && {
          kind: window.coplanView.kind,
          task: window.coplanView.task,
          robots: window.coplanView.robots.length,
        }), 500);
      if (view.kind !== 'task' || view.task !== PLANNABLE_TASK || view.robots !== 2) {
        throw new Error(`the 3D page shows ${JSON.stringify(view)}`);
      }
      log(`3D view: ${JSON.stringify(view)}`);
      // Closed again (its tab's close button: the keyboard would go to the
      // webview), so that the steps after it see the workbench as before.
      const tab = page.locator('.tabs-container .tab', { hasText: `Coplan 3D: ${PLANNABLE}` }).first();
      await tab.hover({ timeout: 10_000 });
      await tab.locator('.tab-actions .action-label').first().click({ timeout: 10_000, force: true });
      await page
        .locator('.tabs-container .tab', { hasText: `Coplan 3D: ${PLANNABLE}` })
        .first()
        .waitFor({ state: 'detached', timeout: 20_000 });
    });

    await step('saving the plannable task shows "coplan: planned" in the status bar', async () => {
      // Back to the task's editor (the graph opened beside it), change it, save.
      await page.locator('.tabs-container .tab', { hasText: PLANNABLE }).first().click({ timeout: 10_000 });
      const editor = page.locator('.editor-instance .monaco-editor .view-lines').first();
      await editor.click({ timeout: 10_000 });
      await page.keyboard.press('Control+End');
      await page.keyboard.type('# saved by the end-to-end test\n');
      await page
        .locator('.tabs-container .tab.dirty', { hasText: PLANNABLE })
        .first()
        .waitFor({ state: 'visible', timeout: 10_000 });
      await page.keyboard.press('Control+S');
      await page
        .locator('.tabs-container .tab.dirty', { hasText: PLANNABLE })
        .first()
        .waitFor({ state: 'detached', timeout: 20_000 });
      const status = page.locator('.statusbar-item', { hasText: /coplan: planned in \d/ }).first();
      await status.waitFor({ state: 'visible', timeout: 180_000 });
      const label = (await status.getAttribute('aria-label')) ?? (await status.textContent()) ?? '';
      log(`status bar: ${label.trim()}`);
      const saved = fs.readFileSync(path.join(args.workspace, PLANNABLE), 'utf8');
      if (!saved.includes('# saved by the end-to-end test')) throw new Error('the file on disk was not saved');
      await screenshot('planned');
    });

    await step('"Coplan: Plan Now" shows the outcome', async () => {
      await runCommand('Coplan: Plan Now');
      const toast = page.locator('.notifications-toasts .notification-toast', { hasText: /Coplan: stange\.coplan.*planned in \d/ }).first();
      await toast.waitFor({ state: 'visible', timeout: 120_000 });
      log(`notification: ${((await toast.textContent()) ?? '').trim().slice(0, 120)}`);
    });

    await step('"Coplan: Check" runs coplanc check', async () => {
      await runCommand('Coplan: Check');
      const toast = page.locator('.notifications-toasts .notification-toast', { hasText: `Coplan: check ${PLANNABLE}: ok` }).first();
      await toast.waitFor({ state: 'visible', timeout: 60_000 });
    });

    await step('Enter indents a relation in the canonical layout', async () => {
      await openFromExplorer(SCRATCH);
      const editor = page.locator('.editor-instance .monaco-editor .view-lines').first();
      await editor.click({ timeout: 10_000 });
      // Typed as a user would, with a short pause before Enter (VS Code tokenizes
      // asynchronously, and the indentation rules read the line's tokens); only
      // TERMINATION is indented by hand (Tab).
      const keys = [
        'RELATIONS:', 'Enter',
        'Bahn :', 'Enter',
        'LINEAR_INTERPOLATED :', 'Enter',
        '(1, 2, 3, 4, 5, 6)', 'Enter',
        'END_INTERPOLATED', 'Enter',
        'Halten : FIXED : (0, 0, 0, 0, 0, 0)', 'Enter',
        'Tab', 'TERMINATION:', 'Enter',
        'Fertig : FORCE(TZ) > 3 N', 'Enter',
        'Blockiert : FORCE(TX) > 5 N',
      ];
      for (const k of keys) {
        if (k === 'Enter' || k === 'Tab') {
          await page.waitForTimeout(300);
          await page.keyboard.press(k);
        } else {
          await page.keyboard.type(k, { delay: 20 });
        }
      }
      await page.keyboard.press('Control+S');
      const expected = [
        'RELATIONS:',
        '  Bahn :',
        '    LINEAR_INTERPOLATED :',
        '      (1, 2, 3, 4, 5, 6)',
        '    END_INTERPOLATED',
        '  Halten : FIXED : (0, 0, 0, 0, 0, 0)',
        '    TERMINATION:',
        '      Fertig : FORCE(TZ) > 3 N',
        '      Blockiert : FORCE(TX) > 5 N',
      ].join('\n');
      const file = path.join(args.workspace, SCRATCH);
      await page
        .locator('.tabs-container .tab.dirty', { hasText: SCRATCH })
        .first()
        .waitFor({ state: 'detached', timeout: 20_000 });
      const text = fs.readFileSync(file, 'utf8');
      if (text.replace(/\s+$/, '') !== expected) {
        throw new Error(`the typed task is laid out as\n${text}\ninstead of\n${expected}`);
      }
    });

    await step('a wrong coplan.server.path gives an error with "Open Settings"', async () => {
      const file = args['machine-settings'];
      const settings = JSON.parse(fs.readFileSync(file, 'utf8'));
      settings['coplan.server.path'] = '/nonexistent/coplan-lsp';
      fs.writeFileSync(file, JSON.stringify(settings, null, 2));
      const toast = page
        .locator('.notifications-toasts .notification-toast', { hasText: 'coplan.server.path is "/nonexistent/coplan-lsp", which is not an executable file' })
        .first();
      await toast.waitFor({ state: 'visible', timeout: 60_000 });
      await toast.locator('.monaco-button', { hasText: 'Open Settings' }).first().waitFor({ state: 'visible', timeout: 10_000 });
      await page.locator('.statusbar-item', { hasText: 'coplan: no language server' }).first().waitFor({ state: 'visible', timeout: 20_000 });
    });
  } finally {
    await context.close().catch(() => undefined);
  }
}

let failed = false;
try {
  await main();
} catch (e) {
  failed = true;
  if (!results.some((r) => !r.ok)) log(`FAIL: ${e.message}`);
}
const passed = results.filter((r) => r.ok).length;
const failures = results.filter((r) => !r.ok).length + (failed && !results.some((r) => !r.ok) ? 1 : 0);
console.log(`e2e: ${passed} passed, ${failures} failed`);
process.exit(failed ? 1 : 0);
