from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.principal_contact import PrincipalContact





T = TypeVar("T", bound="CfSummary")



@_attrs_define
class CfSummary:
    """ One contact formation of the path.

        Attributes:
            cf_index (int): Index into the task's `contact_formations`.
            dim_twist (int): `dim T = 6 − dim W`: velocity-controlled directions.
            dim_wrench (int): `dim W`: force-controlled directions.
            duration (float): Time spent in it (s).
            label (str): Its label (its principal contacts).
            segment_count (int): Number of path segments spent in it.
            start_time (float): When it starts (s).
            pcs (list[PrincipalContact] | Unset): The CF itself as typed principal contacts `{kind, moving, fixed}` with
                feature ids
                (planning tasks; absent for an explicit path's CFs, which are only labelled; empty
                for free space).
            principal_contacts (list[str] | Unset): Its principal contacts, each `kind(moving feature,fixed feature)` with
                face names
                (planning tasks; an explicit path's CFs are only labelled).
     """

    cf_index: int
    dim_twist: int
    dim_wrench: int
    duration: float
    label: str
    segment_count: int
    start_time: float
    pcs: list[PrincipalContact] | Unset = UNSET
    principal_contacts: list[str] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        cf_index = self.cf_index

        dim_twist = self.dim_twist

        dim_wrench = self.dim_wrench

        duration = self.duration

        label = self.label

        segment_count = self.segment_count

        start_time = self.start_time

        pcs: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.pcs, Unset):
            pcs = []
            for pcs_item_data in self.pcs:
                pcs_item = pcs_item_data.to_dict()
                pcs.append(pcs_item)



        principal_contacts: list[str] | Unset = UNSET
        if not isinstance(self.principal_contacts, Unset):
            principal_contacts = self.principal_contacts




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
        if pcs is not UNSET:
            field_dict["pcs"] = pcs
        if principal_contacts is not UNSET:
            field_dict["principal_contacts"] = principal_contacts

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        d = dict(src_dict)
        cf_index = d.pop("cf_index")

        dim_twist = d.pop("dim_twist")

        dim_wrench = d.pop("dim_wrench")

        duration = d.pop("duration")

        label = d.pop("label")

        segment_count = d.pop("segment_count")

        start_time = d.pop("start_time")

        _pcs = d.pop("pcs", UNSET)
        pcs: list[PrincipalContact] | Unset = UNSET
        if _pcs is not UNSET:
            pcs = []
            for pcs_item_data in _pcs:
                pcs_item = PrincipalContact.from_dict(pcs_item_data)



                pcs.append(pcs_item)


        principal_contacts = cast(list[str], d.pop("principal_contacts", UNSET))


        cf_summary = cls(
            cf_index=cf_index,
            dim_twist=dim_twist,
            dim_wrench=dim_wrench,
            duration=duration,
            label=label,
            segment_count=segment_count,
            start_time=start_time,
            pcs=pcs,
            principal_contacts=principal_contacts,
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
