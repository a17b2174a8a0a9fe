from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
import datetime

if TYPE_CHECKING:
  from ..models.polyhedron_data import PolyhedronData





T = TypeVar("T", bound="ModelView")



@_attrs_define
class ModelView:
    """ A stored model.

        Attributes:
            created_at (datetime.datetime): Creation time (RFC 3339, UTC).
            edges (int): Number of edges.
            faces (int): Number of faces.
            id (str): Model id.
            model (PolyhedronData): A polyhedral model: vertex positions (m), face loops (vertex indices counter-clockwise
                seen from outside) and optional face names (name to face index). Example: {'face_names': {'bottom': 0}, 'faces':
                [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], 'vertices': [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0]]}.
            name (str): The model's name.
            vertices (int): Number of vertices.
            volume (float): Volume (m³).
     """

    created_at: datetime.datetime
    edges: int
    faces: int
    id: str
    model: PolyhedronData
    name: str
    vertices: int
    volume: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.polyhedron_data import PolyhedronData # noqa: PLC0415
        created_at = self.created_at.isoformat()

        edges = self.edges

        faces = self.faces

        id = self.id

        model = self.model.to_dict()

        name = self.name

        vertices = self.vertices

        volume = self.volume


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "edges": edges,
            "faces": faces,
            "id": id,
            "model": model,
            "name": name,
            "vertices": vertices,
            "volume": volume,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.polyhedron_data import PolyhedronData # noqa: PLC0415
        d = dict(src_dict)
        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))




        edges = d.pop("edges")

        faces = d.pop("faces")

        id = d.pop("id")

        model = PolyhedronData.from_dict(d.pop("model"))




        name = d.pop("name")

        vertices = d.pop("vertices")

        volume = d.pop("volume")

        model_view = cls(
            created_at=created_at,
            edges=edges,
            faces=faces,
            id=id,
            model=model,
            name=name,
            vertices=vertices,
            volume=volume,
        )


        model_view.additional_properties = d
        return model_view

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
