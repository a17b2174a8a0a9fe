from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.execution_status import ExecutionStatus
from ..types import UNSET, Unset
from typing import cast
import datetime

if TYPE_CHECKING:
  from ..models.execution_summary import ExecutionSummary
  from ..models.replan_record import ReplanRecord





T = TypeVar("T", bound="ExecutionView")



@_attrs_define
class ExecutionView:
    """ An execution: a run of the executor on a task.

        Attributes:
            created_at (datetime.datetime): Creation time (RFC 3339, UTC).
            id (str): Execution id.
            status (ExecutionStatus): An execution's state: a run of the executor on a task.
            task_id (str): The task executed.
            updated_at (datetime.datetime): Last change (RFC 3339, UTC).
            error (None | str | Unset): Why the run failed (e.g. the wrench limit), if it did.
            replans (list[ReplanRecord] | Unset): Its replans (`POST /v1/executions/{id}/replan`), oldest first.
            summary (ExecutionSummary | None | Unset):
     """

    created_at: datetime.datetime
    id: str
    status: ExecutionStatus
    task_id: str
    updated_at: datetime.datetime
    error: None | str | Unset = UNSET
    replans: list[ReplanRecord] | Unset = UNSET
    summary: ExecutionSummary | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.execution_summary import ExecutionSummary # noqa: PLC0415
        from ..models.replan_record import ReplanRecord # noqa: PLC0415
        created_at = self.created_at.isoformat()

        id = self.id

        status = self.status.value

        task_id = self.task_id

        updated_at = self.updated_at.isoformat()

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

        replans: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.replans, Unset):
            replans = []
            for replans_item_data in self.replans:
                replans_item = replans_item_data.to_dict()
                replans.append(replans_item)



        summary: dict[str, Any] | None | Unset
        if isinstance(self.summary, Unset):
            summary = UNSET
        elif isinstance(self.summary, ExecutionSummary):
            summary = self.summary.to_dict()
        else:
            summary = self.summary


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "id": id,
            "status": status,
            "task_id": task_id,
            "updated_at": updated_at,
        })
        if error is not UNSET:
            field_dict["error"] = error
        if replans is not UNSET:
            field_dict["replans"] = replans
        if summary is not UNSET:
            field_dict["summary"] = summary

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.execution_summary import ExecutionSummary # noqa: PLC0415
        from ..models.replan_record import ReplanRecord # noqa: PLC0415
        d = dict(src_dict)
        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))




        id = d.pop("id")

        status = ExecutionStatus(d.pop("status"))




        task_id = d.pop("task_id")

        updated_at = datetime.datetime.fromisoformat(d.pop("updated_at"))




        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))


        _replans = d.pop("replans", UNSET)
        replans: list[ReplanRecord] | Unset = UNSET
        if _replans is not UNSET:
            replans = []
            for replans_item_data in _replans:
                replans_item = ReplanRecord.from_dict(replans_item_data)



                replans.append(replans_item)


        def _parse_summary(data: object) -> ExecutionSummary | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                summary_type_0 = ExecutionSummary.from_dict(data)



                return summary_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(ExecutionSummary | None | Unset, data)

        summary = _parse_summary(d.pop("summary", UNSET))


        execution_view = cls(
            created_at=created_at,
            id=id,
            status=status,
            task_id=task_id,
            updated_at=updated_at,
            error=error,
            replans=replans,
            summary=summary,
        )


        execution_view.additional_properties = d
        return execution_view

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
