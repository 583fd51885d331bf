/**
 * Reading a policy file: size cap, JSON, the `stride-policy` v1 header, then the core, which
 * checks the tables and that the policy was trained on the database in use (its fingerprint).
 */
import { corePolicy, type RawPolicy } from '../bridge/policy';

/** Largest policy accepted, bytes. */
export const MAX_POLICY_BYTES = 32 * 1024 * 1024;

export class PolicyFileError extends Error {
  override name = 'PolicyFileError';
}

/** A policy the core accepted. */
export interface LoadedPolicy {
  label: string;
  json: string;
  raw: RawPolicy;
}

/** The header checks, before the core (so a stray file gets a plain message). */
export function checkPolicyHeader(text: string, label: string): void {
  if (text.length > MAX_POLICY_BYTES) throw new PolicyFileError(`${label} is larger than ${MAX_POLICY_BYTES} bytes`);
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (e) {
    const truncated = /^\s*[{[]/.test(text) && !/[}\]]\s*$/.test(text);
    throw new PolicyFileError(`${label} is not JSON${truncated ? ' (it looks truncated)' : ''}: ${e instanceof Error ? e.message : String(e)}`);
  }
  if (typeof value !== 'object' || value === null || Array.isArray(value)) throw new PolicyFileError(`${label} is not a JSON object`);
  const { format, version } = value as { format?: unknown; version?: unknown };
  if (format !== 'stride-policy') throw new PolicyFileError(`${label}: format is ${JSON.stringify(format) ?? 'missing'}, expected "stride-policy"`);
  if (version !== 1) throw new PolicyFileError(`${label}: version ${JSON.stringify(version) ?? 'missing'} is not supported (expected 1)`);
}

/**
 * Reads a policy for the database `dbJson`; throws an Error saying what is wrong (the previous
 * policy stays with the caller).
 */
export function readPolicy(text: string, label: string, dbJson: string | undefined): LoadedPolicy {
  checkPolicyHeader(text, label);
  if (dbJson === undefined) throw new PolicyFileError(`${label} cannot be checked: no motion database is loaded (public/motion/default-db.json)`);
  try {
    return { label, json: text, raw: corePolicy(dbJson, text) };
  } catch (e) {
    throw new PolicyFileError(`${label} was refused by the core: ${e instanceof Error ? e.message : String(e)}`);
  }
}
