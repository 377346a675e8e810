// Sharing: the whole run rides in the URL's fragment, so a copied link reopens the same run: the
// scenario (with its seed) and, once anything was edited, every edit with its tick (the engine's
// recording, `{"scenario", "edits"}`: the run makes the drags again as it passes their ticks).
// And downloads for the exports.
//
// Link formats, each kept opening for good (a course page may hold links for years):
//   #s=<base64url of the scenario JSON>                    version 1 (until 2026-12), read only
//   #v2=<base64url of the scenario or recording JSON, deflate-raw>   version 2, written now
// Version 2 is compressed by the browser's own CompressionStream (no library); a link whose
// fragment would pass LINK_CAP characters is not written: the page says to export JSON instead.

const V1 = 's=';
const V2 = 'v2=';
/** The longest fragment written, in characters (links of this size open in every browser). */
export const LINK_CAP = 32 * 1024;

function toBase64Url(bytes) {
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(bin).replaceAll('+', '-').replaceAll('/', '_').replace(/=+$/, '');
}

function fromBase64Url(s) {
  const b64 = s.replaceAll('-', '+').replaceAll('_', '/');
  const bin = atob(b64 + '='.repeat((4 - (b64.length % 4)) % 4));
  return Uint8Array.from(bin, (c) => c.charCodeAt(0));
}

async function through(stream, bytes) {
  const out = new Blob([bytes]).stream().pipeThrough(stream);
  return new Uint8Array(await new Response(out).arrayBuffer());
}

/** The fragment (without `#`) that carries `json`, compressed. */
export async function encodeLink(json) {
  const packed = await through(new CompressionStream('deflate-raw'), new TextEncoder().encode(json));
  return V2 + toBase64Url(packed);
}

/**
 * The scenario JSON carried by the URL, or null when it carries none. A link that does not decode
 * reads as JSON the engine refuses (so the page says so and falls back).
 */
export async function readShared() {
  const h = location.hash.slice(1);
  try {
    if (h.startsWith(V2)) {
      const bytes = await through(new DecompressionStream('deflate-raw'), fromBase64Url(h.slice(V2.length)));
      return new TextDecoder().decode(bytes);
    }
    if (h.startsWith(V1)) return new TextDecoder().decode(fromBase64Url(h.slice(V1.length)));
  } catch {
    return '{"broken link": true}';
  }
  return null;
}

let latest = 0;
/** Whether the running scenario fits a link (false after a write that passed LINK_CAP). */
export const link = { fits: true, length: 0 };

/**
 * Puts the running scenario and its edits in the URL (without adding a history entry). Compression is
 * asynchronous: of several writes in flight only the last one lands.
 */
export function writeShared(pg) {
  const mine = ++latest;
  const json = pg.linkJson();
  inflight = encodeLink(json).then((fragment) => {
    if (mine !== latest) return;
    link.length = fragment.length;
    link.fits = fragment.length <= LINK_CAP;
    const url = link.fits ? `#${fragment}` : location.pathname + location.search;
    history.replaceState(null, '', url);
  });
  return inflight;
}

let inflight = Promise.resolve();
/** Settles when the last write has landed in the URL (for tests and Copy link). */
export function written() { return inflight; }

export function download(name, data, type) {
  const blob = data instanceof Blob ? data : new Blob([data], { type });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
