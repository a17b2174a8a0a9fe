from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="ElementaryContact")



@_attrs_define
class ElementaryContact:
    """ An elementary contact: a point and the unit normal from the environment towards the
    object, both in the task (environment) frame.

        Attributes:
            normal (list[float]): The normal `[x, y, z]` (unit; from the environment towards the object).
            point (list[float]): The contact point `[x, y, z]` (m).
     """

    normal: list[float]
    point: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        normal = self.normal



        point = self.point




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "normal": normal,
            "point": point,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        normal = cast(list[float], d.pop("normal"))


        point = cast(list[float], d.pop("point"))


        elementary_contact = cls(
            normal=normal,
            point=point,
        )


        elementary_contact.additional_properties = d
        return elementary_contact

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
