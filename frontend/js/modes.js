// Modes view: mode table with verdicts, root locus in the s-plane, ζ/ω_n against the swept derivative,
// time response to a control doublet, uncertainty clouds, HTML report.
import { api, eng, showError } from "./api.js";
import { plotConfig, plotText } from "./plots.js";
import { getState, setState } from "./state.js";
import { $, cell, download, fill } from "./dom.js";
import { drawLocus, drawModes, FRAMES } from "./locus.js";
import { modeColour, modeWords } from "./style.js";
import { verdictTitle } from "./vocab.js";

const DERIVATIVES = ["Cm_q", "Cm_alphadot", "Cm_alpha", "CL_q", "CL_alphadot", "Cl_p", "Cn_r", "Cl_r", "Cn_p", "CY_p", "CY_r",
  "Cl_q", "Cn_q", "Cm_p", "Cm_r", "Cn_beta", "Cl_beta", "CY_beta", "CL_alpha"];
let ready = false;
let lastModes = null;
let lastLocus = null;
const CONTROL_WORDS = { de: "elevator δe", da: "aileron δa", dr: "rudder δr" };  // the columnar answer drawn, so a new frame preset redraws without asking again

function model() {
  if ($("m-source").value === "inline") {
    let inline;
    try { inline = JSON.parse($("m-json").value); } catch (e) { throw new Error(`the inline model is not valid JSON (${e.message})`, { cause: e }); }
    return { inline: inline.inline || inline };
  }
  const alpha = $("m-alpha").value;
  const sources = $("m-sources").value.split(",").map((s) => s.trim()).filter(Boolean);
  return { stored: { configuration: $("m-configuration").value, mass_case: $("m-mass").value || null,
    condition: { mach: Number($("m-mach").value), altitude: Number($("m-altitude").value) },
    motion: { alpha_deg: alpha === "" ? null : Number(alpha), load_factor: Number($("m-n").value || 1) },
    sources: sources.length ? sources : null, allow_missing: $("m-allow-missing").checked,
    extrapolate: $("m-extrapolate").value } };
}

function body(extra = {}) {
  // no class chosen yet: no verdicts rather than a class assumed for the vehicle (the note above the table asks)
  const criteria = $("m-class").value ? { vehicle_class: $("m-class").value, category: $("m-category").value } : null;
  return { ...model(), criteria, ...extra };
}

function fmt(x, digits = 4) { return eng(x, digits); }

// The swept range: what the user typed, or nothing, so the server derives it from the nominal value (one rule,
// app/dynamics/locus.py default_range); the answer's range is then shown as the inputs' placeholders.
function locusRange() {
  const lo = $("m-lo").value;
  const hi = $("m-hi").value;
  return lo !== "" && hi !== "" ? { range: [Number(lo), Number(hi)] } : {};
}

function saveState() {
  setState({ view: "modes", model: $("m-source").value, configuration: $("m-configuration").value, mass: $("m-mass").value,
    mach: $("m-mach").value, altitude: $("m-altitude").value, alpha: $("m-alpha").value, n: $("m-n").value,
    sources: $("m-sources").value, class: $("m-class").value, category: $("m-category").value,
    missing: $("m-allow-missing").checked ? "allow" : "", extrapolate: $("m-extrapolate").value === "nearest" ? "nearest" : "",
    frame: $("m-frame").value === "moving" ? "" : $("m-frame").value,
    derivative: $("m-derivative").value, lo: $("m-lo").value, hi: $("m-hi").value, steps: $("m-steps").value });
}

