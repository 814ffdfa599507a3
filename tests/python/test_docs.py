"""The documentation is self-contained and says what the code does.

- no file of the repository points outside it (at the specification the package was
  built from, which users of a clone do not have);
- every relative link of README.md and doc/ resolves to a file of the repository, and
  every "doc/model.md, Eq. N" or "section N" reference names an equation or section
  that doc/model.md has;
- each doc page lists exactly the global vector, global array and per-atom outputs that
  its style has (f_ID[1] ... f_ID[N], c_ID[n] for the pair through compute pair), with N
  read from a real LAMMPS instance holding all five styles;
- LICENSE, CITATION.cff and src/USER-BEDLOAD/README exist and say what they must.
"""

import re
import subprocess
from pathlib import Path

import pytest

from scenes import instance, script

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "doc"

# written in two parts so that this file does not mention them itself
FORBIDDEN = ("../" + "shared", "MODEL" + ".md")


def repository_files():
    """Files of the clone that git tracks or would track (untracked, not ignored), outside
    third_party/."""
    try:
        proc = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"],
                              cwd=REPO, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError) as error:
        pytest.skip(f"not a git checkout: {error}")
    names = sorted(set(proc.stdout.split("\n")) - {""})
    return [REPO / n for n in names if not n.startswith("third_party/") and (REPO / n).is_file()]


def text_of(path):
    """The file's text, or None for a binary file."""
    data = path.read_bytes()
    if b"\0" in data:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def test_no_file_points_outside_the_repository():
    files = repository_files()
    assert any(f.name == "README.md" for f in files)    # the listing works
    offenders = []
    for path in files:
        text = text_of(path)
        if text is None:
            continue
        for number, line in enumerate(text.splitlines(), 1):
            if any(word in line for word in FORBIDDEN):
                offenders.append(f"{path.relative_to(REPO)}:{number}: {line.strip()}")
    assert not offenders, "\n".join(offenders)


# ---------------------------------------------------------------------------------------
# links

MD_LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
# `text <target>`_ or __, not a role such as :doc:`text <name>`
RST_LINK = re.compile(r"(?<![:\w])`[^`<]*<([^`>]+)>`__?")
RST_DIRECTIVE = re.compile(r"^\s*\.\.\s+(?:image|figure|include|literalinclude)::\s*(\S+)",
                           re.MULTILINE)
RST_TARGET = re.compile(r"^\s*\.\.\s+_[^:]+:\s*(\S+)\s*$", re.MULTILINE)


def without_code(text, markdown):
    """Text with code blocks and inline code blanked (links there are not links)."""
    if markdown:
        text = re.sub(r"^```.*?^```", "", text, flags=re.MULTILINE | re.DOTALL)
        return re.sub(r"`[^`\n]*`", "", text)
    # RST: literal blocks and double-backquoted literals
    text = re.sub(r"``[^`\n]*``", "", text)
    out, literal, indent = [], False, 0
    for line in text.splitlines():
        stripped = line.lstrip()
        depth = len(line) - len(stripped)
        if literal:
            if stripped and depth <= indent:
                literal = False
            else:
                continue
        if re.match(r"\.\.\s+(code-block|parsed-literal|code|math)::", stripped) or \
                (line.rstrip().endswith("::") and not stripped.startswith("..")):
            literal, indent = True, depth
        out.append(line)
    return "\n".join(out)


def relative_links(path):
    """(target, resolved path) of every relative link in a .md or .rst file."""
    markdown = path.suffix == ".md"
    text = without_code(path.read_text(), markdown)
    if markdown:
        targets = MD_LINK.findall(text)
    else:
        targets = RST_LINK.findall(text) + RST_DIRECTIVE.findall(text) + RST_TARGET.findall(text)
    links = []
    for target in targets:
        if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", target) or target.startswith("#"):
            continue    # a URL (https:, mailto:) or an anchor in the same page
        file_part = target.split("#", 1)[0]
        links.append((target, (path.parent / file_part).resolve()))
    return links


def doc_pages():
    return [REPO / "README.md"] + sorted(DOC.glob("*.md")) + sorted(DOC.glob("*.rst"))


