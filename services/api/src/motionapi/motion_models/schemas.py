"""Bodies of /v1/models, /v1/units and /v1/motions/{id}/keyframes."""

from __future__ import annotations

import datetime as dt
import enum
import uuid
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from motionapi.pagination import Page
from motionapi.viewer import viewer_url
from motionmodel.model.units import GAIT_ACTIONS
from motionmodel.semantics.trainable import TRAINABLE_ACTIONS
from motionstore.callbacks import MAX_URL_LENGTH
from motionstore.motion_models.tables import MotionModelRow

MODEL_EXAMPLE: dict[str, Any] = {
    "id": "0b7c5d4e-1111-4a2b-9c3d-5e6f7a8b9c0d",
    "name": "walk model",
    "action": "walk",
    "variance": 0.95,
    "units": 227,
    "m": 9,
    "n": 10,
    "few_takes": False,
    "format_version": 1,
    "created_at": "2026-12-13T07:00:00Z",
    "links": {
        "self": "/v1/models/0b7c5d4e-1111-4a2b-9c3d-5e6f7a8b9c0d",
        "synthesize": "/v1/models/0b7c5d4e-1111-4a2b-9c3d-5e6f7a8b9c0d/synthesize",
        "viewer": "/viewer?src=/v1/models/0b7c5d4e-1111-4a2b-9c3d-5e6f7a8b9c0d/synthesize&body=%7B%7D",
    },
}


# The library's names as one named enum of the OpenAPI document (its clients get one type),
# so an unknown one is a 422 naming them all. Fields of this type keep the plain name
# (``use_enum_values``).
TrainableAction = enum.StrEnum("TrainableAction", [(a, a) for a in TRAINABLE_ACTIONS])  # type: ignore[misc]


class TrainRequest(BaseModel):
    """Train on these motions, or on every motion with ``label`` (one of the two)."""

    motion_ids: list[uuid.UUID] = Field(default_factory=list, max_length=500)
    label: str | None = Field(None, max_length=100)
    action: TrainableAction = Field(
        TrainableAction("walk"),
        validate_default=True,
        description="a gait (cut into cycles: walk, run, ...), a gait's start from standing "
        "(walk_start), the standing idle (stand), or a gesture, bare or with its side "
        "(wave, wave_right, bow, punch_left, ...)",
    )
    variance: float = Field(0.95, gt=0.0, le=1.0, description="kept-variance fraction of both PCAs")
    name: str = Field("", max_length=255)
    leave_one_take_out: bool = Field(
        False,
        description="also compute the leave-one-take-out error (retrains once per take: slow; gaits only)",
    )
    callback_url: str | None = Field(
        None,
        max_length=MAX_URL_LENGTH,
        description="public http(s) URL POSTed a signed body when the job ends",
    )

    model_config = ConfigDict(
        use_enum_values=True,
        json_schema_extra={
            "examples": [
                {"label": "walk", "action": "walk", "variance": 0.95},
                {"label": "wave", "action": "wave_right"},
            ]
        },
    )

    @model_validator(mode="after")
    def _one_selection(self) -> TrainRequest:
        if bool(self.motion_ids) == (self.label is not None):
            raise ValueError("give motion_ids or label, not both and not neither")
        if self.leave_one_take_out and self.action not in GAIT_ACTIONS:
            raise ValueError(
                f"leave_one_take_out is computed for gaits only ({', '.join(GAIT_ACTIONS)}), "
                f"not {self.action!r}: a non-cyclic action has one unit per take"
            )
        return self


class ModelOut(BaseModel):
    """A trained model's summary."""

    id: uuid.UUID
    name: str
    action: str
    variance: float
    units: int
    m: int = Field(description="geometry components")
    n: int = Field(description="timing components")
    few_takes: bool = Field(
        False,
        description="trained on fewer takes than a PCA needs: it replays them at other tempos "
        "(the report's `note` says how little it knows)",
    )
    format_version: int
    created_at: dt.datetime
    links: dict[str, str] = Field(
        description="self; synthesize; viewer: the /viewer page playing its mean motion (add "
        "`#key=<API key>`; change `body` for other knobs)"
    )

    model_config = ConfigDict(json_schema_extra={"examples": [MODEL_EXAMPLE]})

    @classmethod
    def of(cls, row: MotionModelRow) -> ModelOut:
        return cls(
            id=row.id,
            name=row.name,
            action=row.action,
            variance=row.variance,
            units=row.n_units,
            m=row.m,
            n=row.n,
            few_takes=bool(row.report.get("few_takes", False)),
            format_version=row.format_version,
            created_at=row.created_at,
            links={
                "self": f"/v1/models/{row.id}",
                "synthesize": f"/v1/models/{row.id}/synthesize",
                "viewer": viewer_url(f"/v1/models/{row.id}/synthesize", "{}"),
            },
        )


class ModelDetail(ModelOut):
    """A model with its training report: variance curves, knobs (R^2, ranges), errors (cm)."""

    report: dict[str, Any]

    @classmethod
    def of(cls, row: MotionModelRow) -> ModelDetail:
        return cls(**ModelOut.of(row).model_dump(), report=row.report)


class ModelPage(Page[ModelOut]):
    """One page of models, newest first."""


# Bounds on every number a client may send: generous for any real use, and far from the values
# that overflow the numerics (alpha 1e300 gave zero-norm quaternions). NaN and infinity are refused.
KnobValue = Annotated[float, Field(ge=-1e3, le=1e3, allow_inf_nan=False)]
Coefficient = Annotated[float, Field(ge=-1e4, le=1e4, allow_inf_nan=False)]
Metres = Annotated[float, Field(ge=-1e4, le=1e4, allow_inf_nan=False)]
Degrees = Annotated[float, Field(ge=-3600.0, le=3600.0, allow_inf_nan=False)]


class SynthesizeRequest(BaseModel):
    """What to synthesise. Knobs, then raw alpha/beta (leading components), else a prior draw
    with ``seed``, else the mean; ``cycles`` or ``steps``; optional constraints."""

    knobs: dict[Annotated[str, Field(max_length=100)], KnobValue] = Field(
        default_factory=dict, max_length=100, description='e.g. {"speed": 1.2}'
    )
    alpha: list[Coefficient] | None = Field(None, max_length=500)
    beta: list[Coefficient] | None = Field(None, max_length=500)
    seed: int | None = Field(None, ge=0, le=2**63 - 1)
    cycles: int | None = Field(None, ge=1, le=200)
    steps: int | None = Field(None, ge=1, le=400)
    lead: Literal["left", "right"] = "right"
    to: tuple[Metres, Metres] | None = Field(None, description="world (x, z) metres where the root ends")
    heading: Degrees | None = Field(None, description="walking direction at the end, degrees (0 = +Z)")
    duration: float | None = Field(None, gt=0.0, le=600.0, description="seconds")
    start: tuple[Metres, Metres] = (0.0, 0.0)
    start_heading: Degrees = 0.0
    allow_unnatural: bool = Field(
        False,
        description="return the motion even when its quality report fails (by default a 422 "
        "/problems/unnatural-motion carrying the report)",
    )

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [{"knobs": {"speed": 1.2}, "cycles": 3}, {"to": [3.0, 4.0], "seed": 7}]
        }
    )


class UnitOut(BaseModel):
    """A motion unit as trained: its action, keyframe-label sequence and instances."""

    action: str
    label_sequence: list[str]
    instances: int
    takes: int
    model_id: uuid.UUID


class UnitList(BaseModel):
    items: list[UnitOut]
