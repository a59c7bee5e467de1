// wecstudy serve: the page script (no framework; uPlot for the time series).
// Run page: the form's fields are study-file paths (device.mass_kg, sea.height, …); the
// server reads them as `wecstudy simulate` reads a study file with --param settings.
// A link ?run=<fields>&run=<fields> runs each case in turn, keeping all but the last
// for comparison (the same as pressing "Keep for comparison" between runs).
"use strict";

const $ = (sel, root = document) => root.querySelector(sel);
const $$ = (sel, root = document) => Array.from(root.querySelectorAll(sel));

function fmt(v, digits = 4) {
  if (v === null || v === undefined) return "–";
  if (typeof v !== "number") return String(v);
  if (!isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e6 || a < 1e-3)) return v.toExponential(digits - 1);
  return v.toPrecision(digits).replace(/\.?0+$/, (m) => (m.includes(".") ? "" : m));
}

// ---------- run page ----------

function switchVisibility(form) {
  for (const div of $$("[data-when]", form)) {
    const [name, values] = div.dataset.when.split("=");
    const sel = form.elements[name];
    div.hidden = !(sel && values.split("|").includes(sel.value));
  }
}

function fillForm(form, fields) {
  for (const [name, value] of Object.entries(fields)) {
    if (LISTS[name]) { LISTS[name].fill(value); continue; }
    const el = form.elements[name];
    if (!el || el.type === "hidden") continue;
    // A file's word for "not set" shows as the empty field that says what is used instead.
    el.value = el.dataset.unset !== undefined && String(value) === el.dataset.unset ? "" : String(value);
  }
  switchVisibility(form);
}

// Empties the optional fields (not set), as a file that does not give them has them.
function clearOptional(form) {
  for (const el of $$("[data-optional]", form)) el.value = "";
  for (const w of Object.values(LISTS)) w.fill("");
}

// A link's settings that have no field on the form (simulation.max_step_s, …) are shown
// and sent as fields of their own, never dropped: the run is the link's.
function clearExtraFields(form) {
  const box = $("#extra-fields", form);
  for (const l of $$("label, .err", box)) l.remove();
  box.hidden = true;
}

function addExtraField(form, name, value) {
  const box = $("#extra-fields", form);
  const label = document.createElement("label");
  const code = document.createElement("code");
  code.textContent = name;
  const input = document.createElement("input");
  input.name = name;
  input.value = value;
  label.append(code, " ", input);
  const err = document.createElement("span");
  err.className = "err";
  err.dataset.errFor = name;
  box.append(label, err);
  box.hidden = false;
}

