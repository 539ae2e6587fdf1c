// Curves view: derivatives against α (one trace per source), formation and β-symmetry views.
import { api, showError } from "./api.js";
import { conflictReport, offerConflict } from "./conflict.js";
import { plotConfig, plotText } from "./plots.js";
import { getState, setState } from "./state.js";
import { $, fill } from "./dom.js";
import { coefficientLabel, legendText, seriesStyle, sourceMarkers } from "./style.js";
import { loadRegistry, loadSources, offsetKey, offsetLabel, offsetParams, selected, unitLabel } from "./vocab.js";

const FAMILY_LABEL = { static: "static", dynamic_direct: "direct damping", cross: "cross", cross_coupling: "cross-coupling",
  control: "control", absolute: "absolute coefficients", combined: "combined (as measured)" };
let ready = false;

// The first screen, when the link names nothing: a real aircraft's static stability curve (seed_data/SOURCES.md).
const FIRST_SCREEN = { configuration: "seneca-ii", coefficient: "Cm_alpha" };

async function refreshChoices(level, q) {
  const fresh = !q.get("configuration");
  if (level <= 0) {
    const cfgs = await api("/api/v1/configurations");
    fill($("c-configuration"), cfgs.map((c) => ({ value: c.slug, label: c.name })),
      q.get("configuration") ?? FIRST_SCREEN.configuration);
  }
  const cfg = $("c-configuration").value;
  if (level <= 1) {
    const idx = await api("/api/v1/index", { params: { configuration: cfg } });
    $("c-configuration").dataset.sources = idx.sources.map((s) => s.slug).join(" ");  // every plot's marker per source
    const reg = await loadRegistry();
    const groups = new Map();
    idx.coefficients.forEach((c) => {
      const fam = reg[c.name] ? reg[c.name].family : "other";
      if (!groups.has(fam)) groups.set(fam, []);
      groups.get(fam).push(c);
    });
    const want = q.getAll("coefficient").length ? q.getAll("coefficient")
      : (fresh && cfg === FIRST_SCREEN.configuration ? [FIRST_SCREEN.coefficient] : []);
    const opts = [...groups].map(([fam, cs]) => {
      const g = document.createElement("optgroup");
      g.label = FAMILY_LABEL[fam] || fam;
      cs.forEach((c) => { const o = new Option(`${c.name} (${c.count})`, c.name); o.selected = want.includes(c.name); g.append(o); });
      return g;
    });
    $("c-coefficient").replaceChildren(...opts);
    if (!selected($("c-coefficient")).length && $("c-coefficient").options.length) $("c-coefficient").options[0].selected = true;
  }
  if (level <= 2) {
    const idx = await api("/api/v1/index", { params: { configuration: cfg, coefficient: selected($("c-coefficient")) } });
    fill($("c-mach"), idx.machs.map(String), q.get("mach"));
    fill($("c-beta"), idx.betas.map(String), q.get("beta_deg") ?? (idx.betas.includes(0) ? "0" : null));
    fill($("c-offset"), idx.offsets.map((o) => ({ value: offsetKey(o), label: offsetLabel(offsetKey(o)) })), q.get("offset") ?? "single");
  }
}

// One series as every plot draws it (style.js): colour by coefficient, dash by source kind, marker by source; the
// legend "C_mq · Digital DATCOM (estimated)" and ``suffix`` (an offset, a β); the slug in the hover and in meta.
function traceFor(series, look, unitsLabel, x, { sign = 1, suffix = "", extra = {} } = {}) {
  const src = { ...(look.sources.get(series.source) || { slug: series.source }), slug: series.source, kind: series.kind };
  const st = seriesStyle(series.coefficient, src, look.markers);
  const pts = series.points;
  return {
    name: plotText(legendText(series.coefficient, src) + suffix), x: pts.map((p) => p[x]), y: pts.map((p) => sign * p.value),
    mode: "lines+markers", marker: st.marker, line: { ...st.line, ...(extra.line || {}) },
    meta: { source: series.source, coefficient: series.coefficient },
    error_y: { type: "data", array: pts.map((p) => p.uncertainty || 0), visible: pts.some((p) => p.uncertainty), color: st.line.color },
    customdata: pts.map((p) => [plotText(series.source), p.batch, p.mach, p.beta_deg, p.offset_x, p.offset_y, p.k, plotText(p.note)]),
    hovertemplate: `%{customdata[0]}<br>${x} %{x}<br>value %{y:.5g} ${plotText(unitsLabel)}<br>Mach %{customdata[2]} · β %{customdata[3]}°`
      + "<br>offset %{customdata[4]}, %{customdata[5]} · k %{customdata[6]}<br>batch %{customdata[1]}<br>%{customdata[7]}<extra></extra>",
    ...(extra.marker ? { marker: { ...st.marker, ...extra.marker } } : {}),
  };
}

