// lipsl explore: controls built from /api/options, state in the URL, live updates.
"use strict";

// Slider ranges of the options we know; any other option gets a range from its unit
// (so new inputs such as the lateral ones appear with sliders without a change here).
const HINTS = {
  v0: { min: -1.5, max: 1.5, step: 0.01 },
  x0: { min: -0.3, max: 0.3, step: 0.005 },
  swing_x0: { min: -0.5, max: 0.5, step: 0.01 },
  swing_v0: { min: -2, max: 2, step: 0.01 },
  vy0: { min: -1, max: 1, step: 0.01 },
  y0: { min: -0.3, max: 0.3, step: 0.005 },
  swing_y0: { min: -0.5, max: 0.5, step: 0.01 },
  swing_vy0: { min: -2, max: 2, step: 0.01 },
  min_step_width: { min: 0, max: 0.4, step: 0.005, initial: 0.05 },
  max_step_width: { min: 0.05, max: 1.2, step: 0.01, initial: 0.6 },
  capture_offset: { min: -0.2, max: 0.2, step: 0.005 },
  capture_offset_y: { min: -0.2, max: 0.2, step: 0.005 },
  cop_medial: { min: 0, max: 0.1, step: 0.005, initial: 0.02 },
  cop_lateral: { min: 0, max: 0.1, step: 0.005, initial: 0.04 },
  pull_force_y: { min: -300, max: 300, step: 1, initial: -40, together: ["pull_force", "pull_duration", "reaction_time"] },
  xcom_offset_y: { min: -0.1, max: 0.1, step: 0.001 },
  body_height: { min: 0.5, max: 2.2, step: 0.01 },
  pelvis_height: { min: 0.3, max: 1.5, step: 0.005 },
  body_mass: { min: 5, max: 150, step: 0.5 },
  foot_mass: { min: 0.1, max: 5, step: 0.005 },
  gravity: { min: 1, max: 25, step: 0.01 },
  min_duration: { min: 0.05, max: 1.0, step: 0.01 },
  max_duration: { min: 0.2, max: 2.0, step: 0.01 },
  max_step_length: { min: 0.1, max: 1.5, step: 0.01, initial: 0.6 },
  max_torque: { min: 1, max: 100, step: 0.5, initial: 20 },
  max_leg_length: { min: 0.8, max: 1.6, step: 0.005, initial: 1.125 },
  cop_front: { min: 0, max: 0.25, step: 0.005, initial: 0.1 },
  cop_back: { min: 0, max: 0.15, step: 0.005, initial: 0.05 },
  max_steps: { min: 1, max: 4, step: 1 },
  pull_force: { min: -300, max: 300, step: 1, initial: 80, together: ["pull_duration", "reaction_time"],
    replaces: ["v0", "x0", "swing_v0", "vy0", "y0", "swing_vy0"] },
  pull_duration: { min: 0.02, max: 1, step: 0.01, initial: 0.4, together: ["pull_force", "reaction_time"] },
  pull_onset: { min: 0, max: 0.5, step: 0.01 },
  reaction_time: { min: 0, max: 0.6, step: 0.01, initial: 0.15, together: ["pull_force", "pull_duration"] },
  step_time: { min: 0.05, max: 1.2, step: 0.01, initial: 0.2 },
  xcom_offset: { min: -0.2, max: 0.2, step: 0.005 },
  cop_reach: { min: 0, max: 0.2, step: 0.005 },
};
const UNIT_RANGES = {
  "m/s": { min: -1.5, max: 1.5, step: 0.01 }, m: { min: -1, max: 1, step: 0.005 },
  s: { min: 0, max: 2, step: 0.01 }, N: { min: -300, max: 300, step: 1 },
  kg: { min: 0, max: 150, step: 0.5 }, "N m": { min: 0, max: 100, step: 0.5 },
};
// Display titles of the parser's option groups (matched on the start of the title).
const GROUPS = [
  ["lift-off", "Push: state at lift-off", true],
  ["frontal plane", "Sideways: frontal plane at lift-off (y to the left)", true],
  ["walking steps", "Walking steps: offset from the capture point", false],
  ["body", "Body", true],
  ["swing", "Swing trajectory and touchdown", true],
  ["constraints", "Constraints", true],
  ["finite foot", "Finite foot (ankle strategy)", false],
  ["multi-step", "Multi-step recovery", false],
  ["waist pull", "Waist pull instead of a push", false],
  ["baselines", "Baselines (lipsl compare only)", false],
];
const FIELD_INFO = {
  step_duration: ["s", "optimal swing duration T*"],
  step_position: ["m", "landing point x*, from the stance foot"],
  step_length: ["m", "distance from the stance foot to the landing foot (gait analysis)"],
  cost: ["N\u00b2 m\u00b2 s", "swing actuation J = \u222b\u03c4\u00b2dt (all steps)"],
  peak_torque: ["N m", "largest |\u03c4| during the swing"],
  capture_point_at_touchdown: ["m", "capture point \u03be(T*) at touchdown"],
  feasible: ["", "a step meeting every constraint exists"],
  step_needed: ["", "false when the capture point is already on the stance foot"],
  active_constraints: ["", "constraints that bind at the optimum"],
  reason: ["", "why no step is needed, or why none is feasible"],
  warnings: ["", "a step no person could take: beyond the leg's reach, too long, legs crossing"],
  landing_offset: ["m", "landing point minus the capture point"],
  capture_region_min: ["m", "rear edge of the capture region"],
  capture_region_max: ["m", "front edge of the capture region"],
  swing_displacement: ["m", "landing point minus the swing foot's lift-off position"],
  step_position_y: ["m", "lateral landing point y*, + = to the left"],
  step_width: ["m", "lateral distance from the stance foot to the landing foot"],
  swing_displacement_y: ["m", "lateral landing point minus the swing foot's lift-off position"],
  capture_point_at_touchdown_y: ["m", "lateral capture point \u03be_y(T*)"],
  cost_x: ["N\u00b2 m\u00b2 s", "sagittal part \u222b\u03c4_x\u00b2dt of the cost"],
  cost_y: ["N\u00b2 m\u00b2 s", "frontal part \u222b\u03c4_y\u00b2dt of the cost"],
  landing_offset_y: ["m", "lateral landing point minus the capture point"],
  capture_region_min_y: ["m", "right edge of the capture region"],
  capture_region_max_y: ["m", "left edge of the capture region"],
};