// A number as a study file writes it: digits, one point, an exponent. "2,26" is refused
// (not read as 226 or 2), and so is "abc", at the field.
const NUMBER = /^[+-]?((\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|inf)$/;

function numberError(v) {
  if (NUMBER.test(v)) return null;
  if (/^[+-]?\d*,\d+$/.test(v)) return `${v} is not a number: use a point for decimals (${v.replace(",", ".")})`;
  return `${v} is not a number`;
}

// Whether a field is shown: no group around it (of a kind not chosen) is hidden.
function shown(el) {
  for (let w = el.closest("[data-when]"); w; w = w.parentElement && w.parentElement.closest("[data-when]")) {
    if (w.hidden) return false;
  }
  return true;
}

// The form's fields (visible; an empty one only when optional, sent as "not set") and the
// errors of those that are not numbers or not lists.
function readForm(form) {
  const fields = {};
  const errors = [];
  for (const el of $$("input, select", form)) {
    if (!el.name || el.name === "label") continue;
    if (!shown(el)) continue;
    const v = el.value.trim();
    if (v === "") {
      if (el.dataset.optional !== undefined) fields[el.name] = el.dataset.unset || "";
      continue;
    }
    if (el.dataset.number !== undefined) {
      const e = numberError(v);
      if (e) { errors.push([el.name, e]); continue; }
    }
    fields[el.name] = v;
  }
  for (const [name, w] of Object.entries(LISTS)) {
    if (!shown(w.box)) continue;
    const [v, e] = w.read();
    if (e) errors.push([name, e]);
    else fields[name] = v;
  }
  return { fields, errors };
}

function formFields(form) {
  return readForm(form).fields;
}

function clearErrors(form) {
  for (const e of $$(".err", form)) e.textContent = "";
  for (const l of $$(".field-error", form)) l.classList.remove("field-error");
}

function showFieldError(form, field, message) {
  const span = field && $(`.err[data-err-for="${CSS.escape(field)}"]`, form);
  if (span && shown(span)) {
    span.textContent = message;
    span.closest("details")?.setAttribute("open", "");
    span.previousElementSibling?.classList.add("field-error");
    return true;
  }
  return false;
}

const SUMMARY = [
  ["mean_power_mech_w", "mean mechanical power", "kW", 1e-3],
  ["mean_power_elec_w", "mean electrical power", "kW", 1e-3],
  ["heave_amplitude_m", "heave amplitude", "m", 1],
  ["max_stroke_m", "max stroke", "m", 1],
  ["peak_velocity_m_per_s", "peak heave velocity", "m/s", 1],
  ["latched_fraction", "latched fraction", "%", 100],
  ["latches", "latches", "", 1],
  ["slack_fraction", "slack-wire fraction", "%", 100],
  ["retightenings", "wire retightenings", "", 1],
  ["max_wire_tension_n", "max wire tension", "kN", 1e-3],
  ["min_taut_tension_n", "least taut wire tension", "kN", 1e-3],
  ["freewheel_share", "generator energy drawn while the clutch is free", "%", 100],
  ["speed_limit_rad_s", "drivetrain speed limit", "rad/s", 1],
  ["time_at_speed_limit_s", "time at the speed limit (a flywheel held there)", "s", 1],
  ["curtailed_energy_j", "energy curtailed by the speed limit's brake", "MJ", 1e-6],
  ["curtailed_power_w", "curtailed power (not converted)", "kW", 1e-3],
  ["settled", "settled (the window's halves agree)", "", 1],
  ["power_halves_w", "mean mechanical power, first / second half", "kW", 1e-3],
  ["hydrostatics", "hydrostatics", "", 1],
  ["submerged_time_s", "time fully submerged", "s", 1],
  ["emerged_time_s", "time out of the water", "s", 1],
  ["reentry_speed_m_per_s", "fastest keel re-entry", "m/s", 1],
  ["threshold_m", "latching threshold", "m", 1],
  ["pto_damping_n_s_per_m", "PTO damping", "N·s/m", 1],
  ["natural_period_s", "heave natural period", "s", 1],
  ["energy_excitation_j", "W_exc", "J", 1],
  ["energy_stored_change_j", "ΔE stored", "J", 1],
  ["energy_radiation_j", "W_rad", "J", 1],
  ["energy_drag_j", "W_drag", "J", 1],
  ["energy_pto_j", "W_pto", "J", 1],
  ["energy_residual", "energy balance residual (of W_pto)", "", 1],
  ["status", "integration", "", 1],
  ["steps", "steps", "", 1],
  ["events", "events", "", 1],
];

const state = { current: null, pinned: [], abort: null };

function renderSummary() {
  const table = $("#summary");
  const runs = [state.current, ...state.pinned].filter(Boolean);
  if (!runs.length) { table.hidden = true; return; }
  let html = "<tr><th>quantity</th>" + runs.map((r) => `<th>${escapeHtml(r.label)}</th>`).join("") + "</tr>";
  for (const [key, label, unit, f] of SUMMARY) {
    if (runs.every((r) => r.summary[key] === null || r.summary[key] === undefined)) continue;
    html += `<tr><th>${label}${unit ? " (" + unit + ")" : ""}</th>`;
    runs.forEach((r, k) => {
      const v = r.summary[key];
      let shown = typeof v === "number" ? fmt(v * f, 5) : fmt(v);
      if (Array.isArray(v)) shown = v.map((x) => fmt(x * f, 5)).join(" / ");
      let cls = "";
      // A run that did not settle is flagged, not averaged silently.
      if (key === "settled" && typeof v === "boolean") {
        shown = v ? "yes" : "NO: the mean power is a transient's";
        if (!v) cls = ' class="flag"';
      }
      const id = k === 0 ? ` id="sum-${key}"` : "";
      const raw = typeof v === "number" || typeof v === "boolean" ? ` data-value="${v}"` : "";
      html += `<td${id}${raw}${cls}>${escapeHtml(shown)}</td>`;
    });
    html += "</tr>";
  }
  table.innerHTML = html;
  table.hidden = false;
}

// The settings each run reports as it read them (study-file paths), one column per run: what
// a link or the form asked for is there to be checked, not assumed.
function renderSettings() {
  const table = $("#settings");
  const runs = [state.current, ...state.pinned].filter(Boolean);
  const keys = [...new Set(runs.flatMap((r) => Object.keys(r.settings || {})))].sort();
  $("#settings-box").hidden = !keys.length;
  if (!keys.length) return;
  let html = "<tr><th>setting</th>" + runs.map((r) => `<th>${escapeHtml(r.label)}</th>`).join("") + "</tr>";
  for (const key of keys) {
    html += `<tr><th><code>${escapeHtml(key)}</code></th>`;
    runs.forEach((r, k) => {
      const v = (r.settings || {})[key];
      const id = k === 0 ? ` id="set-${escapeHtml(key)}"` : "";
      html += `<td${id}>${v === null || v === undefined ? "–" : escapeHtml(String(v))}</td>`;
    });
    html += "</tr>";
  }
  table.innerHTML = html;
}

function escapeHtml(s) {
  return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);
}

