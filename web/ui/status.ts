/** The status line and the error banner: text only, never HTML from data. */

export function setStatus(text: string): void {
  const el = document.getElementById('status');
  if (el && el.textContent !== text) el.textContent = text;
}

export function showError(message: string): void {
  const el = document.getElementById('error-banner');
  if (!el) return;
  const text = document.getElementById('error-text') ?? el;
  text.textContent = message;
  el.hidden = false;
}

export function clearError(): void {
  const el = document.getElementById('error-banner');
  if (el) el.hidden = true;
}

/** The message of anything thrown. */
export function messageOf(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}