const state = { options: null, controls: {}, values: {}, seq: 0, curves: null, comparison: null };
const $ = (id) => document.getElementById(id);

function groupInfo(title) {
  const t = (title || "").toLowerCase();
  for (const [prefix, name, open] of GROUPS) if (t.startsWith(prefix)) return { name, open };
  return { name: title || "Other inputs", open: true };
}

function rangeOf(opt) {
  return HINTS[opt.key] || UNIT_RANGES[opt.unit] || null;
}

// ---- controls ------------------------------------------------------------------------
function makeControl(opt, onChange) {
  const box = document.createElement("div");
  box.className = "control";
  box.title = opt.help;
  const id = "ctl-" + opt.key;
  const optional = opt.default === null && opt.kind !== "flag";
  const label = document.createElement("label");
  label.className = "name";
  label.htmlFor = id;
  label.innerHTML = `<span></span><span class="unit"></span>`;
  label.firstChild.textContent = opt.label || opt.key;
  label.lastChild.textContent = opt.unit ? `[${opt.unit}]` : opt.kind === "choice" ? "" : "";
  box.appendChild(label);
  const row = document.createElement("div");
  row.className = "row";
  box.appendChild(row);
  const ctl = { opt, box, optional, enabled: !optional };
  if (optional) {
    const on = document.createElement("input");
    on.type = "checkbox"; on.id = "on-" + opt.key;
    on.setAttribute("aria-label", "use " + opt.key);
    on.addEventListener("change", () => { setEnabled(opt.key, on.checked, true); onChange(); });
    row.appendChild(on);
    ctl.on = on;
  }
  if (opt.kind === "choice") {
    const sel = document.createElement("select");
    sel.id = id;
    for (const c of opt.choices) { const o = document.createElement("option"); o.value = o.textContent = c; sel.appendChild(o); }
    sel.addEventListener("change", onChange);
    row.appendChild(sel);
    ctl.input = sel;
  } else if (opt.kind === "flag") {
    const cb = document.createElement("input");
    cb.type = "checkbox"; cb.id = id;
    cb.addEventListener("change", onChange);
    row.appendChild(cb);
    ctl.input = cb;
  } else if (opt.kind === "numbers") {
    const tx = document.createElement("input");
    tx.type = "text"; tx.id = id; tx.placeholder = `${opt.nargs || ""} numbers, e.g. 1 5 100`;
    tx.addEventListener("change", onChange);
    row.appendChild(tx);
    ctl.input = tx;
    ctl.optional = false; ctl.enabled = true;
  } else {
    const r = rangeOf(opt);
    if (r) {
      const sl = document.createElement("input");
      sl.type = "range"; sl.id = id; sl.min = r.min; sl.max = r.max; sl.step = r.step;
      sl.addEventListener("input", () => { ctl.num.value = sl.value; onChange(); });
      row.appendChild(sl);
      ctl.slider = sl;
    }
    const num = document.createElement("input");
    num.type = "number"; num.step = opt.kind === "integer" ? 1 : "any";
    num.id = r ? "num-" + opt.key : id;
    num.setAttribute("aria-label", opt.key);
    num.addEventListener("change", () => { if (ctl.slider) ctl.slider.value = num.value; onChange(); });
    row.appendChild(num);
    ctl.num = num;
    ctl.input = num;
  }
  const note = document.createElement("div");
  note.className = "note";
  box.appendChild(note);
  ctl.note = note;
  return ctl;
}

