from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.path_point import PathPoint
  from ..models.principal_contact import PrincipalContact





T = TypeVar("T", bound="PathView")



@_attrs_define
class PathView:
    """ The compliant path of a task: its poses with contact formations and contacts.

        Attributes:
            contact_formations (list[str]): Labels of the contact formations, indexed by `cf_index`.
            id (str): Task id.
            path (list[PathPoint]): The poses in path order.
            principal_contacts (list[list[PrincipalContact]] | Unset): The contact formations as typed principal contacts
                `{kind, moving, fixed}`, indexed
                by `cf_index` (planning tasks; absent for an explicit path, whose CFs are only
                labelled).
     """

    contact_formations: list[str]
    id: str
    path: list[PathPoint]
    principal_contacts: list[list[PrincipalContact]] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.path_point import PathPoint # noqa: PLC0415
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        contact_formations = self.contact_formations



        id = self.id

        path = []
        for path_item_data in self.path:
            path_item = path_item_data.to_dict()
            path.append(path_item)



        principal_contacts: list[list[dict[str, Any]]] | Unset = UNSET
        if not isinstance(self.principal_contacts, Unset):
            principal_contacts = []
            for principal_contacts_item_data in self.principal_contacts:
                principal_contacts_item = []
                for principal_contacts_item_item_data in principal_contacts_item_data:
                    principal_contacts_item_item = principal_contacts_item_item_data.to_dict()
                    principal_contacts_item.append(principal_contacts_item_item)


                principal_contacts.append(principal_contacts_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "contact_formations": contact_formations,
            "id": id,
            "path": path,
        })
        if principal_contacts is not UNSET:
            field_dict["principal_contacts"] = principal_contacts

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.path_point import PathPoint # noqa: PLC0415
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        d = dict(src_dict)
        contact_formations = cast(list[str], d.pop("contact_formations"))


        id = d.pop("id")

        path = []
        _path = d.pop("path")
        for path_item_data in (_path):
            path_item = PathPoint.from_dict(path_item_data)



            path.append(path_item)


        _principal_contacts = d.pop("principal_contacts", UNSET)
        principal_contacts: list[list[PrincipalContact]] | Unset = UNSET
        if _principal_contacts is not UNSET:
            principal_contacts = []
            for principal_contacts_item_data in _principal_contacts:
                principal_contacts_item = []
                _principal_contacts_item = principal_contacts_item_data
                for principal_contacts_item_item_data in (_principal_contacts_item):
                    principal_contacts_item_item = PrincipalContact.from_dict(principal_contacts_item_item_data)



                    principal_contacts_item.append(principal_contacts_item_item)

                principal_contacts.append(principal_contacts_item)


        path_view = cls(
            contact_formations=contact_formations,
            id=id,
            path=path,
            principal_contacts=principal_contacts,
        )


        path_view.additional_properties = d
        return path_view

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
