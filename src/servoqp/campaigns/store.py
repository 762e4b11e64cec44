"""A campaign's rows in SQLite: one committed transaction per finished run.

SQLite (the standard library's ``sqlite3``) because a campaign is one writer appending small
rows that must survive a kill at any moment: each row is committed as its run finishes (a
killed campaign loses only the runs in flight), the key ``(scene, controller, obstacle_free,
fault_level)`` makes a row impossible to write twice, and ``--resume`` reads the keys already
there. No server, no dependency, one file (``campaign.sqlite``) that any SQL tool or
``pandas.read_sql`` opens.
"""

from __future__ import annotations

import json
import math
import sqlite3
from collections.abc import Iterable
from pathlib import Path
from typing import Any

COLUMNS = (
    ("scene", "INTEGER"), ("controller", "TEXT"), ("obstacle_free", "INTEGER"),
    ("fault_level", "TEXT"), ("distance", "REAL"), ("obstacles", "INTEGER"),
    ("success", "INTEGER"), ("reason", "TEXT"),
    ("status", "TEXT"), ("final_error", "REAL"), ("time_to_converge", "REAL"),
    ("min_clearance", "REAL"), ("min_distance", "REAL"), ("path_length", "REAL"),
    ("moved_last_window", "REAL"), ("chatter_per_s", "REAL"), ("visible_fraction", "REAL"),
    ("simulated_s", "REAL"), ("fault_fraction", "REAL"), ("d_below_true", "REAL"),
    ("d_above_true", "REAL"), ("wall_time", "REAL"),
    ("path", "TEXT"),
)  # fmt: skip
"""The rows' columns and their SQL types (``path``: the base's path as JSON)."""

NAMES = tuple(name for name, _ in COLUMNS)


BUSY_TIMEOUT_S = 300.0
"""How long a write waits for a lock another process holds on the store, s."""


class CampaignStore:
    """The rows of one campaign (see the module docstring).

    Args:
        path: The SQLite file (created if missing).
        digest: The campaign's :meth:`~servoqp.campaigns.spec.CampaignSpec.digest`: a store
            of another campaign is refused.
    """

    def __init__(self, path: Path, digest: str) -> None:
        self.path = path
        # WAL: a reader (an SQL tool, a script watching the campaign) never blocks the writer;
        # and a writer that meets a lock waits for it rather than failing
        self._db = sqlite3.connect(path, timeout=BUSY_TIMEOUT_S)
        self._db.execute("PRAGMA journal_mode=WAL")
        columns = ", ".join(f"{name} {kind}" for name, kind in COLUMNS)
        self._db.execute(
            f"CREATE TABLE IF NOT EXISTS runs ({columns}, "
            "PRIMARY KEY (scene, controller, obstacle_free, fault_level))"
        )
        self._db.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)")
        found = self._db.execute("SELECT value FROM meta WHERE key = 'digest'").fetchone()
        if found is None:
            self._db.execute("INSERT INTO meta VALUES ('digest', ?)", (digest,))
            self._db.commit()
        elif found[0] != digest:
            self._db.close()
            raise ValueError(
                f"{path} holds another campaign (digest {found[0]}, this one {digest})"
            )

    def keys(self) -> set[tuple[int, str, int, str]]:
        """The keys of the rows already written."""
        cursor = self._db.execute("SELECT scene, controller, obstacle_free, fault_level FROM runs")
        return {(int(a), str(b), int(c), str(d)) for a, b, c, d in cursor}

    def add(self, row: dict[str, Any]) -> None:
        """Write one row and commit it."""
        values = [row.get(name) for name in NAMES]
        values[NAMES.index("path")] = json.dumps(row.get("path", []))
        values = [None if isinstance(v, float) and math.isnan(v) else v for v in values]
        marks = ", ".join("?" * len(NAMES))
        with self._db:
            self._db.execute(f"INSERT INTO runs ({', '.join(NAMES)}) VALUES ({marks})", values)

    def rows(self) -> list[dict[str, Any]]:
        """Every row, in key order (NULL read back as NaN, the path as a list)."""
        cursor = self._db.execute(
            f"SELECT {', '.join(NAMES)} FROM runs "
            "ORDER BY scene, controller, obstacle_free, fault_level"
        )
        found = []
        for values in cursor:
            row = dict(zip(NAMES, values, strict=True))
            row["path"] = json.loads(row["path"] or "[]")
            for name, kind in COLUMNS:
                if kind == "REAL" and row[name] is None:
                    row[name] = math.nan
            found.append(row)
        return found

    def close(self) -> None:
        """Close the file."""
        self._db.close()


def without_paths(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows without their paths (to compare or print)."""
    return [{k: v for k, v in row.items() if k != "path"} for row in rows]
