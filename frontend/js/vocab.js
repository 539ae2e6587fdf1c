// The store's vocabulary as the views say it: offset keys, the coefficient registry, the sources' names, the unit
// of a coefficient (absolute coefficients are unitless; angle derivatives per rad or per deg), and the words for
// the analysis's quantity codes. How a plot draws them is style.js's.
import { api } from "./api.js";
import { modeWords } from "./style.js";

// what a verdict's or a column's quantity code means to a reader (the API's names stay in the API)
export const QUANTITY_WORDS = { zeta: "damping ratio ζ", wn: "natural frequency ω_n", zeta_wn: "ζω_n",
  t_half: "time to half amplitude T½", t_double: "time to double amplitude T2", cycles_to_half: "cycles to half amplitude C½",
  time_constant: "time constant τ", period: "period", cap: "control anticipation parameter CAP" };

export function quantityWords(code) { return QUANTITY_WORDS[code] ?? String(code).replaceAll("_", " "); }

// "L1: ζ ≥ 0.04; L2: …" → "Level 1: ζ ≥ 0.04; Level 2: …"
export function levelWords(text) { return String(text).replace(/\bL([123])\b/g, "Level $1"); }

// A verdict's tooltip in words: "MIL-F-8785C phugoid zeta" → "MIL-F-8785C phugoid damping ratio ζ (3.2.1.2). Level 1: …"
export function verdictTitle(v) {
  const what = v.criterion.replace(v.mode, modeWords(v.mode)).replace(new RegExp(`\\b${v.quantity}\\b`), quantityWords(v.quantity));
  return `${what} (${v.paragraph}). ${levelWords(v.limits)}`;
}

export function offsetKey(o) { return o.every((v) => v === null) ? "single" : o.join(","); }
export function offsetLabel(key) { return key === "single" ? "single vehicle" : `offset (${key})`; }
export function offsetParams(key) {
  if (key === "single") return {};
  const [x, y, z] = key.split(",");
  return { offset_x: x, offset_y: y, offset_z: z };
}

let registry = null;
export async function loadRegistry() {
  if (!registry) registry = Object.fromEntries((await api("/api/v1/coefficients")).map((c) => [c.name, c]));
  return registry;
}

// "[–]" for absolute coefficients and derivatives by a non-angle variable (non-dimensional), else per rad / per deg
export function unitLabel(reg, name, units = "per_rad") {
  const c = reg[name];
  return c && c.family !== "absolute" && c.per_degree_converts ? (units === "per_deg" ? "per deg" : "per rad") : "–";
}

let sources = null;
// slug → {slug, name, kind} of every source; ``fresh`` after this page stored a new one (an estimate)
export async function loadSources(fresh = false) {
  if (!sources || fresh) sources = new Map((await api("/api/v1/sources")).map((s) => [s.slug, s]));
  return sources;
}

export function selected(sel) { return [...sel.selectedOptions].map((o) => o.value); }
