#!/usr/bin/env python3
"""The table of malformed inputs in docs/RELIABILITY.md, from tests/regression/.

  python3 scripts/regression_table.py          # rewrites the table and its file count in place
  python3 scripts/regression_table.py --check  # exit 1 when the document is not what the folder says

The table lies between the "| format | files | inputs |" header and the next
blank line; the count is the "N files" of the paragraph above it.
"""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent
regression = root / "tests" / "regression"
document = root / "docs" / "RELIABILITY.md"

formats = sorted(p for p in regression.iterdir() if p.is_dir())
rows = ["| format | files | inputs |", "|---|---|---|"]
total = 0
for folder in formats:
    names = sorted(f.name for f in folder.iterdir() if f.is_file())
    total += len(names)
    rows.append(f"| {folder.name} | {len(names)} | " + ", ".join(f"`{n}`" for n in names) + " |")

text = document.read_text()
start = text.index("| format | files | inputs |")
end = text.index("\n\n", start)
updated = text[:start] + "\n".join(rows) + text[end:]
updated, counts = re.subn(r"`tests/regression/<format>/`: \d+ files", f"`tests/regression/<format>/`: {total} files",
                          updated)
if counts != 1:
    sys.exit("regression_table: the file count of docs/RELIABILITY.md was not found")
if "--check" in sys.argv[1:]:
    if updated != text:
        sys.exit("docs/RELIABILITY.md's table of malformed inputs is not tests/regression/'s: "
                 "run python3 scripts/regression_table.py")
    print(f"docs/RELIABILITY.md lists the {total} files of tests/regression/")
else:
    document.write_text(updated)
