from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="PrincipalContactSpec")



@_attrs_define
class PrincipalContactSpec:
    """ A principal contact as written by a user: a kind and two features, each a feature id
    (`F3`, `E7`, `V0`) or a face name of its model (`floor`).

        Attributes:
            fixed (str): The feature of the environment.
            kind (str): `face-face`, `edge-face`, `vertex-face`, `face-edge`, `edge-edge` or `face-vertex`.
            moving (str): The feature of the moving object.
     """

    fixed: str
    kind: str
    moving: str





    def to_dict(self) -> dict[str, Any]:
        fixed = self.fixed

        kind = self.kind

        moving = self.moving


        field_dict: dict[str, Any] = {}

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

        principal_contact_spec = cls(
            fixed=fixed,
            kind=kind,
            moving=moving,
        )

        return principal_contact_spec

