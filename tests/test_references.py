"""The repository explains itself: every reference in code resolves inside it (docs/, tests/, app/)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CODE = [p for d in ("app", "tests", "bench", "migrations") for p in (ROOT / d).rglob("*.py")]
# documents outside the repository: the brief's spec, its seed papers, issue numbers
OUTSIDE = re.compile(r"\bSPEC\b(?! *=)|\bseed ?0\d\d\b(?!-)|\b[Ii]ssue ?#?\d+\b|\.\./shared")
DOC_SECTION = re.compile(r"docs/([a-z_]+\.md),? ([A-Z][A-Za-z-]+(?: [a-z][A-Za-z-]*)*)")


def _headings(doc: Path) -> set[str]:
    return {line.lstrip("#").strip() for line in doc.read_text().splitlines() if line.startswith("#")}


def test_code_cites_no_document_outside_the_repository() -> None:
    hits = [f"{p.relative_to(ROOT)}:{i}: {m.group()}" for p in CODE if p.name != "test_references.py"
            for i, line in enumerate(p.read_text().splitlines(), 1) for m in OUTSIDE.finditer(line)]
    assert not hits, hits


def test_every_cited_document_and_section_exists() -> None:
    missing = []
    for p in CODE:
        text = p.read_text()
        for m in re.finditer(r"docs/([a-z_]+\.md)", text):
            if not (ROOT / "docs" / m.group(1)).is_file():
                missing.append(f"{p.relative_to(ROOT)}: docs/{m.group(1)}")
        for m in DOC_SECTION.finditer(text.replace("\n", " ")):
            doc = ROOT / "docs" / m.group(1)
            heads = _headings(doc) if doc.is_file() else set()
            if not any(h.startswith(m.group(2)) or m.group(2).startswith(h) for h in heads):
                missing.append(f"{p.relative_to(ROOT)}: docs/{m.group(1)}, {m.group(2)!r}")
    assert not missing, missing


def test_the_references_cited_by_label_are_in_references_md() -> None:
    refs = (ROOT / "docs" / "references.md").read_text()
    labels = {"Orlik-Rückemann", "SACCON formation CFD", "Delta damping 1953", "AEDC missile sensitivity",
              "Etkin & Reid", "Heffley & Jewell", "Stevens & Lewis", "MIL-F-8785C"}
    used = {lb for lb in labels for p in CODE if lb in p.read_text()}
    assert used and all(f"| {lb} |" in refs for lb in used), used
