// Written by `python -m app.plot_style` from app/plot_style.py (the one definition): do not edit by hand.
export const STYLE = {
 "coefficient_colours": {
  "Cm_q": "#1f77b4",
  "Cm_alphadot": "#ff7f0e",
  "Cm_alpha": "#2ca02c",
  "Cm_q+Cm_alphadot": "#9467bd",
  "CL_alpha": "#d62728",
  "CL_q": "#8c564b",
  "CL_alphadot": "#e377c2",
  "CL": "#d62728",
  "CD": "#7f7f7f",
  "Cm": "#2ca02c",
  "Cn_r": "#17becf",
  "Cn_beta": "#bcbd22",
  "Cn_p": "#7b4173",
  "Cl_p": "#393b79",
  "Cl_beta": "#637939",
  "Cl_r": "#8c6d31",
  "CY_beta": "#843c39",
  "Cl_da": "#3182bd",
  "Cn_dr": "#e6550d"
 },
 "palette": [
  "#1f77b4",
  "#ff7f0e",
  "#2ca02c",
  "#d62728",
  "#9467bd",
  "#8c564b",
  "#e377c2",
  "#17becf",
  "#bcbd22",
  "#393b79",
  "#637939",
  "#8c6d31",
  "#843c39",
  "#7b4173"
 ],
 "kind_dash": {
  "measured": "solid",
  "cfd": "dash",
  "estimated": "dot",
  "illustrative": "dashdot"
 },
 "kind_words": {
  "measured": "measured",
  "cfd": "CFD",
  "estimated": "estimated",
  "illustrative": "illustrative"
 },
 "source_markers": [
  "circle",
  "square",
  "diamond",
  "triangle-up",
  "triangle-down",
  "cross",
  "x",
  "star",
  "pentagon",
  "hexagon"
 ],
 "mode_colours": {
  "short_period": "#1f77b4",
  "phugoid": "#17becf",
  "dutch_roll": "#d62728",
  "roll": "#2ca02c",
  "spiral": "#9467bd",
  "roll_spiral": "#8c564b",
  "coupled": "#7f7f7f"
 },
 "mode_words": {
  "short_period": "short period",
  "phugoid": "phugoid",
  "dutch_roll": "Dutch roll",
  "roll": "roll subsidence",
  "spiral": "spiral",
  "roll_spiral": "roll–spiral (coupled)",
  "coupled": "coupled"
 },
 "variable_symbols": {
  "alpha": "α",
  "alphadot": "α̇",
  "beta": "β",
  "betadot": "β̇",
  "qdot": "q̇",
  "de": "δe",
  "da": "δa",
  "dr": "δr"
 }
};
