#!/usr/bin/env python3
"""Writes the key tables of docs/scene-reference.md from the scene schema.

Usage: scripts/update_scene_reference.py DEM   (DEM: a built `dem`, e.g. build/openmp/bin/dem)

`DEM show --keys` prints every table of src/scene/scene_keys_*.cpp between `<!-- keys: ID -->`
and `<!-- /keys -->` lines; this script puts each one into the block of the same ID in the
page, leaving the prose around them as it is. The unit test SceneReference.PageHoldsTheSchema
fails while the page and the schema differ.
"""
import pathlib
import re
import subprocess
import sys

BLOCK = re.compile(r"<!-- keys: (?P<id>[^ ]+) -->\n(?P<body>.*?)<!-- /keys -->", re.S)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    shown = subprocess.run([sys.argv[1], "show", "--keys"], check=True, capture_output=True,
                           text=True).stdout
    tables = {m["id"]: m["body"] for m in BLOCK.finditer(shown)}
    page_path = pathlib.Path(__file__).resolve().parent.parent / "docs" / "scene-reference.md"
    page = page_path.read_text()
    found = set()

    def replace(m):
        if m["id"] not in tables:
            sys.exit(f"{page_path}: the keys block {m['id']!r} names no table of the schema")
        found.add(m["id"])
        return f"<!-- keys: {m['id']} -->\n{tables[m['id']]}<!-- /keys -->"

    page = BLOCK.sub(replace, page)
    missing = sorted(set(tables) - found)
    if missing:
        sys.exit(f"{page_path}: no block for the tables {', '.join(missing)}")
    page_path.write_text(page)
    print(f"{page_path}: {len(found)} key tables written")


if __name__ == "__main__":
    main()
