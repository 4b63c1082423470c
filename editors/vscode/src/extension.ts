// The VS Code side of the coplan extension: starts coplan-lsp, renders the
// planning status, the graph view and the commands. The decisions that can
// be tested without VS Code live in discovery.ts, settings.ts, status.ts and
// graphHtml.ts.

import * as cp from 'node:child_process';
import * as crypto from 'node:crypto';
import * as fs from 'node:fs';
import * as os from 'node:os';
import * as path from 'node:path';
import * as vscode from 'vscode';
import {
  DidChangeConfigurationNotification,
  LanguageClient,
  type LanguageClientOptions,
  type ServerOptions,
  State,
} from 'vscode-languageclient/node';
import { findCli, findServer, notFoundMessage, type DiscoveryEnv } from './discovery';
import { graphHtml, makeNonce, panelTitle, type GraphResult } from './graphHtml';
import { didChangeConfigurationParams, initializationOptions, serverSettings, type Getter } from './settings';
import { fileName, PlanTracker, statusView, type PlanStatus, type StatusView, type Update } from './status';
import { noViewHtml, viewHtml, viewPanelTitle, type ViewResult } from './viewHtml';

const LANGUAGE = 'coplan';
/** Commands the server executes; the client registers those the server lists. */
const SERVER_COMMANDS = ['coplan.showGraph', 'coplan.showPlan', 'coplan.planNow'] as const;
/** A progress notification opens only for a run that takes longer than this. */
const PROGRESS_DELAY_MS = 300;

interface PlanResult {
  uri: string;
  version?: number | null;
  state: PlanStatus['state'];
  ok: boolean | null;
  summary: string;
}

let extension: CoplanExtension | undefined;

export async function activate(context: vscode.ExtensionContext): Promise<void> {
  extension = new CoplanExtension(context);
  await extension.start();
}

export async function deactivate(): Promise<void> {
  await extension?.stopClient();
  extension = undefined;
}

function config(): Getter {
  const c = vscode.workspace.getConfiguration('coplan');
  return (key) => c.get(key);
}

function discoveryEnv(): DiscoveryEnv {
  return {
    pathVar: process.env.PATH,
    home: os.homedir(),
    platform: process.platform,
    baseDir: vscode.workspace.workspaceFolders?.[0]?.uri.fsPath,
    isExecutable: (p) => {
      try {
        if (!fs.statSync(p).isFile()) return false;
        if (process.platform !== 'win32') fs.accessSync(p, fs.constants.X_OK);
        return true;
      } catch {
        return false;
      }
    },
  };
}

function nonce(): string {
  return makeNonce(() => crypto.randomInt(0, 1 << 30) / (1 << 30));
}

async function showNotFound(message: string, settingKey: string): Promise<void> {
  const open = 'Open Settings';
  const choice = await vscode.window.showErrorMessage(message, open);
  if (choice === open) {
    await vscode.commands.executeCommand('workbench.action.openSettings', settingKey);
  }
}

class CoplanExtension {
  private client: LanguageClient | undefined;
  private serverError: string | undefined;
  /** Disposed when the client stops (fallback registrations of server commands). */
  private serverScoped: vscode.Disposable[] = [];
  private readonly tracker = new PlanTracker();
  private readonly status: vscode.StatusBarItem;
  private readonly cliOutput: vscode.OutputChannel;
  private readonly progress = new Map<string, { resolve: () => void; timer?: NodeJS.Timeout }>();
  private lastPlanUri: string | undefined;
  private readonly graph: GraphPanel;
  private readonly view: ViewPanel;

