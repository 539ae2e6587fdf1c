// Envelope view: the modes and MIL-F-8785C levels at every condition of a configuration's stored Mach × α grid (or
// Mach × altitude with the trim solved), one map per mode and criterion coloured by level; a click on a cell opens
// the Modes view at that condition (its modes and s-plane), through the URL the Modes view reads.
import { api, eng, showError } from "./api.js";
import { plotConfig, plotText } from "./plots.js";
import { getState, setState } from "./state.js";
import { $, fill } from "./dom.js";
import { modeWords } from "./style.js";
import { quantityWords } from "./vocab.js";

// z of a cell: 0 no verdict (the mode is absent, or the condition not analysed), 1-3 the level, 4 none met; the
// report's colours (app/analysis/envelope_report.py)
const LEVEL_NAMES = ["no verdict", "Level 1", "Level 2", "Level 3", "no level met"];
const LEVEL_COLOURS = ["#c8c8c8", "#1a9850", "#fdae61", "#d73027", "#67001f"];
let ready = false;
let configurations = [];
let last = null;

const numbers = (text) => text.split(",").map((s) => s.trim()).filter(Boolean).map(Number);

function body() {
  const grid = $("e-grid").value;
  const sources = $("e-sources").value.split(",").map((s) => s.trim()).filter(Boolean);
  const mach = numbers($("e-mach").value);
  const alpha = numbers($("e-alpha").value);
  return { configuration: $("e-configuration").value, mass_case: $("e-mass").value || null, grid,
    ...(grid === "mach_alpha" ? { altitude: Number($("e-altitude").value), ...(alpha.length ? { alpha_deg: alpha } : {}) }
      : { altitudes: numbers($("e-altitudes").value) }),
    ...(mach.length ? { mach } : {}), load_factor: Number($("e-n").value || 1), sources: sources.length ? sources : null,
    allow_missing: $("e-allow-missing").checked,
    criteria: { vehicle_class: $("e-class").value, category: $("e-category").value } };
}

function saveState() {
  setState({ view: "envelope", configuration: $("e-configuration").value, mass: $("e-mass").value, grid: $("e-grid").value,
    altitude: $("e-altitude").value, altitudes: $("e-altitudes").value, mach: $("e-mach").value, alpha: $("e-alpha").value,
    n: $("e-n").value, sources: $("e-sources").value, class: $("e-class").value, category: $("e-category").value,
    missing: $("e-allow-missing").checked ? "allow" : "", map: $("e-map").value });
}

const key = (m) => `${m.criterion}|${m.mode}|${m.quantity}`;
const verdictAt = (c, m) => c.verdicts.find((v) => key(v) === key(m));

function where(env, c) {
  if (env.grid === "mach_alpha") return `Mach ${eng(c.mach)}, α ${eng(c.alpha_deg)}°`;
  return `Mach ${eng(c.mach)}, ${eng(c.altitude)} m` + (c.alpha_deg != null ? `, trim α ${eng(c.alpha_deg, 3)}°` : "");
}

// The Modes view at one condition: the same stored model, class and category, through the query it reads.
function modesLink(env, c) {
  const q = new URLSearchParams({ view: "modes", configuration: env.configuration, mass: $("e-mass").value,
    mach: String(c.mach), altitude: String(c.altitude), alpha: env.grid === "mach_alpha" ? String(c.alpha_deg) : "",
    n: $("e-n").value || "1", sources: $("e-sources").value, class: env.criteria.vehicle_class,
    category: env.criteria.category, missing: $("e-allow-missing").checked ? "allow" : "" });
  return `${location.pathname}?${q}`;
}

function colourscale() {
  return LEVEL_COLOURS.flatMap((c, i) => [[i / LEVEL_COLOURS.length, c], [(i + 1) / LEVEL_COLOURS.length, c]]);
}

