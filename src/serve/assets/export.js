// wecstudy serve: every plot exported as PNG and SVG. A time-series plot (uPlot, drawn on a
// canvas) is written out as SVG from its data, scales and series — one polyline per series,
// its colour and dashes, axes with their ticks and units, the legend — and as PNG from its
// canvas with the title and legend drawn in; a heat map (already SVG) as itself and as PNG.
"use strict";

function slug(s) {
  return String(s).toLowerCase().replace(/[^a-z0-9]+/g, "_").replace(/^_+|_+$/g, "") || "plot";
}

function xmlEsc(s) {
  return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);
}

function download(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 60000);
}

// Round tick values over [lo, hi] (about n of them).
function ticks(lo, hi, n = 6) {
  if (!(isFinite(lo) && isFinite(hi)) || hi <= lo) return [lo];
  const raw = (hi - lo) / n;
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw) || raw;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

function seriesColour(u, i) {
  const s = u.series[i];
  const c = typeof s.stroke === "function" ? s.stroke(u, i) : s.stroke;
  return typeof c === "string" ? c : "#000";
}

// A uPlot plot as an SVG document (text).
function plotSvg(u, title) {
  const W = 900, H = 360, L = 70, R = 70, Tp = 36, B = 44;
  const pw = W - L - R, ph = H - Tp - B;
  const xs = u.scales.x;
  const X = (v) => L + ((v - xs.min) / (xs.max - xs.min)) * pw;
  const axes = u.axes.slice(1).filter((a) => u.scales[a.scale]);
  let body = `<rect x="${L}" y="${Tp}" width="${pw}" height="${ph}" fill="none" stroke="#888"/>`;
  for (const t of ticks(xs.min, xs.max)) {
    body += `<line x1="${X(t).toFixed(1)}" y1="${Tp + ph}" x2="${X(t).toFixed(1)}" y2="${Tp + ph + 4}" stroke="#444"/><text x="${X(t).toFixed(1)}" y="${Tp + ph + 16}" text-anchor="middle" font-size="11">${fmt(t, 4)}</text>`;
  }
  body += `<text x="${L + pw / 2}" y="${H - 6}" text-anchor="middle" font-size="12">t (s)</text>`;
  axes.forEach((a, k) => {
    const sc = u.scales[a.scale];
    const Y = (v) => Tp + ph - ((v - sc.min) / (sc.max - sc.min)) * ph;
    const x0 = k === 0 ? L : L + pw;
    const dir = k === 0 ? -1 : 1;
    for (const t of ticks(sc.min, sc.max, 5)) {
      body += `<line x1="${x0}" y1="${Y(t).toFixed(1)}" x2="${x0 + 4 * dir}" y2="${Y(t).toFixed(1)}" stroke="#444"/><text x="${x0 + 7 * dir}" y="${(Y(t) + 4).toFixed(1)}" text-anchor="${k === 0 ? "end" : "start"}" font-size="11">${fmt(t, 4)}</text>`;
    }
    const ax = k === 0 ? 14 : W - 10;
    body += `<text x="${ax}" y="${Tp + ph / 2}" text-anchor="middle" font-size="12" transform="rotate(-90 ${ax} ${Tp + ph / 2})">${xmlEsc(a.label || a.scale)}</text>`;
  });
  let legend = "";
  let lx = L;
  u.series.forEach((s, i) => {
    if (i === 0 || s.show === false) return;
    const sc = u.scales[s.scale];
    const Y = (v) => Tp + ph - ((v - sc.min) / (sc.max - sc.min)) * ph;
    const col = seriesColour(u, i);
    const dash = s.dash ? ` stroke-dasharray="${s.dash.join(" ")}"` : "";
    // Runs of values between gaps, each a polyline.
    const lines = [];
    let pts = [];
    const x = u.data[0], y = u.data[i];
    for (let n = 0; n < x.length; n++) {
      const v = y[n];
      if (v === null || v === undefined || !isFinite(v) || x[n] < xs.min || x[n] > xs.max) {
        if (pts.length) { lines.push(pts); pts = []; }
        continue;
      }
      pts.push(`${X(x[n]).toFixed(2)},${Y(v).toFixed(2)}`);
    }
    if (pts.length) lines.push(pts);
    body += `<g class="series" data-label="${xmlEsc(s.label)}" data-unit="${xmlEsc(s.scale)}"><title>${xmlEsc(s.label)}</title>${lines.map((p) => `<polyline fill="none" stroke="${col}" stroke-width="1.3"${dash} points="${p.join(" ")}"/>`).join("")}</g>`;
    legend += `<line x1="${lx}" y1="${Tp - 10}" x2="${lx + 18}" y2="${Tp - 10}" stroke="${col}" stroke-width="2"${dash}/><text x="${lx + 22}" y="${Tp - 6}" font-size="11">${xmlEsc(s.label)}</text>`;
    lx += 30 + 6.2 * String(s.label).length;
  });
  return `<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="sans-serif">` +
    `<rect width="${W}" height="${H}" fill="#fff"/><text x="${W / 2}" y="14" text-anchor="middle" font-size="14" font-weight="bold">${xmlEsc(title)}</text>${legend}${body}</svg>\n`;
}

