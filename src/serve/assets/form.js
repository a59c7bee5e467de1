// wecstudy serve: the run form's settings, every key of a study file's [device], [sea],
// [control] and [simulation] that a single run reads (docs/study-file.md, docs/device.md,
// docs/predictive-latching.md), grouped and collapsible, each with its unit. The values shown
// are the study file's, else the defaults (from /api/defaults); an optional setting left
// empty says in its placeholder what is used instead.
"use strict";

// [name, label, unit, options]: options.sel (a select's [value, text] pairs), .empty (what
// an empty field means: the setting is then not set), .text (not a number), .sw (switches
// the fields shown), .unset (the word a file uses for "not set", sent for the field left
// empty), .list (a list entered as the user thinks of it: "dofs" ticked, "points" one (z, r)
// per line, "pair" a low and a high end; written as the study file's TOML list).
const T = "device.pto.";
const G = "device.pto.generator.";
const FORM_GROUPS = [
  { legend: "Device", items: [
    ["device.hydro", "hydro source", "", { text: true, empty: "builtin or a file in the studies folder" }],
    ["device.mass_kg", "mass", "kg"],
    ["device.dofs", "degrees of freedom", "", { list: "dofs" }],
    ["device.hydrostatics", "hydrostatics", "", { sel: [["linear", "linear (−C33 q, BEM excitation)"], ["nonlinear", "nonlinear (wetted hull, Froude–Krylov)"]] }],
    ["device.pto.kind", "PTO", "", { sw: true, sel: [["ideal", "ideal damper + latch"], ["thesis", "thesis PTO (wire, oscillator, flywheels)"]] }],
    { when: "device.pto.kind=ideal", items: [
      [T + "damping_n_s_per_m", "damping", "N·s/m"],
      [T + "stiffness_n_per_m", "stiffness", "N/m"],
    ] },
    { when: "device.pto.kind=thesis", details: "thesis PTO: oscillator and gas spring", items: [
      [T + "m_osc_kg", "oscillator mass", "kg"],
      [T + "friction_n_s_per_m", "oscillator friction µ", "N·s/m"],
      [T + "d_cyl_m", "cylinder bore", "m"],
      [T + "l_stroke_m", "stroke to equilibrium", "m"],
      [T + "v0_lower_m3", "lower reservoir volume", "m³"],
      [T + "v0_upper_m3", "upper reservoir volume", "m³"],
      [T + "p_lower_eq_pa", "lower charge pressure", "Pa"],
      [T + "gamma", "gas ratio of specific heats γ", "–"],
    ] },
    { when: "device.pto.kind=thesis", details: "thesis PTO: drivetrain and generators", items: [
      [T + "r_pin_m", "pinion radius", "m"],
      [T + "gear_ratio", "gear ratio", "–"],
      [T + "j_fw_kgm2", "flywheel inertia", "kg·m²"],
      [T + "flywheels", "flywheels", "", { sel: [["true", "engaged"], ["false", "off"]] }],
      [G + "rated_power_w", "generator rated power", "W"],
      [G + "rated_speed_rad_s", "generator rated speed", "rad/s"],
      [G + "exponent", "power-curve exponent n", "–"],
      [G + "efficiency", "generator efficiency", "–"],
      [G + "max_speed_rad_s", "maximum speed (brake)", "rad/s", { empty: "2 × rated speed; inf: no limit" }],
      [G + "max_torque_nm", "maximum torque", "N·m", { empty: "the rated torque P/ω" }],
      [T + "pfrac_up", "controller share Pfrac, up", "–"],
      [T + "pfrac_down", "controller share Pfrac, down", "–"],
      [T + "free_decay_s", "free-decay time constant τ", "s", { unset: "none", empty: "not set: the fixed shares Pfrac of the curve" }],
    ] },
    { when: "device.pto.kind=thesis", details: "thesis PTO: wire", items: [
      [T + "wire", "wire", "", { sel: [["slack", "slack (may go slack)"], ["always_taut", "always taut"]] }],
      [T + "depth_m", "anchor depth", "m", { empty: "the data's, else 50" }],
      [T + "attach_depth_m", "attachment below the reference point", "m"],
    ] },
    { details: "hydrodynamic data: body, heading, constants", items: [
      ["device.body", "body of a multi-body file", "", { text: true, empty: "the file's only body" }],
      ["device.heading_deg", "wave heading", "°"],
      ["device.rho", "water density", "kg/m³", { empty: "the data's" }],
      ["device.g", "gravity", "m/s²", { empty: "the data's" }],
      ["device.ulen_m", "WAMIT length scale ULEN", "m", { empty: "the files'" }],
      ["device.depth_m", "water depth of the data", "m", { empty: "the files'" }],
      ["device.pitch_inertia_kg_m2", "pitch inertia", "kg·m²", { empty: "the data's mass matrix" }],
    ] },
    { details: "hull and drag", items: [
      ["device.draft_m", "draft", "m"],
      ["device.freeboard_m", "freeboard", "m"],
      ["device.reference_depth_m", "reference point below the waterline", "m"],
      ["device.hull.profile", "hull profile, (z, r) from the keel to the top, one point a line", "m", { list: "points", empty: "the built-in hull (hemisphere r 4 m under a cylinder to 3 m)" }],
      ["device.drag.cd.heave", "drag coefficient C_D, heave", "–"],
      ["device.drag.area_m2.heave", "drag area, heave", "m²", { empty: "the waterplane area" }],
      ["device.drag.cd.surge", "drag coefficient C_D, surge", "–"],
      ["device.drag.area_m2.surge", "drag area, surge", "m²", { empty: "half the waterplane area" }],
    ] },
    { details: "radiation", items: [
      ["device.radiation.method", "method", "", { sel: [["state_space", "state space (fitted)"], ["convolution", "direct convolution"]] }],
      ["device.radiation.order", "states per pair", "", { text: true, empty: "auto" }],
      ["device.radiation.r2_target", "fit R² target", "–"],
      ["device.radiation.power_tolerance", "fit check: power tolerance", "–"],
      ["device.radiation.check_band_rad_s", "fit check: band", "rad/s", { list: "pair", empty: "the sea state's" }],
      ["device.radiation.omega_max_rad_s", "highest frequency fitted", "rad/s", { empty: "all the data" }],
      ["device.radiation.convolution_dt_s", "convolution step", "s"],
      ["device.radiation.convolution_memory_s", "convolution memory", "s"],
    ] },
  ] },
  { legend: "Sea", items: [
    ["sea.kind", "waves", "", { sw: true, sel: [["regular", "regular"], ["irregular", "irregular"]] }],
    { when: "sea.kind=regular", items: [
      ["sea.height", "H", "m"],
      ["sea.period", "T", "s"],
    ] },
    { when: "sea.kind=irregular", items: [
      ["sea.hs", "Hs", "m"],
      ["sea.te", "Te", "s"],
      ["sea.spectrum.shape", "spectrum", "", { sw: true, sel: [["jonswap", "JONSWAP"], ["pierson_moskowitz", "Pierson–Moskowitz"]] }],
      { when: "sea.spectrum.shape=jonswap", items: [
        ["sea.spectrum.gamma", "γ", "–"],
        ["sea.spectrum.sigma_low", "σ below the peak", "–"],
        ["sea.spectrum.sigma_high", "σ above the peak", "–"],
      ] },
      ["simulation.seed", "seed", "", { int: true }],
      ["simulation.wave_components", "wave components", "", { int: true, empty: "enough not to repeat" }],
    ] },
  ] },
  { legend: "Control", items: [
    ["control.kind", "strategy", "", { sw: true, sel: [["none", "none"], ["linear_damping", "linear damping"], ["latch_threshold", "latching, threshold release"], ["latch_duration", "latching, fixed duration"], ["declutch_duration", "declutching, fixed duration (ideal PTO)"], ["latch_predictive", "latching, predictive"], ["latch_optimal", "latching bound, future known"]] }],
    { when: "control.kind=latch_threshold", items: [
      ["control.threshold_m", "threshold", "m", { empty: "the rule's" }],
      ["control.rule", "rule", "", { sel: [["thesis", "thesis [2.60]"], ["timing", "timing"]] }],
    ] },
    { when: "control.kind=latch_duration|declutch_duration", items: [["control.duration_s", "hold", "s"]] },
    { when: "control.kind=latch_predictive", items: [
      ["control.predictor", "predictor", "", { sel: [["ar", "AR, refitted at every latch"], ["kalman", "Kalman on the AR model"], ["perfect", "perfect (the true future)"]] }],
      ["control.order", "AR order", "", { int: true, empty: "12, on samples T/12 apart" }],
      ["control.window_s", "AR fitting window", "s", { empty: "30 T" }],
    ] },
    { when: "control.kind=latch_predictive|latch_optimal", items: [["control.horizon_s", "horizon", "s", { empty: "T (predictive), 2 T (bound)" }]] },
    { when: "control.kind=latch_optimal", items: [["control.steps_per_period", "planning steps per period", "", { empty: "64" }]] },
    { when: "control.kind=linear_damping|latch_threshold|latch_duration|declutch_duration|latch_predictive|latch_optimal", items: [
      ["control.damping_n_s_per_m", "damping", "N·s/m", { empty: "the PTO's" }],
    ] },
  ] },
  { legend: "Numerics", items: [
    ["simulation.duration_s", "duration (≤ 20000)", "s"],
    ["simulation.ramp_s", "ramp", "s"],
    ["simulation.transient_s", "transient (averages start)", "s"],
    ["simulation.output_dt_s", "output step", "s"],
    ["simulation.rtol", "rtol", "–"],
    ["simulation.atol", "atol", "–"],
    { details: "step limits", items: [
      ["simulation.max_step_s", "largest step", "s", { empty: "none" }],
      ["simulation.max_steps", "step budget", "", { int: true }],
    ] },
  ] },
];

