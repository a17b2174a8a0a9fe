from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.frame import Frame






T = TypeVar("T", bound="Header")



@_attrs_define
class Header:
    """ When a record holds and in which frame its pose, twists and wrenches are expressed.

    * `stamp` (s): the record's time since the start of its task. For a setpoint it is the
      *planned* time `t` (the setpoint's own `t`; an executor that holds the stream takes it
      later, see the setpoint's clock semantics). For a telemetry record it is the simulated
      (or measured) time of the tick, the record's `t`.
    * `frame_id`: the frame the record's pose is relative to and its twists and wrenches are
      expressed in (cfplan's task frame, [`Frame::Environment`]); the reference point of each
      twist and wrench is carried by the screw itself (`ref_point`).

        Attributes:
            frame_id (Frame): A coordinate frame that a twist or wrench can be expressed in.

                cfplan's task frame is [`Frame::Environment`]: setpoints, desired and measured twists and
                wrenches are expressed there unless a type says otherwise.
            stamp (float): The record's time (s) since the start of the task.
     """

    frame_id: Frame
    stamp: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        frame_id = self.frame_id.value

        stamp = self.stamp


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "frame_id": frame_id,
            "stamp": stamp,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        frame_id = Frame(d.pop("frame_id"))




        stamp = d.pop("stamp")

        header = cls(
            frame_id=frame_id,
            stamp=stamp,
        )


        header.additional_properties = d
        return header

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
