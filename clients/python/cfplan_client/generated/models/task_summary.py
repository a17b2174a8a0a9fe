from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.cf_summary import CfSummary
  from ..models.norms_view import NormsView
  from ..models.robustness_view import RobustnessView





T = TypeVar("T", bound="TaskSummary")



@_attrs_define
class TaskSummary:
    """ What a succeeded task produced (paper Table 1).

        Attributes:
            contact_formations (list[CfSummary]): The contact formations in path order.
            duration (float): Duration of the task (s).
            norms (NormsView): The norms (§4.1): `M`, `C` as row-major 6×6 matrices and the derived lengths and energies.
            rate_hz (float): Setpoint rate (Hz).
            setpoint_count (int): Number of setpoints of the stream.
            robustness (list[RobustnessView] | Unset): The §6.2 robustness bound of every transition into a more constrained
                CF (planning
                tasks; empty for an explicit path).
     """

    contact_formations: list[CfSummary]
    duration: float
    norms: NormsView
    rate_hz: float
    setpoint_count: int
    robustness: list[RobustnessView] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.cf_summary import CfSummary # noqa: PLC0415
        from ..models.norms_view import NormsView # noqa: PLC0415
        from ..models.robustness_view import RobustnessView # noqa: PLC0415
        contact_formations = []
        for contact_formations_item_data in self.contact_formations:
            contact_formations_item = contact_formations_item_data.to_dict()
            contact_formations.append(contact_formations_item)



        duration = self.duration

        norms = self.norms.to_dict()

        rate_hz = self.rate_hz

        setpoint_count = self.setpoint_count

        robustness: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.robustness, Unset):
            robustness = []
            for robustness_item_data in self.robustness:
                robustness_item = robustness_item_data.to_dict()
                robustness.append(robustness_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "contact_formations": contact_formations,
            "duration": duration,
            "norms": norms,
            "rate_hz": rate_hz,
            "setpoint_count": setpoint_count,
        })
        if robustness is not UNSET:
            field_dict["robustness"] = robustness

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cf_summary import CfSummary # noqa: PLC0415
        from ..models.norms_view import NormsView # noqa: PLC0415
        from ..models.robustness_view import RobustnessView # noqa: PLC0415
        d = dict(src_dict)
        contact_formations = []
        _contact_formations = d.pop("contact_formations")
        for contact_formations_item_data in (_contact_formations):
            contact_formations_item = CfSummary.from_dict(contact_formations_item_data)



            contact_formations.append(contact_formations_item)


        duration = d.pop("duration")

        norms = NormsView.from_dict(d.pop("norms"))




        rate_hz = d.pop("rate_hz")

        setpoint_count = d.pop("setpoint_count")

        _robustness = d.pop("robustness", UNSET)
        robustness: list[RobustnessView] | Unset = UNSET
        if _robustness is not UNSET:
            robustness = []
            for robustness_item_data in _robustness:
                robustness_item = RobustnessView.from_dict(robustness_item_data)



                robustness.append(robustness_item)


        task_summary = cls(
            contact_formations=contact_formations,
            duration=duration,
            norms=norms,
            rate_hz=rate_hz,
            setpoint_count=setpoint_count,
            robustness=robustness,
        )


        task_summary.additional_properties = d
        return task_summary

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
