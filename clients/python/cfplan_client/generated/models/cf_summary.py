from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.guard_limits import GuardLimits
  from ..models.principal_contact import PrincipalContact





T = TypeVar("T", bound="CfSummary")



@_attrs_define
class CfSummary:
    """ One contact formation of the path.

        Attributes:
            cf_index (int): Index into the task's `contact_formations`.
            dim_twist (int): `dim T = 6 − dim W`: velocity-controlled directions.
            dim_wrench (int): `dim W`: force-controlled directions.
            duration (float): Time spent in it (s): its planned time, the rest below included.
            label (str): Its label (its principal contacts).
            segment_count (int): Number of path segments spent in it.
            start_time (float): When it starts (s).
            expected_settle_s (float | Unset): The time (s) the time law expects its wrench to take to settle, dwell
                included, from
                its contact (already allowed for in `duration`; absent for the start CF's empty span).
            guard (GuardLimits | Unset): The limits of a CF's guarded entry (the stream's `guard` without its contacts).
            pcs (list[PrincipalContact] | Unset): The CF itself as typed principal contacts `{kind, moving, fixed}` with
                feature ids
                (planning tasks; absent for an explicit path's CFs, which are only labelled; empty
                for free space).
            principal_contacts (list[str] | Unset): Its principal contacts, each `kind(moving feature,fixed feature)` with
                face names
                (planning tasks; an explicit path's CFs are only labelled).
            rest_s (float | Unset): Of that, the rest at its last pose for the wrench to settle (s).
            settle_max_wait_s (float | Unset): The longest settle hold (s) its end's `settle` condition allows.
     """

    cf_index: int
    dim_twist: int
    dim_wrench: int
    duration: float
    label: str
    segment_count: int
    start_time: float
    expected_settle_s: float | Unset = UNSET
    guard: GuardLimits | Unset = UNSET
    pcs: list[PrincipalContact] | Unset = UNSET
    principal_contacts: list[str] | Unset = UNSET
    rest_s: float | Unset = UNSET
    settle_max_wait_s: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.guard_limits import GuardLimits # noqa: PLC0415
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        cf_index = self.cf_index

        dim_twist = self.dim_twist

        dim_wrench = self.dim_wrench

        duration = self.duration

        label = self.label

        segment_count = self.segment_count

        start_time = self.start_time

        expected_settle_s = self.expected_settle_s

        guard: dict[str, Any] | Unset = UNSET
        if not isinstance(self.guard, Unset):
            guard = self.guard.to_dict()

        pcs: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.pcs, Unset):
            pcs = []
            for pcs_item_data in self.pcs:
                pcs_item = pcs_item_data.to_dict()
                pcs.append(pcs_item)



        principal_contacts: list[str] | Unset = UNSET
        if not isinstance(self.principal_contacts, Unset):
            principal_contacts = self.principal_contacts



        rest_s = self.rest_s

        settle_max_wait_s = self.settle_max_wait_s


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "cf_index": cf_index,
            "dim_twist": dim_twist,
            "dim_wrench": dim_wrench,
            "duration": duration,
            "label": label,
            "segment_count": segment_count,
            "start_time": start_time,
        })
        if expected_settle_s is not UNSET:
            field_dict["expected_settle_s"] = expected_settle_s
        if guard is not UNSET:
            field_dict["guard"] = guard
        if pcs is not UNSET:
            field_dict["pcs"] = pcs
        if principal_contacts is not UNSET:
            field_dict["principal_contacts"] = principal_contacts
        if rest_s is not UNSET:
            field_dict["rest_s"] = rest_s
        if settle_max_wait_s is not UNSET:
            field_dict["settle_max_wait_s"] = settle_max_wait_s

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.guard_limits import GuardLimits # noqa: PLC0415
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        d = dict(src_dict)
        cf_index = d.pop("cf_index")

        dim_twist = d.pop("dim_twist")

        dim_wrench = d.pop("dim_wrench")

        duration = d.pop("duration")

        label = d.pop("label")

        segment_count = d.pop("segment_count")

        start_time = d.pop("start_time")

        expected_settle_s = d.pop("expected_settle_s", UNSET)

        _guard = d.pop("guard", UNSET)
        guard: GuardLimits | Unset
        if isinstance(_guard,  Unset):
            guard = UNSET
        else:
            guard = GuardLimits.from_dict(_guard)




        _pcs = d.pop("pcs", UNSET)
        pcs: list[PrincipalContact] | Unset = UNSET
        if _pcs is not UNSET:
            pcs = []
            for pcs_item_data in _pcs:
                pcs_item = PrincipalContact.from_dict(pcs_item_data)



                pcs.append(pcs_item)


        principal_contacts = cast(list[str], d.pop("principal_contacts", UNSET))


        rest_s = d.pop("rest_s", UNSET)

        settle_max_wait_s = d.pop("settle_max_wait_s", UNSET)

        cf_summary = cls(
            cf_index=cf_index,
            dim_twist=dim_twist,
            dim_wrench=dim_wrench,
            duration=duration,
            label=label,
            segment_count=segment_count,
            start_time=start_time,
            expected_settle_s=expected_settle_s,
            guard=guard,
            pcs=pcs,
            principal_contacts=principal_contacts,
            rest_s=rest_s,
            settle_max_wait_s=settle_max_wait_s,
        )


        cf_summary.additional_properties = d
        return cf_summary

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
