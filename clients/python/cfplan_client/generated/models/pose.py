from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="Pose")



@_attrs_define
class Pose:
    """ A pose `X = [R p; 0 1]` (paper eq 1) as JSON: the object frame relative to the task
    (environment) frame.

        Attributes:
            orientation (list[float]): Orientation `R` as a unit quaternion in the order `[qx, qy, qz, qw]` (vector part
                first, scalar last, as ROS); its norm must be 1 within 1e-6.
            position (list[float]): Position `p = [x, y, z]` (m) of the object frame's origin, task frame.
     """

    orientation: list[float]
    position: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        orientation = self.orientation



        position = self.position




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "orientation": orientation,
            "position": position,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        orientation = cast(list[float], d.pop("orientation"))


        position = cast(list[float], d.pop("position"))


        pose = cls(
            orientation=orientation,
            position=position,
        )


        pose.additional_properties = d
        return pose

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
