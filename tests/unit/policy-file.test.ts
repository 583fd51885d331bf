import { describe, expect, it } from 'vitest';
import { checkPolicyHeader } from '../../web/policy/policy-file';
import { curvePoints } from '../../web/bridge/policy';

describe('policy file header', () => {
  it('says what is wrong before the core sees the file', () => {
    expect(() => checkPolicyHeader('', 'p.json')).toThrow(/p\.json is not JSON/);
    expect(() => checkPolicyHeader('{"format": "stride-policy", "vers', 'p.json')).toThrow(/not JSON \(it looks truncated\)/);
    expect(() => checkPolicyHeader('[1]', 'p.json')).toThrow(/not a JSON object/);
    expect(() => checkPolicyHeader('{"format": "stride-motion-db", "version": 1}', 'p.json')).toThrow(/format is "stride-motion-db", expected "stride-policy"/);
    expect(() => checkPolicyHeader('{"format": "stride-policy", "version": 2}', 'p.json')).toThrow(/version 2 is not supported/);
    expect(() => checkPolicyHeader('{"format": "stride-policy", "version": 1}', 'p.json')).not.toThrow();
  });
});

describe('learning-curve points', () => {
  it('unpacks the trainer flat array, seven values a point', () => {
    const points = curvePoints([10, 0.5, 12, 0.3, 1.1, 0.2, 40, 20, 0.6, 10, 0.2, 1.0, 0.1, 55, 99], 7);
    expect(points).toHaveLength(2);
    expect(points[1]).toEqual({ episode: 20, meanReward: 0.6, headingErrorDeg: 10, speedErrorMps: 0.2, transitionCost: 1.0, epsilon: 0.1, sampledStates: 55 });
  });
});
