from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.frame import Frame
from typing import cast






T = TypeVar("T", bound="Wrench")



@_attrs_define
class Wrench:
    """ A wrench `w = [f; τ]` (paper eq 2) with its frame and reference point.

        Attributes:
            force (list[float]): `f` (N), in `frame`.
            frame (Frame): A coordinate frame that a twist or wrench can be expressed in.

                cfplan's task frame is [`Frame::Environment`]: setpoints, desired and measured twists and
                wrenches are expressed there unless a type says otherwise.
            ref_point (list[float]): The reference point `[x, y, z]` (m), in `frame` coordinates.
            torque (list[float]): `τ` (N·m), the moment about `ref_point`, in `frame`.
     """

    force: list[float]
    frame: Frame
    ref_point: list[float]
    torque: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        force = self.force



        frame = self.frame.value

        ref_point = self.ref_point



        torque = self.torque




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "force": force,
            "frame": frame,
            "ref_point": ref_point,
            "torque": torque,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        force = cast(list[float], d.pop("force"))


        frame = Frame(d.pop("frame"))




        ref_point = cast(list[float], d.pop("ref_point"))


        torque = cast(list[float], d.pop("torque"))


        wrench = cls(
            force=force,
            frame=frame,
            ref_point=ref_point,
            torque=torque,
        )


        wrench.additional_properties = d
        return wrench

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