export async function drawCurves() {
  const cfg = $("c-configuration").value;
  const coefs = selected($("c-coefficient"));
  const view = document.querySelector("input[name=c-view]:checked").value;
  const base = { configuration: cfg, coefficient: coefs, mach: $("c-mach").value, beta_deg: $("c-beta").value,
    units: $("c-units").value, axes: $("c-axes").value };
  const off = $("c-offset").value;
  const withOffset = (p, key) => ({ ...p, ...offsetParams(key) });
  const reg = await loadRegistry();
  const unitOf = (c) => unitLabel(reg, c, $("c-units").value);
  const sources = await loadSources();
  const slugs = [...$("c-configuration").dataset.sources?.split(" ") || []];
  const look = { sources, markers: sourceMarkers(slugs) };
  let traces = [];
  let summary;
  if (view === "formation") {
    const keys = [...$("c-offset").options].map((o) => o.value);
    const all = await Promise.all(keys.map((k) => api("/api/v1/curves", { params: withOffset(base, k) })));
    all.forEach((res, i) => res.series.forEach((s) => traces.push(traceFor(s, look, unitOf(s.coefficient), "alpha_deg",
      { suffix: ` — ${offsetLabel(keys[i])}`, extra: { line: { width: i === 0 ? 3 : 1.5 } } }))));
    summary = `${keys.length} formation positions.`;
  } else if (view === "symmetry") {
    const beta = Math.abs(Number($("c-beta").value)) || 5;
    const [plus, minus] = await Promise.all([beta, -beta].map((b) => api("/api/v1/curves", { params: withOffset({ ...base, beta_deg: b }, off) })));
    plus.series.forEach((s) => traces.push(traceFor(s, look, unitOf(s.coefficient), "alpha_deg", { suffix: ` at β = +${beta}°` })));
    minus.series.forEach((s) => {
      const odd = reg[s.coefficient] && reg[s.coefficient].coupling === "cross_coupling";
      traces.push(traceFor(s, look, unitOf(s.coefficient), "alpha_deg", { sign: odd ? -1 : 1,
        suffix: ` at β = −${beta}°${odd ? ", sign flipped" : ""}`, extra: { line: { width: 1 }, marker: { symbol: "circle-open", size: 10 } } }));
    });
    summary = "Orlik-Rückemann Fig. 9: longitudinal-only and lateral-only derivatives should coincide at ±β; cross-coupling ones are sign-flipped here.";
  } else {
    const res = await api("/api/v1/curves", { params: withOffset(base, off) });
    traces = res.series.map((s) => traceFor(s, look, unitOf(s.coefficient), "alpha_deg"));
    summary = res.series.map((s) => `${coefficientLabel(s.coefficient)} · ${s.source}: ${s.points.length} points`).join("; ");
    exportLinks(cfg, [...new Set(res.series.map((s) => s.source))]);
  }
  // a plot that stands alone (an exported PNG keeps it): what, of which configuration, at which condition
  const cfgName = $("c-configuration").selectedOptions[0] ? $("c-configuration").selectedOptions[0].textContent : cfg;
  const where = `Mach ${base.mach}, β ${view === "symmetry" ? "±" + (Math.abs(Number(base.beta_deg)) || 5) : base.beta_deg}°`
    + (view === "formation" ? ", every formation offset" : off === "single" ? "" : `, offset (${off})`);
  const ylabel = coefs.map((c) => `${coefficientLabel(c)} [${unitOf(c)}]`).join(", ");
  const layout = { title: { text: plotText(`${cfgName}: ${coefs.map(coefficientLabel).join(", ")} at ${where}`), font: { size: 14 } },
    xaxis: { title: { text: "α [deg]" }, automargin: true }, yaxis: { title: { text: plotText(ylabel) }, automargin: true },
    showlegend: true, margin: { t: 40, r: 10 }, legend: { orientation: "h", y: -0.2 } };
  await Plotly.react("c-plot", traces, layout, plotConfig(`${cfg}-${coefs.join("-")}`));
  $("c-summary").textContent = traces.length ? summary : "No stored values for this choice.";
  const csv = new URL("/api/v1/curves", location.origin);
  Object.entries({ ...withOffset(base, off), format: "csv" }).forEach(([k, v]) => (Array.isArray(v) ? v : [v]).forEach((x) => csv.searchParams.append(k, x)));
  $("c-csv").href = csv.pathname + csv.search;
  setState({ view: "curves", configuration: cfg, coefficient: coefs, mach: base.mach, beta_deg: base.beta_deg, offset: off,
    units: base.units, axes: base.axes, mode: view });
  document.body.dataset.curvesDrawn = String(Number(document.body.dataset.curvesDrawn || 0) + 1);
}

