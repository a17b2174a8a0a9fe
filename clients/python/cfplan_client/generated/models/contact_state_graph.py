from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.contact_state_graph_arc import ContactStateGraphArc
  from ..models.contact_state_graph_node import ContactStateGraphNode





T = TypeVar("T", bound="ContactStateGraph")



@_attrs_define
class ContactStateGraph:
    """ The contact state graph of a planning task as JSON (the documentation of
    `graph::GraphJson`): the CFs generated and the arcs between them.

        Attributes:
            arcs (list[ContactStateGraphArc]): The arcs (each joins two nodes whose CFs a motion links).
            guarantee (str): What the node and arc sets are guaranteed to be (`graph::export::GUARANTEE`).
            nodes (list[ContactStateGraphNode]): The nodes in index order.
            partial (bool): True when a limit (`graph.max_nodes`, `graph.max_duration_s`) stopped generation early.
     """

    arcs: list[ContactStateGraphArc]
    guarantee: str
    nodes: list[ContactStateGraphNode]
    partial: bool
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.contact_state_graph_arc import ContactStateGraphArc # noqa: PLC0415
        from ..models.contact_state_graph_node import ContactStateGraphNode # noqa: PLC0415
        arcs = []
        for arcs_item_data in self.arcs:
            arcs_item = arcs_item_data.to_dict()
            arcs.append(arcs_item)



        guarantee = self.guarantee

        nodes = []
        for nodes_item_data in self.nodes:
            nodes_item = nodes_item_data.to_dict()
            nodes.append(nodes_item)



        partial = self.partial


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "arcs": arcs,
            "guarantee": guarantee,
            "nodes": nodes,
            "partial": partial,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.contact_state_graph_arc import ContactStateGraphArc # noqa: PLC0415
        from ..models.contact_state_graph_node import ContactStateGraphNode # noqa: PLC0415
        d = dict(src_dict)
        arcs = []
        _arcs = d.pop("arcs")
        for arcs_item_data in (_arcs):
            arcs_item = ContactStateGraphArc.from_dict(arcs_item_data)



            arcs.append(arcs_item)


        guarantee = d.pop("guarantee")

        nodes = []
        _nodes = d.pop("nodes")
        for nodes_item_data in (_nodes):
            nodes_item = ContactStateGraphNode.from_dict(nodes_item_data)



            nodes.append(nodes_item)


        partial = d.pop("partial")

        contact_state_graph = cls(
            arcs=arcs,
            guarantee=guarantee,
            nodes=nodes,
            partial=partial,
        )


        contact_state_graph.additional_properties = d
        return contact_state_graph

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
