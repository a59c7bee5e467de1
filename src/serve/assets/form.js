// wecstudy serve: the run form's settings, every key of a study file's [device], [sea],
// [control] and [simulation] that a single run reads (docs/study-file.md, docs/device.md,
// docs/predictive-latching.md), grouped and collapsible, each with its unit. The values shown
// are the study file's, else the defaults (from /api/defaults); an optional setting left
// empty says in its placeholder what is used instead.
"use strict";

// [name, label, unit, options]: options.sel (a select's [value, text] pairs), .empty (what
// an empty field means), .text (not a number), .sw (switches the fields shown).
const T = "device.pto.";
const G = "device.pto.generator.";
const FORM_GROUPS = [
  { legend: "Device", items: [
    ["device.hydro", "hydro source", "", { text: true, empty: "builtin or a file in the studies folder" }],
    ["device.mass_kg", "mass", "kg"],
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
      [T + "free_decay_s", "free-decay time constant τ", "s"],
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
    ["control.kind", "strategy", "", { sw: true, sel: [["none", "none"], ["linear_damping", "linear damping"], ["latch_threshold", "latching, threshold release"], ["latch_duration", "latching, fixed duration"], ["declutch_duration", "declutching, fixed duration (ideal PTO)"], ["latch_predictive", "latching, predictive (ideal PTO)"], ["latch_optimal", "latching bound, future known (ideal PTO)"]] }],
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

function formField([name, label, unit, o = {}]) {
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
    if (o.empty) el.placeholder = `empty: ${o.empty}`;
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