function setValue(key, value) {
  const ctl = state.controls[key];
  if (!ctl) return;
  if (ctl.opt.kind === "flag") { ctl.input.checked = value === "1" || value === "true"; return; }
  ctl.input.value = value;
  if (ctl.slider) ctl.slider.value = value;
}

function setEnabled(key, on, fill) {
  const ctl = state.controls[key];
  if (!ctl || !ctl.optional) return;
  ctl.enabled = on;
  ctl.on.checked = on;
  ctl.box.classList.toggle("off", !on);
  if (on && fill && ctl.input.value === "") {
    const h = HINTS[key] || {};
    setValue(key, String(h.initial !== undefined ? h.initial : (rangeOf(ctl.opt) || { min: 0 }).min));
  }
  const h = HINTS[key] || {};
  if (fill) for (const other of h.together || []) if (state.controls[other] && state.controls[other].enabled !== on) setEnabled(other, on, true);
  if (fill && on) for (const g of document.querySelectorAll("details")) if (g.contains(ctl.box)) g.open = true;
}

function lockedKeys() {
  const out = new Set();
  for (const [key, h] of Object.entries(HINTS)) {
    const ctl = state.controls[key];
    if (ctl && ctl.enabled && h.replaces) for (const k of h.replaces) out.add(k);
  }
  return out;
}

function currentValue(ctl) {
  if (!ctl.enabled) return null;
  if (ctl.opt.kind === "flag") return ctl.input.checked ? "1" : null;
  const v = String(ctl.input.value).trim();
  return v === "" ? null : v;
}

// Non-default settings, in the parser's order: {key: string}.
function settings() {
  const out = {}, locked = lockedKeys();
  for (const [key, ctl] of Object.entries(state.controls)) {
    ctl.box.classList.toggle("locked", locked.has(key));
    ctl.note.textContent = locked.has(key) ? "given by the waist pull" : "";
    if (locked.has(key)) continue;
    const v = currentValue(ctl);
    if (v === null) continue;
    const d = ctl.opt.default;
    if (d !== null && typeof d !== "object" && String(d) === v) continue;
    if (typeof d === "number" && Number(v) === d) continue;
    out[key] = v;
  }
  return out;
}

function buildControls(options) {
  const host = $("control-groups");
  host.innerHTML = "";
  const predictKeys = new Set(options.predict.map((o) => o.key));
  const all = options.predict.concat(options.compare.filter((o) => !predictKeys.has(o.key)));
  state.compareKeys = new Set(options.compare.map((o) => o.key));
  state.predictKeys = predictKeys;
  const groups = new Map();
  for (const opt of all) {
    const g = groupInfo(opt.group);
    if (!groups.has(g.name)) {
      const el = g.open ? document.createElement("fieldset") : document.createElement("details");
      const head = document.createElement(g.open ? "legend" : "summary");
      head.textContent = g.name;
      el.appendChild(head);
      host.appendChild(el);
      groups.set(g.name, el);
    }
    const ctl = makeControl(opt, scheduleUpdate);
    state.controls[opt.key] = ctl;
    groups.get(g.name).appendChild(ctl.box);
  }
  resetControls();
}