  constructor(context: vscode.ExtensionContext) {
    this.status = vscode.window.createStatusBarItem('coplan.planStatus', vscode.StatusBarAlignment.Left, 10);
    this.status.name = 'Coplan planning';
    this.cliOutput = vscode.window.createOutputChannel('Coplan');
    this.graph = new GraphPanel(() => this.client, () => serverSettings(config()).debounceMs);
    this.view = new ViewPanel(() => this.client);
    context.subscriptions.push(
      this.status,
      this.cliOutput,
      this.graph,
      this.view,
      vscode.commands.registerCommand('coplan.showView', (uri?: vscode.Uri) => {
        const target = this.targetUri(uri ? [uri] : []);
        if (!target) return vscode.window.showWarningMessage('Coplan: open a .coplan task first.');
        return this.view.show(vscode.Uri.parse(target, true));
      }),
      vscode.commands.registerCommand('coplan.check', (uri?: vscode.Uri) => this.runCli('check', uri)),
      vscode.commands.registerCommand('coplan.build', (uri?: vscode.Uri) => this.runCli('build', uri)),
      vscode.commands.registerCommand('coplan.restartServer', () => this.restart()),
      vscode.workspace.onDidChangeConfiguration((e) => this.onConfigurationChanged(e)),
      vscode.window.onDidChangeActiveTextEditor(() => this.updateStatusVisibility()),
      { dispose: () => this.endAllProgress() },
    );
    this.render(this.tracker.current());
  }

  async start(): Promise<void> {
    await this.startClient();
  }

  // ---------------------------------------------------------------- client

  private async startClient(): Promise<void> {
    const found = findServer(config()('server.path') as string | undefined, discoveryEnv());
    if (!found.ok) {
      this.serverError = notFoundMessage('server', found.notFound);
      this.registerMissingServerCommands();
      this.render({ text: '$(error) coplan: no language server', tooltip: this.serverError, outcome: 'failed' });
      this.status.command = { command: 'workbench.action.openSettings', title: 'Open Settings', arguments: ['coplan.server.path'] };
      void showNotFound(this.serverError, 'coplan.server.path');
      return;
    }
    this.serverError = undefined;
    const { command, args } = found.found;
    const serverOptions: ServerOptions = {
      run: { command, args },
      debug: { command, args, options: { env: { ...process.env, RUST_BACKTRACE: '1' } } },
    };
    const clientOptions: LanguageClientOptions = {
      documentSelector: [
        { language: LANGUAGE, scheme: 'file' },
        { language: LANGUAGE, scheme: 'untitled' },
      ],
      initializationOptions: initializationOptions(config()),
      middleware: {
        executeCommand: (cmd, cmdArgs, next) => this.executeServerCommand(cmd, cmdArgs, next),
        handleDiagnostics: (uri, diagnostics, next) => {
          next(uri, diagnostics);
          this.apply(
            this.tracker.onDiagnostics(
              uri.toString(),
              diagnostics.map((d) => ({ code: typeof d.code === 'object' ? d.code.value : d.code, message: d.message })),
            ),
          );
        },
        handleWorkDoneProgress: (token, params, next) => {
          next(token, params);
          if (params.kind === 'begin') this.apply(this.tracker.onProgressBegin(token, params.title));
          else if (params.kind === 'end') this.apply(this.tracker.onProgressEnd(token, params.message));
        },
      },
    };
    const client = new LanguageClient('coplan', 'Coplan Language Server', serverOptions, clientOptions);
    this.client = client;
    this.serverScoped.push(
      client.onNotification('coplan/planStatus', (params: PlanStatus) => {
        if (params && typeof params.uri === 'string') {
          this.lastPlanUri = params.uri;
          this.apply(this.tracker.onPlanStatus(params));
        }
      }),
      client.onDidChangeState((e) => {
        if (this.client !== client) return;
        if (e.newState === State.Stopped) {
          this.render({ text: '$(error) coplan: server stopped', tooltip: 'The coplan language server stopped. Run "Coplan: Restart Language Server".', outcome: 'failed' });
        } else if (e.newState === State.Running && e.oldState !== State.Running) {
          // Restarted by the client after a crash.
          this.render(this.tracker.current());
        }
      }),
    );
    try {
      await client.start();
    } catch (err) {
      this.serverError = `Coplan: the language server ${command} ${args.join(' ')} did not start: ${String(err)}`;
      this.registerMissingServerCommands();
      void showNotFound(this.serverError, 'coplan.server.path');
      return;
    }
    // Commands the server does not list (an older server) are served here.
    const listed = new Set(client.initializeResult?.capabilities.executeCommandProvider?.commands ?? []);
    for (const cmd of SERVER_COMMANDS) {
      if (!listed.has(cmd)) {
        this.serverScoped.push(
          vscode.commands.registerCommand(cmd, (...a: unknown[]) =>
            this.executeServerCommand(cmd, a, () => Promise.resolve(null)),
          ),
        );
      }
    }
    this.render(this.tracker.current());
  }

