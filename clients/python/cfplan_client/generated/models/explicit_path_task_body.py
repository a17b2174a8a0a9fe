from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.generator_settings import GeneratorSettings
  from ..models.magnitudes_type_0 import MagnitudesType0
  from ..models.magnitudes_type_1 import MagnitudesType1
  from ..models.path_point_body import PathPointBody





T = TypeVar("T", bound="ExplicitPathTaskBody")



@_attrs_define
class ExplicitPathTaskBody:
    """ A task whose compliant path is given explicitly (`crate::task::ExplicitPathTask`).

        Attributes:
            magnitudes (MagnitudesType0 | MagnitudesType1): The norms and magnitudes (§4.1): exactly one of `indirect`
                (magnitudes of the twist and
                wrench components, §4.1.2) or `direct` (inertia, compliance and energies, §4.1.1).
            path (list[PathPointBody]): The compliant path `X_1..X_n`.
            contact_formations (list[str] | Unset): A label per contact formation, indexed by `cf_index`.
            description (str | Unset): Free text.
            generator (GeneratorSettings | Unset): Settings of the setpoint generator.
            name (str | Unset): A name for people.
     """

    magnitudes: MagnitudesType0 | MagnitudesType1
    path: list[PathPointBody]
    contact_formations: list[str] | Unset = UNSET
    description: str | Unset = UNSET
    generator: GeneratorSettings | Unset = UNSET
    name: str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.generator_settings import GeneratorSettings # noqa: PLC0415
        from ..models.magnitudes_type_0 import MagnitudesType0 # noqa: PLC0415
        from ..models.magnitudes_type_1 import MagnitudesType1 # noqa: PLC0415
        from ..models.path_point_body import PathPointBody # noqa: PLC0415
        magnitudes: dict[str, Any]
        if isinstance(self.magnitudes, MagnitudesType0):
            magnitudes = self.magnitudes.to_dict()
        else:
            magnitudes = self.magnitudes.to_dict()


        path = []
        for path_item_data in self.path:
            path_item = path_item_data.to_dict()
            path.append(path_item)



        contact_formations: list[str] | Unset = UNSET
        if not isinstance(self.contact_formations, Unset):
            contact_formations = self.contact_formations



        description = self.description

        generator: dict[str, Any] | Unset = UNSET
        if not isinstance(self.generator, Unset):
            generator = self.generator.to_dict()

        name = self.name


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "magnitudes": magnitudes,
            "path": path,
        })
        if contact_formations is not UNSET:
            field_dict["contact_formations"] = contact_formations
        if description is not UNSET:
            field_dict["description"] = description
        if generator is not UNSET:
            field_dict["generator"] = generator
        if name is not UNSET:
            field_dict["name"] = name

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.generator_settings import GeneratorSettings # noqa: PLC0415
        from ..models.magnitudes_type_0 import MagnitudesType0 # noqa: PLC0415
        from ..models.magnitudes_type_1 import MagnitudesType1 # noqa: PLC0415
        from ..models.path_point_body import PathPointBody # noqa: PLC0415
        d = dict(src_dict)
        def _parse_magnitudes(data: object) -> MagnitudesType0 | MagnitudesType1:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_magnitudes_type_0 = MagnitudesType0.from_dict(data)



                return componentsschemas_magnitudes_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_magnitudes_type_1 = MagnitudesType1.from_dict(data)



            return componentsschemas_magnitudes_type_1

        magnitudes = _parse_magnitudes(d.pop("magnitudes"))


        path = []
        _path = d.pop("path")
        for path_item_data in (_path):
            path_item = PathPointBody.from_dict(path_item_data)



            path.append(path_item)


        contact_formations = cast(list[str], d.pop("contact_formations", UNSET))


        description = d.pop("description", UNSET)

        _generator = d.pop("generator", UNSET)
        generator: GeneratorSettings | Unset
        if isinstance(_generator,  Unset):
            generator = UNSET
        else:
            generator = GeneratorSettings.from_dict(_generator)




        name = d.pop("name", UNSET)

        explicit_path_task_body = cls(
            magnitudes=magnitudes,
            path=path,
            contact_formations=contact_formations,
            description=description,
            generator=generator,
            name=name,
        )

        return explicit_path_task_body