def test_link_extractor_finds_the_known_links():
    readme = {t for t, _ in relative_links(REPO / "README.md")}
    assert "doc/fix_bedload_drag.rst" in readme and "doc/model.md" in readme
    assert "LICENSE" in readme and "CITATION.cff" in readme
    drag = {t for t, _ in relative_links(DOC / "fix_bedload_drag.rst")}
    assert "model.md" in drag                      # `doc/model.md <model.md>`_
    assert not any("fix_nve_sphere" in t for t in drag)    # :doc: roles are LAMMPS's pages


@pytest.mark.parametrize("page", doc_pages(), ids=lambda p: p.name)
def test_relative_links_resolve(page):
    broken = [f"{target} -> {resolved}" for target, resolved in relative_links(page)
              if not resolved.exists() or REPO.resolve() not in resolved.parents]
    assert not broken, f"{page.relative_to(REPO)}: broken links:\n" + "\n".join(broken)


MODEL_EQ = re.compile(r"model\.md,? Eqs?\. ?(\d+)(?:\s*-\s*(\d+))?")
MODEL_SECTION = re.compile(r"model\.md,? (?:sec\.|sections?) (\d+)(?:(?:\s*-\s*| and |, )(\d+))?")


def test_model_references_exist_in_model_md():
    model = (DOC / "model.md").read_text()
    equations = {int(n) for n in re.findall(r"\(Eq\. (\d+)\)", model)}
    sections = {int(n) for n in re.findall(r"^## (\d+)\. ", model, re.MULTILINE)}
    assert equations == set(range(1, 8)), equations
    assert sections == set(range(1, 8)), sections
    assert "Choices the paper leaves open" in model
    missing, found = [], 0
    for path in repository_files():
        text = text_of(path)
        if text is None:
            continue
        text = text.replace("\n", " ").replace("#", " ").replace("//", " ")
        text = re.sub(r"\s+", " ", text)
        for pattern, have in ((MODEL_EQ, equations), (MODEL_SECTION, sections)):
            for match in pattern.finditer(text):
                first = int(match.group(1))
                last = int(match.group(2)) if match.group(2) else first
                found += 1
                if not all(n in have for n in range(first, last + 1)):
                    missing.append(f"{path.relative_to(REPO)}: {match.group(0)}")
    assert found > 20    # the references are found at all
    assert not missing, "\n".join(missing)


# ---------------------------------------------------------------------------------------
# outputs of each style against its doc page

LIST_TABLE = re.compile(r"^\.\. list-table:: (.+)$")
TABLE_KINDS = {    # title prefix -> (kind, output name pattern with the index as group 1)
    "Global vector": ("vector", r"f_ID\[(\d+)\]"),
    "Global array": ("array", r"f_ID\[i\]\[(\d+)\]"),
    "Per-atom array": ("peratom", r"f_ID\[(\d+)\]"),
    "Compute pair vector": ("vector", r"c_ID\[(\d+)\]"),
}


def output_tables(page):
    """{kind: [first cell of each row]} of the output list-tables of a doc page."""
    tables = {}
    lines = page.read_text().splitlines()
    for number, line in enumerate(lines):
        match = LIST_TABLE.match(line)
        if not match:
            continue
        kinds = [k for prefix, k in TABLE_KINDS.items() if match.group(1).startswith(prefix)]
        if not kinds:
            continue
        kind, pattern = kinds[0]
        assert kind not in tables, f"{page.name}: two {kind} tables"
        cells = []
        for row in lines[number + 1:]:
            if row and not row.startswith(" "):
                break    # the end of the directive's indented body
            cell = re.match(r"^   \* - (.*)$", row)
            if cell:
                cells.append(cell.group(1).strip())
        header, rows = cells[0], cells[1:]
        assert header == "output", f"{page.name}: {match.group(1)}: header {header!r}"
        indices = []
        for cell in rows:
            found = re.fullmatch(pattern, cell)
            assert found, f"{page.name}: {match.group(1)}: {cell!r} is not {pattern}"
            indices.append(int(found.group(1)))
        tables[kind] = indices
    return tables


