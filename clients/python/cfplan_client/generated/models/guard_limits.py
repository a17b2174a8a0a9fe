from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="GuardLimits")



@_attrs_define
class GuardLimits:
    """ The limits of a CF's guarded entry (the stream's `guard` without its contacts).

        Attributes:
            approach_speed (float): Expected speed (m/s) at which the force loop closes the gap (0: not predicted).
            gap (float): Largest gap (m) to the new contact at the segment's start.
            max_wait_s (float): Longest hold (s) at the guarded segment's end.
     """

    approach_speed: float
    gap: float
    max_wait_s: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        approach_speed = self.approach_speed

        gap = self.gap

        max_wait_s = self.max_wait_s


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "approach_speed": approach_speed,
            "gap": gap,
            "max_wait_s": max_wait_s,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        approach_speed = d.pop("approach_speed")

        gap = d.pop("gap")

        max_wait_s = d.pop("max_wait_s")

        guard_limits = cls(
            approach_speed=approach_speed,
            gap=gap,
            max_wait_s=max_wait_s,
        )


        guard_limits.additional_properties = d
        return guard_limits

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
