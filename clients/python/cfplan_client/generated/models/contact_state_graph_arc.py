from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.pose import Pose





T = TypeVar("T", bound="ContactStateGraphArc")



@_attrs_define
class ContactStateGraphArc:
    """ One arc of the contact state graph, with the motion that shows it.

        Attributes:
            evidence (list[Pose]): The poses of the evidence motion (task frame).
            from_ (int): One end (a node id).
            to (int): The other end.
     """

    evidence: list[Pose]
    from_: int
    to: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.pose import Pose # noqa: PLC0415
        evidence = []
        for evidence_item_data in self.evidence:
            evidence_item = evidence_item_data.to_dict()
            evidence.append(evidence_item)



        from_ = self.from_

        to = self.to


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "evidence": evidence,
            "from": from_,
            "to": to,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pose import Pose # noqa: PLC0415
        d = dict(src_dict)
        evidence = []
        _evidence = d.pop("evidence")
        for evidence_item_data in (_evidence):
            evidence_item = Pose.from_dict(evidence_item_data)



            evidence.append(evidence_item)


        from_ = d.pop("from")

        to = d.pop("to")

        contact_state_graph_arc = cls(
            evidence=evidence,
            from_=from_,
            to=to,
        )


        contact_state_graph_arc.additional_properties = d
        return contact_state_graph_arc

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
