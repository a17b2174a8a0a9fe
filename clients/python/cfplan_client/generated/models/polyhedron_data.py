from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.polyhedron_data_face_names import PolyhedronDataFaceNames





T = TypeVar("T", bound="PolyhedronData")



@_attrs_define
class PolyhedronData:
    """ A polyhedral model: vertex positions (m), face loops (vertex indices counter-clockwise seen from outside) and
    optional face names (name to face index).

        Example:
            {'face_names': {'bottom': 0}, 'faces': [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], 'vertices': [[0.0, 0.0,
                0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}

        Attributes:
            faces (list[list[int]]): Face loops: vertex indices counter-clockwise seen from outside.
            vertices (list[list[float]]): Vertex positions `[x, y, z]` (m).
            face_names (PolyhedronDataFaceNames | Unset): Optional face names: name → face index.
     """

    faces: list[list[int]]
    vertices: list[list[float]]
    face_names: PolyhedronDataFaceNames | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.polyhedron_data_face_names import PolyhedronDataFaceNames # noqa: PLC0415
        faces = []
        for faces_item_data in self.faces:
            faces_item = faces_item_data


            faces.append(faces_item)



        vertices = []
        for vertices_item_data in self.vertices:
            vertices_item = vertices_item_data


            vertices.append(vertices_item)



        face_names: dict[str, Any] | Unset = UNSET
        if not isinstance(self.face_names, Unset):
            face_names = self.face_names.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "faces": faces,
            "vertices": vertices,
        })
        if face_names is not UNSET:
            field_dict["face_names"] = face_names

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.polyhedron_data_face_names import PolyhedronDataFaceNames # noqa: PLC0415
        d = dict(src_dict)
        faces = []
        _faces = d.pop("faces")
        for faces_item_data in (_faces):
            faces_item = cast(list[int], faces_item_data)

            faces.append(faces_item)


        vertices = []
        _vertices = d.pop("vertices")
        for vertices_item_data in (_vertices):
            vertices_item = cast(list[float], vertices_item_data)

            vertices.append(vertices_item)


        _face_names = d.pop("face_names", UNSET)
        face_names: PolyhedronDataFaceNames | Unset
        if isinstance(_face_names,  Unset):
            face_names = UNSET
        else:
            face_names = PolyhedronDataFaceNames.from_dict(_face_names)




        polyhedron_data = cls(
            faces=faces,
            vertices=vertices,
            face_names=face_names,
        )

        return polyhedron_data