// Shades the latched intervals of the current run (and of the kept runs, lighter).
function latchPlugin(runs) {
  return {
    hooks: {
      drawClear: (u) => {
        const ctx = u.ctx;
        ctx.save();
        runs.forEach((r, k) => {
          ctx.fillStyle = k === 0 ? "rgba(255,140,0,0.18)" : "rgba(120,120,120,0.12)";
          for (const [a, b] of r.latched_intervals) {
            const x0 = u.valToPos(a, "x", true);
            const x1 = u.valToPos(b, "x", true);
            if (x1 < u.bbox.left || x0 > u.bbox.left + u.bbox.width) continue;
            const l = Math.max(x0, u.bbox.left);
            const w = Math.min(x1, u.bbox.left + u.bbox.width) - l;
            ctx.fillRect(l, u.bbox.top, w, u.bbox.height);
          }
        });
        ctx.restore();
      },
    },
  };
}

// With one run each series has its colour; with several, each run has its colour (the
// series of one plot told apart by their dashes), so that three runs are three colours.
const COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"];
const DASHES = [undefined, [7, 4], [2, 3], [10, 3, 2, 3]];

// One plot: `cols` are [series name, label, unit, scale] (the series' values × scale are
// in unit); each run a table of its own times, joined.
function plot(el, title, cols, runs, sync) {
  const avail = cols.filter(([c]) => runs.some((r) => r.series[c]));
  if (!avail.length) return null;
  const tables = runs.map((r) => [
    r.series.t,
    ...avail.map(([c, , , f]) => (r.series[c] ? r.series[c].map((v) => (v === null ? null : v * (f ?? 1))) : r.series.t.map(() => null))),
  ]);
  const data = tables.length === 1 ? tables[0] : uPlot.join(tables);
  const series = [{ label: "t (s)" }];
  const scales = { x: { time: false } };
  const axes = [{ label: "t (s)", labelSize: 18, size: 40 }];
  const units = [...new Set(avail.map(([, , u]) => u))];
  units.forEach((u, k) => {
    scales[u] = {};
    axes.push({ scale: u, label: u, side: k === 0 ? 3 : 1, grid: { show: k === 0 }, labelSize: 18, labelGap: 4, size: 64 });
  });
  runs.forEach((r, k) => {
    avail.forEach(([, label, unit], n) => {
      const many = runs.length > 1;
      series.push({
        label: many ? `${label} · ${r.label}` : label,
        scale: unit,
        stroke: COLOURS[(many ? k : n) % COLOURS.length],
        dash: many ? DASHES[n % DASHES.length] : undefined,
        width: k === 0 ? 1.6 : 1.3,
        value: (u, v) => (v === null ? "–" : fmt(v, 4)),
      });
    });
  });
  const div = document.createElement("div");
  div.className = "plot";
  div.dataset.title = title;
  el.appendChild(div);
  const width = Math.min(1150, el.clientWidth || 1100);
  return new uPlot({
    title, width, height: 240, series, scales, axes,
    cursor: { sync: { key: sync }, drag: { x: true, y: false } },
    plugins: [latchPlugin(runs)],
  }, data, div);
}

