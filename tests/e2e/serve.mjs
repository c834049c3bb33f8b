// The built page's directory, and a static file server for it on 127.0.0.1, as any file server
// would serve it: shared by the end-to-end tests.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const dist = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../dist');

const types = {
  '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm',
  '.css': 'text/css', '.svg': 'image/svg+xml', '.png': 'image/png',
};

/// Serves dist/ on a free port of 127.0.0.1, or, given `page`, that one page (its HTML from
/// `page()`) at every address.
export function serve(page) {
  const server = http.createServer((req, res) => {
    if (page) { res.writeHead(200, { 'content-type': 'text/html' }); res.end(page()); return; }
    let p = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    if (p.endsWith('/')) p += 'index.html';
    const file = path.join(dist, path.normalize(p));
    if (!file.startsWith(dist) || !fs.existsSync(file)) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'content-type': types[path.extname(file)] ?? 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

/// The built page (dist/, made by scripts/build-page.sh) served on a free port of 127.0.0.1: the
/// server, and the page's address.
export async function serveDist() {
  assert.ok(fs.existsSync(path.join(dist, 'index.html')), 'dist/ is built (scripts/build-page.sh)');
  const server = await serve();
  return { server, base: `http://127.0.0.1:${server.address().port}/` };
}