// A uPlot plot as a PNG: its canvas under its title, the legend below.
function plotPng(u, title) {
  const src = u.ctx.canvas;
  const labels = u.series.slice(1).filter((s) => s.show !== false).map((s, k) => [s.label, seriesColour(u, k + 1)]);
  const c = document.createElement("canvas");
  c.width = src.width;
  c.height = src.height + 40 + 20 * labels.length;
  const ctx = c.getContext("2d");
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, c.width, c.height);
  ctx.fillStyle = "#222";
  ctx.font = "bold 16px sans-serif";
  ctx.fillText(title, 10, 24);
  ctx.drawImage(src, 0, 32);
  ctx.font = "13px sans-serif";
  labels.forEach(([l, col], k) => {
    const y = src.height + 52 + 20 * k;
    ctx.fillStyle = col;
    ctx.fillRect(10, y - 9, 24, 4);
    ctx.fillStyle = "#222";
    ctx.fillText(l, 40, y);
  });
  return new Promise((ok) => c.toBlob(ok, "image/png"));
}

// An inline SVG (a heat map) as a PNG, drawn at twice its size.
function svgPng(svg) {
  const text = new XMLSerializer().serializeToString(svg);
  const w = svg.viewBox.baseVal && svg.viewBox.baseVal.width ? svg.viewBox.baseVal.width : svg.getBoundingClientRect().width;
  const h = svg.viewBox.baseVal && svg.viewBox.baseVal.height ? svg.viewBox.baseVal.height : svg.getBoundingClientRect().height;
  return new Promise((ok, fail) => {
    const img = new Image();
    img.onload = () => {
      const c = document.createElement("canvas");
      c.width = Math.round(2 * w);
      c.height = Math.round(2 * h);
      const ctx = c.getContext("2d");
      ctx.fillStyle = "#fff";
      ctx.fillRect(0, 0, c.width, c.height);
      ctx.drawImage(img, 0, 0, c.width, c.height);
      c.toBlob(ok, "image/png");
    };
    img.onerror = fail;
    img.src = "data:image/svg+xml;charset=utf-8," + encodeURIComponent(text);
  });
}

function exportButtons(what, onPng, onSvg) {
  const bar = document.createElement("div");
  bar.className = "export";
  for (const [kind, f] of [["PNG", onPng], ["SVG", onSvg]]) {
    const b = document.createElement("button");
    b.type = "button";
    b.className = `export-${kind.toLowerCase()}`;
    b.textContent = kind;
    b.setAttribute("aria-label", `Download ${what} as ${kind}`);
    b.addEventListener("click", f);
    bar.append(b);
  }
  return bar;
}

// Export buttons under every time-series plot (window.wecstudyPlots).
function addPlotExports() {
  for (const u of window.wecstudyPlots || []) {
    const div = u.root.parentElement;
    const title = div.dataset.title || "plot";
    div.append(exportButtons(`“${title}”`,
      async () => download(await plotPng(u, title), `${slug(title)}.png`),
      () => download(new Blob([plotSvg(u, title)], { type: "image/svg+xml" }), `${slug(title)}.svg`)));
  }
}

// Export buttons under every heat map of a study page.
function addMapExports(root) {
  for (const svg of root.querySelectorAll("svg.heatmap")) {
    const name = [svg.dataset.quantity, svg.dataset.grid, svg.dataset.strategy].filter(Boolean).join("_");
    const fig = svg.closest("figure") || svg.parentElement;
    fig.append(exportButtons(`the ${name.replace(/_/g, " ")} map`,
      async () => download(await svgPng(svg), `${slug(name)}.png`),
      () => {
        const text = '<?xml version="1.0" encoding="UTF-8"?>\n' + new XMLSerializer().serializeToString(svg);
        download(new Blob([text], { type: "image/svg+xml" }), `${slug(name)}.svg`);
      }));
  }
}