function renderPlots() {
  const el = $("#plots");
  el.innerHTML = "";
  window.wecstudyPlots = [];
  const runs = [state.current, ...state.pinned].filter(Boolean);
  if (!runs.length) return;
  const sync = "wecstudy";
  const add = (...a) => { const u = plot(el, ...a, runs, sync); if (u) window.wecstudyPlots.push(u); };
  add("Elevation η and heave (latched intervals shaded)", [["eta", "η", "m"], ["q_heave", "heave", "m"]]);
  add("Heave velocity", [["v_heave", "heave velocity", "m/s"]]);
  add("PTO force and power", [["f_pto_heave", "PTO force", "kN", 1e-3], ["p_pto", "PTO power (mechanical)", "kW", 1e-3], ["p_elec", "electrical power", "kW", 1e-3]]);
  add("Thesis PTO: oscillator and flywheel velocities", [["v_osc", "oscillator velocity", "m/s"], ["flywheel_up_rad_s", "flywheel up", "rad/s"], ["flywheel_down_rad_s", "flywheel down", "rad/s"]]);
  add("Thesis PTO: wire tension", [["wire_tension", "wire tension", "kN", 1e-3]]);
  addPlotExports();
}

function renderWarnings(body) {
  const ul = $("#warnings");
  const w = body ? body.warnings || [] : [];
  ul.innerHTML = w.map((m) => `<li>${escapeHtml(m)}</li>`).join("");
  ul.hidden = !w.length;
}

async function runCase(form, label) {
  clearErrors(form);
  const status = $("#status");
  status.className = "status";
  const { fields, errors } = readForm(form);
  if (errors.length) {
    for (const [f, m] of errors) showFieldError(form, f, m);
    status.className = "status error";
    status.textContent = "Fix the marked field: " + errors[0][1];
    document.body.dataset.state = "error";
    return false;
  }
  const t0 = performance.now();
  status.innerHTML = '<span class="spinner"></span> running…';
  const timer = setInterval(() => {
    status.innerHTML = `<span class="spinner"></span> running… ${((performance.now() - t0) / 1000).toFixed(0)} s`;
  }, 1000);
  $("#run").disabled = true;
  $("#cancel").disabled = false;
  document.body.dataset.state = "running";
  state.abort = new AbortController();
  try {
    const res = await fetch("/api/run", {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify({ fields, label }),
      signal: state.abort.signal,
    });
    const body = await res.json();
    if (!body.ok) {
      const placed = showFieldError(form, body.field, body.error);
      status.className = "status error";
      status.textContent = (placed ? "Fix the marked field: " : "The run failed: ") + body.error;
      document.body.dataset.state = "error";
      return false;
    }
    state.current = body;
    const sent = body.series.t ? body.series.t.length : 0;
    const cut = body.samples > sent ? ` Plotted: the envelope of ${body.samples} samples in ${sent} points; the downloads have them all.` : "";
    status.textContent = `Run ${body.id} finished in ${body.summary.wall_time_s.toFixed(2)} s (${body.summary.status}).${cut}`;
    if (body.warnings && body.warnings.length) status.className = "status warn";
    $("#downloads").innerHTML = `Series: <a href="/api/runs/${body.id}/series.csv">CSV</a> · <a href="/api/runs/${body.id}/series.parquet">Parquet</a>`;
    $("#pin").disabled = false;
    renderWarnings(body);
    renderSummary();
    renderSettings();
    renderPlots();
    document.body.dataset.state = "done";
    return true;
  } catch (e) {
    status.className = "status error";
    if (e.name === "AbortError") {
      status.textContent = `Cancelled after ${((performance.now() - t0) / 1000).toFixed(1)} s: the run was stopped on the server.`;
      document.body.dataset.state = "cancelled";
    } else {
      status.textContent = "The server did not answer: " + e;
      document.body.dataset.state = "error";
    }
    return false;
  } finally {
    clearInterval(timer);
    state.abort = null;
    $("#run").disabled = false;
    $("#cancel").disabled = true;
  }
}

