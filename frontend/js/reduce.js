// Reduce view: an oscillation time history in, hysteresis loops and fitted derivatives out, then stored.
import { api, eng, showError } from "./api.js";
import { plotConfig, plotText } from "./plots.js";
import { getState, setState } from "./state.js";
import { $, cell, fill } from "./dom.js";

let ready = false;

function form(store) {
  const f = new FormData();
  f.append("file", $("r-file").files[0]);
  f.append("configuration", $("r-configuration").value);
  f.append("primary_axis", $("r-axis").value);
  f.append("alpha0_deg", $("r-alpha").value || "0");
  f.append("beta0_deg", $("r-beta").value || "0");
  f.append("mach", $("r-mach").value || "0");
  if ($("r-velocity").value) f.append("velocity", $("r-velocity").value);
  else if ($("r-k").value) f.append("reduced_frequency", $("r-k").value);
  f.append("angle_units", $("r-units").value);
  f.append("store", String(store));
  if (store) f.append("source", $("r-source").value);
  return f;
}

async function run(store) {
  showError("");
  if (!$("r-file").files[0]) { showError("Choose a time-history file first."); return; }
  try {
    const res = await api("/api/v1/reduction/oscillation", { form: form(store) });
    $("r-table").tBodies[0].replaceChildren(...res.runs.flatMap((r) => r.derivatives.map((d) => {
      const tr = document.createElement("tr");
      tr.append(cell(r.file_name), cell(r.alpha0_deg, "num"), cell(d.name), cell(d.kind.replace("_", "-")), cell(eng(d.value), "num"),
        cell(d.uncertainty == null ? "—" : eng(d.uncertainty, 3), "num"));
      return tr;
    })));
    const traces = [];
    Object.entries(res.loops).forEach(([c, loop], i) => {
      const colour = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#7f7f7f"][i % 8];
      traces.push({ x: loop.angle_deg, y: loop.value, mode: "markers", name: plotText(`${c} measured`), marker: { size: 3, color: colour, opacity: 0.5 } });
      traces.push({ x: loop.angle_deg, y: loop.fit, mode: "lines", name: plotText(`${c} fit`), line: { color: colour } });
    });
    const axisName = { pitch: "θ", yaw: "ψ", roll: "φ" }[$("r-axis").value];
    await Plotly.react("r-plot", traces, { title: { text: plotText(`Hysteresis loops (${res.runs[0].file_name})`) },
      xaxis: { title: { text: `${axisName} [deg]` } }, yaxis: { title: { text: "coefficient" } }, margin: { t: 40 },
      legend: { orientation: "h", y: -0.25 } }, plotConfig("hysteresis"));
    const f = res.fit;
    // the dashboard's one number format; R² keeps five decimals, where 1 − R² is what a reader looks at
    $("r-notes").textContent = `${f.cycles} whole cycles at ${eng(f.frequency_hz)} Hz, k = ${eng(f.reduced_frequency)},`
      + ` amplitude ${eng(f.amplitude_deg)}°, primary fit R² ${Number(f.primary_r2).toFixed(5)}`
      + (f.transient_cycles ? `, ${f.transient_cycles} start-up cycle(s) dropped.` : ".")
      + (f.unnamed.length ? ` Not stored: ${f.unnamed.join("; ")}.` : "")
      + (res.stored ? ` Stored as batch ${res.stored.batch} (${res.stored.inserted} values).` : "");
    $("r-store").disabled = store;
    document.body.dataset.reduced = String(Number(document.body.dataset.reduced || 0) + 1);
  } catch (e) {
    $("r-store").disabled = true;
    showError(`Could not reduce the run: ${e.message}`);
  }
}

const FIELDS = [["r-configuration", "configuration"], ["r-axis", "axis"], ["r-alpha", "alpha0"], ["r-beta", "beta0"],
  ["r-mach", "mach"], ["r-velocity", "velocity"], ["r-k", "k"], ["r-units", "angle_units"], ["r-source", "source"]];

function saveState() {
  setState({ view: "reduce", ...Object.fromEntries(FIELDS.map(([id, key]) => [key, $(id).value])) });
}

export async function showReduce() {
  if (ready) return;
  ready = true;
  const q = getState();
  $("r-preview").addEventListener("click", () => run(false));
  $("r-store").addEventListener("click", () => run(true));
  $("r-file").addEventListener("change", () => { $("r-store").disabled = true; });
  try {
    const [cfgs, srcs] = await Promise.all([api("/api/v1/configurations"), api("/api/v1/sources")]);
    fill($("r-configuration"), cfgs.map((c) => ({ value: c.slug, label: c.name })), q.get("configuration") || "saccon");
    fill($("r-source"), srcs.map((s) => ({ value: s.slug, label: `${s.slug} (${s.kind})` })), q.get("source"));
    // without a source in the link: one that already holds values of the selected configuration (its own)
    const ownSource = async () => {
      if (q.get("source")) return;
      const idx = await api("/api/v1/index", { params: { configuration: $("r-configuration").value } });
      const own = idx.sources.find((s) => s.kind === "measured") || idx.sources[0];
      if (own) $("r-source").value = own.slug;
    };
    await ownSource();
    $("r-configuration").addEventListener("change", () => ownSource().catch((e) => showError(e.message)));
    for (const [id, key] of FIELDS) {
      if (q.get(key) != null && $(id).tagName !== "SELECT") $(id).value = q.get(key);
      if (q.get(key) != null && id === "r-axis") $(id).value = q.get(key);
      if (q.get(key) != null && id === "r-units") $(id).value = q.get(key);
      $(id).addEventListener("change", saveState);
    }
    saveState();
  } catch (e) {
    showError(`Could not list configurations and sources: ${e.message}`);
  }
}
