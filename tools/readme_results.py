#!/usr/bin/python3
"""Keep README.md's results tables equal to docs/results.md (written by `make experiments`).

    tools/readme_results.py [--check] [--readme FILE] [--results FILE]

README.md carries two tables of docs/results.md without its `key` column: the summary (the
table under the first `| figure | paper |` header) and the simulator validation (the table
under `| figure | source / paper |`). Each sits between marker comments in README.md:

    <!-- results:summary:begin -->  ...  <!-- results:summary:end -->
    <!-- results:validation:begin -->  ...  <!-- results:validation:end -->

Without --check the tables between the markers are replaced (make experiments does this after
writing docs/results.md). With --check nothing is written; exit 1 and a message when README.md
differs from docs/results.md (make check runs this, so the README cannot go stale). Exit 2 on
bad arguments or missing markers/tables."""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bk_version  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TABLES = (("summary", "| figure | paper |"), ("validation", "| figure | source / paper |"))


def table_after(lines, header_prefix):
    """The markdown table whose header line starts with header_prefix, key column dropped."""
    for i, line in enumerate(lines):
        if line.startswith(header_prefix):
            rows = []
            for row in lines[i:]:
                if not row.startswith("|"):
                    break
                cells = row.rstrip("\n").split("|")[1:-1]
                head = lines[i].rstrip("\n").split("|")[1:-1]
                if head and head[-1].strip() == "key":
                    cells = cells[:-1]
                rows.append("|" + "|".join(cells) + "|\n")
            return rows
    return None


def synced(readme_lines, results_lines):
    """README lines with the tables replaced; raises ValueError on a missing table or marker."""
    out = list(readme_lines)
    for name, header in TABLES:
        table = table_after(results_lines, header)
        if not table:
            raise ValueError("docs/results.md has no table starting with %r" % header)
        begin, end = "<!-- results:%s:begin -->" % name, "<!-- results:%s:end -->" % name
        try:
            b = next(i for i, l in enumerate(out) if l.strip() == begin)
            e = next(i for i, l in enumerate(out) if l.strip() == end and i > b)
        except StopIteration:
            raise ValueError("README.md lacks the markers %s ... %s" % (begin, end))
        out[b + 1:e] = table
    return out


def main():
    ap = bk_version.parser(description=__doc__.split("\n")[0],
                           epilog="\n".join(__doc__.split("\n")[2:]),
                           exit_codes='0 written / up to date, 1 README.md stale (--check), 2 usage or missing input')
    ap.add_argument("--check", action="store_true", help="compare only; exit 1 when README.md is stale")
    ap.add_argument("--readme", default=os.path.join(ROOT, "README.md"), help="README file")
    ap.add_argument("--results", default=os.path.join(ROOT, "docs", "results.md"), help="results markdown")
    a = ap.parse_args()
    try:
        with open(a.readme, encoding="utf-8") as f:
            readme = f.readlines()
        with open(a.results, encoding="utf-8") as f:
            results = f.readlines()
        new = synced(readme, results)
    except (OSError, ValueError) as e:
        print("readme_results: %s" % e, file=sys.stderr)
        return 2
    if new == readme:
        print("readme_results: README.md tables match %s" % os.path.relpath(a.results, ROOT))
        return 0
    if a.check:
        print("readme_results: README.md's results tables differ from %s: run "
              "tools/readme_results.py (make experiments does it)" % os.path.relpath(a.results, ROOT),
              file=sys.stderr)
        return 1
    with open(a.readme, "w", encoding="utf-8") as f:
        f.writelines(new)
    print("readme_results: README.md tables updated from %s" % os.path.relpath(a.results, ROOT))
    return 0


if __name__ == "__main__":
    sys.exit(main())
