"""Every relative link in README.md and docs/ resolves: to a file or folder of the
repository, and to a heading of that page when it names one (``page.md#anchor``)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: The README, the docs and every committed report under docs/results/ (their figures).
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")),
         *sorted((ROOT / "docs" / "results").rglob("*.md")),
         *sorted((ROOT / "docs" / "notebook").glob("*.md"))]
LINK = re.compile(r"(?<!\!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"```.*?```", re.S)


def _anchors(page: Path) -> set[str]:
    """GitHub's heading anchors: lower case, punctuation dropped, spaces to dashes."""
    out = set()
    for line in FENCE.sub("", page.read_text(encoding="utf-8")).splitlines():
        if line.startswith("#"):
            text = line.lstrip("#").strip().lower()
            text = re.sub(r"[^\w\- ]", "", text)
            out.add(text.replace(" ", "-"))
    return out


def _links(page: Path) -> list[str]:
    text = FENCE.sub("", page.read_text(encoding="utf-8"))
    text = re.sub(r"`[^`]*`", "", text)  # code spans are not links
    return [a or b for a, b in LINK.findall(text)]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_resolves(page: Path) -> None:
    bad = []
    for target in _links(page):
        if re.match(r"^[a-z]+:", target) or target.startswith("#") and not target[1:]:
            continue  # a URL (http:, mailto:) or an empty anchor
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            bad.append(f"{target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in _anchors(dest):
            bad.append(f"{target}: no heading #{anchor} in {dest.name}")
    assert not bad, bad


def test_the_pages_exist_and_say_what_they_are_for() -> None:
    names = {p.name for p in PAGES}
    assert {"README.md", "plant.md", "protocol.md", "baselines.md", "training.md",
            "performance.md", "robustness.md", "architecture.md", "spin-control.md"} <= names
    for page in PAGES[1:]:
        lines = [ln for ln in page.read_text(encoding="utf-8").splitlines() if ln.strip()]
        assert lines[0].startswith("# ") and len(lines) > 2, page.name


def test_docs_results_holds_generated_output_only():
    """Trial logs and design history live in docs/notebook/; docs/results/ only what the
    harness, the bench scripts, `washenv curves` and `washenv search` write."""
    results = ROOT / "docs" / "results"
    pages = sorted(p.relative_to(results) for p in results.rglob("*.md"))
    assert pages and all((len(p.parts) == 2 and p.name in ("report.md", "per_seed.md"))
                         or (len(p.parts) == 3 and p.parts[0] == "search"
                             and p.name == "search.md") for p in pages), pages
    assert not list(results.glob("*.md"))
