"""The README (a front page) and the manual pages next to what they document stay
consistent with the tree: links resolve, the architecture page lists every folder,
the scene manual names every key and scene, the front page keeps its contract."""
import json
import os
import pathlib
import re
import unicodedata

SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))

# Folders whose Markdown files are manual pages (build trees, venvs and outputs are not).
MANUAL_DIRS = ["app", "lib", "scenes", "schemas", "tests", "tools"]

LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(([^()\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^\s*(```|~~~)")


def prose_lines(text):
    """The lines outside fenced code blocks, with inline code spans blanked."""
    inside = False
    for line in text.splitlines():
        if FENCE.match(line):
            inside = not inside
            continue
        if not inside:
            yield re.sub(r"`[^`]*`", "``", line)


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link's text
    text = text.replace("`", "").strip().lower()
    kept = "".join(c for c in text if c in " -_" or unicodedata.category(c)[0] in "LN")
    return kept.replace(" ", "-")


def real_anchors(path):
    """The anchors of every heading outside fenced code, GitHub style (a repeated heading gets -1, -2, ...)."""
    found, seen, inside = set(), {}, False
    for line in path.read_text().splitlines():
        if FENCE.match(line):
            inside = not inside
            continue
        m = None if inside else re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if m:
            base = slug(m.group(2))
            n = seen.get(base, 0)
            seen[base] = n + 1
            found.add(base if n == 0 else f"{base}-{n}")
    return found


def links(path):
    for line in prose_lines(path.read_text()):
        for target in LINK.findall(line):
            yield target


def manual_pages():
    """README.md, every page it links to (transitively), and every Markdown file in the source folders."""
    pages = {SRC / "README.md"}
    for top in MANUAL_DIRS:
        pages.update(p for p in (SRC / top).rglob("*.md"))
    todo = list(pages)
    while todo:
        page = todo.pop()
        for target in links(page):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                continue
            file = (page.parent / target.split("#", 1)[0]).resolve()
            if file.suffix == ".md" and file.is_file() and file not in pages:
                pages.add(file)
                todo.append(file)
    return sorted(pages)


def test_manual_pages_exist():
    for page in ["README.md", "scenes/README.md", "app/README.md", "lib/physim/README.md",
                 "lib/physim/output/README.md", "tools/bench/README.md", "tests/README.md"]:
        assert (SRC / page).is_file(), page


def test_every_relative_link_resolves():
    """Every relative Markdown link of the README and the manual points to an existing
    file inside the repository and, with #anchor, to a heading of that file."""
    root = SRC.resolve()
    broken = []
    for page in manual_pages():
        for target in links(page):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                continue
            file_part, _, anchor = target.partition("#")
            file = (page.parent / file_part).resolve() if file_part else page.resolve()
            where = f"{page.relative_to(SRC)}: {target}"
            if not file.exists():
                broken.append(f"{where} (no such file)")
            elif root not in file.parents and file != root:
                broken.append(f"{where} (outside the repository)")
            elif anchor and file.suffix == ".md" and anchor not in real_anchors(file):
                broken.append(f"{where} (no such heading)")
    assert not broken, "\n".join(broken)


def test_no_page_sends_the_reader_outside_the_project():
    for page in manual_pages():
        text = page.read_text()
        assert "../shared" not in text, page
        assert "DESIGN.md" not in text, page


def test_front_page_is_a_front_page():
    text = (SRC / "README.md").read_text()
    assert len(text.splitlines()) <= 300
    # The quick start's two commands are the project's contract (.ci/run calls the second).
    assert re.search(r"^\./tools/run\.sh\b", text, flags=re.M)
    assert re.search(r"^\./tools/test\.sh\b", text, flags=re.M)
    for page in ["scenes/README.md", "app/README.md", "lib/physim/README.md",
                 "lib/physim/output/README.md", "tools/bench/README.md", "tests/README.md"]:
        assert f"]({page})" in text, f"the front page's map does not link {page}"


def test_front_page_lists_every_exit_code():
    status = (SRC / "lib" / "physim" / "core" / "status.hpp").read_text()
    codes = re.findall(r"^\s*k\w+ = (\d+),", status.split("enum class ExitCode", 1)[1], flags=re.M)
    assert codes
    table = (SRC / "README.md").read_text().split("## Exit codes", 1)[1]
    listed = re.findall(r"^\| (\d+) \|", table, flags=re.M)
    assert sorted(map(int, listed)) == sorted(map(int, codes))


def test_architecture_source_layout_matches_the_tree():
    """The architecture page's source layout names every folder under lib/physim/ and no other."""
    text = (SRC / "lib" / "physim" / "README.md").read_text()
    layout = text.split("## Source layout", 1)[1].split("```", 2)[1]
    listed = set(re.findall(r"^lib/physim/([a-z_]+)/", layout, flags=re.M))
    present = {p.name for p in (SRC / "lib" / "physim").iterdir() if p.is_dir()}
    assert listed == present
    for top in ["app", "scenes", "schemas", "tests", "tools"]:
        assert re.search(rf"^{top}/", layout, flags=re.M), top


def schema_keys(node, schema, depth=0):
    """Every property name of the scene schema, at any depth."""
    if depth > 8 or not isinstance(node, dict):
        return set()
    if "$ref" in node:
        node = schema.get("definitions", {}).get(node["$ref"].split("/")[-1], node)
    keys = set()
    for name, sub in node.get("properties", {}).items():
        keys.add(name)
        keys |= schema_keys(sub, schema, depth + 1)
    for sub in [node.get("items")] + node.get("oneOf", []) + node.get("anyOf", []) + node.get("allOf", []):
        keys |= schema_keys(sub, schema, depth + 1)
    return keys


def code_words(text):
    """Identifiers in inline code spans and in fenced code blocks (YAML examples)."""
    prose, code, inside = [], [], False
    for line in text.splitlines():
        if FENCE.match(line):
            inside = not inside
        elif inside:
            code.append(line)
        else:
            prose.append(line)
    spans = re.findall(r"`([^`]+)`", "\n".join(prose)) + code
    return {w for span in spans for w in re.findall(r"[A-Za-z_][A-Za-z0-9_]*", span)}


def test_scene_manual_names_every_key_and_scene():
    text = (SRC / "scenes" / "README.md").read_text()
    words = code_words(text)
    schema = json.loads((SRC / "schemas" / "scene.schema.json").read_text())
    missing = sorted(k for k in schema_keys(schema, schema) if k not in words)
    assert not missing, f"scene keys not described in scenes/README.md: {missing}"
    scenes = sorted(p.stem for p in (SRC / "scenes").glob("*.yaml"))
    unlisted = [s for s in scenes if f"`{s}`" not in text]
    assert not unlisted, f"scenes not listed in scenes/README.md: {unlisted}"
