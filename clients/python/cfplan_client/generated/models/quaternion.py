from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="Quaternion")



@_attrs_define
class Quaternion:
    """ A unit quaternion `x i + y j + z k + w` (ROS geometry_msgs/Quaternion); its norm must be 1
    within 1e-6.

    No other member is accepted (`additionalProperties: false`), as the pose reader refuses one.

        Attributes:
            w (float): `w`: the scalar part.
            x (float): `x`: the `i` component of the vector part.
            y (float): `y`: the `j` component.
            z (float): `z`: the `k` component.
     """

    w: float
    x: float
    y: float
    z: float





    def to_dict(self) -> dict[str, Any]:
        w = self.w

        x = self.x

        y = self.y

        z = self.z


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "w": w,
            "x": x,
            "y": y,
            "z": z,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        w = d.pop("w")

        x = d.pop("x")

        y = d.pop("y")

        z = d.pop("z")

        quaternion = cls(
            w=w,
            x=x,
            y=y,
            z=z,
        )

        return quaternion