SCENE = script("""pair_style bedload/restitution
pair_coeff * * 0.8 0.8
fix fluid all bedload/drag fluid 1.0 0.01 weight 980 0 -1 0 flow log 9.4 0.4 0.5 0.0
fix bed all bedload/wall regular diameter 0.5 restitution 0.7 0.4
fix coll all bedload/collisions histogram 10 0.0 5.0
compute layers all chunk/atom bin/1d y 0.0 0.5 bound y 0.0 5.0 units box
fix prof all ave/chunk 1 5 5 layers vx ave running
fix conv all bedload/converge 5 prof pdf 2 profile 3
fix 2d all enforce2d
compute pairout all pair bedload/restitution
timestep 1e-4
run 10 post no
""", grains=[(1.0, 1.0), (2.0, 1.2)], box=(0, 10, -0.5, 5), boundary="p f p",
               ghost_velocities=True)

# doc page -> how its style is found in the scene
PAGES = {
    "fix_bedload_drag.rst": ("fix", "fluid"),
    "fix_bedload_wall.rst": ("fix", "bed"),
    "fix_bedload_collisions.rst": ("fix", "coll"),
    "fix_bedload_converge.rst": ("fix", "conv"),
    "pair_bedload_restitution.rst": ("compute", "pairout"),
}


@pytest.fixture(scope="module")
def output_sizes():
    """{page: {kind: size}} from a LAMMPS instance holding every style (0: no such output)."""
    from lammps import (LMP_SIZE_COLS, LMP_SIZE_VECTOR, LMP_STYLE_ATOM, LMP_STYLE_GLOBAL)
    lmp = instance()
    try:
        lmp.commands_string(SCENE)

        def size(extract, name, style, what):
            try:
                return int(extract(name, style, what))
            except ValueError:    # NULL: the style has no such output
                return 0

        sizes = {}
        for page, (kind, name) in PAGES.items():
            if kind == "fix":
                sizes[page] = {
                    "vector": size(lmp.extract_fix, name, LMP_STYLE_GLOBAL, LMP_SIZE_VECTOR),
                    "array": size(lmp.extract_fix, name, LMP_STYLE_GLOBAL, LMP_SIZE_COLS),
                    "peratom": size(lmp.extract_fix, name, LMP_STYLE_ATOM, LMP_SIZE_COLS),
                }
            else:
                sizes[page] = {
                    "vector": size(lmp.extract_compute, name, LMP_STYLE_GLOBAL, LMP_SIZE_VECTOR),
                    "array": 0, "peratom": 0,
                }
        yield sizes
    finally:
        lmp.close()


def test_every_style_page_is_checked():
    pages = {p.name for p in DOC.glob("*.rst")}
    assert pages == set(PAGES), pages ^ set(PAGES)


def test_scene_has_the_known_sizes(output_sizes):
    # guards the scene itself: a size that LAMMPS reads as 0 must not pass by accident
    assert output_sizes["fix_bedload_wall.rst"]["vector"] > 0
    assert output_sizes["pair_bedload_restitution.rst"]["vector"] > 0


@pytest.mark.parametrize("page", sorted(PAGES))
def test_doc_lists_every_output(page, output_sizes):
    tables = output_tables(DOC / page)
    text = re.sub(r"\s+", " ", (DOC / page).read_text())
    for kind in ("vector", "array", "peratom"):
        size = output_sizes[page][kind]
        listed = tables.get(kind, [])
        assert listed == list(range(1, size + 1)), (
            f"{page}: the {kind} outputs listed are {listed}, the style has {size}")
    # the numbers the text states agree too
    for pattern, kind in ((r"global vector of (\d+)", "vector"),
                          (r"per-atom array of (\d+) columns", "peratom"),
                          (r"and (\d+) columns", "array"),
                          (r"gives its (\d+) values", "vector")):
        for stated in re.findall(pattern, text):
            assert int(stated) == output_sizes[page][kind], (page, pattern, stated)


# ---------------------------------------------------------------------------------------
# license, citation, package README

def style_names():
    text = (REPO / "src" / "loaders" / "bedload_style_list.h").read_text()
    names = re.findall(r'BEDLOAD_(FIX|PAIR)\("([^"]+)"', text)
    assert len(names) >= 5
    return [("fix " if kind == "FIX" else "pair_style ") + name for kind, name in names]


