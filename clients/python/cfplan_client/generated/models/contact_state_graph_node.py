from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.pose import Pose
  from ..models.principal_contact import PrincipalContact





T = TypeVar("T", bound="ContactStateGraphNode")



@_attrs_define
class ContactStateGraphNode:
    """ One node of the contact state graph: a contact formation.

        Attributes:
            dim_twist (int): `dim T`.
            dim_wrench (int): `dim W`.
            id (int): Node index.
            label (str): The CF with face names where the models give them.
            principal_contacts (list[PrincipalContact]): The CF's principal contacts, with feature ids.
            witness (Pose): A pose `X = [R p; 0 1]` (paper eq 1) as JSON: the object frame relative to the task
                (environment) frame. The position is an array like every 3-vector of the API; the
                orientation is a ROS geometry_msgs quaternion `{x, y, z, w}`.
            witness_margin (float): The witness's clearance (m): every feature pair not in the CF is farther apart than
                this, every PC touches at least this far inside its features (capped at `0.05 L`).
     """

    dim_twist: int
    dim_wrench: int
    id: int
    label: str
    principal_contacts: list[PrincipalContact]
    witness: Pose
    witness_margin: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        dim_twist = self.dim_twist

        dim_wrench = self.dim_wrench

        id = self.id

        label = self.label

        principal_contacts = []
        for principal_contacts_item_data in self.principal_contacts:
            principal_contacts_item = principal_contacts_item_data.to_dict()
            principal_contacts.append(principal_contacts_item)



        witness = self.witness.to_dict()

        witness_margin = self.witness_margin


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "dim_twist": dim_twist,
            "dim_wrench": dim_wrench,
            "id": id,
            "label": label,
            "principal_contacts": principal_contacts,
            "witness": witness,
            "witness_margin": witness_margin,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        d = dict(src_dict)
        dim_twist = d.pop("dim_twist")

        dim_wrench = d.pop("dim_wrench")

        id = d.pop("id")

        label = d.pop("label")

        principal_contacts = []
        _principal_contacts = d.pop("principal_contacts")
        for principal_contacts_item_data in (_principal_contacts):
            principal_contacts_item = PrincipalContact.from_dict(principal_contacts_item_data)



            principal_contacts.append(principal_contacts_item)


        witness = Pose.from_dict(d.pop("witness"))




        witness_margin = d.pop("witness_margin")

        contact_state_graph_node = cls(
            dim_twist=dim_twist,
            dim_wrench=dim_wrench,
            id=id,
            label=label,
            principal_contacts=principal_contacts,
            witness=witness,
            witness_margin=witness_margin,
        )


        contact_state_graph_node.additional_properties = d
        return contact_state_graph_node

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