async function draw() {
  const env = last;
  const m = env && env.maps.find((x) => key(x) === $("e-map").value);
  if (!m) { Plotly.purge("e-plot"); return; }
  const ys = env.grid === "mach_alpha" ? env.alpha_deg : env.altitude;
  const z = ys.map(() => env.mach.map(() => 0));
  const text = ys.map(() => env.mach.map(() => ""));
  env.conditions.forEach((c, k) => {  // Mach-major
    const i = k % ys.length;
    const j = Math.floor(k / ys.length);
    const v = verdictAt(c, m);
    z[i][j] = v ? (v.level ?? 4) : 0;
    const said = v ? `${plotText(v.sentence)}<br>value ${plotText(eng(v.value))}`
      : plotText(c.analysed ? `no ${m.mode} here` : `not analysed: ${c.error}`);
    text[i][j] = plotText(`${where(env, c)}: `) + said;
  });
  const trace = { type: "heatmap", x: env.mach, y: ys, z, text, hoverinfo: "text", zmin: -0.5, zmax: 4.5, xgap: 1, ygap: 1,
    colorscale: colourscale(), colorbar: { title: { text: "level" }, tickvals: [0, 1, 2, 3, 4], ticktext: LEVEL_NAMES } };
  const title = `Envelope of ${env.name}: ${modeWords(m.mode)} ${quantityWords(m.quantity)}, ${m.paragraph}, class `
    + `${env.criteria.vehicle_class}, category ${env.criteria.category}`;
  const layout = { title: { text: plotText(title) }, margin: { t: 60 },
    // one cell per stored value, however unevenly the grid is spaced
    xaxis: { title: { text: "Mach" }, type: "category" },
    yaxis: { title: { text: env.grid === "mach_alpha" ? "α [deg]" : "altitude [m] (ISA)" }, type: "category" } };
  const gd = $("e-plot");
  await Plotly.react(gd, [trace], layout, plotConfig("envelope"));
  gd.removeAllListeners?.("plotly_click");
  gd.on("plotly_click", (ev) => {
    const [i, j] = ev.points[0].pointIndex;  // a heatmap's cell: [row (y), column (x)]
    const c = env.conditions[j * ys.length + i];
    if (c) location.assign(modesLink(env, c));
  });
  saveState();
  document.body.dataset.envelopeDrawn = String(Number(document.body.dataset.envelopeDrawn || 0) + 1);
}

async function run() {
  showError("");
  if (!$("e-class").value) { showError("Choose a MIL-F-8785C class: the levels depend on it."); return; }
  try {
    last = await api("/api/v1/analysis/envelope", { body: body() });
  } catch (e) {
    last = null;
    Plotly.purge("e-plot");
    $("e-notes").textContent = "";
    showError(`Could not map the envelope: ${e.message}`);
    return;
  }
  const wanted = $("e-map").value || getState().get("map");
  fill($("e-map"), last.maps.map((m) => ({ value: key(m), label: `${modeWords(m.mode)} ${quantityWords(m.quantity)} (${m.paragraph})` })),
    wanted);
  const analysed = last.conditions.filter((c) => c.analysed).length;
  $("e-notes").textContent = [`${analysed} of ${last.conditions.length} conditions analysed.`, ...last.warnings,
    "Click a cell for that condition's modes."].join(" ");
  await draw();
}

async function loadConfigurations(q) {
  configurations = (await api("/api/v1/configurations")).filter((c) => c.mass_cases.length);
  fill($("e-configuration"), configurations.map((c) => ({ value: c.slug, label: c.name })), q.get("configuration"));
  const fillMass = () => {
    const c = configurations.find((x) => x.slug === $("e-configuration").value);
    fill($("e-mass"), (c ? c.mass_cases : []).map((m) => m.name), q.get("mass"));
  };
  fillMass();
  $("e-configuration").addEventListener("change", fillMass);
}

export async function showEnvelope() {
  if (ready) return;
  ready = true;
  const q = getState();
  for (const [id, name] of [["e-grid", "grid"], ["e-altitude", "altitude"], ["e-altitudes", "altitudes"], ["e-mach", "mach"],
    ["e-alpha", "alpha"], ["e-n", "n"], ["e-sources", "sources"], ["e-class", "class"], ["e-category", "category"]]) {
    if (q.get(name) != null) $(id).value = q.get(name);
  }
  $("e-allow-missing").checked = q.get("missing") === "allow";
  const toggle = () => {
    const alpha = $("e-grid").value === "mach_alpha";
    for (const [id, shown] of [["e-altitude", alpha], ["e-alpha", alpha], ["e-altitudes", !alpha]]) {
      for (const el of [$(id), $(id).labels[0]]) el.style.display = shown ? "" : "none";  // labels are display: block
    }
  };
  $("e-grid").addEventListener("change", toggle);
  toggle();
  $("e-run").addEventListener("click", run);
  $("e-map").addEventListener("change", draw);
  try { await loadConfigurations(q); } catch (e) { showError(`Could not list configurations: ${e.message}`); return; }
  if ($("e-class").value) await run();
}
