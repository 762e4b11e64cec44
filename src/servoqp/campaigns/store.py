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
import os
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
        digest: The campaign's :meth:`~servoqp.campaigns.scenes.SceneSampler.digest`: a
            store of another campaign, or of this one on another base, is refused.
    """

    def __init__(self, path: Path, digest: str) -> None:
        self.path = path
        if path.is_dir():
            raise ValueError(f"{path} is a directory, not a campaign store")
        self._lock = _hold(path)  # one campaign writes a store at a time
        try:
            self._db = self._open(path, digest)
        except BaseException:
            self._lock.close()
            raise

    @staticmethod
    def _open(path: Path, digest: str) -> sqlite3.Connection:
        """The store's connection, its tables made or checked (ValueError: not a store)."""
        # WAL: a reader (an SQL tool, a script watching the campaign) never blocks the writer;
        # and a writer that meets a lock waits for it rather than failing
        db = sqlite3.connect(path, timeout=BUSY_TIMEOUT_S)
        try:
            tables = {name for (name,) in db.execute("SELECT name FROM sqlite_master")}
            if tables and not {"runs", "meta"} <= tables:
                raise ValueError(
                    f"{path} is an SQLite file of something else (its tables: "
                    f"{', '.join(sorted(tables))}), not a campaign store"
                )
            if "runs" in tables:
                found = [row[1] for row in db.execute("PRAGMA table_info(runs)")]
                if tuple(found) != NAMES:
                    raise ValueError(
                        f"{path} holds runs of another layout ({len(found)} columns), not this "
                        "servoqp's campaign store"
                    )
            db.execute("PRAGMA journal_mode=WAL")
            columns = ", ".join(f"{name} {kind}" for name, kind in COLUMNS)
            db.execute(
                f"CREATE TABLE IF NOT EXISTS runs ({columns}, "
                "PRIMARY KEY (scene, controller, obstacle_free, fault_level))"
            )
            db.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)")
            found_digest = db.execute("SELECT value FROM meta WHERE key = 'digest'").fetchone()
        except sqlite3.DatabaseError as exc:
            db.close()
            raise ValueError(
                f"{path} is not a campaign store SQLite can read ({exc}: truncated, or not a "
                "database)"
            ) from None
        except ValueError:
            db.close()
            raise
        if found_digest is None:
            db.execute("INSERT INTO meta VALUES ('digest', ?)", (digest,))
            db.commit()
        elif found_digest[0] != digest:
            db.close()
            raise ValueError(
                f"{path} holds another campaign (digest {found_digest[0]}, this one {digest})"
            )
        return db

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
        """Close the file (and let another campaign write it)."""
        self._db.close()
        self._lock.close()


class StoreInUseError(ValueError):
    """Another process writes this campaign store now."""


def _hold(path: Path) -> Any:
    """An exclusive lock on ``path``'s campaign, held until the returned file is closed.

    A lock file beside the store (``campaign.sqlite.lock``), locked with ``flock``: the kernel
    drops it when its process ends, killed or not, so nothing left behind ever blocks a rerun.

    Raises:
        StoreInUseError: another process holds it.
    """
    import fcntl

    lock = (path.parent / f"{path.name}.lock").open("a+")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        lock.seek(0)
        owner = lock.read().strip() or "another process"
        lock.close()
        raise StoreInUseError(
            f"{path} is in use by another campaign ({owner}); wait for it to end, or give "
            "another --out"
        ) from None
    lock.seek(0)
    lock.truncate()
    lock.write(f"pid {os.getpid()}")
    lock.flush()
    return lock


def without_paths(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows without their paths (to compare or print)."""
    return [{k: v for k, v in row.items() if k != "path"} for row in rows]
