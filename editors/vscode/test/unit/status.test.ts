import assert from 'node:assert/strict';
import { describe, it } from 'node:test';
import { classify, fileName, outcomeFromDiagnostics, PlanTracker, statusView, MAX_REASON } from '../../src/status';

const URI = 'file:///w/tasks/transport%20neu.coplan';

describe('statusView', () => {
  it('shows a running plan with a spinner', () => {
    const v = statusView({ uri: URI, version: 3, state: 'planning', ok: null, summary: '' });
    assert.equal(v.text, '$(sync~spin) coplan: planning…');
    assert.equal(v.outcome, 'planning');
    assert.match(v.tooltip, /^transport neu\.coplan \(version 3\): planning…/);
  });

  it('shows a plan with its time; the tooltip has the full summary', () => {
    const summary = 'planned in 0.12 s: 1 intermediate goal space(s), kinematic states 000 → 010';
    const v = statusView({ uri: URI, version: 4, state: 'done', ok: true, summary });
    assert.equal(v.text, '$(check) coplan: planned in 0.12 s');
    assert.equal(v.tooltip, `transport neu.coplan (version 4): ${summary}`);
    assert.equal(v.outcome, 'planned');
  });

  it('shows a task that was not planned with a warning and a short reason', () => {
    const long = 'not planned: ' + 'the task is outside the planner class because '.repeat(3);
    const v = statusView({ uri: URI, state: 'done', ok: false, summary: long });
    assert.ok(v.text.startsWith('$(warning) coplan: not planned: the task is outside'), v.text);
    assert.ok(v.text.endsWith('…'));
    assert.ok(v.text.length <= '$(warning) coplan: not planned: '.length + MAX_REASON);
    assert.equal(v.tooltip, `transport neu.coplan: ${long.trim()}`);
    assert.equal(v.outcome, 'not-planned');
  });

  it('shows a failed run as an error', () => {
    const v = statusView({ uri: URI, state: 'done', ok: false, summary: 'planning failed: no path within the budget' });
    assert.equal(v.text, '$(error) coplan: planning failed: no path within the budget');
    assert.equal(v.outcome, 'failed');
    const bare = statusView({ uri: URI, state: 'done', ok: false, summary: 'planning failed' });
    assert.equal(bare.text, '$(error) coplan: planning failed');
  });

  it('shows a cancelled run', () => {
    const v = statusView({ uri: URI, state: 'cancelled', ok: null, summary: 'planning cancelled' });
    assert.equal(v.text, '$(circle-slash) coplan: planning cancelled');
  });

  it('every text starts with the icon and "coplan:"', () => {
    for (const [state, ok, summary] of [
      ['planning', null, ''],
      ['done', true, 'planned in 1.00 s: x'],
      ['done', false, 'not planned: y'],
      ['done', false, 'planning failed: z'],
      ['cancelled', null, ''],
    ] as const) {
      assert.match(statusView({ uri: URI, state, ok, summary }).text, /^\$\([a-z~-]+\) coplan: /);
    }
  });
});

describe('classify and fileName', () => {
  it('reads the summary first, ok only when the summary says nothing', () => {
    assert.equal(classify('planned in 2 s', false), 'planned');
    assert.equal(classify('not planned: x', true), 'not-planned');
    assert.equal(classify('something else', true), 'planned');
    assert.equal(classify('something else', null), 'failed');
    assert.equal(classify('', null, 'planning'), 'planning');
  });
  it('decodes the last segment of a URI', () => {
    assert.equal(fileName('file:///a/b/peilstab_einf%C3%BChren.coplan'), 'peilstab_einführen.coplan');
    assert.equal(fileName('untitled:Untitled-1'), 'untitled:Untitled-1');
  });
});

describe('outcomeFromDiagnostics', () => {
  it('takes CP5100 as the outcome and a planner error as a failure', () => {
    const ok = outcomeFromDiagnostics(URI, [
      { code: 'CP1001', message: 'x' },
      { code: 'CP5100', message: 'planned in 0.50 s: 2 intermediate goal space(s)\nnote: …' },
    ]);
    assert.deepEqual(ok, { uri: URI, state: 'done', ok: true, summary: 'planned in 0.50 s: 2 intermediate goal space(s)' });
    const failed = outcomeFromDiagnostics(URI, [{ code: { value: 'CP5004' }, message: 'no path within the budget' }]);
    assert.equal(failed?.summary, 'planning failed: no path within the budget');
    assert.equal(failed?.ok, false);
    assert.equal(outcomeFromDiagnostics(URI, [{ code: 'CP5001', message: 'not plannable' }]), undefined);
  });
});

