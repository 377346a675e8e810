// The swarm's rasteriser (raster.js): plays each tape the page posts on the engine's own software
// image (SwarmRaster, src/web/swarm.rs) and sends each image back (its pixels moved, not copied),
// with the rectangle it covers. (Put on an OffscreenCanvas here and sent as an ImageBitmap, an
// image of 10,000 AUVs took 4-17 ms a put in headless Chromium, against 0.2-0.4 on the page's
// canvases.)
import init, { SwarmRaster } from './pkg/shoal.js';

let raster = null;
/** Buffers of images the page has put and sent back, to copy the next images into. */
let spare = [];

const ready = init().then(
  () => {
    raster = new SwarmRaster();
    postMessage({ up: true });
  },
  (e) => postMessage({ error: String(e.message || e) }),
);

onmessage = async ({ data }) => {
  await ready;
  if (!raster) return;
  try {
    const t0 = performance.now();
    const { tape, width, height, buffers, generation } = data;
    spare = buffers.concat(spare).slice(0, 4);
    const images = [];
    // A copy of each image (the view is of wasm's memory, and the next image overwrites it), into a
    // buffer the page sent back when one fits: no new 2 MB a frame for the collector.
    raster.play(tape, width, height, (k, img, [x, y, w, h]) => {
      const at = spare.findIndex((b) => b.byteLength === img.data.length);
      const copy = at >= 0 ? new Uint8ClampedArray(spare.splice(at, 1)[0]) : new Uint8ClampedArray(img.data.length);
      copy.set(img.data);
      images[k] = { data: copy, x, y, w, h };
    });
    const moved = images.filter(Boolean).map((im) => im.data.buffer);
    postMessage({ images, width, height, generation, ms: performance.now() - t0 }, moved);
  } catch (e) {
    postMessage({ error: String(e.message || e) });
  }
};
