from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="TelemetryRecord")



@_attrs_define
class TelemetryRecord:
    """ A telemetry record: an integer `tick` (unique per execution; a resent tick replaces the earlier record) and any
    other fields, kept as sent. The executor sends them in the setpoints' layout: a `header` {stamp, frame_id}, `seq`,
    `t`, the measured `pose` (as `Pose`), twists {linear, angular, frame, ref_point} and wrenches {force, torque, frame,
    ref_point} (measured, desired, in W, the errors, the command), and `planned_cf` / `achieved_cf` both as {cf_index,
    label, pcs} with typed principal contacts.

        Attributes:
            tick (int): The control tick.
     """

    tick: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        tick = self.tick


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "tick": tick,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        tick = d.pop("tick")

        telemetry_record = cls(
            tick=tick,
        )


        telemetry_record.additional_properties = d
        return telemetry_record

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
