/** Keyboard shortcuts: one table, read by the key handler and by the help overlay. */

export type Action = 'pause' | 'step' | 'faster' | 'slower' | 'reset' | 'follow' | 'help' | 'delete' | 'rotate-left' | 'rotate-right';

export interface Shortcut {
  keys: string[];
  /** How the keys are shown in the help overlay. */
  label: string;
  action: Action;
  description: string;
}

export const SHORTCUTS: readonly Shortcut[] = [
  { keys: [' '], label: 'Space', action: 'pause', description: 'pause / play' },
  { keys: ['.'], label: '.', action: 'step', description: 'single step (pauses)' },
  { keys: ['+', '='], label: '+', action: 'faster', description: 'faster (up to 4x)' },
  { keys: ['-', '_'], label: '−', action: 'slower', description: 'slower (down to 0.25x)' },
  { keys: ['r', 'R'], label: 'R', action: 'reset', description: 'reset the walk to the start' },
  { keys: ['f', 'F'], label: 'F', action: 'follow', description: 'follow the character / free orbit' },
  { keys: ['Delete', 'Backspace'], label: 'Del', action: 'delete', description: 'delete the selected obstacle' },
  { keys: ['q', 'Q'], label: 'Q', action: 'rotate-left', description: 'rotate the selected box left 15°' },
  { keys: ['e', 'E'], label: 'E', action: 'rotate-right', description: 'rotate the selected box right 15°' },
  { keys: ['h', 'H', '?'], label: 'H / ?', action: 'help', description: 'show / hide this help' },
];

/** The action of a key press, or undefined (modifier chords and typing in inputs are ignored). */
export function actionForKey(e: { key: string; ctrlKey?: boolean; metaKey?: boolean; altKey?: boolean; target?: unknown }): Action | undefined {
  if (e.ctrlKey || e.metaKey || e.altKey) return undefined;
  const target = e.target as { tagName?: string; isContentEditable?: boolean } | null | undefined;
  if (target && (target.tagName === 'INPUT' || target.tagName === 'SELECT' || target.tagName === 'TEXTAREA' || target.isContentEditable)) {
    return undefined;
  }
  return SHORTCUTS.find((s) => s.keys.includes(e.key))?.action;
}