function renderTable(res) {
  const rows = res.modes.map((m) => {
    const verdicts = res.criteria.filter((v) => v.mode === m.name);
    // a requirement that could not be judged (no n/α, say) is neither a pass nor a fail: it does not colour the row
    const ok = verdicts.every((v) => v.passed || v.judged === false);
    const tr = document.createElement("tr");
    tr.className = verdicts.length ? (ok ? "pass" : "fail") : "";
    // an overdamped pair: both real roots with their time constants, and the pair's quadratic ζ and ω_n
    const lam = m.overdamped ? m.roots.map((r) => `${fmt(r.re)} (τ ${fmt(r.time_constant)} s)`).join(", ")
      : (m.eigenvalue.im ? `${fmt(m.eigenvalue.re)} ± ${fmt(m.eigenvalue.im)}j` : fmt(m.eigenvalue.re));
    const half = m.t_half != null ? fmt(m.t_half) : (m.t_double != null ? `T2 ${fmt(m.t_double)}` : "—");
    const name = (m.warnings.length ? "⚠ " : "") + modeWords(m.name) + (m.resembles ? ` (like ${modeWords(m.resembles)})` : "") + (m.overdamped ? " (overdamped)" : m.aperiodic ? " (aperiodic)" : "");
    if (m.warnings.length) { tr.classList.add("warn"); tr.title = m.warnings.join("; "); }
    // a real root has no damping ratio (its T½ or T2 says it); an overdamped pair has its quadratic's
    const zeta = m.eigenvalue.im || m.overdamped ? fmt(m.zeta, 3) : "—";
    [name, lam, fmt(m.wn), zeta, fmt(m.period), half, fmt(m.cycles_to_half, 3), Number(m.longitudinal_participation).toFixed(2)]
      .forEach((t, i) => tr.append(cell(t, i ? "num" : "")));
    const td = document.createElement("td");
    td.className = "verdict";
    verdicts.forEach((v) => {
      const b = document.createElement("span");
      b.className = `badge sentence ${v.passed ? "pass" : v.judged === false ? "unjudged" : "fail"}`;
      b.title = verdictTitle(v);  // "MIL-F-8785C phugoid damping ratio ζ (3.2.1.2). Level 1: ζ ≥ 0.04; …"
      b.textContent = v.sentence;  // "Level 1: ζ 0.205 ≥ 0.08, 3.3.1.1 (Table VI)", never a code name
      td.append(b);
    });
    tr.append(td);
    return tr;
  });
  $("m-table").tBodies[0].replaceChildren(...rows);
  renderWarnings(res);
}

// Assumed-zero and suspect stored derivatives are said above the mode table, not in a footnote: the answer's own
// warnings, then each mode that involves an assumed zero.
function renderWarnings(res) {
  const box = $("m-warnings");
  const ask = classNote();
  const items = [...(ask ? [ask] : []), ...res.warnings.filter((w) => w.startsWith("assumed zero") || w.startsWith("suspect value")),
    ...res.modes.filter((m) => m.warnings.length).map((m) => `${modeWords(m.name)}: ${m.warnings.join("; ")}`)];
  box.replaceChildren(...items.map((t) => { const li = document.createElement("li"); li.textContent = t; return li; }));
  box.hidden = items.length === 0;
}

// The plots of an earlier analysis (another vehicle, another condition) go when a new one starts: nothing on
// screen belongs to a model that is no longer the one shown.
function clearStudies() {
  for (const id of ["m-damping-plot", "m-response-plot"]) Plotly.purge(id);
  $("m-notes").replaceChildren();
  lastLocus = null;
}

// An error of the model in one sentence: the server's details that repeat its message are left out (api.js), and
// its advice to send extrapolate='nearest' becomes the control that does it.
function modelError(what, e) {
  const outside = /extrapolate/.test(e.message);
  const text = `${e.message.replace(/;? ?(use|ask for) extrapolate=\S+ to clamp(, or another condition)?/, "").replace(/[.\s]+$/, "")}.`;
  const missing = /lacks/.test(text) ? " Tick \"Allow missing derivatives\" to analyse with them assumed zero." : "";
  showError(`Could not ${what}: ${text}${missing}${outside ? " Choose another condition, or clamp to the stored data's edge"
    + " (\"Outside the stored data\" above, or the button below)." : ""}`);
  if (outside) {
    const btn = document.createElement("button");
    btn.type = "button"; btn.id = "m-clamp"; btn.textContent = "Clamp to the nearest stored values and analyse";
    btn.addEventListener("click", () => { $("m-extrapolate").value = "nearest"; analyse(); });
    $("m-warnings").replaceChildren(btn);
    $("m-warnings").hidden = false;
  }
}

