import assert from 'node:assert/strict';
import { describe, it } from 'node:test';
import { DEFAULTS, didChangeConfigurationParams, initializationOptions, serverSettings } from '../../src/settings';

const from = (values: Record<string, unknown>) => (key: string) => values[key];

describe('server settings', () => {
  it('maps coplan.* to the server keys', () => {
    const get = from({ planOnSave: false, planTimeBudgetMs: 2500, planSeed: 7, debounceMs: 120, 'server.path': '/x' });
    assert.deepEqual(initializationOptions(get), { planOnSave: false, planTimeBudgetMs: 2500, planSeed: 7, debounceMs: 120 });
    assert.deepEqual(didChangeConfigurationParams(get), {
      settings: { coplan: { planOnSave: false, planTimeBudgetMs: 2500, planSeed: 7, debounceMs: 120 } },
    });
  });

  it('fills defaults for missing or mistyped values', () => {
    assert.deepEqual(serverSettings(from({})), DEFAULTS);
    assert.deepEqual(serverSettings(from({ planOnSave: 'yes', planTimeBudgetMs: '5', planSeed: null, debounceMs: NaN })), DEFAULTS);
  });

  it('keeps numbers inside what the server accepts, as integers', () => {
    const s = serverSettings(from({ planTimeBudgetMs: 0, planSeed: -3, debounceMs: 99999 }));
    assert.equal(s.planTimeBudgetMs, 1);
    assert.equal(s.planSeed, 0);
    assert.equal(s.debounceMs, 10000);
    assert.equal(serverSettings(from({ planTimeBudgetMs: 1e9 })).planTimeBudgetMs, 3_600_000);
    assert.equal(serverSettings(from({ planSeed: 4.6 })).planSeed, 5);
  });
});
