// Compare view: one coefficient from every source, each with its ±1σ band, the differences from /api/v1/compare
// below with the points beyond the combined uncertainty marked, the per-degree suspicion in words, a carpet of
// curves over Mach or β, and a map over (α, β) or over the formation offsets at one α.
import { api, eng, showError } from "./api.js";
import { $, fill } from "./dom.js";
import { plotConfig, plotText } from "./plots.js";
import { getState, setState } from "./state.js";
import { coefficientLabel, legendText, seriesStyle, sourceMarkers, sourceWords } from "./style.js";
import { loadRegistry, loadSources, offsetKey, offsetLabel, offsetParams, selected, unitLabel } from "./vocab.js";

let ready = false;
let index = null;  // /api/v1/index of the configuration and coefficient
let look = null;
const CARPET = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];  // the sources' names and each one's marker (style.js), for every plot of the view

// The first screen, when the link names nothing: the bank-to-turn missile's DATCOM C_mq, a curve over α at each
// of three Machs, so the overlay, the carpet and the map all show data.
const FIRST_SCREEN = { configuration: "btt-missile", coefficient: "Cm_q" };

function sourceOf(series) {
  return { ...(look.sources.get(series.source) || {}), slug: series.source, kind: series.kind };
}

// One series with its ±1σ band: the visual language of every plot (style.js), the band in the line's colour.
function bandTraces(series, unit) {
  const pts = series.points;
  const x = pts.map((p) => p.alpha_deg);
  const src = sourceOf(series);
  const st = seriesStyle(series.coefficient, src, look.markers);
  const colour = st.line.color;
  const line = { x, y: pts.map((p) => p.value), mode: "lines+markers", name: plotText(legendText(series.coefficient, src)),
    legendgroup: series.source, meta: { source: series.source, coefficient: series.coefficient }, line: st.line, marker: st.marker,
    customdata: pts.map((p) => [p.uncertainty, p.batch]),
    hovertemplate: `${plotText(series.source)}<br>α %{x}°<br>%{y:.5g} ${plotText(unit)} ± %{customdata[0]}<br>batch %{customdata[1]}<extra></extra>` };
  if (!pts.some((p) => p.uncertainty)) return [line];
  // the ±1σ band: the upper edge, then the lower edge filled up to it
  const hi = { x, y: pts.map((p) => p.value + (p.uncertainty || 0)), mode: "lines", line: { width: 0, color: colour },
    legendgroup: series.source, showlegend: false, hoverinfo: "skip" };
  const lo = { x, y: pts.map((p) => p.value - (p.uncertainty || 0)), mode: "lines", line: { width: 0, color: colour },
    fill: "tonexty", fillcolor: `${colour}33`, name: plotText(`${sourceWords(src)} ±1σ`), legendgroup: series.source,
    meta: { source: series.source, band: true }, hoverinfo: "skip" };
  return [hi, lo, line];
}

function words(cmp, unit) {
  if (!cmp) return "One source holds this coefficient here: nothing to compare (pick two or more sources); the carpet"
    + " and the map below show it over the other variables.";
  const [first, last] = [cmp.sources[0], cmp.sources[cmp.sources.length - 1]];
  if (!cmp.points.length) return `${first} and ${last} share no α here: no differences to show.`;
  const parts = [`${last} − ${first} on ${cmp.points.length} common α: largest |difference| ${eng(cmp.max_abs_difference)} ${unit}`];
  const known = cmp.points.filter((p) => p.exceeds !== null).length;
  parts.push(known ? `${cmp.exceeding} of ${known} beyond the combined 1σ uncertainty (marked ✕)`
    : "no stated uncertainty on both, so no point can be flagged");
  if (cmp.ratio_median !== null) {
    parts.push(cmp.unit_suspect
      ? `the median ratio ${last}/${first} is ${eng(cmp.ratio_median)}, close to 180/π or π/180: one of the two looks per degree where the other is per radian`
      : `median ratio ${last}/${first} ${eng(cmp.ratio_median)} (no sign of a per-degree value stored as per radian)`);
  }
  return `${parts.join("; ")}.`;
}