// The form's case as a one-cell study file (the server writes it, as `wecstudy sweep` reads
// it): offered as a download, named by the run's label.
async function saveStudyFile(form) {
  clearErrors(form);
  const status = $("#status");
  const { fields, errors } = readForm(form);
  if (errors.length) {
    for (const [f, m] of errors) showFieldError(form, f, m);
    status.className = "status error";
    status.textContent = "Fix the marked field: " + errors[0][1];
    return;
  }
  const label = form.elements.label.value.trim() || describe(fields);
  const res = await fetch("/api/study-file", {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify({ fields, label }),
  });
  if (!res.ok) {
    const body = await res.json();
    const placed = showFieldError(form, body.field, body.error);
    status.className = "status error";
    status.textContent = (placed ? "Fix the marked field: " : "No study file: ") + body.error;
    return;
  }
  const name = (/filename="([^"]+)"/.exec(res.headers.get("Content-Disposition") || "") || [])[1] || "case.toml";
  const text = await res.text();
  const box = $("#study-file-box");
  if (box.dataset.url) URL.revokeObjectURL(box.dataset.url);
  const url = URL.createObjectURL(new Blob([text], { type: "text/plain" }));
  box.dataset.url = url;
  box.innerHTML = `Study file: <a id="study-file" download="${escapeHtml(name)}" href="${url}">${escapeHtml(name)}</a> (run it with <code>wecstudy sweep ${escapeHtml(name)}</code>)`;
  $("#study-file").click();
}

// "Load study file": the file's case fills the form (the server reads the text, as
// `wecstudy sweep` would, and touches no file); what the form cannot hold is said.
async function loadStudyFile(form, file) {
  clearErrors(form);
  const status = $("#status");
  if (file.size > 256 * 1024) {
    status.className = "status error";
    status.textContent = `${file.name}: ${file.size} bytes is too large for a study file (at most 256 KiB)`;
    return;
  }
  const text = await file.text();
  const res = await fetch("/api/load-study", {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify({ text, name: file.name }),
  });
  const body = await res.json();
  if (!body.ok) {
    status.className = "status error";
    status.textContent = "Not loaded: " + body.error;
    document.body.dataset.state = "error";
    return;
  }
  clearExtraFields(form);
  clearOptional(form);
  fillForm(form, body.fields);
  for (const [key, v] of Object.entries(body.fields)) if (!form.elements[key] && !LISTS[key]) addExtraField(form, key, v);
  form.elements.label.value = file.name.replace(/\.toml$/, "");
  status.className = body.notes.length ? "status warn" : "status";
  status.textContent = `Loaded ${file.name}: press Run.${body.notes.length ? " " + body.notes.join("; ") + "." : ""}`;
  document.body.dataset.state = "loaded";
}

function describe(fields) {
  return [fields["control.kind"], fields["sea.kind"] === "irregular" ? `Hs ${fields["sea.hs"]} Te ${fields["sea.te"]}` : `H ${fields["sea.height"]} T ${fields["sea.period"]}`].join(", ");
}

// The queue view: what runs on the server (from every page), what waits for a worker, what
// is done and kept for download, refreshed every second.
function renderQueue(q) {
  const li = (items, f) => items.map((r) => `<li>${f(r)}</li>`).join("") || "<li>–</li>";
  $("#queue-counts").textContent = `${q.running.length} running, ${q.waiting.length} waiting (at most ${q.workers} at once and ${q.queue} waiting), ${q.done.length} done`;
  $("#queue-running").innerHTML = li(q.running, (r) => `${escapeHtml(r.label)}: running ${r.for_s.toFixed(0)} s`);
  $("#queue-waiting").innerHTML = li(q.waiting, (r) => `${escapeHtml(r.label)}: waiting ${r.for_s.toFixed(0)} s`);
  $("#queue-done").innerHTML = li(q.done, (r) => `run ${r.id} ${escapeHtml(r.label)} (${r.run_s.toFixed(2)} s): <a href="/api/runs/${r.id}/series.csv">CSV</a> · <a href="/api/runs/${r.id}/series.parquet">Parquet</a>`);
}

function followQueue() {
  const poll = async () => {
    try {
      const res = await fetch("/api/runs");
      if (res.ok) renderQueue(await res.json());
    } catch (e) { /* the server is gone: keep the last view */ }
    setTimeout(poll, 1000);
  };
  poll();
}

