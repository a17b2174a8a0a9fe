from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="GraphSettings")



@_attrs_define
class GraphSettings:
    """ Contact state graph settings of a planning task.

        Attributes:
            max_duration_s (float | Unset): Accepted: [0.0, 60.0] (no longer than the server's --task-budget); a task
                outside it gets 422 with this pointer: /graph/max_duration_s.
            max_nodes (int | Unset): Accepted: [1.0, 100000.0] (a bounded graph); a task outside it gets 422 with this
                pointer: /graph/max_nodes.
            max_simultaneous_relaxations (int | Unset): Accepted: [1.0, 16.0] (a bounded relaxation search); a task outside
                it gets 422 with this pointer: /graph/max_simultaneous_relaxations.
            seed (int | Unset): Seed of the generation's random choices.
     """

    max_duration_s: float | Unset = UNSET
    max_nodes: int | Unset = UNSET
    max_simultaneous_relaxations: int | Unset = UNSET
    seed: int | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        max_duration_s = self.max_duration_s

        max_nodes = self.max_nodes

        max_simultaneous_relaxations = self.max_simultaneous_relaxations

        seed = self.seed


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if max_duration_s is not UNSET:
            field_dict["max_duration_s"] = max_duration_s
        if max_nodes is not UNSET:
            field_dict["max_nodes"] = max_nodes
        if max_simultaneous_relaxations is not UNSET:
            field_dict["max_simultaneous_relaxations"] = max_simultaneous_relaxations
        if seed is not UNSET:
            field_dict["seed"] = seed

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        max_duration_s = d.pop("max_duration_s", UNSET)

        max_nodes = d.pop("max_nodes", UNSET)

        max_simultaneous_relaxations = d.pop("max_simultaneous_relaxations", UNSET)

        seed = d.pop("seed", UNSET)

        graph_settings = cls(
            max_duration_s=max_duration_s,
            max_nodes=max_nodes,
            max_simultaneous_relaxations=max_simultaneous_relaxations,
            seed=seed,
        )

        return graph_settings

