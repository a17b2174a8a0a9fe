from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="StepSettings")



@_attrs_define
class StepSettings:
    """ The planner's step limits Δtrans and Δrot (eqs 43–44).

        Attributes:
            rotation (float | Unset): Accepted: [0.0001, 3.141592653589793] (a rotation step between 1e-4 rad and half a
                turn); a task outside it gets 422 with this pointer: /planner/steps/rotation.
            translation (float | Unset): Δtrans (m): at least 0.0001 × the scene's size (the larger model diagonal); 422 at
                /planner/steps/translation otherwise.
     """

    rotation: float | Unset = UNSET
    translation: float | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        rotation = self.rotation

        translation = self.translation


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if rotation is not UNSET:
            field_dict["rotation"] = rotation
        if translation is not UNSET:
            field_dict["translation"] = translation

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        rotation = d.pop("rotation", UNSET)

        translation = d.pop("translation", UNSET)

        step_settings = cls(
            rotation=rotation,
            translation=translation,
        )

        return step_settings

