// The s-plane as an engineer reads it: equal aspect, labelled constant-ζ rays and ω_n circles, each branch in its
// mode's colour with arrows in the direction the swept derivative grows, neutral points marked, the legend right
// of the axes, and the axes framed on what matters ("moving branches" by default, not a root far away that
// stays put).
import { eng } from "./api.js";
import { plotConfig, plotText } from "./plots.js";
import { modeColour, modeWords } from "./style.js";

export const FRAMES = { moving: "moving branches", longitudinal: "short period and phugoid", lateral: "lateral", all: "all" };
const LONGITUDINAL = new Set(["short_period", "phugoid"]);
const LATERAL = new Set(["dutch_roll", "roll", "spiral", "roll_spiral"]);
const ARROWS = 6;  // direction markers per branch

function niceStep(x) {
  const p = 10 ** Math.floor(Math.log10(x));
  return [1, 2, 5, 10].map((m) => m * p).find((v) => x / v <= 4) || 10 * p;
}

// Which groups (a branch, or a nominal root) a preset frames; ``moved`` is how far a branch's roots travel [1/s].
function framed(groups, preset) {
  if (preset === "longitudinal") return groups.filter((g) => LONGITUDINAL.has(g.mode));
  if (preset === "lateral") return groups.filter((g) => LATERAL.has(g.mode));
  if (preset === "moving") {
    const most = Math.max(0, ...groups.map((g) => g.moved || 0));
    return most > 0 ? groups.filter((g) => (g.moved || 0) >= 0.02 * most) : groups;
  }
  return groups;
}

// The axes' ranges around the framed groups, the imaginary axis always inside (stability is read against it),
// ω symmetric (conjugate pairs), padded by a tenth.
export function frameRanges(groups, preset) {
  const chosen = framed(groups, preset);
  const use = chosen.length ? chosen : groups;
  const xs = use.flatMap((g) => g.re).filter(Number.isFinite);
  const ys = use.flatMap((g) => g.im).filter(Number.isFinite).map(Math.abs);
  const x0 = Math.min(0, ...xs);
  const x1 = Math.max(0, ...xs);
  const y1 = Math.max(0, ...ys);
  const pad = 0.1 * Math.max(x1 - x0, 2 * y1, 1e-3);
  return { x: [x0 - pad, x1 + pad], y: [-y1 - pad, y1 + pad] };
}

