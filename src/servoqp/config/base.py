"""The base of every model of a YAML file: unknown keys refused, no NaN or infinity."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class StrictModel(BaseModel):
    """A section of a YAML file.

    Frozen; unknown keys refused; aliases accepted; every float finite (``.nan`` and ``.inf``
    are refused with the key's path).
    """

    model_config = ConfigDict(
        extra="forbid", frozen=True, populate_by_name=True, allow_inf_nan=False
    )


DAMPER_XI = 0.05
"""The obstacle damper's speed ``xi`` where a scenario gives none, m/s: its one default (the
``hqp`` preset's and an ``obstacle_damper`` constraint's; the Python class takes it given)."""
