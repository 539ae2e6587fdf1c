// Minimal curves view: stored values against alpha, one trace per source (the full dashboard is issue 8).
const $ = (id) => document.getElementById(id);
const STYLE = { measured: { symbol: "circle", dash: "solid" }, estimated: { symbol: "square", dash: "dash" },
  cfd: { symbol: "diamond", dash: "dot" }, illustrative: { symbol: "x", dash: "longdash" } };

async function api(path, params = {}) {
  const url = new URL(path, location.origin);
  Object.entries(params).forEach(([k, v]) => v !== "" && v != null && url.searchParams.set(k, v));
  const r = await fetch(url);
  const body = await r.json();
  if (!r.ok) throw new Error(body.error ? body.error.message : r.statusText);
  return body;
}

function fill(sel, values, current) {
  sel.replaceChildren(...values.map((v) => new Option(v, v)));
  if (values.includes(current)) sel.value = current;
}

async function allRows(params) {
  const first = await api("/api/v1/derivatives", { ...params, limit: 10000 });
  return first.items;
}

async function refresh(level) {
  $("error").textContent = "";
  try {
    const q = new URLSearchParams(location.search);
    if (level <= 0) {
      const cfgs = await api("/api/v1/configurations");
      fill($("configuration"), cfgs.map((c) => c.slug), q.get("configuration"));
    }
    const rows = await allRows({ configuration: $("configuration").value, single_vehicle: true });
    if (level <= 1) fill($("coefficient"), [...new Set(rows.map((r) => r.coefficient))].sort(), q.get("coefficient"));
    const sel = rows.filter((r) => r.coefficient === $("coefficient").value);
    if (level <= 2) fill($("mach"), [...new Set(sel.map((r) => String(r.mach)))].sort((a, b) => a - b), q.get("mach"));
    const pts = sel.filter((r) => String(r.mach) === $("mach").value);
    const bySource = new Map();
    pts.forEach((p) => { if (!bySource.has(p.source)) bySource.set(p.source, []); bySource.get(p.source).push(p); });
    const traces = [...bySource].map(([src, ps]) => {
      ps.sort((a, b) => a.alpha_deg - b.alpha_deg);
      const st = STYLE[ps[0].source_kind] || STYLE.measured;
      return { name: `${src} (${ps[0].source_kind})`, x: ps.map((p) => p.alpha_deg), y: ps.map((p) => p.value),
        mode: "lines+markers", marker: { symbol: st.symbol }, line: { dash: st.dash },
        error_y: { type: "data", array: ps.map((p) => p.uncertainty || 0), visible: ps.some((p) => p.uncertainty) },
        customdata: ps.map((p) => [p.batch, p.beta_deg, p.axes]),
        hovertemplate: "α %{x}°<br>value %{y}<br>β %{customdata[1]}° · %{customdata[2]} axes<br>batch %{customdata[0]}" };
    });
    Plotly.react("plot", traces, { xaxis: { title: "α [deg]" }, yaxis: { title: `${$("coefficient").value} [per rad]` },
      margin: { t: 20 }, legend: { orientation: "h" } }, { responsive: true });
    history.replaceState(null, "", `?configuration=${$("configuration").value}&coefficient=${encodeURIComponent($("coefficient").value)}&mach=${$("mach").value}`);
  } catch (e) {
    $("error").textContent = `Could not load data: ${e.message}`;
  }
}

$("configuration").addEventListener("change", () => refresh(1));
$("coefficient").addEventListener("change", () => refresh(2));
$("mach").addEventListener("change", () => refresh(3));
refresh(0);