describe('PlanTracker', () => {
  it('follows coplan/planStatus and opens/closes one progress per file', () => {
    const t = new PlanTracker();
    assert.equal(t.current().outcome, 'idle');
    assert.ok(t.current().text.startsWith('coplan:'));
    const a = t.onPlanStatus({ uri: URI, version: 1, state: 'planning', ok: null, summary: '' });
    assert.deepEqual(a.startProgress, { key: 'transport neu.coplan', title: 'Planning transport neu.coplan' });
    assert.equal(a.view.outcome, 'planning');
    const b = t.onPlanStatus({ uri: URI, version: 1, state: 'done', ok: true, summary: 'planned in 0.10 s: 0 intermediate goal space(s)' });
    assert.equal(b.endProgress, 'transport neu.coplan');
    assert.equal(t.current().text, '$(check) coplan: planned in 0.10 s');
    // With planStatus the fallbacks stay quiet.
    assert.equal(t.onProgressBegin(7, 'Planning transport neu.coplan'), undefined);
    assert.equal(t.onProgressEnd(7, 'planning failed: x'), undefined);
    assert.equal(t.onDiagnostics(URI, [{ code: 'CP5004', message: 'x' }]), undefined);
    assert.equal(t.current().outcome, 'planned');
  });

  it('remembers the last finished run of every document', () => {
    const t = new PlanTracker();
    const other = 'file:///w/tasks/stange.coplan';
    assert.equal(t.lastOutcome(URI), undefined);
    t.onPlanStatus({ uri: URI, version: 2, state: 'done', ok: false, summary: 'not planned: x' });
    t.onPlanStatus({ uri: other, version: 1, state: 'planning', ok: null, summary: '' });
    assert.equal(t.lastOutcome(other), undefined, 'a running plan is not an outcome');
    t.onPlanStatus({ uri: other, version: 1, state: 'done', ok: true, summary: 'planned in 1 s' });
    assert.equal(t.lastOutcome(URI)?.summary, 'not planned: x');
    assert.equal(t.lastOutcome(other)?.ok, true);
    const f = new PlanTracker();
    f.onProgressBegin(1, 'Planning stange.coplan');
    f.onProgressEnd(1, 'planned in 2.00 s: y');
    assert.equal(f.lastOutcome(other)?.summary, 'planned in 2.00 s: y', 'found by file name after $/progress');
  });

  it('falls back to $/progress begin and end', () => {
    const t = new PlanTracker();
    const begin = t.onProgressBegin('tok', 'Planning stange.coplan');
    assert.deepEqual(begin?.startProgress, { key: 'stange.coplan', title: 'Planning stange.coplan' });
    assert.equal(t.current().text, '$(sync~spin) coplan: planning…');
    assert.equal(t.onProgressEnd('other', 'x'), undefined, 'unknown token');
    const end = t.onProgressEnd('tok', 'not planned: the task has syntax errors');
    assert.equal(end?.endProgress, 'stange.coplan');
    assert.equal(t.current().text, '$(warning) coplan: not planned: the task has syntax errors');
    assert.equal(t.onProgressBegin('x', 'Indexing'), undefined, 'other progress is not planning');
  });

  it('falls back to the outcome diagnostic, once per new outcome', () => {
    const t = new PlanTracker();
    const d = [{ code: 'CP5100', message: 'planned in 1.20 s: 1 intermediate goal space(s)' }];
    const u = t.onDiagnostics(URI, d);
    assert.equal(u?.view.text, '$(check) coplan: planned in 1.20 s');
    assert.equal(t.onDiagnostics(URI, d), undefined, 'the same outcome again is not news');
    assert.equal(t.onDiagnostics(URI, []), undefined);
    assert.ok(t.onDiagnostics(URI, d), 'after the outcome went away it is news again');
  });
});
