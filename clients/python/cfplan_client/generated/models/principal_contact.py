from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="PrincipalContact")



@_attrs_define
class PrincipalContact:
    """ A principal contact `{kind, moving, fixed}` with feature ids (`F3`, `E7`, `V0`).

        Attributes:
            fixed (str): A feature id of the environment.
            kind (str): The kind: the features' dimensions, moving first (`face-face`, `edge-face`,
                `vertex-face`, `face-edge`, `edge-edge`, `face-vertex`). Example: face-face.
            moving (str): A feature id of the manipulated object (`F<n>`, `E<n>`, `V<n>`).
     """

    fixed: str
    kind: str
    moving: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        fixed = self.fixed

        kind = self.kind

        moving = self.moving


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "fixed": fixed,
            "kind": kind,
            "moving": moving,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        fixed = d.pop("fixed")

        kind = d.pop("kind")

        moving = d.pop("moving")

        principal_contact = cls(
            fixed=fixed,
            kind=kind,
            moving=moving,
        )


        principal_contact.additional_properties = d
        return principal_contact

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
