from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.polyhedron_data import PolyhedronData





T = TypeVar("T", bound="ModelPairBody")



@_attrs_define
class ModelPairBody:
    """ The two models of a planning task: each a model id (a built-in name such as
    `"cube_0.25"`, or a model stored with `POST /v1/models`) or an inline model.

        Attributes:
            fixed (PolyhedronData | str): A model by id or inline.
            moving (PolyhedronData | str): A model by id or inline.
     """

    fixed: PolyhedronData | str
    moving: PolyhedronData | str





    def to_dict(self) -> dict[str, Any]:
        from ..models.polyhedron_data import PolyhedronData # noqa: PLC0415
        fixed: dict[str, Any] | str
        if isinstance(self.fixed, PolyhedronData):
            fixed = self.fixed.to_dict()
        else:
            fixed = self.fixed

        moving: dict[str, Any] | str
        if isinstance(self.moving, PolyhedronData):
            moving = self.moving.to_dict()
        else:
            moving = self.moving


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "fixed": fixed,
            "moving": moving,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.polyhedron_data import PolyhedronData # noqa: PLC0415
        d = dict(src_dict)
        def _parse_fixed(data: object) -> PolyhedronData | str:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_model_ref_body_type_1 = PolyhedronData.from_dict(data)



                return componentsschemas_model_ref_body_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(PolyhedronData | str, data)

        fixed = _parse_fixed(d.pop("fixed"))


        def _parse_moving(data: object) -> PolyhedronData | str:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_model_ref_body_type_1 = PolyhedronData.from_dict(data)



                return componentsschemas_model_ref_body_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(PolyhedronData | str, data)

        moving = _parse_moving(d.pop("moving"))


        model_pair_body = cls(
            fixed=fixed,
            moving=moving,
        )

        return model_pair_body

