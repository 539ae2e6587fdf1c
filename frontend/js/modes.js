// Modes view: mode table with verdicts, root locus in the s-plane, ζ/ω_n against the swept derivative,
// time response to a control doublet, uncertainty clouds, HTML report.
import { api, eng, showError } from "./api.js";
import { plotConfig, plotText } from "./plots.js";
import { getState, setState } from "./state.js";
import { $, cell, download, fill } from "./dom.js";

export const MODE_COLOUR = { short_period: "#1f77b4", phugoid: "#17becf", dutch_roll: "#d62728", roll: "#2ca02c",
  spiral: "#9467bd", roll_spiral: "#8c564b", coupled: "#7f7f7f" };
const DERIVATIVES = ["Cm_q", "Cm_alphadot", "Cm_alpha", "CL_q", "CL_alphadot", "Cl_p", "Cn_r", "Cl_r", "Cn_p", "CY_p", "CY_r",
  "Cl_q", "Cn_q", "Cm_p", "Cm_r", "Cn_beta", "Cl_beta", "CY_beta", "CL_alpha"];
let ready = false;
let lastModes = null;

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
    sources: sources.length ? sources : null, allow_missing: $("m-allow-missing").checked } };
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
    missing: $("m-allow-missing").checked ? "allow" : "",
    derivative: $("m-derivative").value, lo: $("m-lo").value, hi: $("m-hi").value, steps: $("m-steps").value });
}

