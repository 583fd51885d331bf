/**
 * Policies: the default one on start, another from the file input, a drop on the page, or
 * `?policy=URL`. A bad one is refused with the banner and the previous stays active.
 * Training in the page runs the core's trainer in a Web Worker (when the build has it).
 */
import type { App } from '../app';
import { byId } from '../app';
import { hasBinding, unavailable } from '../bridge/optional';
import { readPolicy, type LoadedPolicy } from '../policy/policy-file';
import { messageOf, showError } from './status';

export const DEFAULT_POLICY_URL = './policies/default-policy.json';

let active: LoadedPolicy | undefined;

export function activePolicy(): LoadedPolicy | undefined {
  return active;
}

function describeActive(): string {
  return active ? `active policy: ${active.label}` : 'no policy active';
}

/** Tries a policy text; on success it becomes the active one. */
export function offerPolicy(text: string, label: string): boolean {
  const note = byId('policy-note');
  try {
    const next = readPolicy(text, label);
    active?.raw.free();
    active = next;
    note.textContent = describeActive();
    return true;
  } catch (e) {
    showError(`${messageOf(e)}. ${active ? `The previous policy (${active.label}) stays active.` : 'No policy is active.'}`);
    note.textContent = describeActive();
    return false;
  }
}

async function fetchPolicy(url: string, quietIfMissing: boolean): Promise<void> {
  try {
    const response = await fetch(new URL(url, document.baseURI));
    if (!response.ok) throw new Error(`HTTP ${response.status}`);
    offerPolicy(await response.text(), url);
  } catch (e) {
    if (!quietIfMissing) showError(`The policy at ${url} could not be fetched: ${messageOf(e)}`);
  }
}

export function wirePolicyPanel(_app: App): void {
  const note = byId('policy-note');
  note.textContent = hasBinding('RawPolicy') ? describeActive() : `Policies: ${unavailable('RawPolicy')}.`;
  byId<HTMLInputElement>('policy-file').addEventListener('change', async (e) => {
    const input = e.target as HTMLInputElement;
    const file = input.files?.[0];
    if (file) offerPolicy(await file.text(), file.name);
    input.value = '';
  });
  const train = byId<HTMLButtonElement>('train');
  if (!hasBinding('RawTrainer')) {
    train.disabled = true;
    train.title = unavailable('RawTrainer');
  }
  const fromQuery = new URLSearchParams(location.search).get('policy');
  if (fromQuery) void fetchPolicy(fromQuery, false);
  else if (hasBinding('RawPolicy')) void fetchPolicy(DEFAULT_POLICY_URL, true);
}