async function initRunPage() {
  followQueue();
  const form = $("#case-form");
  buildForm(form);
  const res = await fetch("/api/defaults");
  const d = await res.json();
  const defaults = d.fields || {};
  fillForm(form, defaults);
  for (const s of $$("[data-switch]", form)) s.addEventListener("change", () => switchVisibility(form));
  form.addEventListener("submit", (ev) => {
    ev.preventDefault();
    const label = form.elements.label.value.trim() || describe(formFields(form));
    runCase(form, label);
  });
  $("#cancel").addEventListener("click", () => { if (state.abort) state.abort.abort(); });
  $("#save-study").addEventListener("click", () => saveStudyFile(form));
  $("#load-study").addEventListener("change", (ev) => {
    const f = ev.target.files && ev.target.files[0];
    if (f) loadStudyFile(form, f);
    ev.target.value = "";
  });
  $("#pin").addEventListener("click", () => {
    if (!state.current) return;
    state.pinned.unshift(state.current);
    state.current = null;
    $("#pin").disabled = true;
    $("#unpin").disabled = false;
    renderSummary();
    renderSettings();
    renderPlots();
  });
  $("#unpin").addEventListener("click", () => {
    state.pinned = [];
    $("#unpin").disabled = true;
    renderSummary();
    renderSettings();
    renderPlots();
  });
  // A link ?case=<fields> (a study's cell opened as a case) fills the form, to be run.
  const opened = new URLSearchParams(location.search).get("case");
  if (opened !== null) {
    const p = new URLSearchParams(opened);
    const fields = {};
    for (const [key, v] of p) if (key !== "label") fields[key] = v;
    clearExtraFields(form);
    clearOptional(form);
    fillForm(form, fields);
    for (const [key, v] of Object.entries(fields)) if (!form.elements[key] && !LISTS[key]) addExtraField(form, key, v);
    form.elements.label.value = p.get("label") || "";
    $("#status").textContent = `Opened ${p.get("label") || "a case"}: press Run.`;
    document.body.dataset.state = "opened";
  }
  const cases = new URLSearchParams(location.search).getAll("run");
  for (let k = 0; k < cases.length; k++) {
    fillForm(form, defaults);
    const p = new URLSearchParams(cases[k]);
    const fields = {};
    for (const [key, v] of p) if (key !== "label") fields[key] = v;
    clearExtraFields(form);
    fillForm(form, fields);
    for (const [key, v] of Object.entries(fields)) if (!form.elements[key] && !LISTS[key]) addExtraField(form, key, v);
    form.elements.label.value = p.get("label") || "";
    const label = p.get("label") || describe(formFields(form));
    const ok = await runCase(form, label);
    if (!ok) return;
    if (k + 1 < cases.length) $("#pin").click();
  }
}

// ---------- studies ----------

