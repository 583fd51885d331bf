/**
 * Fetching the page's own files (`public/`). A static server with a single-page fallback answers
 * a missing file with the page itself (HTTP 200, text/html), so an HTML answer for a file that is
 * not HTML counts as missing.
 */
export class MissingAssetError extends Error {
  override name = 'MissingAssetError';
}

export async function fetchAsset(url: string, maxBytes: number): Promise<Response> {
  const response = await fetch(new URL(url, document.baseURI));
  if (!response.ok) throw new MissingAssetError(`${url}: HTTP ${response.status}`);
  if ((response.headers.get('content-type') ?? '').includes('text/html')) {
    throw new MissingAssetError(`${url} is not in this checkout (the server answered with a page)`);
  }
  const length = Number(response.headers.get('content-length') ?? NaN);
  if (length > maxBytes) throw new Error(`${url} is larger than ${maxBytes} bytes`);
  return response;
}

export async function fetchText(url: string, maxBytes: number): Promise<string> {
  const text = await (await fetchAsset(url, maxBytes)).text();
  if (text.length > maxBytes) throw new Error(`${url} is larger than ${maxBytes} bytes`);
  return text;
}
