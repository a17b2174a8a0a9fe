from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.quaternion import Quaternion





T = TypeVar("T", bound="PoseInput")



@_attrs_define
class PoseInput:
    """ A pose as a request may give it: as [`PoseDoc`] (`Pose`), or with the orientation in the
    earlier array form `[qx, qy, qz, qw]` (still accepted; responses always use the object).

        Attributes:
            orientation (list[float] | Quaternion): A unit quaternion (norm 1 within 1e-6): `{x, y, z, w}`, or the array
                `[qx, qy, qz, qw]`.
            position (list[float]): Position `p = [x, y, z]` (m) of the object frame's origin, task frame.
     """

    orientation: list[float] | Quaternion
    position: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.quaternion import Quaternion # noqa: PLC0415
        orientation: dict[str, Any] | list[float]
        if isinstance(self.orientation, Quaternion):
            orientation = self.orientation.to_dict()
        else:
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
        from ..models.quaternion import Quaternion # noqa: PLC0415
        d = dict(src_dict)
        def _parse_orientation(data: object) -> list[float] | Quaternion:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_quaternion_input_type_0 = Quaternion.from_dict(data)



                return componentsschemas_quaternion_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            componentsschemas_quaternion_input_type_1 = cast(list[float], data)

            return componentsschemas_quaternion_input_type_1

        orientation = _parse_orientation(d.pop("orientation"))


        position = cast(list[float], d.pop("position"))


        pose_input = cls(
            orientation=orientation,
            position=position,
        )


        pose_input.additional_properties = d
        return pose_input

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
