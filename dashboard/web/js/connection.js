// The /ws WebSocket, reopened by itself with exponential backoff (0.5 s doubling to 8 s, with
// jitter so that many pages do not reconnect in step) whenever the service goes away.

const FIRST_DELAY_MS = 500;
const MAX_DELAY_MS = 8000;

// Opens `url` and keeps it open. onMessage(object) gets every JSON message; onState(state,
// detail) gets "connecting", "open" or "waiting" (detail: the delay before the next attempt, ms).
export function keepConnected(url, { onMessage, onState }) {
  let delay = FIRST_DELAY_MS;
  let socket = null;

  const open = () => {
    onState('connecting');
    socket = new WebSocket(url);
    socket.addEventListener('open', () => {
      delay = FIRST_DELAY_MS;
      onState('open');
    });
    socket.addEventListener('message', (event) => {
      let message;
      try {
        message = JSON.parse(event.data);
      } catch {
        console.warn('irpos: ignoring a WebSocket message that is not JSON');
        return;
      }
      onMessage(message);
    });
    // An error is always followed by close; reconnecting there handles both.
    socket.addEventListener('close', () => {
      const wait = delay * (0.75 + Math.random() * 0.5);
      delay = Math.min(delay * 2, MAX_DELAY_MS);
      onState('waiting', wait);
      setTimeout(open, wait);
    });
  };
  open();
  return { get socket() { return socket; } };
}

// ws:// or wss:// URL of `path` relative to the page, so the page also works behind a proxy.
export function socketUrl(path) {
  const url = new URL(path, window.location.href);
  url.protocol = url.protocol === 'https:' ? 'wss:' : 'ws:';
  return url.href;
}