function resetControls() {
  for (const [key, ctl] of Object.entries(state.controls)) {
    const d = ctl.opt.default;
    if (ctl.opt.kind === "flag") ctl.input.checked = false;
    else if (Array.isArray(d)) setValue(key, d.join(" "));
    else if (d !== null) setValue(key, String(d));
    else if (ctl.optional) { setValue(key, ""); setEnabled(key, false, false); }
    else setValue(key, "");
  }
}

function loadFromUrl() {
  const params = new URLSearchParams(location.search);
  for (const [key, value] of params) {
    if (!state.controls[key]) continue;
    if (state.controls[key].optional) setEnabled(key, true, false);
    setValue(key, value);
    for (const g of document.querySelectorAll("details")) if (g.contains(state.controls[key].box)) g.open = true;
  }
}

// ---- queries -------------------------------------------------------------------------
function toQuery(obj) {
  return new URLSearchParams(obj).toString();
}

function commandLine(name, obj) {
  const parts = [`lipsl ${name}`];
  for (const [k, v] of Object.entries(obj)) {
    const flag = state.controls[k].opt.flag;
    if (state.controls[k].opt.kind === "flag") parts.push(flag);
    else parts.push(`${flag} ${/^[\w.+-]+$/.test(v) ? v : JSON.stringify(v)}`);
  }
  return parts.join(" ");
}

function split(all) {
  const predict = {}, compare = {};
  for (const [k, v] of Object.entries(all)) {
    if (state.predictKeys.has(k)) predict[k] = v;
    if (state.compareKeys.has(k)) compare[k] = v;
  }
  return { predict, compare };
}

let timer = null;
function scheduleUpdate() {
  if (timer) return;
  timer = setTimeout(() => { timer = null; update(); }, 25);
}

async function getJson(url, signal) {
  const r = await fetch(url, { signal });
  const body = await r.json();
  if (!r.ok) throw new Error(body.error || `HTTP ${r.status}`);
  return body;
}

// The LIPSL row beside the baselines is this page's own prediction (first step of a plan).
function lipslRow(p) {
  const ok = p.step_needed && p.feasible;
  return { step_position: ok ? p.step_position : null, step_duration: ok ? p.step_duration : null,
    step_position_y: ok && p.step_position_y !== undefined ? p.step_position_y : (ok ? 0 : null),
    step_time: ok ? p.step_duration : null, feasible: p.feasible, step_needed: p.step_needed };
}

let inflight = null;
async function update() {
  const all = settings();
  const { predict, compare } = split(all);
  const seq = ++state.seq;
  const query = toQuery(all);
  history.replaceState(null, "", query ? "?" + query : location.pathname);
  $("command").firstChild.textContent = commandLine("predict", predict);
  $("download").href = "/api/predict?" + toQuery(predict);
  if (inflight) inflight.abort();
  const ctrl = new AbortController();
  inflight = ctrl;
  try {
    const curves = await getJson("/api/curves?" + toQuery(predict), ctrl.signal);
    const pulled = curves.prediction.liftoff_state;
    const cq = Object.assign({}, compare);
    if (pulled) { cq.v0 = String(pulled.v0); cq.x0 = String(pulled.x0); }
    $("command-compare").firstChild.textContent = commandLine("compare", cq);
    let comparison = null, note = "";
    try {
      comparison = await getJson("/api/compare?" + toQuery(cq), ctrl.signal);
    } catch (e) {
      if (e.name === "AbortError") throw e;
      note = "baselines: " + e.message;
    }
    if (seq !== state.seq) return;
    showDerived(curves.prediction.inputs || {});
    if (comparison) comparison.models.lipsl = lipslRow(curves.prediction);
    state.curves = curves; state.comparison = comparison;
    render(curves, comparison, note, Object.keys(predict).filter((k) => !state.compareKeys.has(k)), pulled);
    $("error").hidden = true;
    document.body.dataset.state = "ready";
    document.body.dataset.shownQuery = query;
  } catch (e) {
    if (e.name === "AbortError" || seq !== state.seq) return;
    $("error").textContent = e.message;
    $("error").hidden = false;
    document.body.dataset.state = "error";
    document.body.dataset.shownQuery = query;
  }
}

