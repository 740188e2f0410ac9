#!/usr/bin/env python3
"""Copies a study report's tables into a document, so that the document shows the numbers the
report holds and no others.

    scripts/embed-study-tables.py DOC KEY TABLES_MD

TABLES_MD is a report's tables.md (written by `dempack study`); everything after its title line
replaces what stands in DOC between the lines `<!-- begin tables: KEY -->` and
`<!-- end tables: KEY -->`. Both markers must be present, once each.
"""
import sys
from pathlib import Path


def main() -> int:
    if len(sys.argv) != 4:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    doc, key, tables = Path(sys.argv[1]), sys.argv[2], Path(sys.argv[3])
    begin, end = f"<!-- begin tables: {key} -->", f"<!-- end tables: {key} -->"
    text = doc.read_text()
    if text.count(begin) != 1 or text.count(end) != 1 or text.index(begin) > text.index(end):
        print(f"{doc}: needs one '{begin}' line followed by one '{end}' line", file=sys.stderr)
        return 1
    report = tables.read_text().splitlines()
    if not report or not report[0].startswith("# "):
        print(f"{tables}: not a study report (no '# Study' title line)", file=sys.stderr)
        return 1
    body = "\n".join(report[1:]).strip("\n")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    doc.write_text(f"{head}{begin}\n\n{body}\n\n{end}{tail}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
