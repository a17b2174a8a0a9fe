from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.frame import Frame
from typing import cast






T = TypeVar("T", bound="Twist")



@_attrs_define
class Twist:
    """ A twist `t = [v; ω]` (paper eq 3) with its frame and reference point.

        Attributes:
            angular (list[float]): `ω` (rad/s), in `frame`.
            frame (Frame): A coordinate frame that a twist or wrench can be expressed in.

                cfplan's task frame is [`Frame::Environment`]: setpoints, desired and measured twists and
                wrenches are expressed there unless a type says otherwise.
            linear (list[float]): `v` (m/s): the velocity of the body point at `ref_point`, in `frame`.
            ref_point (list[float]): The reference point `[x, y, z]` (m), in `frame` coordinates.
     """

    angular: list[float]
    frame: Frame
    linear: list[float]
    ref_point: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        angular = self.angular



        frame = self.frame.value

        linear = self.linear



        ref_point = self.ref_point




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "angular": angular,
            "frame": frame,
            "linear": linear,
            "ref_point": ref_point,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        angular = cast(list[float], d.pop("angular"))


        frame = Frame(d.pop("frame"))




        linear = cast(list[float], d.pop("linear"))


        ref_point = cast(list[float], d.pop("ref_point"))


        twist = cls(
            angular=angular,
            frame=frame,
            linear=linear,
            ref_point=ref_point,
        )


        twist.additional_properties = d
        return twist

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
