from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="RunReplan")



@_attrs_define
class RunReplan:
    """ One replan of a run summary (the JSON of `executor::ReplanEvent`).

        Attributes:
            from_cf (str | Unset): The recognised CF planned from (its label).
            reason (str | Unset): Why (`deviation`, `guard-timeout`, `wrench-limit`, `manual`).
            t (float | Unset): The run's simulated time of the replan (s).
            task_id (None | str | Unset): The new task's id (`null` when the server refused the replan).
     """

    from_cf: str | Unset = UNSET
    reason: str | Unset = UNSET
    t: float | Unset = UNSET
    task_id: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from_cf = self.from_cf

        reason = self.reason

        t = self.t

        task_id: None | str | Unset
        if isinstance(self.task_id, Unset):
            task_id = UNSET
        else:
            task_id = self.task_id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
        })
        if from_cf is not UNSET:
            field_dict["from_cf"] = from_cf
        if reason is not UNSET:
            field_dict["reason"] = reason
        if t is not UNSET:
            field_dict["t"] = t
        if task_id is not UNSET:
            field_dict["task_id"] = task_id

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        from_cf = d.pop("from_cf", UNSET)

        reason = d.pop("reason", UNSET)

        t = d.pop("t", UNSET)

        def _parse_task_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        task_id = _parse_task_id(d.pop("task_id", UNSET))


        run_replan = cls(
            from_cf=from_cf,
            reason=reason,
            t=t,
            task_id=task_id,
        )


        run_replan.additional_properties = d
        return run_replan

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
