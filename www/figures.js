// The paper's figures in the page: Figs. 1–5 run by the engine (the CLI's `shoal figures`, the same
// SVG), each shown with its caption and downloadable.
import { $, app, attempt } from './engine.js';
import { download } from './share.js';

function show() {
  let figs = [];
  if (!attempt(() => { figs = app.pg.figures(1); })) return;
  const box = $('figures');
  box.replaceChildren();
  for (const [name, caption, svg] of figs) {
    const fig = document.createElement('figure');
    const img = document.createElement('img');
    img.src = `data:image/svg+xml;charset=utf-8,${encodeURIComponent(svg)}`;
    img.alt = caption;
    img.dataset.file = name;
    const cap = document.createElement('figcaption');
    const get = document.createElement('button');
    get.type = 'button';
    get.textContent = `Download ${name}`;
    get.addEventListener('click', () => download(name, svg, 'image/svg+xml'));
    cap.append(caption, ' ', get);
    fig.append(img, cap);
    box.append(fig);
  }
}

export function wireFigures() {
  $('show-figures').addEventListener('click', show);
}
