#!/usr/bin/env python3
"""Every file a document names must exist (docs/*.md, README.md, data/README.shared.md, and the
other READMEs): markdown links [text](path) and `code` spans that are repository paths.

A path with a folder (`data/models/sphere.glb`, `shading/forest.exr` in data/README.shared.md,
`../x.md`) is checked relative to the document's folder and to the repository root; a built
program's path (`bench/geometry_report`) passes when its source (`bench/geometry_report.cpp`)
exists. A bare document name (`design.md`), and in data/README.shared.md any bare data file name
(`suzanne.glb`), must exist somewhere in the repository. Not checked: URLs, anchors (#...), fenced code blocks, and code
spans that are not file names (commands, placeholders with <...> or *, options). In fenced
blocks (commands) every input under data/ or samples/ must exist. And no table may be split by a
blank line (the rows after it would render as a paragraph).
A path that climbs out of the repository (an attack example such as ../../etc/passwd) is not
checked: it names no repository file.
Usage: check_doc_links.py REPO_ROOT   (exit 1, listing every missing file, when one is missing)
"""
import re
import sys
from pathlib import Path

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
CODE = re.compile(r"`([^`\n]+)`")
# Top-level folders of the repository: a code span that starts with one is a repository path.
REPO_FOLDERS = ("sdk/", "cli/", "tests/", "docs/", "data/", "materials/", "samples/", "cmake/", "tools/", "bench/",
                "scripts/", "editor/")
# Names the examples write or that only exist after a build (not part of the repository).
GENERATED = ("build/", "build-")


def documents(root: Path):
    yield from sorted((root / "docs").glob("*.md"))
    for name in ("README.md", "data/README.shared.md", "samples/README.md"):
        if (root / name).is_file():
            yield root / name


# Bare names with these extensions are files a document points at (not options or identifiers).
FILE_EXTENSIONS = {".md", ".cpp", ".hpp", ".py", ".cmake", ".json", ".exr", ".hdr", ".png", ".jpg", ".glb", ".gltf",
                   ".off", ".ply", ".obj", ".xyz", ".avi", ".yml", ".yaml", ".glsl", ".vert", ".frag", ".lua", ".sh"}


def candidate_paths(text: str, doc: Path):
    for m in LINK.finditer(text):
        target = m.group(1)
        if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            continue  # a URL or an anchor in the same page
        yield target.split("#", 1)[0], "link"
    for m in CODE.finditer(text):
        span = m.group(1).strip()
        # Only a single token that is clearly a file or folder name.
        if not span or " " in span or any(c in span for c in "<>*?{}$|=,:;'\"()[]%@"):
            continue
        if span.startswith(GENERATED) or span.startswith("-"):
            continue
        if span.startswith("/"):
            continue  # a path on the user's machine (/dev/video0)
        if "/" in span:
            first = span.split("/", 1)[0]
            if span.startswith(REPO_FOLDERS) or first in ("..", ".") or (doc.parent / first).is_dir():
                yield span, "path"
        elif Path(span).suffix.lower() == ".md" or (doc.name == "README.shared.md" and Path(span).suffix.lower() in FILE_EXTENSIONS):
            # Documents by name anywhere; any data file by name in the data catalogue. (Elsewhere a
            # bare name is often a file an example writes: frame.json, cross_preview.png.)
            yield span, "name"


def repository_names(root: Path):
    names = set()
    for p in root.rglob("*"):
        rel = p.relative_to(root).parts
        if rel and (rel[0].startswith((".", "build")) or "node_modules" in rel):
            continue
        names.add(p.name)
    return names


def exists(path: Path) -> bool:
    if path.exists():
        return True
    # A built program named by its path (bench/geometry_report): its source is there.
    return path.parent.is_dir() and any(path.parent.glob(path.name + ".*"))


def inside_repository(path: Path, root: Path) -> bool:
    resolved = path.resolve(strict=False)
    return resolved == root or root in resolved.parents


def broken_tables(text: str):
    """Table rows after a blank line that continue the table above without a header of their own:
    markdown ends a table at a blank line, so those rows render as a stray paragraph."""
    lines = text.split("\n")
    for i in range(2, len(lines)):
        if lines[i].startswith("|") and not lines[i - 1].strip() and lines[i - 2].startswith("|"):
            separator = i + 1 < len(lines) and re.match(r"^\|\s*:?-{3,}", lines[i + 1])
            if not separator:
                yield i + 1, lines[i][:60]


def main() -> int:
    root = Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
    missing = []
    checked = 0
    names = repository_names(root)
    for doc in documents(root):
        text = doc.read_text(encoding="utf-8")
        for line_number, row in broken_tables(re.sub(r"```.*?```", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)):
            checked += 1
            missing.append(f"{doc.relative_to(root)}:{line_number}: a blank line splits the table above from '{row}…'")
        # Fenced code blocks are commands and output: only the inputs they read from the
        # repository's data/ and samples/ must exist (an example's outputs need not).
        for block in re.findall(r"```.*?```", text, flags=re.S):
            for m in re.finditer(r"(?<![\w/.-])((?:data|samples)/[^\s,:;'\"`)]+)", block):
                checked += 1
                if not exists(root / m.group(1)):
                    missing.append(f"{doc.relative_to(root)}: example input '{m.group(1)}' does not exist")
        text = re.sub(r"```.*?```", "", text, flags=re.S)
        for path, kind in candidate_paths(text, doc):
            if not path:
                continue
            checked += 1
            if kind == "name":
                found = path in names
            else:
                # Only places inside the repository count: a path that climbs out of it (the
                # hostile '../../etc/passwd' in reliability.md) is an example, not a reference,
                # and whether it exists would depend on where the checkout lies.
                inside = [c for c in (doc.parent / path, root / path) if inside_repository(c, root)]
                if not inside:
                    checked -= 1
                    continue
                found = any(exists(c) for c in inside)
            if not found:
                missing.append(f"{doc.relative_to(root)}: {kind} '{path}' does not exist")
    for line in missing:
        print(line)
    print(f"check_doc_links: {checked} references checked, {len(missing)} missing")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
