from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.principal_contact import PrincipalContact





T = TypeVar("T", bound="GuardDoc")



@_attrs_define
class GuardDoc:
    """ A guarded segment (the library's `task_generator::Guard`): at its end, hold the stream
    clock until the object is in `until_cf`, at most `max_wait_s`.

        Attributes:
            approach_speed (float): Expected speed (m/s) at which the force loop closes the gap (0: not predicted).
            cf (int): Index of the CF the segment enters.
            gap (float): Largest gap (m) to the new contact at the segment's start (0 for a press: its
                approach ended at the contact).
            max_wait_s (float): Longest hold at the segment's end (s).
            until_cf (list[PrincipalContact]): That CF's principal contacts `{kind, moving, fixed}` (empty when the task's
                CFs are
                only labelled; then `cf` names it).
     """

    approach_speed: float
    cf: int
    gap: float
    max_wait_s: float
    until_cf: list[PrincipalContact]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        approach_speed = self.approach_speed

        cf = self.cf

        gap = self.gap

        max_wait_s = self.max_wait_s

        until_cf = []
        for until_cf_item_data in self.until_cf:
            until_cf_item = until_cf_item_data.to_dict()
            until_cf.append(until_cf_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "approach_speed": approach_speed,
            "cf": cf,
            "gap": gap,
            "max_wait_s": max_wait_s,
            "until_cf": until_cf,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        d = dict(src_dict)
        approach_speed = d.pop("approach_speed")

        cf = d.pop("cf")

        gap = d.pop("gap")

        max_wait_s = d.pop("max_wait_s")

        until_cf = []
        _until_cf = d.pop("until_cf")
        for until_cf_item_data in (_until_cf):
            until_cf_item = PrincipalContact.from_dict(until_cf_item_data)



            until_cf.append(until_cf_item)


        guard_doc = cls(
            approach_speed=approach_speed,
            cf=cf,
            gap=gap,
            max_wait_s=max_wait_s,
            until_cf=until_cf,
        )


        guard_doc.additional_properties = d
        return guard_doc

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
