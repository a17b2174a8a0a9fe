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





T = TypeVar("T", bound="TelemetryCf")



@_attrs_define
class TelemetryCf:
    """ A contact formation in a telemetry record, typed as in the task summary's CFs
    (`CfSummary`): its index among the task's CFs, its label and its principal contacts
    `{kind, moving, fixed}` with feature ids.

        Attributes:
            label (str): Its label (principal contacts with face names, or an explicit path's free text).
            cf_index (int | None | Unset): Index into the task's `contact_formations`: always for `planned_cf`; for
                `achieved_cf`
                the planned CF it is (the current one first), `null` when it is none of them.
            pcs (list[PrincipalContact] | None | Unset): Its principal contacts; `null` for an explicit path's CF known only
                by its label.
     """

    label: str
    cf_index: int | None | Unset = UNSET
    pcs: list[PrincipalContact] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        label = self.label

        cf_index: int | None | Unset
        if isinstance(self.cf_index, Unset):
            cf_index = UNSET
        else:
            cf_index = self.cf_index

        pcs: list[dict[str, Any]] | None | Unset
        if isinstance(self.pcs, Unset):
            pcs = UNSET
        elif isinstance(self.pcs, list):
            pcs = []
            for pcs_type_0_item_data in self.pcs:
                pcs_type_0_item = pcs_type_0_item_data.to_dict()
                pcs.append(pcs_type_0_item)


        else:
            pcs = self.pcs


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "label": label,
        })
        if cf_index is not UNSET:
            field_dict["cf_index"] = cf_index
        if pcs is not UNSET:
            field_dict["pcs"] = pcs

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.principal_contact import PrincipalContact # noqa: PLC0415
        d = dict(src_dict)
        label = d.pop("label")

        def _parse_cf_index(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        cf_index = _parse_cf_index(d.pop("cf_index", UNSET))


        def _parse_pcs(data: object) -> list[PrincipalContact] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                pcs_type_0 = []
                _pcs_type_0 = data
                for pcs_type_0_item_data in (_pcs_type_0):
                    pcs_type_0_item = PrincipalContact.from_dict(pcs_type_0_item_data)



                    pcs_type_0.append(pcs_type_0_item)

                return pcs_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[PrincipalContact] | None | Unset, data)

        pcs = _parse_pcs(d.pop("pcs", UNSET))


        telemetry_cf = cls(
            label=label,
            cf_index=cf_index,
            pcs=pcs,
        )


        telemetry_cf.additional_properties = d
        return telemetry_cf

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
