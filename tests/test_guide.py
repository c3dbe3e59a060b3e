"""docs/designing.md, the guide to writing designs: its YAML is what docs/designs/ holds, every
complete design in it compiles, its three worked examples learn and walk, the messages it quotes
are modkit's, and every picture it shows (one per shipped design too) was rendered by modkit
from the design as it is now."""

from __future__ import annotations

import re
from functools import cache

import numpy as np
import pytest
import yaml
from conftest import DESIGNS, REPO, compiled

from modkit import compile_design
from modkit.cli.design_commands import limb_rows
from modkit.controller.twitch import TwitchProtocol
from modkit.design.dsl import parse_design
from modkit.report.render import is_modkit_picture, picture_comment, picture_text
from modkit.sim.learning import learn
from modkit.sim.walking import WalkSettings, summarize, walk, walk_failure

DOCS = REPO / "docs"
GUIDE = DOCS / "designing.md"
# a complete design is marked by the comment before its block: design (compiled) or example (walked)
BLOCK = re.compile(r"(?:<!-- (design|example): (\S+) -->\n)?```yaml\n(.*?)```", re.S)
WALK = 12.0  # s of walking per example: enough for a trot to settle (the guide's numbers are 60 s)


@cache
def blocks() -> list[tuple[str | None, str | None, str]]:
    return [(m.group(1), m.group(2), m.group(3)) for m in BLOCK.finditer(GUIDE.read_text())]


def marked(kind: str) -> list[tuple[str, str]]:
    return [(file, text) for k, file, text in blocks() if k == kind and file]


def test_the_guide_has_three_worked_examples_and_every_yaml_block_is_yaml():
    assert [file for file, _ in marked("example")] == ["designs/crawler.yaml", "designs/sixleg.yaml",
                                                        "designs/starfish.yaml"]
    for _, _, text in blocks():
        yaml.safe_load(text)


@pytest.mark.parametrize("file,text", marked("design") + marked("example"),
                         ids=[f for f, _ in marked("design") + marked("example")])
def test_each_complete_design_in_the_guide_is_its_file_and_compiles(file, text):
    path = DOCS / file
    assert path.read_text() == text, f"the guide's {file} and the file differ"
    c = compile_design(parse_design(text, str(path)))
    assert c.name == path.stem  # `modkit render -o docs/designs/` names the picture after it
    picture = path.with_suffix(".png")
    render = f"render it: modkit render docs/{file} -o docs/designs/"
    assert is_modkit_picture(picture), render
    assert picture_text(picture).get("Comment") == picture_comment(c), "stale: " + render
    assert f"]({file[:-5]}.png)" in GUIDE.read_text()  # the guide shows it


@pytest.mark.parametrize("file,text", marked("example"), ids=[f for f, _ in marked("example")])
def test_each_worked_example_learns_and_walks_forward(file, text):
    c = compile_design(parse_design(text, str(DOCS / file)))
    assert [w.code for w in c.warnings] == []
    learning = learn(c, seed=0, protocol=TwitchProtocol(cycles=1), record_history=False)  # cheap
    record = walk(c, learning.k, learning.sigma, np.zeros(len(c.limb_map.limbs)),
                  WalkSettings(duration=WALK))
    assert record.failure is None, record.failure
    summary = summarize(record)
    assert walk_failure(record, summary) is None
    assert summary.speed > 0.03 and summary.distance > 0.15, (summary.speed, summary.distance)
    if c.name == "crawler":
        assert summary.gait == "(R1L2)(R2L1)"  # "it trots"


def test_every_guide_design_file_is_in_the_guide():
    files = {f"designs/{p.name}" for p in (DOCS / "designs").glob("*.yaml")}
    assert files == {file for file, _ in marked("design") + marked("example")}


@pytest.mark.parametrize("name", DESIGNS)
def test_every_shipped_design_has_an_up_to_date_picture_in_the_docs(name):
    picture = DOCS / "designs" / f"{name}.png"
    render = f"render it: modkit render designs/{name}.yaml -o docs/designs/"
    assert is_modkit_picture(picture), render
    assert picture_text(picture).get("Comment") == picture_comment(compiled(name)), "stale: " + render
    assert f"(designs/{name}.png)" in GUIDE.read_text()


def test_every_picture_the_guide_shows_is_there():
    for target in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", GUIDE.read_text()):
        assert is_modkit_picture(DOCS / target), target


def test_the_messages_the_guide_quotes_are_modkits():
    guide = GUIDE.read_text()
    turns = compile_design(parse_design((DOCS / "designs" / "turns.yaml").read_text(), "turns.yaml"))
    quoted = [line for line in guide.splitlines() if line.startswith("turns.yaml:15:10: warning:")]
    assert quoted == [str(w) for w in turns.warnings if w.subject == "hip_0"]
    plain = (DOCS / "designs" / "starfish.yaml").read_text().split("\nservos:")[0] + "\n"
    starfish = compile_design(parse_design(plain, "starfish.yaml"))
    for w in starfish.warnings:
        assert str(w).split("; ")[0] + "; ..." in guide
    crawler = compile_design(REPO / "docs" / "designs" / "crawler.yaml").limb_map
    for limb, ccw, servo, role, sign, *_ in limb_rows(crawler)[:4]:
        assert re.search(rf"^{limb} +{ccw} +{re.escape(servo)} +{role} +{re.escape(sign)} ", guide, re.M)


def test_the_readme_links_the_guide_and_the_schema():
    readme = (REPO / "README.md").read_text()
    assert "(docs/designing.md)" in readme
    assert "# yaml-language-server: $schema=" in readme and "design.schema.json" in readme
