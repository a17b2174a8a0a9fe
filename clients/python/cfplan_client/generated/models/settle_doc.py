from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="SettleDoc")



@_attrs_define
class SettleDoc:
    """ The end of a CF (the library's `task_generator::Settle`): hold the stream clock until the
    force error in W has stayed under `tolerance` for `dwell_s`, at most `max_wait_s`.

        Attributes:
            dwell_s (float): How long (s) it must stay under the tolerance.
            expected_s (float): Settle time (s) the time law expects from the CF's contact, dwell included.
            max_wait_s (float): Longest hold (s).
            tolerance (float): Force error (N, in W) under which the wrench counts as settled.
     """

    dwell_s: float
    expected_s: float
    max_wait_s: float
    tolerance: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        dwell_s = self.dwell_s

        expected_s = self.expected_s

        max_wait_s = self.max_wait_s

        tolerance = self.tolerance


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "dwell_s": dwell_s,
            "expected_s": expected_s,
            "max_wait_s": max_wait_s,
            "tolerance": tolerance,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        dwell_s = d.pop("dwell_s")

        expected_s = d.pop("expected_s")

        max_wait_s = d.pop("max_wait_s")

        tolerance = d.pop("tolerance")

        settle_doc = cls(
            dwell_s=dwell_s,
            expected_s=expected_s,
            max_wait_s=max_wait_s,
            tolerance=tolerance,
        )


        settle_doc.additional_properties = d
        return settle_doc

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