function initStudyPage() {
  const root = $("#study");
  const study = root.dataset.study;
  const detail = $("#cell-detail");
  root.addEventListener("click", async (ev) => {
    const cell = ev.target.closest(".cell");
    const svg = ev.target.closest("svg.heatmap");
    if (!cell || !svg || !svg.dataset.strategy) return;
    // A ratio or difference map's cell opens the records of its first strategy.
    const strategy = svg.dataset.quantity === "ratio" ? svg.dataset.strategy.split("_over_")[0]
      : svg.dataset.quantity === "power_difference_w" ? svg.dataset.strategy.split("_minus_")[0] : svg.dataset.strategy;
    const q = new URLSearchParams({ grid: svg.dataset.grid, strategy, i: cell.dataset.i, j: cell.dataset.j });
    // The address names the open cell, so a colleague given the link sees the same records.
    history.replaceState(null, "", `#cell=${[svg.dataset.quantity, svg.dataset.grid, svg.dataset.strategy, cell.dataset.i, cell.dataset.j].map(encodeURIComponent).join("/")}`);
    const res = await fetch(`/api/studies/${encodeURIComponent(study)}/cell?${q}`);
    const body = await res.json();
    const recs = body.records || [];
    let html = `<b>${escapeHtml(strategy)}</b>, grid ${escapeHtml(body.grid)}: ${recs.length} seed(s) <button type="button" id="cell-close">close</button> <span id="case-error" class="err"></span>`;
    html += "<table><tr><th>H/Hs (m)</th><th>T/Te (s)</th><th>Tp (s)</th><th>seed</th><th>status</th><th>evaluations</th><th>on bound</th><th>damping (N·s/m)</th><th>threshold (m)</th><th>duration (s)</th><th>horizon (s)</th><th>P mech (kW)</th><th>P elec (kW)</th><th>latched</th><th>Falnes limit (kW)</th><th>stroke bound (kW)</th><th>energy residual</th><th>message</th><th>run</th></tr>";
    for (const r of recs) {
      const seed = r.seed === null || r.seed === undefined ? "" : String(r.seed);
      html += `<tr class="${r.status}"><td>${r.hs_m}</td><td>${r.te_s}</td><td>${fmt(r.tp_s)}</td><td>${r.seed ?? "–"}</td><td>${r.status}</td><td>${r.evaluations}</td><td>${r.on_bound ?? "–"}</td><td>${fmt(r.damping_n_s_per_m)}</td><td>${fmt(r.latch_threshold_m)}</td><td>${fmt(r.latch_duration_s)}</td><td class="horizon">${fmt(r.horizon_s)}</td><td class="pmech">${r.mean_power_mech_w === null ? "–" : fmt(r.mean_power_mech_w / 1e3)}</td><td>${r.mean_power_elec_w === null ? "–" : fmt(r.mean_power_elec_w / 1e3)}</td><td>${r.latched_fraction === null ? "–" : fmt(100 * r.latched_fraction) + " %"}</td><td class="falnes">${r.radiation_limit_w == null ? "–" : fmt(r.radiation_limit_w / 1e3)}</td><td class="stroke">${r.stroke_limit_w == null ? "–" : fmt(r.stroke_limit_w / 1e3)}</td><td>${fmt(r.energy_residual)}</td><td>${escapeHtml(r.message)}</td><td><button type="button" class="open-case" data-seed="${seed}">open as a case</button></td></tr>`;
    }
    html += "</table>";
    // The sea state's share of the bound (the share matrix's value: seed means of both).
    if (body.share_of_bound !== null && body.share_of_bound !== undefined) {
      html += `<p id="cell-share">Share of the bound <b>${escapeHtml(body.bound ?? "")}</b> in this sea state: <span class="share" data-value="${body.share_of_bound}">${(100 * body.share_of_bound).toFixed(2)} %</span> (mean power over the seeds, against the bound's)</p>`;
    }
    detail.innerHTML = html;
    detail.hidden = false;
    // "Open this cell as a case": the cell's sea state, seed and strategy settings fill the
    // run form (the study's device and numerics with them), to be run there.
    for (const b of $$(".open-case", detail)) {
      b.addEventListener("click", async () => {
        const q2 = new URLSearchParams({ grid: svg.dataset.grid, strategy, i: cell.dataset.i, j: cell.dataset.j });
        if (b.dataset.seed) q2.set("seed", b.dataset.seed);
        const r2 = await fetch(`/api/studies/${encodeURIComponent(study)}/case?${q2}`);
        const c = await r2.json();
        if (!c.ok) { $("#case-error", detail).textContent = c.error; return; }
        const p = new URLSearchParams(c.fields);
        p.set("label", c.label);
        location.href = "/?" + new URLSearchParams({ case: p.toString() });
      });
    }
    if (ev.detail === 0 && detail.querySelector(".open-case")) detail.querySelector(".open-case").focus();
    $("#cell-close").addEventListener("click", () => {
      detail.hidden = true;
      cell.focus();
      history.replaceState(null, "", location.pathname + location.search);
    });
  });
  addMapExports(root);
  // The cells by keyboard: Tab reaches each, Enter or Space opens its records.
  for (const c of $$("svg.heatmap .cell", root)) {
    c.setAttribute("tabindex", "0");
    c.setAttribute("role", "button");
    const t = c.querySelector("title");
    if (t) c.setAttribute("aria-label", t.textContent);
    c.addEventListener("keydown", (ev) => {
      if (ev.key !== "Enter" && ev.key !== " ") return;
      ev.preventDefault();
      c.dispatchEvent(new MouseEvent("click", { bubbles: true, detail: 0 }));
    });
  }
  // A shared link (#cell=quantity/grid/strategy/i/j) opens its cell as a click on it would.
  const m = /^#cell=([^/]+)\/([^/]+)\/([^/]+)\/(\d+)\/(\d+)$/.exec(location.hash);
  if (m) {
    const [quantity, grid, strategy, i, j] = m.slice(1).map(decodeURIComponent);
    for (const svg of $$("svg.heatmap", root)) {
      if (svg.dataset.quantity !== quantity || svg.dataset.grid !== grid || svg.dataset.strategy !== strategy) continue;
      const cell = $(`.cell[data-i="${i}"][data-j="${j}"]`, svg);
      if (cell) cell.dispatchEvent(new MouseEvent("click", { bubbles: true }));
    }
  }
}

