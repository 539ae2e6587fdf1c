// The one visual language of every plot (the HTML report uses the same table, app/plot_style.py): colour by
// coefficient, dash by source kind, marker by source, colour by mode, and the legend's words,
// "C_mq · Digital DATCOM (estimated)".
import { STYLE } from "./plot-style.js";

function hash(s) {  // djb2: a name's place in a list, the same in every view and every session
  let h = 5381;
  for (const ch of String(s)) h = ((h * 33) ^ ch.codePointAt(0)) >>> 0;
  return h;
}

// Cm_alphadot → C_mα̇, CL → C_L, Cm_q+Cm_alphadot → C_mq + C_mα̇ (app/plot_style.py coefficient_label)
export function coefficientLabel(name) {
  return String(name).split("+").map((part) => {
    const i = part.indexOf("_");
    const [base, v] = i < 0 ? [part, ""] : [part.slice(0, i), part.slice(i + 1)];
    if (!base.startsWith("C") || base.length < 2) return part;
    return `C_${base.slice(1)}${STYLE.variable_symbols[v] ?? v}`;
  }).join(" + ");
}

export function coefficientColour(name) {
  return STYLE.coefficient_colours[name] ?? STYLE.palette[hash(name) % STYLE.palette.length];
}

export function kindDash(kind) { return STYLE.kind_dash[kind] ?? "solid"; }
export function kindWords(kind) { return STYLE.kind_words[kind] ?? kind; }
export function modeColour(mode) { return STYLE.mode_colours[mode] ?? "#444"; }
export function modeWords(mode) { return STYLE.mode_words[mode] ?? String(mode).replaceAll("_", " "); }

// marker by source: each slug its hashed symbol, the next free one when another source of the plot took it
export function sourceMarkers(slugs) {
  const n = STYLE.source_markers.length;
  const taken = new Set();
  const out = new Map();
  for (const slug of [...new Set(slugs)].sort()) {
    let k = hash(slug) % n;
    for (let tries = 0; taken.has(k) && tries < n; tries += 1) k = (k + 1) % n;
    taken.add(k);
    out.set(slug, STYLE.source_markers[k]);
  }
  return out;
}

// A source as a legend names it: its name up to a colon or a parenthesis ("Digital DATCOM: TOTAL AIRCRAFT" →
// "Digital DATCOM"), at most 48 characters; the slug when the store gave no name.
export function sourceWords(source) {
  const name = (source && source.name) || (source && source.slug) || "";
  const short = name.split(/:| \(/)[0].trim() || name;
  return short.length > 48 ? `${short.slice(0, 47)}…` : short;
}

export function legendText(coefficient, source) {
  return `${coefficientLabel(coefficient)} · ${sourceWords(source)} (${kindWords(source.kind)})`;
}

// line and marker of one (coefficient, source) series; ``markers`` from sourceMarkers over the plot's sources
export function seriesStyle(coefficient, source, markers, colour = coefficientColour(coefficient)) {
  return { line: { color: colour, dash: kindDash(source.kind), width: 2 },
    marker: { symbol: markers.get(source.slug) ?? "circle", color: colour, size: 8 } };
}