// The list fields by name: each reads itself ([TOML text or "" for not set, error]) and
// fills itself from a study file's TOML list.
const LISTS = {};

// A study file's list (TOML, which for these lists is JSON) as an array, else null.
function parseList(v) {
  if (Array.isArray(v)) return v;
  try { const a = JSON.parse(String(v)); return Array.isArray(a) ? a : null; } catch (e) { return null; }
}

const DOFS = ["surge", "heave", "pitch"];

function listField(name, label, unit, o) {
  const frag = document.createDocumentFragment();
  const err = document.createElement("span");
  err.className = "err";
  err.dataset.errFor = name;
  const u = unit ? ` (${unit})` : "";
  let box, w;
  if (o.list === "dofs") {
    box = document.createElement("span");
    box.className = "list-field";
    box.setAttribute("role", "group");
    box.setAttribute("aria-label", label);
    box.append(`${label} `);
    const boxes = DOFS.map((d) => {
      const l = document.createElement("label");
      const c = document.createElement("input");
      c.type = "checkbox";
      c.value = d;
      c.dataset.listOf = name;
      l.append(c, ` ${d} `);
      box.append(l);
      return c;
    });
    w = {
      read: () => {
        const on = boxes.filter((c) => c.checked).map((c) => c.value);
        if (!on.includes("heave")) return [null, "heave must be modelled (the PTO acts in heave): tick it"];
        return [JSON.stringify(on).replace(/,/g, ", "), null];
      },
      fill: (v) => {
        const a = parseList(v) || [];
        for (const c of boxes) c.checked = a.includes(c.value);
      },
    };
  } else if (o.list === "points") {
    box = document.createElement("label");
    box.append(`${label}${u} `);
    const ta = document.createElement("textarea");
    ta.name = name;
    ta.rows = 4;
    ta.cols = 24;
    ta.placeholder = `empty: ${o.empty}`;
    box.append(ta);
    w = {
      read: () => {
        const lines = ta.value.split("\n").map((l) => l.trim()).filter((l) => l !== "");
        if (!lines.length) return ["", null];
        const pts = [];
        for (const [k, l] of lines.entries()) {
          const xs = l.split(/\s*[,;\s]\s*/);
          if (xs.length !== 2 || xs.some((x) => !NUMBER.test(x))) return [null, `line ${k + 1}: \`${l}\` is not two numbers z r (m)`];
          pts.push(`[${xs.map(Number).join(", ")}]`);
        }
        if (pts.length < 3) return [null, `${pts.length} point(s): a hull needs at least 3, from the keel on the axis to the top on the axis`];
        return [`[${pts.join(", ")}]`, null];
      },
      fill: (v) => {
        const a = parseList(v);
        ta.value = a ? a.map((p) => p.join(" ")).join("\n") : "";
      },
    };
  } else {
    box = document.createElement("span");
    box.className = "list-field";
    box.setAttribute("role", "group");
    box.setAttribute("aria-label", label);
    box.append(`${label}${u} `);
    const ends = ["low", "high"].map((end) => {
      const l = document.createElement("label");
      const i = document.createElement("input");
      i.inputMode = "decimal";
      i.size = 6;
      i.dataset.listOf = name;
      i.placeholder = end === "low" ? `empty: ${o.empty}` : "";
      l.append(`${end} `, i, " ");
      box.append(l);
      return i;
    });
    w = {
      read: () => {
        const [lo, hi] = ends.map((i) => i.value.trim());
        if (lo === "" && hi === "") return ["", null];
        if (lo === "" || hi === "") return [null, "give both ends of the band, or neither"];
        for (const x of [lo, hi]) { const e = numberError(x); if (e) return [null, e]; }
        if (!(Number(hi) > Number(lo))) return [null, `[${lo}, ${hi}]: the high end must be above the low one`];
        return [`[${Number(lo)}, ${Number(hi)}]`, null];
      },
      fill: (v) => {
        const a = parseList(v);
        ends.forEach((i, k) => { i.value = a && a.length === 2 ? String(a[k]) : ""; });
      },
    };
  }
  w.box = box;
  LISTS[name] = w;
  frag.append(box, err);
  return frag;
}

