from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.synthesize_request_lead import SynthesizeRequestLead
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.synthesize_request_knobs import SynthesizeRequestKnobs


T = TypeVar("T", bound="SynthesizeRequest")


@_attrs_define
class SynthesizeRequest:
    """What to synthesise. Knobs, then raw alpha/beta (leading components), else a prior draw
    with ``seed``, else the mean; ``cycles`` or ``steps``; optional constraints.

        Attributes:
            knobs (SynthesizeRequestKnobs | Unset): e.g. {"speed": 1.2}
            alpha (list[float] | None | Unset):
            beta (list[float] | None | Unset):
            seed (int | None | Unset):
            cycles (int | None | Unset):
            steps (int | None | Unset):
            lead (SynthesizeRequestLead | Unset):  Default: SynthesizeRequestLead.RIGHT.
            to (list[float] | None | Unset): world (x, z) metres where the root ends
            heading (float | None | Unset): walking direction at the end, degrees (0 = +Z)
            duration (float | None | Unset): seconds
            start (list[float] | Unset):
            start_heading (float | Unset):  Default: 0.0.
            allow_unnatural (bool | Unset): return the motion even when its quality report fails (by default a 422
                /problems/unnatural-motion carrying the report) Default: False.
    """

    knobs: SynthesizeRequestKnobs | Unset = UNSET
    alpha: list[float] | None | Unset = UNSET
    beta: list[float] | None | Unset = UNSET
    seed: int | None | Unset = UNSET
    cycles: int | None | Unset = UNSET
    steps: int | None | Unset = UNSET
    lead: SynthesizeRequestLead | Unset = SynthesizeRequestLead.RIGHT
    to: list[float] | None | Unset = UNSET
    heading: float | None | Unset = UNSET
    duration: float | None | Unset = UNSET
    start: list[float] | Unset = UNSET
    start_heading: float | Unset = 0.0
    allow_unnatural: bool | Unset = False
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        knobs: dict[str, Any] | Unset = UNSET
        if not isinstance(self.knobs, Unset):
            knobs = self.knobs.to_dict()

        alpha: list[float] | None | Unset
        if isinstance(self.alpha, Unset):
            alpha = UNSET
        elif isinstance(self.alpha, list):
            alpha = self.alpha

        else:
            alpha = self.alpha

        beta: list[float] | None | Unset
        if isinstance(self.beta, Unset):
            beta = UNSET
        elif isinstance(self.beta, list):
            beta = self.beta

        else:
            beta = self.beta

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed

        cycles: int | None | Unset
        if isinstance(self.cycles, Unset):
            cycles = UNSET
        else:
            cycles = self.cycles

        steps: int | None | Unset
        if isinstance(self.steps, Unset):
            steps = UNSET
        else:
            steps = self.steps

        lead: str | Unset = UNSET
        if not isinstance(self.lead, Unset):
            lead = self.lead.value

        to: list[float] | None | Unset
        if isinstance(self.to, Unset):
            to = UNSET
        elif isinstance(self.to, list):
            to = []
            for to_type_0_item_data in self.to:
                to_type_0_item: float
                to_type_0_item = to_type_0_item_data
                to.append(to_type_0_item)

        else:
            to = self.to

        heading: float | None | Unset
        if isinstance(self.heading, Unset):
            heading = UNSET
        else:
            heading = self.heading

        duration: float | None | Unset
        if isinstance(self.duration, Unset):
            duration = UNSET
        else:
            duration = self.duration

        start: list[float] | Unset = UNSET
        if not isinstance(self.start, Unset):
            start = []
            for start_item_data in self.start:
                start_item: float
                start_item = start_item_data
                start.append(start_item)

        start_heading = self.start_heading

        allow_unnatural = self.allow_unnatural

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if knobs is not UNSET:
            field_dict["knobs"] = knobs
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if beta is not UNSET:
            field_dict["beta"] = beta
        if seed is not UNSET:
            field_dict["seed"] = seed
        if cycles is not UNSET:
            field_dict["cycles"] = cycles
        if steps is not UNSET:
            field_dict["steps"] = steps
        if lead is not UNSET:
            field_dict["lead"] = lead
        if to is not UNSET:
            field_dict["to"] = to
        if heading is not UNSET:
            field_dict["heading"] = heading
        if duration is not UNSET:
            field_dict["duration"] = duration
        if start is not UNSET:
            field_dict["start"] = start
        if start_heading is not UNSET:
            field_dict["start_heading"] = start_heading
        if allow_unnatural is not UNSET:
            field_dict["allow_unnatural"] = allow_unnatural

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.synthesize_request_knobs import SynthesizeRequestKnobs  # noqa: PLC0415

        d = dict(src_dict)
        _knobs = d.pop("knobs", UNSET)
        knobs: SynthesizeRequestKnobs | Unset
        if isinstance(_knobs, Unset):
            knobs = UNSET
        else:
            knobs = SynthesizeRequestKnobs.from_dict(_knobs)

        def _parse_alpha(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                alpha_type_0 = cast(list[float], data)

                return alpha_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        alpha = _parse_alpha(d.pop("alpha", UNSET))

        def _parse_beta(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                beta_type_0 = cast(list[float], data)

                return beta_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        beta = _parse_beta(d.pop("beta", UNSET))

        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))

        def _parse_cycles(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        cycles = _parse_cycles(d.pop("cycles", UNSET))

        def _parse_steps(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        steps = _parse_steps(d.pop("steps", UNSET))

        _lead = d.pop("lead", UNSET)
        lead: SynthesizeRequestLead | Unset
        if isinstance(_lead, Unset):
            lead = UNSET
        else:
            lead = SynthesizeRequestLead(_lead)

        def _parse_to(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                to_type_0 = []
                _to_type_0 = data
                for to_type_0_item_data in _to_type_0:

                    def _parse_to_type_0_item(data: object) -> float:
                        return cast(float, data)

                    to_type_0_item = _parse_to_type_0_item(to_type_0_item_data)

                    to_type_0.append(to_type_0_item)

                return to_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        to = _parse_to(d.pop("to", UNSET))

        def _parse_heading(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        heading = _parse_heading(d.pop("heading", UNSET))

        def _parse_duration(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        duration = _parse_duration(d.pop("duration", UNSET))

        _start = d.pop("start", UNSET)
        start: list[float] | Unset = UNSET
        if _start is not UNSET:
            start = []
            for start_item_data in _start:

                def _parse_start_item(data: object) -> float:
                    return cast(float, data)

                start_item = _parse_start_item(start_item_data)

                start.append(start_item)

        start_heading = d.pop("start_heading", UNSET)

        allow_unnatural = d.pop("allow_unnatural", UNSET)

        synthesize_request = cls(
            knobs=knobs,
            alpha=alpha,
            beta=beta,
            seed=seed,
            cycles=cycles,
            steps=steps,
            lead=lead,
            to=to,
            heading=heading,
            duration=duration,
            start=start,
            start_heading=start_heading,
            allow_unnatural=allow_unnatural,
        )

        synthesize_request.additional_properties = d
        return synthesize_request

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
