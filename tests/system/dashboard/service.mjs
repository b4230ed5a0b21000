// Starts irpos-service on the simulator with the dashboard on an ephemeral loopback port and
// finds the port in its log ("dashboard: listening on http(s)://127.0.0.1:PORT/"). Used by the
// browser test and the load bench. DDS stays on loopback (the loopback profile) in a domain of
// its own, so concurrent runs do not see each other.
import { spawn } from 'node:child_process';
import { once } from 'node:events';
import { readFileSync } from 'node:fs';

const LISTENING = /dashboard: listening on (https?:\/\/[^\s/]+\/)/;

// options: exe, xmlProfiles, source ('sim:figure_eight'), port (0: ephemeral), domain (default
// from the pid), extraArgs, startTimeoutMs. Resolves to { child, url, port, log() }.
export async function startService(options) {
  const domain = options.domain ?? 1 + (process.pid % 200);
  const args = [
    '--source', options.source ?? 'sim:figure_eight',
    '--domain-id', String(domain),
    '--dashboard-port', String(options.port ?? 0),
    ...(options.xmlProfiles ? ['--xml-profiles', options.xmlProfiles] : []),
    ...(options.extraArgs ?? []),
  ];
  const child = spawn(options.exe, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let output = '';
  const log = () => output;
  const found = new Promise((resolve, reject) => {
    const onData = (chunk) => {
      output += chunk;
      const m = LISTENING.exec(output);
      if (m) resolve(m[1]);
    };
    child.stdout.setEncoding('utf8').on('data', onData);
    child.stderr.setEncoding('utf8').on('data', onData);
    child.once('exit', (code, signal) =>
      reject(new Error(`irpos-service exited (code ${code}, signal ${signal}) before listening:\n${output}`)));
    child.once('error', reject);
    setTimeout(() => reject(new Error(`irpos-service did not say where it listens within ` +
      `${options.startTimeoutMs ?? 15000} ms:\n${output}`)), options.startTimeoutMs ?? 15000).unref();
  });
  try {
    const url = await found;
    return { child, url, port: Number(new URL(url).port), log, args };
  } catch (e) {
    child.kill('SIGKILL');
    throw e;
  }
}

// SIGTERM, then SIGKILL after `graceMs`; resolves to the exit code (null if killed).
export async function stopService(service, graceMs = 5000) {
  const { child } = service;
  if (child.exitCode !== null || child.signalCode !== null) return child.exitCode;
  const exited = once(child, 'exit');
  child.kill('SIGTERM');
  const timer = setTimeout(() => child.kill('SIGKILL'), graceMs);
  const [code] = await exited;
  clearTimeout(timer);
  return code;
}

// Resident set size of a process, bytes (from /proc/PID/status).
export function rssBytes(pid) {
  const m = /VmRSS:\s+(\d+) kB/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
  return m ? Number(m[1]) * 1024 : null;
}
