/** Fetches a file of `public/` from the browser-mode test server (which serves the project root). */
export async function publicFile(path: string): Promise<Response | undefined> {
  for (const url of [`/${path}`, `/public/${path}`]) {
    const response = await fetch(url);
    if (response.ok && (response.headers.get('content-type') ?? '').indexOf('html') < 0) return response;
  }
  return undefined;
}