async function analyse() {
  showError("");
  clearStudies();
  try {
    const res = await api("/api/v1/analysis/modes", { body: body() });
    lastModes = res;
    renderTable(res);
    await drawModes("m-locus-plot", res, $("m-frame").value, `Modes in the s-plane: ${plotText(cfgName())}`);
    $("m-notes").textContent = [res.assumed_zero.length ? `Assumed zero: ${res.assumed_zero.join(", ")}.` : "", ...res.warnings].join(" ");
    saveState();
    document.body.dataset.modesDrawn = String(Number(document.body.dataset.modesDrawn || 0) + 1);
  } catch (e) {
    $("m-table").tBodies[0].replaceChildren();
    $("m-warnings").hidden = true;
    Plotly.purge("m-locus-plot");
    lastModes = null;
    modelError("analyse the modes", e);
    document.body.dataset.modesFailed = String(Number(document.body.dataset.modesFailed || 0) + 1);
  }
}

function cfgName() {
  return $("m-source").value === "inline" ? "inline model" : ($("m-configuration").selectedOptions[0]?.textContent || "");
}

async function locus() {
  showError("");
  try {
    const d = $("m-derivative").value;
    // the compact answer: one array per branch and quantity, the mode names run-length encoded
    const res = await api("/api/v1/analysis/root-locus", { body: body({ derivative: d, ...locusRange(),
      steps: Number($("m-steps").value), format: "columnar" }) });
    $("m-lo").placeholder = eng(res.range[0]); $("m-hi").placeholder = eng(res.range[1]);
    lastLocus = res;
    await drawLocus("m-locus-plot", res, $("m-frame").value, lastModes && lastModes.criteria);
    const upper = res.branches.filter((b) => b.upper);
    const osc = upper.filter((b) => b.im.some((im) => Math.abs(im) > 1e-9))
      .filter((b, j, all) => all.findIndex((o) => o.mode === b.mode) === j);  // one ζ and one ω_n line per mode
    const damping = [
      // ζ only where the root is oscillatory: a real root has no damping ratio (the line breaks there, never ±1)
      ...osc.map((b) => ({ x: res.values, y: b.zeta.map((z, k) => (Math.abs(b.im[k]) > 1e-9 ? z : null)), mode: "lines",
        name: `ζ ${modeWords(b.mode)}`, line: { color: modeColour(b.mode) } })),
      ...osc.map((b) => ({ x: res.values, y: b.wn, mode: "lines", name: `ω_n ${modeWords(b.mode)}`,
        yaxis: "y2", line: { color: modeColour(b.mode), dash: "dot" } })),
    ];
    await Plotly.react("m-damping-plot", damping, { title: { text: plotText(`Damping ratio and frequency against ${d}`) },
      xaxis: { title: { text: plotText(`${d} [per rad]`) }, automargin: true },
      // each axis its own plain ticks (not synchronised to the other's), ζ shown whole from its least value
      yaxis: { title: { text: "ζ" }, rangemode: "tozero", tickmode: "auto", nticks: 6, automargin: true },
      yaxis2: { title: { text: "ω_n [rad/s]" }, overlaying: "y", side: "right", rangemode: "tozero", tickmode: "auto", nticks: 6,
        showgrid: false, automargin: true },
      margin: { t: 40 }, legend: { orientation: "h", y: -0.3 } }, plotConfig(`damping-${d}`));
    listNeutral(res);
    saveState();
    document.body.dataset.locusDrawn = String(Number(document.body.dataset.locusDrawn || 0) + 1);
  } catch (e) {
    modelError("draw the root locus", e);
  }
}

// the neutral points (where a mode's real part crosses zero, found by root finding on the server), one a line
function listNeutral(res) {
  const d = res.derivative;
  const box = $("m-notes");
  if (!res.neutral.length) { box.textContent = `No mode changes stability for ${d} in this range.`; return; }
  const head = document.createElement("strong");
  head.textContent = `Neutral points of ${d} (Re λ = 0, ✕ on the plot):`;
  const list = document.createElement("ul");
  list.id = "m-neutral";
  list.append(...res.neutral.map((c) => {
    const li = document.createElement("li");
    li.textContent = `${modeWords(c.mode)} ${c.direction} at ${d} = ${eng(c.value)} per rad.`;
    return li;
  }));
  box.replaceChildren(head, list);
}

