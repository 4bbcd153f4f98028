// Starts a real pitwall-server for a test: any free port (--port 0, read back from the
// "listening on http://HOST:PORT" line), a fresh data folder, the page from clients/web.
import { spawn } from 'node:child_process';
import { mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import path from 'node:path';

// extraArgs / env: e.g. ['--reads-need-token'] and { PITWALL_TOKENS: 'a,b' }.
export async function startServer(
  binary,
  webRoot,
  { startTimeoutMs = 30000, extraArgs = [], env = {} } = {},
) {
  const dataDir = await mkdtemp(path.join(tmpdir(), 'pitwall-browser-'));
  const child = spawn(
    binary,
    ['--host', '127.0.0.1', '--port', '0', '--data-dir', dataDir, '--web-root', webRoot,
      '--workers', '1', ...extraArgs],
    { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, ...env } },
  );
  let log = '';
  child.stderr.on('data', (chunk) => (log += chunk));

  const baseUrl = await new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(
      () => reject(new Error(`server did not report its port in ${startTimeoutMs} ms:\n${out}${log}`)),
      startTimeoutMs,
    );
    child.stdout.on('data', (chunk) => {
      out += chunk;
      const m = out.match(/listening on (http:\/\/\S+?:\d+)/);
      if (m) {
        clearTimeout(timer);
        resolve(m[1]);
      }
    });
    child.on('exit', (code, signal) => {
      clearTimeout(timer);
      reject(new Error(`server exited (${code ?? signal}) before listening:\n${out}${log}`));
    });
  });

  return {
    baseUrl,
    log: () => log,
    async stop() {
      if (child.exitCode === null && child.signalCode === null) {
        const exited = new Promise((resolve) => child.once('exit', resolve));
        child.kill('SIGTERM');
        const timer = setTimeout(() => child.kill('SIGKILL'), 15000);
        await exited;
        clearTimeout(timer);
      }
      await rm(dataDir, { recursive: true, force: true });
    },
  };
}
