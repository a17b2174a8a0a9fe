from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.task_status import TaskStatus
from ..types import UNSET, Unset
from typing import cast
import datetime

if TYPE_CHECKING:
  from ..models.problem import Problem
  from ..models.task_summary import TaskSummary





T = TypeVar("T", bound="TaskView")



@_attrs_define
class TaskView:
    """ A task's state and, when succeeded, its summary.

        Attributes:
            created_at (datetime.datetime): Creation time (RFC 3339, UTC).
            id (str): Task id.
            name (str): The task's name.
            progress (float): Progress, 0 to 1.
            status (TaskStatus): A task's lifecycle state.
            updated_at (datetime.datetime): Last change (RFC 3339, UTC).
            error (Problem | Unset): An RFC 9457 problem: what went wrong and what to do about it. Example: {'detail': 'no
                task with id t0123456789abcdef: list tasks with GET /v1/tasks', 'status': 404, 'title': 'Not found', 'type':
                'urn:cfplan:problem:not-found'}.
            summary (TaskSummary | Unset): What a succeeded task produced (paper Table 1).
     """

    created_at: datetime.datetime
    id: str
    name: str
    progress: float
    status: TaskStatus
    updated_at: datetime.datetime
    error: Problem | Unset = UNSET
    summary: TaskSummary | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.problem import Problem # noqa: PLC0415
        from ..models.task_summary import TaskSummary # noqa: PLC0415
        created_at = self.created_at.isoformat()

        id = self.id

        name = self.name

        progress = self.progress

        status = self.status.value

        updated_at = self.updated_at.isoformat()

        error: dict[str, Any] | Unset = UNSET
        if not isinstance(self.error, Unset):
            error = self.error.to_dict()

        summary: dict[str, Any] | Unset = UNSET
        if not isinstance(self.summary, Unset):
            summary = self.summary.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "id": id,
            "name": name,
            "progress": progress,
            "status": status,
            "updated_at": updated_at,
        })
        if error is not UNSET:
            field_dict["error"] = error
        if summary is not UNSET:
            field_dict["summary"] = summary

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.problem import Problem # noqa: PLC0415
        from ..models.task_summary import TaskSummary # noqa: PLC0415
        d = dict(src_dict)
        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))




        id = d.pop("id")

        name = d.pop("name")

        progress = d.pop("progress")

        status = TaskStatus(d.pop("status"))




        updated_at = datetime.datetime.fromisoformat(d.pop("updated_at"))




        _error = d.pop("error", UNSET)
        error: Problem | Unset
        if isinstance(_error,  Unset):
            error = UNSET
        else:
            error = Problem.from_dict(_error)




        _summary = d.pop("summary", UNSET)
        summary: TaskSummary | Unset
        if isinstance(_summary,  Unset):
            summary = UNSET
        else:
            summary = TaskSummary.from_dict(_summary)




        task_view = cls(
            created_at=created_at,
            id=id,
            name=name,
            progress=progress,
            status=status,
            updated_at=updated_at,
            error=error,
            summary=summary,
        )


        task_view.additional_properties = d
        return task_view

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
