// Plot configuration shared by every view: PNG from the toolbar, and the plotted data as CSV; and the one escape
// of user text (names, notes, file names) for anything Plotly draws.
import { download } from "./dom.js";

// Plotly reads its labels (titles, legend entries, hover text, axis and colour-bar titles, annotations) as a subset
// of HTML: <b>, <i>, <a href>, <br>, <span style> and character references (plotly.js src/lib/svg_text_utils.js),
// and a hover template reads %{...}. A user's string written with &, <, >, quotes and % as numeric character
// references is drawn as typed and can open no tag, link or template field. Every view wraps user text in it
// (customdata shown through %{customdata[i]} too); text set with textContent needs no escape.
export function plotText(s) {
  return String(s ?? "").replace(/[&<>"'%]/g, (c) => `&#${c.charCodeAt(0)};`);
}

// The inverse of plotText, for the CSV of a plot's data (a name there as the user typed it).
export function plainText(s) {
  return String(s ?? "").replace(/&#(\d+);/g, (_, n) => String.fromCharCode(Number(n)));
}

function csvOf(gd) {
  const rows = [["trace", "x", "y"]];
  for (const t of gd.data || []) {
    if (!t.x || !t.y) continue;
    const name = plainText(t.name || "").replaceAll('"', "'");
    for (let i = 0; i < t.x.length; i += 1) rows.push([`"${name}"`, t.x[i], t.y[i]]);
  }
  return rows.map((r) => r.join(",")).join("\n") + "\n";
}

export function plotConfig(name) {
  return {
    responsive: true, displaylogo: false,
    // plotly.js 4's "Share chart..." uploads the figure to Plotly Cloud: never offered for a store's data
    modeBarButtonsToRemove: ["sendChartToCloud"],
    toImageButtonOptions: { format: "png", filename: `stabdb-${name}` },
    modeBarButtonsToAdd: [{
      name: "Download the plotted data as CSV",
      icon: Plotly.Icons.disk,
      click: (gd) => download(new Blob([csvOf(gd)], { type: "text/csv" }), `stabdb-${name}.csv`),
    }],
  };
}
