from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.elementary_contact import ElementaryContact
  from ..models.pose_input import PoseInput





T = TypeVar("T", bound="PathPointBody")



@_attrs_define
class PathPointBody:
    """ One pose of an explicit path with its contact formation and elementary contacts.

        Attributes:
            cf_index (int): Index into `contact_formations`.
            contacts (list[ElementaryContact]): The elementary contacts of the CF at this pose, in the task frame.
            pose (PoseInput): A pose as a request may give it: as [`PoseDoc`] (`Pose`), or with the orientation in the
                earlier array form `[qx, qy, qz, qw]` (still accepted; responses always use the object).
     """

    cf_index: int
    contacts: list[ElementaryContact]
    pose: PoseInput
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.elementary_contact import ElementaryContact # noqa: PLC0415
        from ..models.pose_input import PoseInput # noqa: PLC0415
        cf_index = self.cf_index

        contacts = []
        for contacts_item_data in self.contacts:
            contacts_item = contacts_item_data.to_dict()
            contacts.append(contacts_item)



        pose = self.pose.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "cf_index": cf_index,
            "contacts": contacts,
            "pose": pose,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.elementary_contact import ElementaryContact # noqa: PLC0415
        from ..models.pose_input import PoseInput # noqa: PLC0415
        d = dict(src_dict)
        cf_index = d.pop("cf_index")

        contacts = []
        _contacts = d.pop("contacts")
        for contacts_item_data in (_contacts):
            contacts_item = ElementaryContact.from_dict(contacts_item_data)



            contacts.append(contacts_item)


        pose = PoseInput.from_dict(d.pop("pose"))




        path_point_body = cls(
            cf_index=cf_index,
            contacts=contacts,
            pose=pose,
        )


        path_point_body.additional_properties = d
        return path_point_body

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
