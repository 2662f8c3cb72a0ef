#!/usr/bin/env python3
"""Writes an ARC task as one HTML page (its pairs, the test input and the expected
output as tables of coloured cells), for the side-by-side comparison with headless
Chromium in bench_export.sh. Usage: arc_task_html.py TASK.json OUT.html"""
import html
import json
import sys

# The palette the ARC testing interface uses for colours 0..9.
COLOURS = ["#000000", "#0074D9", "#FF4136", "#2ECC40", "#FFDC00",
           "#AAAAAA", "#F012BE", "#FF851B", "#7FDBFF", "#870C25"]


def grid(cells):
    rows = "".join("<tr>" + "".join(f'<td style="background:{COLOURS[c]}"></td>' for c in row) + "</tr>"
                   for row in cells)
    return f"<table>{rows}</table>"


def main():
    path, out = sys.argv[1], sys.argv[2]
    task = json.load(open(path))
    name = html.escape(path.rsplit("/", 1)[-1].removesuffix(".json"))
    pairs = "".join(f'<div class="pair">{grid(p["input"])}<span>&rarr;</span>{grid(p["output"])}</div>'
                    for p in task["train"])
    test = task["test"][0]
    expected = grid(test["output"]) if "output" in test else ""
    page = f"""<!doctype html><html><head><meta charset="utf-8"><style>
body {{ background: #1e1e22; color: #ddd; font-family: "DejaVu Sans", sans-serif; margin: 8px }}
table {{ border-collapse: collapse; display: inline-table; margin: 4px }}
td {{ width: 14px; height: 14px; border: 1px solid #333 }}
.pair {{ display: inline-block; margin: 6px; padding: 6px; background: #2a2a30 }}
</style></head><body><h3>{name}</h3>{pairs}<h3>test</h3>{grid(test["input"])}<h3>expected</h3>{expected}
</body></html>"""
    with open(out, "w") as f:
        f.write(page)


main()