// A body value derived from the standing height or mass: its box keeps the default, the note
// under it says what the model used.
function showDerived(inputs) {
  for (const [key, rule] of Object.entries(inputs.derived || {})) {
    const ctl = state.controls[key];
    if (ctl && ctl.note) ctl.note.textContent = `used: ${fmtNumber(inputs[key])} = ${rule}`;
  }
}

function fmtNumber(v) {
  return typeof v === "number" ? String(Number(v.toPrecision(6))) : String(v);
}

// ---- rendering -----------------------------------------------------------------------
function show(id, value, text) {
  const el = $(id);
  el.textContent = text;
  el.dataset.value = value === null || value === undefined ? "" : String(value);
}

function render(curves, comparison, note, notCompared, pulled) {
  const p = curves.prediction;
  const ok = p.step_needed && p.feasible;
  show("out-duration", p.step_duration, ok ? p.step_duration.toFixed(4) : "\u2013");
  show("out-position", p.step_position, ok ? signed(p.step_position, 4) : "\u2013");
  const py = p.step_position_y === undefined ? 0 : p.step_position_y;
  show("out-position-y", ok ? py : null, ok ? signed(py, 4) : "\u2013");
  show("out-cost", p.cost, p.cost === null ? "\u2013" : p.cost.toPrecision(4));
  show("out-peak", p.peak_torque, p.peak_torque === null ? "\u2013" : p.peak_torque.toPrecision(4));
  const st = $("out-status");
  const n = p.n_steps || 1;
  if (!p.step_needed) st.innerHTML = `<span class="ok">no step needed</span>`;
  else if (!p.feasible) st.innerHTML = `<span class="bad">not capturable</span>`;
  else st.innerHTML = `<span class="ok">capturable in ${n} step${n > 1 ? "s" : ""}</span>`
    + (p.active_constraints.length ? `<br><span class="muted">binding: ${p.active_constraints.join(", ")}</span>` : "");
  state.view.draw(curves, comparison);
  state.top.draw(curves, comparison);
  const lateral = "swing_side" in p.inputs;
  $("top-caption").textContent = lateral
    ? `One duration serves both planes; the cost is J = J_x + J_y = ${p.cost_x === null ? "\u2013" : p.cost_x.toPrecision(4)} + ${p.cost_y === null ? "\u2013" : p.cost_y.toPrecision(4)} N\u00b2 m\u00b2 s. Triangles: the baselines' landing points.`
    : "No sideways input: every point lies on the line y = 0. Set vy0 or swing_y0 under Sideways for a 3D step.";
  $("card-lateral").hidden = !lateral;
  $("side-caption").textContent = (p.reason ? p.reason + ". " : "")
    + "Point feet on level ground; the pelvis moves at constant height z0 (LIPM, seed Eq. 8) and the swing foot follows the optimal torque (seed Eq. 3).";
  drawCostChart($("chart-cost"), curves);
  const c = curves.cost_curve;
  $("cost-caption").textContent = c.optimum
    ? `Minimum at T* = ${c.optimum.duration.toFixed(4)} s, J* = ${c.optimum.cost.toPrecision(4)} N\u00b2 m\u00b2 s.`
    : (n > 1 ? `One step cannot capture here; the ${n}-step plan is in the table and the animation.`
      : (p.step_needed ? "No duration in the range gives a feasible step." : "No step is needed: J = 0."));
  state.charts = [drawTorqueChart($("chart-torque"), curves), drawPositionChart($("chart-positions"), curves),
    lateral ? drawLateralChart($("chart-lateral"), curves) : null];
  drawBaselines($("chart-baselines"), comparison);
  const extra = notCompared.length ? `The baselines ignore ${notCompared.join(", ")} (point feet, one step); LIPSL's row is this case${n > 1 ? "'s first step" : ""}. ` : "";
  $("baseline-caption").textContent = note || (extra + (pulled ? "Baselines start from the pull's lift-off state. " : "")
    + "Filled: meets the limits. Baselines without timing use the assumed step time.");
  renderTable(p);
  state.anim.total = state.view.total;
  if (state.anim.t > state.anim.total) state.anim.t = 0;
  state.view.setTime(state.anim.t);
}

