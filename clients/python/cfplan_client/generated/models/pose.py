from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.quaternion import Quaternion





T = TypeVar("T", bound="Pose")



@_attrs_define
class Pose:
    """ A pose `X = [R p; 0 1]` (paper eq 1) as JSON: the object frame relative to the task
    (environment) frame. The position is an array like every 3-vector of the API; the
    orientation is a ROS geometry_msgs quaternion `{x, y, z, w}`.

        Attributes:
            orientation (Quaternion): A unit quaternion `x i + y j + z k + w` (ROS geometry_msgs/Quaternion); its norm must
                be 1
                within 1e-6.

                No other member is accepted (`additionalProperties: false`), as the pose reader refuses one.
            position (list[float]): Position `p = [x, y, z]` (m) of the object frame's origin, task frame.
     """

    orientation: Quaternion
    position: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.quaternion import Quaternion # noqa: PLC0415
        orientation = self.orientation.to_dict()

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
        orientation = Quaternion.from_dict(d.pop("orientation"))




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
