"""The CSV reader of the benchmark plot scripts (plot_flume_cases.py, held_force_spectrum.py,
plot_stability_map.py): a table a benchmark's --collect wrote, as a list of
rows (dicts by column name), or a TableError whose message names the file
and what is wrong with it, for the script to print and exit 2 on.
"""
import csv


class TableError(Exception):
    """The table is missing, unreadable or lacks a needed column."""


def read_table(path, needed, kind, hint):
    """The rows of the CSV at path. TableError when it cannot be opened
    ("PATH: REASON (HINT)", hint saying how to make it) or is empty or lacks
    a column of needed ("PATH: not a KIND table (needs columns ...)")."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise TableError(f"{path}: {e.strerror} ({hint})") from e
    if not rows or any(k not in rows[0] for k in needed):
        raise TableError(f"{path}: not a {kind} table (needs columns {', '.join(needed)})")
    return rows