function formField([name, label, unit, o = {}]) {
  if (o.list) return listField(name, label, unit, o);
  const frag = document.createDocumentFragment();
  const l = document.createElement("label");
  l.append(`${label}${unit && unit !== "–" ? ` (${unit})` : ""} `);
  let el;
  if (o.sel) {
    el = document.createElement("select");
    for (const [v, text] of o.sel) {
      const opt = document.createElement("option");
      opt.value = v;
      opt.textContent = text;
      el.append(opt);
    }
    if (o.sw) el.dataset.switch = "";
  } else {
    el = document.createElement("input");
    el.inputMode = o.int ? "numeric" : o.text ? "text" : "decimal";
    if (!o.text) el.dataset.number = "";
    if (o.empty) {
      el.placeholder = `empty: ${o.empty}`;
      el.dataset.optional = "";
    }
    if (o.unset) el.dataset.unset = o.unset;
  }
  el.name = name;
  l.append(el);
  const err = document.createElement("span");
  err.className = "err";
  err.dataset.errFor = name;
  frag.append(l, err);
  return frag;
}

function formItems(parent, items) {
  for (const it of items) {
    if (Array.isArray(it)) { parent.append(formField(it)); continue; }
    let box = parent;
    if (it.when) {
      box = document.createElement("div");
      box.dataset.when = it.when;
      parent.append(box);
    }
    if (it.details) {
      const d = document.createElement("details");
      const s = document.createElement("summary");
      s.textContent = it.details;
      d.append(s);
      box.append(d);
      box = d;
    }
    formItems(box, it.items);
  }
}

// Builds the form's fieldsets before the "From the link" one.
function buildForm(form) {
  const before = form.querySelector("#extra-fields");
  for (const g of FORM_GROUPS) {
    const fs = document.createElement("fieldset");
    const lg = document.createElement("legend");
    lg.textContent = g.legend;
    fs.append(lg);
    formItems(fs, g.items);
    form.insertBefore(fs, before);
  }
}