function cell(tr, text, cls) {
  const td = document.createElement("td");
  td.textContent = text;
  if (cls) td.className = cls;
  tr.appendChild(td);
}

function fmtValue(key, v) {
  if (v === null || v === undefined) return "none";
  if (typeof v === "number") return (Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0)) ? v.toExponential(4) : String(+v.toPrecision(6));
  if (Array.isArray(v) && key === "steps") {
    return v.map((s, i) => `${i + 1}: ${s.step_duration.toFixed(4)} s to ${signed(s.step_position, 4)}`
      + (s.step_position_y === undefined ? "" : `, ${signed(s.step_position_y, 4)}`)
      + ` m (J ${s.cost.toPrecision(4)})`).join("; ");
  }
  if (Array.isArray(v) && key === "warnings") return v.length ? v.join("\n") : "none";
  if (Array.isArray(v)) return v.length ? v.join(", ") : "none";
  if (typeof v === "object") return Object.entries(v).map(([k, x]) => `${k} = ${fmtValue(k, x)}`).join(", ");
  return String(v);
}

function renderTable(p) {
  const body = $("numbers").tBodies[0];
  body.innerHTML = "";
  for (const [key, v] of Object.entries(p)) {
    if (key === "inputs") continue;
    const tr = document.createElement("tr");
    const [unit, desc] = FIELD_INFO[key] || ["", ""];
    cell(tr, key, "key");
    const words = typeof v === "string" || key === "warnings";  // long text wraps
    cell(tr, fmtValue(key, v) + (unit && v !== null ? " " + unit : ""), words ? "num wrap" : "num");
    cell(tr, desc, "desc");
    tr.dataset.key = key;
    body.appendChild(tr);
  }
}

// ---- animation -----------------------------------------------------------------------
function startAnimation() {
  const a = state.anim;
  let last = null;
  function frame(now) {
    if (last !== null && a.playing && a.total > 0) {
      a.t += (now - last) / 1000 * Number($("anim-speed").value);
      if (a.t > a.total + 0.6) a.t = 0;
    }
    last = now;
    const t = Math.min(a.t, a.total);
    state.view.setTime(t);
    state.top.setTime(t);
    for (const c of state.charts || []) if (c) c.setCursor(a.total > 0 ? t : null);
    $("anim-clock").textContent = a.total > 0 ? `t = ${t.toFixed(3)} s of ${a.total.toFixed(3)} s` : "";
    if (a.playing) $("anim-time").value = a.total > 0 ? Math.round(t / a.total * 1000) : 0;
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
  $("play").addEventListener("click", () => { a.playing = !a.playing; $("play").textContent = a.playing ? "pause" : "play"; });
  $("anim-time").addEventListener("input", () => {
    a.playing = false; $("play").textContent = "play";
    a.t = Number($("anim-time").value) / 1000 * a.total;
  });
}

async function init() {
  state.view = new SideView($("side-view"));
  state.top = new TopView($("top-view"));
  state.anim = { t: 0, total: 0, playing: !matchMedia("(prefers-reduced-motion: reduce)").matches };
  $("play").textContent = state.anim.playing ? "pause" : "play";
  try {
    state.options = (await getJson("/api/options")).commands;
  } catch (e) {
    $("error").textContent = "cannot load the inputs: " + e.message;
    $("error").hidden = false;
    return;
  }
  buildControls(state.options);
  loadFromUrl();
  $("reset").addEventListener("click", () => { resetControls(); update(); });
  $("copy-link").addEventListener("click", async () => {
    try { await navigator.clipboard.writeText(location.href); $("copy-link").textContent = "link copied"; }
    catch (e) { $("copy-link").textContent = "copy the address bar"; }
    setTimeout(() => { $("copy-link").textContent = "copy link to this case"; }, 1500);
  });
  startAnimation();
  await update();
}

init();
