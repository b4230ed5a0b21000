// A client of /stream.mjpg that splits the multipart stream into parts (headers + JPEG) as it
// reads, pulling from the socket only when asked: a slow reader lets TCP push back on the
// server, as a viewer on a slow link would.
import http from 'node:http';
import https from 'node:https';  // an https:// URL: trusted through NODE_EXTRA_CA_CERTS

const HEADER_END = Buffer.from('\r\n\r\n');

export class MjpegReader {
  constructor(url) {
    this.url = url;
    this.buffer = Buffer.alloc(0);
    this.chunks = null;
  }

  async open() {
    const response = await new Promise((resolve, reject) => {
      const client = this.url.startsWith('https:') ? https : http;
      const req = client.get(this.url, { agent: false }, resolve);
      req.on('error', reject);
      this.request = req;
    });
    if (response.statusCode !== 200) {
      response.resume();
      throw new Error(`${this.url}: HTTP ${response.statusCode}`);
    }
    const type = response.headers['content-type'] ?? '';
    const m = /boundary=("?)([^";]+)\1/.exec(type);
    if (!type.startsWith('multipart/x-mixed-replace') || !m) {
      throw new Error(`${this.url}: not a multipart stream (Content-Type ${type})`);
    }
    this.boundary = Buffer.from(`--${m[2]}`);
    this.response = response;
    this.chunks = response[Symbol.asyncIterator]();
  }

  // The next part: { headers: {name: value}, bytes: JPEG length }. Throws when the stream ends.
  async next() {
    for (;;) {
      const part = this.parse();
      if (part) return part;
      const { value, done } = await this.chunks.next();
      if (done) throw new Error(`${this.url}: stream ended`);
      this.buffer = this.buffer.length ? Buffer.concat([this.buffer, value]) : value;
    }
  }

  parse() {
    const start = this.buffer.indexOf(this.boundary);
    if (start < 0) return null;
    const headerEnd = this.buffer.indexOf(HEADER_END, start);
    if (headerEnd < 0) return null;
    const headers = {};
    const lines = this.buffer.subarray(start + this.boundary.length, headerEnd).toString('latin1');
    for (const line of lines.split('\r\n')) {
      const colon = line.indexOf(':');
      if (colon > 0) headers[line.slice(0, colon).trim().toLowerCase()] = line.slice(colon + 1).trim();
    }
    const length = Number(headers['content-length']);
    if (!Number.isFinite(length)) throw new Error(`${this.url}: part without Content-Length`);
    const end = headerEnd + HEADER_END.length + length;
    if (this.buffer.length < end) return null;
    this.buffer = this.buffer.subarray(end);
    return { headers, bytes: length };
  }

  close() {
    this.request?.destroy();
  }
}