async function drawOverlay(base, reg) {
  const coef = $("k-coefficient").value;
  const unit = unitLabel(reg, coef);
  const sources = selected($("k-sources"));
  const [cur, cmp] = await Promise.all([
    api("/api/v1/curves", { params: { ...base, source: sources } }),
    sources.length >= 2 ? api("/api/v1/compare", { params: { ...base, source: sources } }) : Promise.resolve(null)]);
  const order = new Map(sources.map((s, i) => [s, i]));
  const series = [...cur.series].sort((a, b) => order.get(a.source) - order.get(b.source));
  const traces = series.flatMap((s) => bandTraces(s, unit));
  if (cmp && cmp.points.length) {
    const pts = cmp.points;
    traces.push({ x: pts.map((p) => p.x), y: pts.map((p) => p.difference), mode: "lines+markers", xaxis: "x", yaxis: "y2",
      name: plotText(`${cmp.sources[cmp.sources.length - 1]} − ${cmp.sources[0]}`), line: { color: "#444" }, marker: { size: 5, color: "#444" },
      meta: { difference: true } });
    const band = pts.filter((p) => p.combined_uncertainty !== null);
    if (band.length) {
      traces.push({ x: band.map((p) => p.x), y: band.map((p) => p.combined_uncertainty), mode: "lines", yaxis: "y2",
        line: { color: "#aaa", dash: "dot" }, name: "± combined 1σ", legendgroup: "sigma" });
      traces.push({ x: band.map((p) => p.x), y: band.map((p) => -p.combined_uncertainty), mode: "lines", yaxis: "y2",
        line: { color: "#aaa", dash: "dot" }, showlegend: false, legendgroup: "sigma", hoverinfo: "skip" });
    }
    const flagged = pts.filter((p) => p.exceeds);
    traces.push({ x: flagged.map((p) => p.x), y: flagged.map((p) => p.difference), mode: "markers", yaxis: "y2",
      name: "beyond the combined 1σ", marker: { symbol: "x", size: 12, color: "#c00", line: { width: 2 } } });
  }
  const diffs = Boolean(cmp && cmp.points.length);
  const cfgName = $("k-configuration").selectedOptions[0]?.textContent || base.configuration;
  const where = `Mach ${base.mach}, β ${base.beta_deg}°${$("k-offset").value === "single" ? "" : `, ${offsetLabel($("k-offset").value)}`}`;
  await Plotly.react("k-plot", traces, {
    title: { text: plotText(`${cfgName}: ${coefficientLabel(coef)} from ${series.length} source${series.length === 1 ? "" : "s"} at ${where}`), font: { size: 14 } },
    grid: { rows: 2, columns: 1, pattern: "coupled", roworder: "top to bottom" },
    xaxis: { title: { text: "α [deg]" }, automargin: true },
    // the differences' panel only when there are differences: one source has the whole height
    yaxis: { title: { text: plotText(`${coefficientLabel(coef)} [${unit}]`) }, domain: diffs ? [0.38, 1] : [0, 1], automargin: true },
    yaxis2: { title: { text: plotText(`difference [${unit}]`) }, domain: [0, 0.26], zeroline: true, automargin: true, visible: diffs },
    showlegend: true, legend: { orientation: "h", y: -0.18 }, margin: { t: 50, r: 10 } }, plotConfig(`compare-${base.configuration}-${coef}`));
  $("k-words").textContent = words(cmp, unit);
  return series;
}

async function drawCarpet(base, reg) {
  const coef = $("k-coefficient").value;
  const over = $("k-carpet").value;
  const first = selected($("k-sources"))[0];
  const steps = (over === "mach" ? index.machs : index.betas).slice(0, 12);
  const answers = await Promise.all(steps.map((v) => api("/api/v1/curves", { params: { ...base, [over]: v, source: first } })
    ));
  // the carpet's curves differ by Mach (or β), so its colours count them; dash and marker are the source's as everywhere
  const traces = answers.flatMap((a, i) => a.series.map((s) => {
    const st = seriesStyle(s.coefficient, sourceOf(s), look.markers, CARPET[i % CARPET.length]);
    return { x: s.points.map((p) => p.alpha_deg), y: s.points.map((p) => p.value), mode: "lines+markers", line: st.line,
      marker: { ...st.marker, size: 6 }, name: `${over === "mach" ? "Mach" : "β"} ${steps[i]}${over === "mach" ? "" : "°"}` };
  }));
  const src = first ? sourceWords(look.sources.get(first) || { slug: first }) : "";
  await Plotly.react("k-carpet-plot", traces, {
    title: { text: plotText(`${coefficientLabel(coef)} over ${over === "mach" ? "Mach" : "β"} (${traces.length} curve${traces.length === 1 ? "" : "s"})`)
      + `<br><span style="font-size:11px">${plotText(src)}</span>`, font: { size: 13 } },
    xaxis: { title: { text: "α [deg]" }, automargin: true },
    yaxis: { title: { text: plotText(`${coefficientLabel(coef)} [${unitLabel(reg, coef)}]`) }, automargin: true },
    showlegend: true, legend: { orientation: "h", y: -0.25 }, margin: { t: 60, r: 10 } }, plotConfig(`carpet-${coef}`));
}