  async stopClient(): Promise<void> {
    const client = this.client;
    this.client = undefined;
    this.serverScoped.forEach((d) => d.dispose());
    this.serverScoped = [];
    this.endAllProgress();
    if (client && client.needsStop()) {
      try {
        await client.stop(5000);
      } catch {
        // The server is gone already.
      }
    }
  }

  private async restart(): Promise<void> {
    await this.stopClient();
    await this.startClient();
  }

  /** Without a server the server commands say why instead of "command not found". */
  private registerMissingServerCommands(): void {
    for (const cmd of SERVER_COMMANDS) {
      this.serverScoped.push(
        vscode.commands.registerCommand(cmd, () => showNotFound(this.serverError ?? 'Coplan: no language server', 'coplan.server.path')),
      );
    }
  }

  private onConfigurationChanged(e: vscode.ConfigurationChangeEvent): void {
    if (!e.affectsConfiguration('coplan')) return;
    if (e.affectsConfiguration('coplan.server.path')) {
      void this.restart();
      return;
    }
    const client = this.client;
    if (client && client.isRunning()) {
      void client.sendNotification(DidChangeConfigurationNotification.type, didChangeConfigurationParams(config()));
    }
  }

  // -------------------------------------------------------- server commands

  /** The URI argument of a command as the server wants it (a string), else the active coplan document's. */
  private targetUri(args: unknown[]): string | undefined {
    const a = args[0];
    if (typeof a === 'string' && a !== '') return a;
    if (a instanceof vscode.Uri) return a.toString();
    const doc = vscode.window.activeTextEditor?.document;
    if (doc && doc.languageId === LANGUAGE) return doc.uri.toString();
    return undefined;
  }

  private async executeServerCommand(
    command: string,
    args: unknown[],
    next: (command: string, args: unknown[]) => vscode.ProviderResult<unknown>,
  ): Promise<unknown> {
    if (!(SERVER_COMMANDS as readonly string[]).includes(command)) return next(command, args);
    const uri = this.targetUri(args);
    if (!uri) {
      void vscode.window.showWarningMessage('Coplan: open a .coplan task first.');
      return undefined;
    }
    switch (command) {
      case 'coplan.showGraph':
        await this.graph.show(vscode.Uri.parse(uri, true));
        return undefined;
      case 'coplan.showPlan': {
        // Shown from what coplan/planStatus (or the fallbacks) reported: the
        // server is not asked, so it has no reason to show a message itself.
        const last = this.tracker.lastOutcome(uri);
        if (last) {
          void this.showPlanMessage(last);
        } else {
          const plan = 'Plan Now';
          void vscode.window
            .showInformationMessage(`Coplan: ${fileName(uri)} has not been planned yet.`, plan)
            .then((c) => (c === plan ? vscode.commands.executeCommand('coplan.planNow', uri) : undefined));
        }
        return last ?? null;
      }
      case 'coplan.planNow': {
        const doc = vscode.workspace.textDocuments.find((d) => d.uri.toString() === uri);
        const result = (await next(command, [uri])) as PlanResult | null | undefined;
        if (result === null || result === undefined) {
          // A server without coplan.planNow plans on save.
          if (doc && !this.client?.initializeResult?.capabilities.executeCommandProvider?.commands?.includes(command)) {
            await doc.save();
            if (!doc.isDirty) void vscode.window.showInformationMessage('Coplan: saved; the server plans on save.');
          }
          return result;
        }
        this.lastPlanUri = result.uri ?? uri;
        if (!this.tracker.hasPlanStatus) this.apply({ view: statusView({ ...result, uri: result.uri ?? uri }) });
        void this.showPlanMessage(result);
        return result;
      }
    }
    return undefined;
  }

