// The annotated MJPEG stream in an <img>. A broken stream (service restarted, network gone) fires
// "error": the image is dimmed and reloaded with backoff. reload() restarts it at once (the page
// calls it when the WebSocket says hello again, since a stream cut cleanly fires no error).

const FIRST_RETRY_MS = 1000;
const MAX_RETRY_MS = 8000;

export function attachVideo(img, overlay, streamPath) {
  let retry = FIRST_RETRY_MS;
  let attempt = 0;
  let timer = null;
  const frame = img.parentElement;

  const load = () => {
    clearTimeout(timer);
    attempt += 1;
    // A new query string makes the browser open a new connection instead of reusing the image.
    const url = new URL(streamPath, window.location.href);
    url.searchParams.set('session', String(attempt));
    img.src = url.href;
  };
  img.addEventListener('load', () => {
    retry = FIRST_RETRY_MS;
    overlay.hidden = true;
    frame.classList.remove('stale');
  });
  img.addEventListener('error', () => {
    overlay.hidden = false;
    frame.classList.add('stale');
    timer = setTimeout(load, retry);
    retry = Math.min(retry * 2, MAX_RETRY_MS);
  });
  load();
  return { reload: load };
}
