"""The README is a front door, and every page it leads to is there: README.md stays short, and
every relative link in it and in docs/*.md points to a file that exists."""

from __future__ import annotations

import re
from pathlib import Path

import pytest


def repo_root() -> Path:
    """The folder holding pyproject.toml, found by walking up from this file."""
    for folder in Path(__file__).resolve().parents:
        if (folder / "pyproject.toml").is_file():
            return folder
    raise AssertionError(f"no pyproject.toml above {__file__}")


REPO = repo_root()
README = REPO / "README.md"
MAX_README_LINES = 300
# [text](target) and ![alt](target), the text possibly across lines; a target may carry a title
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)
INLINE_CODE = re.compile(r"`[^`\n]*`")


def pages() -> list[Path]:
    return [README, *sorted((REPO / "docs").glob("*.md"))]


def relative_links(page: Path) -> list[str]:
    """The link targets of ``page`` that are neither web addresses nor anchors in the page,
    outside code blocks and inline code (where brackets are code, not links)."""
    text = INLINE_CODE.sub("", FENCE.sub("", page.read_text(encoding="utf-8")))
    targets = [m.group(1) for m in LINK.finditer(text)]
    return [t for t in targets
            if not re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", t)  # http:, https:, mailto: ...
            and not t.startswith("#")]


def test_the_readme_is_short():
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) <= MAX_README_LINES, (
        f"README.md has {len(lines)} lines (at most {MAX_README_LINES}): move reference material "
        "to a page under docs/ and link it")


def test_the_readme_links_every_docs_page():
    text = README.read_text(encoding="utf-8")
    missing = [p.name for p in sorted((REPO / "docs").glob("*.md")) if f"(docs/{p.name}" not in text]
    assert not missing, f"README.md links no {missing}"


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(REPO)))
def test_every_relative_link_points_to_a_file_that_exists(page):
    links = relative_links(page)
    if page == README:
        assert links, "README.md links no page at all: the pattern finds no link"
    broken = [t for t in links if not (page.parent / t.split("#", 1)[0]).exists()]
    assert not broken, f"{page.relative_to(REPO)} links to missing files: {broken}"


def test_the_link_pattern_reads_what_markdown_reads(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("see [a\npage](docs/a.md#part), ![a picture](pics/p.png \"title\"), "
                    "[a site](https://example.org), [here](#top), `[code](not/a/link.md)`\n"
                    "```sh\n[x](not/a/link.md)\n```\n", encoding="utf-8")
    assert relative_links(page) == ["docs/a.md#part", "pics/p.png"]