// what each map puts on its axes: the keys of a stored row, the axis titles, the filter of the rows
const MAPS = {
  "alpha-beta": { keys: ["alpha_deg", "beta_deg"], titles: ["α [deg]", "β [deg]"], what: "over (α, β)", none: ["α", "β"] },
  "alpha-mach": { keys: ["alpha_deg", "mach"], titles: ["α [deg]", "Mach"], what: "over (α, Mach)", none: ["α", "Mach"] },
  offsets: { keys: ["offset_x", "offset_y"], titles: ["offset x", "offset y"], what: "over the formation offsets", none: ["offset x", "offset y"] },
};

async function drawMap(base, reg) {
  const coef = $("k-coefficient").value;
  const first = selected($("k-sources"))[0];
  const kind = $("k-heat").value;
  const map = MAPS[kind] || MAPS["alpha-beta"];
  const params = { configuration: base.configuration, coefficient: coef, source: first, limit: 10000 };
  if (kind === "offsets") Object.assign(params, { mach: base.mach, beta_deg: base.beta_deg, alpha_deg: $("k-alpha").value, single_vehicle: false });
  else if (kind === "alpha-mach") Object.assign(params, { beta_deg: base.beta_deg, single_vehicle: true });
  else Object.assign(params, { mach: base.mach, single_vehicle: true });
  const page = await api("/api/v1/derivatives", { params });
  const [kx, ky] = map.keys;
  const xs = [...new Set(page.items.map((r) => r[kx]))].sort((a, b) => a - b);
  const ys = [...new Set(page.items.map((r) => r[ky]))].sort((a, b) => a - b);
  const z = ys.map(() => xs.map(() => null));
  page.items.forEach((r) => { z[ys.indexOf(r[ky])][xs.indexOf(r[kx])] = r.value; });
  const unit = unitLabel(reg, coef);
  const at = kind === "offsets" ? ` at α ${$("k-alpha").value}°, β ${base.beta_deg}°, Mach ${base.mach}`
    : kind === "alpha-mach" ? ` at β ${base.beta_deg}°` : ` at Mach ${base.mach}`;
  // a map needs two or more stored values along each of its axes; with one it would be a strip drawn as a dot
  const flat = xs.length < 2 || ys.length < 2;
  const why = !page.items.length ? ": nothing stored" : flat ? `: one ${map.none[ys.length < 2 ? 1 : 0]} stored, no map` : "";
  const src = first ? sourceWords(look.sources.get(first) || { slug: first }) : "";
  // a full grid is a heatmap; a sparse one (each Mach at its own α, as DATCOM prints) a coloured point per row
  const full = page.items.length >= 0.6 * xs.length * ys.length;
  const colour = { colorscale: "RdBu", reversescale: true, colorbar: { title: { text: plotText(unit) } } };
  const hover = `${kx} %{x}<br>${ky} %{y}<br>${plotText(coef)} %{${full ? "z" : "marker.color"}:.5g} ${plotText(unit)}<extra></extra>`;
  const trace = full ? { type: "heatmap", x: xs, y: ys, z, ...colour, name: plotText(coefficientLabel(coef)), hovertemplate: hover }
    : { type: "scatter", mode: "markers", x: page.items.map((r) => r[kx]), y: page.items.map((r) => r[ky]), name: plotText(coefficientLabel(coef)),
      marker: { size: 14, symbol: "square", color: page.items.map((r) => r.value), ...colour, showscale: true }, hovertemplate: hover };
  await Plotly.react("k-heat-plot", page.items.length && !flat ? [trace] : [], {
    title: { text: plotText(`${coefficientLabel(coef)} ${map.what}${why}`)
      + `<br><span style="font-size:11px">${plotText(`${src}${at}`)}</span>`, font: { size: 13 } },
    xaxis: { title: { text: map.titles[0] }, automargin: true }, yaxis: { title: { text: map.titles[1] }, automargin: true },
    margin: { t: 60, r: 10 } }, plotConfig(`map-${coef}`));
}

