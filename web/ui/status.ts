/** The status line and the error banner: text only, never HTML from data. */

export function setStatus(text: string): void {
  const el = document.getElementById('status');
  if (el) el.textContent = text;
}

export function showError(message: string): void {
  const el = document.getElementById('error-banner');
  if (!el) return;
  el.textContent = message;
  el.hidden = false;
}

export function clearError(): void {
  const el = document.getElementById('error-banner');
  if (el) el.hidden = true;
}