async function reframe() {
  saveState();
  if (lastLocus) await drawLocus("m-locus-plot", lastLocus, $("m-frame").value, lastModes && lastModes.criteria);
  else if (lastModes) await drawModes("m-locus-plot", lastModes, $("m-frame").value, `Modes in the s-plane: ${plotText(cfgName())}`);
  document.body.dataset.framed = String(Number(document.body.dataset.framed || 0) + 1);
}

async function cloud() {
  showError("");
  try {
    const nominal = (lastModes || await api("/api/v1/analysis/modes", { body: body() })).derivatives_used;
    const sigma = Object.fromEntries(nominal.filter((u) => u.value !== 0).map((u) => [u.name, Math.abs(u.value) * 0.1]));
    const res = await api("/api/v1/analysis/uncertainty", { body: body({ samples: 2000, uncertainties: sigma, cloud_points: 400,
      format: "columnar" }) });
    const traces = res.modes.map((m) => ({ x: m.cloud_re, y: m.cloud_im, mode: "markers", name: `${modeWords(m.mode)} cloud`,
      marker: { size: 3, opacity: 0.4, color: modeColour(m.mode) } }));
    await Plotly.addTraces("m-locus-plot", traces);
    $("m-notes").textContent = res.modes.map((m) => `${modeWords(m.mode)}: ζ ${fmt(m.quantiles.zeta[0], 3)}–${fmt(m.quantiles.zeta[4], 3)} (5–95 %),`
      + ` P(unstable) ${fmt(m.p_unstable, 2)}`).join("; ") + " — each derivative ±10 % (1σ), independent.";
  } catch (e) {
    modelError("run the uncertainty analysis", e);
  }
}

async function response() {
  showError("");
  try {
    const ctl = $("m-control").value;
    const res = await api("/api/v1/analysis/response", { body: body({ input: { control: ctl, shape: "doublet", amplitude_deg: 1, width: 0.25 },
      duration: Number($("m-duration").value), dt: 0.005 }) });
    const deg = (a) => a.map((x) => (x * 180) / Math.PI);
    const show = ctl === "de" ? [["q", "q [deg/s]"], ["theta", "θ [deg]"]] : [["p", "p [deg/s]"], ["r", "r [deg/s]"], ["phi", "φ [deg]"]];
    const traces = [...show.map(([s, label]) => ({ x: res.t, y: deg(res.states[s]), mode: "lines", name: label })),
      { x: res.t, y: res.alpha_deg, mode: "lines", name: "Δα [deg]", line: { dash: "dot" } },
      { x: res.t, y: res.beta_deg, mode: "lines", name: "Δβ [deg]", line: { dash: "dot" } },
      { x: res.t, y: deg(res.controls[ctl]), mode: "lines", name: `${CONTROL_WORDS[ctl]} [deg]`, line: { color: "#aaa" } }];
    await Plotly.react("m-response-plot", traces, { title: { text: `Response to a 1° ${CONTROL_WORDS[ctl]} doublet<br><span style="font-size:11px">${plotText(cfgName())}</span>` },
      xaxis: { title: { text: "t [s]" } }, yaxis: { title: { text: "state [deg, deg/s]" }, automargin: true },
      margin: { t: 60 }, legend: { orientation: "h", y: -0.3 } }, plotConfig(`response-${ctl}`));
    if (res.warnings.length) $("m-notes").textContent = res.warnings.join(" ");
    document.body.dataset.responseDrawn = String(Number(document.body.dataset.responseDrawn || 0) + 1);
  } catch (e) {
    modelError("simulate the response", e);
  }
}

async function report() {
  showError("");
  try {
    const r = await api("/api/v1/analysis/report", { raw: true, body: body({ derivative: $("m-derivative").value,
      ...locusRange(), steps: 201 }) });
    download(await r.blob(), "stabdb-modes-report.html");
    document.body.dataset.reported = String(Number(document.body.dataset.reported || 0) + 1);
  } catch (e) {
    modelError("make the report", e);
  }
}

// MIL-F-8785C class per configuration: chosen once by the user and remembered in this browser; a missile (which
// the specification does not class) gets Class IV, high manoeuvrability, and says so; an airplane is asked.
let configurations = [];
const CLASS_KEY = (slug) => `stabdb-mil-class:${slug}`;