// constant-ζ rays (labelled) and constant-ω_n circles (labelled) out to the frame's radius, and the chosen class's
// MIL-F-8785C Level 1 Dutch-roll boundaries (ζ and ζω_n minima), drawn faintly
function grid(range, criteria) {
  const R = Math.hypot(Math.max(Math.abs(range.x[0]), Math.abs(range.x[1])), Math.max(Math.abs(range.y[0]), range.y[1]));
  const out = [];
  // a ray's label where it leaves the frame (top or left edge), dropped when it would sit on the previous one's
  const px = 700 / Math.max(range.x[1] - range.x[0], 1e-9);
  let last = -Infinity;
  for (const z of [0.1, 0.2, 0.35, 0.5, 0.7, 0.9]) {
    const s = Math.sin(Math.acos(z));
    const at = 0.9 * Math.min(Math.abs(range.x[0]) / z, range.y[1] / s);
    const room = Math.hypot(-at * z - last, 0) * px > 34;
    if (room) last = -at * z;
    out.push({ x: [-3 * R * z, -at * z, 0, -3 * R * z], y: [3 * R * s, at * s, 0, -3 * R * s], mode: "lines+text",
      name: `ζ = ${z}`, text: ["", room ? `ζ ${z}` : "", "", ""], textposition: "middle left", cliponaxis: true,
      textfont: { size: 10, color: "#666" }, line: { color: "#ccc", width: 1, dash: "dot" }, hoverinfo: "name", showlegend: false });
  }
  const step = niceStep(R);
  for (let w = step; w <= 2 * R; w += step) {
    const th = Array.from({ length: 61 }, (_, i) => Math.PI / 2 + (i * Math.PI) / 60);
    const text = th.map((_, i) => (i === 36 ? `ω_n ${eng(w, 2)}` : ""));  // 198°: just below the real axis, left
    out.push({ x: th.map((t) => w * Math.cos(t)), y: th.map((t) => w * Math.sin(t)), mode: "lines+text", text, cliponaxis: true,
      textposition: "bottom right", textfont: { size: 9, color: "#888" }, name: `ω_n = ${eng(w, 2)}`,
      line: { color: "#e4e4e4", width: 1 }, hoverinfo: "name", showlegend: false });
  }
  const dr = (criteria || []).filter((v) => v.mode === "dutch_roll");
  const lim = (v) => (v ? Number((v.limits.match(/L1: \D*([\d.]+)/) || [])[1]) : NaN);
  const zmin = lim(dr.find((v) => v.quantity === "zeta"));
  const zwmin = lim(dr.find((v) => v.quantity === "zeta_wn"));
  if (!Number.isNaN(zmin)) {
    out.push({ x: [0, -3 * R * zmin], y: [0, 3 * R * Math.sin(Math.acos(zmin))], mode: "lines", name: `MIL-F-8785C Level 1 Dutch roll ζ ≥ ${zmin}`,
      line: { color: "#f4a582", width: 1 }, hoverinfo: "name" });
  }
  if (!Number.isNaN(zwmin)) {
    out.push({ x: [-zwmin, -zwmin], y: [0, 3 * R], mode: "lines", name: `MIL-F-8785C Level 1 Dutch roll ζω_n ≥ ${zwmin}`,
      line: { color: "#92c5de", width: 1 }, hoverinfo: "name" });
  }
  return out;
}

function layout(title, range) {
  return { title: { text: title, x: 0.02, xanchor: "left", font: { size: 14 } },
    xaxis: { title: { text: "σ = Re λ [1/s]" }, range: range.x, zeroline: true, zerolinecolor: "#555", automargin: true },
    yaxis: { title: { text: "ω = Im λ [rad/s]" }, range: range.y, scaleanchor: "x", scaleratio: 1, automargin: true },
    height: 560, margin: { t: 70, r: 10, l: 60, b: 50 }, hovermode: "closest",
    // the legend right of the axes, never over them, and short enough to need no scrollbar
    legend: { orientation: "v", x: 1.02, xanchor: "left", y: 1, yanchor: "top", font: { size: 11 } } };
}

function rootMarker(mode) {
  return { size: 11, color: modeColour(mode), line: { width: 1, color: "#000" } };
}

// The modes of one analysis: each mode's roots (both of a pair, both of an overdamped pair).
export function modeGroups(res) {
  return res.modes.map((m) => (m.overdamped
    ? { mode: m.name, re: m.roots.map((r) => r.re), im: m.roots.map(() => 0) }
    : { mode: m.name, re: [m.eigenvalue.re, m.eigenvalue.re], im: [m.eigenvalue.im, -m.eigenvalue.im] }));
}

export async function drawModes(div, res, preset, title) {
  const groups = modeGroups(res);
  const range = frameRanges(groups, preset === "moving" ? "all" : preset);  // nothing moves without a sweep
  const markers = groups.map((g) => ({ x: g.re, y: g.im, mode: "markers", name: modeWords(g.mode), legendgroup: g.mode,
    marker: rootMarker(g.mode), hovertemplate: `${plotText(modeWords(g.mode))}<br>σ %{x:.4g}, ω %{y:.4g}<extra></extra>` }));
  await Plotly.react(div, [...grid(range, res.criteria), ...markers], layout(title, range), plotConfig("modes"));
  return groups;
}