  private async showPlanMessage(result: PlanResult): Promise<void> {
    const view = statusView({ ...result, state: result.state ?? 'done' });
    const again = 'Plan Again';
    const graph = 'Show Graph';
    const text = `Coplan: ${view.tooltip}`;
    const show =
      view.outcome === 'planned'
        ? vscode.window.showInformationMessage
        : view.outcome === 'failed'
          ? vscode.window.showErrorMessage
          : vscode.window.showWarningMessage;
    const choice = await show(text, again, graph);
    if (choice === again) await vscode.commands.executeCommand('coplan.planNow', result.uri);
    if (choice === graph) await vscode.commands.executeCommand('coplan.showGraph', result.uri);
  }

  // ------------------------------------------------------- status, progress

  private apply(update: Update | undefined): void {
    if (!update) return;
    if (update.endProgress !== undefined) this.endProgress(update.endProgress);
    if (update.startProgress) this.startProgress(update.startProgress.key, update.startProgress.title);
    this.render(update.view);
  }

  private render(view: StatusView): void {
    this.status.text = view.text;
    this.status.tooltip = view.tooltip;
    this.status.backgroundColor =
      view.outcome === 'failed'
        ? new vscode.ThemeColor('statusBarItem.errorBackground')
        : view.outcome === 'not-planned'
          ? new vscode.ThemeColor('statusBarItem.warningBackground')
          : undefined;
    this.status.command =
      view.outcome === 'idle' || !this.lastPlanUri
        ? { command: 'coplan.planNow', title: 'Plan Now' }
        : { command: 'coplan.showPlan', title: 'Show Last Plan', arguments: [this.lastPlanUri] };
    this.updateStatusVisibility();
  }

  private updateStatusVisibility(): void {
    const active = vscode.window.activeTextEditor?.document.languageId === LANGUAGE;
    if (active || this.tracker.current().outcome === 'planning' || this.serverError) this.status.show();
    else this.status.hide();
  }

  private startProgress(key: string, title: string): void {
    if (this.progress.has(key)) return;
    const entry: { resolve: () => void; timer?: NodeJS.Timeout } = { resolve: () => undefined };
    let finished = false;
    entry.resolve = () => {
      finished = true;
    };
    this.progress.set(key, entry);
    const budget = serverSettings(config()).planTimeBudgetMs;
    // Opens after a short delay: a quick run never shows a notification.
    entry.timer = setTimeout(() => {
      if (finished) return;
      void vscode.window.withProgress(
        { location: vscode.ProgressLocation.Notification, title: `Coplan: ${title}…`, cancellable: false },
        () =>
          new Promise<void>((resolve) => {
            entry.resolve = resolve;
            // Never outlives the planner's budget by much, even if the end is lost.
            setTimeout(() => {
              if (this.progress.get(key) === entry) this.progress.delete(key);
              resolve();
            }, budget + 30_000);
          }),
      );
    }, PROGRESS_DELAY_MS);
  }

  private endProgress(key: string): void {
    const entry = this.progress.get(key);
    if (!entry) return;
    this.progress.delete(key);
    if (entry.timer) clearTimeout(entry.timer);
    entry.resolve();
  }

  private endAllProgress(): void {
    for (const key of [...this.progress.keys()]) this.endProgress(key);
  }

  // ------------------------------------------------------------ CLI commands