function classNote() {
  const c = configurations.find((x) => x.slug === $("m-configuration").value);
  if ($("m-source").value !== "stored" || !c) return "";
  if (!$("m-class").value) return `Choose the MIL-F-8785C class of ${c.name} to see the flying-qualities verdicts (asked once; `
    + "remembered in this browser).";
  if (c.vehicle_kind === "missile" && !localStorage.getItem(CLASS_KEY(c.slug))) return "Class IV (high manoeuvrability) taken "
    + "for a missile: MIL-F-8785C classes piloted airplanes only.";
  return "";
}

function pickClass(fromLink) {
  const c = configurations.find((x) => x.slug === $("m-configuration").value);
  const kept = c ? localStorage.getItem(CLASS_KEY(c.slug)) : null;
  $("m-class").value = fromLink || kept || (c && c.vehicle_kind === "missile" ? "IV" : "");
}

async function loadConfigurations(q) {
  configurations = await api("/api/v1/configurations");
  const withMass = configurations.filter((c) => c.mass_cases.length);
  fill($("m-configuration"), withMass.map((c) => ({ value: c.slug, label: c.name })), q.get("configuration"));
  const fillMass = () => {
    const c = withMass.find((x) => x.slug === $("m-configuration").value);
    fill($("m-mass"), (c ? c.mass_cases : []).map((m) => m.name), q.get("mass"));
  };
  fillMass();
  pickClass(q.get("class"));
  $("m-configuration").addEventListener("change", () => { fillMass(); pickClass(null); clearStudies(); });
  $("m-class").addEventListener("change", () => {
    if ($("m-class").value) localStorage.setItem(CLASS_KEY($("m-configuration").value), $("m-class").value);
    analyse();
  });
}

export async function showModes() {
  if (ready) return;
  ready = true;
  const q = getState();
  fill($("m-derivative"), DERIVATIVES, q.get("derivative") || "Cm_q");
  fill($("m-frame"), Object.entries(FRAMES).map(([value, label]) => ({ value, label })), q.get("frame") || "moving");
  $("m-json").value = JSON.stringify({ units: "si", mass: { mass: 1247, Ix: 1421, Iy: 4067, Iz: 4786, Ixz: 0 },
    reference: { S: 17.09, b: 10.18, c: 1.737 }, condition: { V: 53.6, rho: 1.225 }, motion: { alpha_deg: 0.6 },
    axes: "stability", coefficients: { CL: 0.41, CD: 0.05 }, derivatives: { CL_alpha: 4.44, CD_alpha: 0.33, Cm_alpha: -0.683,
      Cm_alphadot: -4.36, CL_q: 3.8, Cm_q: -9.96, CY_beta: -0.564, Cl_beta: -0.074, Cn_beta: 0.071, Cl_p: -0.41, Cn_p: -0.0575,
      Cl_r: 0.107, Cn_r: -0.125 } }, null, 1);
  for (const [id, key] of [["m-mach", "mach"], ["m-altitude", "altitude"], ["m-alpha", "alpha"], ["m-n", "n"], ["m-sources", "sources"],
    ["m-category", "category"], ["m-extrapolate", "extrapolate"], ["m-frame", "frame"], ["m-lo", "lo"], ["m-hi", "hi"], ["m-steps", "steps"], ["m-source", "model"]]) {
    if (q.get(key) != null) $(id).value = q.get(key);
  }
  $("m-allow-missing").checked = q.get("missing") === "allow";
  const toggle = () => { $("m-stored").hidden = $("m-source").value !== "stored"; $("m-inline").hidden = $("m-source").value === "stored"; };
  $("m-source").addEventListener("change", toggle);
  toggle();
  $("m-derivative").addEventListener("change", () => {  // a new derivative: the server's range again, unless typed
    $("m-lo").value = ""; $("m-hi").value = "";
    $("m-lo").placeholder = "server default"; $("m-hi").placeholder = "server default";
  });
  $("m-run").addEventListener("click", analyse);
  $("m-frame").addEventListener("change", reframe);
  $("m-locus").addEventListener("click", locus);
  $("m-cloud").addEventListener("click", cloud);
  $("m-response").addEventListener("click", response);
  $("m-report").addEventListener("click", report);
  try { await loadConfigurations(q); } catch (e) { showError(`Could not list configurations: ${e.message}`); return; }
  await analyse();
}