function exportLinks(cfg, sources) {
  // every source of the configuration in the field's exchange formats (GET /api/v1/export/...)
  const links = sources.flatMap((src) => ["daveml", "jsbsim"].map((fmt) => {
    const a = document.createElement("a");
    a.href = `/api/v1/export/${fmt}?configuration=${encodeURIComponent(cfg)}&source=${encodeURIComponent(src)}`;
    a.textContent = `${src} as ${fmt === "daveml" ? "DAVE-ML" : "JSBSim"}`;
    a.setAttribute("download", "");
    return a;
  }));
  const box = $("c-exports");
  box.replaceChildren(...(links.length ? [document.createTextNode("Export: ")] : []));
  links.forEach((a, i) => { if (i) box.append(" · "); box.append(a); });
}

// The Estimate action: shown for a configuration with a geometry; estimates at the chosen Mach over the linear α
// range (POST /api/v1/estimate/datcom, stored as an estimated source) and redraws, so the estimate overlays the
// measured and CFD curves.
const ESTIMATE_ALPHAS = [-4, -2, 0, 2, 4, 6, 8];

async function offerEstimate(cfg) {
  const btn = $("c-estimate");
  const config = await api(`/api/v1/configurations/${encodeURIComponent(cfg)}`);
  if (btn.dataset.configuration !== cfg) $("c-estimate-status").textContent = "";  // what was said of another one
  btn.hidden = config.geometry_version == null;  // no geometry: nothing to estimate from
  btn.dataset.configuration = cfg;
  btn.dataset.version = btn.hidden ? "" : String(config.geometry_version);
}

async function runEstimate({ onConflict = "reject", source = null } = {}) {
  const cfg = $("c-estimate").dataset.configuration;
  const mach = Number($("c-mach").value);
  const status = $("c-estimate-status");
  status.textContent = "Estimating…";
  let body;
  try {
    body = await api("/api/v1/estimate/datcom", { body: { configuration: cfg, on_conflict: onConflict,
      ...(source ? { source } : {}), conditions: { mach: [mach], alpha_deg: ESTIMATE_ALPHAS } } });
  } catch (e) {
    const conflict = conflictReport(e);
    if (conflict) {  // already estimated here: replace it, or keep both (a new source)
      await offerConflict(status, conflict, (again) => runEstimate(again).catch((err) => showError(`Could not estimate: ${err.message}`)), "c-estimate");
      document.body.dataset.estimated = String(Number(document.body.dataset.estimated || 0) + 1);
      return;
    }
    const report = e.body && e.body.error && e.body.error.report;
    status.textContent = `Not estimated: ${report && report.message ? report.message : e.message}`;
    document.body.dataset.estimated = String(Number(document.body.dataset.estimated || 0) + 1);
    return;
  }
  const est = body.estimate;
  const head = document.createElement("span");
  head.textContent = `${body.status}: ${Object.keys(est.values).join(", ")} at Mach ${est.mach.join(", ")} stored as `
    + `${body.source} (${est.configuration}). Assumed:`;
  const list = document.createElement("ul");
  list.className = "notes-list";
  list.append(...est.notes.map((n) => { const li = document.createElement("li"); li.textContent = n; return li; }));
  status.replaceChildren(head, list);
  await loadSources(true);  // the new source's name for the legend
  await update(1);
  document.body.dataset.estimated = String(Number(document.body.dataset.estimated || 0) + 1);
}

async function update(level) {
  showError("");
  try {
    await refreshChoices(level, getState());
    if (level <= 1) await offerEstimate($("c-configuration").value);
    await drawCurves();
  } catch (e) {
    Plotly.purge("c-plot");
    $("c-summary").textContent = "";
    showError(`Could not draw the curves: ${e.message}`);
  }
}

export async function showCurves() {
  if (!ready) {
    ready = true;
    const q = getState();
    if (q.get("units")) $("c-units").value = q.get("units");
    if (q.get("axes")) $("c-axes").value = q.get("axes");
    if (q.get("mode")) document.querySelector(`input[name=c-view][value=${q.get("mode")}]`)?.click();
    $("c-configuration").addEventListener("change", () => update(1));
    $("c-estimate").addEventListener("click", () => runEstimate({}).catch((e) => showError(`Could not estimate: ${e.message}`)));
    $("c-coefficient").addEventListener("change", () => update(2));
    for (const id of ["c-mach", "c-beta", "c-offset", "c-units", "c-axes"]) $(id).addEventListener("change", () => update(3));
    document.querySelectorAll("input[name=c-view]").forEach((r) => r.addEventListener("change", () => update(3)));
    await update(0);
  } else {
    await update(3);
  }
}