  private async runCli(verb: 'check' | 'build', arg?: vscode.Uri): Promise<void> {
    const doc =
      arg instanceof vscode.Uri
        ? await vscode.workspace.openTextDocument(arg)
        : vscode.window.activeTextEditor?.document;
    if (!doc || doc.languageId !== LANGUAGE) {
      void vscode.window.showWarningMessage('Coplan: open a .coplan task first.');
      return;
    }
    if (doc.uri.scheme !== 'file') {
      void vscode.window.showWarningMessage(`Coplan: ${verb} needs a task saved as a file.`);
      return;
    }
    if (doc.isDirty && !(await doc.save())) return;
    const get = config();
    const found = findCli(get('cli.path') as string | undefined, get('server.path') as string | undefined, discoveryEnv());
    if (!found.ok) {
      await showNotFound(notFoundMessage('cli', found.notFound), 'coplan.cli.path');
      return;
    }
    const file = doc.uri.fsPath;
    const folder = vscode.workspace.getWorkspaceFolder(doc.uri)?.uri.fsPath ?? path.dirname(file);
    const args = [verb, file];
    if (verb === 'build') {
      const out = (get('build.outputDirectory') as string | undefined) || 'build';
      args.push('-o', path.resolve(folder, out));
    }
    const out = this.cliOutput;
    out.show(true);
    out.appendLine(`$ ${[found.found.command, ...args].map(quote).join(' ')}`);
    const code = await new Promise<number | null>((resolve) => {
      const child = cp.spawn(found.found.command, args, { cwd: folder, env: { ...process.env, NO_COLOR: '1' } });
      child.stdout.on('data', (b: Buffer) => out.append(b.toString()));
      child.stderr.on('data', (b: Buffer) => out.append(b.toString()));
      child.on('error', (e) => {
        out.appendLine(String(e));
        resolve(null);
      });
      child.on('close', (c) => resolve(c));
    });
    out.appendLine(code === 0 ? `coplanc ${verb}: ok` : `coplanc ${verb}: exit ${code ?? 'error'}`);
    out.appendLine('');
    const name = path.basename(file);
    if (code === 0) void vscode.window.showInformationMessage(`Coplan: ${verb} ${name}: ok`);
    else void vscode.window.showErrorMessage(`Coplan: ${verb} ${name} failed (see the output "Coplan").`);
  }
}

