// Dashboard entry: one view at a time, the view is part of the URL state.
import { showCompare } from "./compare.js";
import { showCurves } from "./curves.js";
import { showEnvelope } from "./envelope.js";
import { showIngest } from "./ingest.js";
import { showModes } from "./modes.js";
import { showReduce } from "./reduce.js";
import { setKey, showError } from "./api.js";

const VIEWS = { curves: showCurves, compare: showCompare, modes: showModes, envelope: showEnvelope, ingest: showIngest, reduce: showReduce };

async function show(view) {
  const name = VIEWS[view] ? view : "curves";
  showError("");
  for (const v of Object.keys(VIEWS)) {
    document.getElementById(`view-${v}`).hidden = v !== name;
    document.getElementById(`tab-${v}`).setAttribute("aria-current", v === name ? "page" : "false");
  }
  const q = new URLSearchParams(location.search);
  if (q.get("view") !== name) {
    const keep = q.get("view") === null || q.get("view") === name ? q : new URLSearchParams();
    keep.set("view", name);
    history.replaceState(null, "", `${location.pathname}?${keep}`);
  }
  await VIEWS[name]();
  document.body.dataset.view = name;
}

const keyInput = document.getElementById("api-key");
keyInput.value = sessionStorage.getItem("stabdb-key") || "";
keyInput.addEventListener("change", () => setKey(keyInput.value.trim()));
document.querySelectorAll("nav button").forEach((b) => b.addEventListener("click", () => show(b.dataset.view)));
show(new URLSearchParams(location.search).get("view") || "curves");
