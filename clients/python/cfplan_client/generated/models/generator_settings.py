from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="GeneratorSettings")



@_attrs_define
class GeneratorSettings:
    """ Settings of the setpoint generator.

        Attributes:
            rate_hz (float | Unset): Accepted: (0.0, 10000.0] (the server's --max-rate); a task outside it gets 422 with
                this pointer: /generator/rate_hz.
            singular_value_threshold (float | Unset): Accepted: (0.0, 1.0) (a relative singular value threshold (eq 29)); a
                task outside it gets 422 with this pointer: /generator/singular_value_threshold.
     """

    rate_hz: float | Unset = UNSET
    singular_value_threshold: float | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        rate_hz = self.rate_hz

        singular_value_threshold = self.singular_value_threshold


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if rate_hz is not UNSET:
            field_dict["rate_hz"] = rate_hz
        if singular_value_threshold is not UNSET:
            field_dict["singular_value_threshold"] = singular_value_threshold

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        rate_hz = d.pop("rate_hz", UNSET)

        singular_value_threshold = d.pop("singular_value_threshold", UNSET)

        generator_settings = cls(
            rate_hz=rate_hz,
            singular_value_threshold=singular_value_threshold,
        )

        return generator_settings