function quote(s: string): string {
  return /^[\w@%+=:,./-]+$/.test(s) ? s : `'${s.replace(/'/g, `'\\''`)}'`;
}

// ------------------------------------------------------------------ graph

/**
 * One webview with the graph of the active task. It follows the active
 * coplan editor and asks the server again when that document changes or is
 * saved. The server checks a change after its debounce time, so an answer
 * for an older version is followed by another request.
 */
class GraphPanel implements vscode.Disposable {
  private panel: vscode.WebviewPanel | undefined;
  private uri: vscode.Uri | undefined;
  private readonly lastGood = new Map<string, GraphResult>();
  private readonly disposables: vscode.Disposable[] = [];
  private timer: NodeJS.Timeout | undefined;
  private sequence = 0;

  constructor(
    private readonly client: () => LanguageClient | undefined,
    private readonly debounceMs: () => number,
  ) {
    this.disposables.push(
      vscode.window.onDidChangeActiveTextEditor((e) => {
        if (this.panel && e && e.document.languageId === LANGUAGE && e.document.uri.toString() !== this.uri?.toString()) {
          this.uri = e.document.uri;
          void this.refresh(0);
        }
      }),
      vscode.workspace.onDidChangeTextDocument((e) => {
        if (this.panel && e.document.uri.toString() === this.uri?.toString() && e.contentChanges.length > 0) {
          this.schedule(this.debounceMs() + 150);
        }
      }),
      vscode.workspace.onDidSaveTextDocument((d) => {
        if (this.panel && d.uri.toString() === this.uri?.toString()) this.schedule(0);
      }),
    );
  }

  async show(uri: vscode.Uri): Promise<void> {
    this.uri = uri;
    if (!this.panel) {
      this.panel = vscode.window.createWebviewPanel(
        'coplan.graph',
        panelTitle(undefined),
        { viewColumn: vscode.ViewColumn.Beside, preserveFocus: true },
        { enableScripts: false, enableCommandUris: false, localResourceRoots: [], retainContextWhenHidden: false },
      );
      this.panel.onDidDispose(() => {
        this.panel = undefined;
        if (this.timer) clearTimeout(this.timer);
      });
    } else {
      this.panel.reveal(undefined, true);
    }
    await this.refresh(0);
  }

  private schedule(ms: number): void {
    if (this.timer) clearTimeout(this.timer);
    this.timer = setTimeout(() => void this.refresh(0), ms);
  }

  private async refresh(attempt: number): Promise<void> {
    const panel = this.panel;
    const uri = this.uri;
    const client = this.client();
    if (!panel || !uri) return;
    const key = uri.toString();
    const seq = ++this.sequence;
    const doc = vscode.workspace.textDocuments.find((d) => d.uri.toString() === key);
    let notice: string | undefined;
    let result: GraphResult | undefined;
    if (!client || !client.isRunning()) {
      notice = 'The coplan language server is not running.';
    } else {
      try {
        result = await client.sendRequest<GraphResult>('coplan/graph', { textDocument: { uri: key } });
      } catch (err) {
        notice = `The newest version has no graph (${errorMessage(err)}).`;
      }
    }
    if (seq !== this.sequence || this.panel !== panel) return;
    if (result) {
      this.lastGood.set(key, result);
      const behind = doc && typeof result.version === 'number' && result.version < doc.version;
      if (behind && attempt < 5) this.timer = setTimeout(() => void this.refresh(attempt + 1), 200);
    }
    const graph = result ?? this.lastGood.get(key);
    if (!result && graph) notice = `${notice ?? ''} Showing the last graph (version ${graph.version ?? '?'}).`.trim();
    panel.title = panelTitle(graph?.task);
    panel.webview.html = graphHtml({
      graph,
      fileName: path.posix.basename(uri.path),
      notice,
      nonce: nonce(),
      cspSource: panel.webview.cspSource,
    });
  }

  dispose(): void {
    if (this.timer) clearTimeout(this.timer);
    this.panel?.dispose();
    this.disposables.forEach((d) => d.dispose());
  }
}

// --------------------------------------------------------------- 3D view

/**
 * One webview with the 3D page of `coplan/view` (the cell at START with
 * START and GOAL: an open document has no build). It asks again when the
 * document is saved; the page runs its own script under the CSP of viewHtml.
 */
class ViewPanel implements vscode.Disposable {
  private panel: vscode.WebviewPanel | undefined;
  private uri: vscode.Uri | undefined;
  private readonly disposables: vscode.Disposable[] = [];
  private sequence = 0;

  constructor(private readonly client: () => LanguageClient | undefined) {
    this.disposables.push(
      vscode.workspace.onDidSaveTextDocument((d) => {
        if (this.panel && d.uri.toString() === this.uri?.toString()) void this.refresh();
      }),
    );
  }

  async show(uri: vscode.Uri): Promise<void> {
    this.uri = uri;
    if (!this.panel) {
      this.panel = vscode.window.createWebviewPanel(
        'coplan.view',
        viewPanelTitle(undefined),
        { viewColumn: vscode.ViewColumn.Beside, preserveFocus: true },
        { enableScripts: true, enableCommandUris: false, localResourceRoots: [], retainContextWhenHidden: true },
      );
      this.panel.onDidDispose(() => {
        this.panel = undefined;
      });
    } else {
      this.panel.reveal(undefined, true);
    }
    await this.refresh();
  }

  private async refresh(): Promise<void> {
    const panel = this.panel;
    const uri = this.uri;
    if (!panel || !uri) return;
    const seq = ++this.sequence;
    const name = path.posix.basename(uri.path);
    const client = this.client();
    let html: string;
    if (!client || !client.isRunning()) {
      html = noViewHtml(name, 'the coplan language server is not running', nonce(), panel.webview.cspSource);
    } else {
      try {
        const result = await client.sendRequest<ViewResult>('coplan/view', { textDocument: { uri: uri.toString() } });
        html = viewHtml(result.html, nonce(), panel.webview.cspSource);
      } catch (err) {
        html = noViewHtml(name, errorMessage(err), nonce(), panel.webview.cspSource);
      }
    }
    if (seq !== this.sequence || this.panel !== panel) return;
    panel.title = viewPanelTitle(name);
    panel.webview.html = html;
  }

  dispose(): void {
    this.panel?.dispose();
    this.disposables.forEach((d) => d.dispose());
  }
}

function errorMessage(err: unknown): string {
  if (err && typeof err === 'object' && 'message' in err) return String((err as { message: unknown }).message);
  return String(err);
}
