from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="RobustnessView")



@_attrs_define
class RobustnessView:
    """ The robustness bound of one transition: how far apart the last pose of the less constrained
    CF and the first pose of the more constrained one are.

        Attributes:
            from_ (int): `cf_index` of the CF left.
            rotation (float): Rotational distance (rad).
            to (int): `cf_index` of the CF entered.
            translation (float): Translational distance (m).
     """

    from_: int
    rotation: float
    to: int
    translation: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from_ = self.from_

        rotation = self.rotation

        to = self.to

        translation = self.translation


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "from": from_,
            "rotation": rotation,
            "to": to,
            "translation": translation,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        from_ = d.pop("from")

        rotation = d.pop("rotation")

        to = d.pop("to")

        translation = d.pop("translation")

        robustness_view = cls(
            from_=from_,
            rotation=rotation,
            to=to,
            translation=translation,
        )


        robustness_view.additional_properties = d
        return robustness_view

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
