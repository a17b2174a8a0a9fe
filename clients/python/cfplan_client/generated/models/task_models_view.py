from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.polyhedron_data import PolyhedronData





T = TypeVar("T", bound="TaskModelsView")



@_attrs_define
class TaskModelsView:
    """ The two models of a planning task, as resolved for it (a built-in name, a stored model or
    the inline model): what the planner planned with and what an executor should simulate.

        Attributes:
            fixed (PolyhedronData): A polyhedral model: vertex positions (m), face loops (vertex indices counter-clockwise
                seen from outside) and optional face names (name to face index). Example: {'face_names': {'bottom': 0}, 'faces':
                [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], 'vertices': [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0]]}.
            moving (PolyhedronData): A polyhedral model: vertex positions (m), face loops (vertex indices counter-clockwise
                seen from outside) and optional face names (name to face index). Example: {'face_names': {'bottom': 0}, 'faces':
                [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], 'vertices': [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0]]}.
     """

    fixed: PolyhedronData
    moving: PolyhedronData
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.polyhedron_data import PolyhedronData # noqa: PLC0415
        fixed = self.fixed.to_dict()

        moving = self.moving.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "fixed": fixed,
            "moving": moving,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.polyhedron_data import PolyhedronData # noqa: PLC0415
        d = dict(src_dict)
        fixed = PolyhedronData.from_dict(d.pop("fixed"))




        moving = PolyhedronData.from_dict(d.pop("moving"))




        task_models_view = cls(
            fixed=fixed,
            moving=moving,
        )


        task_models_view.additional_properties = d
        return task_models_view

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
