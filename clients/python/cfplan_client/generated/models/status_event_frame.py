from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.status_event_frame_event import StatusEventFrameEvent






T = TypeVar("T", bound="StatusEventFrame")



@_attrs_define
class StatusEventFrame:
    """ One server-sent event of `GET /v1/tasks/{id}/events`. On the wire (`text/event-stream`)
    each is two lines and a blank one, `event: status` and `data: <TaskEvent as JSON>`; lines
    starting with `:` are keep-alive comments.

        Attributes:
            data (str): A `TaskEvent` as JSON text.
            event (StatusEventFrameEvent):
     """

    data: str
    event: StatusEventFrameEvent
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        data = self.data

        event = self.event.value


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "data": data,
            "event": event,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        data = d.pop("data")

        event = StatusEventFrameEvent(d.pop("event"))




        status_event_frame = cls(
            data=data,
            event=event,
        )


        status_event_frame.additional_properties = d
        return status_event_frame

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