function showSweep(s) {
  const bar = $("#sweep-progress");
  const text = $("#sweep-text");
  const cancel = $("#sweep-cancel");
  if (s.state === "none") return;
  bar.hidden = false;
  document.body.dataset.sweep = s.state;
  if (s.state === "running") {
    bar.max = s.total; bar.value = s.done;
    text.textContent = `${s.study}: ${s.done} / ${s.total} cells`;
    cancel.disabled = false;
  } else {
    cancel.disabled = true;
    if (s.state === "finished") {
      bar.max = s.total; bar.value = s.done;
      const note = s.note ? `<p class="warn">${escapeHtml(s.note)}</p>` : "";
      text.innerHTML = `${escapeHtml(s.study)}: finished, ${s.done} / ${s.total} cells. <a href="/studies/${encodeURIComponent(s.study)}">Open the study</a>${note}<pre>${escapeHtml(s.message)}</pre>`;
    } else if (s.state === "cancelled") {
      bar.max = s.total; bar.value = s.done;
      text.textContent = `${s.study}: cancelled after ${s.done} of ${s.total} cells (kept for --resume).`;
    } else {
      text.innerHTML = `${escapeHtml(s.study)}: failed<pre>${escapeHtml(s.message)}</pre>`;
    }
  }
}

function followSweep() {
  const es = new EventSource("/api/sweep/events");
  es.addEventListener("progress", (ev) => {
    const s = JSON.parse(ev.data);
    showSweep(s);
    if (s.state !== "running") es.close();
  });
  es.onerror = () => es.close();
}

function initStudiesPage() {
  const form = $("#sweep-form");
  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    clearErrors(form);
    const res = await fetch("/api/sweep", {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify({ study: form.elements.study.value }),
    });
    const body = await res.json();
    if (!body.ok) {
      if (!showFieldError(form, body.field, body.error)) $("#sweep-text").textContent = body.error;
      return;
    }
    followSweep();
  });
  $("#sweep-cancel").addEventListener("click", async () => {
    const res = await fetch("/api/sweep/cancel", { method: "POST", headers: { "Content-Type": "application/json" }, body: "{}" });
    showSweep(await res.json());
  });
  followSweep();
}

// ---------- the thesis's figures ----------

// Draws the figures one after another (the server draws one at a time), each shown as its
// SVG with its headline and its files for download.
async function initFiguresPage() {
  for (const sec of $$("section.figure")) {
    const id = sec.dataset.id;
    const head = $(".headline", sec);
    head.textContent = "drawing…";
    let body;
    for (;;) {
      const res = await fetch(`/api/figures/${encodeURIComponent(id)}`);
      body = await res.json();
      if (res.status !== 503) break;
      await new Promise((r) => setTimeout(r, 1000));
    }
    if (!body.ok) {
      head.className = "headline status error";
      head.textContent = body.error;
      continue;
    }
    head.textContent = body.headline;
    const url = (f) => `/api/figures/${encodeURIComponent(id)}/${encodeURIComponent(f)}`;
    const svg = body.files.find((f) => f.endsWith(".svg"));
    if (svg) {
      const img = document.createElement("img");
      img.src = url(svg);
      img.alt = `Figure ${id}: ${$("h2", sec).textContent}`;
      const shownNow = new Promise((r) => { img.onload = r; img.onerror = r; });
      $(".fig-img", sec).append(img);
      // (A figure counts as drawn once its image is shown.)
      await shownNow;
    }
    $(".fig-files", sec).innerHTML = body.files
      .map((f) => `<a href="${url(f)}" download="${escapeHtml(f)}" data-kind="${escapeHtml(f.split(".").pop())}">${escapeHtml(f.split(".").pop().toUpperCase())}</a>`)
      .join(" · ");
    sec.dataset.drawn = "yes";
  }
  document.body.dataset.figures = "done";
}

const page = document.body.dataset.page;
if (page === "run") initRunPage();
else if (page === "study") initStudyPage();
else if (page === "studies") initStudiesPage();
else if (page === "figures") initFiguresPage();
