"""Published multirotor energy models ("peer models"), evaluated on per-flight features.

Each model is a class with ``.fit(frame, target=...)`` (only the parameters the publication
leaves free to the user, by least squares on per-flight energies in Wh; closed-form
non-negative linear least squares where the model is linear in them) and
``.predict(frame) -> energy_wh`` (one value per row). ``.breakdown(frame)`` gives the energy per
flight phase. Inputs are the columns of ``data/processed/flight_summary.csv`` (see
``FlightFeatures``) plus vehicle constants (``Vehicle``), which the caller passes in; this module
does not read platform files.

Conventions common to all models (our reading, stated once):

- ``m`` = vehicle take-off mass without payload (incl. battery) + payload; ``W = m g``.
- Flight phases from the data: take-off (climb from the ground to the cruise altitude
  ``altitude_m`` during ``takeoff_duration_s``), cruise (``cruise_duration_s`` at the mean
  airspeed ``cruise_mean_airspeed_ms``), landing (descent of ``altitude_m`` during
  ``landing_duration_s``), hover at altitude (``hover_start_duration_s + hover_end_duration_s``),
  and ground idle (``ground_duration_s``). A phase the publication does not model costs nothing
  in that model (for instance the ground idle for every model without an avionics term).
- Air density: column ``air_density_kgm3`` if the frame has it, else ``Vehicle.air_density_kgm3``
  (1.225 kg/m^3, ISA sea level, the value the publications assume).
- Fits minimise the sum of squared energy errors in Wh over the training flights.

Provenance as data: every model's published equations and constants carry a status
("confirmed from the original" / "confirmed from an implementation" / "unconfirmed") and a
source (:class:`Provenance`, ``PeerModel.provenance()``); :func:`provenance_table` lists them
all and :func:`peer_notes` gives one line per model for the report's peer table, marking
unconfirmed items "as read, unconfirmed". The models, their sources and the MAPEs are described
in ``sim/models/peers/README.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from sim.models.peers.base import (
    DEFAULT_PLATFORM,
    STATUSES,
    FlightFeatures,
    PeerModel,
    Provenance,
    Vehicle,
)
from sim.models.peers.dandrea2014 import DAndrea2014
from sim.models.peers.dorling2017 import Dorling2017
from sim.models.peers.kirschstein2020 import Kirschstein2020
from sim.models.peers.liu2017 import Liu2017
from sim.models.peers.stolaroff2018 import Stolaroff2018

__all__ = [
    "DEFAULT_PLATFORM",
    "PEER_MODELS",
    "STATUSES",
    "DAndrea2014",
    "Dorling2017",
    "FlightFeatures",
    "Kirschstein2020",
    "Liu2017",
    "PeerModel",
    "Provenance",
    "Stolaroff2018",
    "Vehicle",
    "cross_validate",
    "make_peer_models",
    "peer_notes",
    "provenance_table",
]

PEER_MODELS: dict[str, type[PeerModel]] = {
    cls.name: cls for cls in (Liu2017, Stolaroff2018, Dorling2017, DAndrea2014, Kirschstein2020)
}


def make_peer_models(
    vehicle: Vehicle | Mapping[str, Any] | str | None = None,
) -> dict[str, PeerModel]:
    """One fresh, unfitted instance of every peer model (published variant), keyed by ``name``.

    ``vehicle``: a :class:`Vehicle`, a mapping of its fields, a platform name
    (``sim/vehicle/platforms/<name>.yaml``) or None (:data:`DEFAULT_PLATFORM`).
    """
    if isinstance(vehicle, str):
        vehicle = Vehicle.from_spec(vehicle)
    return {name: cls(vehicle) for name, cls in PEER_MODELS.items()}


def provenance_table(models: Mapping[str, PeerModel] | None = None) -> pd.DataFrame:
    """One row per published item of every model: ``model, reference, variant, item, value,
    role, status, mark, source`` (``reference``: ``report/bibliography.yaml`` keys joined by
    ``;``). ``models`` defaults to :func:`make_peer_models`."""
    models = make_peer_models() if models is None else models
    rows = [
        {
            "model": name,
            "reference": ";".join(m.reference),
            "variant": m.variant,
            "item": it.item,
            "value": it.value,
            "role": it.role,
            "status": it.status,
            "mark": it.mark,
            "source": it.source,
        }
        for name, m in models.items()
        for it in m.provenance()
    ]
    return pd.DataFrame(rows)


def peer_notes(models: Mapping[str, PeerModel] | None = None) -> pd.DataFrame:
    """One row per model for the report's peer table: ``model, reference, variant, verdict,
    note``. ``verdict`` is the weakest status of its items; ``note`` names the unconfirmed items
    ("as read, unconfirmed") and the form's status. ``models`` defaults to
    :func:`make_peer_models`."""
    models = make_peer_models() if models is None else models
    rows = []
    for name, m in models.items():
        items = m.provenance()
        unconfirmed = [f"{it.item} = {it.value}" for it in items if it.mark]
        eq_status = max((it.status for it in items if it.role == "equation"), key=STATUSES.index)
        note = f"form {eq_status}"
        if unconfirmed:
            note += "; as read, unconfirmed: " + "; ".join(unconfirmed)
        rows.append(
            {
                "model": name,
                "reference": ";".join(m.reference),
                "variant": m.variant,
                "verdict": m.verdict(),
                "note": note,
            }
        )
    return pd.DataFrame(rows)


def cross_validate(
    make_model: Callable[[], PeerModel],
    frame: pd.DataFrame,
    folds: Sequence[tuple[np.ndarray, np.ndarray]],
    target: str = "energy_wh",
) -> tuple[np.ndarray, pd.DataFrame]:
    """Held-out predictions of a peer model over given folds (e.g. from ``grouped_kfold``).

    For each fold a fresh model from ``make_model()`` is fitted on the training rows and
    predicts the test rows. Returns ``(pred_wh, params)``: one prediction per row of ``frame``
    (positional) and one row of fitted free parameters per fold (column ``fold``). Raises if the
    folds do not test every row exactly once.
    """
    n = len(frame)
    tested = np.concatenate([np.asarray(te, dtype=int) for _, te in folds]) if folds else []
    if sorted(np.asarray(tested).tolist()) != list(range(n)):
        raise ValueError("folds must test every row of frame exactly once")
    pred = np.full(n, np.nan)
    rows = []
    for k, (train, test) in enumerate(folds):
        model = make_model().fit(frame.iloc[np.asarray(train, dtype=int)], target=target)
        pred[np.asarray(test, dtype=int)] = model.predict(frame.iloc[np.asarray(test, dtype=int)])
        rows.append({"fold": k, "model": model.name, **model.fitted_parameters()})
    return pred, pd.DataFrame(rows)
