from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="CfReport")



@_attrs_define
class CfReport:
    """ One planned CF of a run summary (the JSON of `executor::CfReport`).

        Attributes:
            achieved (list[list[float | str]] | Unset):
            cf_index (int | Unset): Index of the planned CF.
            dim_twist (int | Unset): `dim T`.
            dim_wrench (int | Unset): `dim W`.
            guard_hold (float | None | Unset): Simulated time a guarded transition held its setpoint (s), if it did.
            guard_timed_out (bool | Unset): Whether the guard gave up before the CF was recognised.
            label (str | Unset): Its label.
            match_fraction (float | None | Unset): Fraction of recognitions that matched the planned CF.
            max_penetration (float | None | Unset): Deepest penetration (m).
            reached (bool | Unset): Whether the planned CF was recognised at some tick.
            rms_force_error_w (float | None | Unset): RMS of the force part of `P_W (w_d − w_m)` over the CF (N); `null`
                without samples.
            rms_force_error_w_settled (float | None | Unset): The force RMS after settling (N); `null` without settled
                samples.
            rms_torque_error_w (float | None | Unset): RMS of the torque part (N·m); `null` without samples.
            rms_torque_error_w_settled (float | None | Unset): The torque RMS after settling (N·m); `null` without settled
                samples.
            time_in_cf (float | Unset): Simulated time spent on its setpoints (s), holds included.
     """

    achieved: list[list[float | str]] | Unset = UNSET
    cf_index: int | Unset = UNSET
    dim_twist: int | Unset = UNSET
    dim_wrench: int | Unset = UNSET
    guard_hold: float | None | Unset = UNSET
    guard_timed_out: bool | Unset = UNSET
    label: str | Unset = UNSET
    match_fraction: float | None | Unset = UNSET
    max_penetration: float | None | Unset = UNSET
    reached: bool | Unset = UNSET
    rms_force_error_w: float | None | Unset = UNSET
    rms_force_error_w_settled: float | None | Unset = UNSET
    rms_torque_error_w: float | None | Unset = UNSET
    rms_torque_error_w_settled: float | None | Unset = UNSET
    time_in_cf: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        achieved: list[list[float | str]] | Unset = UNSET
        if not isinstance(self.achieved, Unset):
            achieved = []
            for achieved_item_data in self.achieved:
                achieved_item = []
                for achieved_item_item_data in achieved_item_data:
                    achieved_item_item: float | str
                    achieved_item_item = achieved_item_item_data
                    achieved_item.append(achieved_item_item)


                achieved.append(achieved_item)



        cf_index = self.cf_index

        dim_twist = self.dim_twist

        dim_wrench = self.dim_wrench

        guard_hold: float | None | Unset
        if isinstance(self.guard_hold, Unset):
            guard_hold = UNSET
        else:
            guard_hold = self.guard_hold

        guard_timed_out = self.guard_timed_out

        label = self.label

        match_fraction: float | None | Unset
        if isinstance(self.match_fraction, Unset):
            match_fraction = UNSET
        else:
            match_fraction = self.match_fraction

        max_penetration: float | None | Unset
        if isinstance(self.max_penetration, Unset):
            max_penetration = UNSET
        else:
            max_penetration = self.max_penetration

        reached = self.reached

        rms_force_error_w: float | None | Unset
        if isinstance(self.rms_force_error_w, Unset):
            rms_force_error_w = UNSET
        else:
            rms_force_error_w = self.rms_force_error_w

        rms_force_error_w_settled: float | None | Unset
        if isinstance(self.rms_force_error_w_settled, Unset):
            rms_force_error_w_settled = UNSET
        else:
            rms_force_error_w_settled = self.rms_force_error_w_settled

        rms_torque_error_w: float | None | Unset
        if isinstance(self.rms_torque_error_w, Unset):
            rms_torque_error_w = UNSET
        else:
            rms_torque_error_w = self.rms_torque_error_w

        rms_torque_error_w_settled: float | None | Unset
        if isinstance(self.rms_torque_error_w_settled, Unset):
            rms_torque_error_w_settled = UNSET
        else:
            rms_torque_error_w_settled = self.rms_torque_error_w_settled

        time_in_cf = self.time_in_cf


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
        })
        if achieved is not UNSET:
            field_dict["achieved"] = achieved
        if cf_index is not UNSET:
            field_dict["cf_index"] = cf_index
        if dim_twist is not UNSET:
            field_dict["dim_twist"] = dim_twist
        if dim_wrench is not UNSET:
            field_dict["dim_wrench"] = dim_wrench
        if guard_hold is not UNSET:
            field_dict["guard_hold"] = guard_hold
        if guard_timed_out is not UNSET:
            field_dict["guard_timed_out"] = guard_timed_out
        if label is not UNSET:
            field_dict["label"] = label
        if match_fraction is not UNSET:
            field_dict["match_fraction"] = match_fraction
        if max_penetration is not UNSET:
            field_dict["max_penetration"] = max_penetration
        if reached is not UNSET:
            field_dict["reached"] = reached
        if rms_force_error_w is not UNSET:
            field_dict["rms_force_error_w"] = rms_force_error_w
        if rms_force_error_w_settled is not UNSET:
            field_dict["rms_force_error_w_settled"] = rms_force_error_w_settled
        if rms_torque_error_w is not UNSET:
            field_dict["rms_torque_error_w"] = rms_torque_error_w
        if rms_torque_error_w_settled is not UNSET:
            field_dict["rms_torque_error_w_settled"] = rms_torque_error_w_settled
        if time_in_cf is not UNSET:
            field_dict["time_in_cf"] = time_in_cf

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        _achieved = d.pop("achieved", UNSET)
        achieved: list[list[float | str]] | Unset = UNSET
        if _achieved is not UNSET:
            achieved = []
            for achieved_item_data in _achieved:
                achieved_item = []
                _achieved_item = achieved_item_data
                for achieved_item_item_data in (_achieved_item):
                    def _parse_achieved_item_item(data: object) -> float | str:
                        return cast(float | str, data)

                    achieved_item_item = _parse_achieved_item_item(achieved_item_item_data)

                    achieved_item.append(achieved_item_item)

                achieved.append(achieved_item)


        cf_index = d.pop("cf_index", UNSET)

        dim_twist = d.pop("dim_twist", UNSET)

        dim_wrench = d.pop("dim_wrench", UNSET)

        def _parse_guard_hold(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        guard_hold = _parse_guard_hold(d.pop("guard_hold", UNSET))


        guard_timed_out = d.pop("guard_timed_out", UNSET)

        label = d.pop("label", UNSET)

        def _parse_match_fraction(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        match_fraction = _parse_match_fraction(d.pop("match_fraction", UNSET))


        def _parse_max_penetration(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_penetration = _parse_max_penetration(d.pop("max_penetration", UNSET))


        reached = d.pop("reached", UNSET)

        def _parse_rms_force_error_w(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        rms_force_error_w = _parse_rms_force_error_w(d.pop("rms_force_error_w", UNSET))


        def _parse_rms_force_error_w_settled(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        rms_force_error_w_settled = _parse_rms_force_error_w_settled(d.pop("rms_force_error_w_settled", UNSET))


        def _parse_rms_torque_error_w(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        rms_torque_error_w = _parse_rms_torque_error_w(d.pop("rms_torque_error_w", UNSET))


        def _parse_rms_torque_error_w_settled(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        rms_torque_error_w_settled = _parse_rms_torque_error_w_settled(d.pop("rms_torque_error_w_settled", UNSET))


        time_in_cf = d.pop("time_in_cf", UNSET)

        cf_report = cls(
            achieved=achieved,
            cf_index=cf_index,
            dim_twist=dim_twist,
            dim_wrench=dim_wrench,
            guard_hold=guard_hold,
            guard_timed_out=guard_timed_out,
            label=label,
            match_fraction=match_fraction,
            max_penetration=max_penetration,
            reached=reached,
            rms_force_error_w=rms_force_error_w,
            rms_force_error_w_settled=rms_force_error_w_settled,
            rms_torque_error_w=rms_torque_error_w,
            rms_torque_error_w_settled=rms_torque_error_w_settled,
            time_in_cf=time_in_cf,
        )


        cf_report.additional_properties = d
        return cf_report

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