// One branch as drawn: its line, and (a trace of its own, ARROWS markers) arrows pointing the way the derivative
// grows: each arrow a pair of points, the first unsized, the second's angle taken from it (angleref "previous").
function branchTraces(b, values, d, first) {
  const n = b.re.length;
  const every = Math.max(1, Math.floor(n / (ARROWS + 1)));
  const at = [];
  for (let k = every; k < n - 1; k += every) at.push(k);
  const modes = b.modes.flatMap(([name, count]) => Array(count).fill(name));
  const line = { x: b.re, y: b.im, mode: "lines", name: `${modeWords(b.mode)} branch`, legendgroup: b.mode, showlegend: first,
    line: { color: modeColour(b.mode), width: 2 },
    customdata: values.map((v, k) => [v, modeWords(modes[k]), b.zeta[k], b.wn[k]]),
    hovertemplate: `${plotText(d)} = %{customdata[0]:.4g}<br>%{customdata[1]}<br>σ %{x:.4g}, ω %{y:.4g}<br>ζ %{customdata[2]:.3f}, ω_n %{customdata[3]:.4g}<extra></extra>` };
  const arrows = { x: at.flatMap((k) => [b.re[k - 1], b.re[k]]), y: at.flatMap((k) => [b.im[k - 1], b.im[k]]), mode: "markers",
    name: `${modeWords(b.mode)} direction`, legendgroup: b.mode, showlegend: false, hoverinfo: "skip",
    marker: { symbol: "arrow", angleref: "previous", size: at.flatMap(() => [0, 11]), color: modeColour(b.mode), line: { width: 0 } } };
  return [line, arrows];
}

function moved(b) {
  let most = 0;
  const k0 = Math.floor(b.re.length / 2);
  for (let k = 0; k < b.re.length; k += 1) most = Math.max(most, Math.hypot(b.re[k] - b.re[k0], b.im[k] - b.im[k0]));
  return most;
}

// The root locus of ``res`` (the columnar answer); returns the groups it framed, for a later re-frame.
export async function drawLocus(div, res, preset, criteria) {
  const d = res.derivative;
  const groups = res.branches.map((b) => ({ mode: b.mode, re: b.re, im: b.im, moved: moved(b) }));
  res.nominal.roots.forEach((r) => {  // a nominal root frames with its branch (a branch that stays put: nowhere)
    const g = groups.find((x) => x.mode === r.mode);
    if (g) { g.re = [...g.re, r.re]; g.im = [...g.im, r.im]; }
  });
  const range = frameRanges(groups, preset);
  const nominal = { x: res.nominal.roots.map((r) => r.re), y: res.nominal.roots.map((r) => r.im), mode: "markers",
    name: `nominal (${plotText(d)} = ${eng(res.nominal.value)})`,
    marker: { size: 11, color: res.nominal.roots.map((r) => modeColour(r.mode)), line: { width: 1, color: "#000" } },
    customdata: res.nominal.roots.map((r) => modeWords(r.mode)), hovertemplate: "nominal %{customdata}<extra></extra>" };
  const neutral = { x: res.neutral.map((c) => c.re), y: res.neutral.map((c) => c.im), mode: "markers", name: "neutral stability",
    marker: { symbol: "x-thin", size: 16, color: "#000", line: { width: 3, color: "#000" } },
    customdata: res.neutral.map((c) => [c.value, modeWords(c.mode), c.direction]),
    hovertemplate: `${plotText(d)} = %{customdata[0]:.6g}: %{customdata[1]} %{customdata[2]}<extra></extra>` };
  const title = `Root locus, ${plotText(d)} from ${eng(res.range[0])} to ${eng(res.range[1])} per rad`
    + `<br><span style="font-size:11px">arrows: ${plotText(d)} growing · ✕ neutral points · framed on ${FRAMES[preset]}</span>`;
  await Plotly.react(div, [...grid(range, criteria), ...res.branches.flatMap((b, j) => branchTraces(b, res.values, d,
    b.upper && res.branches.findIndex((o) => o.upper && o.mode === b.mode) === j)), nominal, neutral],
    layout(title, range), plotConfig(`locus-${d}`));
  return groups;
}