function renderTable(res) {
  const rows = res.modes.map((m) => {
    const verdicts = res.criteria.filter((v) => v.mode === m.name);
    const ok = verdicts.every((v) => v.passed);
    const tr = document.createElement("tr");
    tr.className = verdicts.length ? (ok ? "pass" : "fail") : "";
    // an overdamped pair: both real roots with their time constants, and the pair's quadratic ζ and ω_n
    const lam = m.overdamped ? m.roots.map((r) => `${fmt(r.re)} (τ ${fmt(r.time_constant)} s)`).join(", ")
      : (m.eigenvalue.im ? `${fmt(m.eigenvalue.re)} ± ${fmt(m.eigenvalue.im)}j` : fmt(m.eigenvalue.re));
    const half = m.t_half != null ? fmt(m.t_half) : (m.t_double != null ? `T2 ${fmt(m.t_double)}` : "—");
    const name = (m.warnings.length ? "⚠ " : "") + m.name + (m.resembles ? ` (~${m.resembles})` : "") + (m.overdamped ? " (overdamped)" : m.aperiodic ? " (aperiodic)" : "");
    if (m.warnings.length) { tr.classList.add("warn"); tr.title = m.warnings.join("; "); }
    // a real root has no damping ratio (its T½ or T2 says it); an overdamped pair has its quadratic's
    const zeta = m.eigenvalue.im || m.overdamped ? fmt(m.zeta, 3) : "—";
    [name, lam, fmt(m.wn), zeta, fmt(m.period), half, fmt(m.cycles_to_half, 3), Number(m.longitudinal_participation).toFixed(2)]
      .forEach((t, i) => tr.append(cell(t, i ? "num" : "")));
    const td = document.createElement("td");
    td.className = "verdict";
    verdicts.forEach((v) => {
      const b = document.createElement("span");
      b.className = `badge sentence ${v.passed ? "pass" : "fail"}`;
      b.title = `${v.criterion} (${v.paragraph}): ${v.limits}`;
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
    ...res.modes.filter((m) => m.warnings.length).map((m) => `${m.name}: ${m.warnings.join("; ")}`)];
  box.replaceChildren(...items.map((t) => { const li = document.createElement("li"); li.textContent = t; return li; }));
  box.hidden = items.length === 0;
}

function niceStep(x) {
  const p = 10 ** Math.floor(Math.log10(x));
  return [1, 2, 5, 10].map((m) => m * p).find((v) => x / v <= 4) || 10 * p;
}

function zetaLines(extent, res) {
  // the s-plane grid: labelled constant-ζ rays in both half-planes and constant-ω_n circles (left half)
  const out = [];
  const r = extent * 1.5;
  for (const z of [0.1, 0.2, 0.35, 0.5, 0.7, 0.9]) {
    const s = Math.sin(Math.acos(z));
    out.push({ x: [-r * z, 0, -r * z], y: [r * s, 0, -r * s], mode: "lines+text", name: `ζ = ${z}`,
      text: [[0.1, 0.35, 0.7].includes(z) ? `ζ ${z}` : "", "", ""],
      textposition: "top left", textfont: { size: 10, color: "#888" }, line: { color: "#ccc", width: 1, dash: "dot" },
      hoverinfo: "name", showlegend: false });
  }
  const step = niceStep(extent);
  for (let w = step; w <= r; w += step) {
    const th = Array.from({ length: 61 }, (_, i) => Math.PI / 2 + (i * Math.PI) / 60);
    out.push({ x: th.map((t) => w * Math.cos(t)), y: th.map((t) => w * Math.sin(t)), mode: "lines", name: `ω_n = ${w}`,
      line: { color: "#e4e4e4", width: 1 }, hoverinfo: "name", showlegend: false });
  }
  // MIL-F-8785C Level 1 dutch-roll boundaries for the chosen class/category, drawn faintly: ζ and ζω_n minima
  const dr = res ? res.criteria.filter((v) => v.mode === "dutch_roll") : [];
  const zmin = dr.find((v) => v.quantity === "zeta");
  const zwmin = dr.find((v) => v.quantity === "zeta_wn");
  const lim = (v) => (v ? Number((v.limits.match(/L1: \D*([\d.]+)/) || [])[1]) : NaN);
  if (!Number.isNaN(lim(zmin))) {
    const th = Math.acos(lim(zmin));
    out.push({ x: [0, -extent * 1.5 * lim(zmin)], y: [0, extent * 1.5 * Math.sin(th)], mode: "lines", name: `MIL-F-8785C L1 ζ ≥ ${lim(zmin)}`,
      line: { color: "#f4a582", width: 1 }, hoverinfo: "name" });
  }
  if (!Number.isNaN(lim(zwmin))) {
    out.push({ x: [-lim(zwmin), -lim(zwmin)], y: [0, extent * 1.5], mode: "lines", name: `MIL-F-8785C L1 ζω_n ≥ ${lim(zwmin)}`,
      line: { color: "#92c5de", width: 1 }, hoverinfo: "name" });
  }
  return out;
}

async function analyse() {
  showError("");
  try {
    const res = await api("/api/v1/analysis/modes", { body: body() });
    lastModes = res;
    renderTable(res);
    const extent = Math.max(1, ...res.eigenvalues.map((z) => Math.abs(z.im)), ...res.eigenvalues.map((z) => Math.abs(z.re)));
    const markers = res.modes.map((m) => ({ mode: "markers", ...(m.overdamped
      ? { x: m.roots.map((r) => r.re), y: m.roots.map(() => 0) }  // both roots of an overdamped pair
      : { x: [m.eigenvalue.re, m.eigenvalue.re], y: [m.eigenvalue.im, -m.eigenvalue.im] }),
      name: m.name, marker: { size: 11, color: MODE_COLOUR[m.name], line: { width: 1, color: "#000" } } }));
    await Plotly.react("m-locus-plot", [...zetaLines(extent, res), ...markers], sPlaneLayout("Modes"), plotConfig("modes"));
    $("m-notes").textContent = [res.assumed_zero.length ? `Assumed zero: ${res.assumed_zero.join(", ")}.` : "", ...res.warnings].join(" ");
    saveState();
    document.body.dataset.modesDrawn = String(Number(document.body.dataset.modesDrawn || 0) + 1);
  } catch (e) {
    $("m-table").tBodies[0].replaceChildren();
    $("m-warnings").hidden = true;
    Plotly.purge("m-locus-plot");
    const missing = /lacks/.test(e.message) ? " Tick \"Allow missing derivatives\" to analyse with them assumed zero." : "";
    showError(`Could not analyse the modes: ${e.message}${missing}`);
  }
}

function sPlaneLayout(title) {
  // equal aspect: a constant-ζ ray is drawn at its true angle; the legend sits right of the axes, clear of both titles
  return { title: { text: title, y: 0.97, font: { size: 13 } }, xaxis: { title: { text: "σ [1/s]" }, zeroline: true },
    yaxis: { title: { text: "ω [rad/s]" }, scaleanchor: "x", scaleratio: 1 },
    // the legend to the right of the axes: below them it met the σ axis title whatever its offset
    margin: { t: 60, r: 10 }, legend: { orientation: "v", x: 1.02, xanchor: "left", y: 1, font: { size: 10 } }, hovermode: "closest" };
}


async function locus() {
  showError("");
  try {
    const d = $("m-derivative").value;
    // the compact answer: one array per branch and quantity, the mode names run-length encoded
    const res = await api("/api/v1/analysis/root-locus", { body: body({ derivative: d, ...locusRange(),
      steps: Number($("m-steps").value), format: "columnar" }) });
    $("m-lo").placeholder = eng(res.range[0]); $("m-hi").placeholder = eng(res.range[1]);
    const expand = (runs) => runs.flatMap(([name, count]) => Array(count).fill(name));
    const upper = res.branches.filter((b) => b.upper);
    const traces = res.branches.map((b) => {
      const modes = expand(b.modes);
      return { x: b.re, y: b.im, mode: "lines", name: `${b.mode} branch`, legendgroup: b.mode, showlegend: b.upper,
        line: { color: MODE_COLOUR[b.mode] || "#444", width: 2 },
        customdata: res.values.map((v, k) => [v, modes[k], b.zeta[k], b.wn[k]]),
        hovertemplate: `${plotText(d)} = %{customdata[0]:.4g}<br>%{customdata[1]}<br>σ %{x:.4g}, ω %{y:.4g}<br>ζ %{customdata[2]:.3f}, ω_n %{customdata[3]:.4g}<extra></extra>` };
    });
    const nominal = { x: res.nominal.roots.map((r) => r.re), y: res.nominal.roots.map((r) => r.im), mode: "markers", name: "nominal",
      marker: { size: 11, color: res.nominal.roots.map((r) => MODE_COLOUR[r.mode] || "#444"), line: { width: 1, color: "#000" } },
      customdata: res.nominal.roots.map((r) => r.mode), hovertemplate: "nominal %{customdata}<extra></extra>" };
    const neutral = { x: res.neutral.map((c) => c.re), y: res.neutral.map((c) => c.im), mode: "markers", name: "neutral stability",
      marker: { symbol: "x", size: 13, color: "#000" }, customdata: res.neutral.map((c) => [c.value, c.mode]),
      hovertemplate: `${plotText(d)} = %{customdata[0]:.6g}: %{customdata[1]} neutral<extra></extra>` };
    const extent = Math.max(1, ...upper.flatMap((b) => b.re.map((re, k) => Math.max(Math.abs(b.im[k]), Math.abs(re)))));
    await Plotly.react("m-locus-plot", [...zetaLines(extent, lastModes), ...traces, nominal, neutral],
      sPlaneLayout(`Root locus, ${plotText(d)}<br>${eng(res.range[0])} to ${eng(res.range[1])} per rad (nominal ${eng(res.nominal.value)})`),
      plotConfig(`locus-${d}`));
    const osc = upper.filter((b) => b.im.some((im) => Math.abs(im) > 1e-9));
    const damping = [
      // ζ only where the root is oscillatory: a real root has no damping ratio (the line breaks there, never ±1)
      ...osc.map((b) => ({ x: res.values, y: b.zeta.map((z, k) => (Math.abs(b.im[k]) > 1e-9 ? z : null)), mode: "lines",
        name: `ζ ${b.mode}`, line: { color: MODE_COLOUR[b.mode] } })),
      ...osc.map((b) => ({ x: res.values, y: b.wn, mode: "lines", name: `ω_n ${b.mode}`,
        yaxis: "y2", line: { color: MODE_COLOUR[b.mode], dash: "dot" } })),
    ];
    await Plotly.react("m-damping-plot", damping, { title: { text: "Damping ratio and frequency" }, xaxis: { title: { text: plotText(`${d} [per rad]`) } },
      // each axis its own plain ticks (not synchronised to the other's), ζ shown whole from its least value
      yaxis: { title: { text: "ζ" }, rangemode: "tozero", tickmode: "auto", nticks: 6 },
      yaxis2: { title: { text: "ω_n [rad/s]" }, overlaying: "y", side: "right", rangemode: "tozero", tickmode: "auto", nticks: 6,
        showgrid: false },
      margin: { t: 40 }, legend: { orientation: "h", y: -0.3 } }, plotConfig(`damping-${d}`));
    $("m-notes").textContent = res.neutral.length
      ? res.neutral.map((c) => `${c.mode} ${c.direction} at ${d} = ${eng(c.value)} per rad.`).join(" ")
      : `No mode changes stability for ${d} in this range.`;
    saveState();
    document.body.dataset.locusDrawn = String(Number(document.body.dataset.locusDrawn || 0) + 1);
  } catch (e) {
    showError(`Could not draw the root locus: ${e.message}`);
  }
}

async function cloud() {
  showError("");
  try {
    const nominal = (lastModes || await api("/api/v1/analysis/modes", { body: body() })).derivatives_used;
    const sigma = Object.fromEntries(nominal.filter((u) => u.value !== 0).map((u) => [u.name, Math.abs(u.value) * 0.1]));
    const res = await api("/api/v1/analysis/uncertainty", { body: body({ samples: 2000, uncertainties: sigma, cloud_points: 400,
      format: "columnar" }) });
    const traces = res.modes.map((m) => ({ x: m.cloud_re, y: m.cloud_im, mode: "markers", name: `${m.mode} cloud`,
      marker: { size: 3, opacity: 0.4, color: MODE_COLOUR[m.mode] } }));
    await Plotly.addTraces("m-locus-plot", traces);
    $("m-notes").textContent = res.modes.map((m) => `${m.mode}: ζ ${fmt(m.quantiles.zeta[0], 3)}–${fmt(m.quantiles.zeta[4], 3)} (5–95 %),`
      + ` P(unstable) ${fmt(m.p_unstable, 2)}`).join("; ") + " — each derivative ±10 % (1σ), independent.";
  } catch (e) {
    showError(`Could not run the uncertainty analysis: ${e.message}`);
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
      { x: res.t, y: deg(res.controls[ctl]), mode: "lines", name: `${ctl} [deg]`, line: { color: "#aaa" } }];
    await Plotly.react("m-response-plot", traces, { title: { text: `Response to a 1° ${ctl} doublet` }, xaxis: { title: { text: "t [s]" } },
      margin: { t: 40 }, legend: { orientation: "h", y: -0.3 } }, plotConfig(`response-${ctl}`));
    if (res.warnings.length) $("m-notes").textContent = res.warnings.join(" ");
  } catch (e) {
    showError(`Could not simulate the response: ${e.message}`);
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
    showError(`Could not make the report: ${e.message}`);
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
  $("m-configuration").addEventListener("change", () => { fillMass(); pickClass(null); });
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
  $("m-json").value = JSON.stringify({ units: "si", mass: { mass: 1247, Ix: 1421, Iy: 4067, Iz: 4786, Ixz: 0 },
    reference: { S: 17.09, b: 10.18, c: 1.737 }, condition: { V: 53.6, rho: 1.225 }, motion: { alpha_deg: 0.6 },
    axes: "stability", coefficients: { CL: 0.41, CD: 0.05 }, derivatives: { CL_alpha: 4.44, CD_alpha: 0.33, Cm_alpha: -0.683,
      Cm_alphadot: -4.36, CL_q: 3.8, Cm_q: -9.96, CY_beta: -0.564, Cl_beta: -0.074, Cn_beta: 0.071, Cl_p: -0.41, Cn_p: -0.0575,
      Cl_r: 0.107, Cn_r: -0.125 } }, null, 1);
  for (const [id, key] of [["m-mach", "mach"], ["m-altitude", "altitude"], ["m-alpha", "alpha"], ["m-n", "n"], ["m-sources", "sources"],
    ["m-category", "category"], ["m-lo", "lo"], ["m-hi", "hi"], ["m-steps", "steps"], ["m-source", "model"]]) {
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
  $("m-locus").addEventListener("click", locus);
  $("m-cloud").addEventListener("click", cloud);
  $("m-response").addEventListener("click", response);
  $("m-report").addEventListener("click", report);
  try { await loadConfigurations(q); } catch (e) { showError(`Could not list configurations: ${e.message}`); return; }
  await analyse();
}
