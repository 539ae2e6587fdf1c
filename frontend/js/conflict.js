// An estimate that would overwrite a stored one: the answer is a rejected report whose every error is a conflict
// with a stored value. Instead of failing, the Estimate actions (Curves and Ingest) offer the two ways on: replace
// the stored values (on_conflict=replace) or store the estimate as a new source (a free slug, editable).
import { loadSources } from "./vocab.js";

// The rejected report of an error envelope when it was refused only for conflicts; otherwise null.
export function conflictReport(e) {
  const env = e && e.body && e.body.error;
  const report = env && env.report;
  const details = env ? env.details || [] : [];
  if (!report || report.status !== "rejected" || !details.length) return null;
  return details.every((d) => String(d.message || "").startsWith("conflicts with the stored")) ? report : null;
}

// The first of slug-2, slug-3, … that names no stored source.
async function freeSlug(slug) {
  const taken = await loadSources(true);
  let n = 2;
  const base = slug.replace(/-\d+$/, "").slice(0, 60);
  while (taken.has(`${base}-${n}`)) n += 1;
  return `${base}-${n}`;
}

// Show, in ``box``, what the conflict is and the two ways on; ``resend({onConflict, source})`` runs the estimate
// again. ``prefix`` makes the controls' ids unique per view.
export async function offerConflict(box, report, resend, prefix) {
  const src = (report.sources && report.sources[0]) || "";
  const total = report.error_count ?? 0;
  const text = document.createElement("span");
  text.textContent = `An estimate is already stored as ${src}: ${total} value${total === 1 ? "" : "s"} would be `
    + "overwritten. Replace them, or store this estimate as a new source:";
  const replace = document.createElement("button");
  replace.type = "button"; replace.id = `${prefix}-replace`;
  replace.textContent = `Replace ${src}`;
  const slug = document.createElement("input");
  slug.type = "text"; slug.id = `${prefix}-new-slug`; slug.value = await freeSlug(src || "estimate");
  slug.setAttribute("aria-label", "slug of the new source");
  const fresh = document.createElement("button");
  fresh.type = "button"; fresh.id = `${prefix}-new-source`;
  fresh.textContent = "Store as a new source";
  replace.addEventListener("click", () => resend({ onConflict: "replace", source: src || null }));
  fresh.addEventListener("click", () => resend({ onConflict: "reject", source: slug.value.trim() }));
  const row = document.createElement("span");
  row.className = "conflict-choice";
  row.append(replace, " or ", slug, " ", fresh);
  box.replaceChildren(text, " ", row);
  document.body.dataset.conflictOffered = String(Number(document.body.dataset.conflictOffered || 0) + 1);
}