async function refresh(level) {
  const q = getState();
  if (level <= 0) {
    const cfgs = await api("/api/v1/configurations");
    fill($("k-configuration"), cfgs.map((c) => ({ value: c.slug, label: c.name })), q.get("configuration") ?? FIRST_SCREEN.configuration);
  }
  const cfg = $("k-configuration").value;
  if (level <= 1) {
    const all = await api("/api/v1/index", { params: { configuration: cfg } });
    const names = all.coefficients.map((c) => c.name);
    fill($("k-coefficient"), names, q.get("coefficient") ?? (names.includes(FIRST_SCREEN.coefficient) ? FIRST_SCREEN.coefficient : names[0]));
    look = { sources: await loadSources(), markers: sourceMarkers(all.sources.map((s) => s.slug)) };
  }
  if (level <= 2) {
    index = await api("/api/v1/index", { params: { configuration: cfg, coefficient: $("k-coefficient").value } });
    const want = q.getAll("source");
    $("k-sources").replaceChildren(...index.sources.map((s) => {
      const o = new Option(`${s.slug} (${s.kind})`, s.slug);
      o.selected = want.length ? want.includes(s.slug) : true;  // every source that holds it, unless the link says
      return o;
    }));
    fill($("k-mach"), index.machs.map(String), q.get("mach"));
    // the map that has data: over (α, β) when β varies, else over (α, Mach) when Mach does (unless the link says)
    if (!q.get("map") || level === 1) $("k-heat").value = index.betas.length < 2 && index.machs.length >= 2 ? "alpha-mach" : "alpha-beta";
    fill($("k-beta"), index.betas.map(String), q.get("beta_deg") ?? (index.betas.includes(0) ? "0" : null));
    fill($("k-offset"), index.offsets.map((o) => ({ value: offsetKey(o), label: offsetLabel(offsetKey(o)) })), q.get("offset") ?? "single");
    const [a0, a1] = index.alpha_range || [0, 0];
    const alphas = [];
    for (let a = Math.ceil(a0); a <= a1 && alphas.length < 200; a += 1) alphas.push(String(a));
    fill($("k-alpha"), alphas.length ? alphas : [String(a0)], q.get("alpha") ?? (alphas.includes("0") ? "0" : null));
  }
}

async function draw() {
  const t0 = performance.now();
  const reg = await loadRegistry();
  const base = { configuration: $("k-configuration").value, coefficient: $("k-coefficient").value, mach: $("k-mach").value,
    beta_deg: $("k-beta").value, ...offsetParams($("k-offset").value) };
  await Promise.all([drawOverlay(base, reg), drawCarpet(base, reg), drawMap(base, reg)]);
  setState({ view: "compare", configuration: base.configuration, coefficient: base.coefficient, source: selected($("k-sources")),
    mach: base.mach, beta_deg: base.beta_deg, offset: $("k-offset").value, carpet: $("k-carpet").value, map: $("k-heat").value,
    alpha: $("k-alpha").value });
  document.body.dataset.compareMs = String(Math.round(performance.now() - t0));
  document.body.dataset.compareDrawn = String(Number(document.body.dataset.compareDrawn || 0) + 1);
}

async function update(level) {
  showError("");
  try {
    await refresh(level);
    await draw();
  } catch (e) {
    showError(`Could not draw the comparison: ${e.message}`);
  }
}

export async function showCompare() {
  if (ready) { await update(3); return; }
  ready = true;
  const q = getState();
  if (q.get("carpet")) $("k-carpet").value = q.get("carpet");
  if (q.get("map")) $("k-heat").value = q.get("map");
  $("k-configuration").addEventListener("change", () => update(1));
  $("k-coefficient").addEventListener("change", () => update(2));
  for (const id of ["k-sources", "k-mach", "k-beta", "k-offset", "k-carpet", "k-heat", "k-alpha"]) $(id).addEventListener("change", () => update(3));
  await update(0);
}
