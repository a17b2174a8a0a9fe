from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.replan_reason import ReplanReason
from typing import cast
import datetime






T = TypeVar("T", bound="ReplanRecord")



@_attrs_define
class ReplanRecord:
    """ One replan of an execution, as recorded (`replans` of the execution view).

        Attributes:
            created_at (datetime.datetime): When the server recorded it (RFC 3339, UTC).
            from_cf (str): The CF it plans from (its label).
            reason (ReplanReason): Why the executor asked for a new plan.
            t (float): The run's time of the replan (s).
            task_id (str): The new task (plans from `from_cf` to the executed task's goal).
     """

    created_at: datetime.datetime
    from_cf: str
    reason: ReplanReason
    t: float
    task_id: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        created_at = self.created_at.isoformat()

        from_cf = self.from_cf

        reason = self.reason.value

        t = self.t

        task_id = self.task_id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "from_cf": from_cf,
            "reason": reason,
            "t": t,
            "task_id": task_id,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))




        from_cf = d.pop("from_cf")

        reason = ReplanReason(d.pop("reason"))




        t = d.pop("t")

        task_id = d.pop("task_id")

        replan_record = cls(
            created_at=created_at,
            from_cf=from_cf,
            reason=reason,
            t=t,
            task_id=task_id,
        )


        replan_record.additional_properties = d
        return replan_record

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
