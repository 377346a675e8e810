// A large swarm's image drawn in a Web Worker (raster-worker.js, src/web/swarm.rs): past a few
// thousand AUVs the page's thread records what the image would draw (a tape of numbers) and this
// posts it; the worker draws it and sends back each image's pixels, which are put once on an
// offscreen canvas here and drawn from it, where the scene has them, until the next arrive. The
// page's thread keeps the engine's tick and the canvas's own items; the swarm shown is the last
// tape the worker finished (a frame or two behind). Until the worker is up, or if it fails, the
// page draws the image itself, as it does below that size.

/**
 * Sets of offscreen canvases the images are put on, in turn: Chromium keeps a snapshot of a canvas
 * drawn onto another until the next frame is painted, and writing it again sooner copies its whole
 * bitmap (swarm.rs, `TURNS`). A set is written again two results after it was last shown.
 */
const SETS = 3;

/** The handle the engine draws through (`Raster` in swarm.rs: see its methods there). */
export function startRaster() {
  let worker;
  try {
    worker = new Worker(new globalThis.URL('./raster-worker.js', import.meta.url), { type: 'module' });
  } catch {
    // No (module) workers here: the page draws the swarm itself.
    return null;
  }
  const sets = Array.from({ length: SETS }, () => []);
  /** The buffers of images put, sent back with the next tape for the worker to fill again. */
  let spare = [];
  const r = {
    up: false,
    /** Tapes posted and not yet drawn back. */
    pending: 0,
    /** Bumped by forget(): images of tapes posted before are stale when they come. */
    generation: 0,
    failed: '',
    images: [],
    width: 0,
    height: 0,
    /** Tapes posted, tapes the worker drew, images shown from them, and the worker's ms a tape (smoothed). */
    posted: 0,
    drawn: 0,
    shown: 0,
    ms: 0,
    ready() { return r.up && !r.failed; },
    // Two tapes in flight at most: the worker starts on the next as soon as it has sent one back,
    // so a frame whose tape it finished a little late still finds a new image (a frame or two
    // behind), and a worker slower than the frames never has a queue.
    idle() { return r.ready() && r.pending < 2; },
    fresh(width, height) { return r.images.length > 0 && r.width === width && r.height === height; },
    post(tape, width, height) {
      // `tape` is a view of wasm's memory: the copy is what goes (its buffer moved, not copied again).
      const copy = tape.slice();
      r.pending++;
      r.posted++;
      const buffers = spare;
      spare = [];
      worker.postMessage({ tape: copy, width, height, buffers, generation: r.generation }, [copy.buffer, ...buffers]);
    },
    show(ctx, k) {
      const im = r.images[k];
      if (!im) return;
      ctx.save();
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.drawImage(im.canvas, im.x, im.y, im.w, im.h, im.x, im.y, im.w, im.h);
      ctx.restore();
      r.shown++;
    },
    forget() {
      r.images = [];
      r.generation++;
    },
  };
  worker.onmessage = ({ data }) => {
    if (data.up) r.up = true;
    if (data.error) {
      // The page draws the swarm itself from now on; the reason stays on the handle.
      r.failed = data.error;
      return;
    }
    if (!data.images) return;
    r.pending--;
    if (data.generation !== r.generation) {
      for (const im of data.images) if (im) spare.push(im.data.buffer);
      return;
    }
    const { width, height } = data;
    const set = sets[r.drawn % SETS];
    r.images = data.images.map((im, k) => {
      if (!im) return null;
      set[k] ??= document.createElement('canvas');
      const canvas = set[k];
      if (canvas.width !== width || canvas.height !== height) [canvas.width, canvas.height] = [width, height];
      canvas.getContext('2d').putImageData(new ImageData(im.data, width, height), 0, 0, im.x, im.y, im.w, im.h);
      spare.push(im.data.buffer);
      return { canvas, x: im.x, y: im.y, w: im.w, h: im.h };
    });
    [r.width, r.height] = [width, height];
    r.drawn++;
    r.ms = r.ms > 0 ? 0.8 * r.ms + 0.2 * data.ms : data.ms;
  };
  worker.onerror = (e) => { r.failed = String(e.message || 'the worker failed'); e.preventDefault(); };
  return r;
}
