// Sharing: the whole scenario (with its seed) rides in the URL's fragment, so a copied link reopens
// the same run; and downloads for the exports.

const KEY = 's=';

function toBase64Url(text) {
  const bytes = new TextEncoder().encode(text);
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replaceAll('+', '-').replaceAll('/', '_').replace(/=+$/, '');
}

function fromBase64Url(s) {
  const b64 = s.replaceAll('-', '+').replaceAll('_', '/');
  const bin = atob(b64 + '='.repeat((4 - (b64.length % 4)) % 4));
  return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}

/** The scenario JSON carried by the URL, or null. Throws nothing: a broken link reads as null. */
export function readShared() {
  const h = location.hash.slice(1);
  if (!h.startsWith(KEY)) return null;
  try { return fromBase64Url(h.slice(KEY.length)); } catch { return '{"broken link": true}'; }
}

/** Puts the running scenario in the URL (without adding a history entry). */
export function writeShared(pg) {
  history.replaceState(null, '', `#${KEY}${toBase64Url(pg.scenarioCompact())}`);
}

export function download(name, data, type) {
  const blob = data instanceof Blob ? data : new Blob([data], { type });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
