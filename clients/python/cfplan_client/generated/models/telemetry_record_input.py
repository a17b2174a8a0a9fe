from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="TelemetryRecordInput")



@_attrs_define
class TelemetryRecordInput:
    """ A telemetry record as posted: an integer `tick` (unique per execution; a resent tick replaces the earlier record)
    and any other fields, kept as sent. `cfplan execute` posts the whole `TelemetryRecord` (the typed schema that `GET
    /v1/executions/{id}/telemetry` serves: header {stamp, frame_id}, pose, twists, wrenches, typed `planned_cf` /
    `achieved_cf`).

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

        telemetry_record_input = cls(
            tick=tick,
        )


        telemetry_record_input.additional_properties = d
        return telemetry_record_input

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
