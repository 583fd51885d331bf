import { describe, expect, it } from 'vitest';
import { SHORTCUTS, actionForKey } from '../../web/ui/shortcuts';

describe('keyboard shortcuts', () => {
  it('maps the keys the help lists', () => {
    expect(actionForKey({ key: ' ' })).toBe('pause');
    expect(actionForKey({ key: '.' })).toBe('step');
    expect(actionForKey({ key: '+' })).toBe('faster');
    expect(actionForKey({ key: '=' })).toBe('faster');
    expect(actionForKey({ key: '-' })).toBe('slower');
    expect(actionForKey({ key: 'r' })).toBe('reset');
    expect(actionForKey({ key: 'f' })).toBe('follow');
    expect(actionForKey({ key: 'h' })).toBe('help');
    expect(actionForKey({ key: '?' })).toBe('help');
    expect(actionForKey({ key: 'x' })).toBeUndefined();
  });

  it('ignores chords and typing in form fields', () => {
    expect(actionForKey({ key: 'r', ctrlKey: true })).toBeUndefined();
    expect(actionForKey({ key: ' ', target: { tagName: 'INPUT' } })).toBeUndefined();
    expect(actionForKey({ key: ' ', target: { tagName: 'CANVAS' } })).toBe('pause');
  });

  it('gives every key one action', () => {
    const keys = SHORTCUTS.flatMap((s) => s.keys);
    expect(new Set(keys).size).toBe(keys.length);
  });
});