def test_license():
    text = (REPO / "LICENSE").read_text()
    assert "GPL-2.0-or-later" in text
    assert "GNU GENERAL PUBLIC LICENSE" in text and "Version 2, June 1991" in text
    assert "END OF TERMS AND CONDITIONS" in text    # the whole text, not only its title


def test_citation_cff():
    text = (REPO / "CITATION.cff").read_text()
    assert re.search(r"^cff-version: 1\.2\.0$", text, re.MULTILINE)
    assert re.search(r"^type: software$", text, re.MULTILINE)
    assert "license: GPL-2.0-or-later" in text
    assert "Role of inter-particle collision in bed-load transport" in text
    for author in ("Gotoh", "Tsujimoto", "Nakagawa"):
        assert author in text
    try:
        import yaml
    except ImportError:
        return
    data = yaml.safe_load(text)
    assert data["cff-version"] == "1.2.0" and data["title"] and data["authors"]
    assert any(r["type"] == "article" and r["year"] == 1994 for r in data["references"])


def test_package_readme():
    text = " ".join((REPO / "src" / "USER-BEDLOAD" / "README").read_text().split())
    for style in style_names():
        assert style in text, style
    assert "Role of inter-particle collision in bed-load transport" in text
    assert "README.md" in text and "issue tracker" in text


# -- the README's first input script runs as printed ----------------------------------------

def test_readme_first_input_script_runs(tmp_path):
    """The script of README.md, "A first input script", saved where the README says (a
    folder of the clone's top level, which includes ../potentials), run for 1 s instead of
    20: the 100 grains stay above the bed plane, hop and collide."""
    from bedload import readers, runner
    text = (REPO / "README.md").read_text()
    found = re.search(r"## A first input script.*?```\n(.*?)```", text, re.S)
    assert found, "README.md: no script under 'A first input script'"
    script = found.group(1)
    assert "round(20.0/v_dt)" in script
    (tmp_path / "potentials").symlink_to(REPO / "potentials")
    folder = tmp_path / "first"
    folder.mkdir()
    (folder / "in.first").write_text(script.replace("round(20.0/v_dt)", "round(1.0/v_dt)"))
    out = runner.run("lmp_bedload", folder / "in.first").stdout
    frames = readers.read_frames(folder / "grains.dump")
    last = frames[-1]
    assert last.natoms == 100 and (last["y"] > 0).all()
    rows = [line.split() for line in out.splitlines() if re.match(r"\s+\d+\s+[\d.]+\s+\d+", line)]
    step, _, contacts, hops, collisions = (float(v) for v in rows[-1])
    assert contacts > 100 and hops > 100 and collisions > 10


# -- every Python name the pages give exists --------------------------------------------------

PYTHON_NAME = re.compile(r"\bbedload(?:\.[A-Za-z_][A-Za-z0-9_]*)+")
FROM_IMPORT = re.compile(r"from (bedload(?:\.\w+)*) import ([\w, ]+)")


@pytest.mark.parametrize("page", doc_pages(), ids=lambda p: p.name)
def test_python_names_in_the_pages_exist(page):
    """`bedload.readers.DumpFile`, `from bedload.readers import DumpFile, ...`: each name a
    page gives resolves in the package (file names such as bedload.sh are not names)."""
    import importlib
    text = page.read_text()
    names = {m.group(0) for m in PYTHON_NAME.finditer(text)}
    for m in FROM_IMPORT.finditer(text):
        names.update(f"{m.group(1)}.{n.strip()}" for n in m.group(2).split(",") if n.strip())
    missing = []
    for name in sorted(names):
        parts = name.split(".")
        if parts[1] in ("sh", "so", "py", "md", "rst", "cgs", "toml", "json", "txt", "dump",
                        "events", "data"):
            continue
        target = importlib.import_module("bedload")
        for attribute in parts[1:]:
            if hasattr(target, attribute):
                target = getattr(target, attribute)
                continue
            try:    # a module of the package not imported yet
                target = importlib.import_module(f"{target.__name__}.{attribute}")
            except (ImportError, AttributeError):
                missing.append(name)
                break
    assert not missing, f"{page.name}: names that do not exist: {missing}"
