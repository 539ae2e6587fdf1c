// Ingest view: dry run with the rejected cells in a table, then commit; batches with rollback.
import { api, ApiError, showError } from "./api.js";
import { conflictReport, offerConflict } from "./conflict.js";
import { $, cell } from "./dom.js";

let ready = false;

async function send(dryRun) {
  showError("");
  const file = $("i-file").files[0];
  if (!file) { showError("Choose a CSV file first."); return; }
  const form = new FormData();
  form.append("file", file);
  form.append("on_conflict", $("i-conflict").value);
  form.append("dry_run", String(dryRun));
  for (const key of ["configuration", "source"]) {
    const v = $(`i-${key}`).value.trim();
    if (v) form.append(key, v);
  }
  const fmt = $("i-format").value;
  if (fmt === "estimate" && $("i-case").value.trim()) form.append("case", $("i-case").value.trim());
  let body;
  let ok = true;
  try {
    const path = fmt === "csv" ? "/api/v1/ingest" : fmt === "estimate" ? "/api/v1/estimate/datcom" : `/api/v1/import/${fmt}`;
    body = await api(path, { form });
  } catch (e) {
    if (!(e instanceof ApiError) || !e.body) throw e;
    body = e.body; ok = false;  // a rejected file: its report and the cells at fault ride in the error envelope
    const conflict = fmt === "estimate" ? conflictReport(e) : null;
    if (conflict) {  // an estimate already stored there: replace it, or store this one as a new source
      $("i-errors").tBodies[0].replaceChildren();
      $("i-commit").disabled = true;
      await offerConflict($("i-status"), conflict, ({ onConflict, source }) => {
        $("i-conflict").value = onConflict;
        if (source) $("i-source").value = source;
        send(dryRun).catch((err) => showError(`Could not estimate: ${err.message}`));
      }, "i-estimate");
      document.body.dataset.ingestChecked = String(Number(document.body.dataset.ingestChecked || 0) + 1);
      return;
    }
  }
  const report = body.error ? body.error.report : body;
  const errors = body.error ? body.error.details : [];
  $("i-errors").tBodies[0].replaceChildren(...errors.map((e) => {
    const tr = document.createElement("tr");
    tr.append(cell(e.line, "num"), cell(e.column), cell(e.value == null ? "" : String(e.value)), cell(e.message));
    return tr;
  }));
  if (!report) { showError(body.error ? body.error.message : "The server gave no report."); return; }
  const total = report.error_count ?? errors.length;
  const where = report.configurations ? ` → ${report.configurations.join(", ")} / ${report.sources.join(", ")}` : "";
  $("i-status").textContent = `${report.file_name}: ${report.status} — ${report.message}${where}`
    + (total ? ` (${total} error${total === 1 ? "" : "s"}; the file was not written)` : "")
    + (report.notes && report.notes.length ? `. Not stored: ${report.notes.join("; ")}` : "");
  $("i-commit").disabled = !(dryRun && ok && report.status === "dry_run");
  document.body.dataset.ingestChecked = String(Number(document.body.dataset.ingestChecked || 0) + 1);
  if (!dryRun) await batches();
}

async function batches() {
  const list = await api("/api/v1/ingest");
  const items = list.items || list;
  $("i-batches").tBodies[0].replaceChildren(...items.map((b) => {
    const tr = document.createElement("tr");
    tr.append(cell(b.id, "num"), cell(b.file_name), cell(b.status), cell(b.rows_inserted, "num"), cell(b.created_at));
    const td = document.createElement("td");
    if (b.status === "committed") {
      const btn = document.createElement("button");
      btn.type = "button"; btn.textContent = "Roll back"; btn.setAttribute("aria-label", `roll back batch ${b.id}`);
      btn.addEventListener("click", async () => {
        // a rollback removes every value of the batch (restoring what it replaced): asked once, never in one click
        if (!window.confirm(`Roll back batch ${b.id} (${b.file_name}, ${b.rows_inserted} rows)? Its values are removed and `
          + "any it replaced are restored.")) return;
        try { await api(`/api/v1/ingest/${b.id}`, { method: "DELETE" }); await batches(); } catch (e) { showError(`Could not roll back: ${e.message}`); }
      });
      td.append(btn);
    }
    tr.append(td);
    return tr;
  }));
}

export async function showIngest() {
  if (!ready) {
    ready = true;
    $("i-dry").addEventListener("click", () => send(true).catch((e) => showError(`Could not check the file: ${e.message}`)));
    $("i-commit").addEventListener("click", () => send(false).catch((e) => showError(`Could not ingest the file: ${e.message}`)));
    for (const id of ["i-file", "i-format", "i-configuration", "i-source", "i-case"]) {
      $(id).addEventListener("change", () => { $("i-commit").disabled = true; });
    }
  }
  try { await batches(); } catch (e) { showError(`Could not list the batches: ${e.message}`); }
}
